//! Test 7 of issue #2: the pendent scene (V = 0.0548, T0 = 1.5, omega^2 =
//! 10, gamma_sv = 0.5, Young 75 deg) started from caps of 40, 50 and 66 deg
//! always reaches the same equilibrium, a minimum (`stable`), whose energy
//! is the lowest of all stationary points found (plain Newton from the same
//! starts, without inertia control, is the search for other ones).

mod common;
use common::*;
use elastocap_fe::{Request, Settings, Solver};

#[test]
fn same_stable_minimum_from_every_start() {
    let s = scene_with("pendent", 0.0548, 1.5, YOUNG75, Some(10.0));
    let mut minima = vec![];
    let mut others = vec![];
    for angle in [40.0, 50.0, 66.0] {
        let req = Request::new(&s).with_initial_angle_deg(angle);
        let sol = Solver::new(Settings::default())
            .unwrap()
            .solve_request(&req)
            .unwrap();
        assert!(sol.converged(), "start {angle}: {:?}", sol.status());
        assert!(
            sol.info().stable(),
            "start {angle}: KKT inertia {:?}",
            sol.info().kkt_inertia()
        );
        let r = elastocap_fe::report::report(&sol);
        println!(
            "start {angle} deg: theta_d {:.6} deg, energy {:.12}, stable {}",
            r.theta_d_deg,
            sol.info().energy(),
            sol.info().stable()
        );
        minima.push((r.theta_d_deg, sol.info().energy()));
        let plain = Solver::new(Settings::default().with_inertia_correction(false))
            .unwrap()
            .solve_request(&req)
            .unwrap();
        if plain.converged() {
            println!(
                "  plain Newton from {angle} deg: energy {:.12}, stable {}, KKT negative eigenvalues {}",
                plain.info().energy(), plain.info().stable(), plain.info().kkt_inertia().negative
            );
            others.push(plain.info().energy());
        } else {
            println!("  plain Newton from {angle} deg: {:?}", plain.status());
        }
    }
    let (t0, e0) = minima[0];
    for &(t, e) in &minima {
        assert!((t - t0).abs() < 1e-4, "theta_d {t} vs {t0}");
        assert!((e - e0).abs() < 1e-8 * e0.abs(), "energy {e} vs {e0}");
    }
    // the wider search of `solve --all-branches`: caps from 20 to 140 deg, with and without inertia control
    let points = elastocap_fe::branches::stationary_points(&s);
    for p in &points {
        println!(
            "stationary point: energy {:.12}, theta_d {:.6} deg, KKT negative eigenvalues {:?}, stable {} ({} starts)",
            p.report.energy,
            p.report.theta_d_deg,
            p.report.kkt_negative_eigenvalues,
            p.report.stable,
            p.found_from.len()
        );
        others.push(p.report.energy);
    }
    assert!(
        points[0].report.stable && (points[0].report.theta_d_deg - t0).abs() < 1e-4,
        "the lowest stationary point is the minimum found from every start"
    );
    assert!(
        points.iter().any(|p| !p.report.stable),
        "the search also finds a saddle"
    );
    let e_min = minima.iter().map(|m| m.1).fold(f64::INFINITY, f64::min);
    for e in others {
        assert!(
            e_min <= e + 1e-8 * e.abs(),
            "a stationary point {e} below the minimum {e_min}"
        );
    }
}
