//! Issue 11 (e) with gravity: the FE on general membranes (Mooney–Rivlin
//! c1 = 0.5, neo-Hookean, a swollen wet part) with omega2 = 1 and 10,
//! sessile and pendent, against the general-membrane shooting with gravity
//! (`elastocap_shoot::general::with_gravity`, through `verify`'s
//! `general_reference`): at 400 elements every compared quantity agrees
//! within the FE's own error estimate (the `verify` rows), and the FE's
//! distance to the shooting falls at O(h^2) from 400 to 1600 elements.

mod common;
use common::*;

const MATERIALS: [&str; 3] = [
    "material = \"mooney-rivlin\"\nc1 = 0.5\nalpha0 = 0.5",
    "material = \"neo-hookean\"\nalpha0 = 2",
    "material = \"mooney-rivlin\"\nc1 = 0.5\nalpha0 = 0.5\nwet_alpha0_ratio = 0.5",
];

/// FE minus shooting, each in its unit: theta_d, theta_wm, theta_dm
/// (degrees), T_s wet, T_s dry, a, apex height.
fn distances(r: &elastocap_model::Report, g: &elastocap_shoot::general::GeneralReport) -> [f64; 7] {
    [
        (r.theta_d_deg - g.theta_d_deg).abs(),
        (r.theta_wm_deg - g.theta_wm_deg).abs(),
        (r.theta_dm_deg - g.theta_dm_deg).abs(),
        (r.t_wm - g.t_s_wet).abs(),
        (r.t_dm - g.t_s_dry).abs(),
        (r.contact_radius - g.contact_radius).abs(),
        (r.apex_height - g.apex_height).abs(),
    ]
}

const NAMES: [&str; 7] = [
    "theta_d", "theta_wm", "theta_dm", "T_wm", "T_dm", "a", "apex",
];

/// The same quantities in the shooting report.
const SHOOT_NAMES: [&str; 7] = [
    "theta_d_deg",
    "theta_wm_deg",
    "theta_dm_deg",
    "t_s_wet",
    "t_s_dry",
    "contact_radius",
    "apex_height",
];

#[test]
fn general_membranes_with_gravity_match_the_general_shooting() {
    let mut worst_order = f64::INFINITY;
    for kind in ["sessile", "pendent"] {
        for material in MATERIALS {
            for omega2 in [1.0, 10.0] {
                let text = |n: usize| {
                    format!(
                        "kind = \"{kind}\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n{material}\n{YOUNG75}[gravity]\nomega2 = {omega2}\n[mesh]\nelements = {n}\n"
                    )
                };
                let tag = format!("{kind} {material:?} omega2 = {omega2}");
                let g = elastocap_app::compare::general_reference(&scene(&text(400)))
                    .expect("a general membrane")
                    .unwrap_or_else(|e| panic!("{tag}: {e}"));
                assert_eq!(g.omega2, omega2);
                // gravity loads the dry membrane: it is not flat
                assert!(g.theta_dm_deg.abs() > 0.1, "{tag}");
                let mut dist = Vec::new();
                for n in [400, 800, 1600] {
                    let (_, r) = solve_n(&scene(&text(n)), n);
                    if n == 400 {
                        for row in elastocap_app::compare::compare_general(&r, &g) {
                            assert!(row.pass, "{tag}: {row:?}");
                        }
                    }
                    dist.push(distances(&r, &g));
                }
                for (q, name) in NAMES.iter().enumerate() {
                    let d: Vec<f64> = dist.iter().map(|x| x[q]).collect();
                    // a distance at the solvers' accuracy (3 times the
                    // shooting's estimate, or the FE's Newton floor of 1e-7
                    // deg, 1e-9 relative) carries no order: the membrane
                    // FE's theta_dm reaches it by 1600 elements
                    let value = g.quantity(SHOOT_NAMES[q]).unwrap_or(1.0).abs().max(1.0);
                    let newton = if q < 3 { 1e-7 } else { 1e-9 * value };
                    let floor = (3.0
                        * g.errors.as_ref().map_or(f64::NAN, |e| e.of(SHOOT_NAMES[q])))
                    .max(newton);
                    let d: Vec<f64> = d
                        .into_iter()
                        .take_while(|&x| x > floor || x.is_nan())
                        .collect();
                    if d.len() < 3 {
                        println!("{tag}: {name} at the shooting's accuracy ({floor:.1e}) by 1600 elements");
                        continue;
                    }
                    let o = orders(&d);
                    println!(
                        "{tag}: {name} |FE - shooting| {:.2e} {:.2e} {:.2e} (orders {o:.2?})",
                        d[0], d[1], d[2]
                    );
                    // each distance falls at least about like h^2 (faster
                    // where its O(h^2) constant is small: T_dm up to 2.8)
                    assert!(o.iter().all(|&o| o > 1.75), "{tag} {name}: {d:?}");
                    worst_order = worst_order.min(o[0].min(o[1]));
                }
                // the largest distance (angles in degrees, tensions and a
                // x 100) at O(h^2); the apex height alone converges at an
                // observed 1.86-1.89 (as on the I2 membrane against the
                // Appendix C shooting: an FE property)
                let big: Vec<f64> = dist
                    .iter()
                    .map(|x| {
                        let scaled = [x[0], x[1], x[2], 100.0 * x[3], 100.0 * x[4], 100.0 * x[5]];
                        scaled.iter().fold(0.0_f64, |m, &v| m.max(v))
                    })
                    .collect();
                let o = orders(&big);
                println!(
                    "{tag}: largest distance {:.2e} {:.2e} {:.2e} (orders {o:.3?})",
                    big[0], big[1], big[2]
                );
                assert!(o.iter().all(|&o| (o - 2.0).abs() < 0.1), "{tag}: {big:?}");
            }
        }
    }
    println!("lowest observed order: {worst_order:.3}");
}

/// The same fold seen from both sides: the FE's V_max of a pendent drop
/// at omega2 = 10 (continuation in V) is where the shooting's branch in
/// omega2 at that volume turns back at omega2_max = 10, to the FE's
/// accuracy; `verify` calls both "fold" (the same physical reason).
#[test]
fn pendent_fold_in_volume_is_the_fold_in_gravity() {
    use elastocap_model::NoEquilibrium;
    let text = |v: f64| {
        format!(
            "kind = \"pendent\"\n[drop]\nvolume = {v}\n[membrane]\npretension = 1.5\n{}\n{YOUNG75}[gravity]\nomega2 = 10\n[mesh]\nelements = 400\n",
            MATERIALS[0]
        )
    };
    let too_big = scene(&text(0.15));
    let (sol, _) = elastocap_fe::solve(&too_big).unwrap();
    assert!(!sol.converged());
    let Some(NoEquilibrium::Fold { limit: v_max, .. }) = sol.outcome().reason() else {
        panic!("{:?}", sol.outcome().reason())
    };
    let fold = |v: f64| match elastocap_app::compare::general_reference(&scene(&text(v))) {
        Some(Err(e)) => match e.reason() {
            Some(NoEquilibrium::Fold { limit, .. }) => *limit,
            _ => panic!("{e}"),
        },
        other => panic!("{v}: {other:?}"),
    };
    assert!(fold(0.15) < 10.0);
    // at V slightly above V_max the shooting's omega2_max is slightly below 10
    let w = fold(v_max * (1.0 + 1e-4));
    println!("FE V_max = {v_max:.9} at omega2 = 10; shooting omega2_max(1.0001 V_max) = {w:.9}");
    assert!(w < 10.0 && w > 9.99, "{w}");
}
