//! Issue 18's hard corners (the scenes of ../shared/repro, written out):
//! every one an equilibrium of both solvers within the error estimates, or
//! the same typed refusal, at the default mesh (Newton tolerance as in
//! tests/extreme_grid.rs). On the main of the issue: near compression was
//! converged with a stretch jump of 0.338, Young 179.9 stalled, the obtuse
//! pendent drops past V_max were converged or stalled, the swollen
//! membranes failed their acceptance checks.

mod common;
use common::*;

use elastocap_model::{NoEquilibrium, Quantity, Scene};

const SURFACE: &str = "[surface]\ngamma_sv = 0.5\n";

fn at(kind: &str, v: f64, t0: f64, young: f64) -> Scene {
    scene_with(
        kind,
        v,
        t0,
        &format!("{SURFACE}young_angle_deg = {young}\n"),
        Some(10.0),
    )
}

#[test]
fn near_compression_resolves_the_contact_line_reference() {
    // T0 - 2 gamma_sv = 1e-6 and 1e-9 (I2): stretch continuity (5.12) holds
    // to discretization accuracy and A is the shooting's
    for t0 in [1.000001, 1.000000001] {
        let s = at("sessile", 0.05, t0, 75.0);
        let r = agree_tight(&s);
        assert!(r.is_ok(), "T0 {t0}: {r:?}");
        let (sol, rep) = fe_tight(&s).unwrap();
        assert!(sol.converged());
        assert!(
            rep.stretch_jump < 1e-3,
            "T0 {t0}: jump {}",
            rep.stretch_jump
        );
        let sh = elastocap_app::compare::shooting_report(&s).unwrap();
        let d = (rep.contact_reference - sh.contact_reference).abs();
        assert!(
            d < 1e-5,
            "T0 {t0}: A {} vs {}",
            rep.contact_reference,
            sh.contact_reference
        );
    }
}

#[test]
fn young_179_9_is_an_equilibrium() {
    // shooting: theta_d = 164.11664 deg, a = 0.14623
    let s = at("sessile", 0.05, 2.0, 179.9);
    let r = agree_tight(&s);
    assert!(r.is_ok(), "{r:?}");
}

#[test]
fn obtuse_pendent_drops_past_their_fold_are_refused_with_its_limit() {
    // (Young, T0, requested volumes past V_max): shooting's V_max 1.27626e-3,
    // 1.61130e-4, 5.41473e-4; the FE's limit within its estimate, within
    // 1e-3, and the same whatever volume was requested
    for (young, t0, volumes) in [
        (160.0, 1e3, [0.0013017852, 0.002]),
        (170.0, 1e5, [0.000165, 0.002]),
        (165.0, 3e3, [0.000560, 0.01]),
    ] {
        let v_max = elastocap_shoot::pendent_max_volume(
            &at("pendent", 1e-5, t0, young),
            &Default::default(),
        )
        .map(|m| m.volume)
        .unwrap_or_else(|e| match e.reason() {
            Some(NoEquilibrium::Fold { limit, .. }) => *limit,
            _ => panic!("{e}"),
        });
        let mut limits = Vec::new();
        for v in volumes {
            let s = at("pendent", v, t0, young);
            let r = agree_tight(&s);
            assert!(r.is_ok(), "Young {young} V {v}: {r:?}");
            let (sol, _) = fe_tight(&s).unwrap();
            let Some(NoEquilibrium::Fold {
                limit,
                limit_error: Some(e),
                ..
            }) = sol.outcome().reason().cloned()
            else {
                panic!("Young {young} V {v}: {:?}", sol.outcome().reason());
            };
            println!(
                "Young {young} T0 {t0} V {v}: V_max {limit:.7e} +- {e:.1e} (shooting {v_max:.7e})"
            );
            assert!(
                (limit - v_max).abs() <= 3.0 * e + 1e-9 * v_max,
                "{limit} vs {v_max} +- {e}"
            );
            assert!((limit - v_max).abs() < 1e-3 * v_max);
            limits.push((limit, e));
        }
        let ((l0, e0), (l1, e1)) = (limits[0], limits[1]);
        assert!((l0 - l1).abs() <= 3.0 * (e0 + e1), "{limits:?}");
    }
}

#[test]
fn strong_swelling_contrast_agrees_with_the_general_shooting() {
    // neo-Hookean alpha0 = 2, wet shear modulus 0.01 and 100 times the dry:
    // an equilibrium, and a compressive wet hoop tension (wrinkles)
    for (q, reason) in [(0.01, None), (100.0, Some("wrinkles"))] {
        let s = scene(&format!(
            "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n\
             material = \"neo-hookean\"\nalpha0 = 2.0\nwet_alpha0_ratio = {q}\n\
             {SURFACE}young_angle_deg = 75\n[gravity]\nomega2 = 10.0\n"
        ));
        let r = agree_tight(&s);
        assert!(r.is_ok(), "q {q}: {r:?}");
        let (sol, _) = fe_tight(&s).unwrap();
        assert_eq!(sol.outcome().reason().map(|r| r.name()), reason, "q {q}");
    }
}

#[test]
fn a_young_178_pendent_drop_on_a_stiff_membrane_is_reached() {
    // Young 178 deg, T0 1e6, half of V_max (shooting 1.29358e-6: a
    // contact radius of 1.5e-4 under a drop of height 1e-2). E = 1.6e6
    // rounds by 1e-9 while a Newton step lowers it by 1e-10..1e-12: the
    // line search judged those steps by the energy alone, so the direct
    // solve and every continuation step failed ("continuation stalled" on
    // the 100-element level). Now steps below the energy's rounding are
    // judged by the KKT residual: the 400-element state is an equilibrium
    // (not resolved at this given mesh), within its estimate of the shooting.
    let s = at("pendent", 0.5 * 1.293_575_039e-6, 1e6, 178.0)
        .with_elements(400)
        .unwrap();
    let (sol, rep) = fe_tight(&s).unwrap();
    assert!(
        sol.equilibrium(),
        "{} {:?}",
        sol.status(),
        sol.outcome().reason()
    );
    let sh = elastocap_app::compare::shooting_report(&s).unwrap();
    let (d, e) = (
        (rep.theta_d_deg - sh.theta_d_deg).abs(),
        rep.error_of(Quantity::ThetaD),
    );
    assert!(
        d <= e,
        "theta_d {} vs {}: {d:.2e} > {e:.2e}",
        rep.theta_d_deg,
        sh.theta_d_deg
    );
}
