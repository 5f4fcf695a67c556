//! The counting construction of the Hessian pattern gives exactly the
//! ordered-set construction's pattern, slots and diagonal; natural and AMD
//! orderings give the same inertia and solutions.

#[path = "common/btree_pattern.rs"]
mod btree_pattern;

use elastocap_fe::internals::assembly::{Assembly, HessianPattern, Order};
use elastocap_fe::internals::initial_guess::cap_state;
use elastocap_fe::internals::linear::{Ldlt, Ordering};
use elastocap_fe::internals::mesh::{Layout, Mesh};
use elastocap_fe::Problem;
use elastocap_model::Scene;

fn mesh(elements: usize, kind: &str) -> (Scene, Mesh, Vec<f64>) {
    let scene = Scene::from_toml_str(&format!(
        "kind = \"{kind}\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[gravity]\nomega2 = 10\n"
    ))
    .unwrap();
    let (mesh, u, _) = cap_state(&scene, Layout::from_total(elements));
    (scene, mesh, u)
}

#[test]
fn counting_pattern_equals_ordered_set_pattern() {
    for (elements, kind) in [
        (30, "sessile"),
        (100, "pendent"),
        (401, "sessile"),
        (5000, "sessile"),
    ] {
        let (_, m, _) = mesh(elements, kind);
        let a = HessianPattern::new(&m);
        let b = btree_pattern::btree_pattern(&m);
        assert_eq!(a.n, b.n);
        assert_eq!(a.col_ptr, b.col_ptr, "{elements}");
        assert_eq!(a.row_idx, b.row_idx, "{elements}");
        assert_eq!(a.element_slots, b.element_slots, "{elements}");
        assert_eq!(a.diag, b.diag, "{elements}");
    }
}

/// W = Hess E - p Hess V at a perturbed state, shifted to be indefinite:
/// both orderings report the same inertia and solve to the same x.
#[test]
fn orderings_agree_on_inertia_and_solution() {
    let (scene, m, mut u) = mesh(400, "sessile");
    for (k, x) in u.iter_mut().enumerate() {
        *x += 1e-3 * (k as f64 * 0.7).sin();
    }
    let pat = HessianPattern::new(&m);
    let problem = Problem::new(&scene);
    let e = problem.energy(&m, &u, &pat, Order::Full);
    let v = problem.liquid_volume(&m, &u, &pat, Order::Full);
    let p = 2.0;
    for shift in [0.0, -0.5, -3.0] {
        let mut w: Vec<f64> = e.hess.iter().zip(&v.hess).map(|(a, b)| a - p * b).collect();
        for &d in &pat.diag {
            w[d as usize] += shift;
        }
        let x: Vec<f64> = (0..pat.n).map(|i| (i as f64 * 0.37).cos()).collect();
        let b = pat.sym_mul(&w, &x);
        let mut results = vec![];
        for ordering in [Ordering::Natural, Ordering::Amd] {
            let mut f = Ldlt::analyze_with(&pat, ordering).unwrap();
            assert_eq!(f.ordering(), ordering);
            let inertia = f.factor(&pat, &w).unwrap();
            let mut y = b.clone();
            f.solve(&mut y);
            let err = y
                .iter()
                .zip(&x)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            results.push((inertia, err, f.nnz_l()));
        }
        println!(
            "shift {shift}: natural {:?}, AMD {:?}",
            results[0], results[1]
        );
        assert_eq!(results[0].0, results[1].0);
        assert!(results[0].1 < 1e-8 && results[1].1 < 1e-8);
    }
    assert_eq!(Ldlt::analyze(&pat).unwrap().ordering(), Ordering::Natural);
}

/// Re-assembling into one Assembly in any order sequence gives the values
/// of fresh assemblies.
#[test]
fn reset_reuses_buffers() {
    let (scene, m, u) = mesh(100, "sessile");
    let pat = HessianPattern::new(&m);
    let problem = Problem::new(&scene);
    let mut a = Assembly::new(&pat, Order::Full);
    for order in [
        Order::Value,
        Order::Full,
        Order::Gradient,
        Order::Full,
        Order::Value,
    ] {
        a.reset(&pat, order);
        for t in problem.terms() {
            t.add_to(&m, &u, &pat, &mut a);
        }
        let fresh = problem.energy(&m, &u, &pat, order);
        assert_eq!(a.value, fresh.value);
        assert_eq!(a.grad, fresh.grad);
        assert_eq!(a.gross, fresh.gross);
        assert_eq!(a.hess, fresh.hess);
        assert!(a.hess.capacity() >= pat.nnz());
    }
}
