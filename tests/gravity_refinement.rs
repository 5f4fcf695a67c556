//! Test 3 of issue #2: with gravity (omega^2 = 10), the triple-point force
//! balance (2.27) and the stretch jump both vanish under refinement.

mod common;
use common::*;

#[test]
fn force_balance_and_stretch_jump_vanish_under_refinement() {
    for (kind, v) in [("sessile", 0.05), ("pendent", 0.0548)] {
        let s = scene_with(kind, v, 1.5, YOUNG75, Some(10.0));
        let meshes = [200, 400, 800, 1600];
        let reps: Vec<_> = meshes.iter().map(|&n| solve_n(&s, n).1).collect();
        assert!(reps[0].effects.iter().any(|e| e == "gravity"));
        let fb: Vec<f64> = reps.iter().map(|r| r.force_balance_residual).collect();
        let sj: Vec<f64> = reps.iter().map(|r| r.stretch_jump).collect();
        let (ofb, osj) = (orders(&fb), orders(&sj));
        println!(
            "{kind}: (2.27) residual {:?}, observed orders {ofb:.2?}",
            fb.iter().map(|x| format!("{x:.2e}")).collect::<Vec<_>>()
        );
        println!(
            "{kind}: stretch jump {:?}, observed orders {osj:.2?}",
            sj.iter().map(|x| format!("{x:.2e}")).collect::<Vec<_>>()
        );
        for r in &reps {
            assert!(r.stable, "{kind}: not a minimum");
        }
        assert!(fb[3] < 1e-6 && sj[3] < 1e-6, "{kind}: {fb:?} {sj:?}");
        assert!(
            ofb.iter().all(|&o| o > 1.6),
            "{kind}: (2.27) orders {ofb:?}"
        );
        assert!(
            osj.iter().all(|&o| o > 1.6),
            "{kind}: stretch-jump orders {osj:?}"
        );
    }
}
