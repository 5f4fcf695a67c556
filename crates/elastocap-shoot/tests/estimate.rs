//! The a-posteriori error estimates against the true error, measured by a
//! much tighter solve (rtol = atol = 1e-14): within a factor 10.

use elastocap_model::{Report, Scene};
use elastocap_shoot::{pendent_max_volume, rigid_plane, shoot, ShootSettings};

fn scene(kind: &str, v: f64, t0: f64, surface: &str, omega2: f64) -> Scene {
    Scene::from_toml_str(&format!(
        "kind = \"{kind}\"\n[drop]\nvolume = {v:e}\n[membrane]\npretension = {t0:e}\n\
         [surface]\n{surface}\n[gravity]\nomega2 = {omega2:e}\n"
    ))
    .unwrap()
}

const PAPER: &str = "gamma_sv = 0.5\nyoung_angle_deg = 75";

fn settings(rtol: f64) -> ShootSettings {
    ShootSettings {
        rtol,
        atol: rtol,
        ..ShootSettings::default()
    }
}

fn scenes() -> Vec<(&'static str, Scene)> {
    vec![
        ("default", scene("sessile", 0.05, 1.5, PAPER, 10.0)),
        ("pendent", scene("pendent", 0.0548, 1.5, PAPER, 10.0)),
        (
            "fig3",
            scene("sessile", 0.94, 2.0, "gamma_sv = 0.5\ngamma_sl = 0.5", 10.0),
        ),
        ("slack", scene("sessile", 0.01, 1.001, PAPER, 10.0)),
        (
            "neumann edge",
            scene(
                "sessile",
                1e-6,
                0.501,
                "gamma_sv = 0.0\ngamma_sl = 0.0",
                10.0,
            ),
        ),
        ("pancake", scene("sessile", 0.05, 10.0, PAPER, 100.0)),
    ]
}

/// est / true for every quantity whose true error is measurable (well
/// above the reference's own error).
fn ratios(r: &Report, truth: &Report) -> Vec<(String, f64)> {
    let e = r.errors.as_ref().unwrap();
    elastocap_model::Quantity::ESTIMATED
        .map(elastocap_model::Quantity::name)
        .iter()
        .filter_map(|q| {
            let v = r.quantity(q)?;
            let t = (v - truth.quantity(q)?).abs();
            (t > 1e-13 * v.abs().max(1.0)).then(|| (q.to_string(), e.of(q) / t))
        })
        .collect()
}

fn max_angle(r: &Report, truth: &Report) -> f64 {
    ["theta_d_deg", "theta_wm_deg", "theta_dm_deg"]
        .iter()
        .map(|q| (r.quantity(q).unwrap() - truth.quantity(q).unwrap()).abs())
        .fold(0.0, f64::max)
        .to_radians()
}

#[test]
fn estimates_are_within_a_factor_ten_of_the_true_error() {
    let reference = settings(1e-14);
    for (name, sc) in scenes() {
        let truth = shoot(&sc, &reference).unwrap();
        // the default tolerance: every measurable quantity
        let r = shoot(&sc, &ShootSettings::default()).unwrap();
        for (q, k) in ratios(&r, &truth) {
            assert!(k > 0.1 && k < 10.0, "{name} {q}: estimate / true error {k}");
        }
        // a looser one, where the true errors are far above the reference's
        let r = shoot(&sc, &settings(1e-9)).unwrap();
        let (est, t) = (
            r.errors.as_ref().unwrap().angle_error_rad(),
            max_angle(&r, &truth),
        );
        assert!(
            est > 0.1 * t && est < 10.0 * t,
            "{name}: angle error estimate {est:.2e}, true {t:.2e}"
        );
    }
}

#[test]
fn the_largest_volume_carries_its_own_estimate() {
    let sc = scene("pendent", 0.05, 1.5, PAPER, 10.0);
    let m = pendent_max_volume(&sc, &ShootSettings::default()).unwrap();
    let tight = pendent_max_volume(&sc, &settings(1e-14)).unwrap();
    let e = m.report.errors.as_ref().unwrap();
    let (est, t) = (e.of("volume"), (m.volume - tight.volume).abs());
    assert!(
        est > 0.1 * t && est < 10.0 * t,
        "V_max estimate {est:.2e}, true {t:.2e}"
    );
    let (est, t) = (e.angle_error_rad(), max_angle(&m.report, &tight.report));
    assert!(
        est > 0.1 * t && est < 10.0 * t,
        "angles at the fold: {est:.2e} vs {t:.2e}"
    );
}

#[test]
fn the_rigid_plane_reports_estimates() {
    for kind in ["sessile", "pendent"] {
        let sc = scene(kind, 0.02, 1.5, PAPER, 10.0);
        let r = rigid_plane(&sc, &ShootSettings::default()).unwrap();
        let truth = rigid_plane(&sc, &settings(1e-14)).unwrap();
        for (q, k) in ratios(&r, &truth) {
            assert!(k > 0.1 && k < 10.0, "{kind} {q}: estimate / true error {k}");
        }
    }
}
