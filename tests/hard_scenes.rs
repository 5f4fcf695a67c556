//! Issue #4: the hard-scene catalog of data/scenes/hard/. Each scene either
//! converges (KKT residual <= 1e-10, a stable minimum, agreeing with the
//! shooting cross-check or the closed form) or fails with a typed error or
//! status that states the physical reason.

mod common;
use common::*;
use elastocap_fe::{Settings, Solution, Solver, Status};
use elastocap_model::{NoEquilibrium, Scene, SceneError};

fn hard(name: &str) -> Result<Scene, SceneError> {
    let path = format!(
        "{}/../../data/scenes/hard/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Scene::from_file(std::path::Path::new(&path))
}

fn solve_at(scene: &Scene, elements: usize) -> Solution {
    let s = scene.with_elements(elements).unwrap();
    Solver::new(Settings::default())
        .unwrap()
        .solve(&s)
        .expect("solve starts")
}

/// V_max of a fold found by the solve (the typed reason's limit).
fn fold_volume(sol: &Solution) -> Option<f64> {
    match sol.outcome().reason().cloned() {
        Some(NoEquilibrium::Fold { limit, .. }) => Some(limit),
        _ => None,
    }
}

fn segments_cross(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let orient = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    };
    let (o1, o2, o3, o4) = (
        orient(a, b, c),
        orient(a, b, d),
        orient(c, d, a),
        orient(c, d, b),
    );
    o1 * o2 < 0.0 && o3 * o4 < 0.0
}

/// No node beyond the clamp circle, no curve through itself or another.
fn assert_geometry_sane(sol: &Solution, name: &str) {
    let c = sol.mesh().curves(sol.u());
    let all: Vec<&Vec<[f64; 2]>> = vec![&c.drop, &c.wet, &c.dry];
    for curve in &all {
        assert!(
            curve.iter().all(|x| x[0] >= 0.0 && x[0] <= 1.0 + 1e-12),
            "{name}: node past the clamp or the axis"
        );
    }
    let segs: Vec<([f64; 2], [f64; 2])> = all
        .iter()
        .flat_map(|c| c.windows(2).map(|w| (w[0], w[1])))
        .collect();
    for i in 0..segs.len() {
        for j in i + 2..segs.len() {
            assert!(
                !segments_cross(segs[i].0, segs[i].1, segs[j].0, segs[j].1),
                "{name}: curves cross (segments {i}, {j})"
            );
        }
    }
}

fn agree_with_shooting(name: &str, elements: usize) -> elastocap_model::Report {
    let s = hard(name).unwrap();
    let sol = solve_at(&s, elements);
    assert!(sol.converged(), "{name}: {:?}", sol.status());
    assert!(
        sol.info().kkt_residual() <= 1e-10 && sol.info().stable(),
        "{name}"
    );
    assert_geometry_sane(&sol, name);
    let fe = elastocap_fe::report::report(&sol);
    let sh = elastocap_shoot::shoot(&s, &elastocap_shoot::ShootSettings::default())
        .unwrap_or_else(|e| panic!("{name}: shooting: {e}"));
    let d = diffs(&fe, &sh);
    println!(
        "{name} ({elements} elements): theta_d {:.4} deg, theta_wm {:.4}, theta_dm {:.4}, continuation: {}; FE - shooting {:?}",
        fe.theta_d_deg,
        fe.theta_wm_deg,
        fe.theta_dm_deg,
        sol.info().continuation().map_or("none".into(), |c| c.describe()),
        d.iter().map(|x| format!("{x:.1e}")).collect::<Vec<_>>()
    );
    assert!(d[..3].iter().all(|&x| x < 1e-4), "{name}: angles {d:?}");
    assert!(
        d[3..].iter().all(|&x| x < 1e-5),
        "{name}: tensions / radius {d:?}"
    );
    fe
}

#[test]
fn obtuse_drops_converge_and_agree() {
    let r = agree_with_shooting("obtuse-150", 1600);
    assert!(r.theta_d_deg > 145.0);
    let r = agree_with_shooting("obtuse-gsl075", 400);
    assert!(r.theta_d_deg > 120.0);
}

#[test]
fn tiny_drop_and_pancake_and_slack_membrane() {
    agree_with_shooting("tiny", 400);
    agree_with_shooting("pancake", 1600);
    // T0 - 2 gamma_sv = 1e-3: reached by continuation in pre-tension
    agree_with_shooting("slack", 1600);
}

#[test]
fn zero_gravity_given_explicitly_matches_closed_form() {
    let s = hard("no-gravity").unwrap();
    let sol = solve_at(&s, 400);
    assert!(sol.converged());
    assert!(
        sol.effects().iter().any(|e| e == "gravity"),
        "omega2 = 0 given: the term exists (and vanishes)"
    );
    let r = elastocap_fe::report::report(&sol);
    let z = elastocap_model::zero_gravity::solve(&s).unwrap();
    assert!((r.theta_d_deg.to_radians() - z.theta_d).abs() < 1e-4);
    assert!((r.contact_radius - z.contact_radius).abs() / z.contact_radius < 1e-5);
}

#[test]
fn rigid_limit_recovers_young_and_flat_membrane() {
    let r = agree_with_shooting("rigid", 400);
    assert!(
        (r.theta_d_deg - 75.0).abs() < 0.05,
        "theta_d {}",
        r.theta_d_deg
    );
    assert!(r.theta_wm_deg.abs() < 0.05 && r.theta_dm_deg.abs() < 0.05);
}

#[test]
fn refused_scenes_state_the_physical_reason() {
    let e = hard("compression").unwrap_err().to_string();
    assert!(e.contains("compression") && e.contains("wrinkle"), "{e}");
    let e = hard("complete-wetting").unwrap_err().to_string();
    assert!(e.contains("complete wetting"), "{e}");
}

#[test]
fn neumann_triangle_at_the_edge_of_closing() {
    // just above: converges, and to the zero-gravity closed form under refinement
    let s = hard("neumann-edge-closing").unwrap();
    let z = elastocap_model::zero_gravity::solve(&s).unwrap();
    assert!(z.t_m > 0.5 && z.t_m < 0.52);
    let mut errs = vec![];
    for n in [1600, 6400] {
        let sol = solve_at(&s, n);
        assert!(
            sol.converged() && sol.info().stable(),
            "{n}: {:?}",
            sol.status()
        );
        let r = elastocap_fe::report::report(&sol);
        errs.push((r.theta_d_deg.to_radians() - z.theta_d).abs());
        println!(
            "edge, {n} elements: theta_d {:.5} deg (closed form {:.5}), theta_wm {:.4} deg",
            r.theta_d_deg,
            z.theta_d.to_degrees(),
            r.theta_wm_deg
        );
    }
    assert!(errs[1] < 1e-4 && errs[0] / errs[1] > 8.0, "{errs:?}");
    // just below: no equilibrium, the drop would engulf the membrane
    let s = hard("neumann-edge-open").unwrap();
    assert!(elastocap_model::zero_gravity::solve(&s).is_err());
    let sol = solve_at(&s, 400);
    assert_eq!(sol.status(), Status::NoEquilibrium);
    assert!(matches!(
        sol.outcome().reason(),
        Some(NoEquilibrium::NeumannOpen { .. })
    ));
}

#[test]
fn past_the_maximum_volume_no_equilibrium_is_reported() {
    for (name, lo, hi) in [
        ("pendent-too-large", 0.13, 0.15),
        ("large-0.5", 0.30, 0.33),
        ("pouch-2", 0.95, 1.05),
    ] {
        let s = hard(name).unwrap();
        let sol = solve_at(&s, 400);
        assert_eq!(sol.status(), Status::NoEquilibrium, "{name}");
        let c = sol.info().continuation().unwrap();
        let vmax = fold_volume(&sol).expect("a fold is detected");
        println!("{name}: {}", c.describe());
        assert!(
            vmax > lo && vmax < hi && vmax >= c.reached_volume,
            "{name}: V_max {vmax}"
        );
        assert!(
            sol.scene().volume() < s.volume(),
            "the report is the reached state, not a wrong shape at the target"
        );
        assert_geometry_sane(&sol, name);
    }
}

#[test]
fn deep_pouch_before_the_fold_matches_the_paper() {
    // the Fig 3 setting at V = 0.94: the dry membrane leaves at about 51 deg, the drop angle about 29 deg
    let s = hard("pouch-2").unwrap().with_volume(0.94).unwrap();
    let sol = solve_at(&s, 400);
    assert!(sol.converged() && sol.info().stable());
    assert_geometry_sane(&sol, "pouch at 0.94");
    let r = elastocap_fe::report::report(&sol);
    println!(
        "pouch V = 0.94: theta_d {:.3} deg, theta_dm {:.3} deg, theta_wm {:.3} deg",
        r.theta_d_deg, r.theta_dm_deg, r.theta_wm_deg
    );
    assert!((r.theta_dm_deg - 51.0).abs() < 1.0 && (r.theta_d_deg - 29.0).abs() < 1.0);
    // the membrane is no graph over r: the wet membrane's r decreases somewhere
    let c = sol.mesh().curves(sol.u());
    let min_z = c.wet.iter().map(|x| x[1]).fold(f64::INFINITY, f64::min);
    assert!(min_z < -0.5, "deep pouch: {min_z}");
    let _ = scene_with; // shared helpers
}

#[test]
fn rigid_limit_drop_shape_is_the_bashforth_adams_drop() {
    let s = hard("rigid").unwrap();
    let sol = solve_at(&s, 400);
    assert!(sol.converged());
    let r = elastocap_fe::report::report(&sol);
    let young = s.surface().unwrap().young_angle();
    let ba = elastocap_shoot::rigid_sessile_drop(
        s.volume(),
        young,
        s.omega2(),
        1.0,
        &elastocap_shoot::ShootSettings::default(),
    )
    .unwrap();
    let c = sol.mesh().curves(sol.u());
    let z_tp = c.drop[c.drop.len() - 1][1];
    let height = c.drop[0][1] - z_tp;
    println!(
        "rigid: FE a = {:.8}, height = {:.8}; Bashforth-Adams a = {:.8}, height = {:.8}",
        r.contact_radius, height, ba.contact_radius, ba.height
    );
    assert!((r.contact_radius - ba.contact_radius).abs() / ba.contact_radius < 2e-5);
    // the membrane at T0 = 1e4 still sags by O(1/T0): theta_wm ~ 0.007 deg, i.e. ~2e-5 in height
    assert!((height - ba.height).abs() / ba.height < 1e-4);
    // the whole meridian, node by node at equal arc-length fractions
    let n = c.drop.len() - 1;
    let mut worst = 0.0f64;
    for (i, x) in c.drop.iter().enumerate() {
        let p = ba.point_at_arc_fraction(i as f64 / n as f64);
        worst = worst.max((x[0] - p[0]).hypot(x[1] - z_tp - p[1]));
    }
    println!("rigid: largest distance between the FE drop and the rigid-plane drop {worst:.2e}");
    assert!(worst < 1e-4 * ba.contact_radius, "{worst}");
}

#[test]
fn fe_maximum_volume_matches_the_shooting_fold() {
    let s = hard("pendent-too-large").unwrap();
    let sol = solve_at(&s, 400);
    let vmax_fe = fold_volume(&sol).expect("fold");
    let mv = elastocap_shoot::pendent_max_volume(&s, &elastocap_shoot::ShootSettings::default())
        .unwrap();
    println!("pendent V_max: FE {vmax_fe:.6}, shooting {:.8}", mv.volume);
    assert!((vmax_fe - mv.volume).abs() / mv.volume < 2e-3);
    match elastocap_shoot::shoot(&s, &elastocap_shoot::ShootSettings::default()) {
        Err(e) => assert!(e.to_string().contains("detach"), "{e}"),
        Ok(_) => panic!("shooting found a pendent equilibrium past V_max"),
    }
}
