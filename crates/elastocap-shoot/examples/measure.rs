//! Numbers quoted in docs/shooting.md:
//! `cargo run -p elastocap-shoot --example measure`.

use std::time::Instant;

use elastocap_model::{scene::DEFAULT_SCENE_TOML, zero_gravity, Scene};
use elastocap_shoot::{shoot, shoot_family_member, ShootSettings};

fn scene(text: &str) -> Scene {
    Scene::from_toml_str(text).unwrap()
}

fn main() {
    let st = ShootSettings::default();
    let pendent = DEFAULT_SCENE_TOML
        .replace("kind = \"sessile\"", "kind = \"pendent\"")
        .replace("volume = 0.05", "volume = 0.0548");
    let no_g = |t: &str| t.replace("[gravity]\nomega2 = 10.0\n", "");

    // 1. zero gravity against the closed form
    let mut worst: f64 = 0.0;
    for base in [DEFAULT_SCENE_TOML.to_string(), pendent.clone()] {
        for surf in [
            "gamma_sv = 0.5\nyoung_angle_deg = 75",
            "gamma_sv = 0.0\ngamma_sl = 0.75",
            "gamma_sv = 0.0\ngamma_sl = 0.0",
        ] {
            let t = no_g(&base).replace("gamma_sv = 0.5\nyoung_angle_deg = 75", surf);
            let sc = scene(&t);
            let z = zero_gravity::solve(&sc).unwrap();
            let r = shoot(&sc, &st).unwrap();
            for (x, y) in [
                (r.theta_d_deg.to_radians(), z.theta_d),
                (r.theta_wm_deg.to_radians(), z.theta_wm),
                (r.theta_dm_deg.to_radians(), z.theta_dm),
                (r.t_m, z.t_m),
                (r.contact_radius, z.contact_radius),
                (r.pressure, z.pressure),
            ] {
                worst = worst.max((x - y).abs());
            }
        }
    }
    println!("zero gravity: worst |shoot - closed form| = {worst:.2e}");

    // 2. the two gravity scenes, with timings and integrator convergence
    for (name, text) in [
        ("sessile V=0.05", DEFAULT_SCENE_TOML.to_string()),
        ("pendent V=0.0548", pendent.clone()),
    ] {
        let sc = scene(&text);
        let t = Instant::now();
        let r = shoot(&sc, &st).unwrap();
        let dt = t.elapsed().as_secs_f64();
        println!("== {name}: {:.1} ms", dt * 1e3);
        println!(
            "theta_d {:.9} theta_wm {:.9} theta_dm {:.9} deg\nt_wm {:.10} t_dm {:.10} t_m {:.10}\n\
             a {:.10} A {:.10} beta {:.10} p {:.10} energy {:.12}\nstretch {:.10} residuals: (2.27) {:.1e} (3.15) {:.1e} shoot {:.1e}, newton {}",
            r.theta_d_deg, r.theta_wm_deg, r.theta_dm_deg, r.t_wm, r.t_dm, r.t_m, r.contact_radius,
            r.contact_reference, r.apex_curvature, r.pressure, r.energy, r.stretch_s_wet,
            r.force_balance_residual, r.pretension_residual, r.kkt_residual, r.newton_iterations
        );
        for rtol in [1e-9, 1e-10, 1e-11, 1e-13] {
            let s2 = ShootSettings {
                rtol,
                atol: rtol,
                ..st
            };
            let q = shoot(&sc, &s2).unwrap();
            let d = (q.theta_d_deg - r.theta_d_deg)
                .abs()
                .max((q.theta_wm_deg - r.theta_wm_deg).abs())
                .max((q.theta_dm_deg - r.theta_dm_deg).abs())
                .to_radians();
            println!(
                "  rtol {rtol:.0e}: max angle change vs 1e-12 = {d:.1e} rad, T^m {:.1e}",
                (q.t_m - r.t_m).abs()
            );
        }
        let th = r.theta_d_deg.to_radians();
        let t = Instant::now();
        for dd in [-5.0f64, -1.0, 0.0, 1.0, 5.0] {
            let m = shoot_family_member(&sc, th + dd.to_radians(), &st).unwrap();
            println!(
                "  family theta_d {:+.0} deg: A {:.8} jump {:.3e} H_T - H* {:.3e}",
                dd,
                m.contact_reference,
                m.stretch_jump,
                m.energy - r.energy
            );
        }
        println!(
            "  five family members: {:.1} ms",
            t.elapsed().as_secs_f64() * 1e3
        );
    }

    // 3. theta_d > 90 deg and the end of a pendent branch
    let cases = [
        (
            "sessile gamma_sv=0 gamma_sl=0.75 T0=3",
            DEFAULT_SCENE_TOML
                .replace("pretension = 1.5", "pretension = 3.0")
                .replace(
                    "gamma_sv = 0.5\nyoung_angle_deg = 75",
                    "gamma_sv = 0.0\ngamma_sl = 0.75",
                ),
        ),
        (
            "sessile Young 120 T0=20",
            DEFAULT_SCENE_TOML
                .replace("pretension = 1.5", "pretension = 20.0")
                .replace("young_angle_deg = 75", "young_angle_deg = 120"),
        ),
        (
            "pendent Young 120 T0=20",
            DEFAULT_SCENE_TOML
                .replace("kind = \"sessile\"", "kind = \"pendent\"")
                .replace("pretension = 1.5", "pretension = 20.0")
                .replace("young_angle_deg = 75", "young_angle_deg = 120"),
        ),
    ];
    for (name, text) in cases {
        let t = Instant::now();
        let r = shoot(&scene(&text), &st);
        let ms = t.elapsed().as_secs_f64() * 1e3;
        match r {
            Ok(r) => println!(
                "== {name}: theta_d {:.6} theta_wm {:.6} theta_dm {:.6} t_wm {:.8} a {:.8} ({ms:.1} ms)",
                r.theta_d_deg, r.theta_wm_deg, r.theta_dm_deg, r.t_wm, r.contact_radius
            ),
            Err(e) => println!("== {name}: {e} ({ms:.1} ms)"),
        }
    }
}
