//! Issue 8: every outcome honest — no "converged" without an equilibrium,
//! the typed physical reason for every refusal (the same from both
//! solvers), an error estimate on every number.

mod common;
use common::*;
use elastocap_fe::Status;
use elastocap_model::{NoEquilibrium, Scene};

fn scene_of(kind: &str, v: f64, t: f64, surface: &str, omega2: Option<f64>) -> Scene {
    scene_with(kind, v, t, surface, omega2)
}

fn young(g: f64, y: f64) -> String {
    format!("[surface]\ngamma_sv = {g}\nyoung_angle_deg = {y}\n")
}

/// The scenes the issue lists: both solvers agree on each.
#[test]
fn the_issue_scenes_get_the_same_outcome_from_both_solvers() {
    let cases = [
        // a fold (V_max ~ 0.0218)
        scene_of("sessile", 0.05, 1.5, &young(0.5, 75.0), Some(50.0)),
        // the drop reaches the clamp
        scene_of("sessile", 0.2, 5.0, &young(1.0, 10.0), None),
        // Neumann's triangle open
        scene_of(
            "sessile",
            0.01,
            0.34,
            "[surface]\ngamma_sv = 0\ngamma_sl = 0.3\n",
            Some(10.0),
        ),
        // the clamp again, on a nearly rigid membrane
        scene_of("sessile", 2.0, 1e6, &young(0.5, 75.0), None),
        // a false refusal on main ("Neumann cannot close" at T ~ 1e5)
        scene_of("sessile", 1e-4, 1e5, &young(0.5, 175.0), Some(10.0)),
        // verify failed correct results on main
        scene_of("sessile", 0.25, 1.5, &young(0.5, 75.0), Some(10.0)),
        scene_of("sessile", 0.28168, 1.5, &young(0.5, 75.0), Some(10.0)),
        scene_of(
            "sessile",
            0.05,
            1.0,
            "[surface]\ngamma_sv = 0\ngamma_sl = 0.75\n",
            Some(10.0),
        ),
    ];
    for s in &cases {
        let r = solvers_agree(s);
        println!("{s:?}: {r:?}");
        // the Young angle 175 deg scene converges (not refused) but is
        // under-resolved at 400 elements: its estimates are checked below
        if s.surface().unwrap().young_angle_deg == Some(175.0) {
            let (sol, rep) = elastocap_fe::solve(s).unwrap();
            assert!(sol.converged(), "no false refusal: {}", sol.status());
            let sh = elastocap_shoot::shoot(s, &Default::default()).unwrap();
            let d = (rep.theta_d_deg - sh.theta_d_deg).abs();
            assert!(
                d < 3.0 * rep.error_of(elastocap_model::Quantity::ThetaD),
                "theta_d {d} vs estimate"
            );
            continue;
        }
        assert!(r.is_ok(), "{s:?}: {r:?}");
    }
}

/// Issue item 1: a state the continuation did not carry to the requested
/// volume is never reported as converged.
#[test]
fn an_unreached_volume_is_never_converged() {
    let s = scene_of("pendent", 0.001, 1e5, &young(0.5, 175.0), Some(10.0));
    let (sol, rep) = elastocap_fe::solve(&s).unwrap();
    assert!(!sol.converged(), "{}", sol.status());
    assert_ne!(rep.status, Status::Converged);
    if let Some(c) = &sol.info().continuation() {
        assert!(c.reached_volume < 0.001);
    }
    // a spent time budget is a status, not an equilibrium (a volume below
    // this drop's V_max = 0.03204, so that the only other answer would be
    // the equilibrium itself: at V = 0.05 a coarse level's walk may reach
    // the fold before the budget is spent, which made the outcome depend
    // on the machine's speed)
    let s = scene_of("pendent", 0.02, 3.0, &young(0.5, 120.0), Some(10.0))
        .with_elements(20_000)
        .unwrap()
        .with_budget(elastocap_model::Budget {
            max_iterations: None,
            time_limit_s: Some(0.05),
        })
        .unwrap();
    let (sol, _) = elastocap_fe::solve(&s).unwrap();
    assert_eq!(sol.status(), Status::TimeLimit);
    // past the fold under the same budget: the budget's outcome, or the
    // fold with its estimate; never a coarse level's fold without one
    // (V_max 0.03209 was reported so, the resolved 0.0320400 +- 2.1e-6)
    let s = scene_of("pendent", 0.05, 3.0, &young(0.5, 120.0), Some(10.0))
        .with_elements(20_000)
        .unwrap()
        .with_budget(elastocap_model::Budget {
            max_iterations: None,
            time_limit_s: Some(0.05),
        })
        .unwrap();
    let (sol, _) = elastocap_fe::solve(&s).unwrap();
    match (&sol.status(), &sol.outcome().reason()) {
        (Status::TimeLimit, None) => {}
        (Status::NoEquilibrium, Some(NoEquilibrium::Fold { limit_error, .. })) => {
            assert!(limit_error.is_some(), "a fold without its estimate")
        }
        other => panic!("{other:?}"),
    }
}

/// Issue item 2: exact Young angles are accepted (gamma_sl exactly 0).
#[test]
fn exact_young_angles_are_accepted() {
    for (g, y) in [(0.0, 90.0), (0.5, 60.0)] {
        let s = scene_of("sessile", 0.05, 5.0, &young(g, y), Some(10.0));
        assert_eq!(s.gamma_sl(), 0.0, "gamma_sv = {g}, Young {y}");
        let (sol, _) = elastocap_fe::solve(&s).unwrap();
        assert!(sol.converged());
    }
}

/// Issue item 4: T_wm ~ T_dm ~ 1e5 closes Neumann's triangle.
#[test]
fn large_tensions_close_the_triangle() {
    for t in [1e5, 1e6] {
        let s = scene_of("sessile", 1e-4, t, &young(0.5, 175.0), Some(10.0));
        let (sol, _) = elastocap_fe::solve(&s).unwrap();
        assert!(
            !matches!(
                sol.outcome().reason(),
                Some(NoEquilibrium::NeumannOpen { .. })
            ),
            "T0 = {t}: {:?}",
            sol.outcome().reason()
        );
        assert!(sol.converged(), "T0 = {t}: {}", sol.status());
    }
}

/// Every converged report carries an error estimate of every quantity, and
/// the estimate bounds the error against the shooting solution.
#[test]
fn every_number_has_an_error_estimate() {
    let s = Scene::default_scene();
    let (_, rep) = elastocap_fe::solve(&s).unwrap();
    let e = rep.errors.as_ref().expect("errors");
    assert!(e.asymptotic);
    for q in elastocap_model::Quantity::ESTIMATED.map(elastocap_model::Quantity::name) {
        let v = e.of(q);
        assert!(v.is_finite() && v > 0.0, "{q}: {v}");
    }
    let sh = elastocap_shoot::shoot(&s, &Default::default()).unwrap();
    for q in ["theta_d_deg", "theta_wm_deg", "t_wm", "contact_radius"] {
        let d = (rep.quantity(q).unwrap() - sh.quantity(q).unwrap()).abs();
        let est = e.of(q);
        assert!(
            d < 3.0 * est && d > est / 3.0,
            "{q}: error {d:.2e}, estimate {est:.2e}"
        );
    }
}

/// `[mesh] tolerance` refines until the estimated angle error is below it.
#[test]
fn a_tolerance_is_met() {
    let s = Scene::default_scene().with_tolerance(Some(1e-7)).unwrap();
    let (sol, rep) = elastocap_fe::solve(&s).unwrap();
    assert!(sol.converged());
    let est = rep.errors.as_ref().unwrap().angle_error_rad();
    assert!(est <= 1e-7, "{est}");
    let sh = elastocap_shoot::shoot(&s, &Default::default()).unwrap();
    let true_err = (rep.theta_d_deg - sh.theta_d_deg).abs().to_radians();
    println!(
        "{} elements: estimate {est:.2e}, true {true_err:.2e}",
        sol.elements()
    );
    assert!(true_err <= 3e-7, "{true_err}");
}

/// The seeded random grid of the issue, each scene solved as a user solves
/// it (no element count: the solve refines by itself until resolved): both
/// solvers agree on every scene.
#[test]
fn the_random_grid_agrees() {
    let grid = random_grid(20261213, 250, None);
    let bad = disagreements(&grid);
    assert!(
        bad.is_empty(),
        "{} of {}:\n{}",
        bad.len(),
        grid.len(),
        bad.join("\n")
    );
}

/// The same grid with a second seed, and at a given 400 elements (run with
/// --ignored; about two minutes in release): every scene agrees, or the FE
/// says that 400 elements do not resolve it.
#[test]
#[ignore]
fn the_random_grid_agrees_at_the_default_mesh() {
    let bad = disagreements(&random_grid(7, 250, None));
    assert!(bad.is_empty(), "seed 7: {}", bad.join("\n"));
    let grid = random_grid(20261213, 250, Some(400));
    let bad: Vec<String> = disagreements(&grid)
        .into_iter()
        .filter(|e| !e.contains("FE: not resolved"))
        .collect();
    assert!(bad.is_empty(), "400 elements: {}", bad.join("\n"));
}

/// A file of ../shared/repro (issue 18), or the same scene written here.
fn repro(text: &str) -> Scene {
    scene(text)
}

const T1E6: &str = "kind = \"pendent\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1000000.0\n[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 90\n[gravity]\nomega2 = 10\n";

/// Issue 18 item 2: at T0 = 1e6 the membrane's forces (~1e6) hid the drop's
/// residual from the globally scaled KKT test, and theta_d was reported
/// `converged` 4.8 times its estimate away from the truth (89.999410 +-
/// 1.2e-4 against 89.9999887). Each component's residual is now measured
/// against its own forces.
#[test]
fn a_pretension_of_a_million_converges_to_the_truth_within_its_estimate() {
    let s = repro(T1E6);
    let (sol, rep) = elastocap_fe::solve(&s).unwrap();
    assert!(
        sol.converged(),
        "{} {:?}",
        sol.status(),
        sol.outcome().not_resolved()
    );
    let e = rep.errors.as_ref().unwrap();
    assert!(e.asymptotic, "converged means resolved");
    let sh = elastocap_shoot::shoot(&s, &Default::default()).unwrap();
    for q in ["theta_d_deg", "contact_radius", "apex_height"] {
        let d = (rep.quantity(q).unwrap() - sh.quantity(q).unwrap()).abs();
        assert!(
            d <= 3.0 * e.of(q),
            "{q}: error {d:.3e}, estimate {:.3e}",
            e.of(q)
        );
    }
}

/// Converged means resolved: no converged state without two observed
/// orders in the band for every quantity (the default scene), and a mesh
/// too coarse for four nested levels is `not resolved`, with the element
/// count, the orders and what to change — never converged.
#[test]
fn a_given_mesh_too_coarse_to_resolve_the_state_is_not_resolved() {
    let s = Scene::default_scene();
    let (sol, rep) = elastocap_fe::solve(&s).unwrap();
    let e = rep.errors.as_ref().unwrap();
    assert!(sol.converged() && e.asymptotic);
    assert_eq!(e.method, "richardson 400/300/200/100 elements");
    for (q, orders) in &e.orders {
        assert_eq!(orders.len(), 2, "{q}: two observed orders");
        assert!(e.algebraic[q] > 0.0 && e.algebraic[q] < e.of(q), "{q}");
    }
    // 48 elements: levels 48/36/27/24, far from asymptotic
    let coarse = s.with_elements(48).unwrap();
    let (sol, rep) = elastocap_fe::solve(&coarse).unwrap();
    assert_eq!(sol.status(), Status::NotResolved);
    assert_eq!(rep.status, Status::NotResolved);
    assert!(sol.equilibrium() && !sol.converged());
    assert!(!rep.errors.as_ref().unwrap().asymptotic);
    let n = rep.not_resolved.as_ref().expect("what is not resolved");
    assert_eq!(n.elements, 48);
    assert_eq!(n.suggested_elements, Some(96));
    assert_eq!(n.cause, elastocap_model::Unresolved::GivenMesh);
    assert!(!n.quantities.is_empty());
    let text = n.to_string();
    assert!(text.contains("--elements 96"), "{text}");
}

/// Issue 18 item 1: a pendent drop above its fold (shooting's V_max
/// 1.6113e-4) was `converged` at 400 to 3200 elements with theta_d moving
/// 169.39 -> 167.94 and an observed order of 0.28 while the contact radius
/// said +- 1e-9. Such a state is never converged, at any given mesh.
#[test]
fn an_obtuse_pendent_drop_above_its_fold_is_never_converged() {
    let s = repro("kind = \"pendent\"\n[drop]\nvolume = 1.9e-4\n[membrane]\npretension = 100000\n[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 170\n[gravity]\nomega2 = 10\n");
    for n in [400, 1600] {
        let (sol, rep) = elastocap_fe::solve(&s.with_elements(n).unwrap()).unwrap();
        assert!(
            !sol.converged(),
            "{n}: {} theta_d {}",
            sol.status(),
            rep.theta_d_deg
        );
    }
}

/// Issue 18 items 1 and 4 (`../shared/repro/pend170_*`): just above the
/// fold (V 1.65e-4, shooting's V_max 1.6113e-4) and far above it (V 2e-3)
/// the drop's residual was measured against the membrane's forces (T0 =
/// 1e5): Newton stopped on spurious states past the fold (`converged`,
/// theta_d 169.83 +- 1.1 with one more correction moving it by 0.12 deg)
/// or the walk stalled. Both now name the fold, one V_max within its
/// estimate of the shooting's, whatever V is requested; no given mesh
/// calls the state above it converged.
#[test]
fn an_obtuse_pendent_drop_past_its_fold_names_one_v_max() {
    let text = |v: f64| {
        format!(
            "kind = \"pendent\"\n[drop]\nvolume = {v:e}\n[membrane]\npretension = 100000\n\
             [surface]\ngamma_sv = 0.5\nyoung_angle_deg = 170\n[gravity]\nomega2 = 10\n"
        )
    };
    let shooting = match elastocap_shoot::shoot(&repro(&text(1.65e-4)), &Default::default()) {
        Err(e) => match e.reason() {
            Some(NoEquilibrium::Fold { limit, .. }) => *limit,
            r => panic!("shooting: {r:?}"),
        },
        Ok(_) => panic!("the shooting finds no equilibrium above V_max"),
    };
    assert!((shooting - 1.6113e-4).abs() < 1e-8, "{shooting:e}");
    let mut limits = Vec::new();
    for v in [1.65e-4, 2e-3] {
        let (sol, _) = elastocap_fe::solve(&repro(&text(v))).unwrap();
        match sol.outcome().reason().cloned() {
            Some(NoEquilibrium::Fold {
                limit,
                limit_error: Some(e),
                ..
            }) => {
                assert!((limit - shooting).abs() <= e, "V {v:e}: {limit:e} +- {e:e}");
                limits.push(limit);
            }
            r => panic!("V {v:e}: {} {r:?}", sol.status()),
        }
    }
    assert!(
        (limits[0] - limits[1]).abs() < 1e-3 * shooting,
        "{limits:?}"
    );
    for n in [400, 1600] {
        let s = repro(&text(1.65e-4)).with_elements(n).unwrap();
        let (sol, rep) = elastocap_fe::solve(&s).unwrap();
        assert!(
            !sol.converged(),
            "{n}: {} {}",
            sol.status(),
            rep.theta_d_deg
        );
    }
}

/// Who refines: a plain solve (no element count) refines by itself until
/// the state is resolved, or refuses it when its budget runs out; the same
/// scene at a given count is solved there and nothing else. Scenes whose
/// 400-element state is not resolved (measured on the random grid, and a
/// membrane near compression).
#[test]
fn a_plain_solve_refines_until_resolved_and_a_given_mesh_is_kept() {
    let candidates = [
        scene_of("pendent", 0.0001, 1.05, &young(0.0, 160.0), Some(30.0)),
        scene_of("pendent", 0.05, 1.05, &young(0.5, 120.0), Some(1.0)),
        scene_of("sessile", 0.05, 1.000001, &young(0.5, 75.0), Some(10.0)),
        // contact-line orders 1.1 up to 1600 elements, resolved at 6400
        scene_of("sessile", 0.01, 2.0, &young(0.5, 179.9), Some(10.0)),
    ];
    let mut refined = 0;
    for s in &candidates {
        let (given, _) = elastocap_fe::solve(&s.with_elements(400).unwrap()).unwrap();
        assert_eq!(given.elements(), 400);
        let (plain, rep) = elastocap_fe::solve(s).unwrap();
        println!(
            "{} -> {} at {}",
            given.status(),
            plain.status(),
            plain.elements()
        );
        if given.status() != Status::NotResolved {
            continue;
        }
        refined += 1;
        assert!(plain.elements() > 400, "{}", plain.elements());
        if plain.status() == Status::NotResolved {
            let n = plain.outcome().not_resolved().unwrap();
            assert_eq!(n.cause, elastocap_model::Unresolved::RefinementBudget);
            assert_eq!(n.suggested_elements, None);
            continue;
        }
        assert!(
            plain.converged(),
            "{} {:?}",
            plain.status(),
            plain.outcome().not_resolved()
        );
        assert!(rep.errors.as_ref().unwrap().asymptotic);
        let sh = elastocap_shoot::shoot(s, &Default::default()).unwrap();
        for q in ["theta_d_deg", "theta_wm_deg", "contact_radius", "t_wm"] {
            let d = (rep.quantity(q).unwrap() - sh.quantity(q).unwrap()).abs();
            assert!(
                d <= 3.0 * rep.error_of(q.parse().unwrap()) + 3.0 * sh.error_of(q.parse().unwrap()),
                "{q}: {d:.2e}"
            );
        }
    }
    assert!(refined > 0, "none of the candidates needed refinement");
}

/// The algebraic part of every estimate is the state's own: one more Newton
/// correction's effect on each quantity. A state stopped at a loose Newton
/// tolerance has a large algebraic part, and it is sharp: within a factor
/// 10 of the true algebraic error (the difference to the state at a tight
/// tolerance on the same mesh).
#[test]
fn the_floor_of_an_estimate_is_the_remaining_residual_s_effect() {
    use elastocap_fe::{Settings, Solver};
    let s = Scene::default_scene();
    let solve = |tol: f64| {
        let mut solver = Solver::new(Settings::default().with_tolerance(tol)).unwrap();
        let sol = solver.solve(&s).unwrap();
        let rep = elastocap_fe::report::report(&sol);
        (sol, rep)
    };
    let (tight_sol, tight) = solve(1e-12);
    assert!(tight_sol.equilibrium());
    let mut seen = 0;
    for tol in [1e-5, 1e-6] {
        let (sol, loose) = solve(tol);
        if !sol.equilibrium() {
            continue;
        }
        let e = loose.errors.as_ref().unwrap();
        for q in ["theta_d_deg", "contact_radius", "t_wm", "apex_height"] {
            let truth = (loose.quantity(q).unwrap() - tight.quantity(q).unwrap()).abs();
            let floor = e.algebraic[q];
            if truth > 1e-12 * tight.quantity(q).unwrap().abs().max(1.0) {
                seen += 1;
                assert!(
                    floor > truth / 10.0 && floor < 10.0 * truth,
                    "tolerance {tol:e}, {q}: floor {floor:.3e}, algebraic error {truth:.3e}"
                );
            }
            assert!(e.of(q) >= floor);
        }
    }
    assert!(seen > 0, "no loose state had an algebraic error to compare");
}

/// Issue 18 item 6 and ../shared/repro/heldout18.toml: with `--tolerance
/// 1e-6` theta_d was 4.3 times its estimate away from the truth (the
/// extrapolated values crossed zero between the coarser levels, an order
/// the four meshes did not see). Fast version of the calibration grid:
/// every quantity within 3 times its estimate of the shooting answer, and
/// the estimates not uselessly large (median estimate / error <= 10).
#[test]
fn solves_to_a_tolerance_are_within_three_times_their_estimates() {
    let heldout = scene(
        "kind = \"sessile\"\n[drop]\nvolume = 0.023069458182036637\n[membrane]\npretension = 2.876113318761531\n[surface]\ngamma_sv = 0.1416713345902128\nyoung_angle_deg = 108.9470996726294\n[gravity]\nomega2 = 30.0\n",
    );
    let (worst, _) = calibration(&[("heldout18".to_string(), heldout)], 1e-6);
    assert!(worst <= 3.0, "heldout18: error / estimate {worst:.2}");
    let (ratios, median) = calibration_ratios(&random_grid(31, 12, None), 1e-6);
    let over = ratios.iter().filter(|&&r| r > 3.0).count();
    assert!(
        over as f64 <= 0.01 * ratios.len() as f64,
        "{over} of {}",
        ratios.len()
    );
    assert!(median <= 10.0, "median estimate / error {median:.2}");
}

/// The calibration over a seeded grid (run with --ignored, about two
/// minutes in release): `--tolerance` 1e-6 and 1e-7 rad, every quantity of
/// every converged scene against the shooting solver; >= 99% within 3
/// times the estimate, median estimate / error <= 10.
#[test]
#[ignore]
fn the_tolerance_calibration_grid() {
    for tol in [1e-6, 1e-7] {
        let grid = random_grid(20261213, 60, None);
        let (ratios, median) = calibration_ratios(&grid, tol);
        let over = ratios.iter().filter(|&&r| r > 3.0).count();
        println!(
            "tolerance {tol:e}: {} samples, {over} above 3, median estimate / error {median:.2}",
            ratios.len()
        );
        assert!(
            over as f64 <= 0.01 * ratios.len() as f64,
            "{over} of {}",
            ratios.len()
        );
        assert!(median <= 10.0, "{median}");
    }
}

/// The largest error / estimate and the median estimate / error.
fn calibration(scenes: &[(String, Scene)], tol: f64) -> (f64, f64) {
    let (ratios, median) = calibration_ratios(scenes, tol);
    (ratios.iter().copied().fold(0.0, f64::max), median)
}

/// error / estimate of every quantity of every converged solve of
/// `scenes` to the angle tolerance `tol`, and the median estimate / error
/// over the errors well above the shooting's own.
fn calibration_ratios(scenes: &[(String, Scene)], tol: f64) -> (Vec<f64>, f64) {
    let mut ratios = Vec::new();
    let mut over = Vec::new();
    for (label, s) in scenes {
        let s = s.with_tolerance(Some(tol)).unwrap();
        let (sol, rep) = elastocap_fe::solve(&s).unwrap();
        let Ok(sh) = elastocap_shoot::shoot(&s, &Default::default()) else {
            continue;
        };
        if !sol.converged() {
            continue;
        }
        for q in elastocap_model::Quantity::ESTIMATED.map(elastocap_model::Quantity::name) {
            let (a, b) = (rep.quantity(q).unwrap(), sh.quantity(q).unwrap());
            if !(a.is_finite() && b.is_finite()) {
                continue;
            }
            let (err, est, e_sh) = (
                (a - b).abs(),
                rep.error_of(q.parse().unwrap()),
                sh.error_of(q.parse().unwrap()),
            );
            let r = (err - e_sh).max(0.0) / est;
            if r > 3.0 {
                println!("{label}: {q} error {err:.3e} estimate {est:.3e}");
            }
            ratios.push(r);
            if err > 10.0 * e_sh {
                over.push(est / err);
            }
        }
    }
    over.sort_by(f64::total_cmp);
    let median = over.get(over.len() / 2).copied().unwrap_or(f64::NAN);
    (ratios, median)
}
