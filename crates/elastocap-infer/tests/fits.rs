//! Inverse fits on synthetic data made by the forward solver: recovery
//! within the standard errors (seeded noise), the two-pre-tension
//! protocol, an active bound handled by the QP, a profile fit, the
//! refusal of an unidentifiable set-up, the Jacobian against central
//! differences of re-solves, and the estimates' discretization error
//! against the bias of a coarse mesh. Coarse meshes (150–200 elements): the data
//! are made on the same mesh, so the discretization error cancels.

use std::path::Path;

use elastocap_fe::{Settings, Solver};
use elastocap_infer::discretization::MAX_BIAS;
use elastocap_infer::free::Setup;
use elastocap_infer::{infer, FitOptions, FitStatus, Measured, Model};
use elastocap_model::{Parameter, Scene};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

const ELEMENTS: usize = 160;

/// A sessile scene with gravity, gamma_sv and gamma_sl given as energies.
fn scene(gsv: f64, gsl: f64) -> Scene {
    Scene::from_toml_str(&format!(
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n\
         [surface]\ngamma_sv = {gsv}\ngamma_sl = {gsl}\n[gravity]\nomega2 = 10.0\n\
         [mesh]\nelements = {ELEMENTS}\n"
    ))
    .unwrap()
}

/// A standard normal deviate (Box–Muller).
fn normal(rng: &mut StdRng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(1e-300);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// The forward report of `truth` with pre-tension `t0`.
fn forward(truth: &Scene, t0: f64) -> elastocap_model::Report {
    let s = truth.with(Parameter::Pretension, t0).unwrap();
    let mut solver = Solver::new(Settings::default().with_error_estimate(false)).unwrap();
    let sol = solver.solve(&s).unwrap();
    assert!(sol.converged());
    elastocap_fe::report::report(&sol)
}

/// The paper's protocol (§6): one drop at T0 = 20 (theta_d), one at T0 =
/// 1.5 (theta_d, theta_wm, contact radius).
struct Protocol {
    high: elastocap_model::Report,
    low: elastocap_model::Report,
}

const SD_ANGLE: f64 = 0.05;
const SD_RADIUS: f64 = 0.001;

impl Protocol {
    fn new(truth: &Scene) -> Protocol {
        Protocol {
            high: forward(truth, 20.0),
            low: forward(truth, 1.5),
        }
    }
    /// The measured file with noise of `scale` sd (0: exact data) and `shift`
    /// added to the low-T0 theta_d.
    fn measured(&self, rng: &mut StdRng, scale: f64, free: &str) -> Measured {
        let mut n = |sd: f64| scale * sd * normal(rng);
        let text = format!(
            "[[experiment]]\npretension = 20.0\ntheta_d_deg = [{}, {SD_ANGLE}]\n\
             [[experiment]]\npretension = 1.5\ntheta_d_deg = [{}, {SD_ANGLE}]\n\
             theta_wm_deg = [{}, {SD_ANGLE}]\ncontact_radius = [{}, {SD_RADIUS}]\n[free]\n{free}\n",
            self.high.theta_d_deg + n(SD_ANGLE),
            self.low.theta_d_deg + n(SD_ANGLE),
            self.low.theta_wm_deg + n(SD_ANGLE),
            self.low.contact_radius + n(SD_RADIUS),
        );
        Measured::from_toml_str(&text, Path::new(".")).unwrap()
    }
}

const FREE_ENERGIES: &str = "\"surface.gamma_sv\" = []\n\"surface.gamma_sl\" = []";

#[test]
fn two_pretension_protocol_separates_gamma_sv_and_gamma_sl() {
    let truth = scene(0.5, 0.25);
    let p = Protocol::new(&truth);
    let mut rng = StdRng::seed_from_u64(1);
    let m = p.measured(&mut rng, 0.0, FREE_ENERGIES);
    let start = scene(0.35, 0.4);
    let t = std::time::Instant::now();
    let inf = infer(&start, &m, None, &FitOptions::default()).unwrap();
    let r = &inf.report;
    println!("{}", r.to_table());
    println!("time {:.2} s", t.elapsed().as_secs_f64());
    assert_eq!(r.status, "converged", "{:?}", r.message);
    let gsv = &r.estimates["surface.gamma_sv"];
    let gsl = &r.estimates["surface.gamma_sl"];
    assert!((gsv.value - 0.5).abs() < 1e-5, "{}", gsv.value);
    assert!((gsl.value - 0.25).abs() < 1e-5, "{}", gsl.value);
    // separately determined: finite std errors well below the range
    assert!(gsv.std_error.unwrap() < 0.2 && gsl.std_error.unwrap() < 0.2);
    assert!(r.chi2.unwrap() < 1e-6);
    assert!(r.iterations <= 20, "{} iterations", r.iterations);
}

#[test]
fn recovered_within_three_standard_errors_in_nine_of_ten_seeded_trials() {
    let truth = scene(0.5, 0.25);
    let p = Protocol::new(&truth);
    let start = scene(0.4, 0.3);
    let mut within = 0;
    let mut rng = StdRng::seed_from_u64(2026);
    for trial in 0..10 {
        let m = p.measured(&mut rng, 1.0, FREE_ENERGIES);
        let inf = infer(&start, &m, None, &FitOptions::default()).unwrap();
        let r = &inf.report;
        assert_eq!(r.status, "converged", "trial {trial}: {:?}", r.message);
        let ok = [("surface.gamma_sv", 0.5), ("surface.gamma_sl", 0.25)]
            .iter()
            .all(|(k, t)| {
                let e = &r.estimates[*k];
                (e.value - t).abs() <= 3.0 * e.std_error.unwrap()
            });
        println!(
            "trial {trial}: gsv {:.4} +- {:.4}, gsl {:.4} +- {:.4}, chi2_red {:?}, its {}, solves {}",
            r.estimates["surface.gamma_sv"].value,
            r.estimates["surface.gamma_sv"].std_error.unwrap(),
            r.estimates["surface.gamma_sl"].value,
            r.estimates["surface.gamma_sl"].std_error.unwrap(),
            r.chi2_reduced,
            r.iterations,
            r.forward_solves
        );
        within += ok as usize;
    }
    assert!(within >= 9, "{within}/10 within 3 standard errors");
}

/// The 200-trial version (`cargo test --release -p elastocap-infer -- --ignored`).
#[test]
#[ignore]
fn coverage_of_three_standard_errors_in_200_seeded_trials() {
    let truth = scene(0.5, 0.25);
    let p = Protocol::new(&truth);
    let start = scene(0.4, 0.3);
    let mut rng = StdRng::seed_from_u64(7);
    let (mut within, mut within1, mut checks) = (0, 0, 0);
    let (mut poor, mut p05) = (0, 0);
    let t = std::time::Instant::now();
    for trial in 0..200 {
        let m = p.measured(&mut rng, 1.0, FREE_ENERGIES);
        let r = infer(&start, &m, None, &FitOptions::default())
            .unwrap()
            .report;
        // data with the stated noise are a poor fit (p < 1e-3) in 1 of
        // 1000 fits: a poor fit keeps its estimates, and counts
        assert!(
            r.status == "converged" || r.status == "poor fit",
            "trial {trial}: {:?}",
            r.message
        );
        poor += (r.status == "poor fit") as usize;
        p05 += (r.chi2_p_value.unwrap() < 0.05) as usize;
        for (k, t) in [("surface.gamma_sv", 0.5), ("surface.gamma_sl", 0.25)] {
            let e = &r.estimates[k];
            let z = (e.value - t).abs() / e.std_error.unwrap();
            within += (z <= 3.0) as usize;
            within1 += (z <= 1.0) as usize;
            checks += 1;
        }
    }
    let cover = within as f64 / checks as f64;
    println!(
        "coverage: {within}/{checks} = {cover:.4} within 3 se, {within1}/{checks} = {:.4} within 1 se; \
         {p05}/200 with p < 0.05, {poor} poor fits; {:.1} s",
        within1 as f64 / checks as f64,
        t.elapsed().as_secs_f64()
    );
    assert!(cover >= 0.95);
    // the p-value is calibrated: 10 of 200 expected below 0.05 (sd 3.1),
    // 0.2 below 1e-3
    assert!((3..=20).contains(&p05), "{p05}/200 with p < 0.05");
    assert!(poor <= 2, "{poor} poor fits");
    // and the std errors are not inflated: 68.3 % within 1 se (the two
    // estimates are 0.9996 correlated: ~200 independent checks, sd 0.033)
    let one = within1 as f64 / checks as f64;
    assert!((0.58..=0.78).contains(&one), "{one}");
}

#[test]
fn a_true_gamma_sv_of_zero_ends_exactly_on_the_bound() {
    // data from gamma_sv = 0, shifted along the Jacobian towards gamma_sv < 0,
    // so the unconstrained optimum lies outside and the bound is active
    let truth = scene(0.0, 0.3);
    let p = Protocol::new(&truth);
    let mut rng = StdRng::seed_from_u64(3);
    let exact = p.measured(&mut rng, 0.0, FREE_ENERGIES);
    let setup = Setup::new(&truth, &exact).unwrap();
    let mut model = Model::new(setup, &exact);
    let x = model.setup.start();
    let state = model.evaluate(&x).unwrap();
    let j = model.jacobian(&state).unwrap();
    let k = model
        .setup
        .unknowns
        .iter()
        .position(|u| u.parameter == Parameter::GammaSv)
        .unwrap();
    let mut text = String::new();
    let shifted: Vec<f64> = (0..model.rows.len())
        .map(|i| model.rows[i].measured + j[(i, k)] * model.rows[i].sd * (-0.05))
        .collect();
    text.push_str(&format!(
        "[[experiment]]\npretension = 20.0\ntheta_d_deg = [{}, {SD_ANGLE}]\n\
         [[experiment]]\npretension = 1.5\ntheta_d_deg = [{}, {SD_ANGLE}]\n\
         theta_wm_deg = [{}, {SD_ANGLE}]\ncontact_radius = [{}, {SD_RADIUS}]\n[free]\n{FREE_ENERGIES}\n",
        shifted[0], shifted[1], shifted[2], shifted[3]
    ));
    let m = Measured::from_toml_str(&text, Path::new(".")).unwrap();
    let inf = infer(&scene(0.2, 0.4), &m, None, &FitOptions::default()).unwrap();
    let r = &inf.report;
    println!("{}", r.to_table());
    assert_eq!(r.status, "converged", "{:?}", r.message);
    let gsv = &r.estimates["surface.gamma_sv"];
    assert_eq!(gsv.value, 0.0);
    assert!(gsv.at_bound && gsv.std_error.is_none());
    let c = r
        .active_constraints
        .iter()
        .find(|c| c.constraint == "surface.gamma_sv >= 0")
        .expect("the bound is active");
    assert!(c.multiplier > 1e-3, "multiplier {}", c.multiplier);
    // gamma_sl is still estimated, with a std error from the free subspace
    let gsl = &r.estimates["surface.gamma_sl"];
    assert!(!gsl.at_bound && gsl.std_error.unwrap() > 0.0);
}

#[test]
fn one_drop_at_high_pretension_cannot_separate_the_energies() {
    let truth = scene(0.5, 0.25);
    let rep = forward(&truth, 20.0);
    let text = format!(
        "[[experiment]]\npretension = 20.0\ntheta_d_deg = [{}, {SD_ANGLE}]\n\
         theta_wm_deg = [{}, {SD_ANGLE}]\ntheta_dm_deg = [{}, {SD_ANGLE}]\n\
         contact_radius = [{}, {SD_RADIUS}]\n[free]\n{FREE_ENERGIES}\n",
        rep.theta_d_deg, rep.theta_wm_deg, rep.theta_dm_deg, rep.contact_radius
    );
    let m = Measured::from_toml_str(&text, Path::new(".")).unwrap();
    let inf = infer(&truth, &m, None, &FitOptions::default()).unwrap();
    let r = &inf.report;
    println!("{:?}", r.message);
    assert_eq!(r.status, "unidentifiable");
    let FitStatus::Unidentifiable(u) = &inf.fit.status else {
        unreachable!()
    };
    println!(
        "weak std error {:.3}, singular ratio {:.3e}",
        u.std_error, u.singular_ratio
    );
    let msg = r.message.as_deref().unwrap();
    assert!(
        msg.contains("0.71 surface.gamma_sl + 0.71 surface.gamma_sv"),
        "{msg}"
    );
    assert!(
        msg.contains("0.71 surface.gamma_sl - 0.71 surface.gamma_sv"),
        "{msg}"
    );
    assert!(msg.contains("determine only"), "{msg}");
    // issue 18 (8): the advice comes from the sensitivities: this drop
    // already measures the membrane angles and the contact radius, so
    // those are not suggested; what separates the energies is a drop at a
    // low pre-tension (the paper's protocol), the lowest best
    assert!(msg.contains("what would separate them"), "{msg}");
    for measured in [
        "theta_wm_deg",
        "theta_dm_deg",
        "contact_radius",
        "theta_d_deg",
    ] {
        assert!(!msg.contains(&format!("measure {measured}")), "{msg}");
    }
    let advice = &u.advice;
    let first = advice
        .split("membrane.pretension = ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|t| t.parse::<f64>().ok())
        .expect("a drop at another pre-tension advised");
    assert!(first < 20.0 / 4.0, "{advice}");
    // it refuses at the start: two solves, and one per candidate drop
    assert!(r.forward_solves <= 2 + 8, "{}", r.forward_solves);
}

/// Issue 18 (8): the advice depends on the set-up. One slack drop whose
/// angle alone is measured cannot give two energies; a second measured
/// quantity of the same drop can.
#[test]
fn the_advice_names_the_measurement_that_separates_the_parameters() {
    let truth = scene(0.5, 0.25);
    let rep = forward(&truth, 1.5);
    let text = format!(
        "[[experiment]]\npretension = 1.5\ntheta_d_deg = [{}, {SD_ANGLE}]\n[free]\n{FREE_ENERGIES}\n",
        rep.theta_d_deg
    );
    let m = Measured::from_toml_str(&text, Path::new(".")).unwrap();
    let inf = infer(&truth, &m, None, &FitOptions::default()).unwrap();
    assert_eq!(inf.report.status, "unidentifiable");
    let FitStatus::Unidentifiable(u) = &inf.fit.status else {
        unreachable!()
    };
    println!("{}", u.advice);
    assert!(
        u.advice.starts_with("what would separate them"),
        "{}",
        u.advice
    );
    assert!(
        [
            "theta_wm_deg",
            "theta_dm_deg",
            "contact_radius",
            "apex_height"
        ]
        .iter()
        .any(|q| u.advice.contains(&format!("measure {q} in experiment 1"))),
        "{}",
        u.advice
    );
}

#[test]
fn young_angle_and_gamma_sv_free_in_the_young_form() {
    let truth = Scene::from_toml_str(&format!(
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n\
         [surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[gravity]\nomega2 = 10.0\n\
         [mesh]\nelements = {ELEMENTS}\n"
    ))
    .unwrap();
    let p = Protocol::new(&truth);
    let mut rng = StdRng::seed_from_u64(4);
    let m = p.measured(
        &mut rng,
        0.0,
        "\"surface.gamma_sv\" = []\n\"surface.young_angle_deg\" = [30, 150]",
    );
    let start = truth
        .with(Parameter::GammaSv, 0.35)
        .unwrap()
        .with(Parameter::YoungAngleDeg, 85.0)
        .unwrap();
    let opts = FitOptions {
        verbose: std::env::var("INFER_VERBOSE").is_ok(),
        ..FitOptions::default()
    };
    let r = infer(&start, &m, None, &opts).unwrap().report;
    println!("{}", r.to_table());
    assert_eq!(r.status, "converged", "{:?}", r.message);
    assert!((r.estimates["surface.young_angle_deg"].value - 75.0).abs() < 1e-3);
    assert!((r.estimates["surface.gamma_sv"].value - 0.5).abs() < 1e-5);
}

#[test]
fn a_scene_refined_to_a_tolerance_is_refused() {
    let s = scene(0.5, 0.25).with_tolerance(Some(1e-5)).unwrap();
    let m = Measured::from_toml_str(
        "[[experiment]]\ntheta_d_deg = [60, 0.1]\n[free]\n\"surface.gamma_sl\" = []\n",
        Path::new("."),
    )
    .unwrap();
    let e = infer(&s, &m, None, &FitOptions::default())
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("mesh.tolerance") && e.contains("mesh.elements"),
        "{e}"
    );
}

#[test]
fn a_free_surface_energy_needs_a_surface_table() {
    let s = Scene::from_toml_str(
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n",
    )
    .unwrap();
    let m = Measured::from_toml_str(
        "[[experiment]]\ntheta_d_deg = [60, 0.1]\n[free]\n\"surface.gamma_sl\" = []\n",
        Path::new("."),
    )
    .unwrap();
    let e = infer(&s, &m, None, &FitOptions::default())
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("[surface]") && e.contains("surface.gamma_sl"),
        "{e}"
    );
}

/// Points along the solution's curves (not at the nodes) with normal noise.
fn profile_points(sol: &elastocap_fe::Solution, sd: f64, rng: &mut StdRng) -> String {
    let c = sol.mesh().curves(sol.u());
    let mut out = String::from("part,r,z\n");
    for (part, pts) in [
        ("drop", &c.drop),
        ("membrane", &c.wet),
        ("membrane", &c.dry),
    ] {
        for w in pts.windows(2).step_by(3) {
            let t: f64 = rng.random();
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let l = dx.hypot(dy);
            let e = sd * normal(rng);
            let r = a[0] + t * dx - e * dy / l;
            let z = a[1] + t * dy + e * dx / l;
            if (0.0..=1.0).contains(&r) {
                out.push_str(&format!("{part},{r},{z}\n"));
            }
        }
    }
    out
}

#[test]
fn a_profile_fit_recovers_the_pretension_and_gamma_sl() {
    let truth = scene(0.5, 0.25);
    let mut solver = Solver::new(Settings::default().with_error_estimate(false)).unwrap();
    let sol = solver.solve(&truth).unwrap();
    let sd = 0.002;
    let mut rng = StdRng::seed_from_u64(5);
    let dir = std::env::temp_dir().join(format!("elastocap-infer-profile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("profile.csv"), profile_points(&sol, sd, &mut rng)).unwrap();
    let text = format!(
        "[[experiment]]\nprofile = \"profile.csv\"\nprofile_sd = {sd}\n[free]\n\
         \"membrane.pretension\" = []\n\"surface.gamma_sl\" = []\n"
    );
    std::fs::write(dir.join("measured.toml"), text).unwrap();
    let m = Measured::from_file(&dir.join("measured.toml")).unwrap();
    let start = truth
        .with(Parameter::Pretension, 1.8)
        .unwrap()
        .with(Parameter::GammaSl, 0.35)
        .unwrap();
    let r = infer(&start, &m, None, &FitOptions::default())
        .unwrap()
        .report;
    println!("{}", r.to_table());
    assert_eq!(r.status, "converged", "{:?}", r.message);
    for (k, t) in [("membrane.pretension", 1.5), ("surface.gamma_sl", 0.25)] {
        let e = &r.estimates[k];
        let se = e.std_error.unwrap();
        assert!((e.value - t).abs() <= 3.0 * se, "{k}: {} +- {se}", e.value);
        assert!(se < 0.1, "{k}: se {se}");
    }
    assert!(
        (r.chi2_reduced.unwrap() - 1.0).abs() < 0.5,
        "{:?}",
        r.chi2_reduced
    );
}

#[test]
fn the_jacobian_matches_central_differences_of_re_solves() {
    let truth = scene(0.5, 0.25);
    let mut rng = StdRng::seed_from_u64(6);
    let mut solver = Solver::new(Settings::default().with_error_estimate(false)).unwrap();
    let sol = solver.solve(&truth).unwrap();
    let dir = std::env::temp_dir().join(format!("elastocap-infer-jac-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("p.csv"), profile_points(&sol, 0.003, &mut rng)).unwrap();
    let rep = elastocap_fe::report::report(&sol);
    let text = format!(
        "[[experiment]]\ntheta_d_deg = [{}, 0.1]\ntheta_wm_deg = [{}, 0.1]\n\
         theta_dm_deg = [{}, 0.1]\ncontact_radius = [{}, 0.01]\napex_height = [{}, 0.01]\n\
         centre_deflection = [-0.05, 0.01]\nprofile = \"p.csv\"\nprofile_sd = 0.01\n[free]\n\
         \"membrane.pretension\" = []\n\"surface.gamma_sv\" = []\n\"surface.gamma_sl\" = []\n\
         \"drop.volume\" = []\n",
        rep.theta_d_deg, rep.theta_wm_deg, rep.theta_dm_deg, rep.contact_radius, rep.apex_height
    );
    std::fs::write(dir.join("m.toml"), text).unwrap();
    let m = Measured::from_file(&dir.join("m.toml")).unwrap();
    let mut model = Model::new(Setup::new(&truth, &m).unwrap(), &m);
    let x = model.setup.start();
    let state = model.evaluate(&x).unwrap();
    let j = model.jacobian(&state).unwrap();
    let steps = [1e-4, 1e-4, 1e-4, 1e-5];
    let mut worst: f64 = 0.0;
    for k in 0..x.len() {
        let at = |s: f64, model: &mut Model| {
            let mut y = x.clone();
            y[k] += s * steps[k];
            model.evaluate(&y).unwrap().r
        };
        let (rp, rm) = (at(1.0, &mut model), at(-1.0, &mut model));
        let col_norm = j.column(k).norm();
        for i in 0..model.rows.len() {
            let fd = (rp[i] - rm[i]) / (2.0 * steps[k]);
            let err = (fd - j[(i, k)]).abs();
            // relative to the column (profile rows near zero sensitivity)
            let rel = err / (2e-3 * j[(i, k)].abs() + 2e-4 * col_norm);
            worst = worst.max(rel);
            assert!(
                rel <= 1.0,
                "{} d/d{}: jacobian {} vs differences {fd}",
                model.rows[i].label(),
                model.setup.unknowns[k].name,
                j[(i, k)]
            );
        }
    }
    println!("worst scaled Jacobian error {worst:.3}");
}

/// The protocol's measured file with angle sd `sd_angle` and radius sd `sd_radius`.
fn protocol_text(p: &Protocol, sd_angle: f64, sd_radius: f64) -> String {
    format!(
        "[[experiment]]\npretension = 20.0\ntheta_d_deg = [{}, {sd_angle}]\n\
         [[experiment]]\npretension = 1.5\ntheta_d_deg = [{}, {sd_angle}]\n\
         theta_wm_deg = [{}, {sd_angle}]\ncontact_radius = [{}, {sd_radius}]\n[free]\n\
         {FREE_ENERGIES}\n",
        p.high.theta_d_deg, p.low.theta_d_deg, p.low.theta_wm_deg, p.low.contact_radius
    )
}

#[test]
fn the_estimates_discretization_error_predicts_the_mesh_bias() {
    // exact data from a fine mesh (960 elements: its own error is 1/64 of
    // the fit's at 120), fitted on coarse ones
    let truth = scene(0.5, 0.25).with_elements(960).unwrap();
    let p = Protocol::new(&truth);
    let start = scene(0.4, 0.3).with_elements(120).unwrap();
    let measured = |scale: f64| {
        let text = protocol_text(&p, SD_ANGLE * scale, SD_RADIUS * scale);
        Measured::from_toml_str(&text, Path::new(".")).unwrap()
    };
    let truths = [("surface.gamma_sv", 0.5), ("surface.gamma_sl", 0.25)];
    // 120/60/30 elements: pre-asymptotic, the conservative estimate bounds the bias
    let r = infer(&start, &measured(1.0), None, &FitOptions::default())
        .unwrap()
        .report;
    println!("{}", r.to_table());
    assert_eq!(r.status, "converged", "{:?}", r.message);
    for (k, t) in truths {
        let e = &r.estimates[k];
        let (actual, est) = ((e.value - t).abs(), e.discretization_error.unwrap());
        println!("{k}: mesh bias {actual:.3e}, estimated {est:.3e}");
        assert!(
            actual <= est && est <= 5.0 * actual,
            "{k}: {actual} vs {est}"
        );
    }
    // the same data with 50x smaller sd: the bias now exceeds MAX_BIAS std
    // errors, and the fit says so instead of reporting converged
    let tight = measured(1.0 / 50.0);
    let r = infer(&start, &tight, None, &FitOptions::default())
        .unwrap()
        .report;
    println!("{}", r.to_table());
    assert_eq!(r.status, "mesh too coarse");
    let d = r.discretization.as_ref().unwrap();
    assert!(d.worst_bias > MAX_BIAS && d.elements_needed > 120);
    let msg = r.message.as_deref().unwrap();
    assert!(
        msg.contains("raise mesh.elements") && msg.contains(&d.elements_needed.to_string()),
        "{msg}"
    );
    // on the suggested mesh the check passes, in the asymptotic range, and
    // the estimated error matches the bias against the fine data
    let finer = start.with_elements(d.elements_needed).unwrap();
    let r = infer(&finer, &tight, None, &FitOptions::default())
        .unwrap()
        .report;
    println!("{}", r.to_table());
    assert_eq!(r.status, "converged", "{:?}", r.message);
    let d = r.discretization.as_ref().unwrap();
    assert!(d.asymptotic && d.worst_bias <= MAX_BIAS, "{d:?}");
    for (k, t) in truths {
        let e = &r.estimates[k];
        let (actual, est) = ((e.value - t).abs(), e.discretization_error.unwrap());
        println!("{k}: mesh bias {actual:.3e}, estimated {est:.3e}");
        assert!(
            actual <= 2.0 * est && est <= 2.0 * actual,
            "{k}: {actual} vs {est}"
        );
    }
}
