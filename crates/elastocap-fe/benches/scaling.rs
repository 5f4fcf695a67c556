//! Cost against N = 1e3, 1e4, 1e5, 1e6 elements (built-in scene): assembly
//! alone (E and V with Hessians, as one Newton iteration assembles them, and
//! by the fused `add_terms`),
//! numeric factorization alone, the symbolic analysis (pattern and
//! elimination tree, once per layout), and the whole solver's cost per
//! Newton iteration (warm re-solves without the error estimate's levels);
//! then the fitted exponents p of cost ~ N^p.
//! `cargo bench -p elastocap-fe --bench scaling` (about 5 minutes today).

mod common;

use std::cell::Cell;
use std::time::Duration;

use criterion::{BenchmarkGroup, BenchmarkId, Criterion};
use elastocap_fe::internals::assembly::{Assembly, HessianPattern, Order};
use elastocap_fe::internals::energy::add_terms;
use elastocap_fe::internals::initial_guess::cap_state;
use elastocap_fe::internals::linear::Ldlt;
use elastocap_fe::internals::mesh::{Layout, Mesh};
use elastocap_fe::{Problem, Settings, Solver};
use elastocap_model::Scene;

const SIZES: [usize; 4] = [1_000, 10_000, 100_000, 1_000_000];

/// Samples and measurement time per size (few at 1e6).
fn configure(g: &mut BenchmarkGroup<'_, criterion::measurement::WallTime>, n: usize) {
    let (samples, secs) = match n {
        1_000 => (40, 2),
        10_000 => (20, 3),
        100_000 => (10, 4),
        _ => (10, 8),
    };
    g.sample_size(samples)
        .measurement_time(Duration::from_secs(secs))
        .warm_up_time(Duration::from_millis(if n >= 1_000_000 {
            500
        } else {
            1000
        }));
}

/// The cap state of the scene on N elements, slightly perturbed (as
/// examples/kernels.rs times it).
fn state(scene: &Scene, n: usize) -> (Mesh, Vec<f64>) {
    let (mesh, mut u, _) = cap_state(scene, Layout::from_total(n));
    for (k, x) in u.iter_mut().enumerate() {
        *x += 1e-4 * (k as f64 * 0.7).sin();
    }
    (mesh, u)
}

fn kernels(c: &mut Criterion) {
    let scene = Scene::default_scene();
    let problem = Problem::new(&scene);
    for &n in &SIZES {
        let (mesh, u) = state(&scene, n);
        let pat = HessianPattern::new(&mesh);
        let mut asm = Assembly::new(&pat, Order::Full);
        let mut vol = Assembly::new(&pat, Order::Full);

        // term by term into E, the volume into V (`Problem::energy`, used for line-search values)
        let mut g = c.benchmark_group("assembly");
        configure(&mut g, n);
        let id = format!("assembly/{n}");
        g.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter_custom(|iters| {
                common::timed(&id, iters, || {
                    asm.reset(&pat, Order::Full);
                    vol.reset(&pat, Order::Full);
                    for t in problem.terms() {
                        t.add_to(&mesh, &u, &pat, &mut asm);
                    }
                    problem.volume_term().add_to(&mesh, &u, &pat, &mut vol);
                    asm.value + vol.value
                })
            })
        });
        g.finish();

        // the fused path (one pull-back per element), which the solver does not use yet
        let mut g = c.benchmark_group("assembly_fused");
        configure(&mut g, n);
        let id = format!("assembly_fused/{n}");
        g.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter_custom(|iters| {
                common::timed(&id, iters, || {
                    asm.reset(&pat, Order::Full);
                    vol.reset(&pat, Order::Full);
                    add_terms(problem.terms(), &mesh, &u, &pat, &mut asm);
                    problem.volume_term().add_to(&mesh, &u, &pat, &mut vol);
                    asm.value + vol.value
                })
            })
        });
        g.finish();

        let e = problem.energy(&mesh, &u, &pat, Order::Full);
        let mut ldlt = Ldlt::analyze(&pat).unwrap();
        let mut g = c.benchmark_group("factorization");
        configure(&mut g, n);
        let id = format!("factorization/{n}");
        g.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter_custom(|iters| common::timed(&id, iters, || ldlt.factor(&pat, &e.hess).unwrap()))
        });
        g.finish();

        let mut g = c.benchmark_group("symbolic");
        configure(&mut g, n);
        let id = format!("symbolic/{n}");
        g.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter_custom(|iters| {
                common::timed(&id, iters, || {
                    let p = HessianPattern::new(&mesh);
                    Ldlt::analyze(&p).unwrap().nnz_l()
                })
            })
        });
        g.finish();
    }
}

/// Time per Newton iteration of warm re-solves (V = 0.05 <-> 0.0505) on one
/// layout, the error estimate's coarser levels off: everything the solver
/// does per iteration (assembly, inertia-controlled factorization, line
/// search, projection) plus its per-solve overhead spread over the iterations.
fn newton(c: &mut Criterion) {
    let base = Scene::default_scene();
    for &n in &SIZES {
        let scenes = [
            base.with_elements(n).unwrap(),
            base.with_elements(n).unwrap().with_volume(0.0505).unwrap(),
        ];
        let mut solver = Solver::new(Settings::default().with_error_estimate(false)).unwrap();
        let clock = common::Clock::start();
        let first = solver.solve(&scenes[0]).unwrap();
        assert!(first.converged());
        common::record_runs(&format!("cold_no_estimate/{n}"), 1.0, clock.stop());
        let next = Cell::new(1usize);
        let mut g = c.benchmark_group("newton_iteration");
        configure(&mut g, n);
        let id = format!("newton_iteration/{n}");
        g.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter_custom(|iters| {
                let mut its = 0;
                let clock = common::Clock::start();
                for _ in 0..iters {
                    let k = next.get();
                    next.set(1 - k);
                    let s = solver.update_scene(&scenes[k]).unwrap();
                    assert!(s.converged());
                    its += s.info().iterations();
                }
                let t = clock.stop();
                common::record(&format!("its/{n}"), its as f64 / iters as f64);
                // per Newton iteration, for criterion too
                let total = common::record_runs(&id, its.max(1) as f64, t);
                total.mul_f64(iters as f64 / its.max(1) as f64)
            })
        });
        g.finish();
    }
}

fn summary() {
    let groups = [
        (
            "assembly",
            "assembly of E and V (value, gradient, Hessian), term by term (`Problem::energy`)",
        ),
        (
            "assembly_fused",
            "the same, fused (`add_terms`, one pull-back per element; the Newton step uses its Lagrangian form `add_lagrangian`)",
        ),
        ("factorization", "numeric LDL^T"),
        ("symbolic", "pattern + symbolic analysis"),
        ("newton_iteration", "solver, per Newton iteration (warm)"),
    ];
    let mut body = String::from("Medians of thread CPU time.\n\n| cost | N = 1e3 | 1e4 | 1e5 | 1e6 | exponent p (cost ~ N^p; between neighbours) | per element at 1e6 |\n| --- | --- | --- | --- | --- | --- | --- |\n");
    let mut newton_p = None;
    for (g, what) in groups {
        let t: Vec<Option<f64>> = SIZES
            .iter()
            .map(|n| common::median(&format!("{g}/{n}")))
            .collect();
        if t.iter().all(Option::is_none) {
            continue;
        }
        let (xs, ys): (Vec<f64>, Vec<f64>) = SIZES
            .iter()
            .zip(&t)
            .filter_map(|(&n, t)| t.map(|t| (n as f64, t)))
            .unzip();
        let p = (xs.len() >= 2).then(|| common::exponent(&xs, &ys));
        if g == "newton_iteration" && xs.len() == SIZES.len() {
            newton_p = p;
        }
        // the slope between neighbouring sizes, where both were measured
        let local: Vec<String> = t
            .windows(2)
            .map(|w| match (w[0], w[1]) {
                (Some(a), Some(b)) => format!("{:.2}", (b / a).log10()),
                _ => "-".into(),
            })
            .collect();
        let cells: Vec<String> = t
            .iter()
            .map(|t| t.map_or("-".into(), common::time))
            .collect();
        let per = t[3].map_or("-".into(), |t| format!("{:.0} ns", t / 1e6 * 1e9));
        body.push_str(&format!(
            "| {what} | {} | {} | {} | {} | {} | {per} |\n",
            cells[0],
            cells[1],
            cells[2],
            cells[3],
            p.map_or("-".into(), |p| format!("{p:.3} ({})", local.join(" / ")))
        ));
    }
    let its: Vec<String> = SIZES
        .iter()
        .map(|n| common::median(&format!("its/{n}")).map_or("-".into(), |x| format!("{x:.1}")))
        .collect();
    let cold: Vec<String> = SIZES
        .iter()
        .map(|n| common::median(&format!("cold_no_estimate/{n}")).map_or("-".into(), common::time))
        .collect();
    body.push_str(&format!(
        "\nNewton iterations per warm re-solve: {}; cold solve without the error estimate (set-up, one run): {} (N = 1e3 .. 1e6).\n",
        its.join(" / "),
        cold.join(" / ")
    ));
    common::region("scaling", &body);
    if let Some(p) = newton_p {
        common::region(
            "targets-scaling",
            &format!(
                "| cost per Newton iteration linear from 1e3 to 1e6 elements | p <= 1.05 | p = {p:.3} | {} |\n",
                common::status(p <= 1.05)
            ),
        );
    }
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    kernels(&mut c);
    newton(&mut c);
    c.final_summary();
    summary();
}
