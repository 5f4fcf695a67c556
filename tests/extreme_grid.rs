//! Issue 18's acceptance grid at the extremes: obtuse pendent drops at 0.5
//! and 1.03 of their V_max (Young 150-178 deg, T0 1e2-1e6), sessile drops
//! at Young 170-179.9 deg, T0 1e5-1e6, T0 - 2 gamma_sv 1e-9..1e-3 (I2) and
//! swelling ratios 0.01-100. Every scene is either an equilibrium of both
//! solvers within the error estimates (the `verify` rows: the Appendix C
//! shooting, or the general-membrane shooting for a swollen or non-I2
//! membrane), or refused by both with the same typed physical reason; no
//! final answer is "continuation stalled". A seeded sample runs in `cargo
//! test`, the whole grid with `--ignored`.
//!
//! Meshes: the sessile drops and the Young 178 deg pendent drops at no
//! given count (the solve refines until resolved); the others 1600
//! elements. The Young 178 deg pendent drops (V_max 1.29358e-6, a contact
//! radius of 1.5e-4 of the clamp under a drop of height 1e-2), plain solve
//! (release build, a loaded 2-core machine), against the shooting:
//!
//! | T0  | V/V_max | outcome | FE | shooting | time |
//! | --- | --- | --- | --- | --- | --- |
//! | 1e2 | 0.5  | converged | agree within the estimates | 177.99392 | 0.2 s |
//! | 1e4 | 0.5  | converged | agree within the estimates | 177.99994 | 0.3 s |
//! | 1e6 | 0.5  | converged | agree within the estimates | 177.99999 | 0.2 s |
//! | 1e2 | 1.03 | fold | V_max 1.29364e-6 +- 3.1e-8 | 1.29358e-6 | 7 s |
//! | 1e4 | 1.03 | fold | V_max 1.29366e-6 +- 3.1e-8 | 1.29358e-6 | 7 s |
//! | 1e6 | 1.03 | fold | V_max 1.28611e-6 +- 3.2e-8 | 1.29358e-6 | 18 s |
//! | 1e2 | 1.2  | fold | V_max 1.29348e-6 +- 3.1e-8 | 1.29358e-6 | 10 s |
//! | 1e4 | 1.2  | fold | V_max 1.29387e-6 +- 3.1e-8 | 1.29358e-6 | 14 s |
//! | 1e6 | 1.2  | fold | V_max 1.28916e-6 +- 3.1e-8 | 1.29358e-6 | 30 s |
//!
//! At 1.2 V_max the first level (1600) meets its own fold 6-10 % high
//! (1.420e-6, 1.420e-6, 1.3755e-6) with no coarser fold to estimate it by;
//! before, that unestimated fold was the answer (the 3200-element walk to
//! 1.2 V_max stalls past its level's fold at T0 1e4 and 1e6). A plain
//! solve now refines such a fold and re-walks the finer level towards the
//! coarser fold (`Solver::refold`, docs/theory.md §8).
//!
//! The whole grid (`--ignored`, 153 s in the test profile): 57 of 57
//! agree — 39 converged within 3x their estimates of the shooting answer,
//! 15 folds (V_max within 1% of the shooting's, checked), 3 wrinkling
//! refusals; none stalled (before the refold, the three 1.2 V_max rows
//! failed the 1% check). Before (main at 73fd0c8, 127 s) 53 of 54 (11 folds): T0
//! 1e6 at 1.03 V_max ended `not resolved (1600, budget)` after 61 s. Its cause: the inertia
//! shift delta I was uniform, sized by the mean |diagonal| of W, which at
//! T0 1e6 is the membrane's; the drop's stiffness lies 1e6 lower, so a
//! shifted step did not move the drop at all (residual 7e-3 unchanged at
//! every step length, predicted decreases of 1e-11 below the energy's
//! rounding): every warm continuation step from a predictor failed its
//! line search, the walks crept by pseudo-arclength at its smallest steps,
//! and the 3200-element solve ran out of time. The shift is now weighted
//! per block of unknowns (`newton::block_weights`) where a block is more
//! than 1e3 stiffer than the drop. Default settings throughout: the Newton
//! stopping test measures each block of unknowns (the drop, the triple
//! point, the membrane, A) against its own forces; when the drop's block
//! was measured against the membrane's forces (T0 >= 1e3, or a contact
//! radius of 1e-4, make the drop's forces 1e-3 of the membrane's or less),
//! Newton stopped where the spurious stationary points past a fold live.

mod common;
use common::*;

use elastocap_model::Scene;

/// The grid's mesh.
const ELEMENTS: usize = 1600;

/// One scene of the grid, with its label.
type Case = (String, Scene);

const OMEGA2: f64 = 10.0;
const GAMMA_SV: f64 = 0.5;

fn surface(young: f64) -> String {
    format!("[surface]\ngamma_sv = {GAMMA_SV}\nyoung_angle_deg = {young}\n")
}

/// The pendent drops at `fraction` of the shooting's V_max.
fn pendent_at(young: f64, t0: f64, fraction: f64) -> Case {
    let probe = scene_with("pendent", 1e-4, t0, &surface(young), Some(OMEGA2));
    // (a probe volume past the fold: the shooting names V_max in its refusal)
    let v_max = match elastocap_shoot::pendent_max_volume(&probe, &Default::default()) {
        Ok(m) => m.volume,
        Err(e) => match e.reason() {
            Some(elastocap_model::NoEquilibrium::Fold { limit, .. }) => *limit,
            _ => panic!("V_max of Young {young}, T0 {t0}: {e}"),
        },
    };
    let v = fraction * v_max;
    let s = scene_with("pendent", v, t0, &surface(young), Some(OMEGA2));
    // the Young 178 deg drops as a user solves them (refined until resolved)
    if young >= 175.0 {
        return (
            format!("pendent Young {young} T0 {t0:e} V = {fraction} V_max = {v:.4e}, plain solve"),
            s,
        );
    }
    (
        format!(
            "pendent Young {young} T0 {t0:e} V = {fraction} V_max = {v:.4e}, {ELEMENTS} elements"
        ),
        s.with_elements(ELEMENTS).unwrap(),
    )
}

/// The whole grid.
fn grid() -> Vec<Case> {
    let mut out = Vec::new();
    for young in [150.0, 160.0, 170.0, 178.0] {
        for t0 in [1e2, 1e4, 1e6] {
            for fraction in [0.5, 1.03] {
                out.push(pendent_at(young, t0, fraction));
            }
        }
    }
    // the Young 178 deg drops also far past the fold, where the plain
    // solve's first level (1600) meets its own fold 6-10 % too high
    for t0 in [1e2, 1e4, 1e6] {
        out.push(pendent_at(178.0, t0, 1.2));
    }
    // solved as a user solves them (no element count: the solve refines
    // until resolved): near 180 deg the contact line's quantities converge
    // at order 1.1 up to 1600 elements (Young 179.9, V 0.01), which a given
    // count reports as `not resolved`; the plain solve resolves them at 6400
    for young in [170.0, 175.0, 179.0, 179.9] {
        for (v, t0) in [(0.01, 2.0), (0.05, 2.0), (0.05, 10.0)] {
            out.push((
                format!("sessile Young {young} V {v} T0 {t0}"),
                scene_with("sessile", v, t0, &surface(young), Some(OMEGA2)),
            ));
        }
    }
    for t0 in [1e5, 1e6] {
        for (kind, v, young) in [("sessile", 0.05, 75.0), ("pendent", 0.02, 120.0)] {
            out.push((
                format!("{kind} T0 {t0:e} V {v} Young {young}"),
                scene_with(kind, v, t0, &surface(young), Some(OMEGA2))
                    .with_elements(ELEMENTS)
                    .unwrap(),
            ));
        }
    }
    for d in [1e-9, 1e-6, 1e-3] {
        for (kind, young) in [("sessile", 75.0), ("pendent", 100.0)] {
            out.push((
                format!("{kind} T0 - 2 gamma_sv = {d:e} Young {young}"),
                scene_with(
                    kind,
                    0.05,
                    2.0 * GAMMA_SV + d,
                    &surface(young),
                    Some(OMEGA2),
                ),
            ));
        }
    }
    for q in [0.01, 0.1, 10.0, 100.0] {
        for (kind, material) in [
            ("sessile", "material = \"neo-hookean\"\nalpha0 = 2.0"),
            (
                "pendent",
                "material = \"mooney-rivlin\"\nc1 = 0.3\nalpha0 = 0.5",
            ),
        ] {
            let text = format!(
                "kind = \"{kind}\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n\
                 {material}\nwet_alpha0_ratio = {q}\n{}[gravity]\nomega2 = {OMEGA2}\n",
                surface(75.0)
            );
            out.push((
                format!("{kind} {material:?} swollen {q}"),
                scene(&text).with_elements(ELEMENTS).unwrap(),
            ));
        }
    }
    out
}

/// Every case agrees, and none ends stalled.
fn check(cases: &[Case]) {
    let mut bad = Vec::new();
    for (label, s) in cases {
        let t = std::time::Instant::now();
        let r = agree_tight(s);
        println!("{label}: {r:?} ({:.0} ms)", t.elapsed().as_secs_f64() * 1e3);
        if let Err(e) = r {
            bad.push(format!("{label}: {e}"));
        }
    }
    assert!(
        bad.is_empty(),
        "{} of {}:\n{}",
        bad.len(),
        cases.len(),
        bad.join("\n")
    );
}

/// A seeded sample of the grid, one scene of every family at least.
#[test]
fn a_seeded_sample_of_the_extreme_grid_agrees() {
    let all = grid();
    let mut rng = Lcg(20261218);
    let mut pick: Vec<Case> = Vec::new();
    // the grid is in blocks: pendent (27, of them 18 at Young 150-170 on
    // 1600 elements; the Young 178 ones, plain solves of up to a minute,
    // only in the whole grid and `a_plain_solve_far_past_the_fold_...`),
    // sessile (12), T0 (4), near compression (6), swelling (8)
    for (start, len, n) in [(0, 18, 4), (27, 12, 3), (39, 4, 1), (43, 6, 2), (49, 8, 2)] {
        for _ in 0..n {
            pick.push(all[start + (rng.next() as usize) % len].clone());
        }
    }
    check(&pick);
}

/// Young 178 deg, T0 1e4, at 1.2 V_max, a plain solve: its first level
/// (1600 elements) meets its own fold at 1.420e-6 (9.8 % above the
/// shooting's 1.29358e-6) with no coarser fold to estimate it by, and the
/// 3200-element walk towards 1.2 V_max stalls past that level's fold. The
/// solve refines the unestimated fold and re-walks the finer level to
/// near the coarser fold: V_max 1.29387e-6 +- 3.1e-8 (was 1.42015e-6, no
/// estimate).
#[test]
fn a_plain_solve_far_past_the_fold_locates_the_resolved_fold() {
    // (both fold; the FE V_max within 1 % of the shooting, checked)
    let (label, s) = pendent_at(178.0, 1e4, 1.2);
    check(&[(label, s)]);
}

/// The whole grid (run with --ignored).
#[test]
#[ignore]
fn the_extreme_grid_agrees() {
    check(&grid());
}
