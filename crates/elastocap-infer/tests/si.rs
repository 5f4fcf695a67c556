//! A fit on an SI scene (data/scenes/si/water-pdms.toml, `[units]`): the
//! `[free]` bounds given by their SI names are converted in, and the
//! estimates, standard errors, the active bound and the length residuals
//! come back in SI beside the nondimensional ones, round-tripping the values
//! as given (to the conversion's rounding, <= 2 ulp); nondimensional
//! bounds on dimensional parameters and SI names without `[units]` are
//! refused.

use std::path::Path;

use elastocap_fe::{Settings, Solver};
use elastocap_infer::free::Setup;
use elastocap_infer::{infer, FitOptions, Measured};
use elastocap_model::units::{Conversion, Units};
use elastocap_model::{Parameter, Scene};

const ELEMENTS: usize = 160;

fn water_pdms() -> (Scene, Units) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes/si/water-pdms.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let scene = Scene::from_toml_str(&text)
        .unwrap()
        .with_elements(ELEMENTS)
        .unwrap();
    let units = Conversion::from_toml_str(&text).unwrap().unwrap().units;
    (scene, units)
}

/// Within `ulps` units in the last place of `b`.
fn close(a: f64, b: f64, ulps: f64) -> bool {
    (a - b).abs() <= ulps * f64::EPSILON * b.abs()
}

#[test]
fn si_bounds_in_si_estimates_and_residuals_out() {
    let (scene, u) = water_pdms();
    // the truth: gamma_sv = 0.015 N/m, below the SI lower bound 0.02 N/m
    // below, so the bound is active at the solution
    let truth = scene
        .with(Parameter::GammaSv, u.tension_from_n_m(0.015))
        .unwrap()
        .with(Parameter::GammaSl, u.tension_from_n_m(0.0475))
        .unwrap();
    let report_at = |t0_n_m: f64| {
        let s = truth
            .with(Parameter::Pretension, u.tension_from_n_m(t0_n_m))
            .unwrap();
        let mut solver = Solver::new(Settings::default().with_error_estimate(false)).unwrap();
        let sol = solver.solve(&s).unwrap();
        assert!(sol.converged());
        elastocap_fe::report::report(&sol)
    };
    let (stiff, slack) = (report_at(1.5), report_at(0.08));
    // lengths in mm as a camera gives them
    let a_mm = format!("{:.4}", u.length_mm(slack.contact_radius));
    let text = format!(
        "[[experiment]]\npretension_n_m = 1.5\ntheta_d_deg = [{}, 0.1]\n\
         [[experiment]]\npretension_n_m = 0.08\ntheta_d_deg = [{}, 0.1]\n\
         theta_wm_deg = [{}, 0.1]\ncontact_radius_mm = [{a_mm}, 0.005]\n[free]\n\
         \"surface.gamma_sv_n_m\" = [0.02, 0.06]\n\"surface.gamma_sl_n_m\" = [0.0, 0.07]\n",
        stiff.theta_d_deg, slack.theta_d_deg, slack.theta_wm_deg
    );
    let m = Measured::from_toml_str_in(&text, Path::new("."), Some(&u)).unwrap();
    // bounds converted in, by gamma
    let setup = Setup::new(&scene, &m).unwrap();
    let gsv = &setup.unknowns[setup.index(Parameter::GammaSv, 0).unwrap()];
    assert_eq!(gsv.name, "surface.gamma_sv");
    assert!(gsv.si);
    assert_eq!(gsv.lower, Some(u.tension_from_n_m(0.02)));
    assert_eq!(gsv.upper, Some(u.tension_from_n_m(0.06)));

    let r = infer(&scene, &m, Some(&u), &FitOptions::default())
        .unwrap()
        .report;
    println!("{}", r.to_table());
    assert_eq!(r.status, "converged", "{:?}", r.message);
    // the active SI bound, in SI as given
    let e = &r.estimates["surface.gamma_sv"];
    let si = e.si.as_ref().unwrap();
    assert!(e.at_bound && si.name == "surface.gamma_sv_n_m" && si.unit == "N/m");
    assert!(close(si.value, 0.02, 2.0), "{}", si.value);
    assert_eq!(e.value, u.tension_from_n_m(0.02));
    let active: Vec<_> = r
        .active_constraints
        .iter()
        .filter_map(|c| c.si.clone())
        .collect();
    assert_eq!(active, ["surface.gamma_sv_n_m >= 0.02 N/m"]);
    // the free energy: SI = nondimensional times gamma, std error alike
    let e = &r.estimates["surface.gamma_sl"];
    let si = e.si.as_ref().unwrap();
    assert!(close(si.value, e.value * u.gamma_n_m, 1.0));
    assert!(close(
        si.std_error.unwrap(),
        e.std_error.unwrap() * u.gamma_n_m,
        1.0
    ));
    assert!(close(si.start, u.tension_n_m(scene.gamma_sl()), 1.0));
    // held at 0.02 instead of 0.015 N/m, gamma_sv shifts gamma_sl with it:
    // the data keep the Young angle's gamma_sv - gamma_sl (6.1)
    assert!(((si.value - 0.02) - (0.0475 - 0.015)).abs() < 4.0 * si.std_error.unwrap());
    // the residuals: lengths in mm (the measured one as given), angles not
    for res in &r.residuals {
        match res.quantity.as_str() {
            "contact_radius" => {
                let s = res.si.as_ref().unwrap();
                assert!(
                    close(s.measured, a_mm.parse().unwrap(), 2.0),
                    "{}",
                    s.measured
                );
                assert!(close(s.sd, 0.005, 2.0) && s.unit == "mm");
                assert!(close(s.fitted, u.length_mm(res.fitted), 1.0));
            }
            _ => assert!(res.si.is_none(), "{}", res.quantity),
        }
    }
    let table = r.to_table();
    assert!(table.contains("surface.gamma_sv_n_m >= 0.02 N/m") && table.contains("in mm"));
}

#[test]
fn dimensional_bounds_are_given_in_si_with_units() {
    let (_, u) = water_pdms();
    let err = |text: &str, units: Option<&Units>| {
        Measured::from_toml_str_in(text, Path::new("."), units)
            .unwrap_err()
            .to_string()
    };
    let exp = "[[experiment]]\ntheta_d_deg = [100.0, 0.1]\n[free]\n";
    // a bare number would be by gamma: refused, naming the SI key
    let msg = err(
        &format!("{exp}\"surface.gamma_sv[1]\" = [0.0, 0.05]\n"),
        Some(&u),
    );
    println!("{msg}");
    assert!(
        msg.contains("free.\"surface.gamma_sv[1]\"")
            && msg.contains("\"surface.gamma_sv_n_m[1]\" = [min, max] in N/m"),
        "{msg}"
    );
    // physical bounds only, the Young angle and alpha0 stay as they are
    for free in [
        "\"surface.gamma_sv\" = []",
        "\"surface.young_angle_deg\" = [10.0, 170.0]",
        "\"drop.volume_ul\" = [1.0, 10.0]",
    ] {
        Measured::from_toml_str_in(&format!("{exp}{free}\n"), Path::new("."), Some(&u))
            .unwrap_or_else(|e| panic!("{free}: {e}"));
    }
    let m = Measured::from_toml_str_in(
        &format!("{exp}\"drop.volume_ul\" = [1.0, 10.0]\n"),
        Path::new("."),
        Some(&u),
    )
    .unwrap();
    assert_eq!(m.free[0].parameter, Parameter::Volume);
    assert_eq!(m.free[0].lower, Some(u.volume_from_ul(1.0)));
    // SI names need [units]
    let msg = err(&format!("{exp}\"surface.gamma_sv_n_m\" = []\n"), None);
    assert!(msg.contains("needs a scene with a [units] table"), "{msg}");
}
