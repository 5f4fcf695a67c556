//! Shooting solutions of whole scenes: the zero-gravity closed form, the
//! paper's gravity scenes (Figs 6, 7), theta_d > 90 deg and typed errors.

use elastocap_model::{
    scene::DEFAULT_SCENE_TOML, zero_gravity, Budget, Kind, Parameter, Scene, Status,
};
use elastocap_shoot::{shoot, ShootError, ShootSettings};

fn scene(kind: &str, volume: f64, pretension: f64, surface: Option<&str>, gravity: bool) -> Scene {
    let mut t = format!(
        "kind = \"{kind}\"\n[drop]\nvolume = {volume}\n[membrane]\npretension = {pretension}\n"
    );
    if let Some(s) = surface {
        t.push_str(&format!("[surface]\n{s}\n"));
    }
    if gravity {
        t.push_str("[gravity]\nomega2 = 10.0\n");
    }
    Scene::from_toml_str(&t).unwrap()
}

const DEFAULT_SURFACE: &str = "gamma_sv = 0.5\nyoung_angle_deg = 75";

#[test]
fn zero_gravity_agrees_with_the_closed_form() {
    let st = ShootSettings::default();
    for kind in ["sessile", "pendent"] {
        for surface in [
            None,
            Some(DEFAULT_SURFACE),
            Some("gamma_sv = 0.0\ngamma_sl = 0.75"),
        ] {
            for (v, t0) in [(0.05, 1.5), (0.01, 3.0)] {
                let sc = scene(kind, v, t0, surface, false);
                let z = zero_gravity::solve(&sc).unwrap();
                let r = shoot(&sc, &st).unwrap();
                let tag = format!("{kind} {surface:?} V={v} T0={t0}");
                let close = |x: f64, y: f64, what: &str| {
                    assert!((x - y).abs() < 1e-9, "{tag}: {what} {x} vs {y}");
                };
                close(r.theta_d_deg.to_radians(), z.theta_d, "theta_d");
                close(r.theta_wm_deg.to_radians(), z.theta_wm, "theta_wm");
                close(r.theta_dm_deg.to_radians(), z.theta_dm, "theta_dm");
                close(r.t_m, z.t_m, "T^m");
                close(r.t_wm, z.t_wm, "T_wm");
                close(r.t_dm, z.t_dm, "T_dm");
                close(r.contact_radius, z.contact_radius, "a");
                close(r.contact_reference, z.contact_reference, "A");
                close(r.apex_curvature, z.apex_curvature, "beta");
                close(r.pressure, z.pressure, "p");
                close(r.stretch_s_wet, z.stretch_s, "lambda_s");
                assert!(r.force_balance_residual < 1e-10 && r.pretension_residual < 1e-10);
            }
        }
    }
}

#[test]
fn wet_membrane_beyond_ninety_degrees() {
    // low pre-tension, no surface energies: a deep pouch, |theta_wm| > 90 deg
    let st = ShootSettings::default();
    for kind in ["sessile", "pendent"] {
        let sc = scene(kind, 0.01, 0.6, None, false);
        let z = zero_gravity::solve(&sc).unwrap();
        let r = shoot(&sc, &st).unwrap();
        assert!(z.theta_wm.abs() > 100f64.to_radians());
        assert!((r.theta_wm_deg.to_radians() - z.theta_wm).abs() < 1e-9);
        assert!((r.t_m - z.t_m).abs() < 1e-9);
    }
    let r = shoot(&scene("sessile", 0.01, 0.6, None, true), &st).unwrap();
    assert!(r.theta_wm_deg > 110.0, "theta_wm {}", r.theta_wm_deg);
    assert!(r.force_balance_residual < 1e-10 && r.pretension_residual < 1e-10);
}

#[test]
fn vanishing_gravity_tends_to_the_closed_form() {
    let sc = Scene::default_scene()
        .with(Parameter::Omega2, 1e-9)
        .unwrap();
    let z = zero_gravity::solve(&sc).unwrap();
    let r = shoot(&sc, &ShootSettings::default()).unwrap();
    assert!((r.theta_d_deg.to_radians() - z.theta_d).abs() < 1e-8);
    assert!((r.t_m - z.t_m).abs() < 1e-8);
}

#[test]
fn default_sessile_scene_with_gravity() {
    let sc = Scene::default_scene();
    let z = zero_gravity::solve(&sc).unwrap();
    let r = shoot(&sc, &ShootSettings::default()).unwrap();
    assert_eq!(r.method, "shooting");
    assert_eq!(r.status, Status::Converged);
    assert!(
        r.force_balance_residual < 1e-10,
        "{}",
        r.force_balance_residual
    );
    assert!(r.pretension_residual < 1e-10);
    assert!(r.kkt_residual < 1e-10);
    // Fig 6a / 7a: the dry membrane is pulled down (theta_dm > 0), the wet
    // membrane sags more than without gravity and the drop flattens
    assert!(r.theta_dm_deg > 1.0, "theta_dm {}", r.theta_dm_deg);
    assert!(r.theta_wm_deg > z.theta_wm.to_degrees());
    assert!(r.theta_d_deg < z.theta_d.to_degrees());
    // T_dm within a few percent of T0, above T_wm by cos(75 deg) (ERRATA 2)
    assert!((r.t_dm / 1.5 - 1.0).abs() < 0.05, "T_dm {}", r.t_dm);
    assert!((r.t_dm - r.t_wm - 75f64.to_radians().cos()).abs() < 1e-12);
    assert!(r.t_m > z.t_m, "gravity stretches the membrane more");
    assert!(r.stable && r.elements.is_none() && r.stretch_jump == 0.0);
    assert!(r.effects.contains(&"gravity".to_string()));
}

#[test]
fn paper_pendent_scene_with_gravity() {
    let text = DEFAULT_SCENE_TOML
        .replace("kind = \"sessile\"", "kind = \"pendent\"")
        .replace("volume = 0.05", "volume = 0.0548");
    let sc = Scene::from_toml_str(&text).unwrap();
    assert_eq!(sc.kind(), Kind::Pendent);
    let z = zero_gravity::solve(&sc).unwrap();
    let r = shoot(&sc, &ShootSettings::default()).unwrap();
    assert!(r.force_balance_residual < 1e-10);
    assert!(r.pretension_residual < 1e-10);
    // Fig 6b: an upward bulge (theta_wm < 0) that the weight reduces, a larger
    // drop angle, and a dry membrane pulled down (theta_dm > 0)
    assert!(r.theta_wm_deg < 0.0 && r.theta_wm_deg > z.theta_wm.to_degrees());
    assert!(r.theta_d_deg > z.theta_d.to_degrees());
    assert!(r.theta_dm_deg > 1.0);
    // Fig 7b: tensions almost unchanged
    assert!((r.t_dm / 1.5 - 1.0).abs() < 0.05);
}

#[test]
fn pressure_is_the_volume_derivative_of_the_energy() {
    let st = ShootSettings::default();
    for (kind, v) in [(Kind::Sessile, 0.05), (Kind::Pendent, 0.0548)] {
        let sc = Scene::default_scene()
            .with_kind(kind)
            .with_volume(v)
            .unwrap();
        let h = 1e-5;
        let e = |dv: f64| {
            let s = sc.with_volume(v + dv).unwrap();
            shoot(&s, &st).unwrap().energy
        };
        let dedv = (e(h) - e(-h)) / (2.0 * h);
        let p = shoot(&sc, &st).unwrap().pressure;
        assert!(
            (dedv - p).abs() < 1e-6 * p.abs(),
            "{kind:?}: dE/dV {dedv} p {p}"
        );
    }
}

#[test]
fn drop_angles_beyond_ninety_degrees() {
    let st = ShootSettings::default();
    // Fig 10 corner: gamma_sv = 0, gamma_sl = 0.75 at T0 = 3
    let a = scene(
        "sessile",
        0.05,
        3.0,
        Some("gamma_sv = 0.0\ngamma_sl = 0.75"),
        true,
    );
    // a hydrophobic membrane at high pre-tension
    let b = scene(
        "sessile",
        0.05,
        20.0,
        Some("gamma_sv = 0.5\nyoung_angle_deg = 120"),
        true,
    );
    for sc in [a, b] {
        let r = shoot(&sc, &st).unwrap();
        assert!(r.theta_d_deg > 100.0, "theta_d {}", r.theta_d_deg);
        assert!(r.force_balance_residual < 1e-10 && r.pretension_residual < 1e-10);
        assert!(r.theta_dm_deg > 0.0 && r.theta_wm_deg > 0.0);
    }
    // high tension: close to the rigid-substrate Young angle (Fig 9b)
    let b = scene(
        "sessile",
        0.05,
        200.0,
        Some("gamma_sv = 0.5\nyoung_angle_deg = 120"),
        true,
    );
    let r = shoot(&b, &st).unwrap();
    assert!(
        (r.theta_d_deg - 120.0).abs() < 1.0,
        "theta_d {}",
        r.theta_d_deg
    );
}

#[test]
fn unsupported_input_gives_typed_errors() {
    let sc = Scene::default_scene();
    let bad = ShootSettings {
        rtol: 0.0,
        ..ShootSettings::default()
    };
    let e = shoot(&sc, &bad).unwrap_err();
    assert!(
        matches!(e, ShootError::InvalidSettings { field: "rtol", .. }),
        "{e}"
    );
    let bad = ShootSettings {
        newton_tol: f64::NAN,
        ..ShootSettings::default()
    };
    assert!(matches!(
        shoot(&sc, &bad),
        Err(ShootError::InvalidSettings { .. })
    ));
    // an invalid scene cannot be built any more: the model refuses it
    // (a `Scene` is valid by construction, so the solver need not re-check)
    assert!(sc.with_volume(-1.0).is_err());
    assert!(sc.with_pretension(f64::NAN).is_err());
    assert!(sc.with(Parameter::Omega2, -1.0).is_err());
    // a drop too large for the clamp has no equilibrium
    let s = scene("sessile", 5.0, 1.5, Some(DEFAULT_SURFACE), false);
    let e = shoot(&s, &ShootSettings::default()).unwrap_err();
    assert!(matches!(e, ShootError::NoEquilibrium { .. }), "{e}");
    assert!(e.to_string().contains("smaller volume"));
    // tensions too small to close Neumann's triangle
    let s = scene("sessile", 0.05, 0.3, None, true);
    let e = shoot(&s, &ShootSettings::default()).unwrap_err();
    assert!(matches!(e, ShootError::NoEquilibrium { .. }), "{e}");
    assert!(e.to_string().contains("raise the pretension"), "{e}");
    // the scene's Newton budget is honoured
    let s0 = Scene::default_scene();
    let s = s0
        .with_budget(Budget {
            max_iterations: Some(1),
            ..s0.budget()
        })
        .unwrap();
    match shoot(&s, &ShootSettings::default()) {
        Err(ShootError::NoConvergence { .. }) | Err(ShootError::NoEquilibrium { .. }) => {}
        other => panic!("expected a typed failure, got {other:?}"),
    }
    // one Newton iteration per solve: either a typed failure (never a NaN)
    // or, as the pseudo-arclength steps shrink, a result converged to newton_tol
    let tight = ShootSettings {
        max_newton: 1,
        newton_tol: 1e-15,
        ..ShootSettings::default()
    };
    match shoot(&Scene::default_scene(), &tight) {
        Err(ShootError::NoConvergence { residual, .. }) => assert!(!residual.is_nan()),
        Err(ShootError::NoEquilibrium { .. }) => {}
        Ok(r) => assert!(r.kkt_residual <= 1e-15, "{}", r.kkt_residual),
        other => panic!("expected a typed failure, got {other:?}"),
    }
    // the scene's max_iterations bounds the Newton iterations of the whole solve
    let s = s0
        .with_budget(Budget {
            max_iterations: Some(20),
            ..s0.budget()
        })
        .unwrap();
    match shoot(&s, &ShootSettings::default()) {
        Err(ShootError::NoConvergence {
            residual,
            iterations,
        }) => assert!(!residual.is_nan() && iterations <= 40, "{iterations}"),
        other => panic!("expected NoConvergence, got {other:?}"),
    }
}
