//! The largest drop of a branch: the fold in V of the branch from small
//! drops, located by the path follower (`elastocap_path::fold`).

use std::time::Instant;

use elastocap_model::{Kind, Parameter, Report, Scene};
use elastocap_path::{follow_arclength, End, Fold};

use crate::classify;
use crate::error::Stall;
use crate::estimate;
use crate::membrane::Membrane;
use crate::report;
use crate::shape::M;
use crate::solve::{corrector, equilibrium, options, supported, tolerance};
use crate::stage::{Shooting, Stage};
use crate::work::Work;
use crate::{ShootError, ShootSettings};

/// Far beyond any drop the clamp can hold (the contact circle a < 1).
const FAR_VOLUME: f64 = 20.0;

/// The largest pendent drop of a scene: the fold of its small-volume branch.
#[derive(Debug, Clone, PartialEq)]
pub struct MaxVolume {
    /// V_max: above it no pendent equilibrium exists on the branch (the drop would detach)
    pub volume: f64,
    /// the drop's angle at the fold (deg)
    pub theta_d_deg: f64,
    /// the wet membrane's angle at the fold (deg)
    pub theta_wm_deg: f64,
    /// the dry membrane's angle at the fold (deg)
    pub theta_dm_deg: f64,
    /// mechanical tension T^m
    pub t_m: f64,
    /// the contact radius a (by r0)
    pub contact_radius: f64,
    /// the apex curvature beta
    pub apex_curvature: f64,
    /// pressure at the clamp level
    pub pressure: f64,
    /// H_T (5.1) at the fold
    pub energy: f64,
    /// the full report of the state at the fold (its `volume` is V_max;
    /// `errors` includes V_max's own estimate as "volume")
    pub report: Report,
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
    let clock = Instant::now();
    settings.validate()?;
    supported(scene)?;
    if scene.kind() != Kind::Pendent {
        return Err(ShootError::InvalidScene {
            field: "kind",
            value: scene.j(),
            allowed: "a pendent scene (kind = \"pendent\"): only hanging drops detach",
        });
    }
    let w2 = scene.gravity();
    if !(w2 > 0.0) {
        return Err(ShootError::InvalidScene {
            field: "gravity.omega2",
            value: w2,
            allowed: "omega2 > 0: without gravity a pendent drop has no largest volume",
        });
    }
    branch_max_volume(scene, settings, clock)
}

/// The fold in V of the small-volume branch of any scene with gravity.
pub fn branch_max_volume(
    scene: &Scene,
    st: &ShootSettings,
    clock: Instant,
) -> Result<MaxVolume, ShootError> {
    let w2 = scene.gravity();
    let mut work = Work::new(scene.budget());
    let sys = Membrane::new(scene, tolerance(st), Stage::Volume { omega2: w2 });
    let (vs, x) = start_below_the_fold(&sys, &mut work, st, w2)?;
    let (fold, before, steps) = fold_beyond(&sys, &mut work, st, vs, x)?;
    let vmax = fold.lambda.exp();
    // the fold point itself is marginal (a zero eigenvalue): the end of the
    // stable branch, reported as its limit
    let mut r = report::membrane(&sys, (w2, vmax), &fold.state, st, work.used)?;
    r.errors = estimate::fold(&sys, w2, before, (fold.lambda, vmax), st, &r);
    r.solve_ms = clock.elapsed().as_secs_f64() * 1e3;
    Ok(MaxVolume {
        volume: vmax,
        theta_d_deg: r.theta_d_deg,
        theta_wm_deg: r.theta_wm_deg,
        theta_dm_deg: r.theta_dm_deg,
        t_m: r.t_m,
        contact_radius: r.contact_radius,
        apex_curvature: r.apex_curvature,
        pressure: r.pressure,
        energy: r.energy,
        report: r,
        continuation_steps: steps,
    })
}

/// An equilibrium below the fold: at the start volume, or smaller if the
/// start volume is past it.
fn start_below_the_fold(
    sys: &Membrane,
    work: &mut Work,
    st: &ShootSettings,
    w2: f64,
) -> Result<(f64, [f64; M]), ShootError> {
    let mut vs = st.start_volume;
    let mut start = equilibrium(sys, work, st, vs, w2);
    for k in 1..=2 {
        if matches!(start, Err(ShootError::NoEquilibrium { .. })) {
            vs = st.start_volume / 30f64.powi(k);
            start = equilibrium(sys, work, st, vs, w2);
        }
    }
    start.map(|x| (vs, x))
}

/// The fold in V beyond (vs, x), the last path point before it, and the
/// steps taken.
#[allow(clippy::type_complexity)]
fn fold_beyond(
    sys: &Membrane,
    work: &mut Work,
    st: &ShootSettings,
    vs: f64,
    x: [f64; M],
) -> Result<(Fold<[f64; M]>, (f64, [f64; M]), usize), ShootError> {
    let s = sys.at(Stage::Volume {
        omega2: sys.scene.gravity(),
    });
    let mut b = corrector(s, work, st);
    let (l0, far) = (vs.ln(), FAR_VOLUME.ln());
    let path = follow_arclength(&mut b, x, l0, &[far], &options(st, 0.05), true);
    if let (End::Fold, Some(f)) = (&path.end, path.folds.last()) {
        let before = path.points.last().map_or((l0, x), |p| (p.lambda, p.state));
        return Ok((f.clone(), before, path.steps));
    }
    match classify::finish(&b, &path, (l0, x), far) {
        Err(e) => Err(e),
        Ok(_) => Err(ShootError::Stalled {
            parameter: Some(Parameter::Volume),
            reached: FAR_VOLUME,
            requested: FAR_VOLUME,
            stall: Stall::Steps { steps: path.steps },
        }),
    }
}
