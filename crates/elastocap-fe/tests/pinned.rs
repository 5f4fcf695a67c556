//! A pinned contact line as a constraint of the minimization (issue 20):
//! the FE's pinned states against the shooting's (`elastocap-shoot`, the
//! same shipped scenes), within the FE's own error estimates; the pinned
//! solve is `family`'s member at the same A; the multiplier is the
//! derivative of the constrained minimum energy in the pinned coordinate;
//! on a plane it is cos theta_Y - cos theta_d.

use elastocap_fe::{pinning, Request, Settings, Solution, SolveError, Solver};
use elastocap_model::{Pin, Quantity, Report, Scene};
use elastocap_shoot::ShootSettings;

fn data(path: &str) -> Scene {
    let p = format!(
        "{}/../../data/scenes/pinned/{path}",
        env!("CARGO_MANIFEST_DIR")
    );
    Scene::from_toml_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// plane.toml without its angles: the line pinned at a = 0.30 whatever
/// its force (with them it advances).
fn plane_pinned() -> Scene {
    let text = std::fs::read_to_string(format!(
        "{}/../../data/scenes/pinned/plane.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let kept: String = text
        .lines()
        .filter(|l| !l.contains("ing_angle_deg"))
        .map(|l| format!("{l}\n"))
        .collect();
    Scene::from_toml_str(&kept).unwrap()
}

fn solve(scene: &Scene) -> (Solution, Report) {
    let (sol, rep) = elastocap_fe::solve(scene).unwrap();
    assert!(
        sol.converged(),
        "{} {:?}",
        sol.status(),
        sol.outcome().not_resolved()
    );
    (sol, rep)
}

/// Every quantity of `names` within 3 (FE + shooting estimates) of the
/// shooting's; each FE estimate below `largest` (so that a useless
/// estimate cannot pass). Returns the largest difference / FE estimate.
fn agree(fe: &Report, sh: &Report, names: &[&str], largest: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for &q in names {
        let (a, b) = (fe.quantity(q).unwrap(), sh.quantity(q).unwrap());
        let (ea, eb) = (
            fe.error_of(q.parse().unwrap()),
            sh.error_of(q.parse().unwrap()),
        );
        let eb = if eb.is_finite() { eb } else { 0.0 };
        println!(
            "{q:>20} fe {a:.10} +- {ea:.2e}  shooting {b:.10} +- {eb:.1e}  diff {:.2e}",
            (a - b).abs()
        );
        assert!(ea.is_finite() && ea <= largest, "{q}: estimate {ea}");
        assert!(
            (a - b).abs() <= 3.0 * (ea + eb) + 1e-12,
            "{q}: {a} vs {b} (estimates {ea}, {eb})"
        );
        if ea > 0.0 {
            worst = worst.max((a - b).abs() / ea);
        }
    }
    worst
}

const MEMBRANE_PINNED: [&str; 11] = [
    "theta_d_deg",
    "theta_wm_deg",
    "contact_radius",
    "contact_reference",
    "apex_height",
    "pressure",
    "energy",
    "t_m",
    "pinning_force",
    "stretch_jump_signed",
    "drop_area",
];

#[test]
fn a_line_pinned_on_a_membrane_agrees_with_the_shooting() {
    let scene = data("membrane.toml");
    let (_sol, fe) = solve(&scene);
    let e = fe.errors.as_ref().unwrap();
    assert!(e.asymptotic, "{:?}", e.unresolved);
    // the pin's own quantities are estimated over the levels like the rest
    for q in ["pinning_force", "stretch_jump_signed", "drop_area"] {
        assert!(
            e.estimates.contains_key(q) && e.orders.contains_key(q),
            "{q}"
        );
    }
    let c = fe.contact.unwrap();
    assert_eq!(c.contact_state, elastocap_model::ContactState::Pinned);
    assert_eq!(fe.contact_reference, 0.30);
    let (sh, a_free) = elastocap_shoot::pinned_at(&scene, 0.30, &ShootSettings::default()).unwrap();
    // pinned inside the free line (A_free 0.354): it would advance, f > 0
    assert!(a_free > 0.35 && c.pinning_force > 0.1 && c.stretch_jump_signed > 0.3);
    let worst = agree(&fe, &sh, &MEMBRANE_PINNED, 1e-3);
    println!("largest |FE - shooting| / FE estimate: {worst:.2}");
}

#[test]
fn a_line_pinned_on_a_plane_agrees_with_the_shooting_and_its_angle() {
    let scene = plane_pinned();
    let (_sol, fe) = solve(&scene);
    let sh = elastocap_shoot::pinned_state(&scene, &ShootSettings::default()).unwrap();
    let names = [
        "theta_d_deg",
        "contact_radius",
        "apex_height",
        "pressure",
        "energy",
        "pinning_force",
        "drop_area",
    ];
    agree(&fe, &sh, &names, 1e-4);
    assert!(
        fe.theta_d_deg > 90.0,
        "pinned at 0.30 inside a = 0.43: steep"
    );
    // f = cos theta_Y - cos theta_d: the multiplier against the reaction's angle
    let f = fe.contact.unwrap().pinning_force;
    let cos_y = scene.surface().unwrap().cos_young();
    let by_angle = cos_y - fe.theta_d_deg.to_radians().cos();
    let allowed = fe.error_of(elastocap_model::Quantity::PinningForce)
        + fe.error_of(elastocap_model::Quantity::ThetaD).to_radians()
            * fe.theta_d_deg.to_radians().sin();
    println!("f {f:.12} cos_Y - cos theta_d {by_angle:.12} allowed {allowed:.1e}");
    assert!((f - by_angle).abs() <= 3.0 * allowed, "{f} vs {by_angle}");
    assert!(
        fe.force_balance_residual < 1e-6,
        "{}",
        fe.force_balance_residual
    );
}

/// `family`'s member at A (the free scene, A frozen) and the scene pinned
/// at A are one state.
#[test]
fn a_pinned_line_is_the_family_member_at_its_reference_radius() {
    let scene = data("membrane.toml");
    for a in [0.30, 0.40] {
        let pinned = scene.with_pin(Some(a)).unwrap();
        let (_, p) = solve(&pinned);
        let free = scene.with_pin(None).unwrap();
        let mut solver = Solver::new(Settings::default()).unwrap();
        let m = solver
            .solve_request(&Request::new(&free).with_frozen_contact_reference(a))
            .unwrap();
        assert!(m.converged(), "{}", m.status());
        let f = elastocap_fe::report::report(&m);
        assert_eq!(f.elements, p.elements);
        for q in [
            "theta_d_deg",
            "theta_wm_deg",
            "contact_radius",
            "apex_height",
            "energy",
            "t_wm",
            "t_dm",
            "stretch_s_wet",
            "stretch_s_dry",
        ] {
            let (x, y) = (p.quantity(q).unwrap(), f.quantity(q).unwrap());
            println!(
                "A {a} {q:>16} pinned {x:.12} family {y:.12} diff {:.1e} est {:.1e}",
                (x - y).abs(),
                p.error_of(q.parse().unwrap())
            );
            assert!(
                (x - y).abs() <= 1e-3 * p.error_of(q.parse().unwrap()) + 1e-11 * x.abs().max(1.0),
                "{q}: {x} vs {y}"
            );
        }
        // the family member's report carries no contact fields (a free scene)
        assert!(f.contact.is_none() && p.contact.is_some());
        // and the force the family member's multiplier gives is the pinned one's
        let mu = pinning::multiplier(&m).unwrap();
        let fm = pinning::pinning_force(mu, f.contact_radius);
        assert!(
            (fm - p.contact.unwrap().pinning_force).abs()
                <= 1e-3 * p.error_of(elastocap_model::Quantity::PinningForce)
        );
        if a > 0.354 {
            // outside the free line: it would recede, the stretch jump negative
            assert!(fm < 0.0 && p.contact.unwrap().stretch_jump_signed < 0.0);
        }
    }
}

/// The multiplier mu = dL/du_k is dH_T*/dx_pin, the derivative of the
/// constrained minimum energy (the envelope theorem): a central difference
/// of H_T* over pinned solves on one mesh (warm starts; the membrane's
/// without re-guiding, one discrete problem; the plane's moved triple
/// point drags the drop off its guide, which one re-guiding restores).
#[test]
fn the_multiplier_is_the_derivative_of_the_constrained_minimum_energy() {
    for (name, x0) in [("membrane.toml", 0.30), ("plane.toml", 0.30)] {
        let scene = if name == "plane.toml" {
            plane_pinned()
        } else {
            data(name)
        };
        let scene = scene.with_elements(400).unwrap();
        let mut solver = Solver::new(Settings::default().with_tolerance(1e-13)).unwrap();
        let sol = solver.solve(&scene).unwrap();
        assert!(sol.equilibrium(), "{}", sol.status());
        let mu = pinning::multiplier(&sol).unwrap();
        let reguides = if name == "plane.toml" { 1 } else { 0 };
        let settings = Settings::default()
            .with_tolerance(1e-13)
            .with_max_reguides(reguides)
            .with_error_estimate(false);
        let energy = |x: f64| {
            let s = scene.with_pin(Some(x)).unwrap();
            let mut solver = Solver::new(settings.clone()).unwrap();
            let out = solver
                .solve_request(&Request::new(&s).with_start(sol.state()))
                .unwrap();
            assert!(
                out.equilibrium() && out.info().reguides() <= reguides,
                "{}",
                out.status()
            );
            out.info().energy()
        };
        // the difference's error falls as h^2 (1.7e-3 ... 1.7e-7 on the
        // membrane for h = 1e-2 ... 1e-4) down to the solves' noise
        let mut last = f64::INFINITY;
        for h in [1e-3, 1e-4, 1e-5] {
            let fd = (energy(x0 + h) - energy(x0 - h)) / (2.0 * h);
            let rel = (fd - mu).abs() / mu.abs();
            println!("{name}: mu {mu:.12} central difference (h = {h:e}) {fd:.12} rel {rel:.1e}");
            assert!(
                rel < 3e-5 && (rel < 1e-6 || rel < 0.03 * last),
                "{name} h {h}: {fd} vs {mu}"
            );
            last = rel;
        }
        // one discrete problem: to the solves' noise; the plane's re-guided
        // solves are each their own guide's (3e-7 measured)
        let floor = if reguides == 0 { 1e-8 } else { 1e-6 };
        assert!(last < floor, "{name}: {last}");
    }
}

#[test]
fn a_needle_and_a_frozen_request_on_a_pinned_scene_are_refused() {
    let mut solver = Solver::new(Settings::default()).unwrap();
    let e = solver.solve(&data("needle.toml")).unwrap_err();
    assert!(
        matches!(
            e,
            SolveError::Request {
                field: "substrate.needle",
                ..
            }
        ),
        "{e}"
    );
    let scene = data("membrane.toml");
    assert!(matches!(scene.pin(), Some(Pin::Reference(_))));
    let e = solver
        .solve_request(&Request::new(&scene).with_frozen_contact_reference(0.3))
        .unwrap_err();
    assert!(e.to_string().contains("pinned"), "{e}");
}

fn text(path: &str) -> String {
    let p = format!(
        "{}/../../data/scenes/pinned/{path}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(p).unwrap()
}

/// A line whose force passes a bound slides there: the FE's state held
/// where its force is the bound's, against the shooting's sliding state
/// (plane.toml advances at theta_A = 60 deg; the membrane scene pinned at
/// A = 0.30 advances past theta_A = 85 deg, and pinned at 0.42 recedes
/// past theta_R = 70 deg).
#[test]
fn a_line_past_its_bound_slides_as_the_shooting_s() {
    use elastocap_model::ContactState::{Advancing, Receding};
    let membrane = text("membrane.toml");
    let cases = [
        (data("plane.toml"), Advancing),
        (
            Scene::from_toml_str(
                &membrane.replace("advancing_angle_deg = 95", "advancing_angle_deg = 85"),
            )
            .unwrap(),
            Advancing,
        ),
        (
            Scene::from_toml_str(
                &membrane
                    .replace("contact_reference = 0.30", "contact_reference = 0.42")
                    .replace("receding_angle_deg = 55", "receding_angle_deg = 70"),
            )
            .unwrap(),
            Receding,
        ),
    ];
    for (scene, state) in cases {
        let (sol, fe) = solve(&scene);
        let c = fe.contact.unwrap();
        assert_eq!(c.contact_state, state);
        assert_eq!(sol.outcome().sliding(), Some(state));
        let h = scene.hysteresis().unwrap();
        let fb = h.bound_force(state).unwrap();
        assert!(
            (c.pinning_force - fb).abs() < 1e-10,
            "{} vs {fb}",
            c.pinning_force
        );
        let st = ShootSettings::default();
        let sh = if scene.is_rigid() {
            elastocap_shoot::pinned_plane(&scene, &st)
        } else {
            elastocap_shoot::pinned_membrane(&scene, &st)
        }
        .unwrap();
        assert_eq!(sh.contact.unwrap().contact_state, state);
        let mut names = vec![
            "theta_d_deg",
            "contact_radius",
            "apex_height",
            "pressure",
            "energy",
            "pinning_force",
        ];
        if !scene.is_rigid() {
            names.extend([
                "contact_reference",
                "theta_wm_deg",
                "stretch_jump_signed",
                "drop_area",
            ]);
            // the line moved: its A is no longer the pinned one
            assert!((fe.contact_reference - scene.pin().unwrap().value()).abs() > 1e-3);
        } else {
            // the drop at the advancing angle
            assert!(
                (fe.theta_d_deg - 60.0).abs()
                    <= 3.0 * fe.error_of(elastocap_model::Quantity::ThetaD)
            );
        }
        agree(&fe, &sh, &names, 1e-3);
    }
}

/// A needle drop by the FE (the plate pinned at the rim, lengths scaled,
/// `needle.rs`) against the shooting's needle: the Wo = 0.50 scene
/// and tensiometry drops at omega2 = 0.02 (Wo 0.3, 0.8), and a small drop
/// before the equator (rim angle below 90 deg).
#[test]
fn a_needle_drop_by_the_fe_agrees_with_the_shooting() {
    let needle = |v: f64, w: f64| {
        Scene::from_toml_str(&format!(
            "kind = \"pendent\"\n[drop]\nvolume = {v}\n[substrate]\nneedle = true\n[gravity]\nomega2 = {w}\n"
        ))
        .unwrap()
    };
    let tau = 2.0 * std::f64::consts::PI;
    let cases = [
        data("needle.toml"),
        needle(0.3 * tau / 0.02, 0.02),
        needle(0.8 * tau / 0.02, 0.02),
        needle(1.0, 0.02),
    ];
    let names = [
        "theta_d_deg",
        "contact_radius",
        "apex_height",
        "apex_curvature",
        "pressure",
        "drop_area",
    ];
    for scene in cases {
        let mut solver = Solver::new(Settings::default()).unwrap();
        let (sol, fe) = elastocap_fe::needle::solve(&mut solver, &scene).unwrap();
        assert!(
            sol.converged(),
            "{} {:?}",
            sol.status(),
            sol.outcome().not_resolved()
        );
        let sh = elastocap_shoot::shoot(&scene, &ShootSettings::default()).unwrap();
        println!(
            "V {} omega2 {}: rim angle {:.8}",
            scene.volume(),
            scene.gravity(),
            fe.theta_d_deg
        );
        assert!((fe.contact_radius - 1.0).abs() < 1e-12);
        agree(&fe, &sh, &names, 1e-2 * fe.quantity("drop_area").unwrap());
        let c = fe.contact.unwrap();
        assert!((c.worthington - sh.contact.unwrap().worthington).abs() < 1e-14);
        assert!(c.pinning_force.is_nan() && fe.apex_height < 0.0);
        if scene.volume() < 2.0 {
            assert!(fe.theta_d_deg < 90.0);
        }
    }
}

fn needle_scene(v: f64, w: f64, extra: &str) -> Scene {
    Scene::from_toml_str(&format!(
        "kind = \"pendent\"\n[drop]\nvolume = {v}\n[substrate]\nneedle = true\n[gravity]\nomega2 = {w}\n{extra}"
    ))
    .unwrap()
}

/// The largest volume a needle holds by the FE (the fold of the held
/// branch, Richardson over two layouts, `pinned_fold.rs`) against the
/// shooting's (its fold located by the path follower), with the rest of
/// the tensiometry-sized drops (omega2 = 0.02, Wo 0.5 and 0.9) and the
/// issue's scene.
#[test]
fn a_needle_s_largest_volume_by_the_fe_agrees_with_the_shooting() {
    let tau = 2.0 * std::f64::consts::PI;
    for scene in [
        data("needle.toml"),
        needle_scene(0.5 * tau / 0.02, 0.02, ""),
    ] {
        let mut solver = Solver::new(Settings::default()).unwrap();
        let t = std::time::Instant::now();
        let (sol, fe) = elastocap_fe::needle::solve(&mut solver, &scene).unwrap();
        assert!(
            sol.converged(),
            "{} {:?}",
            sol.status(),
            sol.outcome().reason()
        );
        let sh = elastocap_shoot::shoot(&scene, &ShootSettings::default()).unwrap();
        println!(
            "V {} omega2 {}: {:.2} s",
            scene.volume(),
            scene.gravity(),
            t.elapsed().as_secs_f64()
        );
        let names = [
            "theta_d_deg",
            "apex_height",
            "apex_curvature",
            "drop_area",
            "max_volume",
        ];
        agree(&fe, &sh, &names, 1e-2 * fe.quantity("max_volume").unwrap());
        assert!(fe.volume < fe.quantity("max_volume").unwrap());
    }
}

/// Past the largest volume the FE's needle solve is the fold: no
/// equilibrium, V_max (in the needle's units) with its estimate, the
/// shooting's within it (pinned planes and membranes: the test after the
/// last).
#[test]
fn a_needle_drop_past_its_largest_volume_is_a_typed_fold() {
    // Wo = 0.9 at omega2 = 0.02 lies past the fold (V_max Wo = 0.818)
    let tau = 2.0 * std::f64::consts::PI;
    let scene = needle_scene(0.9 * tau / 0.02, 0.02, "");
    let mut solver = Solver::new(Settings::default()).unwrap();
    let (sol, _) = elastocap_fe::needle::solve(&mut solver, &scene).unwrap();
    assert_eq!(sol.status(), elastocap_fe::Status::NoEquilibrium);
    let Some(elastocap_model::NoEquilibrium::Fold { limit, .. }) = sol.outcome().reason() else {
        panic!("{:?}", sol.outcome().reason())
    };
    assert!((limit * 0.02 / tau - 0.818).abs() < 1e-3, "{limit}");
    let scene = needle_scene(400.0, 0.0175, "");
    let mut solver = Solver::new(Settings::default()).unwrap();
    let (sol, rep) = elastocap_fe::needle::solve(&mut solver, &scene).unwrap();
    assert_eq!(sol.status(), elastocap_fe::Status::NoEquilibrium);
    let Some(elastocap_model::NoEquilibrium::Fold {
        limit,
        limit_error: Some(e),
        requested,
        mechanism,
        ..
    }) = rep.reason.clone()
    else {
        panic!("{:?}", rep.reason)
    };
    let sh = elastocap_shoot::needle_max_volume(&scene, &ShootSettings::default()).unwrap();
    println!("FE V_max {limit} +- {e:.2e}, shooting {}", sh.volume);
    assert_eq!(requested, 400.0);
    assert_eq!(mechanism, elastocap_model::FoldMechanism::Detaches);
    assert!(e > 0.0 && e < 1e-2 * limit);
    assert!(
        (limit - sh.volume).abs() <= 3.0 * (e + sh.error),
        "{limit} vs {}",
        sh.volume
    );
    assert_eq!(sol.outcome().reason(), rep.reason.as_ref());
}

/// Gibbs' criterion at the rim: with the needle's own Young angle 30 deg
/// the rim's edge holds angles in [30, 120] deg; the drop (132 deg
/// at the rim) would climb the needle's wall: a typed refusal.
#[test]
fn a_needle_drop_that_would_climb_the_wall_is_refused() {
    let scene = needle_scene(
        180.0,
        0.0175,
        "[surface]\ngamma_sv = 1.0\nyoung_angle_deg = 30\n",
    );
    let mut solver = Solver::new(Settings::default()).unwrap();
    let (sol, rep) = elastocap_fe::needle::solve(&mut solver, &scene).unwrap();
    assert_eq!(sol.status(), elastocap_fe::Status::NoEquilibrium);
    match rep.reason {
        Some(elastocap_model::NoEquilibrium::LeavesPin {
            angle_deg,
            min_deg,
            max_deg,
            needle: true,
        }) => {
            assert!((min_deg - 30.0).abs() < 1e-9 && (max_deg - 120.0).abs() < 1e-9);
            assert!((angle_deg - 132.245).abs() < 1e-2, "{angle_deg}");
        }
        r => panic!("{r:?}"),
    }
    let sh = elastocap_shoot::shoot(&scene, &ShootSettings::default());
    assert!(sh.is_err());
}

/// `sweep --hysteresis` by the FE: the plane's cycle (free, pinned while
/// theta_d falls, receding at theta_R, pinned again, advancing at
/// theta_A) and the membrane's (the signed stretch jump changing sign),
/// row by row against the shooting's path: the same contact states, the
/// angle and the line's position within the estimates.
#[test]
fn a_hysteresis_path_by_the_fe_sticks_and_slides_as_the_shooting_s() {
    let plane_volumes: Vec<f64> = [0.05, 0.04, 0.03, 0.025, 0.02, 0.03, 0.045, 0.055].to_vec();
    let membrane_volumes: Vec<f64> = [0.05, 0.04, 0.03, 0.02, 0.035, 0.05, 0.06].to_vec();
    for (file, volumes) in [
        ("hysteresis-plane.toml", plane_volumes),
        ("hysteresis-membrane.toml", membrane_volumes),
    ] {
        let scene = data(file);
        let mut solver = Solver::new(Settings::default()).unwrap();
        let t = std::time::Instant::now();
        let fe =
            elastocap_fe::hysteresis_path::hysteresis_path(&mut solver, &scene, &volumes).unwrap();
        println!("{file}: {:.2} s", t.elapsed().as_secs_f64());
        assert!(fe.end.is_none(), "{:?}", fe.end);
        let sh =
            elastocap_shoot::hysteresis_path(&scene, &volumes, &ShootSettings::default()).unwrap();
        assert_eq!(fe.rows.len(), sh.rows.len());
        let position = if scene.membrane().is_some() {
            "contact_reference"
        } else {
            "contact_radius"
        };
        use elastocap_model::ContactState::*;
        let mut states = Vec::new();
        // a line pinned again where it stopped sliding holds the slide's
        // position, with that position's error (not in its own estimates)
        let mut slid: Option<&Report> = None;
        for (a, b) in fe.rows.iter().zip(&sh.rows) {
            println!(
                "V {:.4} {:>9} / {:>9}: theta_d {:.6} / {:.6}, {position} {:.6} / {:.6}, jump {:.5} / {:.5}",
                a.volume,
                a.contact_state(),
                b.contact_state(),
                a.theta_d_deg,
                b.theta_d_deg,
                a.quantity(position).unwrap(),
                b.quantity(position).unwrap(),
                a.contact.map_or(f64::NAN, |c| c.stretch_jump_signed),
                b.contact.map_or(f64::NAN, |c| c.stretch_jump_signed),
            );
            assert_eq!(a.contact_state(), b.contact_state(), "V {}", a.volume);
            states.push(a.contact_state());
            // (the free start's position too)
            if a.contact_state().sliding() || a.contact_state() == Free {
                slid = Some(a);
            }
            for q in ["theta_d_deg", position] {
                let (x, y) = (a.quantity(q).unwrap(), b.quantity(q).unwrap());
                let q_ = Quantity::from_name(q).expect("a reported quantity");
                let from_slide = slid.map_or(0.0, |r| r.error_of(q_));
                let e = a.error_of(q_) + b.error_of(q_).max(0.0) + from_slide;
                assert!(
                    (x - y).abs() <= 3.0 * e + 1e-9,
                    "V {} {q}: {x} vs {y} (+- {e})",
                    a.volume
                );
            }
        }
        for s in [Pinned, Receding, Advancing] {
            assert!(states.contains(&s), "{file}: {states:?}");
        }
        if scene.membrane().is_some() {
            let jumps: Vec<f64> = fe
                .rows
                .iter()
                .filter(|r| r.contact_state() != Free)
                .map(|r| r.contact.unwrap().stretch_jump_signed)
                .collect();
            assert!(jumps.iter().any(|&j| j < 0.0) && jumps.iter().any(|&j| j > 0.0));
        }
    }
}

/// A needle drop solved to `[mesh] tolerance = 1e-7` (the angle at the
/// rim, radians): apex curvature and apex depth within 1e-6 relative of
/// the shooting's (an independent Young–Laplace integration), before and
/// after the equator, tensiometry-sized (omega2 = 0.02, Wo 0.3 and 0.8).
#[test]
fn a_needle_drop_to_a_tolerance_meets_it() {
    let tau = 2.0 * std::f64::consts::PI;
    for (v, w) in [
        (1.0, 0.02),
        (0.3 * tau / 0.02, 0.02),
        (0.8 * tau / 0.02, 0.02),
    ] {
        let scene = needle_scene(v, w, "[mesh]\ntolerance = 1e-7\n");
        let mut solver = Solver::new(Settings::default()).unwrap();
        let t = std::time::Instant::now();
        let (sol, fe) = elastocap_fe::needle::solve(&mut solver, &scene).unwrap();
        assert!(
            sol.converged(),
            "{} {:?}",
            sol.status(),
            sol.outcome().not_resolved()
        );
        let sh = elastocap_shoot::shoot(&scene, &ShootSettings::default()).unwrap();
        let rel = |q: &str| {
            let (a, b) = (fe.quantity(q).unwrap(), sh.quantity(q).unwrap());
            (a - b).abs() / b.abs()
        };
        println!(
            "V {v:.3}: {} elements, {:.2} s, apex curvature {:.1e}, depth {:.1e}, rim angle {:.1e} deg (estimate {:.1e})",
            sol.elements(),
            t.elapsed().as_secs_f64(),
            rel("apex_curvature"),
            rel("apex_height"),
            (fe.theta_d_deg - sh.theta_d_deg).abs(),
            fe.error_of(Quantity::ThetaD)
        );
        assert!(fe.error_of(Quantity::ThetaD).to_radians() <= 1e-7);
        assert!(rel("apex_curvature") < 1e-6 && rel("apex_height") < 1e-6);
    }
}

/// A pendent drop pinned at a = 0.3 on a plane, or at A = 0.3 on a
/// membrane (I2), past its largest volume: the typed fold. On the plane
/// V_max is the needle's, scaled (a needle of radius a: V_max =
/// a^3 V_needle(omega2 a^2), the shooting's needle); on the membrane it
/// tends to the plane's as 1/T0 (the membrane stiffens into the plane),
/// and it does not depend on the volume requested.
#[test]
fn a_pinned_pendent_drop_past_its_largest_volume_is_a_fold_tending_to_the_plane_s() {
    let (a, omega2) = (0.3_f64, 10.0);
    let fold = |support: &str, v: f64| {
        let scene = Scene::from_toml_str(&format!(
            "kind = \"pendent\"\n[drop]\nvolume = {v}\n{support}\n[surface]\ngamma_sv = 1.0\n\
             young_angle_deg = 45\n[gravity]\nomega2 = {omega2}\n"
        ))
        .unwrap();
        let (sol, _) = elastocap_fe::solve(&scene).unwrap();
        match sol.outcome().reason() {
            Some(elastocap_model::NoEquilibrium::Fold {
                limit,
                limit_error: Some(e),
                mechanism: elastocap_model::FoldMechanism::Detaches,
                ..
            }) => (*limit, *e),
            other => panic!("{support}: {} {other:?}", sol.status()),
        }
    };
    let needle = elastocap_shoot::needle_max_volume(
        &needle_scene(1.0, omega2 * a * a, ""),
        &ShootSettings::default(),
    )
    .unwrap();
    let (vn, en) = (a.powi(3) * needle.volume, a.powi(3) * needle.error);
    let (vp, ep) = fold(
        "[substrate]\nrigid = true\n[contact]\npinned = true\ncontact_radius = 0.3",
        0.5,
    );
    println!("plane V_max {vp} +- {ep:.1e}, scaled needle {vn} +- {en:.1e}");
    assert!(
        ep < 1e-5 * vp && (vp - vn).abs() <= 3.0 * (ep + en),
        "{vp} {vn}"
    );
    let membrane = |t0: f64| {
        format!(
            "[membrane]\npretension = {t0}\nmaterial = \"i2\"\n[contact]\npinned = true\n\
             contact_reference = 0.3"
        )
    };
    let mut gaps = Vec::new();
    for t0 in [1e2, 1e3, 1e4] {
        let (vm, em) = fold(&membrane(t0), 0.5);
        println!(
            "T0 {t0}: V_max {vm} +- {em:.1e}, above the plane's by {:.3e}",
            vm - vp
        );
        assert!(
            vm - vp > 3.0 * (em + ep),
            "T0 {t0}: {vm} vs the plane's {vp}"
        );
        gaps.push(((vm - vp) * t0, em));
    }
    // (V_max - V_plane) T0 settles: 1/T0 convergence
    for w in gaps.windows(2) {
        let ((g0, _), (g1, e1)) = (w[0], w[1]);
        assert!((g1 / g0 - 1.0).abs() < 0.05, "{gaps:?}");
        assert!(e1 * 1e4 < 0.1 * g1, "{gaps:?}");
    }
    // the same fold from another requested volume
    let (v1, e1) = fold(&membrane(1e3), 0.5);
    let (v2, e2) = fold(&membrane(1e3), 0.25);
    assert!((v1 - v2).abs() <= 3.0 * (e1 + e2), "{v1} {v2}");
}
