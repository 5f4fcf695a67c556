//! Issue 7: the library's public API — validated settings that no solve
//! changes, warm-started re-solves that keep one symbolic analysis and
//! equal cold solves, and path following through parameter values.

use elastocap_fe::path::PathRequest;
use elastocap_fe::{Request, Settings, SettingsError, Solver, Status};
use elastocap_model::{NoEquilibrium, Parameter, Scene};

fn scene(text: &str) -> Scene {
    Scene::from_toml_str(text).unwrap()
}

const PENDENT_TOO_LARGE: &str = "kind = \"pendent\"\n[drop]\nvolume = 0.3\n[membrane]\npretension = 1.5\n[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[gravity]\nomega2 = 10\n";

#[test]
fn settings_are_validated_with_typed_errors() {
    assert!(Solver::new(Settings::default()).is_ok());
    let e = Solver::new(Settings::default().with_tolerance(-1.0))
        .err()
        .unwrap();
    assert!(
        matches!(
            e,
            SettingsError::Invalid {
                field: "tolerance",
                ..
            }
        ),
        "{e}"
    );
    let mut s = Solver::new(Settings::default()).unwrap();
    assert!(s
        .update_settings(Settings::default().with_max_newton_iterations(0))
        .is_err());
    assert_eq!(
        s.settings(),
        &Settings::default(),
        "a refused update changes nothing"
    );
    let e = s
        .solve_request(&Request::new(&Scene::default_scene()).with_frozen_contact_reference(1.5))
        .err()
        .unwrap();
    assert!(e.to_string().contains("frozen_contact_reference"), "{e}");
}

/// On the old main a failed continuation left the per-run iteration cap at
/// 30 for every later solve on that solver.
#[test]
fn a_failed_continuation_leaves_the_settings_alone() {
    let mut solver = Solver::new(Settings::default()).unwrap();
    let sol = solver.solve(&scene(PENDENT_TOO_LARGE)).unwrap();
    assert_eq!(sol.status(), Status::NoEquilibrium);
    assert!(
        matches!(sol.outcome().reason(), Some(NoEquilibrium::Fold { .. })),
        "{:?}",
        sol.outcome().reason()
    );
    assert_eq!(solver.settings(), &Settings::default());
    assert_eq!(solver.settings().max_newton_iterations(), 200);
    // a Newton run that needs more than 30 iterations: plain Newton on the
    // pendent drop too large to hang (no equilibrium: it never converges)
    // runs 142 iterations before its line search fails, where the
    // continuation's cap of 30 would have stopped it (a tolerance below
    // the rounding floor no longer runs long: it is met at the floor,
    // tests/rounding_floor.rs)
    let plain = Settings::default()
        .with_inertia_correction(false)
        .with_continuation(false)
        .with_tolerance(1e-15);
    solver.update_settings(plain).unwrap();
    let pendent = scene(PENDENT_TOO_LARGE);
    let sol = solver
        .solve_request(&Request::new(&pendent).with_initial_angle_deg(125.0))
        .unwrap();
    assert!(
        sol.info().iterations() > 100,
        "the cap is 200, not 30: {} ({:?})",
        sol.info().iterations(),
        sol.status()
    );
}

#[test]
fn warm_started_volume_path_equals_cold_solves() {
    let scene = Scene::default_scene();
    let values: Vec<f64> = (0..50).map(|k| 0.01 + 0.002 * k as f64).collect();
    let mut solver = Solver::new(Settings::default()).unwrap();
    let path = solver
        .follow(
            &scene,
            &PathRequest {
                parameter: Parameter::Volume,
                values: values.clone(),
                log: false,
                through_folds: false,
            },
        )
        .unwrap();
    assert_eq!(
        solver.symbolic_analyses(),
        1,
        "one symbolic analysis for the whole path"
    );
    assert_eq!(path.points.len(), 50);
    let mut worst = 0.0f64;
    for (q, v) in path.points.iter().zip(&values) {
        assert_eq!(q.value, *v);
        let s = q.solution.as_ref().expect("every point solved");
        assert!(
            s.converged() && s.info().stable(),
            "V = {v}: {}",
            s.status()
        );
        let warm = elastocap_fe::report::report(s);
        let (_, cold) = elastocap_fe::solve(&scene.with_volume(*v).unwrap()).unwrap();
        for (a, b) in [
            (warm.theta_d_deg, cold.theta_d_deg),
            (warm.theta_wm_deg, cold.theta_wm_deg),
            (warm.theta_dm_deg, cold.theta_dm_deg),
        ] {
            worst = worst.max((a - b).abs().to_radians());
        }
    }
    println!("warm path vs cold solves: largest angle difference {worst:.2e} rad");
    assert!(worst < 1e-8, "{worst}");
}

#[test]
fn update_scene_warm_starts_and_keeps_the_factorization() {
    let scene = Scene::default_scene();
    let mut solver = Solver::new(Settings::default()).unwrap();
    let first = solver.solve(&scene).unwrap();
    let mut prev_iterations = first.info().iterations();
    for t0 in [1.6, 1.8, 2.0, 2.5] {
        let s = solver
            .update_scene(&scene.with_pretension(t0).unwrap())
            .unwrap();
        assert!(s.converged(), "{t0}: {}", s.status());
        assert!(
            s.estimate().errors().is_some(),
            "a warm result has its error estimate"
        );
        prev_iterations = prev_iterations.min(s.info().iterations());
    }
    assert_eq!(solver.symbolic_analyses(), 1);
    assert!(
        prev_iterations < first.info().iterations(),
        "warm starts are cheaper"
    );
}
