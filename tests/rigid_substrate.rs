//! Issue 11, the rigid substrate (`[substrate] rigid = true`): the
//! classical sessile drop on a rigid plane and pendent drop under a rigid
//! plate, contact radius free, Young's law emerging from the minimization;
//! against the shooting crate's rigid-plane solver at Young angles 30, 90
//! and 150 deg, at 1e-6 relative accuracy at the default mesh (the
//! Richardson-extrapolated values with their own estimates), against the
//! spherical cap at order 2 without gravity, and as the T0 -> infinity
//! limit of the membrane scenes.

mod common;
use common::*;
use elastocap_model::{zero_gravity, Report, Scene};
use elastocap_shoot::{rigid_plane, ShootSettings};

fn rigid(kind: &str, volume: f64, young: f64, omega2: Option<f64>, elements: usize) -> Scene {
    let gravity = omega2.map_or(String::new(), |w| format!("[gravity]\nomega2 = {w}\n"));
    scene(&format!(
        "kind = \"{kind}\"\n[drop]\nvolume = {volume}\n[substrate]\nrigid = true\n[surface]\ngamma_sv = 1.0\nyoung_angle_deg = {young}\n{gravity}[mesh]\nelements = {elements}\n"
    ))
}

fn extrapolated(r: &Report, q: &str) -> (f64, f64) {
    let e = r.errors.as_ref().expect("an error estimate");
    (
        e.extrapolated.as_ref().expect("extrapolated values")[q],
        e.extrapolated_errors.as_ref().expect("their estimates")[q],
    )
}

/// Sessile and pendent drops at Young 30, 90, 150 deg with gravity, and the
/// shipped data/scenes/rigid.toml, at the default settings (400 elements):
/// the FE against `rigid_plane` (its own estimates ~1e-12): every `verify`
/// row within the error estimates, Young's law, the volume exact, and the
/// apex height and contact radius to 1e-6 relative in the report itself
/// (a rigid report gives the Richardson-extrapolated values, each inside
/// its own estimate).
#[test]
fn rigid_drops_match_the_shooting_at_young_30_90_150() {
    let st = ShootSettings::default();
    // (the 150 deg pendent drop detaches above V ~ 0.0042 at omega2 = 10)
    let mut scenes: Vec<(String, Scene)> = [
        ("sessile", 30.0, 0.05),
        ("sessile", 90.0, 0.05),
        ("sessile", 150.0, 0.05),
        ("pendent", 30.0, 0.05),
        ("pendent", 90.0, 0.05),
        ("pendent", 150.0, 0.002),
    ]
    .iter()
    .map(|&(kind, young, v)| {
        (
            format!("{kind} {young}"),
            rigid(kind, v, young, Some(10.0), 400),
        )
    })
    .collect();
    let shipped = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/scenes/rigid.toml");
    scenes.push((
        "rigid.toml".into(),
        Scene::from_file(std::path::Path::new(shipped)).unwrap(),
    ));
    for (name, s) in &scenes {
        assert_eq!(s.elements(), 400, "the default mesh");
        let (sol, fe) = solve_n(s, s.elements());
        let sh = rigid_plane(s, &st).unwrap();
        assert!(
            fe.status.converged() && fe.checks_failed.is_empty(),
            "{fe:?}"
        );
        assert_eq!(
            fe.effects,
            vec![
                "drop_surface",
                "substrate_surface",
                "gravity",
                "volume_constraint"
            ]
        );
        for row in elastocap_app::compare::compare(&fe, &sh) {
            assert!(row.pass, "{name}: {row:?}");
        }
        let e = fe.errors.as_ref().unwrap();
        assert!(e.asymptotic, "{name}: {e:?}");
        // Young's law emerges: theta_d = theta_Y within the FE's estimate
        let young = s.surface().unwrap().young_angle().to_degrees();
        assert!((fe.theta_d_deg - young).abs() <= 1.1 * e.of("theta_d_deg") + 1e-9);
        let mut worst: f64 = 0.0;
        for q in ["apex_height", "contact_radius"] {
            let y = sh.quantity(q).unwrap();
            let (x, ex) = extrapolated(&fe, q);
            let rel = (x - y).abs() / y.abs();
            assert!(
                rel < 1e-6 && (x - y).abs() <= ex,
                "{name} {q}: extrapolated {x} +- {ex:.1e} vs {y} ({rel:.1e})"
            );
            // the report's value is the extrapolated one, with its estimate
            assert!(fe.extrapolated, "{name}: a rigid report is extrapolated");
            let reported = fe.quantity(q).unwrap();
            assert!(
                (reported - x).abs() <= 1e-15 * x.abs() && e.of(q) == ex,
                "{name} {q}: reported {reported} +- {:.1e}",
                e.of(q)
            );
            worst = worst.max(rel);
        }
        // the volume constraint holds to round-off
        let v = s.volume();
        let vol: f64 = sol
            .problem()
            .volume_term()
            .element_values(sol.mesh(), sol.u())
            .iter()
            .sum();
        assert!((vol - v).abs() <= 1e-12 * v, "{vol} vs {v}");
        println!(
            "{name}: raw relative a {:.1e}, z_apex {:.1e}; extrapolated worst relative {worst:.1e}; observed order {:.3}; {} Newton iterations, {:.1} ms",
            (fe.contact_radius - sh.contact_radius).abs() / sh.contact_radius,
            (fe.apex_height - sh.apex_height).abs() / sh.apex_height.abs(),
            e.observed_order.unwrap(),
            fe.newton_iterations,
            fe.solve_ms
        );
        assert!(fe.contact_reference.is_nan() && fe.t_wm.is_nan() && fe.contact_line.is_none());
    }
}

/// Without gravity the drop is the spherical cap at the Young angle: apex
/// height, contact radius and apex curvature converge to the closed form at
/// order 2 +- 0.05 in the drop's element count (100 .. 800 drop elements;
/// the plane keeps 4 + 4), and at the default 400 elements the
/// extrapolated values are within 1e-6 relative and their own estimates.
#[test]
fn rigid_zero_gravity_drop_is_the_cap_at_order_two() {
    for (kind, young) in [("sessile", 60.0f64), ("pendent", 120.0)] {
        let th = young.to_radians();
        let a = (0.05 / (std::f64::consts::PI * zero_gravity::cap_volume_factor(th))).cbrt();
        let radius = a / th.sin();
        let h = if kind == "sessile" { 1.0 } else { -1.0 } * radius * (1.0 - th.cos());
        let exact = [
            ("apex_height", h),
            ("contact_radius", a),
            ("apex_curvature", 1.0 / radius),
        ];
        let mut errs = vec![Vec::new(); 3];
        for n_drop in [100, 200, 400, 800] {
            let (sol, _) = solve_n(&rigid(kind, 0.05, young, None, n_drop + 8), n_drop + 8);
            assert_eq!(sol.mesh().layout.n_drop, n_drop);
            // the discrete values themselves (a rigid report is extrapolated)
            assert!(sol.estimate().extrapolated());
            let r = elastocap_fe::report::discrete_report(&sol);
            for (k, (q, x)) in exact.iter().enumerate() {
                errs[k].push((r.quantity(q).unwrap() - x).abs() / x.abs());
            }
        }
        for (k, (q, _)) in exact.iter().enumerate() {
            let o = orders(&errs[k]);
            let shown: Vec<String> = errs[k].iter().map(|x| format!("{x:.2e}")).collect();
            println!("{kind} {young} {q}: relative error vs the cap {shown:?} (orders {o:.3?})");
            assert!(
                o.iter().all(|&o| (o - 2.0).abs() < 0.05),
                "{q}: {:?}",
                errs[k]
            );
        }
        let (_, r) = solve_n(&rigid(kind, 0.05, young, None, 400), 400);
        for (q, x) in exact {
            let (y, ey) = extrapolated(&r, q);
            println!("{kind} {young} {q}: extrapolated at 400 elements, relative error {:.1e} (estimate {:.1e})", (y - x).abs() / x.abs(), ey / x.abs());
            assert!(
                (y - x).abs() <= 1e-6 * x.abs() && (y - x).abs() <= ey,
                "{q}: {y} +- {ey:.1e} vs {x}"
            );
        }
    }
}

/// The rigid plane is the T0 -> infinity limit of every membrane scene:
/// the membrane's deflection, and so the difference of every quantity
/// from the rigid one, falls like 1/T0 (1e2, 1e3, 1e4: the rate); at 1e6
/// the difference (~1e-6 relative) is below the discretization error at
/// 400 elements, and the two agree within their error estimates.
#[test]
fn membranes_approach_the_rigid_plane_as_pretension_grows() {
    let text = |support: &str| {
        format!(
            "kind = \"sessile\"\n[drop]\nvolume = 0.05\n{support}[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[gravity]\nomega2 = 10\n"
        )
    };
    let (_, r) = solve_n(&scene(&text("[substrate]\nrigid = true\n")), 400);
    let qs = ["theta_d_deg", "contact_radius", "apex_height"];
    let mut d: Vec<Vec<f64>> = Vec::new();
    for t0 in [1e2, 1e3, 1e4, 1e6] {
        let (_, m) = solve_n(
            &scene(&text(&format!("[membrane]\npretension = {t0:e}\n"))),
            400,
        );
        // extrapolated values for the rate (their errors ~1e-7 sit below
        // the membrane effect up to T0 = 1e4), raw ones with estimates at 1e6
        let dq: Vec<f64> = qs
            .iter()
            .map(|q| {
                if t0 == 1e6 {
                    (m.quantity(q).unwrap() - r.quantity(q).unwrap()).abs()
                } else {
                    (extrapolated(&m, q).0 - extrapolated(&r, q).0).abs()
                }
            })
            .collect();
        println!(
            "T0 = {t0:e}: |membrane - rigid| theta_d {:.3e} deg, a {:.3e}, z_apex {:.3e}",
            dq[0], dq[1], dq[2]
        );
        if t0 == 1e6 {
            // the membrane effect continues at 1 / T0 from 1e4: a hundredth
            // of it, within the estimates (at 1e6 it is ~3e-5 deg in
            // theta_d, above the 400-element estimates of ~1e-5)
            let at_1e4 = d.last().expect("T0 = 1e4 first").clone();
            for (k, q) in qs.iter().enumerate() {
                let expected = at_1e4[k] / 100.0;
                let allowed = 3.0
                    * (m.error_of(q.parse().unwrap()) + r.error_of(q.parse().unwrap()))
                    + 0.2 * expected;
                assert!(
                    (dq[k] - expected).abs() <= allowed,
                    "T0 = 1e6 {q}: {} vs {expected} +- {allowed}",
                    dq[k]
                );
            }
        } else {
            d.push(dq);
        }
    }
    for (k, q) in qs.iter().enumerate() {
        let rates: Vec<f64> = d.windows(2).map(|w| (w[0][k] / w[1][k]).log10()).collect();
        println!("{q}: rate per decade of T0 {rates:.3?} (expected 1)");
        // (the contact radius moves least: at T0 = 1e4 its 2e-6 change
        // meets the extrapolation's floor, so only its first decade counts)
        let counted = if *q == "contact_radius" { 1 } else { 2 };
        assert!(
            rates[..counted].iter().all(|&x| (x - 1.0).abs() < 0.1),
            "{q}: {d:?}"
        );
    }
}

/// Issue 18 (7): a rigid plane has no pre-tension, so the continuation
/// line of a pendent drop past its fold names volumes only — in the table
/// and in the JSON (`../shared/repro/rigid_pend_big.toml`).
#[test]
fn a_rigid_continuation_line_has_no_nan_pretension() {
    let s = scene(
        "kind = \"pendent\"\n[drop]\nvolume = 2\n[substrate]\nrigid = true\n[surface]\n\
         gamma_sv = 0.5\nyoung_angle_deg = 100\n[gravity]\nomega2 = 10\n",
    );
    let (sol, rep) = elastocap_fe::solve(&s).unwrap();
    assert_eq!(sol.status(), elastocap_model::Status::NoEquilibrium);
    let c = sol
        .info()
        .continuation()
        .expect("continued from a smaller drop");
    let line = c.describe();
    println!("{line}");
    assert!(!line.contains("nan") && !line.contains("T0"), "{line}");
    assert!(line.contains("(target V = 2)"), "{line}");
    let json = elastocap_app::solve::report_json(&sol, &rep);
    assert_eq!(json["continuation"].as_str(), Some(line.as_str()));
    let why = elastocap_app::solve::why_not(&sol, &rep);
    assert!(!why.contains("nan"), "{why}");
}

/// The pendent drop of the test above past its fold for three requested
/// volumes (just past, 1.3x, 26x V_max): the FE's walk from small drops
/// locates the fold, the limit within 1e-4 of shooting's (0.0759040) and
/// within 3 of its estimates of the others, whatever volume was requested;
/// the reported state finite. (A rigid plane's walk is never remeshed:
/// its one-element coarse plane gave a degenerate grading on the finer
/// levels, and the walk stalled at a tiny drop with energy NaN.)
#[test]
fn a_rigid_pendent_fold_is_located_whatever_volume_was_requested() {
    let at = |v: f64| {
        scene(&format!(
            "kind = \"pendent\"\n[drop]\nvolume = {v}\n[substrate]\nrigid = true\n[surface]\n\
             gamma_sv = 0.5\nyoung_angle_deg = 100\n[gravity]\nomega2 = 10\n"
        ))
    };
    let v_max = match rigid_plane(&at(2.0), &ShootSettings::default()) {
        Err(e) => match e.reason() {
            Some(elastocap_model::NoEquilibrium::Fold { limit, .. }) => *limit,
            r => panic!("shooting: {r:?}"),
        },
        Ok(r) => panic!("shooting converged past the fold: V = {}", r.volume),
    };
    let mut limits = Vec::new();
    for v in [0.08, 0.1, 2.0] {
        let (sol, rep) = elastocap_fe::solve(&at(v)).unwrap();
        assert_eq!(
            sol.status(),
            elastocap_model::Status::NoEquilibrium,
            "V {v}"
        );
        let Some(elastocap_model::NoEquilibrium::Fold {
            limit,
            limit_error: Some(e),
            ..
        }) = sol.outcome().reason().cloned()
        else {
            panic!("V {v}: {:?}", sol.outcome().reason());
        };
        println!("V {v}: V_max {limit:.7} +- {e:.1e} (shooting {v_max:.7})");
        assert!((limit - v_max).abs() < 1e-4 * v_max, "{limit} vs {v_max}");
        assert!(
            sol.info().energy().is_finite() && rep.energy.is_finite(),
            "V {v}"
        );
        limits.push((limit, e));
    }
    for w in limits.windows(2) {
        let ((l0, e0), (l1, e1)) = (w[0], w[1]);
        assert!((l0 - l1).abs() <= 3.0 * (e0 + e1) + 1e-9, "{limits:?}");
    }
}
