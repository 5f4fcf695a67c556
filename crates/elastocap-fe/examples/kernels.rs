//! Timings of the element kernels and the sparse set-up (run with
//! `cargo run --release -p elastocap-fe --example kernels`):
//! - per-element cost of each term, num-dual path (`AutoDiff`) against the
//!   closed forms, per order;
//! - Hessian pattern by ordered sets (the former construction) and by
//!   counting, symbolic analysis (natural and AMD ordering, with the fill
//!   nnz(L)), numeric factorization and full assembly of E and V (terms one
//!   by one, and fused with `add_terms`) at N = 1e3 .. 1e6 elements, with
//!   the fitted exponent p of cost ~ N^p;
//! - one solve of the default scene at 400 elements.
//!
//! Times are the best of repeated runs, one thread.

#[path = "../tests/common/btree_pattern.rs"]
mod btree_pattern;

use std::time::Instant;

use elastocap_fe::internals::assembly::{Assembly, HessianPattern, Order};
use elastocap_fe::internals::energy::{
    add_terms, AutoDiff, Density, DropSurface, EnergyTerm, Gravity, I2Strain, MembraneSurface,
    Volume,
};
use elastocap_fe::internals::initial_guess::cap_state;
use elastocap_fe::internals::linear::{Ldlt, Ordering};
use elastocap_fe::internals::mesh::{Layout, Mesh};
use elastocap_fe::Problem;
use elastocap_model::Scene;

/// Best wall time of `f` in seconds, repeated for at least `budget` seconds.
fn best<T>(budget: f64, mut f: impl FnMut() -> T) -> f64 {
    let start = Instant::now();
    let mut best = f64::INFINITY;
    let mut runs = 0;
    while runs < 3 || (start.elapsed().as_secs_f64() < budget && runs < 10_000) {
        let t = Instant::now();
        std::hint::black_box(f());
        best = best.min(t.elapsed().as_secs_f64());
        runs += 1;
    }
    best
}

/// Least-squares slope of ln y against ln x.
fn exponent(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (lx, ly): (Vec<f64>, Vec<f64>) = x.iter().zip(y).map(|(a, b)| (a.ln(), b.ln())).unzip();
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

fn perturbed(scene: &Scene, elements: usize) -> (Mesh, Vec<f64>) {
    let (mesh, mut u, _) = cap_state(scene, Layout::from_total(elements));
    for (k, x) in u.iter_mut().enumerate() {
        *x += 1e-4 * (k as f64 * 0.7).sin();
    }
    (mesh, u)
}

/// ns per element carrying the term, for the num-dual path and the closed forms.
fn per_element<T: Density + Copy + Send + Sync>(
    term: T,
    mesh: &Mesh,
    u: &[f64],
    pat: &HessianPattern,
    order: Order,
) -> (f64, f64) {
    let count = mesh
        .elements
        .iter()
        .filter(|e| term.applies(e.part))
        .count() as f64;
    let mut asm = Assembly::new(pat, order);
    let mut time = |t: &dyn EnergyTerm| {
        best(0.3, || {
            asm.reset(pat, order);
            t.add_to(mesh, u, pat, &mut asm);
            asm.value
        }) / count
            * 1e9
    };
    (time(&AutoDiff(term)), time(&term))
}

fn main() {
    let scene = Scene::default_scene();
    per_element_costs(&scene);
    sparse_setup(&scene);
    let s = scene.with_elements(400).unwrap();
    let solve = best(2.0, || elastocap_fe::solve(&s).unwrap());
    println!(
        "\nsolve of the default scene at 400 elements: {:.2} ms",
        solve * 1e3
    );
}

/// The per-element cost of each term at 10000 elements, num-dual against
/// the closed forms, per order.
fn per_element_costs(scene: &Scene) {
    println!("per-element cost [ns] at 10000 elements: num-dual -> closed form");
    let (mesh, u) = perturbed(scene, 10_000);
    let pat = HessianPattern::new(&mesh);
    let omega2 = scene.omega2().unwrap_or(10.0);
    let j = scene.j();
    for order in [Order::Full, Order::Gradient, Order::Value] {
        let rows = [
            (
                "drop surface",
                per_element(DropSurface, &mesh, &u, &pat, order),
            ),
            ("volume", per_element(Volume { j }, &mesh, &u, &pat, order)),
            (
                "gravity",
                per_element(Gravity { omega2, j }, &mesh, &u, &pat, order),
            ),
            (
                "membrane surface",
                per_element(
                    MembraneSurface {
                        gamma_wet: scene.gamma_wet(),
                        gamma_dry: scene.gamma_dry(),
                    },
                    &mesh,
                    &u,
                    &pat,
                    order,
                ),
            ),
            (
                "I2 strain",
                per_element(
                    I2Strain {
                        t0m: scene.mechanical_pretension(),
                    },
                    &mesh,
                    &u,
                    &pat,
                    order,
                ),
            ),
        ];
        for (name, (before, after)) in rows {
            println!(
                "  {order:?}\t{name:<17} {before:8.1} -> {after:6.1}  ({:.1}x)",
                before / after
            );
        }
    }
}

/// The sparse set-up's costs at N = 1e3 .. 1e6 elements, and their fitted
/// exponents.
fn sparse_setup(scene: &Scene) {
    let problem = Problem::new(scene);
    let sizes = [1_000usize, 10_000, 100_000, 1_000_000];
    let names = [
        "pattern, ordered sets",
        "pattern, counting",
        "symbolic, natural",
        "symbolic, AMD",
        "numeric, natural",
        "numeric, AMD",
        "assembly E+V, per term",
        "assembly E+V, fused",
    ];
    let mut times = vec![vec![]; names.len()];
    println!("\nsparse set-up [ms] (nnz(L) natural / AMD):");
    for &n in &sizes {
        let (mesh, u) = perturbed(scene, n);
        let budget = if n >= 1_000_000 { 0.0 } else { 0.5 };
        let pat = HessianPattern::new(&mesh);
        let e = problem.energy(&mesh, &u, &pat, Order::Full);
        let mut t = vec![
            best(budget, || btree_pattern::btree_pattern(&mesh)),
            best(budget, || HessianPattern::new(&mesh)),
            best(budget, || {
                Ldlt::analyze_with(&pat, Ordering::Natural).unwrap()
            }),
            best(budget, || Ldlt::analyze_with(&pat, Ordering::Amd).unwrap()),
        ];
        let mut fill = vec![];
        for ordering in [Ordering::Natural, Ordering::Amd] {
            let mut f = Ldlt::analyze_with(&pat, ordering).unwrap();
            fill.push(f.nnz_l());
            t.push(best(budget, || f.factor(&pat, &e.hess).unwrap()));
        }
        let mut asm = Assembly::new(&pat, Order::Full);
        t.push(best(budget, || {
            asm.reset(&pat, Order::Full);
            for term in problem.terms() {
                term.add_to(&mesh, &u, &pat, &mut asm);
            }
            problem.volume_term().add_to(&mesh, &u, &pat, &mut asm);
            asm.value
        }));
        t.push(best(budget, || {
            asm.reset(&pat, Order::Full);
            add_terms(problem.terms(), &mesh, &u, &pat, &mut asm);
            problem.volume_term().add_to(&mesh, &u, &pat, &mut asm);
            asm.value
        }));
        print!("  N = {n:>7}:");
        for x in &t {
            print!(" {:9.3}", x * 1e3);
        }
        println!("   nnz(A) {} nnz(L) {} / {}", pat.nnz(), fill[0], fill[1]);
        for (k, x) in t.into_iter().enumerate() {
            times[k].push(x);
        }
    }
    let ns: Vec<f64> = sizes.iter().map(|&n| n as f64).collect();
    println!("\nfitted exponent p (cost ~ N^p), N = 1e3 .. 1e6:");
    for (name, t) in names.iter().zip(&times) {
        println!(
            "  {name:<22} p = {:.2}   ({:.3} ms at 1e6)",
            exponent(&ns, t),
            t[t.len() - 1] * 1e3
        );
    }
}
