//! Typed outcomes: one scene per no-equilibrium reason (the classification
//! rules the FE follows too), the spent budget, a stalled path, and the
//! report of a converged state. No outcome is told apart by its text.

use elastocap_model::{
    zero_gravity, Budget, FoldMechanism, NoEquilibrium, Parameter, Scene, SceneError, Status,
};
use elastocap_shoot::{pendent_max_volume, shoot, ShootError, ShootSettings, Stall};

fn scene(kind: &str, v: f64, t0: f64, surface: Option<&str>, omega2: Option<f64>) -> Scene {
    let mut t =
        format!("kind = \"{kind}\"\n[drop]\nvolume = {v:e}\n[membrane]\npretension = {t0:e}\n");
    if let Some(s) = surface {
        t.push_str(&format!("[surface]\n{s}\n"));
    }
    if let Some(w) = omega2 {
        t.push_str(&format!("[gravity]\nomega2 = {w:e}\n"));
    }
    Scene::from_toml_str(&t).unwrap()
}

const PAPER: Option<&str> = Some("gamma_sv = 0.5\nyoung_angle_deg = 75");
const FIG3: Option<&str> = Some("gamma_sv = 0.5\ngamma_sl = 0.5");
const BARE: Option<&str> = Some("gamma_sv = 0.0\ngamma_sl = 0.0");

/// The typed reason of a scene without equilibrium; its message is one line.
fn reason(sc: &Scene) -> NoEquilibrium {
    let e = shoot(sc, &ShootSettings::default()).unwrap_err();
    assert_eq!(e.status(), Some(Status::NoEquilibrium), "{e}");
    let m = e.to_string();
    assert!(!m.contains('\n') && !m.contains("NaN"), "{m}");
    e.reason().cloned().unwrap()
}

#[test]
fn a_pendent_drop_past_its_largest_volume_detaches() {
    let base = scene("pendent", 0.3, 1.5, PAPER, Some(10.0));
    let vmax = pendent_max_volume(&base, &ShootSettings::default())
        .unwrap()
        .volume;
    match reason(&base) {
        NoEquilibrium::Fold {
            parameter: Parameter::Volume,
            limit,
            requested,
            mechanism: FoldMechanism::Detaches,
            ..
        } => {
            // the same fold, located along two different paths
            assert!((limit - vmax).abs() < 1e-10, "{limit} vs {vmax}");
            assert_eq!(requested, 0.3);
        }
        r => panic!("{r:?}"),
    }
}

#[test]
fn a_sessile_drop_past_its_fold_sinks() {
    match reason(&scene("sessile", 0.5, 1.5, PAPER, Some(10.0))) {
        NoEquilibrium::Fold {
            parameter: Parameter::Volume,
            limit,
            mechanism: FoldMechanism::Sinks,
            ..
        } => assert!(limit > 0.3144 && limit < 0.3145, "{limit}"),
        r => panic!("{r:?}"),
    }
}

#[test]
fn switching_gravity_on_at_the_closing_edge_engulfs() {
    // T0 = 0.499 without surface energies: the small drop stretches the
    // membrane just past T^m = 0.5; gravity folds the branch at omega2 ~ 2.57
    match reason(&scene("sessile", 1e-3, 0.499, BARE, Some(10.0))) {
        NoEquilibrium::Fold {
            parameter: Parameter::Omega2,
            limit,
            requested,
            mechanism: FoldMechanism::Engulfs,
            ..
        } => {
            assert!(limit > 2.5 && limit < 2.6, "omega2_max {limit}");
            assert_eq!(requested, 10.0);
        }
        r => panic!("{r:?}"),
    }
}

#[test]
fn the_contact_circle_reaches_the_clamp() {
    // on the branch, with gravity (Fig 3 setting at T0 = 3)
    match reason(&scene("sessile", 2.0, 3.0, FIG3, Some(10.0))) {
        NoEquilibrium::ReachesClamp {
            parameter: Parameter::Volume,
            reached,
            requested,
            contact_radius,
        } => {
            assert!(reached > 1.75 && reached < 1.77, "{reached}");
            assert_eq!(requested, 2.0);
            assert!(contact_radius >= 0.98, "{contact_radius}");
        }
        r => panic!("{r:?}"),
    }
    // without gravity, from the closed form: the volume where a = 1
    let sc = scene("sessile", 5.0, 1.5, PAPER, None);
    match reason(&sc) {
        NoEquilibrium::ReachesClamp {
            parameter: Parameter::Volume,
            reached,
            contact_radius,
            ..
        } => {
            assert!(reached < 5.0 && contact_radius == 1.0);
            let below = zero_gravity::solve(&sc.with_volume(0.999 * reached).unwrap()).unwrap();
            assert!(below.contact_radius > 0.99, "{}", below.contact_radius);
            assert!(zero_gravity::solve(&sc.with_volume(1.001 * reached).unwrap()).is_err());
        }
        r => panic!("{r:?}"),
    }
}

#[test]
fn neumanns_triangle_cannot_close() {
    match reason(&scene("sessile", 1e-3, 0.45, BARE, None)) {
        NoEquilibrium::NeumannOpen { t_wm, t_dm } => {
            // the membrane at rest: T_wm = T_dm = T0 < 1/2
            assert!((t_wm - 0.45).abs() < 1e-15 && (t_dm - 0.45).abs() < 1e-15);
            assert!(t_wm + t_dm < 1.0);
        }
        r => panic!("{r:?}"),
    }
    // with gravity and surface energies (issue 8): T_wm + T_dm < 1
    match reason(&scene(
        "sessile",
        0.01,
        0.34,
        Some("gamma_sv = 0.0\ngamma_sl = 0.3"),
        Some(10.0),
    )) {
        NoEquilibrium::NeumannOpen { t_wm, t_dm } => assert!(t_wm + t_dm < 1.0),
        r => panic!("{r:?}"),
    }
}

#[test]
fn compression_and_complete_wetting_are_refused_by_the_model() {
    // a `Scene` cannot be in compression or completely wetting: the model
    // refuses the file with the typed physical reason
    let c = scene("sessile", 0.01, 1.5, PAPER, None).with_pretension(0.9);
    let e = c.unwrap_err();
    assert!(matches!(e, SceneError::Compression { .. }));
    assert!(matches!(
        e.no_equilibrium(),
        Some(NoEquilibrium::Compression { .. })
    ));
    let w = Scene::from_toml_str(
        "kind = \"sessile\"\n[drop]\nvolume = 0.01\n[membrane]\npretension = 3.0\n\
         [surface]\ngamma_sv = 1.2\ngamma_sl = 0.1\n",
    );
    assert!(matches!(
        w.unwrap_err().no_equilibrium(),
        Some(NoEquilibrium::CompleteWetting { .. })
    ));
}

#[test]
fn a_spent_budget_is_typed_and_final() {
    let s0 = Scene::default_scene();
    let st = ShootSettings::default();
    let capped = s0
        .with_budget(Budget {
            max_iterations: Some(20),
            ..s0.budget()
        })
        .unwrap();
    let e = shoot(&capped, &st).unwrap_err();
    assert!(
        matches!(e, ShootError::NoConvergence { iterations: 20, .. }),
        "{e:?}"
    );
    assert_eq!(e.status(), Some(Status::MaxIterations));
    assert!(e.budget_spent());
    let m = e.to_string();
    assert!(m.contains("[solver] max_iterations") && m.contains("[solver] time_limit_s"));
    for knob in ["max_newton", "newton_tol", "rtol"] {
        assert!(!m.contains(knob), "{m}");
    }
    // a scene whose first path fails (a fold in omega2) would try others:
    // not once the budget is spent
    let hard = scene("sessile", 1e-3, 0.499, BARE, Some(10.0));
    let used = |n| {
        let s = hard
            .with_budget(Budget {
                max_iterations: Some(n),
                ..hard.budget()
            })
            .unwrap();
        shoot(&s, &st).unwrap_err()
    };
    assert!(matches!(
        used(30),
        ShootError::NoConvergence { iterations: 30, .. }
    ));
    let timed = s0
        .with_budget(Budget {
            time_limit_s: Some(1e-9),
            ..s0.budget()
        })
        .unwrap();
    let e = shoot(&timed, &st).unwrap_err();
    assert!(
        matches!(e, ShootError::TimeLimit { seconds } if seconds == 1e-9),
        "{e:?}"
    );
    assert_eq!(e.status(), Some(Status::TimeLimit));
    assert!(e.to_string().contains("[solver] time_limit_s"));
}

#[test]
fn a_path_without_a_physical_reason_stalls() {
    let st = ShootSettings {
        max_continuation_steps: 2,
        ..ShootSettings::default()
    };
    let e = shoot(&Scene::default_scene(), &st).unwrap_err();
    match &e {
        ShootError::Stalled {
            parameter: Some(Parameter::Omega2),
            stall: Stall::Steps { steps: 2 },
            requested,
            ..
        } => assert_eq!(*requested, 10.0),
        e => panic!("{e:?}"),
    }
    assert_eq!(e.status(), Some(Status::ContinuationStalled));
    let m = e.to_string();
    assert!(
        !m.contains('\n') && m.contains("[solver] max_iterations"),
        "{m}"
    );
}

#[test]
fn a_converged_report_is_honest() {
    let st = ShootSettings::default();
    for sc in [
        Scene::default_scene(),
        scene("pendent", 0.0548, 1.5, PAPER, Some(10.0)),
        scene("sessile", 0.05, 1.5, PAPER, None),
    ] {
        let r = shoot(&sc, &st).unwrap();
        assert_eq!(r.status, Status::Converged);
        assert!(r.reason.is_none() && r.checks_failed.is_empty());
        assert!(r.stable && r.kkt_negative_eigenvalues.is_none() && r.elements.is_none());
        assert!(r.solve_ms > 0.0);
        let e = r.errors.as_ref().unwrap();
        for q in elastocap_model::Quantity::ESTIMATED.map(elastocap_model::Quantity::name) {
            let x = e.of(q);
            assert!(x.is_finite() && x >= 0.0, "{q}: {x}");
        }
        assert!(
            e.method.starts_with("shooting, rtol 1e-12 vs"),
            "{}",
            e.method
        );
        // the angles are good to well below 1e-10 rad at the default tolerance
        assert!(e.angle_error_rad() < 1e-10, "{}", e.angle_error_rad());
        if sc.omega2().is_none() {
            // apex height: the closed form's, signed (z up)
            let z = zero_gravity::solve(&sc).unwrap();
            assert!((r.apex_height - z.apex_height).abs() < 1e-9);
        } else {
            assert!(sc.j() * r.apex_height > 0.0, "{}", r.apex_height);
        }
    }
}
