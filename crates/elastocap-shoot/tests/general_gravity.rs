//! The general membrane with gravity (`general::with_gravity`): it is the
//! zero-gravity shooting at omega2 = 0, the I2 shooting of Appendix C for
//! an I2 law, and on Mooney–Rivlin, neo-Hookean and swollen membranes it
//! satisfies the balances it does not impose (the vertical first integral
//! of (2.3b), the weight carried by the dry membrane) with error estimates
//! that bound the integrator's error.

use elastocap_model::Scene;
use elastocap_shoot::general::{self, GeneralReport, GeneralSettings, GENERAL_QUANTITIES};
use elastocap_shoot::{shoot, ShootError, ShootSettings};

const YOUNG75: &str = "[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n";

fn scene(kind: &str, v: f64, material: &str, omega2: f64) -> Scene {
    Scene::from_toml_str(&format!(
        "kind = \"{kind}\"\n[drop]\nvolume = {v:?}\n[membrane]\npretension = 1.5\n{material}\n\
         {YOUNG75}[gravity]\nomega2 = {omega2:?}\n"
    ))
    .unwrap()
}

/// The general shooting with gravity on the scene's laws.
fn solve(sc: &Scene, omega2: f64, st: &GeneralSettings) -> Result<GeneralReport, ShootError> {
    let m = sc.membrane().unwrap();
    general::with_gravity(
        sc.kind(),
        sc.volume(),
        omega2,
        sc.gamma_sv(),
        sc.gamma_sl(),
        &m.wet_law(),
        &m.law(),
        st,
    )
}

const MATERIALS: [&str; 4] = [
    "material = \"mooney-rivlin\"\nc1 = 0.5\nalpha0 = 0.5",
    "material = \"neo-hookean\"\nalpha0 = 2",
    "material = \"mooney-rivlin\"\nc1 = 0.5\nalpha0 = 0.5\nwet_alpha0_ratio = 0.5",
    "material = \"i2\"\nwet_alpha0_ratio = 0.5",
];

/// At omega2 = 0 the seven-unknown gravity system (the drop integrated, not
/// a cap) lands on the zero-gravity module's equilibrium.
#[test]
fn reduces_to_the_zero_gravity_shooting() {
    let st = GeneralSettings::default();
    for kind in ["sessile", "pendent"] {
        for material in MATERIALS {
            let sc = scene(kind, 0.05, material, 1.0);
            let m = sc.membrane().unwrap();
            let z = general::zero_gravity(
                sc.kind(),
                sc.volume(),
                sc.gamma_sv(),
                sc.gamma_sl(),
                &m.wet_law(),
                &m.law(),
                &st,
            )
            .unwrap();
            let g = solve(&sc, 0.0, &st).unwrap();
            assert_eq!(g.omega2, 0.0);
            for q in GENERAL_QUANTITIES {
                let (a, b) = (g.get(q), z.get(q));
                assert!(
                    (a - b).abs() < 1e-9 * b.abs().max(1.0),
                    "{kind} {material:?} {q}: {a} vs {b}"
                );
            }
            assert!(g.vertical_balance_residual < 1e-9);
        }
    }
}

/// An I2 law with gravity: the same equilibrium as the I2 shooting of
/// Appendix C (uniform tension, catenoid dry membrane, (3.15)) to 1e-8.
#[test]
fn i2_law_with_gravity_is_the_i2_shooting() {
    let st = GeneralSettings::default();
    for (kind, v, omega2) in [
        ("sessile", 0.05, 10.0),
        ("sessile", 0.2, 3.0),
        ("pendent", 0.05, 10.0),
        ("pendent", 0.1, 1.0),
    ] {
        let sc = scene(kind, v, "material = \"i2\"", omega2);
        let s = shoot(&sc, &ShootSettings::default()).unwrap();
        let g = solve(&sc, omega2, &st).unwrap();
        let tag = format!("{kind} V = {v} omega2 = {omega2}");
        for (q, a, b) in [
            ("theta_d", g.theta_d_deg, s.theta_d_deg),
            ("theta_wm", g.theta_wm_deg, s.theta_wm_deg),
            ("theta_dm", g.theta_dm_deg, s.theta_dm_deg),
            ("T_wm", g.t_s_wet, s.t_wm),
            ("T_phi wet", g.t_phi_wet, s.t_wm),
            ("T_dm", g.t_s_dry, s.t_dm),
            ("T_phi dry", g.t_phi_dry, s.t_dm),
            ("T^m", g.t_s_m_wet, s.t_m),
            ("a", g.contact_radius, s.contact_radius),
            ("A", g.contact_reference, s.contact_reference),
            ("apex height", g.apex_height, s.apex_height),
            ("beta", g.apex_curvature, s.apex_curvature),
            ("p", g.pressure, s.pressure),
            ("H_T", g.energy, s.energy),
            ("lambda_s", g.stretch_s_wet, s.stretch_s_wet),
        ] {
            println!("{tag}: {q} {a:.12} vs {b:.12} ({:.1e})", (a - b).abs());
            assert!((a - b).abs() < 1e-8, "{tag}: {q} {a} vs {b}");
        }
        assert!(g.tension_anisotropy < 1e-9, "{}", g.tension_anisotropy);
        assert!(g.vertical_balance_residual < 1e-9);
        // the dry membrane carries the weight: it is no longer flat
        assert!(g.dry_profile.iter().any(|p| p.psi.abs() > 1e-3));
    }
}

/// Mooney–Rivlin (c1 = 0.5), neo-Hookean and swollen membranes, sessile
/// and pendent, omega2 from 1 to 10: the shooting converges with its own
/// checks, the law is anisotropic where it should be, (5.9) holds (a
/// stretch jump for the swollen ones), and the error estimate at the
/// default rtol = 1e-12 is at least a tenth of the distance to a solve at
/// rtol = 1e-14 wherever that is measurable (the zero-gravity module's
/// standard, tests/general.rs; larger is conservative) and below 1e-8.
/// (At rtol = 1e-10 the apex curvature's integrator error changes sign
/// between levels and the estimate can fall short by a factor 15.)
#[test]
fn general_laws_with_gravity() {
    let st = GeneralSettings::default();
    let tight = GeneralSettings {
        shoot: ShootSettings {
            rtol: 1e-14,
            atol: 1e-14,
            ..ShootSettings::default()
        },
        ..GeneralSettings::default()
    };
    for kind in ["sessile", "pendent"] {
        for material in MATERIALS {
            for omega2 in [1.0, 10.0] {
                let sc = scene(kind, 0.05, material, omega2);
                let tag = format!("{kind} {material:?} omega2 = {omega2}");
                let g = solve(&sc, omega2, &st).unwrap_or_else(|e| panic!("{tag}: {e}"));
                let zero = solve(&sc, 0.0, &st).unwrap();
                println!(
                    "{tag}: theta_d {:.6} deg (0: {:.6}), a {:.6}, apex {:.6}, jump {:.2e}, \
                     vertical {:.1e}, {} Newton, {} steps, {:.0} ms",
                    g.theta_d_deg,
                    zero.theta_d_deg,
                    g.contact_radius,
                    g.apex_height,
                    g.stretch_jump,
                    g.vertical_balance_residual,
                    g.newton_iterations,
                    g.continuation_steps,
                    g.solve_ms
                );
                assert!(g.shooting_residual < 1e-10);
                assert!(g.contact_invariant_residual < 1e-10);
                assert!(g.force_balance_residual < 1e-10);
                assert!(g.vertical_balance_residual < 1e-9);
                // gravity does change the shape
                assert!((g.apex_height - zero.apex_height).abs() > 1e-4);
                if material.contains("mooney") || material.contains("neo") {
                    assert!(g.tension_anisotropy > 1e-3, "{tag}");
                }
                if material.contains("wet_alpha0_ratio") {
                    assert!(g.stretch_jump > 1e-3, "{tag}");
                } else {
                    assert!(g.stretch_jump < 1e-9, "{tag}");
                }
                // the sessile drop is flattened, the pendent one elongated:
                // the apex' distance from the contact line's plane
                let rise =
                    |r: &GeneralReport| (r.apex_height - r.wet_profile.last().unwrap().z).abs();
                let flatter = rise(&g) < rise(&zero);
                assert_eq!(flatter, kind == "sessile", "{tag}");
                let t = solve(&sc, omega2, &tight).unwrap();
                for q in GENERAL_QUANTITIES {
                    let (a, b) = (g.get(q), t.get(q));
                    let (e, truth) = (
                        g.errors.as_ref().map_or(f64::NAN, |e| e.of(q.name())),
                        (a - b).abs(),
                    );
                    if truth > 10.0 * t.errors.as_ref().map_or(f64::NAN, |e| e.of(q.name())) + 1e-14
                    {
                        assert!(e > 0.1 * truth, "{tag} {q}: est {e:e} true {truth:e}");
                    }
                    assert!(e < 1e-8 * b.abs().max(1.0), "{tag} {q}");
                }
            }
        }
    }
}

/// Bad gravity is a typed error naming the field.
#[test]
fn negative_or_infinite_gravity_is_refused() {
    let sc = scene("sessile", 0.05, MATERIALS[0], 1.0);
    for w in [-1.0, f64::INFINITY, f64::NAN] {
        match solve(&sc, w, &GeneralSettings::default()) {
            Err(ShootError::InvalidScene { field, .. }) => assert_eq!(field, "omega2"),
            other => panic!("omega2 = {w}: {other:?}"),
        }
    }
}

/// A pendent drop too heavy for its contact line: switching gravity on,
/// the branch from zero gravity turns back at omega2_max < omega2, a typed
/// fold (the drop detaches); a drop just lighter converges.
#[test]
fn too_heavy_a_pendent_drop_is_a_fold_in_omega2() {
    use elastocap_model::{FoldMechanism, NoEquilibrium, Parameter};
    let st = GeneralSettings::default();
    let sc = scene("pendent", 0.15, MATERIALS[0], 10.0);
    match solve(&sc, 10.0, &st) {
        Err(ShootError::NoEquilibrium {
            reason:
                NoEquilibrium::Fold {
                    parameter,
                    limit,
                    requested,
                    mechanism,
                    ..
                },
            ..
        }) => {
            assert_eq!(parameter, Parameter::Omega2);
            assert_eq!(mechanism, FoldMechanism::Detaches);
            assert_eq!(requested, 10.0);
            assert!(limit > 9.0 && limit < 10.0, "omega2_max {limit}");
            // just below the fold the drop hangs
            let g = solve(&sc, 0.999 * limit, &st).unwrap();
            assert!(g.shooting_residual < 1e-10);
        }
        other => panic!("{other:?}"),
    }
}

/// With gravity the reported pressure (the liquid's at the clamp plane,
/// P(z) = p - omega2 z) is dH_T/dV, H_T with omega2 times the liquid's
/// first moment about that plane: the state is a stationary point of
/// H_T - p (V - V0) in every unknown, so the drop's Young–Laplace equation,
/// the hydrostatic load on the wet membrane, (2.27) and (5.9) are the
/// Euler–Lagrange equations of the energy the report sums.
#[test]
fn pressure_is_the_volume_derivative_of_the_energy_with_gravity() {
    let st = GeneralSettings {
        estimate: false,
        ..GeneralSettings::default()
    };
    for kind in ["sessile", "pendent"] {
        for material in [MATERIALS[0], MATERIALS[2]] {
            let at = |v: f64| solve(&scene(kind, v, material, 10.0), 10.0, &st).unwrap();
            let v = 0.05;
            let g = at(v);
            let d = |dv: f64| (at(v + dv).energy - at(v - dv).energy) / (2.0 * dv);
            // Richardson on the centred differences: O(dv^4)
            let slope = (4.0 * d(5e-4) - d(1e-3)) / 3.0;
            println!(
                "{kind} {material:?}: dH/dV {slope:.10} vs p {:.10}",
                g.pressure
            );
            assert!(
                (slope - g.pressure).abs() < 2e-8 * g.pressure.abs(),
                "{kind} {material:?}: dH/dV {slope} vs p {}",
                g.pressure
            );
            // not the pressure at the apex or at the wet centre
            assert!((g.pressure - 2.0 * g.apex_curvature).abs() > 1e-2);
        }
    }
}
