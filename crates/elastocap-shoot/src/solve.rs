//! `shoot`: the scene's equilibrium on the small-volume branch.
//!
//! Path: the zero-gravity closed form at V_s = min(V, start_volume) starts
//! Newton; gravity omega2 is switched on in steps at V_s; then ln V grows
//! to the scene's volume. Pendent drops can have several equilibria at one
//! (V, T0): this path follows the one connected to small drops.

use std::time::Instant;

use elastocap_model::zero_gravity::{self, ZeroGravityError};
use elastocap_model::{Material, Scene};

use crate::continuation::{self, Stuck};
use crate::newton::{self, NewtonParams};
use crate::report::{build, Meta};
use crate::rk::Tolerance;
use crate::shape::{Closure, Problem, M};
use crate::{ShootError, ShootSettings};

/// Refuse what the solver does not handle, with a typed error.
pub fn check_inputs(scene: &Scene, st: &ShootSettings) -> Result<(), ShootError> {
    match scene.material {
        Material::I2 => {}
        #[allow(unreachable_patterns)]
        other => {
            return Err(ShootError::UnsupportedMaterial {
                material: other.name().to_string(),
            })
        }
    }
    let set = |field, value: f64, ok: bool, allowed| {
        if ok && value.is_finite() {
            Ok(())
        } else {
            Err(ShootError::InvalidSettings {
                field,
                value,
                allowed,
            })
        }
    };
    set(
        "rtol",
        st.rtol,
        st.rtol >= 1e-15 && st.rtol <= 1e-3,
        "1e-15 <= rtol <= 1e-3",
    )?;
    set(
        "atol",
        st.atol,
        st.atol >= 1e-16 && st.atol <= 1e-3,
        "1e-16 <= atol <= 1e-3",
    )?;
    set(
        "newton_tol",
        st.newton_tol,
        st.newton_tol > 0.0 && st.newton_tol < 1e-2,
        "0 < newton_tol < 1e-2",
    )?;
    set(
        "fd_step",
        st.fd_step,
        st.fd_step > 0.0 && st.fd_step < 1e-2,
        "0 < fd_step < 1e-2",
    )?;
    set(
        "start_volume",
        st.start_volume,
        st.start_volume > 0.0,
        "start_volume > 0",
    )?;
    set(
        "max_newton",
        st.max_newton as f64,
        st.max_newton >= 1,
        "max_newton >= 1",
    )?;
    let sc = |field, value: f64, ok: bool, allowed| {
        if ok && value.is_finite() {
            Ok(())
        } else {
            Err(ShootError::InvalidScene {
                field,
                value,
                allowed,
            })
        }
    };
    sc(
        "drop.volume",
        scene.volume,
        scene.volume > 0.0,
        "a drop volume V > 0",
    )?;
    sc(
        "membrane.pretension",
        scene.pretension,
        scene.pretension.is_finite(),
        "a finite pretension",
    )?;
    sc(
        "pretension - 2 gamma_sv",
        scene.mechanical_pretension(),
        scene.mechanical_pretension() > 0.0,
        "a positive mechanical pre-tension T0 > 2 gamma_sv",
    )?;
    sc(
        "surface.gamma_sv",
        scene.gamma_sv(),
        scene.gamma_sv() >= 0.0,
        "gamma_sv >= 0",
    )?;
    sc(
        "surface.gamma_sv - gamma_sl",
        scene.gamma_sv() - scene.gamma_sl(),
        (scene.gamma_sv() - scene.gamma_sl()).abs() < 1.0,
        "partial wetting, |gamma_sv - gamma_sl| < 1",
    )?;
    let w2 = scene.omega2.unwrap_or(0.0);
    sc("gravity.omega2", w2, w2 >= 0.0, "omega2 >= 0")?;
    Ok(())
}

pub(crate) fn problem(
    scene: &Scene,
    st: &ShootSettings,
    omega2: f64,
    volume: f64,
    closure: Closure,
) -> Problem {
    Problem {
        j: scene.kind.j(),
        omega2,
        volume,
        pretension: scene.pretension,
        gamma_sv: scene.gamma_sv(),
        gamma_sl: scene.gamma_sl(),
        closure,
        tol: Tolerance {
            rtol: st.rtol,
            atol: st.atol,
        },
    }
}

/// Newton parameters; the scene's solver.max_iterations also caps each solve.
pub(crate) fn newton_params(scene: &Scene, st: &ShootSettings) -> NewtonParams {
    NewtonParams {
        tol: st.newton_tol,
        max_iter: st
            .max_newton
            .min(scene.solver.max_iterations.unwrap_or(usize::MAX)),
        fd_step: st.fd_step,
        floor: 0.1,
    }
}

/// Wall-clock limit of one solve: solver.time_limit_s, default 60 s.
pub(crate) fn time_limit(scene: &Scene) -> f64 {
    scene.solver.time_limit_s.unwrap_or(60.0)
}

/// Shooting unknowns of the zero-gravity closed form at `volume`.
fn zero_gravity_start(
    scene: &Scene,
    st: &ShootSettings,
    volume: f64,
) -> Result<[f64; M], ShootError> {
    let mut s = scene.clone();
    s.volume = volume;
    let z = zero_gravity::solve(&s).map_err(|e| ShootError::NoEquilibrium {
        reason: match e {
            ZeroGravityError::TriangleOpen => format!(
                "at V = {volume} Neumann's triangle (2.27) cannot close: the membrane tensions \
                 are too small against the liquid-air tension (raise the pretension)"
            ),
            ZeroGravityError::ReachesClamp => format!(
                "at V = {volume} the contact circle would reach the clamp (a >= 1) even \
                 without gravity (use a smaller volume)"
            ),
        },
    })?;
    // spherical cap: arc length theta_d / beta from the apex
    let x = [
        z.apex_curvature,
        z.theta_d / z.apex_curvature,
        z.apex_height,
        z.membrane_centre_height,
        z.t_m,
    ];
    problem(scene, st, 0.0, volume, Closure::Uniform)
        .with_wet_arc_length(x, z.theta_wm)
        .map_err(|reason| ShootError::NoEquilibrium {
            reason: format!("the zero-gravity start cannot be shot: {reason}"),
        })
}

/// A converged uniform-tension solution and how it was reached.
pub(crate) struct Solution {
    pub x: [f64; M],
    pub iterations: usize,
}

fn stuck(what: &str, from: f64, to: f64, log: bool, s: Stuck, seconds: f64) -> ShootError {
    if s.reason == "time limit" {
        return ShootError::TimeLimit { seconds };
    }
    if s.t == 0.0 {
        return ShootError::NoConvergence {
            residual: s.residual,
            iterations: s.iterations,
        };
    }
    let at = if log {
        (from.ln() + s.t * (to.ln() - from.ln())).exp()
    } else {
        from + s.t * (to - from)
    };
    ShootError::NoEquilibrium {
        reason: format!(
            "continuation in {what} from {from} to {to} stopped at {what} = {at:.6} ({}); \
             the branch has a fold there (e.g. the largest pendent drop) or the Newton budget \
             (max_newton, solver.max_iterations) is too small",
            s.reason
        ),
    }
}

/// The uniform-tension equilibrium on the small-volume branch.
pub(crate) fn solve_uniform(scene: &Scene, st: &ShootSettings) -> Result<Solution, ShootError> {
    check_inputs(scene, st)?;
    let clock = Instant::now();
    let limit = time_limit(scene);
    let deadline = || clock.elapsed().as_secs_f64() > limit;
    let prm = newton_params(scene, st);
    let w2 = scene.omega2.unwrap_or(0.0);
    let v = scene.volume;
    if w2 == 0.0 {
        let x0 = zero_gravity_start(scene, st, v)?;
        let pb = problem(scene, st, 0.0, v, Closure::Uniform);
        let s =
            newton::solve(|x| pb.residual(x), x0, &prm).map_err(|e| ShootError::NoConvergence {
                residual: e.residual,
                iterations: e.iterations,
            })?;
        return Ok(Solution {
            x: s.x,
            iterations: s.iterations,
        });
    }
    let vs = v.min(st.start_volume);
    let x0 = zero_gravity_start(scene, st, vs)?;
    // stage 1: switch gravity on at the small volume
    let a = continuation::follow(
        |t| problem(scene, st, t * w2, vs, Closure::Uniform),
        x0,
        &prm,
        0.25,
        st.max_continuation_steps,
        &deadline,
    )
    .map_err(|s| stuck("omega2", 0.0, w2, false, s, limit))?;
    if vs == v {
        return Ok(Solution {
            x: a.x,
            iterations: a.iterations,
        });
    }
    // stage 2: grow the volume at full gravity (in ln V)
    let (lv0, lv1) = (vs.ln(), v.ln());
    let b = continuation::follow(
        |t| {
            problem(
                scene,
                st,
                w2,
                (lv0 + t * (lv1 - lv0)).exp(),
                Closure::Uniform,
            )
        },
        a.x,
        &prm,
        0.2,
        st.max_continuation_steps,
        &deadline,
    )
    .map_err(|s| stuck("volume", vs, v, true, s, limit))?;
    Ok(Solution {
        x: b.x,
        iterations: a.iterations + b.iterations,
    })
}

/// Solve the scene by shooting (Appendix C) and report the equilibrium.
///
/// `stable` is true because the branch followed starts at small volume,
/// where the equilibrium is the energy minimum; the Hessian is not computed
/// (see docs/shooting.md).
pub fn shoot(
    scene: &Scene,
    settings: &ShootSettings,
) -> Result<elastocap_model::Report, ShootError> {
    let sol = solve_uniform(scene, settings)?;
    let pb = problem(
        scene,
        settings,
        scene.omega2.unwrap_or(0.0),
        scene.volume,
        Closure::Uniform,
    );
    let shape = pb
        .shape(&sol.x)
        .map_err(|reason| ShootError::NoEquilibrium { reason })?;
    let res = pb.residual_of(&shape);
    let residual = res.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    build(
        scene,
        &shape,
        &Meta {
            residual,
            iterations: sol.iterations,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The converged shape satisfies every shooting equation, in particular
    /// (B4) and (3.15), to 1e-10, for both kinds with gravity.
    #[test]
    fn volume_pretension_and_triple_point_are_satisfied() {
        let st = ShootSettings::default();
        for (kind, v) in [
            (elastocap_model::Kind::Sessile, 0.05),
            (elastocap_model::Kind::Pendent, 0.0548),
        ] {
            let mut scene = Scene::default_scene();
            scene.kind = kind;
            scene.volume = v;
            let sol = solve_uniform(&scene, &st).unwrap();
            let pb = problem(&scene, &st, 10.0, v, Closure::Uniform);
            let s = pb.shape(&sol.x).unwrap();
            assert!((s.volume - v).abs() < 1e-10 * v, "volume {}", s.volume);
            assert!((s.t0 - 1.5).abs() < 1e-10 * 1.5, "T0 {}", s.t0);
            assert!((s.z_wm - s.z_t).abs() < 1e-10, "triple point heights");
            assert!(s.z_clamp.abs() < 1e-10, "clamp");
            assert!((s.theta_wm - s.theta_wm_closure).abs() < 1e-10);
            // the pressure at the apex is the Laplace pressure 2 beta
            assert!((s.p - s.beta * 2.0 - 10.0 * s.z_apex).abs() < 1e-12);
        }
    }
}

#[cfg(test)]
mod fold {
    use super::*;

    /// A pendent drop on a nearly rigid hydrophobic membrane has a largest
    /// volume: along the drop's arc length the volume passes a maximum near
    /// 0.0324, and `shoot` beyond it reports NoEquilibrium.
    #[test]
    fn pendent_branch_ends_at_a_largest_volume() {
        let text = elastocap_model::scene::DEFAULT_SCENE_TOML
            .replace("kind = \"sessile\"", "kind = \"pendent\"")
            .replace("pretension = 1.5", "pretension = 20.0")
            .replace("young_angle_deg = 75", "young_angle_deg = 120")
            .replace("volume = 0.05", "volume = 0.03");
        let scene = Scene::from_toml_str(&text).unwrap();
        let st = ShootSettings::default();
        let sol = solve_uniform(&scene, &st).unwrap();
        let pb = problem(&scene, &st, 10.0, 0.03, Closure::Uniform);
        let (mut x, s0) = (sol.x, sol.x[1]);
        let mut vols = vec![];
        for k in 0..12 {
            // prescribe the drop's arc length instead of the volume
            let target = s0 * (1.0 + 0.01 * k as f64);
            let f = |y: &[f64; M]| {
                let mut r = pb.residual(y)?;
                r[3] = y[1] - target;
                Ok(r)
            };
            x = newton::solve(f, x, &newton_params(&scene, &st)).unwrap().x;
            vols.push(pb.shape(&x).unwrap().volume);
        }
        let vmax = vols.iter().cloned().fold(0.0, f64::max);
        assert!(vmax > 0.032 && vmax < 0.0325, "largest volume {vmax}");
        assert!(
            vols.last().unwrap() < &vmax && vols[0] < vmax,
            "a maximum inside"
        );
        let mut big = scene.clone();
        big.volume = 0.05;
        let e = crate::shoot(&big, &st).unwrap_err();
        assert!(matches!(e, ShootError::NoEquilibrium { .. }), "{e}");
        assert!(e.to_string().contains("fold"), "{e}");
    }
}
