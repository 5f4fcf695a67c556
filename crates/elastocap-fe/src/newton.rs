//! Newton's method on the KKT system of min H_T subject to V = V0.
//!
//! With L = E - p (V - V0), each iteration solves the bordered system
//!   [ W   -g ] [dx]   [ -(grad E - p g) ]
//!   [ -g^T 0 ] [dp] = [  V - V0         ],   W = Hess E - p Hess V, g = grad V,
//! by block elimination with one sparse LDL^T of W (faer, symbolic
//! factorization reused). Inertia control: at a constrained minimum the KKT
//! matrix has exactly one negative eigenvalue (Sylvester:
//! n_neg(K) = n_neg(W) + [g^T W^-1 g > 0]); while it has not, W is shifted
//! by delta I as interior-point codes do. Globalization: iterates are kept
//! on the constraint V = V0 (a scalar projection along W^-1 g), and an
//! Armijo backtracking on E, with a mesh-validity check, accepts steps.

use std::time::{Duration, Instant};

use elastocap_model::Scene;

use crate::assembly::{Assembly, HessianPattern, Order};
use crate::continuation::Continuation;
use crate::initial_guess;
use crate::linear::{Inertia, Ldlt, LinearError};
use crate::mesh::{DropGuide, Layout, Mesh};
use crate::mesh_quality::{drop_spacing_spread, valid, valid_with, MAX_TURN_COS};
use crate::problem::Problem;

/// Solver settings (defaults documented per field).
#[derive(Debug, Clone)]
pub struct Settings {
    /// Stop when the scaled KKT residual is at most this (default 1e-10).
    pub tolerance: f64,
    /// Maximum Newton iterations (default 200, or the scene's `[solver] max_iterations`).
    pub max_iterations: usize,
    /// Wall-clock limit (default 60 s, or the scene's `[solver] time_limit_s`).
    pub time_limit: Duration,
    /// Shift the Hessian until the KKT inertia is right (default true). With
    /// false, plain Newton with full steps: it may converge to saddles.
    pub inertia_correction: bool,
    /// Freeze the contact line's reference radius A at this value (default
    /// None: A is free and stretch continuity emerges). A frozen A gives a
    /// member of the force-only family of §4.
    pub frozen_contact_reference: Option<f64>,
    /// Initial cap angle in degrees (default: the Young angle, 90 without surface energies).
    pub initial_angle_deg: Option<f64>,
    /// Total element count (default: the scene's).
    pub elements: usize,
    /// Re-guide the drop mesh at convergence until its element lengths vary by
    /// at most this fraction (default 0.002).
    pub spacing_tolerance: f64,
    /// Maximum number of drop re-guidings per solve (default 12).
    pub max_reguides: usize,
    /// When the direct solve fails, continue from an easier scene (smaller
    /// volume, a mechanical pre-tension of at least 0.5) to the requested one
    /// (default true).
    pub continuation: bool,
    /// Print continuation steps on stderr (default false).
    pub verbose: bool,
}

impl Settings {
    pub fn from_scene(scene: &Scene) -> Settings {
        Settings {
            tolerance: 1e-10,
            max_iterations: scene.solver.max_iterations.unwrap_or(200),
            time_limit: Duration::from_secs_f64(scene.solver.time_limit_s.unwrap_or(60.0)),
            inertia_correction: true,
            frozen_contact_reference: None,
            initial_angle_deg: None,
            elements: scene.elements,
            spacing_tolerance: 0.002,
            max_reguides: 12,
            continuation: true,
            verbose: false,
        }
    }
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Converged,
    MaxIterations,
    TimeLimit,
    /// no acceptable step along the Newton direction, even after re-guiding
    LineSearchFailed,
    /// the Hessian could not be shifted to the right inertia
    InertiaCorrectionFailed,
    /// continuation from an easier scene could not reach the requested one
    /// (see [`Solution::continuation`]); for a pendent drop in volume: past
    /// its maximum volume no equilibrium exists, the drop detaches
    ContinuationStalled,
    /// the discrete state is stationary but the total tensions cannot close
    /// Neumann's triangle (2.27): no equilibrium, the drop engulfs the membrane
    NeumannOpen,
}

impl Status {
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::MaxIterations => "maximum iterations reached",
            Status::TimeLimit => "wall-clock limit reached",
            Status::LineSearchFailed => "line search failed",
            Status::InertiaCorrectionFailed => "inertia correction failed",
            Status::ContinuationStalled => "continuation stalled",
            Status::NeumannOpen => "no equilibrium: Neumann triangle cannot close",
        }
    }
}

/// Errors that prevent a solve from starting.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    #[error("{0}")]
    InitialGuess(String),
    #[error("linear algebra: {0}")]
    Linear(#[from] LinearError),
    #[error("the solve ended ({status}) in a state with non-finite values; the scene is outside what the discretization can represent")]
    NonFinite { status: String },
}

/// One Newton iteration, for diagnostics.
#[derive(Debug, Clone, Copy)]
pub struct IterationRecord {
    pub kkt_residual: f64,
    pub energy: f64,
    pub delta: f64,
    pub step: f64,
    pub reguided: bool,
    /// (max - min)/mean of the drop's element lengths after the step
    pub spacing_spread: f64,
}

/// The state a solve ends in.
#[derive(Debug, Clone)]
pub struct Solution {
    pub scene: Scene,
    pub mesh: Mesh,
    /// primal unknowns (see [`Layout`])
    pub u: Vec<f64>,
    /// the volume multiplier
    pub p: f64,
    pub status: Status,
    pub iterations: usize,
    pub kkt_residual: f64,
    /// inertia of the KKT matrix at the returned state (no shift)
    pub kkt_inertia: Inertia,
    /// the KKT inertia is right: a strict constrained minimum
    pub stable: bool,
    pub energy: f64,
    pub reguides: usize,
    pub history: Vec<IterationRecord>,
    pub frozen_contact_reference: Option<f64>,
    pub effects: Vec<String>,
    pub elapsed: Duration,
    /// set when the solve needed continuation (also when it stalled)
    pub continuation: Option<Continuation>,
}

impl Solution {
    pub fn converged(&self) -> bool {
        self.status == Status::Converged
    }
    pub fn contact_reference(&self) -> f64 {
        self.u[self.mesh.layout.contact_reference()]
    }
}

struct Cache {
    layout: Layout,
    pattern: HessianPattern,
    ldlt: Ldlt,
}

/// Newton solver; keeps the sparsity pattern and the symbolic factorization
/// between solves of meshes with the same layout (continuation, sweeps).
pub struct Solver {
    pub settings: Settings,
    cache: Option<Cache>,
    last_delta: f64,
    analyses: usize,
}

/// Smallest and largest shift tried by the inertia correction, relative to
/// the mean |diagonal| of W.
const DELTA_FIRST: f64 = 1e-4;
const DELTA_MAX: f64 = 1e12;
/// Meshes finer than this are started from the solution on a mesh 4x coarser.
pub const COARSE_ELEMENTS: usize = 120;

impl Solver {
    pub fn new(settings: Settings) -> Solver {
        Solver {
            settings,
            cache: None,
            analyses: 0,
            last_delta: 0.0,
        }
    }

    /// How many symbolic analyses (sparsity pattern, AMD ordering, elimination
    /// tree) this solver has done: one per mesh layout, reused by every
    /// numeric factorization and every warm-started solve after it.
    pub fn symbolic_analyses(&self) -> usize {
        self.analyses
    }

    /// Solve `scene`, from `start` (warm start, same mesh) or the default
    /// initial guess; if that fails, by continuation from an easier scene.
    /// A converged state whose tensions cannot close Neumann's triangle is
    /// reported as [`Status::NeumannOpen`].
    pub fn solve(
        &mut self,
        scene: &Scene,
        start: Option<&Solution>,
    ) -> Result<Solution, SolveError> {
        let t0 = Instant::now();
        let mut sol = self.solve_direct(scene, start)?;
        // the user's budget is final: no continuation after hitting it
        let budget_hit = sol.status == Status::TimeLimit
            || (sol.status == Status::MaxIterations && scene.solver.max_iterations.is_some());
        if !sol.converged()
            && !budget_hit
            && start.is_none()
            && self.settings.continuation
            && self.settings.inertia_correction
        {
            sol = self.continue_to(scene, sol, t0)?;
        }
        if sol
            .u
            .iter()
            .chain([&sol.p, &sol.energy, &sol.kkt_residual])
            .any(|x| !x.is_finite())
        {
            return Err(SolveError::NonFinite {
                status: sol.status.as_str().to_string(),
            });
        }
        if sol.converged() && !neumann_closes(&sol) {
            sol.status = Status::NeumannOpen;
        }
        sol.elapsed = t0.elapsed();
        Ok(sol)
    }

    pub(crate) fn solve_direct(
        &mut self,
        scene: &Scene,
        start: Option<&Solution>,
    ) -> Result<Solution, SolveError> {
        let t0 = Instant::now();
        let problem = Problem::new(scene);
        let layout = match start {
            Some(s) => s.mesh.layout,
            None => Layout::split(
                self.settings.elements,
                initial_guess::drop_share(scene, None),
            ),
        };
        let mut sequence_iterations = 0;
        let mut coarse_continuation = None;
        let (mesh, mut u, p) = match start {
            // a warm start keeps its own mesh (and so the cached symbolic factorization)
            Some(s) => (s.mesh.clone(), s.u.clone(), s.p),
            None if self.settings.elements > COARSE_ELEMENTS
                && self.settings.inertia_correction =>
            {
                // nested iteration: solve on a mesh 4x coarser, interpolate, go on
                let mut coarse_settings = self.settings.clone();
                coarse_settings.elements = (self.settings.elements / 4).max(COARSE_ELEMENTS);
                coarse_settings.tolerance = self.settings.tolerance.max(1e-8);
                let mut coarse_solver = Solver::new(coarse_settings);
                let coarse = coarse_solver.solve(scene, None)?;
                if coarse.status == Status::TimeLimit
                    || (coarse.status == Status::MaxIterations
                        && scene.solver.max_iterations.is_some())
                {
                    // the budget is spent on the coarse level: report that state
                    return Ok(coarse);
                }
                sequence_iterations = coarse.iterations;
                coarse_continuation = coarse.continuation.clone();
                if coarse.converged() {
                    let (m, v) = crate::mesh::prolongate(&coarse.mesh, &coarse.u, layout);
                    (m, v, coarse.p)
                } else {
                    initial_guess::spherical_cap(scene, layout, self.settings.initial_angle_deg)?
                }
            }
            None => initial_guess::spherical_cap(scene, layout, self.settings.initial_angle_deg)?,
        };
        if let Some(a) = self.settings.frozen_contact_reference {
            if !(a > 0.0 && a < 1.0) {
                return Err(SolveError::InitialGuess(format!(
                    "frozen contact_reference = {a} must lie strictly between 0 and 1"
                )));
            }
            u[layout.contact_reference()] = a;
        }
        if self.cache.as_ref().is_none_or(|c| c.layout != layout) {
            let pattern = HessianPattern::new(&mesh);
            let ldlt = Ldlt::analyze(&pattern)?;
            self.analyses += 1;
            self.cache = Some(Cache {
                layout,
                pattern,
                ldlt,
            });
        }
        let mut run = Run {
            settings: &self.settings,
            problem: &problem,
            cache: self.cache.as_mut().expect("cache set"),
            last_delta: &mut self.last_delta,
            t0,
        };
        let mut sol = run.newton(mesh, u, p);
        sol.iterations += sequence_iterations;
        sol.continuation = coarse_continuation;
        sol.elapsed = t0.elapsed();
        Ok(sol)
    }
}

/// Factor W and return w = W^-1 g, s = g^T w and the inertia of the bordered
/// matrix [W, -g; -g^T, 0]: Sylvester's law gives inertia(W) plus that of the
/// Schur complement -s. None if W has a zero pivot.
fn bordered_inertia(
    ldlt: &mut Ldlt,
    pat: &HessianPattern,
    w_values: &[f64],
    g: &[f64],
) -> Option<(Vec<f64>, f64, Inertia)> {
    let mut inertia = ldlt.factor(pat, w_values).ok()?;
    let mut w = g.to_vec();
    ldlt.solve(&mut w);
    let s: f64 = w.iter().zip(g).map(|(a, b)| a * b).sum();
    if s > 0.0 {
        inertia.negative += 1;
    } else if s < 0.0 {
        inertia.positive += 1;
    } else {
        inertia.zero += 1;
    }
    Some((w, s, inertia))
}

/// Whether the constitutive total tensions at the triple point,
/// T^m + gamma_sl + gamma_sv and T^m + 2 gamma_sv, and the liquid's 1 can
/// form Neumann's triangle.
fn neumann_closes(sol: &Solution) -> bool {
    let tp = crate::triple_point::analyze(sol);
    let t_wm = tp.t_m_wet + sol.scene.gamma_wet();
    let t_dm = tp.t_m_dry + sol.scene.gamma_dry();
    elastocap_model::neumann::closure_cosines(t_wm, t_dm).is_some()
}

struct Run<'a> {
    settings: &'a Settings,
    problem: &'a Problem,
    cache: &'a mut Cache,
    last_delta: &'a mut f64,
    t0: Instant,
}

/// Everything evaluated at one iterate.
struct Point {
    p: f64,
    e: Assembly,
    v: Assembly,
    grad_l: Vec<f64>,
    w: Vec<f64>,
    residual: f64,
}

impl Run<'_> {
    fn frozen_index(&self) -> Option<usize> {
        self.settings
            .frozen_contact_reference
            .map(|_| self.cache.layout.contact_reference())
    }

    fn evaluate(&self, mesh: &Mesh, u: &[f64], p: f64) -> Point {
        let pat = &self.cache.pattern;
        let e = self.problem.energy(mesh, u, pat, Order::Full);
        let mut v = self.problem.liquid_volume(mesh, u, pat, Order::Full);
        let mut grad_l: Vec<f64> = e.grad.iter().zip(&v.grad).map(|(a, b)| a - p * b).collect();
        let mut w: Vec<f64> = e.hess.iter().zip(&v.hess).map(|(a, b)| a - p * b).collect();
        if let Some(k) = self.frozen_index() {
            grad_l[k] = 0.0;
            v.grad[k] = 0.0;
            for col in 0..pat.n {
                for idx in pat.col_ptr[col]..pat.col_ptr[col + 1] {
                    let row = pat.row_idx[idx];
                    if row == k || col == k {
                        w[idx] = if row == col { 1.0 } else { 0.0 };
                    }
                }
            }
        }
        let gross = e
            .gross
            .iter()
            .zip(&v.gross)
            .map(|(a, b)| a + p.abs() * b)
            .fold(0.0f64, f64::max)
            .max(f64::MIN_POSITIVE);
        let force = grad_l.iter().fold(0.0f64, |m, x| m.max(x.abs())) / gross;
        let c = (v.value - self.problem.target_volume).abs() / self.problem.target_volume;
        Point {
            p,
            residual: force.max(c),
            e,
            v,
            grad_l,
            w,
        }
    }

    fn volume_value(&self, mesh: &Mesh, u: &[f64]) -> f64 {
        self.problem
            .liquid_volume(mesh, u, &self.cache.pattern, Order::Value)
            .value
    }

    fn energy_value(&self, mesh: &Mesh, u: &[f64]) -> f64 {
        self.problem
            .energy(mesh, u, &self.cache.pattern, Order::Value)
            .value
    }

    /// Move u along `dir` until V = V0 (secant iterations on the scalar step).
    fn project_volume(&self, mesh: &Mesh, u: &mut [f64], dir: &[f64], slope: f64) -> bool {
        let v0 = self.problem.target_volume;
        let tol = 1e-13 * v0.max(1e-300);
        let base = u.to_vec();
        let at = |t: f64, out: &mut [f64]| {
            for k in 0..out.len() {
                out[k] = base[k] + t * dir[k];
            }
        };
        let mut f0 = self.volume_value(mesh, u) - v0;
        if f0.abs() <= tol {
            return true;
        }
        if slope == 0.0 || !slope.is_finite() {
            return false;
        }
        let (mut t0, mut t1) = (0.0, -f0 / slope);
        for _ in 0..40 {
            at(t1, u);
            if !valid(mesh, u) {
                return false;
            }
            let f1 = self.volume_value(mesh, u) - v0;
            if f1.abs() <= tol {
                return true;
            }
            let denom = f1 - f0;
            if denom == 0.0 {
                return f1.abs() <= 1e2 * tol;
            }
            let t2 = t1 - f1 * (t1 - t0) / denom;
            t0 = t1;
            f0 = f1;
            t1 = t2;
        }
        false
    }

    /// Factor W + delta I with delta >= 0 chosen so the KKT inertia is right.
    /// Returns (delta, solution w = (W + delta I)^-1 g, s = g^T w, inertia of K at delta).
    fn factor(&mut self, pt: &Point) -> Result<(f64, Vec<f64>, f64, Inertia), Status> {
        let pat = &self.cache.pattern;
        let n = pat.n;
        let mean_diag = pat.diag.iter().map(|&d| pt.w[d].abs()).sum::<f64>() / n as f64;
        let scale = mean_diag.max(1e-12);
        let mut delta = 0.0;
        let mut tries = 0;
        loop {
            let mut vals = pt.w.clone();
            if delta > 0.0 {
                for &d in &pat.diag {
                    vals[d] += delta;
                }
            }
            if let Some((w, s, inertia)) =
                bordered_inertia(&mut self.cache.ldlt, pat, &vals, &pt.v.grad)
            {
                let right = inertia.negative == 1 && inertia.zero == 0 && s.is_finite();
                if right || !self.settings.inertia_correction {
                    if delta > 0.0 {
                        *self.last_delta = delta;
                    } else if right {
                        *self.last_delta = 0.0;
                    }
                    return Ok((delta, w, s, inertia));
                }
            } else if !self.settings.inertia_correction {
                return Err(Status::InertiaCorrectionFailed);
            }
            tries += 1;
            if tries > 60 {
                return Err(Status::InertiaCorrectionFailed);
            }
            delta = if delta == 0.0 {
                if *self.last_delta > 0.0 {
                    (*self.last_delta / 3.0).max(1e-20 * scale)
                } else {
                    DELTA_FIRST * scale
                }
            } else if *self.last_delta == 0.0 {
                delta * 100.0
            } else {
                delta * 8.0
            };
            if delta > DELTA_MAX * scale {
                return Err(Status::InertiaCorrectionFailed);
            }
        }
    }

    /// Inertia of the unshifted KKT matrix at a point.
    fn kkt_inertia(&mut self, pt: &Point) -> Option<Inertia> {
        bordered_inertia(&mut self.cache.ldlt, &self.cache.pattern, &pt.w, &pt.v.grad).map(|x| x.2)
    }

    fn newton(&mut self, mut mesh: Mesh, mut u: Vec<f64>, mut p: f64) -> Solution {
        let mut history = Vec::new();
        let mut reguides = 0usize;
        let status;
        let mut iterations = 0;
        // start on the constraint
        {
            let v = self
                .problem
                .liquid_volume(&mesh, &u, &self.cache.pattern, Order::Full);
            let slope: f64 = v.grad.iter().map(|g| g * g).sum();
            let dir = v.grad.clone();
            let mut trial = u.clone();
            if self.project_volume(&mesh, &mut trial, &dir, slope) {
                u = trial;
            }
        }
        let mut pt = self.evaluate(&mesh, &u, p);
        loop {
            if pt.residual <= self.settings.tolerance {
                // converged on this guide; re-guide the drop if its elements drifted apart
                if reguides < self.settings.max_reguides
                    && drop_spacing_spread(&mesh, &u) > self.settings.spacing_tolerance
                {
                    self.reguide(&mut mesh, &mut u);
                    reguides += 1;
                    pt = self.evaluate(&mesh, &u, p);
                    history.push(IterationRecord {
                        kkt_residual: pt.residual,
                        energy: pt.e.value,
                        delta: 0.0,
                        step: 0.0,
                        reguided: true,
                        spacing_spread: 0.0,
                    });
                    continue;
                }
                status = Status::Converged;
                break;
            }
            if iterations >= self.settings.max_iterations {
                status = Status::MaxIterations;
                break;
            }
            if self.t0.elapsed() > self.settings.time_limit {
                status = Status::TimeLimit;
                break;
            }
            iterations += 1;
            let (delta, w, s, _inertia) = match self.factor(&pt) {
                Ok(f) => f,
                Err(st) => {
                    status = st;
                    break;
                }
            };
            // step: dx = u1 + dp w, u1 = -(W + delta I)^-1 grad L
            let mut u1: Vec<f64> = pt.grad_l.iter().map(|g| -g).collect();
            self.cache.ldlt.solve(&mut u1);
            let c = pt.v.value - self.problem.target_volume;
            let gu1: f64 = pt.v.grad.iter().zip(&u1).map(|(a, b)| a * b).sum();
            let dp = if s != 0.0 { (-c - gu1) / s } else { 0.0 };
            let dx: Vec<f64> = u1.iter().zip(&w).map(|(a, b)| a + dp * b).collect();
            match self.line_search(&mesh, &u, &pt, &dx, &w, s, delta) {
                Some((u_new, alpha)) => {
                    u = u_new;
                    p += alpha * dp;
                    pt = self.evaluate(&mesh, &u, p);
                    let mut reguided = false;
                    let spread = drop_spacing_spread(&mesh, &u);
                    if spread > 0.5 && reguides < 4 * self.settings.max_reguides {
                        self.reguide(&mut mesh, &mut u);
                        reguides += 1;
                        reguided = true;
                        pt = self.evaluate(&mesh, &u, p);
                    }
                    history.push(IterationRecord {
                        kkt_residual: pt.residual,
                        energy: pt.e.value,
                        delta,
                        step: alpha,
                        reguided,
                        spacing_spread: spread,
                    });
                }
                None => {
                    if reguides < 4 * self.settings.max_reguides {
                        self.reguide(&mut mesh, &mut u);
                        reguides += 1;
                        pt = self.evaluate(&mesh, &u, p);
                        history.push(IterationRecord {
                            kkt_residual: pt.residual,
                            energy: pt.e.value,
                            delta,
                            step: 0.0,
                            reguided: true,
                            spacing_spread: 0.0,
                        });
                        if history.len() >= 3
                            && history[history.len() - 3..].iter().all(|h| h.step == 0.0)
                        {
                            status = Status::LineSearchFailed;
                            break;
                        }
                        continue;
                    }
                    status = Status::LineSearchFailed;
                    break;
                }
            }
        }
        let kkt_inertia = self.kkt_inertia(&pt).unwrap_or(Inertia {
            positive: 0,
            negative: 0,
            zero: self.cache.pattern.n + 1,
        });
        let stable = kkt_inertia.negative == 1 && kkt_inertia.zero == 0;
        Solution {
            scene: self.problem.scene.clone(),
            energy: pt.e.value,
            kkt_residual: pt.residual,
            mesh,
            u,
            p,
            status,
            iterations,
            kkt_inertia,
            stable,
            reguides,
            history,
            frozen_contact_reference: self.settings.frozen_contact_reference,
            effects: self.problem.effects(),
            elapsed: Duration::ZERO,
            continuation: None,
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn line_search(
        &self,
        mesh: &Mesh,
        u: &[f64],
        pt: &Point,
        dx: &[f64],
        w: &[f64],
        s: f64,
        delta: f64,
    ) -> Option<(Vec<f64>, f64)> {
        // trial points are projected onto V = V0; when the current point is not
        // (a warm start at a new volume), compare with its first-order
        // projection E - p (V - V0)
        let c = pt.v.value - self.problem.target_volume;
        let phi0 = pt.e.value - pt.p * c;
        let dphi: f64 = pt.grad_l.iter().zip(dx).map(|(a, b)| a * b).sum();
        let local = delta == 0.0 && pt.residual < 1e-6;
        let plain = !self.settings.inertia_correction;
        let mut alpha = 1.0;
        for _ in 0..50 {
            let mut trial: Vec<f64> = u.iter().zip(dx).map(|(a, b)| a + alpha * b).collect();
            let turn = if plain { -1.0 } else { MAX_TURN_COS };
            if valid_with(mesh, &trial, turn) {
                if plain {
                    return Some((trial, alpha));
                }
                if self.project_volume(mesh, &mut trial, w, s) {
                    let e = self.energy_value(mesh, &trial);
                    if e.is_finite() && (local || e <= phi0 + 1e-4 * alpha * dphi.min(0.0)) {
                        return Some((trial, alpha));
                    }
                }
            }
            alpha *= 0.5;
            if alpha < 1e-12 {
                break;
            }
        }
        None
    }

    /// New drop guide through the current drop nodes, at equal arc length;
    /// offsets reset to zero (the shape is kept, nodes are redistributed).
    fn reguide(&self, mesh: &mut Mesh, u: &mut [f64]) {
        let l = mesh.layout;
        let curves = mesh.curves(u);
        let guide = DropGuide::equal_arc_length(&curves.drop, l.n_drop);
        mesh.set_guide(guide);
        for i in 1..l.n_drop {
            u[l.h(i)] = 0.0;
        }
        let v = self
            .problem
            .liquid_volume(mesh, u, &self.cache.pattern, Order::Full);
        let slope: f64 = v.grad.iter().map(|g| g * g).sum();
        let dir = v.grad.clone();
        let mut trial = u.to_vec();
        if self.project_volume(mesh, &mut trial, &dir, slope) {
            u.copy_from_slice(&trial);
        }
    }
}
