//! Quality of the a-posteriori error estimates (docs/shooting.md): for ten
//! scenes and each integrator tolerance, estimate / true error over every
//! quantity whose true error (against rtol = atol = 1e-14) is measurable.
//! `cargo run -p elastocap-shoot --example estimate`.

use elastocap_model::Scene;
use elastocap_shoot::{pendent_max_volume, shoot, ShootSettings};

fn scene(kind: &str, v: f64, t0: f64, surface: &str, omega2: f64) -> Scene {
    Scene::from_toml_str(&format!(
        "kind = \"{kind}\"\n[drop]\nvolume = {v:e}\n[membrane]\npretension = {t0:e}\n\
         [surface]\n{surface}\n[gravity]\nomega2 = {omega2:e}\n"
    ))
    .unwrap()
}

fn settings(rtol: f64) -> ShootSettings {
    ShootSettings {
        rtol,
        atol: rtol,
        ..ShootSettings::default()
    }
}

fn main() {
    let paper = "gamma_sv = 0.5\nyoung_angle_deg = 75";
    let bare = "gamma_sv = 0.0\ngamma_sl = 0.0";
    let cases = [
        scene("sessile", 0.05, 1.5, paper, 10.0),
        scene("pendent", 0.0548, 1.5, paper, 10.0),
        scene(
            "sessile",
            0.05,
            3.0,
            "gamma_sv = 0.0\ngamma_sl = 0.75",
            10.0,
        ),
        scene(
            "sessile",
            0.05,
            50.0,
            "gamma_sv = 0.5\nyoung_angle_deg = 150",
            10.0,
        ),
        scene("sessile", 0.94, 2.0, "gamma_sv = 0.5\ngamma_sl = 0.5", 10.0),
        scene("sessile", 0.01, 1.001, paper, 10.0),
        scene("sessile", 1e-6, 1.5, paper, 10.0),
        scene("sessile", 0.05, 1e4, paper, 10.0),
        scene("sessile", 1e-6, 0.501, bare, 10.0),
        scene("sessile", 0.05, 10.0, paper, 100.0),
    ];
    let truths: Vec<_> = cases
        .iter()
        .map(|sc| shoot(sc, &settings(1e-14)).unwrap())
        .collect();
    println!("| rtol | n | min | 10 % | median | 90 % | max | within 10x |");
    println!("|---|---|---|---|---|---|---|---|");
    for rtol in [1e-8, 1e-9, 1e-10, 1e-11, 1e-12] {
        let mut k = Vec::new();
        for (sc, truth) in cases.iter().zip(&truths) {
            let r = shoot(sc, &settings(rtol)).unwrap();
            let e = r.errors.as_ref().unwrap();
            for q in elastocap_model::Quantity::ESTIMATED.map(elastocap_model::Quantity::name) {
                let v = r.quantity(q).unwrap();
                let t = (v - truth.quantity(q).unwrap()).abs();
                if t > 1e-13 * v.abs().max(1.0) {
                    k.push(e.of(q) / t);
                }
            }
        }
        k.sort_by(f64::total_cmp);
        let n = k.len();
        let at = |p: f64| k[((n - 1) as f64 * p).round() as usize];
        let inside = k.iter().filter(|&&x| x > 0.1 && x < 10.0).count();
        println!(
            "| {rtol:.0e} | {n} | {:.2} | {:.2} | {:.2} | {:.2} | {:.1} | {:.0} % |",
            k[0],
            at(0.1),
            at(0.5),
            at(0.9),
            k[n - 1],
            100.0 * inside as f64 / n as f64
        );
    }
    let sc = &cases[1];
    let m = pendent_max_volume(sc, &ShootSettings::default()).unwrap();
    let t = pendent_max_volume(sc, &settings(1e-14)).unwrap();
    let e = m.report.errors.as_ref().unwrap();
    println!(
        "pendent V_max {:.14}: estimate {:.1e}, true {:.1e}; angles at the fold: estimate {:.1e} rad, true {:.1e} rad",
        m.volume,
        e.of("volume"),
        (m.volume - t.volume).abs(),
        e.angle_error_rad(),
        (m.theta_d_deg - t.theta_d_deg)
            .abs()
            .max((m.theta_wm_deg - t.theta_wm_deg).abs())
            .max((m.theta_dm_deg - t.theta_dm_deg).abs())
            .to_radians()
    );
}
