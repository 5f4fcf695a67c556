//! The hard-scene catalog of issue 4, shooting side (numbers quoted in
//! docs/shooting.md): `cargo run -p elastocap-shoot --example catalog`.

use std::time::Instant;

use elastocap_model::{NoEquilibrium, Scene};
use elastocap_shoot::{pendent_max_volume, rigid_plane, rigid_sessile_drop, shoot, ShootSettings};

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

fn main() {
    let st = ShootSettings::default();
    let paper = Some("gamma_sv = 0.5\nyoung_angle_deg = 75");
    let fig3 = Some("gamma_sv = 0.5\ngamma_sl = 0.5");
    let bare = Some("gamma_sv = 0.0\ngamma_sl = 0.0");
    let g = Some(10.0);
    let cases: Vec<(&str, Scene)> = vec![
        ("rigid T0=1e4", scene("sessile", 0.05, 1e4, paper, g)),
        (
            "Young 150, T0=50",
            scene(
                "sessile",
                0.05,
                50.0,
                Some("gamma_sv = 0.5\nyoung_angle_deg = 150"),
                g,
            ),
        ),
        (
            "gsv=0 gsl=0.75, T0=3",
            scene(
                "sessile",
                0.05,
                3.0,
                Some("gamma_sv = 0.0\ngamma_sl = 0.75"),
                g,
            ),
        ),
        ("tiny V=1e-6", scene("sessile", 1e-6, 1.5, paper, g)),
        ("V=0.5", scene("sessile", 0.5, 1.5, paper, g)),
        ("slack V=1e-3", scene("sessile", 1e-3, 1.001, paper, g)),
        ("slack V=0.01", scene("sessile", 0.01, 1.001, paper, g)),
        (
            "omega2=100 T0=1.5",
            scene("sessile", 0.05, 1.5, paper, Some(100.0)),
        ),
        (
            "omega2=100 T0=10",
            scene("sessile", 0.05, 10.0, paper, Some(100.0)),
        ),
        ("omega2=0", scene("sessile", 0.05, 1.5, paper, Some(0.0))),
        ("Fig 3 V=0.94", scene("sessile", 0.94, 2.0, fig3, g)),
        ("Fig 3 V=2", scene("sessile", 2.0, 2.0, fig3, g)),
        ("Fig 3 V=2 T0=3", scene("sessile", 2.0, 3.0, fig3, g)),
        ("pendent V=0.0548", scene("pendent", 0.0548, 1.5, paper, g)),
        ("pendent V=0.3", scene("pendent", 0.3, 1.5, paper, g)),
        (
            "Neumann T0=0.4935 V=1e-3",
            scene("sessile", 1e-3, 0.4935, bare, None),
        ),
        (
            "Neumann T0=0.505 V=1e-3",
            scene("sessile", 1e-3, 0.505, bare, None),
        ),
        (
            "Neumann T0=0.501 V=1e-6 g",
            scene("sessile", 1e-6, 0.501, bare, g),
        ),
        (
            "Neumann T0=0.499 V=1e-3",
            scene("sessile", 1e-3, 0.499, bare, None),
        ),
        (
            "Neumann T0=0.49 V=1e-3",
            scene("sessile", 1e-3, 0.49, bare, None),
        ),
        (
            "Neumann T0=0.45 V=1e-3",
            scene("sessile", 1e-3, 0.45, bare, None),
        ),
        (
            "Neumann T0=0.499 V=1e-3 g",
            scene("sessile", 1e-3, 0.499, bare, g),
        ),
        // issue 8 (items 1, 3, 4)
        ("i8 W=50", scene("sessile", 0.05, 1.5, paper, Some(50.0))),
        (
            "i8 G=1 Y=10 V=0.2 T0=5",
            scene(
                "sessile",
                0.2,
                5.0,
                Some("gamma_sv = 1.0\nyoung_angle_deg = 10"),
                None,
            ),
        ),
        (
            "i8 gsl=0.3 T0=0.34",
            scene(
                "sessile",
                0.01,
                0.34,
                Some("gamma_sv = 0.0\ngamma_sl = 0.3"),
                g,
            ),
        ),
        ("i8 V=2 T0=1e6", scene("sessile", 2.0, 1e6, paper, None)),
        (
            "i8 pendent Y=175 T0=1e5",
            scene(
                "pendent",
                1e-3,
                1e5,
                Some("gamma_sv = 0.5\nyoung_angle_deg = 175"),
                g,
            ),
        ),
        (
            "i8 pendent Y=120 T0=3",
            scene(
                "pendent",
                0.05,
                3.0,
                Some("gamma_sv = 0.5\nyoung_angle_deg = 120"),
                g,
            ),
        ),
        (
            "i8 Y=175 T0=1e5 V=1e-4",
            scene(
                "sessile",
                1e-4,
                1e5,
                Some("gamma_sv = 0.5\nyoung_angle_deg = 175"),
                g,
            ),
        ),
        (
            "i8 Y=175 T0=1e6 V=1e-4",
            scene(
                "sessile",
                1e-4,
                1e6,
                Some("gamma_sv = 0.5\nyoung_angle_deg = 175"),
                g,
            ),
        ),
    ];
    let t = Instant::now();
    let pend = scene("pendent", 0.05, 1.5, paper, g);
    match pendent_max_volume(&pend, &st) {
        Ok(m) => println!(
            "pendent V_max {:.8}: theta_d {:.6} theta_wm {:.6} theta_dm {:.6} t_m {:.6} a {:.6} \
             energy {:.9}, {} steps, residual {:.1e}, {:.1} ms",
            m.volume,
            m.theta_d_deg,
            m.theta_wm_deg,
            m.theta_dm_deg,
            m.t_m,
            m.contact_radius,
            m.energy,
            m.continuation_steps,
            m.report.kkt_residual,
            t.elapsed().as_secs_f64() * 1e3
        ),
        Err(e) => println!("pendent V_max: {e}"),
    }
    let t = Instant::now();
    match rigid_sessile_drop(0.05, 75f64.to_radians(), Some(10.0), 1.0, &st) {
        Ok(r) => println!(
            "rigid plane V=0.05: beta {:.9} a {:.9} height {:.9} angle {:.9} deg, {:.1} ms",
            r.apex_curvature,
            r.contact_radius,
            r.height,
            r.contact_angle.to_degrees(),
            t.elapsed().as_secs_f64() * 1e3
        ),
        Err(e) => println!("rigid plane: {e}"),
    }
    for kind in ["sessile", "pendent"] {
        let sc = scene(kind, 0.05, 1.5, paper, g);
        match rigid_plane(&sc, &st) {
            Ok(r) => println!(
                "rigid_plane {kind} V=0.05: a {:.9} apex {:.9} beta {:.9} theta_d {:.9} ({:.1} ms, angle error {:.1e} rad)",
                r.contact_radius,
                r.apex_height,
                r.apex_curvature,
                r.theta_d_deg,
                r.solve_ms,
                r.errors.as_ref().map_or(f64::NAN, |e| e.angle_error_rad())
            ),
            Err(e) => println!("rigid_plane {kind}: {e}"),
        }
    }
    println!("| scene | theta_d | theta_wm | theta_dm | T^m | a | H_T | angle error | ms |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (name, sc) in cases {
        let t = Instant::now();
        let r = shoot(&sc, &st);
        let ms = t.elapsed().as_secs_f64() * 1e3;
        match r {
            Ok(r) => println!(
                "| {name} | {:.4} | {:.4} | {:.4} | {:.6} | {:.6} | {:.6} | {:.0e} | {ms:.0} |",
                r.theta_d_deg,
                r.theta_wm_deg,
                r.theta_dm_deg,
                r.t_m,
                r.contact_radius,
                r.energy,
                r.errors.as_ref().map_or(f64::NAN, |e| e.angle_error_rad())
            ),
            Err(e) => println!(
                "| {name} | {} ({ms:.0} ms): {e} |",
                e.reason().map_or(format!("{:?}", e.status()), |r| match r {
                    NoEquilibrium::Fold { mechanism, .. } => format!("fold/{mechanism:?}"),
                    r => r.name().to_string(),
                })
            ),
        }
    }
}
