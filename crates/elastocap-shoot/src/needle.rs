//! A pendent drop hanging from a needle (`[substrate] needle = true`):
//! the drop pinned at the rim r = 1 of the tip (`pinned_plane.rs` with
//! a = 1, lengths by the needle's outer radius), its angle at the rim free
//! within Gibbs' criterion. Reported: the apex curvature, the apex height
//! (negative: below the tip), the angle at the rim, the area, the
//! Worthington number Wo = V omega2 / (2 pi) and the largest volume the
//! needle holds — the fold of V along the branch from small drops
//! ([`needle_max_volume`]). Past the fold the far branch
//! ([`needle_branch`]) goes on, unstable, until the profile would touch
//! itself or the needle: a typed end ([`BranchEnd`]).

use elastocap_model::error::Num;
use elastocap_model::scene::{MAX_VOLUME, MIN_VOLUME};
use elastocap_model::{Budget, Quantity, Report, Scene};
use elastocap_path::{follow_arclength, Branch, End, Options};

use crate::branch::ShootBranch;
use crate::classify;
use crate::estimate::{loosened, LEVELS};
use crate::pinned_plane::{angle_range_deg, pinned_report, pinned_state, PinnedPlane};
use crate::solve::{corrector, equilibrium, newton_params, options, tolerance};
use crate::stage::{Shooting, Stage};
use crate::touch::Touch;
use crate::work::Work;
use crate::{ShootError, ShootSettings};

/// The largest drop a needle holds.
#[derive(Debug, Clone, PartialEq)]
pub struct NeedleMaxVolume {
    /// V_max (by R^3)
    pub volume: f64,
    /// its estimated error: the fold relocated with the integrator's
    /// tolerances loosened (as `estimate::fold`)
    pub error: f64,
    /// the state at the fold (its volume V_max; `stable` false: marginal)
    pub report: Report,
}

fn needle_only(scene: &Scene) -> Result<(), ShootError> {
    if scene.is_needle() {
        Ok(())
    } else {
        Err(ShootError::InvalidScene {
            field: "substrate.needle",
            value: 0.0,
            allowed: "a needle scene ([substrate] needle = true)",
        })
    }
}

/// A state on the branch below the fold: at the start volume (or a
/// thirtieth of it where that is past the fold).
fn start(
    sys: &PinnedPlane,
    work: &mut Work,
    st: &ShootSettings,
    w2: f64,
) -> Result<(f64, [f64; 2]), ShootError> {
    let mut vs = st.start_volume;
    let mut x = equilibrium(sys, work, st, vs, w2);
    if matches!(x, Err(ShootError::NoEquilibrium { .. })) {
        vs /= 30.0;
        x = equilibrium(sys, work, st, vs, w2);
    }
    x.map(|x| (vs, x))
}

/// The fold of V along the branch from (lambda0 = ln V0, x0): its ln V,
/// state, and the last point before it.
#[allow(clippy::type_complexity)]
fn fold(
    sys: PinnedPlane,
    work: &mut Work,
    st: &ShootSettings,
    (l0, x0): (f64, [f64; 2]),
    first: f64,
) -> Result<(f64, [f64; 2], (f64, [f64; 2])), ShootError> {
    let mut b = corrector(sys, work, st);
    let path = follow_arclength(
        &mut b,
        x0,
        l0,
        &[MAX_VOLUME.ln()],
        &options(st, first),
        true,
    );
    if let (End::Fold, Some(f)) = (&path.end, path.folds.last()) {
        let before = path.points.last().map_or((l0, x0), |p| (p.lambda, p.state));
        return Ok((f.lambda, f.state, before));
    }
    match classify::finish(&b, &path, (l0, x0), MAX_VOLUME.ln()) {
        Err(e) => Err(e),
        Ok(_) => Err(ShootError::Stalled {
            parameter: Some(elastocap_model::Parameter::Volume),
            reached: MAX_VOLUME,
            requested: MAX_VOLUME,
            stall: crate::Stall::Secant,
        }),
    }
}

/// The largest drop the needle of `scene` holds (its volume ignored): the
/// fold of V along the branch from small drops, located by the path
/// follower, with its error estimate. Without gravity there is none (an
/// `InvalidScene` naming gravity.omega2).
pub fn needle_max_volume(scene: &Scene, st: &ShootSettings) -> Result<NeedleMaxVolume, ShootError> {
    st.validate()?;
    needle_only(scene)?;
    let w2 = scene.gravity();
    if !(w2 > 0.0) {
        return Err(ShootError::InvalidScene {
            field: "gravity.omega2",
            value: w2,
            allowed: "omega2 > 0: without gravity a needle holds any volume",
        });
    }
    let tol = tolerance(st);
    let sys = PinnedPlane::of(scene, tol, Stage::Volume { omega2: w2 });
    let mut work = Work::new(scene.budget());
    let (vs, x) = start(&sys, &mut work, st, w2)?;
    let (lf, xf, before) = fold(sys, &mut work, st, (vs.ln(), x), 0.05)?;
    let vmax = lf.exp();
    // the fold relocated at loosened tolerances, from the point before it
    let mut error: f64 = 0.0;
    for level in LEVELS {
        let lt = loosened(tol, level);
        let ls = sys.with_tol(lt);
        let prm = crate::newton::NewtonParams {
            tol: st.newton_tol.max(1e-2 * lt.rtol),
            ..newton_params(st, crate::solve::CORRECTOR_ITERATIONS)
        };
        let mut w = Work::new(Budget::default());
        let Ok(x0) = ShootBranch::new(ls, &mut w, prm).solve_at(before.0, &before.1) else {
            continue;
        };
        let first = (0.25 * (lf - before.0)).clamp(1e-6, 0.01);
        if let Ok((l, _, _)) = fold(ls, &mut w, st, (before.0, x0), first) {
            error = error.max((l.exp() - vmax).abs() / (lt.rtol / tol.rtol - 1.0));
        }
    }
    error += 4.0 * f64::EPSILON * vmax;
    let at = sys.at(Stage::Gravity { volume: vmax });
    let watching = PinnedPlane {
        watch_touch: true,
        ..at
    };
    if let Err(crate::Shot::Touches(t)) = watching.shot(w2, &xf) {
        return Err(ShootError::NoEquilibrium {
            reason: elastocap_model::NoEquilibrium::Touches {
                needle: t == Touch::Needle,
            },
            detail: format!("at the fold V = {}", Num(vmax)),
        });
    }
    let mut report =
        pinned_report(scene, &at, w2, &xf, work.used).ok_or_else(crate::report::unshootable)?;
    // the fold is marginal: the end of the stable branch
    report.stable = false;
    Ok(NeedleMaxVolume {
        volume: vmax,
        error,
        report,
    })
}

/// The needle drop of `scene` at its volume on the branch from small
/// drops: the pinned state at the rim (refused by Gibbs' criterion as
/// `LeavesPin`; past the largest volume a `Fold`), with the largest volume
/// and its estimate (NaN without gravity).
pub fn needle_drop(scene: &Scene, st: &ShootSettings) -> Result<Report, ShootError> {
    needle_only(scene)?;
    let clock = std::time::Instant::now();
    let mut r = pinned_state(scene, st)?;
    if scene.gravity() > 0.0 {
        let m = needle_max_volume(scene, st)?;
        if let Some(c) = r.contact.as_mut() {
            c.max_volume = m.volume;
        }
        if let Some(e) = r.errors.as_mut() {
            e.set(Quantity::MaxVolume, m.error);
        }
    }
    r.solve_ms = clock.elapsed().as_secs_f64() * 1e3;
    Ok(r)
}

/// How a needle drop's branch ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BranchEnd {
    /// the profile would touch itself (a pinching neck, two lobes) or the needle
    Touches {
        /// where it touches
        touch: Touch,
        /// the volume there
        volume: f64,
    },
    /// the angle at the rim leaves Gibbs' range (the line would climb the
    /// wall or recede onto the tip)
    LeavesRim {
        /// the angle at the rim (degrees)
        angle_deg: f64,
        /// the volume there
        volume: f64,
    },
    /// the requested number of folds of V was passed (the second fold is
    /// the smallest drop of the far branch: its neck narrowest)
    Folds {
        /// the folds passed
        folds: usize,
        /// the volume there
        volume: f64,
    },
    /// the volume left [1e-12, 1e6]
    Window {
        /// the volume there
        volume: f64,
    },
    /// the continuation stopped for no geometric reason, or took its
    /// steps (`ShootSettings::max_continuation_steps`)
    Stalled {
        /// the volume there
        volume: f64,
    },
}

impl std::fmt::Display for BranchEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            BranchEnd::Touches { touch, volume } => {
                write!(f, "{touch} at V = {}", Num(volume))
            }
            BranchEnd::LeavesRim { angle_deg, volume } => write!(
                f,
                "the angle at the rim {} deg leaves Gibbs' range at V = {}",
                Num(angle_deg),
                Num(volume)
            ),
            BranchEnd::Folds { folds, volume } => {
                write!(
                    f,
                    "{folds} folds of V passed, the last at V = {}",
                    Num(volume)
                )
            }
            BranchEnd::Window { volume } => {
                write!(f, "the volume left [1e-12, 1e6] at {}", Num(volume))
            }
            BranchEnd::Stalled { volume } => {
                write!(f, "the continuation stalled at V = {}", Num(volume))
            }
        }
    }
}

/// One state of the branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchPoint {
    /// the drop's volume
    pub volume: f64,
    /// the apex curvature beta
    pub apex_curvature: f64,
    /// negative: below the tip
    pub apex_height: f64,
    /// the meridian's angle at the rim (deg)
    pub rim_angle_deg: f64,
    /// the narrowest radius of a neck between the apex and the rim (NaN
    /// without a neck)
    pub neck_radius: f64,
    /// before the first fold (a minimum at fixed volume); after it unstable
    pub stable: bool,
}

/// The branch of a needle drop from small drops through its largest
/// volume and on, until it ends ([`BranchEnd`]).
#[derive(Debug, Clone, PartialEq)]
pub struct NeedleBranch {
    /// the states, in path order
    pub points: Vec<BranchPoint>,
    /// the folds of V passed, in order (the first is the largest volume)
    pub folds: Vec<f64>,
    /// why the branch ends
    pub end: BranchEnd,
}

/// The needle drop as a path that stops once it has turned `limit` times
/// in V (seen on the points the follower keeps).
struct Turns<'w> {
    inner: ShootBranch<'w, PinnedPlane, 2>,
    omega2: f64,
    /// the last states seen (the fold's stability asks again for the two
    /// points around it) and the last volume
    seen: Vec<[f64; 2]>,
    last: Option<f64>,
    rising: bool,
    turns: usize,
    limit: usize,
}

impl Branch for Turns<'_> {
    type State = [f64; 2];
    type Failure = crate::newton::NewtonFailure;
    fn solve_at(&mut self, l: f64, g: &[f64; 2]) -> Result<[f64; 2], Self::Failure> {
        self.inner.solve_at(l, g)
    }
    fn coords(&self, x: &[f64; 2]) -> Vec<f64> {
        self.inner.coords(x)
    }
    fn predict(&self, base: &[f64; 2], dy: &[f64]) -> [f64; 2] {
        self.inner.predict(base, dy)
    }
    fn solve_on(
        &mut self,
        plane: &elastocap_path::Plane,
        guess: &[f64; 2],
        lambda_guess: f64,
    ) -> elastocap_path::OnPlane<[f64; 2], Self::Failure> {
        self.inner.solve_on(plane, guess, lambda_guess)
    }
    fn stable(&mut self, x: &[f64; 2]) -> Option<bool> {
        if self.seen.contains(x) {
            return Some(self.turns == 0);
        }
        if self.seen.len() == 4 {
            self.seen.remove(0);
        }
        self.seen.push(*x);
        let sys = self.inner.system;
        let v = sys
            .shot(self.omega2, x)
            .map(|(o, _)| -sys.j * o.y[crate::meridian::VOL])
            .unwrap_or(f64::NAN);
        if let Some(before) = self.last {
            let up = v > before;
            if up != self.rising {
                self.turns += 1;
                self.rising = up;
            }
        }
        self.last = Some(v);
        Some(self.turns == 0)
    }
    fn last_iterations(&self) -> usize {
        self.inner.last_iterations()
    }
    fn expired(&self) -> bool {
        self.inner.expired() || self.turns >= self.limit
    }
}

/// The narrowest neck of a meridian (apex first): the smallest interior
/// local minimum of r (NaN without one).
fn neck_radius(points: &[[f64; 2]]) -> f64 {
    points
        .windows(3)
        .filter(|w| w[1][0] < w[0][0] && w[1][0] <= w[2][0])
        .map(|w| w[1][0])
        .fold(f64::NAN, f64::min)
}

/// Follow the needle drop of `scene` (its volume ignored) from small
/// drops through its largest volume and on until the profile would touch
/// itself or the needle, the angle at the rim leaves Gibbs' range, or
/// `folds` folds of V are passed (2: to the far branch's smallest drop).
pub fn needle_branch(
    scene: &Scene,
    st: &ShootSettings,
    folds: usize,
) -> Result<NeedleBranch, ShootError> {
    st.validate()?;
    needle_only(scene)?;
    let w2 = scene.gravity();
    let mut sys = PinnedPlane::of(scene, tolerance(st), Stage::Volume { omega2: w2 });
    let mut work = Work::new(scene.budget());
    let (vs, x) = start(&sys, &mut work, st, w2)?;
    sys.watch_touch = true;
    let mut b = Turns {
        inner: corrector(sys, &mut work, st),
        omega2: w2,
        seen: Vec::new(),
        last: None,
        rising: true,
        turns: 0,
        limit: folds.max(1),
    };
    let opts = Options {
        through_folds: true,
        window: Some((MIN_VOLUME.ln(), MAX_VOLUME.ln())),
        ..options(st, 0.05)
    };
    let path = follow_arclength(&mut b, x, vs.ln(), &[MAX_VOLUME.ln()], &opts, true);
    if let Some(e) = b.inner.work.error() {
        return Err(e);
    }
    let (lo, hi) = angle_range_deg(scene);
    let fold_volumes: Vec<f64> = path.folds.iter().map(|f| f.lambda.exp()).collect();
    let first_fold = path.folds.first().map(|f| f.lambda);
    let mut points = Vec::new();
    let mut prev: Option<f64> = None;
    let mut passed = false;
    for p in &path.points {
        let v = p.lambda.exp();
        // the first fold lies between the last rising and the first falling point
        if let (Some(l), Some(pl)) = (first_fold, prev) {
            passed |= p.lambda < pl && pl <= l;
        }
        prev = Some(p.lambda);
        let at = sys.at(Stage::Gravity { volume: v });
        let (Some(r), Ok((_, line))) = (
            pinned_report(scene, &at, w2, &p.state, 0),
            at.shot(w2, &p.state),
        ) else {
            continue;
        };
        if r.theta_d_deg < lo || r.theta_d_deg > hi {
            return Ok(NeedleBranch {
                points,
                folds: fold_volumes,
                end: BranchEnd::LeavesRim {
                    angle_deg: r.theta_d_deg,
                    volume: v,
                },
            });
        }
        points.push(BranchPoint {
            volume: v,
            apex_curvature: r.apex_curvature,
            apex_height: r.apex_height,
            rim_angle_deg: r.theta_d_deg,
            neck_radius: neck_radius(&line),
            stable: !passed,
        });
    }
    let volume = points.last().map_or(vs, |p| p.volume);
    let end = match &path.end {
        End::Stalled { failure, .. } => match failure.and_then(|f| f.cause.shot()) {
            Some(crate::Shot::Touches(touch)) => BranchEnd::Touches { touch, volume },
            Some(crate::Shot::Drop(crate::RkError::Aborted {
                reason: crate::Crossing::Axis,
                ..
            })) => BranchEnd::Touches {
                touch: Touch::Itself,
                volume,
            },
            _ => BranchEnd::Stalled { volume },
        },
        End::Expired if b.turns >= b.limit => BranchEnd::Folds {
            folds: fold_volumes.len(),
            volume: fold_volumes.last().copied().unwrap_or(volume),
        },
        End::Reached => BranchEnd::Window { volume },
        _ => BranchEnd::Stalled { volume },
    };
    Ok(NeedleBranch {
        points,
        folds: fold_volumes,
        end,
    })
}
