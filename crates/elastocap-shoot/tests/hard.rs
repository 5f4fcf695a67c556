//! The hard-scene catalog of issue 4, shooting side: every scene either
//! converges (residuals at roundoff, all numbers finite) or fails with a
//! typed error that states the physical reason.

use std::time::Instant;

use elastocap_model::{zero_gravity, Report, Scene, SceneError, Status};
use elastocap_shoot::{pendent_max_volume, rigid_sessile_drop, shoot, ShootError, ShootSettings};

fn scene(kind: &str, v: f64, t0: f64, surface: Option<&str>, omega2: Option<f64>) -> Scene {
    try_scene(kind, v, t0, surface, omega2).unwrap()
}

fn try_scene(
    kind: &str,
    v: f64,
    t0: f64,
    surface: Option<&str>,
    omega2: Option<f64>,
) -> Option<Scene> {
    let mut t =
        format!("kind = \"{kind}\"\n[drop]\nvolume = {v:e}\n[membrane]\npretension = {t0:e}\n");
    if let Some(s) = surface {
        t.push_str(&format!("[surface]\n{s}\n"));
    }
    if let Some(w) = omega2 {
        t.push_str(&format!("[gravity]\nomega2 = {w:e}\n"));
    }
    Scene::from_toml_str(&t).ok()
}

const PAPER: Option<&str> = Some("gamma_sv = 0.5\nyoung_angle_deg = 75");
const FIG3: Option<&str> = Some("gamma_sv = 0.5\ngamma_sl = 0.5");
const BARE: Option<&str> = Some("gamma_sv = 0.0\ngamma_sl = 0.0");

/// A converged report: residuals at roundoff and every number finite.
fn converged(sc: &Scene) -> Report {
    let r = shoot(sc, &ShootSettings::default()).unwrap_or_else(|e| panic!("{sc:?}: {e}"));
    assert_eq!(r.status, Status::Converged);
    assert!(
        r.kkt_residual < 1e-10,
        "shooting residual {}",
        r.kkt_residual
    );
    // (2.27) is absolute: scale it by the largest tension
    assert!(
        r.force_balance_residual < 1e-10 * r.t_dm.max(r.t_wm).max(1.0),
        "(2.27) residual {}",
        r.force_balance_residual
    );
    assert!(r.pretension_residual < 1e-10);
    for v in [
        r.theta_d_deg,
        r.theta_wm_deg,
        r.theta_dm_deg,
        r.t_m,
        r.t_wm,
        r.t_dm,
        r.contact_radius,
        r.contact_reference,
        r.apex_curvature,
        r.pressure,
        r.energy,
        r.stretch_s_wet,
    ] {
        assert!(v.is_finite(), "non-finite output in {r:?}");
    }
    assert!(r.contact_radius > 0.0 && r.contact_radius < 1.0);
    r
}

/// A NoEquilibrium error whose message contains every needle.
fn no_equilibrium(sc: &Scene, needles: &[&str]) -> String {
    let e = shoot(sc, &ShootSettings::default()).unwrap_err();
    assert!(matches!(e, ShootError::NoEquilibrium { .. }), "{e}");
    let m = e.to_string();
    for n in needles {
        assert!(m.contains(n), "`{n}` not in: {m}");
    }
    assert!(!m.contains("NaN"), "{m}");
    m
}

fn number_after(m: &str, key: &str) -> f64 {
    let i = m.find(key).unwrap() + key.len();
    let t: String = m[i..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == 'e' || *c == '-')
        .collect();
    t.parse().unwrap()
}

#[test]
fn rigid_plane_drop_without_gravity_is_a_spherical_cap() {
    let st = ShootSettings::default();
    for (j, deg) in [(1.0, 75.0f64), (1.0, 150.0), (-1.0, 60.0)] {
        let th = deg.to_radians();
        let d = rigid_sessile_drop(0.02, th, None, j, &st).unwrap();
        let f = zero_gravity::cap_volume_factor(th);
        let a = (0.02 / (std::f64::consts::PI * f)).cbrt();
        let radius = a / th.sin();
        assert!(
            (d.contact_radius - a).abs() < 1e-10,
            "a {}",
            d.contact_radius
        );
        assert!((d.apex_curvature - 1.0 / radius).abs() < 1e-9);
        assert!((d.height - radius * (1.0 - th.cos())).abs() < 1e-10);
        assert!((d.contact_angle - th).abs() < 1e-10);
        assert_eq!(d.profile.len(), 200);
        // z from the plane: apex at +-height, contact line on the plane
        assert!((d.profile[0][1] - j * d.height).abs() < 1e-12);
        assert!(d.profile[199][1].abs() < 1e-12);
        // interpolated points lie on the circle
        for k in 0..=40 {
            let f = k as f64 / 40.0;
            let p = d.point_at_arc_fraction(f);
            let phi = f * th;
            assert!((p[0] - radius * phi.sin()).abs() < 1e-9, "r at {f}");
            let z = j * (d.height - radius * (1.0 - phi.cos()));
            assert!((d.z_at_arc_fraction(f) - z).abs() < 1e-9, "z at {f}");
            assert!((d.r_at_arc_fraction(f) - p[0]).abs() < 1e-15);
        }
    }
}

#[test]
fn rigid_limit_membrane_matches_the_drop_on_a_rigid_plane() {
    let st = ShootSettings::default();
    let t = Instant::now();
    let r = converged(&scene("sessile", 0.05, 1e4, PAPER, Some(10.0)));
    assert!(t.elapsed().as_secs_f64() < 2.0);
    assert!(
        (r.theta_d_deg - 75.0).abs() < 0.05,
        "theta_d {}",
        r.theta_d_deg
    );
    assert!(r.theta_wm_deg.abs() < 0.05 && r.theta_dm_deg.abs() < 0.05);
    let d = rigid_sessile_drop(0.05, 75f64.to_radians(), Some(10.0), 1.0, &st).unwrap();
    assert!((d.contact_angle.to_degrees() - 75.0).abs() < 1e-9);
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
    assert!(
        rel(r.contact_radius, d.contact_radius) < 1e-3,
        "{r:?} {d:?}"
    );
    assert!(rel(r.apex_curvature, d.apex_curvature) < 1e-3);
    // gravity flattens the drop: lower than the cap of the same volume
    let cap = rigid_sessile_drop(0.05, 75f64.to_radians(), None, 1.0, &st).unwrap();
    assert!(d.height < cap.height && d.contact_radius > cap.contact_radius);
    // the profile is monotone in r for theta < 90 deg and ends on the plane
    assert!(d.profile.windows(2).all(|w| w[1][0] > w[0][0]));
    assert!((d.profile[199][0] - d.contact_radius).abs() < 1e-12);
    // a pendent drop on a rigid plane, and bad input
    let p = rigid_sessile_drop(0.02, 75f64.to_radians(), Some(10.0), -1.0, &st).unwrap();
    assert!(p.profile[0][1] < 0.0 && p.height > 0.0);
    assert!(matches!(
        rigid_sessile_drop(0.05, 0.0, None, 1.0, &st),
        Err(ShootError::InvalidScene { .. })
    ));
    assert!(matches!(
        rigid_sessile_drop(f64::NAN, 1.0, None, 1.0, &st),
        Err(ShootError::InvalidScene { .. })
    ));
    assert!(matches!(
        rigid_sessile_drop(0.05, 1.0, None, 0.5, &st),
        Err(ShootError::InvalidScene { .. })
    ));
}

#[test]
fn pendent_sweep_ends_at_its_largest_volume() {
    let st = ShootSettings::default();
    let base = scene("pendent", 0.05, 1.5, PAPER, Some(10.0));
    let t = Instant::now();
    let m = pendent_max_volume(&base, &st).unwrap();
    assert!(t.elapsed().as_secs_f64() < 3.0);
    assert!(m.volume > 0.1420 && m.volume < 0.1422, "V_max {}", m.volume);
    assert!(m.report.kkt_residual < 1e-10 && m.report.force_balance_residual < 1e-10);
    assert!(m.theta_d_deg > 80.0 && m.theta_wm_deg < 0.0 && m.theta_dm_deg > 20.0);
    assert!((m.report.volume - m.volume).abs() < 1e-15);
    // just below: an equilibrium close to the fold state; just above: none
    let below = base.with_volume(0.9999 * m.volume).unwrap();
    let r = converged(&below);
    assert!(
        (r.theta_d_deg - m.theta_d_deg).abs() < 0.5,
        "{}",
        r.theta_d_deg
    );
    let above = base.with_volume(1.0001 * m.volume).unwrap();
    let t = Instant::now();
    let msg = no_equilibrium(&above, &["detach", "V_max"]);
    assert!(t.elapsed().as_secs_f64() < 2.0, "slow: {msg}");
    assert!(
        (number_after(&msg, "V_max = ") - m.volume).abs() < 1e-5,
        "{msg}"
    );
    // the catalog's pendent-too-large scene
    let big = base.with_volume(0.3).unwrap();
    no_equilibrium(&big, &["detach", "V_max"]);
    // a stiff hydrophobic membrane: the fold near 0.0324 found by sampling the drop's arc length
    let stiff = scene(
        "pendent",
        0.03,
        20.0,
        Some("gamma_sv = 0.5\nyoung_angle_deg = 120"),
        Some(10.0),
    );
    let m = pendent_max_volume(&stiff, &st).unwrap();
    assert!(m.volume > 0.032 && m.volume < 0.0325, "V_max {}", m.volume);
    // a largest volume below the start volume of the continuation (2e-3)
    let tiny = scene(
        "pendent",
        0.01,
        5.0,
        Some("gamma_sv = 0.5\nyoung_angle_deg = 165"),
        Some(50.0),
    );
    let m = pendent_max_volume(&tiny, &st).unwrap();
    assert!(m.volume < 2e-3, "V_max {}", m.volume);
    let msg = no_equilibrium(&tiny, &["detach", "V_max"]);
    assert!(
        (number_after(&msg, "V_max = ") - m.volume).abs() < 1e-5,
        "{msg}"
    );
    // only pendent scenes with gravity have a largest volume
    assert!(matches!(
        pendent_max_volume(&scene("sessile", 0.05, 1.5, PAPER, Some(10.0)), &st),
        Err(ShootError::InvalidScene { field: "kind", .. })
    ));
    assert!(matches!(
        pendent_max_volume(&scene("pendent", 0.05, 1.5, PAPER, None), &st),
        Err(ShootError::InvalidScene { .. })
    ));
}

#[test]
fn neumann_triangle_at_the_edge_of_closing() {
    // without gravity: T^m = 0.501, the drop almost wrapped in the membrane
    let sc = scene("sessile", 1e-3, 0.4935, BARE, None);
    let r = converged(&sc);
    assert!(r.t_m > 0.5 && r.t_m < 0.502, "T^m {}", r.t_m);
    assert!(r.theta_wm_deg > 170.0, "theta_wm {}", r.theta_wm_deg);
    let z = zero_gravity::solve(&sc).unwrap();
    assert!((r.t_m - z.t_m).abs() < 1e-9 && (r.theta_d_deg.to_radians() - z.theta_d).abs() < 1e-8);
    // with gravity: T^m = 0.501 with a very small drop
    let r = converged(&scene("sessile", 1e-6, 0.501, BARE, Some(10.0)));
    assert!(r.t_m > 0.5 && r.t_m < 0.5015, "T^m {}", r.t_m);
    assert!(r.theta_dm_deg > 0.0 && r.theta_wm_deg > 170.0);
    // pre-tension below 0.5 and drops too small to stretch the membrane to T^m = 0.5
    for sc in [
        scene("sessile", 1e-3, 0.49, BARE, None),
        scene("sessile", 1e-3, 0.45, BARE, None),
        scene("sessile", 1e-3, 0.499, BARE, Some(10.0)),
        scene("sessile", 0.01, 0.502, BARE, Some(10.0)),
        scene("pendent", 1e-3, 0.45, BARE, Some(10.0)),
    ] {
        no_equilibrium(&sc, &["engulf", "Neumann", "raise the pretension"]);
    }
    // just below 0.5 a small drop that can still stretch the membrane enough
    let r = converged(&scene("sessile", 1e-3, 0.499, BARE, None));
    assert!(r.t_m > 0.5);
}

#[test]
fn drop_angles_far_past_ninety_degrees() {
    let r = converged(&scene(
        "sessile",
        0.05,
        50.0,
        Some("gamma_sv = 0.5\nyoung_angle_deg = 150"),
        Some(10.0),
    ));
    assert!(
        r.theta_d_deg > 148.0 && r.theta_d_deg < 150.0,
        "{}",
        r.theta_d_deg
    );
    let r = converged(&scene(
        "sessile",
        0.05,
        3.0,
        Some("gamma_sv = 0.0\ngamma_sl = 0.75"),
        Some(10.0),
    ));
    assert!(r.theta_d_deg > 120.0, "{}", r.theta_d_deg);
}

#[test]
fn tiny_slack_and_strong_or_no_gravity() {
    // a tiny drop: contact radius ~ 1e-2, gravity negligible
    let r = converged(&scene("sessile", 1e-6, 1.5, PAPER, Some(10.0)));
    let z = zero_gravity::solve(&scene("sessile", 1e-6, 1.5, PAPER, None)).unwrap();
    assert!(r.contact_radius < 0.01 && r.theta_dm_deg.abs() < 0.01);
    assert!((r.theta_d_deg.to_radians() - z.theta_d).abs() < 1e-3);
    // slack limit T0 - 2 gamma_sv = 1e-3: T^m tiny, total tensions from the surface energies
    for v in [1e-3, 0.01] {
        let r = converged(&scene("sessile", v, 1.001, PAPER, Some(10.0)));
        assert!(r.t_m > 1e-3 && r.t_m < 1.1e-3, "T^m {}", r.t_m);
        assert!(r.theta_wm_deg > 60.0);
    }
    // a larger drop sinks deeper, the wet membrane nearly vertical at the contact line
    let r = converged(&scene("sessile", 0.05, 1.001, PAPER, Some(10.0)));
    assert!(r.theta_wm_deg > 85.0, "theta_wm {}", r.theta_wm_deg);
    let m = no_equilibrium(&scene("sessile", 0.1, 1.001, PAPER, Some(10.0)), &["V_max"]);
    let vmax = number_after(&m, "V_max = ");
    assert!(vmax > 0.06 && vmax < 0.062, "{m}");
    // compression is refused: it would wrinkle
    // (the model refuses it: a `Scene` in compression cannot be built)
    let c = scene("sessile", 0.01, 1.001, PAPER, Some(10.0));
    let e = c.with_pretension(0.999).unwrap_err();
    assert!(matches!(e, SceneError::Compression { .. }) && e.to_string().contains("wrinkle"));
    // pancake drops at omega2 = 100 on a stiff membrane
    let r = converged(&scene("sessile", 0.05, 10.0, PAPER, Some(100.0)));
    assert!(r.theta_d_deg < 75.0 && r.theta_dm_deg > 5.0);
    // ... and on a soft one the small-volume branch folds first
    let m = no_equilibrium(
        &scene("sessile", 0.05, 1.5, PAPER, Some(100.0)),
        &["V_max", "pouch"],
    );
    let vmax = number_after(&m, "V_max = ");
    assert!(vmax > 0.0074 && vmax < 0.0075, "{m}");
    // omega2 = 0 given explicitly: the closed form
    let sc = scene("sessile", 0.05, 1.5, PAPER, Some(0.0));
    let r = converged(&sc);
    let z = zero_gravity::solve(&sc).unwrap();
    assert!((r.theta_d_deg.to_radians() - z.theta_d).abs() < 1e-9);
}

#[test]
fn large_drops_and_the_deep_pouch() {
    // V = 0.5 at T0 = 1.5: the branch folds at V_max ~ 0.3144
    let m = no_equilibrium(
        &scene("sessile", 0.5, 1.5, PAPER, Some(10.0)),
        &["V_max", "fold"],
    );
    let vmax = number_after(&m, "V_max = ");
    assert!(vmax > 0.314 && vmax < 0.315, "{m}");
    // Fig 3 setting at V = 0.94: dry membrane at about 51 deg, drop at about 29 deg
    let r = converged(&scene("sessile", 0.94, 2.0, FIG3, Some(10.0)));
    assert!(
        (r.theta_dm_deg - 51.0).abs() < 1.0,
        "theta_dm {}",
        r.theta_dm_deg
    );
    assert!(
        (r.theta_d_deg - 29.0).abs() < 1.0,
        "theta_d {}",
        r.theta_d_deg
    );
    // V = 2 lies past the fold of the small-volume branch (V_max ~ 0.9898)
    let m = no_equilibrium(
        &scene("sessile", 2.0, 2.0, FIG3, Some(10.0)),
        &["V_max", "fold"],
    );
    let vmax = number_after(&m, "V_max = ");
    assert!(vmax > 0.985 && vmax < 0.995, "{m}");
    // on a stiffer membrane the branch does not fold: the drop reaches the clamp first
    no_equilibrium(
        &scene("sessile", 2.0, 3.0, FIG3, Some(10.0)),
        &["clamp", "smaller volume"],
    );
}

/// Random scenes over wide ranges (deterministic): never a panic, never a
/// NaN; either a converged report or a typed error.
#[test]
fn random_scenes_converge_or_fail_typed() {
    let mut seed: u64 = 2026;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64) / ((1u64 << 53) as f64)
    };
    let (mut ok, mut typed) = (0, 0);
    for _ in 0..80 {
        let kind = if rnd() < 0.5 { "sessile" } else { "pendent" };
        let v = 10f64.powf(-6.0 + 6.3 * rnd());
        let gsv = if rnd() < 0.3 { 0.0 } else { rnd() };
        let young = 1.0 + 178.0 * rnd();
        let t0 = 2.0 * gsv + 10f64.powf(-3.0 + 5.0 * rnd());
        let w = if rnd() < 0.2 {
            None
        } else {
            Some(200.0 * rnd() * rnd())
        };
        let surface = format!("gamma_sv = {gsv:e}\nyoung_angle_deg = {young:e}");
        // the model refuses some (e.g. gamma_sl < 0): not ours to test
        let Some(sc) = try_scene(kind, v, t0, Some(&surface), w) else {
            continue;
        };
        match shoot(&sc, &ShootSettings::default()) {
            Ok(r) => {
                ok += 1;
                assert!(r.kkt_residual < 1e-10, "{sc:?}");
                assert!(
                    [
                        r.theta_d_deg,
                        r.theta_wm_deg,
                        r.theta_dm_deg,
                        r.t_m,
                        r.energy
                    ]
                    .iter()
                    .all(|x| x.is_finite()),
                    "{sc:?}"
                );
            }
            Err(e) => {
                typed += 1;
                let m = e.to_string();
                assert!(!m.contains("NaN") && !m.is_empty(), "{m}");
            }
        }
    }
    assert!(
        ok > 20 && typed > 10,
        "{ok} converged, {typed} typed errors"
    );
}
