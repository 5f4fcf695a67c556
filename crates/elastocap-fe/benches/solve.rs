//! Whole solves of the built-in scene: cold at 400 and 3200 elements, and a
//! 100-point warm-started volume sweep at 400 elements (`Solver::follow` and
//! repeated `Solver::update_scene`). `cargo bench -p elastocap-fe --bench solve`.

mod common;

use std::time::Duration;

use criterion::{BenchmarkId, Criterion};
use elastocap_fe::path::PathRequest;
use elastocap_fe::{Settings, Solver};
use elastocap_model::{Parameter, Scene};

/// The sweep: V = 0.045 ... 0.0549, 100 points at 400 elements.
fn volumes() -> Vec<f64> {
    (0..100).map(|k| 0.045 + 1e-4 * k as f64).collect()
}

fn cold(c: &mut Criterion) {
    let mut g = c.benchmark_group("cold_solve");
    for (n, samples, secs) in [(400usize, 60, 5), (3200, 20, 6)] {
        let scene = Scene::default_scene().with_elements(n).unwrap();
        g.sample_size(samples)
            .measurement_time(Duration::from_secs(secs));
        let id = format!("cold_solve/{n}");
        g.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter_custom(|iters| {
                common::timed(&id, iters, || {
                    let mut s = Solver::new(Settings::default()).unwrap();
                    s.solve(&scene).unwrap()
                })
            })
        });
    }
    g.finish();
}

/// What one sweep returned: all converged, symbolic analyses of the finest layout.
static SWEEP_CHECK: std::sync::Mutex<Vec<(String, bool, usize)>> =
    std::sync::Mutex::new(Vec::new());

fn sweep(c: &mut Criterion) {
    let scene = Scene::default_scene().with_elements(400).unwrap();
    let vs = volumes();
    let mut g = c.benchmark_group("sweep_100");
    g.sample_size(10).measurement_time(Duration::from_secs(6));
    g.bench_function("follow", |b| {
        b.iter_custom(|iters| {
            common::timed("sweep_100/follow", iters, || {
                let mut s = Solver::new(Settings::default()).unwrap();
                let req = PathRequest {
                    parameter: Parameter::Volume,
                    values: vs.clone(),
                    log: false,
                    through_folds: false,
                };
                let path = s.follow(&scene, &req).unwrap();
                let ok = path.points.len() == vs.len()
                    && path
                        .points
                        .iter()
                        .all(|p| p.solution.as_ref().is_some_and(|s| s.converged()));
                SWEEP_CHECK
                    .lock()
                    .unwrap()
                    .push(("follow".into(), ok, s.symbolic_analyses()));
            })
        })
    });
    g.bench_function("update_scene", |b| {
        b.iter_custom(|iters| {
            common::timed("sweep_100/update_scene", iters, || {
                let mut s = Solver::new(Settings::default()).unwrap();
                let mut ok = true;
                for &v in &vs {
                    let sol = s.update_scene(&scene.with_volume(v).unwrap()).unwrap();
                    ok &= sol.converged();
                }
                SWEEP_CHECK.lock().unwrap().push((
                    "update_scene".into(),
                    ok,
                    s.symbolic_analyses(),
                ));
            })
        })
    });
    g.finish();
}

fn summary() {
    let mut body = String::from("| benchmark | median thread CPU time (wall) |\n| --- | --- |\n");
    for id in [
        "cold_solve/400",
        "cold_solve/3200",
        "sweep_100/follow",
        "sweep_100/update_scene",
    ] {
        if let Some(t) = common::both(id) {
            body.push_str(&format!("| `{id}` | {t} |\n"));
        }
    }
    let checks = SWEEP_CHECK.lock().unwrap();
    for kind in ["follow", "update_scene"] {
        let runs: Vec<_> = checks.iter().filter(|c| c.0 == kind).collect();
        if let Some(last) = runs.last() {
            body.push_str(&format!(
                "\n`sweep_100/{kind}`: every point converged in every run: {}; symbolic analyses of the finest layout per sweep: {}.\n",
                runs.iter().all(|c| c.1),
                last.2
            ));
        }
    }
    common::region("solve", &body);
    let mut t = String::new();
    if let Some(s) = common::median("cold_solve/400") {
        t.push_str(&format!(
            "| built-in scene, 400 elements, cold | <= 2.5 ms | {} | {} |\n",
            common::time(s),
            common::status(s <= 2.5e-3)
        ));
    }
    let sw: Vec<f64> = ["sweep_100/follow", "sweep_100/update_scene"]
        .iter()
        .filter_map(|id| common::median(id))
        .collect();
    if sw.len() == 2 {
        t.push_str(&format!(
            "| 100-point warm volume sweep, 400 elements (`follow` / `update_scene`) | <= 0.15 s | {} / {} | {} |\n",
            common::time(sw[0]),
            common::time(sw[1]),
            common::status(sw[0].min(sw[1]) <= 0.15)
        ));
    }
    if let Some(last) = checks.iter().rev().find(|c| c.0 == "follow") {
        t.push_str(&format!(
            "| one symbolic analysis per layout (finest layout, 100-point sweep) | 1 | {} | {} |\n",
            last.2,
            common::status(last.2 == 1)
        ));
    }
    common::region("targets-solve", &t);
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    cold(&mut c);
    sweep(&mut c);
    c.final_summary();
    summary();
}
