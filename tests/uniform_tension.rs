//! Test 5 of issue #2: the element-wise mechanical tension T^m = T0^m
//! lambda_s lambda_phi is uniform over the whole membrane up to the
//! discretization error, which shrinks under refinement; (3.15) likewise.

mod common;
use common::*;

#[test]
fn mechanical_tension_is_uniform_and_pretension_relation_holds() {
    for (kind, v) in [("sessile", 0.05), ("pendent", 0.0548)] {
        let s = scene_with(kind, v, 1.5, YOUNG75, Some(10.0));
        let meshes = [200, 400, 800];
        let reps: Vec<_> = meshes.iter().map(|&n| solve_n(&s, n).1).collect();
        let var: Vec<f64> = reps.iter().map(|r| r.tm_variation).collect();
        let pre: Vec<f64> = reps.iter().map(|r| r.pretension_residual).collect();
        let e = |v: &[f64]| v.iter().map(|x| format!("{x:.2e}")).collect::<Vec<_>>();
        println!(
            "{kind}: T^m variation {:?} (orders {:.2?}), (3.15) residual {:?} (orders {:.2?})",
            e(&var),
            orders(&var),
            e(&pre),
            orders(&pre)
        );
        assert!(
            var[1] < 1e-3,
            "{kind}: variation at the default mesh {}",
            var[1]
        );
        assert!(
            pre[1] < 1e-4,
            "{kind}: (3.15) at the default mesh {}",
            pre[1]
        );
        assert!(orders(&var).iter().all(|&o| o > 1.5), "{kind}: {var:?}");
        assert!(orders(&pre).iter().all(|&o| o > 1.5), "{kind}: {pre:?}");
    }
}
