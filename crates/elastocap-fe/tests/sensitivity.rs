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
