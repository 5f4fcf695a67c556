//! The reproducibility rule (docs/reproducibility.md, rule 2): a different
//! order of solves on one [`Solver`] never changes a status or a reason,
//! and changes a reported value by at most 1e-3 of its error estimate
//! (1e-12 relative where the estimate is 0).

use elastocap_fe::{Settings, Solver};
use elastocap_model::{Quantity, Report, Scene};

/// Three scenes: the default sessile drop, a larger one, and a pendent drop.
fn scenes() -> [Scene; 3] {
    let a = Scene::default_scene();
    let b = a.with_volume(0.07).unwrap();
    let c = Scene::from_toml_str(
        "kind = \"pendent\"\n[drop]\nvolume = 0.04\n[membrane]\npretension = 2\n\
         [surface]\ngamma_sv = 0.5\nyoung_angle_deg = 80\n[gravity]\nomega2 = 5\n",
    )
    .unwrap();
    [a, b, c]
}

/// The reports of `order` solved one after the other on one solver, by
/// `solve` (cold: only the factorizations are kept) or `update_scene`
/// (warm-started from the last state).
fn reports(order: [usize; 3], warm: bool) -> Vec<Report> {
    // warm starts need one layout: three nearby volumes
    let d = Scene::default_scene();
    let scenes = if warm {
        [
            d.clone(),
            d.with_volume(0.051).unwrap(),
            d.with_volume(0.052).unwrap(),
        ]
    } else {
        scenes()
    };
    let mut solver = Solver::new(Settings::default()).unwrap();
    let mut out = vec![None, None, None];
    for k in order {
        let sol = if warm {
            solver.update_scene(&scenes[k])
        } else {
            solver.solve(&scenes[k])
        }
        .unwrap();
        out[k] = Some(elastocap_fe::report::report(&sol));
    }
    if warm {
        assert_eq!(solver.symbolic_analyses(), 1, "one layout: warm starts");
    }
    out.into_iter().map(Option::unwrap).collect()
}

/// The largest change of an estimated quantity, relative to 1e-3 of its
/// estimate (a ratio above 1 breaks the rule); statuses and reasons equal.
fn worst(a: &[Report], b: &[Report]) -> f64 {
    let mut worst = 0.0f64;
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.status, y.status);
        assert_eq!(x.reason, y.reason);
        assert_eq!(x.checks_failed, y.checks_failed);
        for q in Quantity::ESTIMATED {
            let (u, v) = (q.of(x), q.of(y));
            if u.is_nan() && v.is_nan() {
                continue;
            }
            let e = x.error_of(q).max(y.error_of(q));
            let allowed = if e > 0.0 {
                1e-3 * e
            } else {
                1e-12 * u.abs().max(v.abs())
            };
            let r = (u - v).abs() / allowed;
            if r > worst {
                println!(
                    "{}: {u} vs {v} (estimate {e:.2e}): {r:.2} of the allowed",
                    q.name()
                );
            }
            worst = worst.max(r);
        }
    }
    worst
}

#[test]
fn solves_in_another_order_give_the_same_results() {
    let first = reports([0, 1, 2], false);
    let again = reports([2, 0, 1], false);
    let w = worst(&first, &again);
    println!("largest change: {w:.3e} of the allowed");
    assert!(
        w <= 1.0,
        "cold solves out of order: {w:.2} of the allowed change"
    );
}

#[test]
fn warm_updates_in_another_order_give_the_same_results() {
    let first = reports([0, 1, 2], true);
    let again = reports([2, 0, 1], true);
    let w = worst(&first, &again);
    println!("largest change: {w:.3e} of the allowed");
    assert!(
        w <= 1.0,
        "warm updates out of order: {w:.2} of the allowed change"
    );
}
