//! The solver: validated [`Settings`], the sparsity pattern and symbolic
//! factorization of one mesh layout (kept across solves), and the drivers
//! around the Newton run — nested iteration from a coarse mesh, the warm
//! re-solve of a changed scene, continuation from an easier scene when the
//! direct solve fails, and the checks and error estimate of every result.

use std::sync::Arc;
use std::time::Instant;

use elastocap_model::{
    NoEquilibrium, NotResolved, Quantity, Scene, Unresolved, UnresolvedQuantity,
};

use crate::acceptance;
use crate::algebraic;
use crate::budget::Clock;
use crate::continuation;
use crate::estimate;
use crate::initial_guess;
use crate::mesh::{remesh, Mesh};
use crate::newton::{run, run_warm, solution, Cache};
use crate::problem::Problem;
use crate::request::Request;
use crate::settings::{Settings, SettingsError};
use crate::sliding::HeldSolve;
use crate::solution::{Level, Outcome, Solution, SolveError, State, Status};

/// Meshes finer than this are started from the solution on a mesh of half
/// the elements (nested iteration).
pub const COARSE_ELEMENTS: usize = 120;
/// The first mesh of a solve to a tolerance (at most the scene's).
pub const TOLERANCE_START: usize = 128;
/// The most elements a plain solve (no element count given) refines to
/// by itself before it refuses an unresolved state.
pub const REFINE_MAX_ELEMENTS: usize = 6_400;

/// Above this many elements a cold solve drops its finest cache while the
/// estimate's coarser levels run (the peak memory of a large solve), at the
/// cost of one more symbolic analysis if the solver is used again on it.
pub const KEEP_CACHE_ELEMENTS: usize = 100_000;

/// The cache of a coarser level, kept for the error estimates of warm re-solves.
struct CompanionCache {
    cache: Option<Cache>,
}

/// The FE solver. Keeps the sparsity pattern and the symbolic
/// factorization of the last mesh layout (one analysis per layout), and
/// the state of the last solution when it was an equilibrium, from which
/// [`Solver::update_scene`] warm-starts.
pub struct Solver {
    settings: Settings,
    cache: Option<Cache>,
    analyses: usize,
    /// the last solution's state, when it was an equilibrium
    last: Option<State>,
    companions: Vec<CompanionCache>,
    /// the next cold solve walks from small drops whatever its direct solve
    /// gives ([`Solver::check_from_small_drops`])
    walk_from_small: bool,
}

impl Solver {
    /// A solver with validated settings.
    pub fn new(settings: Settings) -> Result<Solver, SettingsError> {
        settings.validate()?;
        Ok(Solver {
            settings,
            cache: None,
            analyses: 0,
            last: None,
            companions: Vec::new(),
            walk_from_small: false,
        })
    }

    /// The solver's settings.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Replace the settings (validated; the cached factorization is kept).
    pub fn update_settings(&mut self, settings: Settings) -> Result<(), SettingsError> {
        settings.validate()?;
        self.settings = settings;
        Ok(())
    }

    /// How many symbolic analyses (sparsity pattern, ordering, elimination
    /// tree) this solver has done on its finest mesh: one per mesh layout,
    /// reused by every numeric factorization and every warm start after it.
    pub fn symbolic_analyses(&self) -> usize {
        self.analyses
    }

    /// The state [`Solver::update_scene`] warm-starts from: the last
    /// solution's, when it was an equilibrium.
    pub fn warm_start(&self) -> Option<&State> {
        self.last.as_ref()
    }

    /// Solve `scene` cold, from the cap guess (refined to the scene's
    /// `[mesh] tolerance` when it has one).
    pub fn solve(&mut self, scene: &Scene) -> Result<Solution, SolveError> {
        self.solve_request(&Request::new(scene))
    }

    /// Re-solve for a changed scene, warm-started from the last solution
    /// when it converged on the same layout (the pattern and symbolic
    /// factorization are kept); a cold solve otherwise, or when the warm
    /// start does not converge.
    pub fn update_scene(&mut self, scene: &Scene) -> Result<Solution, SolveError> {
        let warm = self.last.take();
        let sol = match &warm {
            Some(prev) => {
                let problem = Arc::new(Problem::new(scene));
                // a plain scene keeps the element count its first solve refined to
                let n = if scene.elements_given() {
                    scene.elements()
                } else {
                    prev.elements()
                };
                let layout = initial_guess::layout(&problem, n);
                if layout == prev.mesh.layout {
                    let s = self.warm(problem, prev, None)?;
                    if s.equilibrium() {
                        Some(s)
                    } else {
                        None
                    }
                } else {
                    None
                }
            }
            None => None,
        };
        match sol {
            Some(s) => {
                self.last = Some(s.state.clone());
                Ok(s)
            }
            None => self.solve(scene),
        }
    }

    /// Solve one request. A pinned line whose force passes a hysteresis
    /// bound gives the state sliding there (`sliding.rs`).
    pub fn solve_request(&mut self, req: &Request) -> Result<Solution, SolveError> {
        let sol = self.solve_held(req)?;
        crate::sliding::slide(self, req, sol)
    }

    /// Solve one request with a pinned line held where the scene pins it.
    pub(crate) fn solve_held(&mut self, req: &Request) -> Result<Solution, SolveError> {
        req.validate()?;
        let t0 = Instant::now();
        let problem = Arc::new(Problem::new(req.scene));
        let mut sol = match req.start {
            Some(start) => self.warm(problem, start, req.frozen_contact_reference)?,
            None => {
                let mut elements = req.elements.unwrap_or(req.scene.elements());
                // a solve to a tolerance starts small and refines, with a Newton
                // tolerance whose floor lies well below the requested one
                if let Some(tol) = req.scene.mesh().tolerance {
                    elements = elements.min(TOLERANCE_START);
                    let floor = estimate::angle_floor_rad(self.settings.tolerance());
                    if floor > tol / 3.0 {
                        let newton = (self.settings.tolerance() * tol / (3.0 * floor)).max(1e-13);
                        let saved = self.settings.clone();
                        self.settings = saved.clone().with_tolerance(newton);
                        let r = self.solve_held(&Request {
                            start: None,
                            ..*req
                        });
                        self.settings = saved;
                        return r;
                    }
                }
                let mut sol = self.cold(
                    problem.clone(),
                    elements,
                    req.initial_angle_deg.map(f64::to_radians),
                    req.frozen_contact_reference,
                )?;
                if req.frozen_contact_reference.is_none() && problem.pin.is_none() {
                    sol = self.check_from_small_drops(&problem, sol, elements, req)?;
                }
                let held = req.frozen_contact_reference.or(problem.pin);
                if let (Some(a), false) = (held, sol.equilibrium()) {
                    if let Some(walked) = self.frozen_from_free(&problem, elements, a, req)? {
                        sol = walked;
                    }
                }
                // a pinned line past the largest volume it holds: the fold
                if problem.pin.is_some() && !sol.equilibrium() {
                    if let Some(fold) = self.held_fold(&problem, elements, req)? {
                        sol = fold;
                    }
                }
                // a plain solve (no element count given) refines by itself
                // until the state is resolved (a pinned scene's too; not a
                // family member's)
                let plain = req.elements.is_none()
                    && !req.scene.elements_given()
                    && req.frozen_contact_reference.is_none();
                match req.scene.mesh().tolerance {
                    Some(tol) if sol.equilibrium() => self.refine(problem, sol, tol, req)?,
                    None if plain && (sol.status() == Status::NotResolved || bare_fold(&sol)) => {
                        self.resolve(problem, sol, req, t0)?
                    }
                    _ => sol,
                }
            }
        };
        sol.info.elapsed = t0.elapsed();
        self.last = sol.equilibrium().then(|| sol.state.clone());
        Ok(sol)
    }

    /// An equilibrium the mesh does not resolve (`not resolved`: its
    /// estimate is not asymptotic), checked
    /// against the branch from small drops (the continuation of
    /// `continuation::from_easier`, walked whatever the direct solve gave):
    /// past a fold the discrete energy is flat, and a direct solve can land
    /// on a spurious stationary point of it (Young 170 deg, T0 1e4, at 1.03
    /// V_max: a stable state at 400 elements where the branch turns back at
    /// V_max). The walk's outcome is kept when it is no equilibrium, or an
    /// equilibrium other than `sol` (theta_d apart by more than three
    /// times the estimates); `sol` otherwise.
    fn check_from_small_drops(
        &mut self,
        problem: &Arc<Problem>,
        sol: Solution,
        elements: usize,
        req: &Request,
    ) -> Result<Solution, SolveError> {
        let suspect = sol.status() == Status::NotResolved
            && sol.estimate.errors.as_ref().is_some_and(|e| !e.asymptotic)
            && sol.info.continuation.is_none()
            && self.settings.continuation()
            && self.settings.inertia_correction();
        if !suspect {
            return Ok(sol);
        }
        self.walk_from_small = true;
        let walked = self.cold(
            problem.clone(),
            elements,
            req.initial_angle_deg.map(f64::to_radians),
            None,
        );
        self.walk_from_small = false;
        let walked = walked?;
        // the branch reaches the scene on this mesh: is that within the
        // fold's discretization error? The fold ahead on this and the next
        // coarser level, extrapolated (order 2): a scene more than three
        // estimates past it has no equilibrium, whatever this mesh says
        if walked.equilibrium() {
            if let Some(fold) = self.fold_ahead(&walked) {
                return Ok(fold);
            }
        }
        let keep_walk = match walked.status() {
            Status::NoEquilibrium => true,
            Status::Converged | Status::NotResolved => {
                let (a, b) = (crate::report::report(&sol), crate::report::report(&walked));
                let allowed = 3.0 * (a.error_of(Quantity::ThetaD) + b.error_of(Quantity::ThetaD));
                !((a.theta_d_deg - b.theta_d_deg).abs() <= allowed)
            }
            _ => false,
        };
        if self.settings.verbose() {
            log::info!(
                "from small drops: {} {:?} (direct: not resolved); keep the walk: {keep_walk}",
                walked.status(),
                walked.outcome().reason()
            );
        }
        Ok(if keep_walk { walked } else { sol })
    }

    /// `sol` (converged) past the Richardson-extrapolated fold in volume
    /// ahead of it by more than three times its estimate: the fold as the
    /// outcome (`sol` as its last state); `None` otherwise.
    fn fold_ahead(&self, sol: &Solution) -> Option<Solution> {
        let clock = Clock::new(sol.state.problem.scene().budget());
        let param = elastocap_model::Parameter::Volume;
        let (fine, coarse) = continuation::fold_ahead(&self.settings, &clock, sol, param)?;
        let (limit, error) = (fine + (fine - coarse) / 3.0, (fine - coarse).abs() / 3.0);
        let v = sol.state.problem.target_volume;
        if self.settings.verbose() {
            log::info!(
                "fold ahead: V_max {fine} (h), {coarse} (2h), {limit} +- {error:.1e} for V = {v}"
            );
        }
        if !(v > limit + 3.0 * error) {
            return None;
        }
        let mut out = sol.clone();
        out.estimate = Default::default();
        out.outcome = Outcome::no_equilibrium(NoEquilibrium::Fold {
            parameter: param,
            limit,
            requested: v,
            mechanism: NoEquilibrium::fold_mechanism(sol.scene().kind(), false),
            limit_error: Some(error),
        });
        Some(out)
    }

    /// A frozen-A member (or a pinned line: A, or a on a rigid plane) that
    /// failed from the spherical-cap start, reached instead from the free
    /// equilibrium by warm steps in the held coordinate (halved on
    /// failure). `None` when the free solve or the walk fails.
    fn frozen_from_free(
        &mut self,
        problem: &Arc<Problem>,
        elements: usize,
        target: f64,
        req: &Request,
    ) -> Result<Option<Solution>, SolveError> {
        if !self.settings.continuation() {
            return Ok(None);
        }
        // the free line of a pinned scene: the same energy without the pin
        let unpinned = match problem.pin {
            Some(_) => Arc::new(Problem::new(&problem.scene().with_pin(None)?)),
            None => problem.clone(),
        };
        let free = self.cold(
            unpinned,
            elements,
            req.initial_angle_deg.map(f64::to_radians),
            None,
        )?;
        if !free.equilibrium() {
            return Ok(None);
        }
        let mut cur = free;
        let mut a = cur.state.u[cur.state.mesh.layout.pinned_unknown()];
        let mut step = target - a;
        for _ in 0..60 {
            let next = if (target - a).abs() <= step.abs() {
                target
            } else {
                a + step
            };
            let s = self.warm(problem.clone(), &cur.state, Some(next))?;
            if s.equilibrium() {
                if next == target {
                    return Ok(Some(s));
                }
                a = next;
                cur = s;
                step *= 1.5;
            } else {
                step *= 0.5;
                if step.abs() < 1e-6 * target.abs().max(1e-3) {
                    break;
                }
            }
        }
        Ok(None)
    }

    /// A pinned scene whose held solve found no equilibrium, past the fold
    /// of its held branch: a held minimum at a smaller volume (0.6^k of
    /// it), the fold walked to from there (`pinned_fold.rs`), and the fold
    /// as the outcome when the scene's volume lies past it (within three
    /// of its estimates); that smaller state is the last one reached.
    /// `None` when no start or no fold is found.
    fn held_fold(
        &mut self,
        problem: &Arc<Problem>,
        elements: usize,
        req: &Request,
    ) -> Result<Option<Solution>, SolveError> {
        if !self.settings.continuation() || !self.settings.inertia_correction() {
            return Ok(None);
        }
        let scene = problem.scene().clone();
        let v = scene.volume();
        let saved = self.settings.clone();
        self.settings = saved.clone().with_error_estimate(false);
        let mut start = None;
        let mut vs = v;
        for _ in 0..16 {
            vs *= 0.6;
            if vs < elastocap_model::scene::MIN_VOLUME {
                break;
            }
            let small = match scene.with_volume(vs) {
                Ok(s) => Arc::new(Problem::new(&s)),
                Err(_) => break,
            };
            match self.cold(
                small,
                elements,
                req.initial_angle_deg.map(f64::to_radians),
                None,
            ) {
                Ok(s) if s.equilibrium() && s.info.stable => {
                    start = Some(s);
                    break;
                }
                Ok(_) => {}
                Err(e) => {
                    self.settings = saved;
                    return Err(e);
                }
            }
        }
        self.settings = saved;
        let Some(start) = start else {
            return Ok(None);
        };
        let Some((limit, error)) = crate::pinned_fold::max_volume(&self.settings, &start) else {
            return Ok(None);
        };
        if self.settings.verbose() {
            log::info!("held line: V_max {limit} +- {error:.1e} for V = {v}");
        }
        if !(v > limit - 3.0 * error) {
            return Ok(None);
        }
        let mut out = start;
        out.estimate = Default::default();
        out.outcome = Outcome::no_equilibrium(NoEquilibrium::Fold {
            parameter: elastocap_model::Parameter::Volume,
            limit,
            requested: v,
            mechanism: NoEquilibrium::fold_mechanism(scene.kind(), false),
            limit_error: Some(error),
        });
        Ok(Some(out))
    }

    /// Refine until the estimated angle error is below `tol` (radians): the
    /// discrete solution's own values when their estimate meets it, else
    /// the Richardson-extrapolated values when theirs does (one solve then
    /// gives both meshes), else a finer mesh predicted from the observed
    /// orders (2 raw, 4 extrapolated).
    fn refine(
        &mut self,
        problem: Arc<Problem>,
        mut sol: Solution,
        tol: f64,
        req: &Request,
    ) -> Result<Solution, SolveError> {
        for _ in 0..8 {
            let Some(e) = sol.estimate.errors.as_ref() else {
                return Ok(sol);
            };
            // each estimate is conservative where its quantity is not yet
            // asymptotic, so the test is on the estimates alone
            let raw = e.angle_error_rad();
            let ext = e.extrapolated_angle_error_rad();
            let resolved = sol.converged();
            if self.settings.verbose() {
                log::info!(
                    "refine: {} elements, raw {raw:.2e}, extrapolated {ext:.2e}",
                    sol.elements()
                );
            }
            // only a resolved state's estimates are trusted
            if resolved && raw <= tol {
                return Ok(sol);
            }
            // an extrapolated estimate from three meshes assumes the
            // extrapolated values' order (estimate.rs): accepted with a margin
            let margin = if sol.estimate.coarser.len() >= 3 {
                1.0
            } else {
                3.0
            };
            if resolved && margin * ext <= tol {
                sol.estimate.extrapolated = true;
                return Ok(sol);
            }
            let n = sol.elements() as f64;
            let by_raw = n * 1.3 * (raw / tol).sqrt();
            let by_ext = if ext.is_finite() {
                n * 1.3 * (ext / tol).powf(0.25)
            } else {
                f64::INFINITY
            };
            let target = if resolved {
                by_raw.min(by_ext).clamp(1.5 * n, 16.0 * n)
            } else {
                2.0 * n
            };
            let next =
                ((target / 32.0).ceil() as usize * 32).min(elastocap_model::scene::MAX_ELEMENTS);
            if next <= sol.elements() {
                return Ok(refused(sol));
            }
            let s = self.cold(
                problem.clone(),
                next,
                req.initial_angle_deg.map(f64::to_radians),
                req.frozen_contact_reference,
            )?;
            if !s.equilibrium() {
                return Ok(s);
            }
            sol = s;
        }
        Ok(refused(sol))
    }

    /// A plain solve's refinement: double the elements until the state is
    /// resolved, within [`REFINE_MAX_ELEMENTS`] and the scene's time limit;
    /// a state still unresolved then is refused (`not resolved`, its cause
    /// the refinement budget). A fold located on a level without its
    /// estimate (no coarser fold to compare: its V_max carries that mesh's
    /// error, 6 % at T0 1e6, Young 178 deg, 1600 elements) is refined too;
    /// where the finer level's walk stalls, it is re-walked towards just
    /// past the coarser fold ([`Solver::refold`]), and a fold it still
    /// cannot locate keeps the coarser one.
    fn resolve(
        &mut self,
        problem: Arc<Problem>,
        mut sol: Solution,
        req: &Request,
        t0: Instant,
    ) -> Result<Solution, SolveError> {
        let limit = req.scene.budget().time_limit();
        while sol.status() == Status::NotResolved || bare_fold(&sol) {
            let next = 2 * sol.elements();
            if next > REFINE_MAX_ELEMENTS || t0.elapsed() > limit / 2 {
                return Ok(refused(sol));
            }
            if self.settings.verbose() {
                log::info!(
                    "resolve: {} elements not resolved, refining to {next}",
                    sol.elements()
                );
            }
            let mut s = self.cold(
                problem.clone(),
                next,
                req.initial_angle_deg.map(f64::to_radians),
                None,
            )?;
            if bare_fold(&sol) && !(s.equilibrium() || estimated_fold(&s)) {
                match self.refold(&problem, &sol, next, req)? {
                    Some(f) => s = f,
                    None => return Ok(sol),
                }
            }
            // a finer mesh that fails keeps the coarser, unresolved state
            if !s.equilibrium() && s.status() != Status::NoEquilibrium {
                return Ok(refused(sol));
            }
            sol = s;
        }
        Ok(sol)
    }

    /// The fold of `coarse` (a volume fold without its estimate) located on
    /// `elements` by a walk towards 3 % past it, else 3 % or 6 % before it
    /// ([`REFOLD_TARGETS`]; the finer level's fold lies below: 1.31e-6
    /// against 1.42e-6 at 3200 and 1600 elements, T0 1e4, Young 178 deg;
    /// not to `problem`'s volume,
    /// whose natural steps of up to a factor 2 can land past the finer
    /// level's fold, on the spurious stationary points there, and stall);
    /// `None` unless that walk ends in a fold with its estimate, which is
    /// reported against the requested volume.
    fn refold(
        &mut self,
        problem: &Arc<Problem>,
        coarse: &Solution,
        elements: usize,
        req: &Request,
    ) -> Result<Option<Solution>, SolveError> {
        let Some(NoEquilibrium::Fold {
            parameter: elastocap_model::Parameter::Volume,
            limit,
            ..
        }) = coarse.outcome().reason()
        else {
            return Ok(None);
        };
        let v = problem.scene().volume();
        let t0 = Instant::now();
        for f in REFOLD_TARGETS {
            if t0.elapsed() > problem.scene().budget().time_limit() / 2 {
                break;
            }
            let Ok(near) = problem.scene().with_volume((f * limit).min(v)) else {
                continue;
            };
            let mut s = self.cold(
                Arc::new(Problem::new(&near)),
                elements,
                req.initial_angle_deg.map(f64::to_radians),
                None,
            )?;
            if let Some(NoEquilibrium::Fold {
                requested,
                limit_error: Some(_),
                ..
            }) = s.outcome.reason_mut()
            {
                *requested = v;
                return Ok(Some(s));
            }
        }
        Ok(None)
    }

    /// The derivatives of `sol`'s reported quantities with respect to
    /// `parameter`, by implicit differentiation of the KKT system at the
    /// solution (one factorization and two solves; see
    /// [`crate::sensitivity`]).
    pub fn sensitivity(
        &mut self,
        sol: &Solution,
        parameter: elastocap_model::Parameter,
    ) -> Result<crate::sensitivity::Sensitivity, SolveError> {
        let mut cache = self.take_cache(&sol.state.mesh)?;
        let r = crate::sensitivity::sensitivity(sol, parameter, &mut cache);
        self.put_cache(cache);
        r
    }

    /// Take the finest level's cache for `mesh` out of the solver (a new
    /// symbolic analysis when the layout changed); give it back with
    /// [`Solver::put_cache`].
    pub(crate) fn take_cache(&mut self, mesh: &Mesh) -> Result<Cache, SolveError> {
        self.cache_for(mesh)
    }
    pub(crate) fn put_cache(&mut self, cache: Cache) {
        self.cache = Some(cache);
    }
    /// [`Solver::finish`] for the path module.
    pub(crate) fn finish_public(&self, sol: Solution) -> Solution {
        self.finish(sol)
    }

    /// The finest level's cache for `mesh` (one symbolic analysis per layout).
    fn cache_for(&mut self, mesh: &Mesh) -> Result<Cache, SolveError> {
        match self.cache.take() {
            Some(c) if c.layout == mesh.layout => Ok(c),
            _ => {
                self.analyses += 1;
                Ok(Cache::new(mesh)?)
            }
        }
    }

    /// A warm start from `start`: its layout, remeshed for the new scene's
    /// mesh family (so that the result equals a cold solve's), then
    /// Newton; the coarser levels of the error estimate are restricted from
    /// the result and re-solved.
    pub(crate) fn warm(
        &mut self,
        problem: Arc<Problem>,
        start: &State,
        frozen: Option<f64>,
    ) -> Result<Solution, SolveError> {
        let frozen = frozen.or(problem.pin);
        let clock = Clock::new(problem.scene().budget());
        let family = initial_guess::family(&problem, start.mesh.layout);
        let (mesh, u) = remesh(&start.mesh, &start.u, family);
        let mut cache = self.cache_for(&mesh)?;
        let out = run_warm(
            &self.settings,
            &problem,
            &mut cache,
            &clock,
            frozen,
            mesh,
            u,
            start.p,
        );
        self.cache = Some(cache);
        let mut sol = solution(problem.clone(), out, frozen);
        sol.info.iterations = clock.used();
        if sol.converged() && self.settings.error_estimate() {
            sol.estimate.coarser = self.companions(&sol, &clock, true)?;
        }
        Ok(self.finish(sol))
    }

    /// The coarser levels of a converged solution (for its error estimate,
    /// [`level_layouts`]): each restricted by interpolation from the
    /// solution, or from the level above it when that one halves into it,
    /// and re-solved — inertia-controlled for a minimum, plain Newton for a
    /// saddle (an unstable branch). Stops at the first level that fails.
    pub(crate) fn companions(
        &mut self,
        sol: &Solution,
        clock: &Clock,
        controlled: bool,
    ) -> Result<Vec<Level>, SolveError> {
        let layouts = level_layouts(sol.state.mesh.layout);
        self.levels_from(sol, &layouts, clock, controlled, true)
    }

    /// The levels `layouts` of `sol`, each started from the finest state
    /// whose layout halves into it (else from `sol`) and re-solved; with
    /// `keep`, the solver's companion caches serve them.
    fn levels_from(
        &mut self,
        sol: &Solution,
        layouts: &[crate::mesh::Layout],
        clock: &Clock,
        controlled: bool,
        keep: bool,
    ) -> Result<Vec<Level>, SolveError> {
        let settings = self.settings.clone().with_inertia_correction(controlled);
        let mut out: Vec<Level> = Vec::new();
        // the coarser levels solved (`sol` itself is not copied: at 1e6
        // elements its mesh alone is 160 MB)
        let mut solved: Vec<(Mesh, Vec<f64>, f64)> = Vec::new();
        for (k, &layout) in layouts.iter().enumerate() {
            let (from_mesh, from_u, p) = solved
                .iter()
                .rev()
                .find(|(m, _, _)| m.layout.halved() == layout)
                .map_or((&sol.state.mesh, &sol.state.u, sol.state.p), |(m, u, p)| {
                    (m, u, *p)
                });
            let (m, v) = crate::mesh::prolongate(from_mesh, from_u, layout);
            if keep && self.companions.len() <= k {
                self.companions.push(CompanionCache { cache: None });
            }
            let kept = if keep {
                self.companions[k].cache.take()
            } else {
                None
            };
            let mut cache = match kept {
                Some(c) if c.layout == layout => c,
                _ => Cache::new(&m)?,
            };
            let o = run(
                &settings,
                &sol.state.problem,
                &mut cache,
                clock,
                sol.state.frozen_contact_reference,
                m,
                v,
                p,
            );
            if keep {
                self.companions[k].cache = Some(cache);
            }
            let s = solution(
                sol.state.problem.clone(),
                o,
                sol.state.frozen_contact_reference,
            );
            if !s.converged() {
                break;
            }
            out.push(level(&s));
            solved.push((s.state.mesh, s.state.u, s.state.p));
        }
        Ok(out)
    }

    /// A cold solve at `elements`: nested iteration from the coarsest
    /// level (each level started from the one below, interpolated), with
    /// continuation from an easier scene on the coarsest level when the
    /// direct solve fails there.
    fn cold(
        &mut self,
        problem: Arc<Problem>,
        elements: usize,
        angle: Option<f64>,
        frozen: Option<f64>,
    ) -> Result<Solution, SolveError> {
        // a pinned line is held as a frozen A (a on a rigid plane), and its
        // cap guess has the pinned radius
        let frozen = frozen.or(problem.pin);
        let angle = angle.or_else(|| {
            problem
                .pin
                .and_then(|a| initial_guess::pinned_cap_angle(problem.target_volume, a))
        });
        let clock = Clock::new(problem.scene().budget());
        let finest = initial_guess::layout(&problem, elements);
        let family = initial_guess::family(&problem, finest);
        let levels = self.nested_levels(finest);
        // the last level solved, and the summaries of the levels below it
        // (only the summaries are kept: a coarse mesh is dropped once the next
        // level has its start)
        let mut prev: Option<Solution> = None;
        let mut below: Vec<Level> = Vec::new();
        for (k, &layout) in levels.iter().enumerate() {
            let finest_level = k + 1 == levels.len();
            let mut slot = if finest_level {
                self.cache.take()
            } else {
                None
            };
            let mut analyses = 0;
            // the level below: its start for this level, and its summary for
            // the error estimate (its mesh is freed before this level runs)
            let (start, summary) = match prev.take() {
                Some(prev) => {
                    let (m, v) = crate::mesh::prolongate(&prev.state.mesh, &prev.state.u, layout);
                    let summary = self.settings.error_estimate().then(|| level(&prev));
                    (Some((m, v, prev.state.p)), summary)
                }
                None => (
                    initial_guess::spherical_cap(&problem, layout, family, angle).ok(),
                    None,
                ),
            };
            let mut sol = None;
            if let Some((m, v, p)) = start {
                let cache = cache_in(&mut slot, &mut analyses, &m)?;
                let out = run(&self.settings, &problem, cache, &clock, frozen, m, v, p);
                sol = Some(solution(problem.clone(), out, frozen));
            }
            // a saddle (a KKT inertia other than a minimum's) is not the
            // equilibrium a plain solve asks for: the branch from small drops
            // decides (its minimum, or the fold it turns back at)
            let failed = (k == 0 && self.walk_from_small)
                || sol
                    .as_ref()
                    .is_none_or(|s| !s.converged() || (!s.info.stable && frozen.is_none()));
            let may_continue = failed
                && !clock.spent()
                && self.settings.continuation()
                && self.settings.inertia_correction()
                && frozen.is_none();
            if may_continue {
                sol = Some(continuation::from_easier(
                    &self.settings,
                    problem.clone(),
                    &mut slot,
                    &mut analyses,
                    layout,
                    family,
                    &clock,
                )?);
            }
            let mut sol = sol.expect("a start or a continuation");
            // a fold or the clamp met on a coarse level: take the reached
            // state up to the finest mesh and decide (and locate) there
            let stopped_walk = matches!(
                sol.outcome().reason(),
                Some(NoEquilibrium::Fold { .. } | NoEquilibrium::ReachesClamp { .. })
            );
            if !finest_level && stopped_walk && !clock.spent() {
                sol = self.resume_on_finest(&problem, sol, &levels[k + 1..], &clock)?;
                below.clear();
                prev = Some(sol);
                break;
            }
            if finest_level {
                self.analyses += analyses;
                self.cache = slot;
            }
            let converged = sol.converged();
            if let (Some(s), true) = (summary, converged) {
                below.insert(0, s);
                // a third coarser level, where the nested iteration has
                // one, checks the extrapolated values' own order
                below.truncate(3);
            }
            prev = Some(sol);
            if !converged {
                break;
            }
        }
        let mut sol = prev.expect("one level at least");
        if sol.converged() && sol.state.mesh.layout == finest && self.settings.error_estimate() {
            // the finest factor waits meanwhile: its memory is freed; on a
            // large mesh the whole cache (pattern and symbolic analysis, 130
            // bytes an element) is dropped, and the next solve on this layout
            // analyses it again
            if finest.elements() > KEEP_CACHE_ELEMENTS {
                self.cache = None;
            } else if let Some(c) = self.cache.as_mut() {
                c.ldlt.release();
            }
            sol.estimate.coarser = self.estimate_levels(&sol, below, &clock)?;
        }
        if sol.state.mesh.layout == finest {
            fold_estimate(&self.settings, &clock, &mut sol);
        }
        spent_fold(&clock, &mut sol);
        sol.info.iterations = clock.used();
        Ok(self.finish(sol))
    }

    /// The nested iteration's layouts, coarsest first, up to `finest`:
    /// halved while above [`COARSE_ELEMENTS`], and at least two coarser
    /// levels for the error estimate (`finest` alone without inertia
    /// correction).
    fn nested_levels(&self, finest: crate::mesh::Layout) -> Vec<crate::mesh::Layout> {
        let mut levels = vec![finest];
        if self.settings.inertia_correction() {
            loop {
                let last = *levels.last().expect("a level");
                let want = last.elements() > COARSE_ELEMENTS
                    || (self.settings.error_estimate() && levels.len() < 3);
                let h = last.halved();
                if !want || h == last || !h.is_level() {
                    break;
                }
                levels.push(h);
            }
        }
        levels.reverse();
        levels
    }

    /// The levels of `sol`'s error estimate ([`level_layouts`]), finest
    /// first: the nested iteration's halvings (`below`) where it has them,
    /// the others restricted from `sol` and solved.
    fn estimate_levels(
        &mut self,
        sol: &Solution,
        below: Vec<Level>,
        clock: &Clock,
    ) -> Result<Vec<Level>, SolveError> {
        let layouts = level_layouts(sol.state.mesh.layout);
        let nested: Vec<Level> = below
            .into_iter()
            .filter(|b| layouts.iter().any(|l| l.elements() == b.elements))
            .collect();
        let missing: Vec<_> = layouts
            .iter()
            .copied()
            .filter(|l| !nested.iter().any(|b| b.elements == l.elements()))
            .collect();
        let controlled = self.settings.inertia_correction();
        let mut all = self.levels_from(sol, &missing, clock, controlled, false)?;
        all.extend(nested);
        all.sort_by_key(|b| std::cmp::Reverse(b.elements));
        Ok(all)
    }

    /// A walk that stopped on a coarse level (`coarse`, at the reached
    /// scene) taken up through `finer` levels by nested iteration at the
    /// reached scene, and resumed on the finest towards `problem`'s scene.
    fn resume_on_finest(
        &mut self,
        problem: &Arc<Problem>,
        coarse: Solution,
        finer: &[crate::mesh::Layout],
        clock: &Clock,
    ) -> Result<Solution, SolveError> {
        let record = coarse.info.continuation.clone().expect("a walk's record");
        let reached = coarse.state.problem.clone();
        let mut sol = coarse;
        for (i, &layout) in finer.iter().enumerate() {
            let (m, v) = crate::mesh::prolongate(&sol.state.mesh, &sol.state.u, layout);
            let mut cache = if i + 1 == finer.len() {
                self.cache_for(&m)?
            } else {
                Cache::new(&m)?
            };
            let out = run(
                &self.settings,
                &reached,
                &mut cache,
                clock,
                None,
                m,
                v,
                sol.state.p,
            );
            let next = solution(reached.clone(), out, None);
            if !next.converged() {
                // the reached scene lies past the fold on this finer mesh:
                // the whole walk again on the finest
                let finest = *finer.last().expect("a finer level");
                let mut slot = Some(cache).filter(|c| c.layout == finest);
                let mut n = 0;
                let s = continuation::from_easier(
                    &self.settings,
                    problem.clone(),
                    &mut slot,
                    &mut n,
                    finest,
                    sol.state.mesh.family,
                    clock,
                )?;
                self.analyses += n;
                if slot.is_some() {
                    self.cache = slot;
                }
                return Ok(s);
            }
            if i + 1 == finer.len() {
                let mut s = continuation::resume(
                    &self.settings,
                    problem.clone(),
                    &mut cache,
                    clock,
                    &next,
                    record,
                );
                self.cache = Some(cache);
                if s.converged() && self.settings.error_estimate() {
                    s.estimate.coarser = self.companions(&s, clock, true)?;
                }
                return Ok(s);
            }
            sol = next;
        }
        Ok(sol)
    }

    /// The checks every returned state goes through: the Neumann triangle,
    /// the error estimate and the acceptance checks (one report of the
    /// state serves them all).
    fn finish(&self, mut sol: Solution) -> Solution {
        if !sol.converged() {
            return sol;
        }
        let rep = crate::report::report(&sol);
        // Neumann's triangle with the constitutive total tensions: one
        // uniform T^m (5.13), or the meridional tensions of each side
        let (gw, gd) = (sol.state.problem.gamma_wet, sol.state.problem.gamma_dry);
        let open = match (
            sol.state.problem.membrane.as_ref(),
            rep.contact_line.as_ref(),
        ) {
            // (a held line's T^m jumps: its two sides, below)
            (Some(m), _) if m.uniform && sol.state.frozen_contact_reference.is_none() => {
                elastocap_model::neumann::closure_cosines_uniform(rep.t_m, gw, gd)
                    .is_none()
                    .then_some((rep.t_m + gw, rep.t_m + gd))
            }
            (Some(_), Some(c)) => elastocap_model::neumann::closure_cosines(c.wet.t_s, c.dry.t_s)
                .is_none()
                .then_some((c.wet.t_s, c.dry.t_s)),
            // a rigid plane: the Young angle exists (|cos theta_Y| < 1 is validated)
            _ => None,
        };
        if let Some((t_wm, t_dm)) = open {
            sol.outcome = Outcome::no_equilibrium(NoEquilibrium::NeumannOpen { t_wm, t_dm });
            return sol;
        }
        // a compressive total tension: the membrane would wrinkle
        if let Some(w) = crate::wrinkling::compressed(&sol) {
            sol.outcome = Outcome::no_equilibrium(w);
            return sol;
        }
        if self.settings.error_estimate() && !sol.estimate.coarser.is_empty() {
            let fine = algebraic::floors(&sol, &rep);
            let floors: Vec<&std::collections::BTreeMap<String, f64>> = std::iter::once(&fine)
                .chain(sol.estimate.coarser.iter().map(|c| &c.floors))
                .collect();
            let spacing = crate::mesh_quality::Checker::default()
                .spacing_spread(&sol.state.mesh, &sol.state.u)
                .max(self.settings.spacing_tolerance());
            sol.estimate.errors = Some(estimate::richardson(
                &sol,
                &rep,
                &floors,
                spacing,
                self.settings.spacing_tolerance(),
            ));
        }
        // the acceptance checks read the error estimate
        let mut rep = rep;
        rep.errors = sol.estimate.errors.clone();
        if let Some(rejected) = Outcome::rejected(acceptance::check(&sol, &rep)) {
            sol.outcome = rejected;
            return sol;
        }
        // converged means resolved: every quantity's estimate trusted
        if self.settings.error_estimate() {
            if let Some(n) = not_resolved(&sol) {
                sol.outcome = Outcome::unresolved(n);
                return sol;
            }
        }
        // a rigid substrate converges at a clean order 2 in every quantity
        // (docs/theory.md §11): its report gives the Richardson-extrapolated
        // values with their own estimates, as a solve to a tolerance does
        if sol.state.problem.membrane.is_none()
            && sol.converged()
            && sol.estimate.errors.as_ref().is_some_and(|e| e.asymptotic)
        {
            sol.estimate.extrapolated = true;
        }
        sol
    }
}

impl HeldSolve for Solver {
    fn held(&mut self, req: &Request, probe: bool) -> Result<Solution, SolveError> {
        if !probe {
            return self.solve_held(req);
        }
        let saved = self.settings.clone();
        self.settings = saved.clone().with_error_estimate(false);
        let held = self.solve_held(req);
        self.settings = saved;
        held
    }
}

/// The coarser levels of the error estimate of a solution on `finest`:
/// three quarters, half and a quarter of its elements (400: 300, 200,
/// 100), every part scaled alike (parts are multiples of 4 from 96 elements
/// on), all in the finest's mesh family. The three-quarter level keeps the
/// coarsest at N/4, where the nested iteration already starts, instead of
/// a pre-asymptotic N/8 (measured: at 400 elements a 51-element fourth
/// level left a third of the random grid's states unresolved).
pub(crate) fn level_layouts(finest: crate::mesh::Layout) -> Vec<crate::mesh::Layout> {
    let three_quarters = |n: usize, floor: usize| (3 * n).div_ceil(4).max(floor);
    let plane_floor = if finest.rigid { 1 } else { 8 };
    let tq = crate::mesh::Layout {
        n_drop: three_quarters(finest.n_drop, 8),
        n_wet: three_quarters(finest.n_wet, plane_floor),
        n_dry: three_quarters(finest.n_dry, plane_floor),
        rigid: finest.rigid,
    };
    let half = finest.halved();
    let quarter = half.halved();
    let mut out: Vec<crate::mesh::Layout> = Vec::new();
    let mut last = finest.elements();
    for l in [tq, half, quarter] {
        if l.is_level() && l.elements() < last {
            out.push(l);
            last = l.elements();
        }
    }
    out
}

/// A fold located on the finest level, located again on the next coarser
/// one (`continuation::coarser_fold`): the limit becomes the Richardson
/// value at order 2, L_h + (L_h - L_2h) / 3, its error estimate
/// |L_h - L_2h| / 3 (the discrete limit's; the fold converges at order 2,
/// docs/theory.md §7).
fn fold_estimate(settings: &Settings, clock: &Clock, sol: &mut Solution) {
    let Some(coarse) = continuation::coarser_fold(settings, clock, sol) else {
        return;
    };
    if let Some(NoEquilibrium::Fold {
        limit, limit_error, ..
    }) = sol.outcome.reason_mut()
    {
        let d = *limit - coarse;
        *limit += d / 3.0;
        *limit_error = Some(d.abs() / 3.0);
    }
}

/// A fold still without its estimate under a spent budget (a coarse
/// level's, or its re-location on the coarser level cut short) is the
/// budget's outcome, not the physics'.
fn spent_fold(clock: &Clock, sol: &mut Solution) {
    if clock.spent()
        && matches!(
            sol.outcome().reason(),
            Some(NoEquilibrium::Fold {
                limit_error: None,
                ..
            })
        )
    {
        sol.outcome = Outcome::plain(Status::TimeLimit);
    }
}

/// The cache in `slot` when it is `mesh`'s layout's, else a new one there
/// (counted in `analyses`).
fn cache_in<'a>(
    slot: &'a mut Option<Cache>,
    analyses: &mut usize,
    mesh: &Mesh,
) -> Result<&'a mut Cache, SolveError> {
    if slot.as_ref().is_none_or(|c| c.layout != mesh.layout) {
        *slot = Some(Cache::new(mesh)?);
        *analyses += 1;
    }
    Ok(slot.as_mut().expect("cache"))
}

/// The summary of a coarser level.
fn level(s: &Solution) -> Level {
    let report = crate::report::report(s);
    let floors = algebraic::floors(s, &report);
    Level {
        elements: s.elements(),
        report,
        floors,
    }
}

/// What is not resolved in a converged state with its estimate (`None`:
/// everything is). Without four levels nothing can be shown resolved.
fn not_resolved(sol: &Solution) -> Option<NotResolved> {
    let e = sol.estimate.errors.as_ref();
    if e.is_some_and(|e| e.asymptotic) {
        return None;
    }
    let quantities: Vec<UnresolvedQuantity> = e.map_or(Vec::new(), |e| {
        e.unresolved
            .iter()
            .filter(|q| !estimate::is_secondary(q))
            .map(|q| UnresolvedQuantity {
                quantity: q.clone(),
                orders: e.orders.get(q).cloned().unwrap_or_default(),
            })
            .collect()
    });
    let levels = 1 + sol.estimate.coarser.len();
    let cause = if levels < estimate::LEVELS && quantities.iter().all(|q| q.orders.len() < 2) {
        Unresolved::TooFewLevels
    } else {
        Unresolved::GivenMesh
    };
    let next = (2 * sol.elements()).min(elastocap_model::scene::MAX_ELEMENTS);
    Some(NotResolved {
        elements: sol.elements(),
        quantities,
        band: estimate::ASYMPTOTIC_ORDER,
        cause,
        suggested_elements: (next > sol.elements()).then_some(next),
    })
}

/// The volumes, in units of a coarser level's fold, that [`Solver::refold`]
/// walks to on the finer level.
const REFOLD_TARGETS: [f64; 3] = [1.03, 0.97, 0.94];

/// A fold located without its estimate (no coarser level's fold to
/// compare with).
fn bare_fold(sol: &Solution) -> bool {
    matches!(
        sol.outcome().reason(),
        Some(NoEquilibrium::Fold {
            limit_error: None,
            ..
        })
    )
}

/// A fold located with its estimate.
fn estimated_fold(sol: &Solution) -> bool {
    matches!(
        sol.outcome().reason(),
        Some(NoEquilibrium::Fold {
            limit_error: Some(_),
            ..
        })
    )
}

/// An unresolved state that refinement gave up on: refused for its budget.
fn refused(mut sol: Solution) -> Solution {
    if let Some(n) = sol.outcome.not_resolved_mut() {
        n.cause = Unresolved::RefinementBudget;
        n.suggested_elements = None;
    }
    sol
}
