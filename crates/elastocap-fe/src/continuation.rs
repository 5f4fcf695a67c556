//! The FE as a branch for the path follower (`elastocap-path`), and the
//! continuation from an easier scene that the solver falls back on when
//! the direct solve fails: a smaller drop on a membrane of mechanical
//! pre-tension at least 0.5, then the pre-tension, then the volume walked
//! to the requested scene with warm starts on one mesh. A path that stops
//! says why: a fold located by pseudo-arclength (V_max), the contact circle
//! at the clamp, or Neumann's triangle open.

use std::sync::Arc;

use elastocap_model::{NoEquilibrium, Parameter, Scene};
use elastocap_path::{Branch, End, Options, Plane};

pub(crate) use crate::budget::Clock;
use crate::coords::BranchCoords;
use crate::initial_guess::{self, GuessError};
use crate::linear::Inertia;
use crate::mesh::{Layout, Mesh, MeshFamily};
use crate::newton::{
    bordered_inertia, kkt_point, newton, run, solution, Cache, Limits, Outcome as Run,
};
use crate::plane_corrector;
use crate::problem::Problem;
use crate::settings::Settings;
use crate::solution::{Continuation, Estimate, Info, Outcome, Solution, SolveError, State, Status};

/// Newton iterations one continuation step may take: more means the step
/// is too long.
pub(crate) const STEP_ITERATIONS: usize = 30;
/// Volumes tried for the easy start (halving each time), and the Newton
/// iterations each attempt may take.
const EASY_ATTEMPTS: usize = 30;
/// The volume at which Neumann's triangle is probed in the zero-gravity
/// closed form (the shooting solver's start volume).
const NEUMANN_PROBE_VOLUME: f64 = 2e-3;
const EASY_ITERATIONS: usize = 60;

/// A state on a branch.
#[derive(Debug, Clone)]
pub(crate) struct FeState {
    pub mesh: Mesh,
    pub u: Vec<f64>,
    pub p: f64,
    pub lambda: f64,
    pub stable: bool,
    pub inertia: Inertia,
    pub energy: f64,
    pub kkt_residual: f64,
    pub iterations: usize,
}

impl FeState {
    /// The branch state of a Newton run's end at `lambda`.
    fn from_run(out: Run, lambda: f64) -> FeState {
        FeState {
            mesh: out.mesh,
            u: out.u,
            p: out.p,
            lambda,
            stable: out.stable,
            inertia: out.kkt_inertia,
            energy: out.energy,
            kkt_residual: out.kkt_residual,
            iterations: out.iterations,
        }
    }
}

/// The FE at fixed layout as a one-parameter family: `scene_at(lambda)`.
pub(crate) struct FeBranch<'a> {
    pub settings: &'a Settings,
    pub cache: &'a mut Cache,
    pub clock: &'a Clock,
    pub scene_at: &'a dyn Fn(f64) -> Option<Scene>,
    pub coords: BranchCoords,
    /// the natural corrector accepts only minima (continuation); a sweep
    /// through folds accepts any converged state
    pub require_stable: bool,
    pub last_iterations: usize,
}

impl FeBranch<'_> {
    fn state(
        &mut self,
        problem: &Problem,
        mesh: Mesh,
        u: Vec<f64>,
        p: f64,
        lambda: f64,
    ) -> FeState {
        let pt = kkt_point(problem, &self.cache.pattern, &mesh, &u, p, None);
        let inertia =
            bordered_inertia(&mut self.cache.ldlt, &self.cache.pattern, &pt.w, &pt.v.grad)
                .map(|x| x.2)
                .unwrap_or(Inertia {
                    positive: 0,
                    negative: 0,
                    zero: self.cache.pattern.n + 1,
                });
        FeState {
            mesh,
            u,
            p,
            lambda,
            stable: inertia.negative == 1 && inertia.zero == 0,
            inertia,
            energy: pt.e.value,
            kkt_residual: pt.residual,
            iterations: self.last_iterations,
        }
    }
}

impl Branch for FeBranch<'_> {
    type State = FeState;
    type Failure = Status;

    fn solve_at(&mut self, lambda: f64, guess: &FeState) -> Result<FeState, Status> {
        let Some(scene) = (self.scene_at)(lambda) else {
            return Err(Status::ContinuationStalled);
        };
        let problem = Problem::new(&scene);
        let limits = Limits {
            iterations: STEP_ITERATIONS.min(self.clock.left()),
            deadline: self.clock.deadline,
        };
        let out = newton(
            self.settings,
            &problem,
            self.cache,
            limits,
            None,
            guess.mesh.clone(),
            guess.u.clone(),
            guess.p,
        );
        self.clock.spend(out.iterations);
        self.last_iterations = out.iterations;
        if self.settings.verbose() {
            log::info!(
                "continuation lambda = {lambda:.6}: {} after {} its, residual {:.2e}, stable {}",
                out.status,
                out.iterations,
                out.kkt_residual,
                out.stable
            );
        }
        if out.status == Status::Converged && (out.stable || !self.require_stable) {
            Ok(FeState::from_run(out, lambda))
        } else if out.status == Status::Converged {
            Err(Status::Rejected)
        } else {
            Err(out.status)
        }
    }

    fn coords(&self, s: &FeState) -> Vec<f64> {
        self.coords.of(&s.mesh, &s.u, s.p)
    }

    fn predict(&self, base: &FeState, dy: &[f64]) -> FeState {
        let (u, p) = self.coords.shift(&base.mesh, &base.u, base.p, dy);
        FeState {
            u,
            p,
            ..base.clone()
        }
    }

    fn solve_on(
        &mut self,
        plane: &Plane,
        guess: &FeState,
        lambda_guess: f64,
    ) -> Option<Result<(FeState, f64), Status>> {
        let r = plane_corrector::correct(
            self.cache,
            self.scene_at,
            &self.coords,
            &guess.mesh,
            plane,
            guess.u.clone(),
            guess.p,
            lambda_guess,
            self.settings.tolerance(),
            STEP_ITERATIONS.min(self.clock.left()),
        );
        Some(match r {
            Ok(on) => {
                self.clock.spend(on.iterations);
                self.last_iterations = on.iterations;
                let s = self.state(&on.problem, guess.mesh.clone(), on.u, on.p, on.lambda);
                Ok((s, on.lambda))
            }
            Err(f) => {
                if self.settings.verbose() {
                    log::info!("arclength corrector at lambda ~ {lambda_guess:.6}: {f:?}");
                }
                Err(Status::ContinuationStalled)
            }
        })
    }

    fn stable(&mut self, s: &FeState) -> Option<bool> {
        Some(s.stable)
    }

    fn last_iterations(&self) -> usize {
        self.last_iterations
    }

    fn expired(&self) -> bool {
        self.clock.spent()
    }
}

/// The outcome of walking to the requested scene.
pub(crate) struct Walk {
    /// the last state reached (at the requested scene when reached)
    pub state: FeState,
    /// the scene of that state
    pub scene: Scene,
    pub reason: Option<NoEquilibrium>,
    pub status: Status,
    pub steps: usize,
}

/// Largest natural step of the volume walk in ln V (a factor 2), and its
/// first one (a factor 1.4).
const VOLUME_STEP: f64 = std::f64::consts::LN_2;
const VOLUME_FIRST_STEP: f64 = 0.35;

/// Options of a continuation stage in `param` over a range of `range` (in
/// ln). The volume's natural walk takes steps of at most a factor 2 and
/// stops at its first failed one (min_step above half of max_step): near a
/// fold the halved natural steps land on spurious stationary points past
/// it (the discrete energy is flat there), so pseudo-arclength takes over
/// from the last state reached without a failure (docs/theory.md §7).
fn stage_options(param: Parameter, range: f64) -> Options {
    if param == Parameter::Volume {
        let range = range.abs().max(f64::MIN_POSITIVE);
        let max_step = (VOLUME_STEP / range).min(0.5);
        return Options {
            first_step: (VOLUME_FIRST_STEP / range).min(0.25),
            min_step: 0.51 * max_step,
            max_step,
            grow: 1.5,
            ..Options::default()
        };
    }
    Options {
        first_step: 0.25,
        min_step: 2e-3,
        max_step: 0.5,
        grow: 1.5,
        ..Options::default()
    }
}

/// Whether the membrane wraps the liquid at a state: the wet membrane past
/// 90 deg and a liquid wedge near 180 (the shooting solver's rule).
fn wrapped(problem: &Problem, mesh: &Mesh, u: &[f64], p: f64) -> bool {
    let tp = crate::triple_point::analyze_state(problem, mesh, u, p);
    let j = problem.j;
    tp.membrane.is_some_and(|m| {
        j * m.theta_wm > std::f64::consts::FRAC_PI_2
            && tp.theta_d + j * m.theta_wm > 150f64.to_radians()
    })
}

/// Contact radius of a state.
fn contact_radius(mesh: &Mesh, u: &[f64]) -> f64 {
    u[mesh.layout.r_t()]
}

/// The largest parameter value of a branch approaching a turning point,
/// from the accepted (p, value) states: when |d value / dp| has fallen to
/// less than half of its earlier size, the maximum of the parabola
/// value(p) through the last three states; `None` otherwise.
fn fold_estimate(trail: &[(f64, f64)]) -> Option<f64> {
    let n = trail.len();
    if n < 4 {
        return None;
    }
    let slope = |i: usize| (trail[i + 1].1 - trail[i].1) / (trail[i + 1].0 - trail[i].0);
    let (early, late) = (slope(n - 4).abs(), slope(n - 2).abs());
    if late.is_nan() || late >= 0.5 * early {
        return None;
    }
    let [(x0, y0), (x1, y1), (x2, y2)] = [trail[n - 3], trail[n - 2], trail[n - 1]];
    let d01 = (y1 - y0) / (x1 - x0);
    let d12 = (y2 - y1) / (x2 - x1);
    let c2 = (d12 - d01) / (x2 - x0);
    let c1 = d01 - c2 * (x0 + x1);
    let c0 = y0 - c1 * x0 - c2 * x0 * x0;
    let top = if c2 * (y2 - y0).signum() < 0.0 {
        let p = -c1 / (2.0 * c2);
        c0 + c1 * p + c2 * p * p
    } else {
        return None;
    };
    (top.is_finite() && (top - y2) * (y2 - y0).signum() >= 0.0).then_some(top)
}

/// Walks of one stage give up after this many remeshed restarts.
const MAX_SEGMENTS: usize = 12;

/// The state `s` (a minimum at `scene`) on a mesh family built for its own
/// contact radius when its mesh was built for one more than a factor 2
/// away ([`initial_guess::family_drifted`]), re-solved there; `None` when
/// it needs no remeshing or the re-solve is not a minimum.
fn remeshed(
    settings: &Settings,
    cache: &mut Cache,
    clock: &Clock,
    scene: &Scene,
    s: &FeState,
) -> Option<FeState> {
    // a rigid plane has no reference radius to grade for (its plane
    // elements carry no physics; the drop is not graded): never remeshed
    let a = contact_radius(&s.mesh, &s.u);
    if s.mesh.layout.rigid || !initial_guess::family_drifted(&s.mesh.family, a) || clock.spent() {
        return None;
    }
    let family = MeshFamily::new(s.mesh.layout, a);
    let (mesh, u) = crate::mesh::remesh(&s.mesh, &s.u, family);
    let problem = Problem::new(scene);
    let out = run(settings, &problem, cache, clock, None, mesh, u, s.p);
    if settings.verbose() {
        log::info!(
            "remesh for a = {a:.4e} (family built for {:.4e}): {} after {} its, stable {}",
            s.mesh.family.a_ref,
            out.status,
            out.iterations,
            out.stable
        );
    }
    (out.status == Status::Converged && out.stable).then_some(FeState {
        mesh: out.mesh,
        u: out.u,
        p: out.p,
        lambda: s.lambda,
        stable: true,
        inertia: out.kkt_inertia,
        energy: out.energy,
        kkt_residual: out.kkt_residual,
        iterations: out.iterations,
    })
}

/// Walk parameter `param` (in ln) from `start` (solved at `from`) to `to`
/// with the other scene data of `base`; where the natural path stalls,
/// pseudo-arclength confirms and locates the fold, or the contact radius
/// says the drop reached the clamp. A state whose contact radius has left
/// the range its mesh was built for is remeshed for it and the walk goes
/// on from there (segments of one walk; the layout, and so the symbolic
/// factorization, is kept).
#[allow(clippy::too_many_arguments)]
fn walk(
    settings: &Settings,
    cache: &mut Cache,
    clock: &Clock,
    base: &Scene,
    param: Parameter,
    start: FeState,
    from: f64,
    to: f64,
) -> Walk {
    let stage = Stage {
        settings,
        clock,
        base,
        param,
        gsv: base.gamma_sv(),
        l1: to.ln(),
    };
    let scene_at = |l: f64| stage.scene_at(l);
    let mut cur = FeState {
        lambda: from.ln(),
        ..start
    };
    // (p, parameter) of the accepted states, for the fold's fallback estimate
    let mut trail: Vec<(f64, f64)> = vec![(cur.p, stage.value(cur.lambda))];
    let mut steps = 0;
    for segment in 0..MAX_SEGMENTS {
        let mut branch = FeBranch {
            settings,
            cache: &mut *cache,
            clock,
            scene_at: &scene_at,
            coords: BranchCoords::at(&cur.mesh, &cur.u, cur.p),
            require_stable: true,
            last_iterations: 0,
        };
        let path = elastocap_path::follow_natural(
            &mut branch,
            cur.clone(),
            cur.lambda,
            &[stage.l1],
            &stage_options(param, stage.l1 - cur.lambda),
            true,
        );
        steps += path.points.len();
        trail.extend(
            path.points
                .iter()
                .map(|q| (q.state.p, stage.value(q.state.lambda))),
        );
        let last = path.points.last().map_or(cur.clone(), |p| p.state.clone());
        match path.end {
            End::Reached => return stage.arrived(branch.cache, last, steps),
            End::Expired => return stage.expired(last, steps),
            _ => {}
        }
        // the natural path stalled: on a mesh built for another contact
        // radius, remeshed and resumed; else the clamp, or a fold located
        // by pseudo-arclength
        let progressed = last.lambda != cur.lambda || segment == 0;
        if progressed {
            let at = stage.scene_of(last.lambda);
            if let Some(s) = remeshed(settings, branch.cache, clock, &at, &last) {
                cur = s;
                continue;
            }
        }
        match stage.past_stall(&mut branch, last, &mut trail, &mut steps) {
            Ok(end) => return end,
            Err(resumed) => cur = resumed,
        }
    }
    stage.stalled(cur, steps, Status::ContinuationStalled)
}

/// The fixed data of one walk: the scene it varies in `param` (walked in
/// ln of the mechanical value), and the requested end `l1`.
struct Stage<'a> {
    settings: &'a Settings,
    clock: &'a Clock,
    base: &'a Scene,
    param: Parameter,
    /// gamma_sv of the base scene (the pre-tension's surface part)
    gsv: f64,
    l1: f64,
}

impl Stage<'_> {
    /// The parameter's value at `l`.
    fn value(&self, l: f64) -> f64 {
        match self.param {
            Parameter::Pretension => l.exp() + 2.0 * self.gsv,
            _ => l.exp(),
        }
    }
    /// The scene at `l` (`None` where it is invalid).
    fn scene_at(&self, l: f64) -> Option<Scene> {
        self.base.with(self.param, self.value(l)).ok()
    }
    /// The scene at `l`, the base scene where that is invalid.
    fn scene_of(&self, l: f64) -> Scene {
        self.scene_at(l).unwrap_or_else(|| self.base.clone())
    }
    /// The budget ran out at `last`.
    fn expired(&self, last: FeState, steps: usize) -> Walk {
        let status = if self.clock.left() == 0 {
            Status::MaxIterations
        } else {
            Status::TimeLimit
        };
        self.stalled(last, steps, status)
    }
    /// The walk ended at `last` without reaching the requested value and
    /// without a physical reason (`status`).
    fn stalled(&self, last: FeState, steps: usize, status: Status) -> Walk {
        Walk {
            scene: self.scene_of(last.lambda),
            state: last,
            reason: None,
            status,
            steps,
        }
    }
    /// The requested value reached: the state on the mesh built for it.
    fn arrived(&self, cache: &mut Cache, state: FeState, steps: usize) -> Walk {
        let at = self.scene_of(self.l1);
        Walk {
            state: remeshed(self.settings, cache, self.clock, &at, &state).unwrap_or(state),
            scene: at,
            reason: None,
            status: Status::Converged,
            steps,
        }
    }
    /// The walk stopped at `last`, its contact circle at `contact_radius`
    /// near the clamp.
    fn clamp(&self, last: FeState, contact_radius: f64, steps: usize) -> Walk {
        Walk {
            scene: self.scene_of(last.lambda),
            reason: Some(NoEquilibrium::ReachesClamp {
                parameter: self.param,
                reached: self.value(last.lambda),
                requested: self.value(self.l1),
                contact_radius,
            }),
            state: last,
            status: Status::NoEquilibrium,
            steps,
        }
    }
    /// The walk stopped at `last` before a fold at `limit`; `shape` (at
    /// `lambda`) names its mechanism.
    fn fold(
        &self,
        last: FeState,
        limit: f64,
        (shape, lambda): (&FeState, f64),
        steps: usize,
    ) -> Walk {
        let problem = Problem::new(&self.scene_of(lambda));
        let mechanism = NoEquilibrium::fold_mechanism(
            self.base.kind(),
            wrapped(&problem, &shape.mesh, &shape.u, shape.p),
        );
        Walk {
            scene: self.scene_of(last.lambda),
            state: last,
            reason: Some(NoEquilibrium::Fold {
                parameter: self.param,
                limit,
                requested: self.value(self.l1),
                mechanism,
                limit_error: None,
            }),
            status: Status::NoEquilibrium,
            steps,
        }
    }

    /// After the natural path stalled at `last` (not remeshed): the walk
    /// towards the clamp, the clamp, or pseudo-arclength — a fold it
    /// locates, the requested value it reaches, or a minimum further on
    /// to resume the natural walk from (`Err`); else the natural path's
    /// own evidence of a fold, or a stall.
    // (the state is moved once per stall, never copied)
    #[allow(clippy::result_large_err)]
    fn past_stall(
        &self,
        branch: &mut FeBranch,
        last: FeState,
        trail: &mut Vec<(f64, f64)>,
        steps: &mut usize,
    ) -> Result<Walk, FeState> {
        let mut last = last;
        if contact_radius(&last.mesh, &last.u) >= 0.95 {
            match self.toward_clamp(branch, last, steps) {
                Ok(end) => return Ok(end),
                Err(nearest) => last = nearest,
            }
        }
        let a = contact_radius(&last.mesh, &last.u);
        if a >= 0.95 {
            return Ok(self.clamp(last, a, *steps));
        }
        let arc = self.arclength(branch, &last);
        if let Some(f) = arc.folds.first() {
            let limit = self.value(f.lambda);
            return Ok(self.fold(last, limit, (&f.state, f.lambda), *steps));
        }
        let end = arc.points.last();
        if arc.reached() {
            if let Some(q) = end.filter(|q| q.stable == Some(true)) {
                let steps = *steps + arc.points.len();
                return Ok(self.arrived(branch.cache, q.state.clone(), steps));
            }
        }
        if matches!(arc.end, End::Expired) {
            return Ok(self.expired(last, *steps));
        }
        let a_end = end.map_or(a, |q| contact_radius(&q.state.mesh, &q.state.u));
        if a_end >= 0.9 {
            return Ok(self.clamp(last, a_end, *steps));
        }
        // the arclength went some way on a minimum without turning: go on
        // from its last minimum (remeshed where it drifted)
        let ahead = end.filter(|q| {
            q.stable == Some(true) && (q.lambda - last.lambda) * (self.l1 - last.lambda) > 0.0
        });
        if let Some(q) = ahead {
            *steps += arc.points.len();
            trail.push((q.state.p, self.value(q.lambda)));
            let s = FeState {
                lambda: q.lambda,
                ..q.state.clone()
            };
            let at = self.scene_of(q.lambda);
            return Err(remeshed(self.settings, branch.cache, self.clock, &at, &s).unwrap_or(s));
        }
        // the arclength corrector could not go on: the natural path's own
        // evidence of a turning point, d(parameter)/dp -> 0 (not when the
        // budget stopped it)
        if let Some(limit) = fold_estimate(trail).filter(|_| !self.clock.spent()) {
            let lambda = last.lambda;
            let shape = last.clone();
            return Ok(self.fold(last, limit, (&shape, lambda), *steps));
        }
        let status = if self.clock.spent() {
            Status::TimeLimit
        } else {
            Status::ContinuationStalled
        };
        Ok(self.stalled(last, *steps, status))
    }

    /// Toward the clamp from `last` the natural steps may halve (no fold
    /// here whose spurious states past it they could land on): the walk
    /// gets as close to the clamp as its steps allow. Its end when it
    /// reached the requested value or the budget; else the state nearest
    /// the clamp (`Err`).
    // (the state is moved once per stall, never copied)
    #[allow(clippy::result_large_err)]
    fn toward_clamp(
        &self,
        branch: &mut FeBranch,
        last: FeState,
        steps: &mut usize,
    ) -> Result<Walk, FeState> {
        let mut opts = stage_options(self.param, self.l1 - last.lambda);
        opts.min_step = 2e-3 * opts.max_step;
        let near = elastocap_path::follow_natural(
            branch,
            last.clone(),
            last.lambda,
            &[self.l1],
            &opts,
            true,
        );
        *steps += near.points.len();
        let last = near.points.last().map_or(last, |q| q.state.clone());
        match near.end {
            End::Reached => Ok(self.arrived(branch.cache, last, *steps)),
            End::Expired => Ok(self.expired(last, *steps)),
            _ => Err(last),
        }
    }

    /// Pseudo-arclength from `last` (any converged state accepted) towards
    /// the requested value.
    fn arclength(
        &self,
        branch: &mut FeBranch,
        last: &FeState,
    ) -> elastocap_path::Path<FeState, Status> {
        let opts = Options {
            first_step: 0.02,
            min_step: 1e-7,
            max_step: 0.1,
            grow: 1.5,
            cheap_iterations: 6,
            max_steps: 150,
            ..Options::default()
        };
        branch.require_stable = false;
        let arc = elastocap_path::follow_arclength(
            branch,
            last.clone(),
            last.lambda,
            &[self.l1],
            &opts,
            true,
        );
        if self.settings.verbose() {
            let param = self.param;
            log::info!(
                "arclength from {param} = {}: {:?} after {} steps, {} points, {} folds",
                self.value(last.lambda),
                arc.end,
                arc.steps,
                arc.points.len(),
                arc.folds.len()
            );
            if let Some(q) = arc.points.last() {
                log::info!(
                    "  its last point: {param} = {}, stable {:?}",
                    self.value(q.lambda),
                    q.stable
                );
            }
        }
        arc
    }
}

/// Continuation from an easier scene to `problem`'s on one layout: an
/// easy start (the volume halved until the direct solve converges to a
/// minimum, a mechanical pre-tension of at least 0.5), then the
/// pre-tension, then the volume. The cache is created for the layout when
/// `slot` holds none for it.
#[allow(clippy::too_many_arguments)]
pub(crate) fn from_easier(
    settings: &Settings,
    problem: Arc<Problem>,
    slot: &mut Option<Cache>,
    analyses: &mut usize,
    layout: Layout,
    family: MeshFamily,
    clock: &Clock,
) -> Result<Solution, SolveError> {
    let scene = problem.scene().clone();
    // Neumann's triangle open for every drop the membrane can carry at this
    // pre-tension (the zero-gravity family at a small volume, as the
    // shooting solver starts; for a law with T_s != T_phi the I2 form is
    // the small-drop limit, T^m ~ T0^m): no path can reach the scene
    if let Some(m) = problem.membrane.as_ref() {
        let small = scene.with_volume(scene.volume().min(NEUMANN_PROBE_VOLUME))?;
        if let Err(elastocap_model::zero_gravity::ZeroGravityError::TriangleOpen) =
            elastocap_model::zero_gravity::solve(&small)
        {
            let open = Outcome::no_equilibrium(NoEquilibrium::NeumannOpen {
                t_wm: m.t0m + problem.gamma_wet,
                t_dm: m.t0m + problem.gamma_dry,
            });
            return Ok(unreached(problem.clone(), layout, family, open));
        }
    }
    // the easy scene: a mechanical pre-tension of at least 0.5 where the
    // material reaches it (a neo-Hookean membrane stays below alpha0), the
    // scene's own support otherwise
    let easy_base = match problem.membrane.as_ref() {
        Some(m) => scene
            .with_pretension(m.t0m.max(0.5) + 2.0 * scene.gamma_sv())
            .unwrap_or_else(|_| scene.clone()),
        None => scene.clone(),
    };
    let easy_pretension = easy_base.pretension();
    let easy = easy_start(
        settings,
        &easy_base,
        scene.volume(),
        (slot, analyses),
        layout,
        family,
        clock,
    )?;
    let (state, v_easy) = match easy {
        EasyStart::Found(state, v) => (state, v),
        EasyStart::Failed(last_failed) => {
            // no easy start: report the last failure as it was
            let status = if clock.spent() {
                if clock.left() == 0 {
                    Status::MaxIterations
                } else {
                    Status::TimeLimit
                }
            } else {
                Status::ContinuationStalled
            };
            let status = Outcome::plain(status);
            return Ok(match last_failed {
                Some(out) => {
                    let mut s = solution(problem, out, None);
                    s.outcome = status;
                    s
                }
                None => unreached(problem, layout, family, status),
            });
        }
    };
    let cache = slot.as_mut().expect("cache");
    let easy_scene = easy_base.with_volume(v_easy)?;
    let record = Continuation {
        from_volume: v_easy,
        from_pretension: easy_pretension,
        reached_volume: v_easy,
        reached_pretension: easy_pretension,
        target_volume: scene.volume(),
        target_pretension: scene.pretension(),
        steps: 0,
    };
    Ok(walk_to(
        settings, problem, cache, clock, state, easy_scene, record,
    ))
}

/// How the search for an easy start ended.
enum EasyStart {
    /// a minimum, and the volume it was found at
    Found(FeState, f64),
    /// none: the last failure with finite values, if any
    Failed(Option<Run>),
}

/// The easy start of a continuation: `easy_base` at `volume`, halved until
/// a cheap direct solve from the cap on `layout` converges to a minimum
/// (the cache in `slot` created for the layout, counted in `analyses`,
/// when it holds none for it).
fn easy_start(
    settings: &Settings,
    easy_base: &Scene,
    volume: f64,
    (slot, analyses): (&mut Option<Cache>, &mut usize),
    layout: Layout,
    family: MeshFamily,
    clock: &Clock,
) -> Result<EasyStart, SolveError> {
    let mut v = volume;
    let mut attempts = 0;
    let mut last_failed = None;
    while attempts < EASY_ATTEMPTS && v >= elastocap_model::scene::MIN_VOLUME && !clock.spent() {
        let easy = easy_base.with_volume(v)?;
        let ep = Problem::new(&easy);
        match initial_guess::spherical_cap(&ep, layout, family, None) {
            Err(GuessError::TooLarge { .. }) => {}
            Ok((mesh, u, p)) => {
                attempts += 1;
                if slot.as_ref().is_none_or(|c| c.layout != layout) {
                    *slot = Some(Cache::new(&mesh)?);
                    *analyses += 1;
                }
                let cache = slot.as_mut().expect("cache");
                // a cheap attempt: a cap that converges does so in a few iterations
                let quick = settings.clone().with_max_newton_iterations(EASY_ITERATIONS);
                let out = run(&quick, &ep, cache, clock, None, mesh, u, p);
                if out.status == Status::Converged && out.stable {
                    return Ok(EasyStart::Found(FeState::from_run(out, 0.0), v));
                }
                // a failure is reported as it was only with finite values
                // (never an energy NaN in a report)
                let finite = out
                    .u
                    .iter()
                    .chain([&out.p, &out.energy])
                    .all(|x| x.is_finite());
                if finite {
                    last_failed = Some(out);
                }
            }
        }
        v *= 0.5;
    }
    Ok(EasyStart::Failed(last_failed))
}

/// Resume a walk that stopped on a coarser mesh, from `start` (a minimum
/// of the reached scene, on this cache's layout): the rest of the way to
/// `problem`'s scene, concluded like [`from_easier`].
pub(crate) fn resume(
    settings: &Settings,
    problem: Arc<Problem>,
    cache: &mut Cache,
    clock: &Clock,
    start: &Solution,
    record: Continuation,
) -> Solution {
    let state = FeState {
        mesh: start.state.mesh.clone(),
        u: start.state.u.clone(),
        p: start.state.p,
        lambda: 0.0,
        stable: start.info.stable,
        inertia: start.info.kkt_inertia,
        energy: start.info.energy,
        kkt_residual: start.info.kkt_residual,
        iterations: 0,
    };
    walk_to(
        settings,
        problem,
        cache,
        clock,
        state,
        start.scene().clone(),
        record,
    )
}

/// How far past a fold (in ln of the parameter) the walk of
/// [`coarser_fold`] aims at least.
const COARSER_FOLD_REACH: f64 = 0.2;

/// The fold of a walk that stopped at one (`sol`: the last state reached,
/// its reason the fold) located again on the next coarser level of its
/// mesh family: `sol` restricted there, re-solved at its own scene and
/// walked on towards the requested value. The limit there, or `None`
/// (the restricted state lies past the coarser fold, or no fold was met).
pub(crate) fn coarser_fold(settings: &Settings, clock: &Clock, sol: &Solution) -> Option<f64> {
    let Some(NoEquilibrium::Fold {
        parameter,
        requested,
        limit,
        ..
    }) = sol.outcome().reason().cloned()
    else {
        return None;
    };
    let layout = sol.state.mesh.layout.halved();
    if layout == sol.state.mesh.layout || !layout.is_level() {
        return None;
    }
    fold_on(settings, clock, sol, layout, parameter, limit, requested)
}

/// The fold a converged state `sol` lies before in `parameter`, on its own
/// layout and on the next coarser one: `(L_h, L_2h)`, walked from `sol`
/// towards larger values; `None` where either walk meets none.
pub(crate) fn fold_ahead(
    settings: &Settings,
    clock: &Clock,
    sol: &Solution,
    parameter: Parameter,
) -> Option<(f64, f64)> {
    let at = sol.scene().parameter(parameter)?;
    let fine = fold_on(
        settings,
        clock,
        sol,
        sol.state.mesh.layout,
        parameter,
        at,
        2.0 * at,
    )?;
    let layout = sol.state.mesh.layout.halved();
    if layout == sol.state.mesh.layout || !layout.is_level() {
        return None;
    }
    let coarse = fold_on(settings, clock, sol, layout, parameter, fine, 2.0 * at)?;
    Some((fine, coarse))
}

/// The fold met walking from `sol` (restricted to `layout`, re-solved at
/// its own scene) in `parameter` towards `requested`, and at least 20 %
/// (in ln) past `limit`; `None` when the walk meets none.
fn fold_on(
    settings: &Settings,
    clock: &Clock,
    sol: &Solution,
    layout: Layout,
    parameter: Parameter,
    limit: f64,
    requested: f64,
) -> Option<f64> {
    if clock.spent() {
        return None;
    }
    let (mesh, u) = crate::mesh::prolongate(&sol.state.mesh, &sol.state.u, layout);
    let mut cache = Cache::new(&mesh).ok()?;
    let at = sol.scene().clone();
    let out = run(
        settings,
        &Problem::new(&at),
        &mut cache,
        clock,
        None,
        mesh,
        u,
        sol.state.p,
    );
    if !(out.status == Status::Converged && out.stable) {
        return None;
    }
    let state = FeState {
        mesh: out.mesh,
        u: out.u,
        p: out.p,
        lambda: 0.0,
        stable: true,
        inertia: out.kkt_inertia,
        energy: out.energy,
        kkt_residual: out.kkt_residual,
        iterations: out.iterations,
    };
    let gsv = at.gamma_sv();
    let shift = |x: f64| match parameter {
        Parameter::Pretension => x - 2.0 * gsv,
        _ => x,
    };
    let from = shift(at.parameter(parameter)?);
    let (limit, requested) = (shift(limit), shift(requested));
    let beyond = (requested / limit).ln();
    let to = if beyond.abs() >= COARSER_FOLD_REACH {
        requested
    } else {
        limit * (COARSER_FOLD_REACH * beyond.signum()).exp()
    };
    let w = walk(settings, &mut cache, clock, &at, parameter, state, from, to);
    match w.reason {
        Some(NoEquilibrium::Fold { limit, .. }) => Some(limit),
        _ => None,
    }
}

/// Walk from `state` at scene `at` to `problem`'s scene: the pre-tension
/// first (at `at`'s volume), then the volume; the reached state becomes a
/// solution with the reason the walk stopped.
fn walk_to(
    settings: &Settings,
    problem: Arc<Problem>,
    cache: &mut Cache,
    clock: &Clock,
    state: FeState,
    at: Scene,
    mut record: Continuation,
) -> Solution {
    let scene = problem.scene().clone();
    let gsv = scene.gamma_sv();
    let mut steps = 0;
    let (mut state, mut at, mut status, mut reason) = (state, at, Status::Converged, None);
    // stage 1: the pre-tension, at the reached volume (a membrane only)
    if !scene.is_rigid() && at.pretension() != scene.pretension() {
        let base = at.clone();
        let (from, to) = (at.pretension() - 2.0 * gsv, scene.pretension() - 2.0 * gsv);
        let w = walk(
            settings,
            cache,
            clock,
            &base,
            Parameter::Pretension,
            state,
            from,
            to,
        );
        steps += w.steps;
        (state, at, status, reason) = (w.state, w.scene, w.status, w.reason);
    }
    // stage 2: the volume
    if status == Status::Converged && at.volume() != scene.volume() {
        let base = at.clone();
        let w = walk(
            settings,
            cache,
            clock,
            &base,
            Parameter::Volume,
            state,
            at.volume(),
            scene.volume(),
        );
        steps += w.steps;
        (state, at, status, reason) = (w.state, w.scene, w.status, w.reason);
    }
    let reached_problem = if status == Status::Converged {
        problem.clone()
    } else {
        Arc::new(Problem::new(&at))
    };
    // the reached state, re-evaluated on its own problem
    let out = run(
        settings,
        &reached_problem,
        cache,
        clock,
        None,
        state.mesh,
        state.u,
        state.p,
    );
    let mut sol = solution(reached_problem, out, None);
    if status != Status::Converged || !sol.converged() {
        sol.outcome = match reason {
            Some(r) => Outcome::no_equilibrium(r),
            None if status == Status::Converged => Outcome::plain(Status::ContinuationStalled),
            None => Outcome::plain(status),
        };
    }
    record.reached_volume = at.volume();
    record.reached_pretension = at.pretension();
    record.steps += steps;
    sol.info.continuation = Some(record);
    sol
}

/// A solution standing for "nothing reached": the flat membrane with the
/// smallest cap the layout can carry, never reported as an equilibrium.
fn unreached(
    problem: Arc<Problem>,
    layout: Layout,
    family: MeshFamily,
    outcome: Outcome,
) -> Solution {
    let small = problem
        .scene()
        .with_volume(elastocap_model::scene::MIN_VOLUME.max(1e-6))
        .map(|s| Problem::new(&s))
        .unwrap_or_else(|_| Problem::new(problem.scene()));
    let (mesh, u, p) =
        initial_guess::spherical_cap(&small, layout, family, None).expect("a tiny cap fits");
    let n = layout.n_unknowns();
    let pattern = crate::assembly::HessianPattern::new(&mesh);
    let energy = problem
        .energy(&mesh, &u, &pattern, crate::assembly::Order::Value)
        .value;
    Solution {
        state: State {
            problem,
            mesh,
            u,
            p,
            frozen_contact_reference: None,
        },
        outcome,
        info: Info {
            iterations: 0,
            kkt_residual: 1.0,
            kkt_inertia: Inertia {
                positive: 0,
                negative: 0,
                zero: n + 1,
            },
            stable: false,
            energy,
            reguides: 0,
            history: Vec::new(),
            elapsed: std::time::Duration::ZERO,
            continuation: None,
            correction: None,
        },
        estimate: Estimate::default(),
    }
}

/// A [`Solution`] from a converged branch state.
pub(crate) fn solution_from_state(problem: Arc<Problem>, s: FeState) -> Solution {
    solution(
        problem,
        Run {
            correction: None,
            mesh: s.mesh,
            u: s.u,
            p: s.p,
            status: Status::Converged,
            iterations: s.iterations,
            kkt_residual: s.kkt_residual,
            kkt_inertia: s.inertia,
            stable: s.stable,
            energy: s.energy,
            reguides: 0,
            history: Vec::new(),
        },
        None,
    )
}
