//! Helpers shared by the top-level tests.
#![allow(dead_code)]

use elastocap_fe::{Settings, Solution, Solver};
use elastocap_model::{Report, Scene};

pub fn scene(text: &str) -> Scene {
    Scene::from_toml_str(text).expect("test scene is valid")
}

pub fn scene_with(
    kind: &str,
    volume: f64,
    pretension: f64,
    surface: &str,
    omega2: Option<f64>,
) -> Scene {
    let mut t = format!("kind = \"{kind}\"\n[drop]\nvolume = {volume}\n[membrane]\npretension = {pretension}\n{surface}\n");
    if let Some(w) = omega2 {
        t.push_str(&format!("[gravity]\nomega2 = {w}\n"));
    }
    scene(&t)
}

pub const YOUNG75: &str = "[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n";

pub fn solve_n(scene: &Scene, elements: usize) -> (Solution, Report) {
    let s = scene.with_elements(elements).expect("element count in range");
    let mut solver = Solver::new(Settings::default()).expect("default settings");
    let sol = solver.solve(&s).expect("solve starts");
    assert!(
        sol.converged(),
        "{elements} elements: {:?}, residual {:e}",
        sol.status,
        sol.kkt_residual
    );
    assert!(sol.kkt_residual <= 1e-10);
    let rep = elastocap_fe::report::report(&sol);
    (sol, rep)
}

/// Observed orders log2(e_k / e_{k+1}) for meshes doubling each time.
pub fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

/// FE minus shooting: |d theta| in rad for theta_d, theta_wm, theta_dm; relative for t_wm, t_dm, contact_radius.
pub fn diffs(fe: &elastocap_model::Report, sh: &elastocap_model::Report) -> [f64; 6] {
    let rad = |a: f64, b: f64| (a - b).abs().to_radians();
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    [
        rad(fe.theta_d_deg, sh.theta_d_deg),
        rad(fe.theta_wm_deg, sh.theta_wm_deg),
        rad(fe.theta_dm_deg, sh.theta_dm_deg),
        rel(fe.t_wm, sh.t_wm),
        rel(fe.t_dm, sh.t_dm),
        rel(fe.contact_radius, sh.contact_radius),
    ]
}
