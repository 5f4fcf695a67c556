//! Issue 11, general hyperelastic membranes (T_s != T_phi): the
//! Mooney–Rivlin and neo-Hookean membranes with the full invariants,
//! verified without a shooting solution — (a) the I2 limit at large
//! pre-stretch at the rate the neglected terms predict, (c) mesh
//! convergence at order 2, (d) the force balance (2.27) with the
//! meridional total tensions, and the natural boundary condition (5.9)
//! emerging at O(h^2). (b), the flat membrane's T0(lambda0), is a unit
//! test of the model crate (`material.rs`).

mod common;
use common::*;
use elastocap_model::material::equibiaxial_tension;
use elastocap_model::{neumann, MembraneLaw, Report, Scene};

/// The default scene (sessile, V = 0.05, T0 = 1.5, gamma_sv = 0.5, Young
/// 75 deg, omega^2 = 10) with the membrane lines `material`.
fn scene_of(material: &str, elements: usize) -> Scene {
    scene(&format!(
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n{material}\n{YOUNG75}[gravity]\nomega2 = 10\n[mesh]\nelements = {elements}\n"
    ))
}

/// A Mooney–Rivlin membrane whose pre-stretch at T0^m = 0.5 is `lambda0`.
fn mooney_rivlin(c1: f64, lambda0: f64) -> String {
    let alpha0 = 0.5 / equibiaxial_tension(c1, lambda0);
    format!("material = \"mooney-rivlin\"\nc1 = {c1}\nalpha0 = {alpha0:e}")
}

/// (a) Against the I2 membrane (3.2) on the same mesh (the discretization
/// errors cancel in the difference): with c1 = 0 the full I2 differs from
/// (lambda_s lambda_phi)^2 by L_s^-2 + L_phi^-2, a part lambda0^-6 of it;
/// with c1 > 0 the I1 term is a part lambda0^-2 of the I2 term. At fixed
/// T0, lambda0^2 ~ T0^m / alpha0, so the rates are alpha0^3 and alpha0.
#[test]
fn mooney_rivlin_approaches_the_i2_membrane_at_the_predicted_rate() {
    let i2 = solve_n(&scene_of("material = \"i2\"", 400), 400).1;
    for (c1, lambdas, rate) in [(0.0, [4.0, 8.0, 16.0], 6.0), (0.5, [8.0, 16.0, 32.0], 2.0)] {
        let d: Vec<[f64; 3]> = lambdas
            .iter()
            .map(|&l0| {
                let (_, r) = solve_n(&scene_of(&mooney_rivlin(c1, l0), 400), 400);
                assert!((r.lambda0.unwrap() - l0).abs() < 1e-12 * l0);
                [
                    (r.theta_d_deg - i2.theta_d_deg).abs(),
                    (r.t_wm - i2.t_wm).abs(),
                    (r.contact_radius - i2.contact_radius).abs(),
                ]
            })
            .collect();
        for q in 0..3 {
            let orders: Vec<f64> = d.windows(2).map(|w| (w[0][q] / w[1][q]).log2()).collect();
            println!(
                "c1 = {c1}, lambda0 {lambdas:?}: |MR - I2| {:.3e} {:.3e} {:.3e}, observed rate in lambda0 {orders:.3?} (predicted {rate})",
                d[0][q], d[1][q], d[2][q]
            );
            let last = orders[orders.len() - 1];
            assert!((last - rate).abs() < 0.25, "c1 {c1}: rate {orders:?}");
        }
    }
}

fn constitutive_balance(r: &Report) -> f64 {
    let c = r.contact_line.unwrap();
    let rad = f64::to_radians;
    let res = neumann::residual(
        1.0,
        rad(r.theta_d_deg),
        rad(r.theta_wm_deg),
        rad(r.theta_dm_deg),
        c.wet.t_s,
        c.dry.t_s,
    );
    res[0].hypot(res[1])
}

/// (c), (d) and (5.9): every residual converges at order 2 on Mooney–Rivlin
/// and neo-Hookean membranes, and the error estimate sees order 2.
#[test]
fn general_membranes_converge_at_order_two() {
    for material in [
        "material = \"mooney-rivlin\"\nc1 = 0.3\nalpha0 = 0.5",
        "material = \"neo-hookean\"\nalpha0 = 2",
    ] {
        let meshes = [200, 400, 800, 1600];
        let reps: Vec<Report> = meshes
            .iter()
            .map(|&n| solve_n(&scene_of(material, n), n).1)
            .collect();
        let series = |f: &dyn Fn(&Report) -> f64| reps.iter().map(f).collect::<Vec<f64>>();
        let contact = series(&|r| r.contact_residual);
        let meridional = series(&|r| r.meridional_residual);
        let balance = series(&constitutive_balance);
        let tension = series(&|r| (r.t_wm - r.contact_line.unwrap().wet.t_s).abs() / r.t_wm);
        for (name, s) in [
            ("(5.9) residual", &contact),
            ("(2.3a) residual", &meridional),
            ("(2.27) with T_s(wet), T_s(dry)", &balance),
            ("|T_wm reaction - T_s(wet)| / T_wm", &tension),
        ] {
            println!(
                "{material:?}: {name} {:.2e} (orders {:.2?})",
                s.iter().copied().fold(0.0, f64::max),
                orders(s)
            );
            assert!(
                orders(s).iter().all(|&o| (o - 2.0).abs() < 0.15),
                "{name}: {s:?}"
            );
        }
        assert!(contact[1] < 1e-4 && balance[1] < 1e-4 && meridional[1] < 1e-4);
        for (r, &n) in reps.iter().zip(&meshes) {
            let e = r.errors.as_ref().expect("an error estimate");
            let p = e.observed_order.unwrap();
            println!(
                "{n} elements: observed order {p:.4}, asymptotic {}",
                e.asymptotic
            );
            // from the default mesh on (its levels 400/200/100) every quantity at order 2
            assert!((p - 2.0).abs() < 0.05, "observed order {p}");
            assert!(e.asymptotic || n < 400, "{n}: {e:?}");
            let c = r.contact_line.unwrap();
            // T_s != T_phi: the law is not equibiaxial
            assert!((c.wet.t_s_m - c.wet.t_phi_m).abs() > 1e-2);
            assert!(r.tm_variation.is_nan() && r.pretension_residual.is_nan());
            assert!(r.status.converged() && r.checks_failed.is_empty());
        }
    }
}

/// The report and profile name lambda0 and the stretches from the
/// unstretched state; the I2 membrane reports them when alpha0 is given;
/// quantities that do not hold for the law are NaN, JSON null.
#[test]
fn report_and_profile_of_a_general_membrane() {
    let s = scene_of("material = \"mooney-rivlin\"\nc1 = 0.3\nalpha0 = 0.5", 200);
    let (sol, r) = solve_n(&s, 200);
    let l0 = s.pre_stretch().unwrap();
    assert_eq!(r.lambda0, Some(l0));
    assert!((0.5 * equibiaxial_tension(0.3, l0) - s.mechanical_pretension()).abs() < 1e-14);
    let c = r.contact_line.unwrap();
    for side in [c.wet, c.dry] {
        assert_eq!(side.stretch_s_total, Some(l0 * side.stretch_s));
        assert_eq!(side.stretch_phi_total, Some(l0 * side.stretch_phi));
    }
    assert!((c.wet.t_s - c.wet.t_s_m - s.gamma_wet()).abs() < 1e-15);
    assert!((c.dry.t_phi - c.dry.t_phi_m - s.gamma_dry()).abs() < 1e-15);
    let json: serde_json::Value = serde_json::to_value(&r).unwrap();
    assert!(json["tm_variation"].is_null() && json["pretension_residual"].is_null());
    assert!(json["contact_residual"].as_f64().unwrap() < 1e-3);
    assert_eq!(json["lambda0"].as_f64(), Some(l0));
    // read back: null is NaN again
    let back: Report = serde_json::from_value(json).unwrap();
    assert!(back.tm_variation.is_nan() && back.lambda0 == Some(l0));
    let p = elastocap_fe::profile::profile(&sol);
    for row in p.rows.iter().filter(|r| r.lambda_s.is_some()) {
        assert_eq!(row.lambda_s_total, Some(l0 * row.lambda_s.unwrap()));
        assert!(row.t_s.unwrap() > 0.0 && row.t_phi.unwrap() > 0.0);
    }
    let csv = elastocap_fe::profile::csv(&sol);
    assert!(csv.starts_with(
        "part,r,z,R,lambda_s,lambda_phi,s,t_s,t_phi,lambda_s_total,lambda_phi_total\n"
    ));
    assert!(r
        .effects
        .contains(&"membrane_strain_mooney_rivlin".to_string()));
    // I2: lambda0 = sqrt(T0^m / alpha0) (3.14) when alpha0 is given, absent otherwise
    let (_, i2) = solve_n(&scene_of("material = \"i2\"\nalpha0 = 0.125", 200), 200);
    assert_eq!(i2.lambda0, Some(2.0));
    assert_eq!(
        i2.contact_line.unwrap().wet.stretch_s_total,
        Some(2.0 * i2.stretch_s_wet)
    );
    let (_, plain) = solve_n(&scene_of("", 200), 200);
    assert_eq!(plain.lambda0, None);
    assert!(plain.contact_line.unwrap().dry.stretch_s_total.is_none());
    assert!(plain.tm_variation < 1e-3 && plain.pretension_residual < 1e-3);
}

/// The swollen (or stiffened) wet membrane: (5.9) no longer gives stretch
/// continuity but a jump. The FE's wet stretch at the contact line
/// converges at O(h^2) to the one (5.9) predicts from the dry side (the
/// wet law's `matching_stretch`), and so does the (5.9) residual; for I2
/// the jump is lambda_s,wet = lambda_s,dry / sqrt(q) (the constant of
/// (5.10a) dropped with the lambda0^-4 terms, see docs/theory.md).
#[test]
fn swollen_wet_membrane_jumps_in_stretch_as_5_9_predicts() {
    for (material, q) in [
        ("material = \"i2\"", 0.5),
        ("material = \"i2\"", 2.0),
        ("material = \"mooney-rivlin\"\nc1 = 0.3\nalpha0 = 0.5", 0.5),
        ("material = \"neo-hookean\"\nalpha0 = 2", 0.7),
    ] {
        let q: f64 = q;
        let text = format!("{material}\nwet_alpha0_ratio = {q}");
        let meshes = [200, 400, 800, 1600];
        let mut mismatch = Vec::new();
        let mut residual = Vec::new();
        let mut jump = 0.0;
        for &n in &meshes {
            let s = scene_of(&text, n);
            let (_, r) = solve_n(&s, n);
            assert!(
                r.status.converged() && r.checks_failed.is_empty(),
                "{text}: {r:?}"
            );
            assert!(r.effects[1].ends_with("_swollen"), "{:?}", r.effects);
            let m = s.membrane().unwrap();
            let c = r.contact_line.unwrap();
            let lp = c.wet.stretch_phi;
            let predicted = m
                .wet_law()
                .matching_stretch(m.law().contact_invariant(c.dry.stretch_s, lp), lp)
                .expect("(5.9) has a wet stretch");
            mismatch.push((c.wet.stretch_s - predicted).abs() / predicted);
            residual.push(r.contact_residual);
            jump = (c.wet.stretch_s - c.dry.stretch_s) / c.dry.stretch_s;
            if material.contains("i2") {
                let ratio = c.wet.stretch_s / c.dry.stretch_s;
                assert!(
                    (ratio * q.sqrt() - 1.0).abs() < 1e-3,
                    "{text}: ratio {ratio}"
                );
                // (5.13) no longer holds: T^m jumps by sqrt(q)
                assert!((c.wet.t_s_m / c.dry.t_s_m - q.sqrt()).abs() < 1e-3);
            }
        }
        println!(
            "{text:?}: jump {jump:.4}, |lambda_s,wet - (5.9) prediction| [{}] (orders {:.2?}), (5.9) residual [{}] (orders {:.2?})",
            sci(&mismatch),
            orders(&mismatch),
            sci(&residual),
            orders(&residual)
        );
        assert!(jump.abs() > 0.02, "{text}: a jump {jump}");
        for s in [&mismatch, &residual] {
            assert!(
                orders(s).iter().all(|&o| (o - 2.0).abs() < 0.2),
                "{text}: {s:?}"
            );
        }
        assert!(mismatch[1] < 1e-4 && residual[1] < 1e-4);
    }
}

/// (e) The zero-gravity limit: the wet membrane of a general law is no
/// spherical cap; the FE agrees with the shooting of (2.3) with the same
/// laws (`elastocap_shoot::general`) within the solvers' own error
/// estimates (the `verify` comparison), sessile and pendent, swollen too,
/// and its distance to the shooting falls at O(h^2).
#[test]
fn zero_gravity_general_membranes_match_the_general_shooting() {
    for kind in ["sessile", "pendent"] {
        for material in [
            "material = \"mooney-rivlin\"\nc1 = 0.3\nalpha0 = 0.5",
            "material = \"neo-hookean\"\nalpha0 = 2",
            "material = \"mooney-rivlin\"\nc1 = 0.0\nalpha0 = 0.2\nwet_alpha0_ratio = 0.5",
            "material = \"i2\"\nwet_alpha0_ratio = 0.5",
        ] {
            let text = |n: usize| {
                format!(
                    "kind = \"{kind}\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n{material}\n{YOUNG75}[mesh]\nelements = {n}\n"
                )
            };
            let g = elastocap_app::compare::general_reference(&scene(&text(400)))
                .expect("a general membrane at zero gravity")
                .expect("the general shooting converges");
            assert!(g.wet_curvature_spread > 1e-4 || material.contains("i2"));
            let mut dist = Vec::new();
            for n in [200, 400, 800] {
                let (_, r) = solve_n(&scene(&text(n)), n);
                let rows = elastocap_app::compare::compare_general(&r, &g);
                if n == 400 {
                    for row in &rows {
                        assert!(row.pass, "{kind} {material:?}: {row:?}");
                    }
                }
                dist.push(
                    (r.theta_d_deg - g.theta_d_deg)
                        .abs()
                        .max((r.contact_radius - g.contact_radius).abs() * 100.0),
                );
            }
            println!(
                "{kind} {material:?}: FE - general shooting [{}] (orders {:.2?})",
                sci(&dist),
                orders(&dist)
            );
            assert!(
                orders(&dist).iter().all(|&o| (o - 2.0).abs() < 0.3),
                "{dist:?}"
            );
        }
    }
}

/// The profile's stretch at the triple point is the report's (both
/// extrapolated from the two nearest element midpoints), not the end
/// element's value.
#[test]
fn profile_stretch_at_the_triple_point_is_extrapolated() {
    for material in [
        "material = \"i2\"",
        "material = \"neo-hookean\"\nalpha0 = 2",
    ] {
        let (sol, r) = solve_n(&scene_of(material, 400), 400);
        let p = elastocap_fe::profile::profile(&sol);
        let wet: Vec<_> = p
            .rows
            .iter()
            .filter(|x| x.curve == elastocap_model::Curve::Wet)
            .collect();
        let dry: Vec<_> = p
            .rows
            .iter()
            .filter(|x| x.curve == elastocap_model::Curve::Dry)
            .collect();
        let (w, d) = (wet[wet.len() - 1], dry[0]);
        assert!(
            (w.lambda_s.unwrap() - r.stretch_s_wet).abs() < 1e-12,
            "{w:?} {}",
            r.stretch_s_wet
        );
        assert!(
            (d.lambda_s.unwrap() - r.stretch_s_dry).abs() < 1e-12,
            "{d:?} {}",
            r.stretch_s_dry
        );
        // the arc length starts at each curve's start and grows
        assert_eq!(wet[0].s, 0.0);
        assert!(wet.windows(2).all(|x| x[1].s > x[0].s));
    }
}

/// Numbers in scientific notation, for the printed tables.
fn sci(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.2e}"))
        .collect::<Vec<_>>()
        .join(", ")
}
