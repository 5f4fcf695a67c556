//! Issue 7: the public path follower — pseudo-arclength through the fold of
//! the paper's pendent drop (T0 = 1.5, gamma_sv = 0.5, Young 75 deg,
//! omega^2 = 10) and back along the far branch, with the stability of every
//! point from its KKT inertia.

mod common;
use common::*;
use elastocap_fe::path::PathRequest;
use elastocap_fe::{Settings, Solver};
use elastocap_model::Parameter;

#[test]
fn the_pendent_fold_is_passed_and_the_far_branch_followed() {
    let s = scene_with("pendent", 0.1, 1.5, YOUNG75, Some(10.0))
        .with_elements(200)
        .unwrap();
    let values: Vec<f64> = (0..13).map(|k| 0.1 + 0.004 * k as f64).collect();
    let mut solver = Solver::new(Settings::default()).unwrap();
    let path = solver
        .follow(
            &s,
            &PathRequest {
                parameter: Parameter::Volume,
                values: values.clone(),
                log: false,
                through_folds: true,
            },
        )
        .unwrap();
    let vmax = elastocap_shoot::pendent_max_volume(&s, &Default::default())
        .unwrap()
        .volume;
    assert_eq!(path.folds.len(), 1, "{:?}", path.folds);
    let fold = &path.folds[0];
    println!("fold at V = {:.6} (shooting V_max {vmax:.6})", fold.value);
    assert!((fold.value - vmax).abs() < 1e-3 * vmax);
    // the stability changes at the fold, as found: a minimum before, a saddle after
    assert_eq!(
        (fold.stable_before, fold.stable_after),
        (Some(true), Some(false))
    );
    // the turning point itself is reported: its volume is V_max, its state an equilibrium
    let at = fold.solution.as_ref().expect("the fold's state");
    // (at the fold the fixed-volume problem is singular: an equilibrium the
    // mesh need not resolve)
    assert!(at.equilibrium(), "fold state: {}", at.status());
    let rep = elastocap_fe::report::report(at);
    assert!((rep.volume - fold.value).abs() < 1e-9 * fold.value);
    println!(
        "at the fold: theta_d {:.4} deg, KKT negative eigenvalues {}",
        rep.theta_d_deg,
        at.info().kkt_inertia().negative
    );
    let mut far = 0;
    let mut crossed = false;
    for q in &path.points {
        let sol = q.solution.as_ref().expect("every point of the path solved");
        // every point an equilibrium of the path's one mesh (near the fold
        // the 200 elements need not resolve it)
        assert!(sol.equilibrium(), "V = {}: {}", q.value, sol.status());
        let neg = sol.info().kkt_inertia().negative;
        println!(
            "V = {:.4}: stable {}, KKT negative eigenvalues {neg}, past fold {}",
            q.value,
            sol.info().stable(),
            q.past_fold
        );
        if q.past_fold {
            crossed = true;
            far += 1;
            assert!(q.value < fold.value);
            assert!(
                !sol.info().stable() && neg == 2,
                "the far branch is unstable"
            );
        } else {
            assert!(!crossed, "the near branch comes first");
            assert!(
                sol.info().stable() && neg == 1,
                "the near branch is the minimum"
            );
        }
    }
    assert!(far >= 3, "back along the far branch: {far} points");
    assert_eq!(solver.symbolic_analyses(), 1);
}
