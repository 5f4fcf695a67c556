//! `shoot`: the scene's equilibrium on the small-volume branch.
//!
//! Path: the zero-gravity closed form at V_s = min(V, start_volume) starts
//! Newton; gravity omega2 is switched on at V_s; then ln V grows to the
//! scene's volume, both by pseudo-arclength continuation (`arclength.rs`).
//! Pendent drops, and sessile drops on soft membranes, can have several
//! equilibria at one (V, T0): this path follows the one connected to small
//! drops, and a fold of it (V_max) is an error that states the physical
//! reason (`diagnose`). `pendent_max_volume` returns that fold.

use std::time::Instant;

use elastocap_model::zero_gravity::{self, ZeroGravityError};
use elastocap_model::{Material, Scene};

use crate::arclength::{self, ArcStuck, End, Point};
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
        "a positive mechanical pre-tension T0 > 2 gamma_sv (otherwise the membrane is in \
         compression and would wrinkle; raise the pretension)",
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
        "partial wetting, |gamma_sv - gamma_sl| < 1 (gamma_sv - gamma_sl >= 1 is complete \
         wetting: the drop spreads over the whole membrane)",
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

/// The scene's solver.max_iterations: the Newton iterations allowed in all
/// (over every continuation stage); unlimited when not given.
pub(crate) fn budget(scene: &Scene) -> usize {
    scene.solver.max_iterations.unwrap_or(usize::MAX)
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
                 are too small against the liquid-air tension at every mechanical tension the \
                 drop can stretch the membrane to (T_wm + T_dm < 1; with gamma_sv = gamma_sl = 0 \
                 T^m must reach 0.5), so the drop would engulf the membrane, the membrane \
                 wrapping the drop completely (raise the pretension)"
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

/// A physical description of a state where a branch ends (a fold or a
/// shot that fails), for the error message.
pub(crate) fn diagnose(scene: &Scene, pb: &Problem, x: &[f64; M]) -> String {
    let Ok(s) = pb.shape(x) else {
        return "the last state cannot be shot".into();
    };
    let j = pb.j;
    let wedge = s.theta_d + j * s.theta_wm;
    let state = format!(
        "theta_d = {:.2} deg, theta_wm = {:.2} deg, theta_dm = {:.2} deg, T^m = {:.5}, \
         contact radius a = {:.4}",
        s.theta_d.to_degrees(),
        s.theta_wm.to_degrees(),
        s.theta_dm.to_degrees(),
        s.t_wm_m,
        s.a
    );
    let c_wm = elastocap_model::neumann::closure_cosines(s.t_wm, s.t_dm).map(|c| c.0);
    // engulfing: the triangle nearly flat with the wet membrane wrapped
    // round the liquid (not a drop close to complete drying, where theta_d
    // alone makes the wedge wide)
    let wrapped = j * s.theta_wm > std::f64::consts::FRAC_PI_2;
    if wrapped && (wedge > 150f64.to_radians() || c_wm.is_some_and(|c| c < -0.9)) {
        return format!(
            "the drop would engulf the membrane: Neumann's triangle (1, T_wm, T_dm) is at the \
             edge of closing (liquid wedge angle theta_d + j theta_wm = {:.2} deg, close to 180), \
             the membrane wraps the liquid and the contact circle closes ({state}); raise the \
             pretension (T^m must stay above the closing threshold, 0.5 when gamma_sv = \
             gamma_sl = 0) or use a smaller drop or weaker gravity",
            wedge.to_degrees()
        );
    }
    if scene.kind == elastocap_model::Kind::Pendent {
        return format!(
            "the pendent drop would detach: its weight can no longer be held by the contact \
             line ({state})"
        );
    }
    format!(
        "the sessile drop sinks into a deepening pouch and the branch folds over ({state}); \
         past the fold the branch returns to smaller volumes as ever deeper pouches whose \
         contact circle closes over the liquid: a larger drop would sink into the membrane, it \
         has no equilibrium connected to small drops"
    )
}

fn arc_stuck(
    scene: &Scene,
    what: &str,
    pb: &Problem,
    s: ArcStuck,
    value: f64,
    seconds: f64,
) -> ShootError {
    if s.reason == "time limit" {
        return ShootError::TimeLimit { seconds };
    }
    if s.reason == arclength::BUDGET {
        let residual = pb.residual(&s.last.x).map_or(f64::INFINITY, |r| {
            r.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
        });
        return ShootError::NoConvergence {
            residual,
            iterations: s.iterations,
        };
    }
    let a = pb.shape(&s.last.x).map_or(0.0, |sh| sh.a);
    if s.reason.contains("clamp") || s.reason.contains("outside (0, 1)") || a > 0.98 {
        return ShootError::NoEquilibrium {
            reason: format!(
                "continuation in {what} stopped at {what} = {value:.6}: the drop reaches the \
                 clamp (contact radius a = {a:.4}, {}), it would spill over the clamped \
                 edge",
                s.reason
            ),
        };
    }
    ShootError::NoEquilibrium {
        reason: format!(
            "continuation in {what} stopped at {what} = {value:.6} ({}); there {}",
            s.reason,
            diagnose(scene, pb, &s.last.x)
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
    let no_conv = |e: newton::NewtonFailure| ShootError::NoConvergence {
        residual: e.residual,
        iterations: e.iterations,
    };
    if w2 == 0.0 {
        let x0 = zero_gravity_start(scene, st, v)?;
        let pb = problem(scene, st, 0.0, v, Closure::Uniform);
        let s = newton::solve(|x| pb.residual(x), x0, &prm).map_err(no_conv)?;
        return Ok(Solution {
            x: s.x,
            iterations: s.iterations,
        });
    }
    let vs = v.min(st.start_volume);
    // stage 1: switch gravity on at the small volume (pseudo-arclength in omega2)
    let first = match gravity_on(scene, st, vs, &deadline) {
        Ok((xa, it)) => return grow_volume(scene, st, xa, vs, it, &deadline),
        Err(e @ ShootError::NoEquilibrium { .. }) => e,
        Err(e) => return Err(e),
    };
    if vs < v {
        // near the edge of closing small drops can be engulfed where larger
        // ones are not: switch gravity on at the full volume instead
        match gravity_on(scene, st, v, &deadline) {
            Ok((x, iterations)) => return Ok(Solution { x, iterations }),
            Err(ShootError::NoEquilibrium { .. }) => {}
            Err(e) => return Err(e),
        }
    }
    // the largest drop of the branch may be smaller than the start volume
    // (strongly hydrophobic pendent drops): start smaller, find its fold
    for k in 1..=2 {
        let vk = vs / 30f64.powi(k);
        if let Ok((xa, it)) = gravity_on(scene, st, vk, &deadline) {
            return grow_volume(scene, st, xa, vk, it, &deadline);
        }
    }
    Err(first)
}

/// Stage 2: grow the volume from `vs` (state `xa`, at full gravity) to the
/// scene's (pseudo-arclength in ln V); a fold is an error with V_max.
fn grow_volume(
    scene: &Scene,
    st: &ShootSettings,
    xa: [f64; M],
    vs: f64,
    iterations: usize,
    deadline: &dyn Fn() -> bool,
) -> Result<Solution, ShootError> {
    let v = scene.volume;
    if vs == v {
        return Ok(Solution { x: xa, iterations });
    }
    let w2 = scene.omega2.unwrap_or(0.0);
    let prm = newton_params(scene, st);
    let limit = time_limit(scene);
    let at_v = |l: f64| problem(scene, st, w2, l.exp(), Closure::Uniform);
    let b = arclength::follow(
        at_v,
        xa,
        vs.ln(),
        v.ln(),
        &prm,
        0.05,
        st.max_continuation_steps,
        budget(scene).saturating_sub(iterations),
        deadline,
    )
    .map_err(|s| {
        let l = s.last.lam;
        arc_stuck(scene, "volume", &at_v(l), s, l.exp(), limit)
    })?;
    let iterations = iterations + b.iterations;
    match b.end {
        End::Reached { x } => Ok(Solution { x, iterations }),
        End::Fold { points } => Err(fold_error(scene, st, &points, v)),
    }
}

/// The equilibrium at volume `v` with the scene's gravity, from the
/// zero-gravity closed form by pseudo-arclength continuation in omega2.
fn gravity_on(
    scene: &Scene,
    st: &ShootSettings,
    v: f64,
    deadline: &dyn Fn() -> bool,
) -> Result<([f64; M], usize), ShootError> {
    let prm = newton_params(scene, st);
    let limit = time_limit(scene);
    let w2 = scene.omega2.unwrap_or(0.0);
    let x0 = zero_gravity_start(scene, st, v)?;
    let pb0 = problem(scene, st, 0.0, v, Closure::Uniform);
    let s0 =
        newton::solve(|x| pb0.residual(x), x0, &prm).map_err(|e| ShootError::NoConvergence {
            residual: e.residual,
            iterations: e.iterations,
        })?;
    let at_w = |w: f64| problem(scene, st, w, v, Closure::Uniform);
    let a = arclength::follow(
        at_w,
        s0.x,
        0.0,
        w2,
        &prm,
        0.1,
        st.max_continuation_steps,
        budget(scene).saturating_sub(s0.iterations),
        deadline,
    )
    .map_err(|s| {
        let w = s.last.lam;
        arc_stuck(scene, "omega2", &at_w(w), s, w, limit)
    })?;
    let iterations = s0.iterations + a.iterations;
    match a.end {
        End::Reached { x } => Ok((x, iterations)),
        End::Fold { points } => {
            let top = points
                .iter()
                .max_by(|p, q| p.lam.total_cmp(&q.lam))
                .copied()
                .unwrap_or(points[0]);
            Err(ShootError::NoEquilibrium {
                reason: format!(
                    "at V = {v} the branch folds when gravity is switched on: no equilibrium \
                     above omega2 = {:.6}; there {}",
                    top.lam,
                    diagnose(scene, &at_w(top.lam), &top.x)
                ),
            })
        }
    }
}

/// The error for a volume beyond the fold of the small-volume branch.
fn fold_error(scene: &Scene, st: &ShootSettings, points: &[Point], v: f64) -> ShootError {
    let w2 = scene.omega2.unwrap_or(0.0);
    let pb = problem(scene, st, w2, v, Closure::Uniform);
    let (vmax, x) = match arclength::volume_fold(&pb, points, &newton_params(scene, st)) {
        Ok(f) => f,
        Err(_) => {
            let top = points
                .iter()
                .max_by(|p, q| p.lam.total_cmp(&q.lam))
                .copied()
                .unwrap_or(points[0]);
            (top.lam.exp(), top.x)
        }
    };
    let what = if scene.kind == elastocap_model::Kind::Pendent {
        "pendent"
    } else {
        "sessile"
    };
    ShootError::NoEquilibrium {
        reason: format!(
            "no {what} equilibrium above V_max = {vmax:.6} (V = {v} requested): the volume is \
             largest at a fold of the branch, where {}",
            diagnose(scene, &pb, &x)
        ),
    }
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

/// The largest pendent drop of a scene: the fold of its small-volume branch.
#[derive(Debug, Clone, PartialEq)]
pub struct MaxVolume {
    /// V_max: above it no pendent equilibrium exists on the branch (the drop would detach)
    pub volume: f64,
    pub theta_d_deg: f64,
    pub theta_wm_deg: f64,
    pub theta_dm_deg: f64,
    /// mechanical tension T^m
    pub t_m: f64,
    pub contact_radius: f64,
    pub apex_curvature: f64,
    /// pressure at the clamp level
    pub pressure: f64,
    pub energy: f64,
    /// the full report of the state at the fold (its `volume` is V_max)
    pub report: elastocap_model::Report,
    /// pseudo-arclength steps taken to reach the fold
    pub continuation_steps: usize,
}

/// Follow the small-volume branch of a pendent scene (its volume is ignored,
/// every other parameter kept) by pseudo-arclength continuation in ln V up
/// to its fold, and return the largest volume and the state there.
pub fn pendent_max_volume(
    scene: &Scene,
    settings: &ShootSettings,
) -> Result<MaxVolume, ShootError> {
    if scene.kind != elastocap_model::Kind::Pendent {
        return Err(ShootError::InvalidScene {
            field: "kind",
            value: scene.kind.j(),
            allowed: "a pendent scene (kind = \"pendent\"): only hanging drops detach",
        });
    }
    let w2 = scene.omega2.unwrap_or(0.0);
    if !(w2 > 0.0) {
        return Err(ShootError::InvalidScene {
            field: "gravity.omega2",
            value: w2,
            allowed: "omega2 > 0: without gravity a pendent drop has no largest volume",
        });
    }
    branch_max_volume(scene, settings)
}

/// The fold in V of the small-volume branch of any scene with gravity.
pub(crate) fn branch_max_volume(
    scene: &Scene,
    settings: &ShootSettings,
) -> Result<MaxVolume, ShootError> {
    let w2 = scene.omega2.unwrap_or(0.0);
    let mut small = scene.clone();
    small.volume = settings.start_volume;
    check_inputs(&small, settings)?;
    let clock = Instant::now();
    let limit = time_limit(scene);
    let deadline = || clock.elapsed().as_secs_f64() > limit;
    // start below the fold: the start volume, or smaller if it is past it
    let mut start = solve_uniform(&small, settings);
    for k in 1..=2 {
        if matches!(start, Err(ShootError::NoEquilibrium { .. })) {
            small.volume = settings.start_volume / 30f64.powi(k);
            start = solve_uniform(&small, settings);
        }
    }
    let start = start?;
    let prm = newton_params(scene, settings);
    let at_v = |l: f64| problem(scene, settings, w2, l.exp(), Closure::Uniform);
    let l0 = small.volume.ln();
    // far beyond any drop the clamp can hold (the contact circle a < 1)
    let l1 = 20f64.ln();
    let path = arclength::follow(
        at_v,
        start.x,
        l0,
        l1,
        &prm,
        0.05,
        settings.max_continuation_steps,
        budget(scene).saturating_sub(start.iterations),
        &deadline,
    )
    .map_err(|s| {
        let l = s.last.lam;
        arc_stuck(scene, "volume", &at_v(l), s, l.exp(), limit)
    })?;
    let points = match path.end {
        End::Fold { points } => points,
        End::Reached { .. } => {
            return Err(ShootError::NoEquilibrium {
                reason: "the pendent branch reached V = 20 without a fold".into(),
            })
        }
    };
    let pb = at_v(l0);
    let (vmax, x) =
        arclength::volume_fold(&pb, &points, &prm).map_err(|e| ShootError::NoEquilibrium {
            reason: format!("the fold of the pendent branch could not be located ({e})"),
        })?;
    let mut at = scene.clone();
    at.volume = vmax;
    let pbm = problem(&at, settings, w2, vmax, Closure::Uniform);
    let shape = pbm
        .shape(&x)
        .map_err(|reason| ShootError::NoEquilibrium { reason })?;
    let res = pbm.residual_of(&shape);
    let residual = res.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let report = build(
        &at,
        &shape,
        &Meta {
            residual,
            iterations: start.iterations + path.iterations,
        },
    )?;
    Ok(MaxVolume {
        volume: vmax,
        theta_d_deg: report.theta_d_deg,
        theta_wm_deg: report.theta_wm_deg,
        theta_dm_deg: report.theta_dm_deg,
        t_m: report.t_m,
        contact_radius: report.contact_radius,
        apex_curvature: report.apex_curvature,
        pressure: report.pressure,
        energy: report.energy,
        report,
        continuation_steps: path.steps,
    })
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

#[cfg(test)]
mod past_the_fold {
    use super::*;

    /// The Fig 3 setting (T0 = 2, gamma_sv = gamma_sl = 0.5, omega2 = 10):
    /// past its fold near V = 0.99 the branch returns to smaller volumes as
    /// ever deeper pouches with a shrinking contact circle, and the wet
    /// membrane turns past 90 deg (not a graph over r); the arc-length
    /// formulation follows it, and no point of it reaches V = 2.
    #[test]
    fn fig3_branch_turns_back_into_a_closing_pouch() {
        let text = "kind = \"sessile\"\n[drop]\nvolume = 2.0\n[membrane]\npretension = 2.0\n\
                    [surface]\ngamma_sv = 0.5\ngamma_sl = 0.5\n[gravity]\nomega2 = 10.0\n";
        let scene = Scene::from_toml_str(text).unwrap();
        let st = ShootSettings::default();
        let mut start = scene.clone();
        start.volume = 0.9;
        let x = solve_uniform(&start, &st).unwrap().x;
        let at_v = |l: f64| problem(&scene, &st, 10.0, l.exp(), Closure::Uniform);
        let (mut vmax, mut turned, mut last_a) = (0.0_f64, false, 1.0_f64);
        let mut shrinking = true;
        let mut wm_max = 0.0_f64;
        let mut n = 0;
        let mut trace = |p: &Point| {
            n += 1;
            let pb = at_v(p.lam);
            let s = pb.shape(&p.x).unwrap();
            let r = pb.residual_of(&s);
            assert!(r.iter().all(|v| v.abs() < 1e-8), "{r:?}");
            let v = p.lam.exp();
            assert!(v < 1.0, "the branch reaches V = {v}");
            if v < vmax {
                turned = true;
            }
            vmax = vmax.max(v);
            if turned && vmax - v > 0.1 {
                shrinking &= s.a < last_a;
                last_a = s.a;
                wm_max = wm_max.max(s.theta_wm);
            }
            n < 600 && s.theta_wm < 95f64.to_radians()
        };
        let _ = arclength::follow_traced(
            at_v,
            x,
            0.9f64.ln(),
            2f64.ln(),
            &newton_params(&scene, &st),
            0.05,
            2000,
            usize::MAX,
            &|| false,
            Some(&mut trace),
        );
        assert!(turned && vmax > 0.985 && vmax < 0.995, "V_max {vmax}");
        assert!(shrinking, "the contact circle closes on the way back");
        assert!(
            wm_max > 90f64.to_radians(),
            "theta_wm {}",
            wm_max.to_degrees()
        );
    }
}
