//! Numbers quoted in docs/shooting.md, "General membranes":
//! `cargo run -p elastocap-shoot --example general`.

use std::time::Instant;

use elastocap_model::{scene::cos_deg, Kind, MembraneLaw};
use elastocap_shoot::general::{self, GeneralReport, GeneralSettings, GENERAL_QUANTITIES};
use elastocap_shoot::ShootSettings;
use num_dual::DualNum;

/// Mooney–Rivlin with the full invariants, stretches from the unstretched
/// state: W_I(ls, lp) = W(l0 ls, l0 lp) / l0^2 (as in tests/general.rs).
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

/// The law with rest tension T0^m = alpha0 (1 - l0^-6)(c1 + (1 - c1) l0^2).
fn mr(c1: f64, l0: f64, t0m: f64) -> MooneyRivlin {
    let unit = (1.0 - l0.powi(-6)) * (c1 + (1.0 - c1) * l0 * l0);
    MooneyRivlin {
        alpha0: t0m / unit,
        c1,
        l0,
    }
}

fn settings(rtol: f64) -> GeneralSettings {
    GeneralSettings {
        shoot: ShootSettings {
            rtol,
            atol: rtol,
            ..ShootSettings::default()
        },
        ..GeneralSettings::default()
    }
}

fn solve(ratio: f64, rtol: f64) -> GeneralReport {
    let law = mr(0.5, 2.0, 1.0);
    let wet = MooneyRivlin {
        alpha0: ratio * law.alpha0,
        ..law
    };
    let gsl = 0.5 - cos_deg(75.0);
    general::zero_gravity(Kind::Sessile, 0.05, 0.5, gsl, &wet, &law, &settings(rtol)).unwrap()
}

fn main() {
    // 1. the two scenes, every quantity with its estimate
    for ratio in [1.0, 0.5] {
        let clock = Instant::now();
        let g = solve(ratio, 1e-12);
        let ms = clock.elapsed().as_secs_f64() * 1e3;
        println!(
            "\nMooney-Rivlin c1 = 0.5, lambda0 = 2, T0 = 2, wet modulus x {ratio}: {ms:.1} ms"
        );
        for q in GENERAL_QUANTITIES {
            println!(
                "  {q:<24} {:<20.12} +- {:.1e}",
                g.get(q),
                g.errors.as_ref().map_or(f64::NAN, |e| e.of(q.name()))
            );
        }
        println!(
            "  stretch jump {:.6}, (2.27) {:.1e}, (5.9) {:.1e}, vertical {:.1e}, shooting {:.1e}",
            g.stretch_jump,
            g.force_balance_residual,
            g.contact_invariant_residual,
            g.vertical_balance_residual,
            g.shooting_residual
        );
        println!(
            "  curvature spread {:.5}, tension anisotropy {:.5}, {} Newton iterations, {} steps",
            g.wet_curvature_spread, g.tension_anisotropy, g.newton_iterations, g.continuation_steps
        );
        let kc = &g.wet_profile[0];
        let ke = g.wet_profile.last().unwrap();
        println!(
            "  centre kappa = {:.6}; at the contact line kappa_s = {:.6}, kappa_phi = {:.6}",
            kc.kappa_s, ke.kappa_s, ke.kappa_phi
        );
    }

    // 2. convergence with the integrator tolerance, estimate / true error
    println!("\nrtol | largest relative change vs 1e-14 | estimate/true: min median max (n)");
    for ratio in [1.0, 0.5] {
        let exact = solve(ratio, 1e-14);
        for rtol in [1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13] {
            let g = solve(ratio, rtol);
            let mut largest: f64 = 0.0;
            let mut f = vec![];
            for q in GENERAL_QUANTITIES {
                let (v, e) = (g.get(q), exact.get(q));
                let truth = (v - e).abs();
                largest = largest.max(truth / e.abs().max(1.0));
                if truth > 1e2 * exact.errors.as_ref().map_or(f64::NAN, |e| e.of(q.name())) + 1e-13
                {
                    f.push(g.errors.as_ref().map_or(f64::NAN, |e| e.of(q.name())) / truth);
                }
            }
            f.sort_by(f64::total_cmp);
            let pick = |p: f64| {
                f.get(((f.len() as f64 - 1.0) * p) as usize)
                    .copied()
                    .unwrap_or(f64::NAN)
            };
            println!(
                "ratio {ratio} {rtol:e} | {largest:.1e} | {:.2} {:.2} {:.2} ({})",
                pick(0.0),
                pick(0.5),
                pick(1.0),
                f.len()
            );
        }
    }

    // 3. dH/dV = p
    let st = GeneralSettings {
        estimate: false,
        ..GeneralSettings::default()
    };
    let law = mr(0.5, 2.0, 1.0);
    let gsl = 0.5 - cos_deg(75.0);
    for ratio in [1.0, 0.5] {
        let wet = MooneyRivlin {
            alpha0: ratio * law.alpha0,
            ..law
        };
        let h =
            |v: f64| general::zero_gravity(Kind::Sessile, v, 0.5, gsl, &wet, &law, &st).unwrap();
        let dv = 1e-4;
        let slope = (h(0.05 + dv).energy - h(0.05 - dv).energy) / (2.0 * dv);
        let p = h(0.05).pressure;
        println!(
            "ratio {ratio}: dH/dV = {slope:.10}, p = {p:.10}, relative {:.1e}",
            (slope / p - 1.0).abs()
        );
    }

    // 4. c1 = 0 (full I2) against the I2 closed form as lambda0 grows
    let sc = elastocap_model::Scene::from_toml_str(&format!(
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 2.0\n\
         [surface]\ngamma_sv = 0.5\ngamma_sl = {gsl:?}\n"
    ))
    .unwrap();
    let z = elastocap_model::zero_gravity::solve(&sc).unwrap();
    for l0 in [1.5, 2.0, 4.0, 8.0] {
        let l = mr(0.0, l0, 1.0);
        let g = general::zero_gravity(Kind::Sessile, 0.05, 0.5, gsl, &l, &l, &st).unwrap();
        println!(
            "c1 = 0, lambda0 = {l0}: |theta_wm - I2| = {:.3e} rad, |T_s,wet - T_wm(I2)| = {:.3e}",
            (g.theta_wm_deg.to_radians() - z.theta_wm).abs(),
            (g.t_s_wet - z.t_wm).abs()
        );
    }
}
