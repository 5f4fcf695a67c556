//! Helpers shared by the top-level tests.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

use elastocap_fe::{Settings, Solution, Solver, Status};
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
    let s = scene
        .with_elements(elements)
        .expect("element count in range");
    let mut solver = Solver::new(Settings::default()).expect("default settings");
    let sol = solver.solve(&s).expect("solve starts");
    // a given element count is solved as it is: an equilibrium of the
    // discrete problem, resolved by the mesh or not (convergence studies
    // go down to meshes too coarse for four levels)
    assert!(
        sol.equilibrium(),
        "{elements} elements: {:?}, residual {:e}",
        sol.status(),
        sol.info().kkt_residual()
    );
    assert!(sol.info().kkt_residual() <= 1e-10);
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

/// A small deterministic generator (64-bit LCG), for seeded scene grids.
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    pub fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[(self.next() as usize) % xs.len()]
    }
}

/// The random grid of issue 8: kinds x V in {1e-4 .. 0.2} x T in {1.05 .. 1e3}
/// x gamma_sv in {0 .. 2} x Young angle in {20 .. 160} x omega2 in {none, 1
/// .. 100}, `n` valid scenes from `seed` at `elements` elements (`None`: no
/// element count, the solve refines by itself until resolved).
pub fn random_grid(seed: u64, n: usize, elements: Option<usize>) -> Vec<(String, Scene)> {
    let mesh = elements.map_or(String::new(), |n| format!("[mesh]\nelements = {n}\n"));
    let mut rng = Lcg(seed);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let kind = rng.pick(&["sessile", "pendent"]);
        let v = rng.pick(&[1e-4, 1e-3, 0.01, 0.05, 0.1, 0.2]);
        let t = rng.pick(&[1.05, 1.5, 3.0, 10.0, 100.0, 1e3]);
        let g = rng.pick(&[0.0, 0.25, 0.5, 1.0, 2.0]);
        let y = rng.pick(&[20.0, 45.0, 75.0, 90.0, 120.0, 160.0]);
        let w = rng.pick(&[None, Some(1.0), Some(10.0), Some(30.0), Some(100.0)]);
        let mut text = format!(
            "kind = \"{kind}\"\n[drop]\nvolume = {v}\n[membrane]\npretension = {t}\n[surface]\ngamma_sv = {g}\nyoung_angle_deg = {y}\n{mesh}[solver]\ntime_limit_s = 30\n"
        );
        if let Some(w) = w {
            text.push_str(&format!("[gravity]\nomega2 = {w}\n"));
        }
        // combinations the validator refuses (compression, gamma_sl < 0) are skipped
        if let Ok(s) = Scene::from_toml_str(&text) {
            out.push((format!("{kind} V={v} T0={t} gsv={g} Y={y} omega2={w:?}"), s));
        }
    }
    out
}

/// Both solvers on `scene`: `Ok` when they agree (both equilibria within
/// the error estimates, or both refusing with the same typed reason),
/// `Err` with what differs.
pub fn solvers_agree(scene: &Scene) -> Result<String, String> {
    let (sol, fe) = elastocap_fe::solve(scene).map_err(|e| format!("FE error {e}"))?;
    let sh = elastocap_shoot::shoot(scene, &elastocap_shoot::ShootSettings::default());
    match (sol.converged(), sh) {
        (true, Ok(sh)) => {
            let bad: Vec<String> = elastocap_app::compare::compare(&fe, &sh)
                .iter()
                .filter(|r| !r.pass)
                .map(|r| {
                    format!(
                        "{}: |d| {:.2e} > {:.2e}",
                        r.quantity, r.difference, r.allowed
                    )
                })
                .collect();
            if bad.is_empty() {
                Ok("both converged and agree".into())
            } else {
                Err(bad.join("; "))
            }
        }
        (false, Err(e)) => {
            let (a, b) = (
                sol.outcome().reason().map(|r| r.name()),
                e.reason().map(|r| r.name()),
            );
            match (a, b) {
                (Some(x), Some(y)) if x == y => Ok(format!("both refuse: {x}")),
                _ => Err(format!(
                    "FE {} {:?} vs shooting {:?} ({e})",
                    sol.status(),
                    a,
                    b
                )),
            }
        }
        (true, Err(e)) => Err(format!("only the FE converged; shooting: {e}")),
        (false, Ok(_)) => Err(format!(
            "only shooting converged; FE: {} {:?} {:?}",
            sol.status(),
            sol.outcome().reason(),
            sol.outcome().checks_failed()
        )),
    }
}

/// `solvers_agree` over `scenes` on two threads (the machine's cores):
/// the labels and reasons of those that disagree.
pub fn disagreements(scenes: &[(String, Scene)]) -> Vec<String> {
    let half = scenes.len().div_ceil(2);
    std::thread::scope(|t| {
        let parts: Vec<_> = scenes
            .chunks(half.max(1))
            .map(|chunk| {
                t.spawn(move || {
                    chunk
                        .iter()
                        .filter_map(|(label, s)| {
                            solvers_agree(s).err().map(|e| format!("{label}: {e}"))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        parts
            .into_iter()
            .flat_map(|p| p.join().expect("no panic"))
            .collect()
    })
}

/// The package's `elastocap` binary.
pub fn elastocap() -> Command {
    Command::new(env!("CARGO_BIN_EXE_elastocap"))
}

/// A fresh, empty scratch folder for one test (`tag` unique within the
/// test binary; the process id keeps binaries apart).
pub fn scratch_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("elastocap-test-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The FE on the scene's mesh with the default settings (issue 18's
/// corners: see tests/extreme_grid.rs; they once needed a Newton tolerance
/// of 1e-12 on I2 membranes, until the stopping test measured the drop's
/// residual against the drop's own forces again).
pub fn fe_tight(scene: &Scene) -> Result<(Solution, Report), String> {
    let mut solver = Solver::new(Settings::default()).map_err(|e| e.to_string())?;
    let sol = solver.solve(scene).map_err(|e| format!("FE error {e}"))?;
    let rep = elastocap_fe::report::report(&sol);
    Ok((sol, rep))
}

/// Both outcomes agree: equilibria within the estimates, or the same
/// typed refusal (`elastocap_app::compare`'s rows; the same rule as
/// `common::solvers_agree`).
pub fn outcomes_agree(
    sol: &Solution,
    rows: Option<Result<Vec<elastocap_app::compare::Row>, elastocap_shoot::ShootError>>,
) -> Result<String, String> {
    let Some(rows) = rows else {
        return Err("no shooting reference".into());
    };
    match (sol.converged(), rows) {
        (true, Ok(rows)) => {
            let bad: Vec<String> = rows
                .iter()
                .filter(|r| !r.pass)
                .map(|r| {
                    format!(
                        "{}: |d| {:.2e} > {:.2e}",
                        r.quantity, r.difference, r.allowed
                    )
                })
                .collect();
            if bad.is_empty() {
                Ok("both converged and agree".into())
            } else {
                Err(bad.join("; "))
            }
        }
        (false, Err(e)) => {
            use elastocap_model::NoEquilibrium::Fold;
            // a fold: the same V_max within 1% (issue 18)
            if let (Some(Fold { limit: a, .. }), Some(Fold { limit: b, .. })) =
                (sol.outcome().reason(), e.reason())
            {
                let off = (a / b - 1.0).abs();
                if off.is_nan() || off > 0.01 {
                    return Err(format!("both fold, FE limit {a:e} vs shooting {b:e}"));
                }
            }
            match (
                sol.outcome().reason().map(|r| r.name()),
                e.reason().map(|r| r.name()),
            ) {
                (Some(x), Some(y)) if x == y => Ok(format!("both refuse: {x}")),
                (a, b) => Err(format!("FE {} {a:?} vs shooting {b:?} ({e})", sol.status())),
            }
        }
        (true, Err(e)) => Err(format!("only the FE converged; shooting: {e}")),
        (false, Ok(_)) => Err(format!(
            "only the shooting converged; FE: {} {:?} {:?}",
            sol.status(),
            sol.outcome().reason(),
            sol.outcome().checks_failed()
        )),
    }
}

/// Both solvers on `scene`: the general-membrane shooting for a swollen
/// or non-I2 membrane, Appendix C's otherwise.
pub fn agree_tight(scene: &Scene) -> Result<String, String> {
    let (sol, rep) = fe_tight(scene)?;
    if sol.status() == Status::ContinuationStalled {
        return Err("continuation stalled".into());
    }
    let rows = match elastocap_app::compare::general_reference(scene) {
        Some(g) => g.map(|g| elastocap_app::compare::compare_general(&rep, &g)),
        None => elastocap_app::compare::shooting_report(scene)
            .map(|sh| elastocap_app::compare::compare(&rep, &sh)),
    };
    outcomes_agree(&sol, Some(rows))
}
