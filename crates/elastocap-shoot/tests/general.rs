//! The zero-gravity drop on a general membrane (issue 11, check (e)): the
//! I2 limit against the closed form and `shoot`, a Mooney–Rivlin membrane
//! (T_s != T_phi, the wet membrane not a spherical cap), a swollen wet
//! membrane (a stretch jump fixed by (5.9)), convergence and estimates.

use elastocap_model::material::I2Law;
use elastocap_model::{scene::cos_deg, zero_gravity, Kind, MembraneLaw, Scene};
use elastocap_shoot::general::{self, GeneralReport, GeneralSettings, GENERAL_QUANTITIES};
use elastocap_shoot::{shoot, ShootSettings};
use num_dual::DualNum;

/// Mooney–Rivlin with the full invariants, stretches from the unstretched
/// state L = l0 lambda: W_I(ls, lp) = W(l0 ls, l0 lp) / l0^2 per
/// pre-stretched area, W = (alpha0/2)[c1 (I1 - 3) + (1 - c1)(I2 - 3)].
#[derive(Debug, Clone, Copy)]
struct MooneyRivlin {
    alpha0: f64,
    c1: f64,
    l0: f64,
}

impl MembraneLaw for MooneyRivlin {
    fn energy<D: DualNum<Primitive = f64> + Copy>(&self, ls: D, lp: D) -> D {
        let (l1, l2) = (ls * self.l0, lp * self.l0);
        let j2 = (l1 * l2).powi(2);
        let i1 = l1 * l1 + l2 * l2 + j2.recip();
        let i2 = l1.powi(2).recip() + l2.powi(2).recip() + j2;
        ((i1 - 3.0) * self.c1 + (i2 - 3.0) * (1.0 - self.c1))
            * (0.5 * self.alpha0 / (self.l0 * self.l0))
    }
    fn equibiaxial(&self) -> bool {
        false
    }
}

impl MooneyRivlin {
    /// Equibiaxial rest tension T0^m = alpha0 (1 - l0^-6)(c1 + (1 - c1) l0^2).
    fn rest_tension(&self) -> f64 {
        self.alpha0 * (1.0 - self.l0.powi(-6)) * (self.c1 + (1.0 - self.c1) * self.l0 * self.l0)
    }
}

fn zero_gravity_scene(kind: &str, v: f64, t0: f64, gsv: f64, gsl: f64) -> Scene {
    Scene::from_toml_str(&format!(
        "kind = \"{kind}\"\n[drop]\nvolume = {v:?}\n[membrane]\npretension = {t0:?}\n\
         [surface]\ngamma_sv = {gsv:?}\ngamma_sl = {gsl:?}\n"
    ))
    .unwrap()
}

fn kind_of(k: &str) -> Kind {
    if k == "sessile" {
        Kind::Sessile
    } else {
        Kind::Pendent
    }
}

#[test]
fn i2_law_reproduces_the_closed_form_and_shoot() {
    let st = GeneralSettings::default();
    let gsl75 = 0.5 - cos_deg(75.0);
    for kind in ["sessile", "pendent"] {
        for (gsv, gsl) in [(0.0, 0.0), (0.5, gsl75), (0.0, 0.75)] {
            for (v, t0) in [(0.05, 1.5), (0.01, 3.0)] {
                let sc = zero_gravity_scene(kind, v, t0, gsv, gsl);
                let z = zero_gravity::solve(&sc).unwrap();
                let s = shoot(&sc, &ShootSettings::default()).unwrap();
                let law = I2Law {
                    t0m: t0 - 2.0 * gsv,
                };
                let g = general::zero_gravity(kind_of(kind), v, gsv, gsl, &law, &law, &st).unwrap();
                let tag = format!("{kind} gsv {gsv} gsl {gsl} V={v} T0={t0}");
                let close = |x: f64, y: f64, what: &str| {
                    assert!((x - y).abs() < 1e-9, "{tag}: {what} {x} vs {y}");
                };
                close(g.theta_d_deg.to_radians(), z.theta_d, "theta_d");
                close(g.theta_wm_deg.to_radians(), z.theta_wm, "theta_wm");
                close(g.theta_dm_deg.to_radians(), z.theta_dm, "theta_dm");
                close(g.t_s_m_wet, z.t_m, "T_s^m wet");
                close(g.t_phi_m_wet, z.t_m, "T_phi^m wet");
                close(g.t_s_m_dry, z.t_m, "T_s^m dry");
                close(g.t_s_wet, z.t_wm, "T_wm");
                close(g.t_s_dry, z.t_dm, "T_dm");
                close(g.contact_radius, z.contact_radius, "a");
                close(g.contact_reference, z.contact_reference, "A");
                close(g.apex_curvature, z.apex_curvature, "beta");
                close(g.pressure, z.pressure, "p");
                close(g.apex_height, z.apex_height, "apex height");
                close(
                    g.membrane_centre_height,
                    z.membrane_centre_height,
                    "centre height",
                );
                close(g.stretch_s_wet, z.stretch_s, "lambda_s wet");
                close(g.stretch_s_dry, z.stretch_s, "lambda_s dry");
                close(g.energy, s.energy, "H_T");
                close(g.theta_d_deg, s.theta_d_deg, "theta_d vs shoot");
                close(g.theta_wm_deg, s.theta_wm_deg, "theta_wm vs shoot");
                close(g.contact_reference, s.contact_reference, "A vs shoot");
                assert!(
                    g.wet_curvature_spread < 1e-9,
                    "{tag}: spread {}",
                    g.wet_curvature_spread
                );
                assert!(g.tension_anisotropy < 1e-9);
            }
        }
    }
}

fn mr(c1: f64, l0: f64, t0m: f64) -> MooneyRivlin {
    let unit = MooneyRivlin {
        alpha0: 1.0,
        c1,
        l0,
    };
    MooneyRivlin {
        alpha0: t0m / unit.rest_tension(),
        ..unit
    }
}

const GSV: f64 = 0.5;

fn gsl75() -> f64 {
    GSV - cos_deg(75.0)
}

/// The paper's surface energies, V = 0.05, a Mooney–Rivlin membrane with
/// c1 = 0.5, lambda0 = 2 and T0^m = 1 (T0 = 2); `ratio` scales the wet
/// part's modulus (0.5: swollen).
fn solve(kind: Kind, v: f64, ratio: f64, st: &GeneralSettings) -> GeneralReport {
    let law = mr(0.5, 2.0, 1.0);
    let wet = MooneyRivlin {
        alpha0: ratio * law.alpha0,
        ..law
    };
    general::zero_gravity(kind, v, GSV, gsl75(), &wet, &law, st).unwrap()
}

#[test]
fn mooney_rivlin_wet_membrane_is_not_a_spherical_cap() {
    let st = GeneralSettings::default();
    let law = mr(0.5, 2.0, 1.0);
    assert!((law.alpha0 - 1.0 / 2.4609375).abs() < 1e-12);
    let s = solve(Kind::Sessile, 0.05, 1.0, &st);
    let p = solve(Kind::Pendent, 0.05, 1.0, &st);
    for g in [&s, &p] {
        // T_s != T_phi, and the curvature varies along the wet membrane by 2 %
        assert!(
            (g.t_s_wet - g.t_phi_wet).abs() > 0.02,
            "{}",
            g.t_s_wet - g.t_phi_wet
        );
        assert!((g.t_s_dry - g.t_phi_dry).abs() > 0.02);
        assert!(g.tension_anisotropy > 0.02);
        assert!(g.wet_curvature_spread > 0.015, "{}", g.wet_curvature_spread);
        // (2.27), (5.9), the vertical first integral, the flat dry part
        assert!(
            g.force_balance_residual < 1e-12,
            "{}",
            g.force_balance_residual
        );
        assert!(g.contact_invariant_residual < 1e-12);
        assert!(
            g.vertical_balance_residual < 1e-11,
            "{}",
            g.vertical_balance_residual
        );
        assert!(g.theta_dm_deg.to_radians().abs() < 1e-11);
        assert!(g
            .dry_profile
            .iter()
            .all(|q| q.psi.abs() < 1e-11 && q.z.abs() < 1e-11));
        // one law both sides: (5.9) gives lambda_s continuity (5.12)
        assert!(g.stretch_jump < 1e-12, "{}", g.stretch_jump);
        // the cap through the centre and the contact point has another angle
        let h = g.wet_profile.last().unwrap().z - g.membrane_centre_height;
        let cap = 2.0 * (h / g.contact_radius).atan();
        let off = (cap - g.theta_wm_deg.to_radians()).abs();
        assert!(off > 1e-3, "{off}");
    }
    // without gravity the pendent system is the sessile one mirrored
    assert!((s.theta_wm_deg + p.theta_wm_deg).abs() < 1e-10);
    assert!((s.apex_height + p.apex_height).abs() < 1e-12);
    for q in GENERAL_QUANTITIES
        .into_iter()
        .filter(|q| !q.name().contains("wm") && !q.name().contains("height"))
    {
        let (a, b) = (s.get(q), p.get(q));
        assert!((a - b).abs() < 1e-10 * a.abs().max(1.0), "{q}: {a} {b}");
    }
    // the reported (2.27) independently from the law's tensions
    let (j, lp) = (1.0, s.contact_radius / s.contact_reference);
    let tw = law.tensions(s.stretch_s_wet, lp).0 + GSV + gsl75();
    let td = law.tensions(s.stretch_s_dry, lp).0 + 2.0 * GSV;
    let (d, wm, dm) = (
        s.theta_d_deg.to_radians(),
        s.theta_wm_deg.to_radians(),
        s.theta_dm_deg.to_radians(),
    );
    assert!((td * dm.cos() - d.cos() - tw * wm.cos()).abs() < 1e-12);
    assert!((td * dm.sin() + j * d.sin() - tw * wm.sin()).abs() < 1e-12);
    assert!((tw - s.t_s_wet).abs() < 1e-14 && (td - s.t_s_dry).abs() < 1e-14);
}

#[test]
fn swollen_wet_membrane_jumps_in_stretch_as_5_9_requires() {
    let st = GeneralSettings::default();
    let law = mr(0.5, 2.0, 1.0);
    let wet = MooneyRivlin {
        alpha0: 0.5 * law.alpha0,
        ..law
    };
    let g = solve(Kind::Sessile, 0.05, 0.5, &st);
    let lp = g.stretch_phi;
    assert!((lp - g.contact_radius / g.contact_reference).abs() < 1e-12);
    assert!(g.stretch_jump > 0.3, "jump {}", g.stretch_jump);
    // (5.9) with the laws' invariants; (5.12) fails
    let q_w = wet.contact_invariant(g.stretch_s_wet, lp);
    let q_d = |ls: f64| law.contact_invariant(ls, lp);
    assert!((q_w - q_d(g.stretch_s_dry)).abs() < 1e-12);
    assert!((q_w - q_d(g.stretch_s_wet)).abs() > 0.1);
    // the dry stretch that (5.9) requires, by bisection (Q decreases with lambda_s)
    let (mut lo, mut hi) = (0.5, 1.5);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if q_d(mid) > q_w {
            lo = mid
        } else {
            hi = mid
        }
    }
    assert!(
        (0.5 * (lo + hi) - g.stretch_s_dry).abs() < 1e-11,
        "{lo} {}",
        g.stretch_s_dry
    );
    assert!(g.force_balance_residual < 1e-12 && g.vertical_balance_residual < 1e-11);
    // the mechanical meridional tension jumps too (it is continuous for one law)
    assert!((g.t_s_m_wet - g.t_s_m_dry).abs() > 0.1);
}

/// The reported pressure is dH_T/dV (centred difference): the state is a
/// stationary point of H_T - p (V - V0) in every unknown, so (2.3), (2.27)
/// and (5.9) are the Euler–Lagrange equations of the energy the report sums.
#[test]
fn pressure_is_the_volume_derivative_of_the_energy() {
    let st = GeneralSettings {
        estimate: false,
        ..GeneralSettings::default()
    };
    for ratio in [1.0, 0.5] {
        for kind in [Kind::Sessile, Kind::Pendent] {
            let v = 0.05;
            let g = solve(kind, v, ratio, &st);
            let h = |v: f64| solve(kind, v, ratio, &st).energy;
            let d = |dv: f64| (h(v + dv) - h(v - dv)) / (2.0 * dv);
            // Richardson on the centred differences: O(dv^4)
            let slope = (4.0 * d(5e-4) - d(1e-3)) / 3.0;
            assert!(
                (slope - g.pressure).abs() < 2e-8 * g.pressure,
                "ratio {ratio} {kind:?}: dH/dV {slope} vs p {}",
                g.pressure
            );
        }
    }
}

/// Check (a) of issue 11 for the shooting: c1 = 0 (W of the full I2) at
/// fixed T0 approaches the I2 closed form as lambda0 grows, at the rate of
/// the neglected terms lambda0^-2 relative to (lambda_s lambda_phi)^2 in I2,
/// i.e. like lambda0^-6 (the invariant's other terms, (2.8b)).
#[test]
fn full_i2_law_tends_to_the_i2_membrane_like_lambda0_to_the_minus_6() {
    let st = GeneralSettings {
        estimate: false,
        ..GeneralSettings::default()
    };
    let sc = zero_gravity_scene("sessile", 0.05, 2.0, GSV, gsl75());
    let z = zero_gravity::solve(&sc).unwrap();
    let err = |l0: f64| {
        let law = mr(0.0, l0, 1.0);
        let g = general::zero_gravity(Kind::Sessile, 0.05, GSV, gsl75(), &law, &law, &st).unwrap();
        (g.theta_wm_deg.to_radians() - z.theta_wm).abs()
    };
    let (e2, e4, e8) = (err(2.0), err(4.0), err(8.0));
    for (e, f) in [(e2 / e4, 64.0), (e4 / e8, 64.0)] {
        assert!(e > 0.7 * f && e < 1.3 * f, "ratio {e} (expected about {f})");
    }
    assert!(e8 < 1e-6, "{e2} {e4} {e8}");
}

fn with_rtol(rtol: f64) -> GeneralSettings {
    GeneralSettings {
        shoot: ShootSettings {
            rtol,
            atol: rtol,
            ..ShootSettings::default()
        },
        ..GeneralSettings::default()
    }
}

/// The results converge with the integrator tolerance (error about
/// proportional to it) and the estimate is within a factor 10 of the true
/// error (against rtol = 1e-14) wherever that is measurable.
#[test]
fn results_converge_with_the_tolerance_and_the_estimate_holds() {
    for ratio in [1.0, 0.5] {
        let exact = solve(Kind::Sessile, 0.05, ratio, &with_rtol(1e-14));
        let mut worst = vec![];
        for rtol in [1e-8, 1e-10, 1e-12] {
            let g = solve(Kind::Sessile, 0.05, ratio, &with_rtol(rtol));
            let mut largest: f64 = 0.0;
            for q in GENERAL_QUANTITIES {
                let truth = (g.get(q) - exact.get(q)).abs();
                let est = g.errors.as_ref().map_or(f64::NAN, |e| e.of(q.name()));
                largest = largest.max(truth / exact.get(q).abs().max(1.0));
                // measurable: well above the reference's own error and roundoff
                if truth > 10.0 * exact.errors.as_ref().map_or(f64::NAN, |e| e.of(q.name())) + 1e-14
                {
                    let f = est / truth;
                    assert!(
                        f > 0.1 && f < 10.0,
                        "ratio {ratio} rtol {rtol:e} {q}: est {est:e} true {truth:e}"
                    );
                }
            }
            worst.push(largest);
        }
        // two decades of tolerance gain about two decades of accuracy
        assert!(
            worst[0] / worst[1] > 20.0 && worst[1] / worst[2] > 20.0,
            "{worst:?}"
        );
        assert!(worst[2] < 1e-10, "{worst:?}");
    }
}

#[test]
fn typed_outcomes() {
    let st = GeneralSettings::default();
    let law = mr(0.5, 2.0, 1.0);
    let e = general::zero_gravity(Kind::Sessile, -1.0, GSV, 0.2, &law, &law, &st).unwrap_err();
    assert!(e.status().is_none(), "{e}");
    let e = general::zero_gravity(Kind::Sessile, 0.05, 0.5, 2.0, &law, &law, &st).unwrap_err();
    assert!(e.status().is_none(), "{e}");
    // a much softer wet part at high pre-tension spreads the drop to the clamp
    let stiff = mr(0.5, 3.0, 5.0);
    let soft = MooneyRivlin {
        alpha0: 0.5 * stiff.alpha0,
        ..stiff
    };
    let e =
        general::zero_gravity(Kind::Sessile, 0.01, GSV, gsl75(), &soft, &stiff, &st).unwrap_err();
    assert!(
        matches!(
            e.reason(),
            Some(elastocap_model::NoEquilibrium::ReachesClamp { .. })
        ),
        "{e}"
    );
}

/// The 144-scene range of docs/shooting.md (about 12 s): every scene
/// converges or is typed; the failures are swollen wet parts at
/// T0^m = 5, which spread the drop to the clamp or into a film.
#[test]
#[ignore]
fn range_of_laws_volumes_and_pretensions() {
    let st = GeneralSettings {
        estimate: false,
        ..GeneralSettings::default()
    };
    let (mut typed, mut films) = (0, 0);
    for c1 in [0.0, 0.5, 1.0] {
        for l0 in [1.2, 1.5, 3.0] {
            for t0m in [0.2, 0.5, 1.0, 5.0] {
                for v in [1e-4, 0.01, 0.1, 0.3] {
                    for ratio in [1.0, 0.5] {
                        let law = mr(c1, l0, t0m);
                        let wet = MooneyRivlin {
                            alpha0: ratio * law.alpha0,
                            ..law
                        };
                        let tag = format!("c1 {c1} l0 {l0} T0m {t0m} V {v} ratio {ratio}");
                        match general::zero_gravity(Kind::Sessile, v, GSV, gsl75(), &wet, &law, &st)
                        {
                            Ok(g) => {
                                assert!(g.force_balance_residual < 1e-10, "{tag}");
                                assert!(g.contact_invariant_residual < 1e-10, "{tag}");
                                if g.theta_d_deg < 1.0 {
                                    eprintln!(
                                        "film: {tag}: a = {:.3}, theta_d = {:.4} deg",
                                        g.contact_radius, g.theta_d_deg
                                    );
                                    films += 1;
                                }
                            }
                            Err(e) => {
                                assert!(e.reason().is_some(), "{tag}: {e}");
                                assert!(ratio < 1.0 && t0m == 5.0, "{tag}: {e}");
                                typed += 1;
                            }
                        }
                    }
                }
            }
        }
    }
    assert_eq!((typed, films), (16, 3));
}
