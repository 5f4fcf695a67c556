//! Issue 8: every outcome honest — no "converged" without an equilibrium,
//! the typed physical reason for every refusal (the same from both
//! solvers), an error estimate on every number.

mod common;
use common::*;
use elastocap_fe::Status;
use elastocap_model::{NoEquilibrium, Scene};

fn scene_of(kind: &str, v: f64, t: f64, surface: &str, omega2: Option<f64>) -> Scene {
    scene_with(kind, v, t, surface, omega2)
}

fn young(g: f64, y: f64) -> String {
    format!("[surface]\ngamma_sv = {g}\nyoung_angle_deg = {y}\n")
}

/// The scenes the issue lists: both solvers agree on each.
#[test]
fn the_issue_scenes_get_the_same_outcome_from_both_solvers() {
    let cases = [
        // a fold (V_max ~ 0.0218)
        scene_of("sessile", 0.05, 1.5, &young(0.5, 75.0), Some(50.0)),
        // the drop reaches the clamp
        scene_of("sessile", 0.2, 5.0, &young(1.0, 10.0), None),
        // Neumann's triangle open
        scene_of(
            "sessile",
            0.01,
            0.34,
            "[surface]\ngamma_sv = 0\ngamma_sl = 0.3\n",
            Some(10.0),
        ),
        // the clamp again, on a nearly rigid membrane
        scene_of("sessile", 2.0, 1e6, &young(0.5, 75.0), None),
        // a false refusal on main ("Neumann cannot close" at T ~ 1e5)
        scene_of("sessile", 1e-4, 1e5, &young(0.5, 175.0), Some(10.0)),
        // verify failed correct results on main
        scene_of("sessile", 0.25, 1.5, &young(0.5, 75.0), Some(10.0)),
        scene_of("sessile", 0.28168, 1.5, &young(0.5, 75.0), Some(10.0)),
        scene_of(
            "sessile",
            0.05,
            1.0,
            "[surface]\ngamma_sv = 0\ngamma_sl = 0.75\n",
            Some(10.0),
        ),
    ];
    for s in &cases {
        let r = solvers_agree(s);
        println!("{s:?}: {r:?}");
        // the Young angle 175 deg scene converges (not refused) but is
        // under-resolved at 400 elements: its estimates are checked below
        if s.surface().unwrap().young_angle_deg == Some(175.0) {
            let (sol, rep) = elastocap_fe::solve(s).unwrap();
            assert!(sol.converged(), "no false refusal: {}", sol.status);
            let sh = elastocap_shoot::shoot(s, &Default::default()).unwrap();
            let d = (rep.theta_d_deg - sh.theta_d_deg).abs();
            assert!(
                d < 3.0 * rep.error_of("theta_d_deg"),
                "theta_d {d} vs estimate"
            );
            continue;
        }
        assert!(r.is_ok(), "{s:?}: {r:?}");
    }
}

/// Issue item 1: a state the continuation did not carry to the requested
/// volume is never reported as converged.
#[test]
fn an_unreached_volume_is_never_converged() {
    let s = scene_of("pendent", 0.001, 1e5, &young(0.5, 175.0), Some(10.0));
    let (sol, rep) = elastocap_fe::solve(&s).unwrap();
    assert!(!sol.converged(), "{}", sol.status);
    assert_ne!(rep.status, Status::Converged);
    if let Some(c) = &sol.continuation {
        assert!(c.reached_volume < 0.001);
    }
    // a spent time budget is a status, not an equilibrium (a volume below
    // this drop's V_max = 0.03204, so that the only other answer would be
    // the equilibrium itself: at V = 0.05 a coarse level's walk may reach
    // the fold before the budget is spent, which made the outcome depend
    // on the machine's speed)
    let s = scene_of("pendent", 0.02, 3.0, &young(0.5, 120.0), Some(10.0))
        .with_elements(20_000)
        .unwrap()
        .with_budget(elastocap_model::Budget {
            max_iterations: None,
            time_limit_s: Some(0.05),
        })
        .unwrap();
    let (sol, _) = elastocap_fe::solve(&s).unwrap();
    assert_eq!(sol.status, Status::TimeLimit);
}

/// Issue item 2: exact Young angles are accepted (gamma_sl exactly 0).
#[test]
fn exact_young_angles_are_accepted() {
    for (g, y) in [(0.0, 90.0), (0.5, 60.0)] {
        let s = scene_of("sessile", 0.05, 5.0, &young(g, y), Some(10.0));
        assert_eq!(s.gamma_sl(), 0.0, "gamma_sv = {g}, Young {y}");
        let (sol, _) = elastocap_fe::solve(&s).unwrap();
        assert!(sol.converged());
    }
}

/// Issue item 4: T_wm ~ T_dm ~ 1e5 closes Neumann's triangle.
#[test]
fn large_tensions_close_the_triangle() {
    for t in [1e5, 1e6] {
        let s = scene_of("sessile", 1e-4, t, &young(0.5, 175.0), Some(10.0));
        let (sol, _) = elastocap_fe::solve(&s).unwrap();
        assert!(
            !matches!(sol.reason, Some(NoEquilibrium::NeumannOpen { .. })),
            "T0 = {t}: {:?}",
            sol.reason
        );
        assert!(sol.converged(), "T0 = {t}: {}", sol.status);
    }
}

/// Every converged report carries an error estimate of every quantity, and
/// the estimate bounds the error against the shooting solution.
#[test]
fn every_number_has_an_error_estimate() {
    let s = Scene::default_scene();
    let (_, rep) = elastocap_fe::solve(&s).unwrap();
    let e = rep.errors.as_ref().expect("errors");
    assert!(e.asymptotic);
    for q in elastocap_model::report::QUANTITIES {
        let v = e.of(q);
        assert!(v.is_finite() && v > 0.0, "{q}: {v}");
    }
    let sh = elastocap_shoot::shoot(&s, &Default::default()).unwrap();
    for q in ["theta_d_deg", "theta_wm_deg", "t_wm", "contact_radius"] {
        let d = (rep.quantity(q).unwrap() - sh.quantity(q).unwrap()).abs();
        let est = e.of(q);
        assert!(
            d < 3.0 * est && d > est / 3.0,
            "{q}: error {d:.2e}, estimate {est:.2e}"
        );
    }
}

/// `[mesh] tolerance` refines until the estimated angle error is below it.
#[test]
fn a_tolerance_is_met() {
    let s = Scene::default_scene().with_tolerance(Some(1e-7)).unwrap();
    let (sol, rep) = elastocap_fe::solve(&s).unwrap();
    assert!(sol.converged());
    let est = rep.errors.as_ref().unwrap().angle_error_rad();
    assert!(est <= 1e-7, "{est}");
    let sh = elastocap_shoot::shoot(&s, &Default::default()).unwrap();
    let true_err = (rep.theta_d_deg - sh.theta_d_deg).abs().to_radians();
    println!(
        "{} elements: estimate {est:.2e}, true {true_err:.2e}",
        sol.elements()
    );
    assert!(true_err <= 3e-7, "{true_err}");
}

/// The seeded random grid of the issue at a coarse mesh (100 elements):
/// both solvers agree on every scene.
#[test]
fn the_random_grid_agrees() {
    let mut bad = Vec::new();
    let grid = random_grid(20261213, 250, 100);
    for (label, s) in &grid {
        if let Err(e) = solvers_agree(s) {
            bad.push(format!("{label}: {e}"));
        }
    }
    assert!(
        bad.is_empty(),
        "{} of {}:\n{}",
        bad.len(),
        grid.len(),
        bad.join("\n")
    );
}

/// The same grid at the default mesh (run with --ignored; about a minute in release).
#[test]
#[ignore]
fn the_random_grid_agrees_at_the_default_mesh() {
    for seed in [20261213, 7] {
        let mut bad = Vec::new();
        let grid = random_grid(seed, 250, 400);
        for (label, s) in &grid {
            if let Err(e) = solvers_agree(s) {
                bad.push(format!("{label}: {e}"));
            }
        }
        assert!(bad.is_empty(), "seed {seed}: {}", bad.join("\n"));
    }
}
