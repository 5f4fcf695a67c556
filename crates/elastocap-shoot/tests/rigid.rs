//! `rigid_plane`: the drop on (sessile) or under (pendent) a rigid plane as
//! a report, the cross-check of the FE's rigid substrate.

use elastocap_model::{zero_gravity, FoldMechanism, NoEquilibrium, Parameter, Scene, Status};
use elastocap_shoot::{rigid_plane, rigid_sessile_drop, shoot, ShootSettings};

fn scene(kind: &str, v: f64, t0: f64, surface: Option<&str>, omega2: Option<f64>) -> Scene {
    let mut t =
        format!("kind = \"{kind}\"\n[drop]\nvolume = {v:e}\n[membrane]\npretension = {t0:e}\n");
    if let Some(s) = surface {
        t.push_str(&format!("[surface]\n{s}\n"));
    }
    if let Some(w) = omega2 {
        t.push_str(&format!("[gravity]\nomega2 = {w:e}\n"));
    }
    Scene::from_toml_str(&t).unwrap()
}

const PAPER: Option<&str> = Some("gamma_sv = 0.5\nyoung_angle_deg = 75");

#[test]
fn without_gravity_both_kinds_are_the_spherical_cap() {
    let st = ShootSettings::default();
    for (kind, j) in [("sessile", 1.0), ("pendent", -1.0)] {
        for (surface, deg) in [(PAPER, 75.0f64), (None, 90.0)] {
            let r = rigid_plane(&scene(kind, 0.02, 1.5, surface, None), &st).unwrap();
            let th = deg.to_radians();
            let a = (0.02 / (std::f64::consts::PI * zero_gravity::cap_volume_factor(th))).cbrt();
            let radius = a / th.sin();
            assert_eq!(r.status, Status::Converged);
            assert!(
                (r.contact_radius - a).abs() < 1e-10,
                "{kind} a {}",
                r.contact_radius
            );
            assert!((r.apex_curvature - 1.0 / radius).abs() < 1e-9);
            // signed apex height: above the plane (sessile), below it (pendent)
            let h = radius * (1.0 - th.cos());
            assert!(
                (r.apex_height - j * h).abs() < 1e-10,
                "{kind} {}",
                r.apex_height
            );
            assert!((r.theta_d_deg - deg).abs() < 1e-9);
            assert_eq!((r.theta_wm_deg, r.theta_dm_deg), (0.0, 0.0));
            assert_eq!(r.volume, 0.02);
            assert!(r.effects.contains(&"rigid_plane".to_string()));
        }
    }
}

#[test]
fn with_gravity_it_is_the_bashforth_adams_drop() {
    let st = ShootSettings::default();
    for (kind, j) in [("sessile", 1.0), ("pendent", -1.0)] {
        let r = rigid_plane(&scene(kind, 0.02, 1.5, PAPER, Some(10.0)), &st).unwrap();
        let d = rigid_sessile_drop(0.02, 75f64.to_radians(), Some(10.0), j, &st).unwrap();
        assert!((r.contact_radius - d.contact_radius).abs() < 1e-11);
        assert!((r.apex_height - j * d.height).abs() < 1e-11);
        assert!((r.apex_curvature - d.apex_curvature).abs() < 1e-10);
        assert!(r.kkt_residual < 1e-10 && r.force_balance_residual < 1e-10);
    }
}

#[test]
fn a_stiff_membrane_tends_to_the_rigid_plane() {
    let st = ShootSettings::default();
    for kind in ["sessile", "pendent"] {
        let sc = scene(kind, 0.02, 1e4, PAPER, Some(10.0));
        let (m, r) = (shoot(&sc, &st).unwrap(), rigid_plane(&sc, &st).unwrap());
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
        assert!(rel(m.contact_radius, r.contact_radius) < 1e-3, "{kind}");
        assert!(rel(m.apex_height, r.apex_height) < 1e-3, "{kind}");
        assert!(rel(m.apex_curvature, r.apex_curvature) < 1e-3, "{kind}");
        assert!((m.theta_d_deg - r.theta_d_deg).abs() < 0.05, "{kind}");
    }
}

#[test]
fn a_heavy_pendent_drop_detaches_from_the_plate() {
    let e = rigid_plane(
        &scene("pendent", 0.5, 1.5, PAPER, Some(10.0)),
        &ShootSettings::default(),
    )
    .unwrap_err();
    match e.reason() {
        Some(NoEquilibrium::Fold {
            parameter: Parameter::Volume,
            limit,
            mechanism: FoldMechanism::Detaches,
            ..
        }) => assert!(*limit > 0.02 && *limit < 0.5, "V_max {limit}"),
        r => panic!("{r:?}: {e}"),
    }
}
