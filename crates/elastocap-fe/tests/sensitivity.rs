//! Sensitivities by implicit differentiation of the KKT system against
//! central differences of re-solves.

use elastocap_fe::{Settings, Solver};
use elastocap_model::{Parameter, Scene};

#[test]
fn implicit_derivatives_match_finite_differences_of_solves() {
    let scene = Scene::default_scene();
    let mut solver = Solver::new(Settings::default().with_error_estimate(false)).unwrap();
    let sol = solver.solve(&scene).unwrap();
    for (p, step) in [
        (Parameter::Volume, 1e-4),
        (Parameter::Pretension, 1e-3),
        (Parameter::GammaSv, 1e-3),
        (Parameter::YoungAngleDeg, 1e-2),
        (Parameter::Omega2, 1e-2),
    ] {
        let sens = solver.sensitivity(&sol, p).unwrap();
        let v = scene.parameter(p).unwrap();
        let fd = |q: &str| {
            let r = |x: f64| {
                let s = scene.with(p, x).unwrap();
                let (_, rep) = elastocap_fe::solve(&s).unwrap();
                rep.quantity(q).unwrap()
            };
            (r(v + step) - r(v - step)) / (2.0 * step)
        };
        for q in [
            "theta_d_deg",
            "theta_wm_deg",
            "t_wm",
            "contact_radius",
            "pressure",
        ] {
            let (a, b) = (sens.of(q), fd(q));
            println!("{p:?} d{q}: implicit {a:.8e}, differences {b:.8e}");
            assert!(
                (a - b).abs() <= 2e-3 * b.abs().max(1e-3),
                "{p:?} {q}: {a} vs {b}"
            );
        }
    }
}

/// alpha0 of a Mooney–Rivlin and a neo-Hookean membrane (it enters the
/// energy nonlinearly, through W and the pre-stretch lambda0 of (3.1)):
/// the implicit derivative against central differences of re-solves, with
/// the pre-tension alongside.
#[test]
fn alpha0_derivatives_of_general_membranes_match_finite_differences() {
    let base = "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n";
    let tail = "[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[gravity]\nomega2 = 5.0\n\
                [mesh]\nelements = 200\n";
    for material in [
        "material = \"mooney-rivlin\"\nc1 = 0.3\nalpha0 = 0.5\n",
        "material = \"neo-hookean\"\nalpha0 = 0.8\n",
    ] {
        let scene = Scene::from_toml_str(&format!("{base}{material}{tail}")).unwrap();
        let mut solver = Solver::new(Settings::default().with_error_estimate(false)).unwrap();
        let sol = solver.solve(&scene).unwrap();
        assert!(sol.converged());
        for (p, step) in [(Parameter::Alpha0, 1e-3), (Parameter::Pretension, 1e-3)] {
            let sens = solver.sensitivity(&sol, p).unwrap();
            let v = scene.parameter(p).unwrap();
            let report_at = |x: f64| {
                let s = scene.with(p, x).unwrap();
                let mut fd_solver =
                    Solver::new(Settings::default().with_error_estimate(false)).unwrap();
                let sol = fd_solver.solve(&s).unwrap();
                assert!(sol.converged());
                elastocap_fe::report::report(&sol)
            };
            let (plus, minus) = (report_at(v + step), report_at(v - step));
            let r = |x: f64, q: &str| {
                let rep = if x > v { &plus } else { &minus };
                rep.quantity(q).unwrap()
            };
            let mut largest = 0.0f64;
            for q in [
                "theta_d_deg",
                "theta_wm_deg",
                "theta_dm_deg",
                "contact_radius",
                "apex_height",
                "pressure",
            ] {
                let (a, b) = (sens.of(q), (r(v + step, q) - r(v - step, q)) / (2.0 * step));
                println!("{material:?} {p:?} d{q}: implicit {a:.8e}, differences {b:.8e}");
                assert!(
                    (a - b).abs() <= 2e-3 * b.abs().max(1e-3),
                    "{p:?} {q}: {a} vs {b}"
                );
                largest = largest.max(b.abs());
            }
            // the column is not trivially zero: alpha0 shapes these membranes
            assert!(largest > 1e-2, "{p:?}: largest derivative {largest}");
        }
    }
}
