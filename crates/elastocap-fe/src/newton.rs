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

use std::time::Instant;

use crate::assembly::{Assembly, HessianPattern, Order};
use crate::linear::{Inertia, Ldlt, LinearError};
use crate::mesh::{DropGuide, Layout, Mesh};
use crate::mesh_quality::{drop_spacing_spread, valid, valid_with, MAX_TURN_COS};
use crate::problem::Problem;
use crate::settings::Settings;
use std::sync::Arc;
use std::time::Duration;

use crate::budget::Clock;
use crate::solution::{IterationRecord, Solution, Status};

/// The sparsity pattern and symbolic factorization of one layout, reused
/// by every Newton iteration, inertia retry and warm start on it.
pub(crate) struct Cache {
    pub layout: Layout,
    pub pattern: HessianPattern,
    pub ldlt: Ldlt,
    /// the last inertia shift, relative start of the next search
    pub last_delta: f64,
}

impl Cache {
    pub fn new(mesh: &Mesh) -> Result<Cache, LinearError> {
        let pattern = HessianPattern::new(mesh);
        let ldlt = Ldlt::analyze(&pattern)?;
        Ok(Cache {
            layout: mesh.layout,
            pattern,
            ldlt,
            last_delta: 0.0,
        })
    }
}

/// The work one Newton run may do.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Limits {
    pub iterations: usize,
    pub deadline: Instant,
}

/// The end of one Newton run on one mesh layout.
#[derive(Debug, Clone)]
pub(crate) struct Outcome {
    pub mesh: Mesh,
    pub u: Vec<f64>,
    pub p: f64,
    pub status: Status,
    pub iterations: usize,
    pub kkt_residual: f64,
    pub kkt_inertia: Inertia,
    pub stable: bool,
    pub energy: f64,
    pub reguides: usize,
    pub history: Vec<IterationRecord>,
}

/// Smallest and largest shift tried by the inertia correction, relative to
/// the mean |diagonal| of W.
const DELTA_FIRST: f64 = 1e-4;
const DELTA_MAX: f64 = 1e12;

/// Newton's method from (mesh, u, p) on the cached layout; A is held at
/// `frozen` when given (a member of the force-only family of §4).
#[allow(clippy::too_many_arguments)]
pub(crate) fn newton(
    settings: &Settings,
    problem: &Problem,
    cache: &mut Cache,
    limits: Limits,
    frozen: Option<f64>,
    mesh: Mesh,
    mut u: Vec<f64>,
    p: f64,
) -> Outcome {
    if let Some(a) = frozen {
        u[mesh.layout.contact_reference()] = a;
    }
    let mut run = Run {
        settings,
        problem,
        cache,
        limits,
        frozen: frozen.is_some(),
    };
    run.newton(mesh, u, p)
}

/// Factor W and return w = W^-1 g, s = g^T w and the inertia of the bordered
/// matrix [W, -g; -g^T, 0]: Sylvester's law gives inertia(W) plus that of the
/// Schur complement -s. None if W has a zero pivot.
pub(crate) fn bordered_inertia(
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

struct Run<'a> {
    settings: &'a Settings,
    problem: &'a Problem,
    cache: &'a mut Cache,
    limits: Limits,
    frozen: bool,
}

/// Everything evaluated at one iterate.
pub(crate) struct Point {
    pub p: f64,
    pub e: Assembly,
    pub v: Assembly,
    pub grad_l: Vec<f64>,
    pub w: Vec<f64>,
    /// scaled KKT residual: max |dL/du_k| / max gross_k, and |V - V0| / V0
    pub residual: f64,
}

/// The KKT quantities at (u, p): E and V with gradients and Hessians,
/// grad L, W = Hess E - p Hess V and the scaled residual. A frozen unknown
/// `frozen` has its row and column replaced by the identity's.
pub(crate) fn kkt_point(
    problem: &Problem,
    pat: &HessianPattern,
    mesh: &Mesh,
    u: &[f64],
    p: f64,
    frozen: Option<usize>,
) -> Point {
    let e = problem.energy(mesh, u, pat, Order::Full);
    let mut v = problem.liquid_volume(mesh, u, pat, Order::Full);
    let mut grad_l: Vec<f64> = e.grad.iter().zip(&v.grad).map(|(a, b)| a - p * b).collect();
    let mut w: Vec<f64> = e.hess.iter().zip(&v.hess).map(|(a, b)| a - p * b).collect();
    if let Some(k) = frozen {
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
    let c = (v.value - problem.target_volume).abs() / problem.target_volume;
    Point {
        p,
        residual: force.max(c),
        e,
        v,
        grad_l,
        w,
    }
}

impl Run<'_> {
    fn frozen_index(&self) -> Option<usize> {
        self.frozen.then(|| self.cache.layout.contact_reference())
    }

    fn evaluate(&self, mesh: &Mesh, u: &[f64], p: f64) -> Point {
        kkt_point(
            self.problem,
            &self.cache.pattern,
            mesh,
            u,
            p,
            self.frozen_index(),
        )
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
                if right || !self.settings.inertia_correction() {
                    if delta > 0.0 {
                        self.cache.last_delta = delta;
                    } else if right {
                        self.cache.last_delta = 0.0;
                    }
                    return Ok((delta, w, s, inertia));
                }
            } else if !self.settings.inertia_correction() {
                return Err(Status::InertiaCorrectionFailed);
            }
            tries += 1;
            if tries > 60 {
                return Err(Status::InertiaCorrectionFailed);
            }
            delta = if delta == 0.0 {
                if self.cache.last_delta > 0.0 {
                    (self.cache.last_delta / 3.0).max(1e-20 * scale)
                } else {
                    DELTA_FIRST * scale
                }
            } else if self.cache.last_delta == 0.0 {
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

    fn newton(&mut self, mut mesh: Mesh, mut u: Vec<f64>, mut p: f64) -> Outcome {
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
            if pt.residual <= self.settings.tolerance() {
                // converged on this guide; re-guide the drop if its elements drifted apart
                if reguides < self.settings.max_reguides()
                    && drop_spacing_spread(&mesh, &u) > self.settings.spacing_tolerance()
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
            if iterations >= self.limits.iterations {
                status = Status::MaxIterations;
                break;
            }
            if Instant::now() > self.limits.deadline {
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
                    if spread > 0.5 && reguides < 4 * self.settings.max_reguides() {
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
                    if reguides < 4 * self.settings.max_reguides() {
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
        Outcome {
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
        let plain = !self.settings.inertia_correction();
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

/// One Newton run within the clock's budget.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run(
    settings: &Settings,
    problem: &Problem,
    cache: &mut Cache,
    clock: &Clock,
    frozen: Option<f64>,
    mesh: Mesh,
    u: Vec<f64>,
    p: f64,
) -> Outcome {
    let limits = Limits {
        iterations: settings.max_newton_iterations().min(clock.left()),
        deadline: clock.deadline,
    };
    let out = newton(settings, problem, cache, limits, frozen, mesh, u, p);
    clock.spend(out.iterations);
    out
}

/// A [`Solution`] from a Newton outcome.
pub(crate) fn solution(problem: Arc<Problem>, out: Outcome, frozen: Option<f64>) -> Solution {
    let finite = out
        .u
        .iter()
        .chain([&out.p, &out.energy, &out.kkt_residual])
        .all(|x| x.is_finite());
    let status = if finite { out.status } else { Status::Rejected };
    Solution {
        problem,
        mesh: out.mesh,
        u: out.u,
        p: out.p,
        status,
        reason: None,
        checks_failed: if finite {
            Vec::new()
        } else {
            vec![elastocap_model::CheckFailure {
                check: elastocap_model::Check::Finite,
                value: f64::NAN,
                allowed: 0.0,
            }]
        },
        iterations: out.iterations,
        kkt_residual: out.kkt_residual,
        kkt_inertia: out.kkt_inertia,
        stable: out.stable,
        energy: out.energy,
        reguides: out.reguides,
        history: out.history,
        frozen_contact_reference: frozen,
        elapsed: Duration::ZERO,
        continuation: None,
        errors: None,
        coarser: Vec::new(),
    }
}
