//! membrane.alpha0 = mu t0 / gamma as an unknown: it shapes a
//! Mooney–Rivlin or neo-Hookean membrane through W and the pre-stretch of
//! the exact equibiaxial relation (3.1), so angles, radii and heights made by
//! the forward solver recover it (with the pre-tension free alongside); on
//! an I2 membrane it only fixes the reported pre-stretch (3.14) and is
//! refused as unidentifiable; the neo-Hookean reach T0 - 2 gamma_sv <
//! alpha0 is a constraint of the step; the Jacobian column against central
//! differences of re-solves.

use std::path::Path;

use elastocap_fe::{Settings, Solver};
use elastocap_infer::free::Setup;
use elastocap_infer::{infer, FitOptions, InferError, Measured, Model};
use elastocap_model::{Parameter, Report, Scene};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

const ELEMENTS: usize = 160;
const MOONEY_RIVLIN: &str = "material = \"mooney-rivlin\"\nc1 = 0.3\n";
const NEO_HOOKEAN: &str = "material = \"neo-hookean\"\n";

/// A sessile drop with gravity on a membrane of `material` with `alpha0`.
fn scene(material: &str, alpha0: f64, t0: f64) -> Scene {
    Scene::from_toml_str(&format!(
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = {t0}\n\
         {material}alpha0 = {alpha0}\n[surface]\ngamma_sv = 0.3\ngamma_sl = 0.2\n\
         [gravity]\nomega2 = 5.0\n[mesh]\nelements = {ELEMENTS}\n"
    ))
    .unwrap()
}

/// A standard normal deviate (Box–Muller).
fn normal(rng: &mut StdRng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(1e-300);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// The forward report of `truth` at drop volume `v`.
fn forward(truth: &Scene, v: f64) -> Report {
    let s = truth.with(Parameter::Volume, v).unwrap();
    let mut solver = Solver::new(Settings::default().with_error_estimate(false)).unwrap();
    let sol = solver.solve(&s).unwrap();
    assert!(sol.converged());
    elastocap_fe::report::report(&sol)
}

const SD_ANGLE: f64 = 0.1;
const SD_LENGTH: f64 = 0.002;
const VOLUMES: [f64; 2] = [0.02, 0.1];

/// Two drops (V = 0.02, 0.1) with their three angles, contact radius and
/// apex height, noise of `scale` sd (0: exact data).
fn measured(reports: &[Report], rng: &mut StdRng, scale: f64, free: &str) -> Measured {
    let mut text = String::new();
    for (rep, v) in reports.iter().zip(VOLUMES) {
        let mut n = |sd: f64| scale * sd * normal(rng);
        text += &format!(
            "[[experiment]]\nvolume = {v}\ntheta_d_deg = [{}, {SD_ANGLE}]\n\
             theta_wm_deg = [{}, {SD_ANGLE}]\ntheta_dm_deg = [{}, {SD_ANGLE}]\n\
             contact_radius = [{}, {SD_LENGTH}]\napex_height = [{}, {SD_LENGTH}]\n",
            rep.theta_d_deg + n(SD_ANGLE),
            rep.theta_wm_deg + n(SD_ANGLE),
            rep.theta_dm_deg + n(SD_ANGLE),
            rep.contact_radius + n(SD_LENGTH),
            rep.apex_height + n(SD_LENGTH),
        );
    }
    text += &format!("[free]\n{free}\n");
    Measured::from_toml_str(&text, Path::new(".")).unwrap()
}

/// The truth: T0 - 2 gamma_sv = 0.9 against alpha0 = 2 (lambda0 = 1.088):
/// the stretches are moderate, where W is far from its I2 limit.
const ALPHA0: f64 = 2.0;
const T0: f64 = 1.5;
const FREE: &str = "\"membrane.alpha0\" = []\n\"membrane.pretension\" = []";

#[test]
fn alpha0_and_the_pretension_recovered_from_exact_data_on_a_mooney_rivlin_membrane() {
    let truth = scene(MOONEY_RIVLIN, ALPHA0, T0);
    let reports: Vec<Report> = VOLUMES.iter().map(|&v| forward(&truth, v)).collect();
    let m = measured(&reports, &mut StdRng::seed_from_u64(1), 0.0, FREE);
    let start = scene(MOONEY_RIVLIN, 1.3 * ALPHA0, 0.9 * T0);
    let inf = infer(&start, &m, None, &FitOptions::default()).unwrap();
    let r = &inf.report;
    println!("{}", r.to_table());
    assert_eq!(r.status, "converged", "{:?}", r.message);
    let a = &r.estimates["membrane.alpha0"];
    let t = &r.estimates["membrane.pretension"];
    assert!((a.value - ALPHA0).abs() < 1e-5 * ALPHA0, "{}", a.value);
    assert!((t.value - T0).abs() < 1e-5 * T0, "{}", t.value);
    // determined well inside their ranges
    assert!(a.std_error.unwrap() < 0.1 * ALPHA0 && t.std_error.unwrap() < 0.1 * T0);
    assert!(r.chi2.unwrap() < 1e-6);
}

#[test]
fn alpha0_recovered_within_three_standard_errors_in_nine_of_ten_seeded_trials() {
    let truth = scene(MOONEY_RIVLIN, ALPHA0, T0);
    let reports: Vec<Report> = VOLUMES.iter().map(|&v| forward(&truth, v)).collect();
    let start = scene(MOONEY_RIVLIN, 1.2 * ALPHA0, 0.95 * T0);
    let mut rng = StdRng::seed_from_u64(2027);
    let mut within = 0;
    for trial in 0..10 {
        let m = measured(&reports, &mut rng, 1.0, FREE);
        let r = infer(&start, &m, None, &FitOptions::default())
            .unwrap()
            .report;
        assert_eq!(r.status, "converged", "trial {trial}: {:?}", r.message);
        let (a, t) = (
            &r.estimates["membrane.alpha0"],
            &r.estimates["membrane.pretension"],
        );
        let (Some(sa), Some(st)) = (a.std_error, t.std_error) else {
            panic!("trial {trial}: no std errors: {}", r.to_table())
        };
        let (za, zt) = ((a.value - ALPHA0) / sa, (t.value - T0) / st);
        println!(
            "trial {trial}: alpha0 {:.5} +- {:.5} ({za:+.2} se), T0 {:.5} +- {:.5} ({zt:+.2} se), \
             correlation {:.4}, chi2_red {:.3}, its {}, solves {}",
            a.value,
            sa,
            t.value,
            st,
            r.correlation["membrane.alpha0"]["membrane.pretension"],
            r.chi2_reduced.unwrap(),
            r.iterations,
            r.forward_solves
        );
        within += (za.abs() <= 3.0 && zt.abs() <= 3.0) as usize;
    }
    assert!(within >= 9, "{within}/10 within 3 standard errors");
}

/// The 200-trial version (`cargo test --release -p elastocap-infer --test
/// alpha0 -- --ignored`): the coverage of 3 and 1 standard errors.
#[test]
#[ignore]
fn alpha0_coverage_in_200_seeded_trials() {
    let truth = scene(MOONEY_RIVLIN, ALPHA0, T0);
    let reports: Vec<Report> = VOLUMES.iter().map(|&v| forward(&truth, v)).collect();
    let start = scene(MOONEY_RIVLIN, 1.2 * ALPHA0, 0.95 * T0);
    let mut rng = StdRng::seed_from_u64(11);
    let (mut within, mut within1, mut checks, mut poor) = (0, 0, 0, 0);
    for trial in 0..200 {
        let m = measured(&reports, &mut rng, 1.0, FREE);
        let r = infer(&start, &m, None, &FitOptions::default())
            .unwrap()
            .report;
        // a poor fit (p < 1e-3) is 1 in 1000 with the stated noise; it
        // keeps its estimates
        assert!(
            r.status == "converged" || r.status == "poor fit",
            "trial {trial}: {:?}",
            r.message
        );
        poor += (r.status == "poor fit") as usize;
        for (k, t) in [("membrane.alpha0", ALPHA0), ("membrane.pretension", T0)] {
            let e = &r.estimates[k];
            let z = (e.value - t).abs() / e.std_error.expect("a std error");
            within += (z <= 3.0) as usize;
            within1 += (z <= 1.0) as usize;
            checks += 1;
        }
    }
    let (c3, c1) = (
        within as f64 / checks as f64,
        within1 as f64 / checks as f64,
    );
    println!(
        "coverage: {within}/{checks} = {c3:.4} within 3 se, {within1}/{checks} = {c1:.4} within 1"
    );
    assert!(c3 >= 0.95);
    assert!(poor <= 2, "{poor} poor fits");
    // the two estimates are -0.976 correlated: ~200 independent checks
    assert!((0.58..=0.78).contains(&c1), "{c1}");
}

#[test]
fn alpha0_of_an_i2_membrane_is_refused_as_unidentifiable() {
    let i2 = Scene::from_toml_str(
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n\
         alpha0 = 0.5\n[surface]\ngamma_sv = 0.3\ngamma_sl = 0.2\n",
    )
    .unwrap();
    let m = Measured::from_toml_str(
        "[[experiment]]\ntheta_d_deg = [80.0, 0.1]\n[free]\n\"membrane.alpha0\" = []\n",
        Path::new("."),
    )
    .unwrap();
    let Err(err @ InferError::Setup { .. }) = Setup::new(&i2, &m) else {
        panic!("an I2 alpha0 was accepted as an unknown")
    };
    let msg = err.to_string();
    println!("{msg}");
    for part in [
        "free.\"membrane.alpha0\"",
        "cannot be identified",
        "I2 membrane",
        "T0 - 2 gamma_sv",
        "pre-stretch lambda0 (3.14) but not the shape",
        "mooney-rivlin",
    ] {
        assert!(msg.contains(part), "{part:?} missing from: {msg}");
    }
    // an I2 scene without alpha0: the same physical reason, not a missing table
    let no_alpha0 = Scene::from_toml_str(
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n",
    )
    .unwrap();
    assert_eq!(no_alpha0.parameter(Parameter::Alpha0), None);
    let msg = Setup::new(&no_alpha0, &m).unwrap_err().to_string();
    assert!(msg.contains("cannot be identified"), "{msg}");
}

#[test]
fn the_neo_hookean_reach_constrains_the_step() {
    // T0 - 2 gamma_sv = 1.0 - 0.6 = 0.4 < alpha0 = 0.6 (3.1 with c1 = 1)
    let s = scene(NEO_HOOKEAN, 0.6, 1.0);
    let m = Measured::from_toml_str(
        "[[experiment]]\ntheta_d_deg = [80.0, 0.1]\ncontact_radius = [0.3, 0.01]\n[free]\n\
         \"membrane.alpha0\" = []\n\"membrane.pretension\" = []\n\"surface.gamma_sv\" = []\n",
        Path::new("."),
    )
    .unwrap();
    let setup = Setup::new(&s, &m).unwrap();
    let x = setup.start();
    let cons = setup.constraints(&x);
    let reach = cons
        .iter()
        .find(|c| c.label.contains("neo-Hookean reach"))
        .expect("the reach constraint");
    // alpha0 - T0 + 2 gamma_sv - margin >= 0, linear in the three unknowns
    let k = |p: Parameter| setup.index(p, 0).unwrap();
    let mut coeffs = reach.coeffs.clone();
    coeffs.sort_by_key(|c| c.0);
    let mut want = vec![
        (k(Parameter::Alpha0), 1.0),
        (k(Parameter::Pretension), -1.0),
        (k(Parameter::GammaSv), 2.0),
    ];
    want.sort_by_key(|c| c.0);
    assert_eq!(coeffs, want);
    assert!((reach.value - (0.6 - 1.0 + 0.6 - elastocap_infer::free::MARGIN)).abs() < 1e-15);
    assert!(cons.iter().any(|c| c.label == "membrane.alpha0 > 0"));
    // Mooney–Rivlin with c1 < 1 reaches every pre-tension: alpha0 > 0 alone
    let mr = Setup::new(&scene(MOONEY_RIVLIN, 0.6, 1.0), &m).unwrap();
    assert!(!mr
        .constraints(&x)
        .iter()
        .any(|c| c.label.contains("neo-Hookean reach")));
    // a start beyond the reach is the scene's typed error
    let m = Measured::from_toml_str(
        "[[experiment]]\nalpha0 = 0.3\ntheta_d_deg = [80.0, 0.1]\n[free]\n\
         \"membrane.alpha0\" = []\n",
        Path::new("."),
    )
    .unwrap();
    let msg = Setup::new(&s, &m).unwrap_err().to_string();
    assert!(
        msg.contains("experiment[1]") && msg.contains("pretension < alpha0 + 2 gamma_sv"),
        "{msg}"
    );
}

#[test]
fn the_alpha0_column_of_the_jacobian_matches_central_differences_of_re_solves() {
    for material in [MOONEY_RIVLIN, NEO_HOOKEAN] {
        let truth = scene(material, 0.8, 1.2);
        let reports: Vec<Report> = VOLUMES.iter().map(|&v| forward(&truth, v)).collect();
        let m = measured(&reports, &mut StdRng::seed_from_u64(3), 1.0, FREE);
        let mut model = Model::new(Setup::new(&truth, &m).unwrap(), &m);
        let x = model.setup.start();
        let state = model.evaluate(&x).unwrap();
        let j = model.jacobian(&state).unwrap();
        let k = model.setup.index(Parameter::Alpha0, 0).unwrap();
        let h = 1e-4;
        let at = |s: f64, model: &mut Model| {
            let mut y = x.clone();
            y[k] += s * h;
            model.evaluate(&y).unwrap().r
        };
        let (rp, rm) = (at(1.0, &mut model), at(-1.0, &mut model));
        let col = j.column(k).norm();
        assert!(col > 1.0, "alpha0 moves the data: column norm {col}");
        for i in 0..model.rows.len() {
            let fd = (rp[i] - rm[i]) / (2.0 * h);
            let rel = (fd - j[(i, k)]).abs() / (2e-3 * j[(i, k)].abs() + 2e-4 * col);
            println!(
                "{material:?} {} d/dalpha0: {:.6e} vs {fd:.6e}",
                model.rows[i].label(),
                j[(i, k)]
            );
            assert!(
                rel <= 1.0,
                "{}: {} vs {fd}",
                model.rows[i].label(),
                j[(i, k)]
            );
        }
    }
}
