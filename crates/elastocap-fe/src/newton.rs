//! Newton's method on the KKT system of min H_T subject to V = V0.
//!
//! With L = E - p (V - V0), each iteration solves the bordered system
//!   [ W   -g ] [dx]   [ -(grad E - p g) ]
//!   [ -g^T 0 ] [dp] = [  V - V0         ],   W = Hess E - p Hess V, g = grad V,
//! by block elimination with one sparse LDL^T of W (faer, symbolic
//! factorization reused). Inertia control: at a constrained minimum the KKT
//! matrix has exactly one negative eigenvalue (Sylvester:
//! n_neg(K) = n_neg(W) + [g^T W^-1 g > 0]); while it has not, W is shifted
//! by delta D as interior-point codes do (D: each block of unknowns' mean
//! |diagonal|, so the drop is damped like the membrane). Globalization: iterates are kept
//! on the constraint V = V0 (a scalar projection along W^-1 g), and an
//! Armijo backtracking on E, with a mesh-validity check, accepts steps.

use std::time::Instant;

use crate::assembly::{Assembly, HessianPattern, Order};
use crate::linear::{Inertia, Ldlt, LinearError};
use crate::mesh::{Layout, Mesh};
use crate::mesh_quality::{Checker, MAX_TURN_COS};
use crate::problem::Problem;
use crate::settings::Settings;
use std::sync::Arc;
use std::time::Duration;

use crate::budget::Clock;
pub(crate) use crate::solution::Correction;
use crate::solution::{Info, IterationRecord, Solution, State, Status};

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
    /// at a converged state: one more Newton correction
    pub correction: Option<Correction>,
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
    u: Vec<f64>,
    p: f64,
) -> Outcome {
    newton_from(settings, problem, cache, limits, frozen, mesh, u, p, false)
}

/// [`newton`] from a warm start: a converged state of a nearby problem.
#[allow(clippy::too_many_arguments)]
pub(crate) fn newton_from(
    settings: &Settings,
    problem: &Problem,
    cache: &mut Cache,
    limits: Limits,
    frozen: Option<f64>,
    mesh: Mesh,
    mut u: Vec<f64>,
    p: f64,
    warm: bool,
) -> Outcome {
    if let Some(a) = frozen {
        relabel(&mesh.layout, &mut u, a);
    }
    let mut run = Run {
        settings,
        problem,
        cache,
        limits,
        frozen: frozen.is_some(),
        warm,
    };
    run.newton(mesh, u, p)
}

/// Move the contact line's label to `a` with the membrane nodes where they
/// are: their labels (unknowns of their own) are stretched with it, the wet
/// ones in [0, A] and the dry ones in [A, 1], so that no element inverts in R
/// when a frozen-A member starts from a state of another A. On a rigid
/// plane `a` is the contact radius r_T: the plane's nodes, dragged by
/// their guides with the triple point, and their labels move with it.
fn relabel(l: &Layout, u: &mut [f64], a: f64) {
    let k = l.contact_reference();
    if l.rigid {
        u[k] = u[l.r_t()];
        u[l.r_t()] = a;
    }
    let old = u[k];
    if old > 0.0 && old < 1.0 && old != a {
        for i in 1..l.n_wet {
            u[l.wet_ref(i)] *= a / old;
        }
        for j in 1..l.n_dry {
            let r = u[l.dry_ref(j)];
            u[l.dry_ref(j)] = 1.0 - (1.0 - r) * (1.0 - a) / (1.0 - old);
        }
    }
    u[k] = a;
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
    warm: bool,
}

/// Everything evaluated at one iterate.
pub(crate) struct Point {
    pub p: f64,
    /// E (its Hessian is not kept: W is)
    pub e: Assembly,
    /// V with its gradient (no Hessian)
    pub v: Assembly,
    pub grad_l: Vec<f64>,
    /// W = Hess E - p Hess V (empty until assembled: [`Point::full`])
    pub w: Vec<f64>,
    /// scaled KKT residual, block by block ([`scaled_residual`]), and
    /// |V - V0| / V0
    pub residual: f64,
    /// the Hessian W is assembled at this iterate
    pub full: bool,
    /// the rounding floor of `residual` ([`rounding_floor`]), from the last
    /// assembled W
    pub floor: f64,
    /// scratch of [`rounding_floor`] (the Newton loop allocates nothing)
    dg: Vec<f64>,
}

impl Point {
    fn empty(pat: &HessianPattern) -> Point {
        Point {
            p: 0.0,
            e: Assembly::new(pat, Order::Value),
            v: Assembly::new(pat, Order::Value),
            grad_l: Vec::new(),
            w: Vec::new(),
            residual: f64::INFINITY,
            full: false,
            floor: 0.0,
            dg: Vec::new(),
        }
    }

    /// Fill in the KKT quantities at (u, p); `order` Full also assembles W.
    #[allow(clippy::too_many_arguments)]
    fn fill(
        &mut self,
        problem: &Problem,
        pat: &HessianPattern,
        mesh: &Mesh,
        u: &[f64],
        p: f64,
        frozen: Option<usize>,
        order: Order,
    ) {
        // E and V with their gradients, and W = Hess E - p Hess V (in
        // e.hess), in one pass
        self.e.reset(pat, order);
        let v_order = if order == Order::Full {
            Order::Gradient
        } else {
            order
        };
        self.v.reset(pat, v_order);
        crate::energy::add_lagrangian(
            problem.terms(),
            problem.volume_term(),
            p,
            mesh,
            u,
            pat,
            &mut self.e,
            &mut self.v,
        );
        self.p = p;
        self.grad_l.clear();
        self.grad_l
            .extend(self.e.grad.iter().zip(&self.v.grad).map(|(a, b)| a - p * b));
        self.full = order == Order::Full;
        self.w.clear();
        if self.full {
            std::mem::swap(&mut self.w, &mut self.e.hess);
        }
        if let Some(k) = frozen {
            self.grad_l[k] = 0.0;
            self.v.grad[k] = 0.0;
            if self.full {
                for col in 0..pat.n {
                    for idx in pat.col(col) {
                        let row = pat.row_idx[idx] as usize;
                        if row == k || col == k {
                            self.w[idx] = if row == col { 1.0 } else { 0.0 };
                        }
                    }
                }
            }
        }
        self.residual = scaled_residual(
            &mesh.layout,
            &self.grad_l,
            &self.e.gross,
            &self.v.gross,
            p,
            (self.v.value - problem.target_volume).abs() / problem.target_volume,
        );
        if self.full {
            let (e, v) = (&self.e.gross, &self.v.gross);
            self.floor = rounding_floor(&mesh.layout, pat, &self.w, u, e, v, p, &mut self.dg);
        }
    }
}

/// The scaled KKT residual's rounding floor at a state: the change of
/// grad L when every unknown moves by one unit in the last place of
/// max(|u_j|, r_T) (the node positions are known to that, and their
/// elements' forces with them), |W| times that perturbation, measured block
/// by block as [`scaled_residual`] measures grad L. It grows as eps N
/// (forces ~ T r, their rounding ~ T r eps / h): at 1e6 elements the
/// residual stagnates at 1.7e-10 to 2.4e-10, above the default tolerance
/// 1e-10, while at 400 elements the floor is near 1e-13.
#[allow(clippy::too_many_arguments)]
pub(crate) fn rounding_floor(
    layout: &Layout,
    pat: &HessianPattern,
    w: &[f64],
    u: &[f64],
    gross_e: &[f64],
    gross_v: &[f64],
    p: f64,
    dg: &mut Vec<f64>,
) -> f64 {
    let n = pat.n.min(u.len());
    let ell = u.get(layout.r_t()).map_or(1.0, |x| x.abs());
    let scale = |j: usize| f64::EPSILON * u[j].abs().max(ell);
    dg.clear();
    dg.resize(n, 0.0);
    for col in 0..n {
        for idx in pat.col(col) {
            let row = pat.row_idx[idx] as usize;
            let a = w[idx].abs();
            dg[row] += a * scale(col);
            if row != col {
                dg[col] += a * scale(row);
            }
        }
    }
    let gross = |k: usize| gross_e[k] + p.abs() * gross_v[k];
    let largest = (0..n)
        .map(gross)
        .fold(0.0f64, f64::max)
        .max(f64::MIN_POSITIVE);
    let guard = GROSS_GUARD * largest;
    blocks(layout)
        .into_iter()
        .map(|b| {
            let b = b.start.min(n)..b.end.min(n);
            let r = b.clone().map(|k| dg[k]).fold(0.0f64, f64::max);
            let g = b.map(gross).fold(0.0f64, f64::max);
            r / (g + guard)
        })
        .fold(0.0f64, f64::max)
}

/// Below this fraction of the largest gross force a block's own gross force
/// no longer scales its residual (a guard against 0 / 0 only).
const GROSS_GUARD: f64 = 1e-14;

/// A residual within this multiple of its rounding floor ([`rounding_floor`])
/// that a full Newton step did not halve is converged: no step can reduce
/// it further (the floor overestimates the stagnation by 1.3-3x: 1.7e-10 to
/// 2.4e-10 against 3.0e-10 at 1e6 elements, 9e-15 against 3e-14 at 100).
const STALL_FLOOR: f64 = 2.0;

/// The rounding of a summed energy, in units of eps |E| sqrt(elements):
/// below it a line search's energy test cannot tell a decrease from an
/// increase (measured: a Young 178 deg pendent drop on a membrane at T0
/// 1e6, E = 1.6e6, scattered by 7 units of the last place at 100
/// elements while Newton's predicted decrease was 1e-10 to 1e-12).
const ENERGY_NOISE: f64 = 16.0;

/// The blocks of unknowns whose residuals are scaled apart: the drop's
/// offsets, the triple point, the membrane's nodes, and A. On a rigid
/// plane there is one block: the drop is the only physics (the plane's few
/// unknowns carry none, their forces are rounding).
/// (An array, empty ranges for a rigid plane: the Newton loop allocates
/// nothing.)
fn blocks(layout: &Layout) -> [std::ops::Range<usize>; 4] {
    let n = layout.n_unknowns();
    if layout.rigid {
        return [0..n, n..n, n..n, n..n];
    }
    // the order of `Layout`: drop offsets, the wet centre's z and the
    // membrane nodes, the triple point, A
    let drop = layout.z_centre();
    let tp = layout.r_t();
    let a = layout.contact_reference();
    [0..drop, tp..tp + 2, drop..tp, a..a + 1]
}

/// Blocks whose mean |diagonal| lies within this factor of the drop's are
/// shifted uniformly ([`block_weights`]): a like shift damps them alike.
const SHIFT_CONTRAST: f64 = 1e3;

/// The inertia shift's weight of each unknown into `out`: its block's mean
/// |diagonal| of W ([`blocks`]; at least the drop's) over the whole's
/// `mean`, so that the shift damps every block alike; 1 everywhere when
/// no block is more than [`SHIFT_CONTRAST`] stiffer than the drop. With one uniform
/// delta I (1e-4 of the mean |diagonal| first, the membrane's at T0 1e6)
/// the drop's unknowns, whose stiffness lies 1e6 lower, did not move:
/// warm starts of a Young 178 deg pendent drop failed their line searches
/// at residuals of 7e-3, its walks crept, and the solve ran out of time.
fn block_weights(layout: &Layout, pat: &HessianPattern, w: &[f64], mean: f64, out: &mut Vec<f64>) {
    let n = pat.n;
    out.clear();
    out.resize(n, 1.0);
    let mean_of = |b: &std::ops::Range<usize>| {
        b.clone()
            .map(|k| w[pat.diag[k] as usize].abs())
            .sum::<f64>()
            / b.len().max(1) as f64
    };
    let bs = blocks(layout).map(|b| b.start.min(n)..b.end.min(n));
    // no block is shifted less than the drop's (the triple point's and A's
    // few unknowns may have a vanishing diagonal)
    let drop = mean_of(&bs[0]);
    let stiffest = bs.iter().map(&mean_of).fold(0.0f64, f64::max);
    // blocks of like stiffness keep the uniform shift
    if !(stiffest > SHIFT_CONTRAST * drop) {
        return;
    }
    for b in bs {
        if b.is_empty() {
            continue;
        }
        let weight = (mean_of(&b).max(drop) / mean).max(1e-12);
        out[b].iter_mut().for_each(|x| *x = weight);
    }
}

/// The scaled KKT residual: over the blocks B of unknowns (the drop, the
/// triple point, the membrane, A), max_{k in B} |dL/du_k| / max_{k in B}
/// gross_k, gross_k = sum of the magnitudes of the element contributions to
/// component k of grad E + |p| grad V (the forces that cancel there), and
/// the relative volume error `dv`. Each block is measured against its own
/// forces, not the largest in the system: at T0 = 1e6 the membrane's forces
/// would hide the drop's residual, near compression the drop's would hide
/// that of the A equation (forces ~ T0^m). Within a block the largest
/// force sets the scale: a single component's own gross force can lie far
/// below the rounding its neighbours' forces leave in it (the z equation of
/// a flat, stiff dry membrane). docs/theory.md §4.
pub(crate) fn scaled_residual(
    layout: &Layout,
    grad_l: &[f64],
    gross_e: &[f64],
    gross_v: &[f64],
    p: f64,
    dv: f64,
) -> f64 {
    let gross = |k: usize| gross_e[k] + p.abs() * gross_v[k];
    let n = grad_l.len();
    let largest = (0..n)
        .map(gross)
        .fold(0.0f64, f64::max)
        .max(f64::MIN_POSITIVE);
    let guard = GROSS_GUARD * largest;
    let force = blocks(layout)
        .into_iter()
        .map(|b| {
            let b = b.start.min(n)..b.end.min(n);
            let r = b.clone().map(|k| grad_l[k].abs()).fold(0.0f64, f64::max);
            let g = b.map(gross).fold(0.0f64, f64::max);
            r / (g + guard)
        })
        .fold(0.0f64, f64::max);
    force.max(dv)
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
    let mut pt = Point::empty(pat);
    pt.fill(problem, pat, mesh, u, p, frozen, Order::Full);
    pt
}

/// Buffers of one Newton run, reused by every iteration (no allocation in
/// the loop once they have their size).
struct Work {
    pt: Point,
    /// w = (W + delta D)^-1 g
    wg: Vec<f64>,
    dx: Vec<f64>,
    trial: Vec<f64>,
    base: Vec<f64>,
    /// the inertia shift's weights ([`block_weights`])
    weights: Vec<f64>,
    check: Checker,
}

/// The state of one Newton run between its iterations.
struct Iterate {
    mesh: Mesh,
    u: Vec<f64>,
    p: f64,
    history: Vec<IterationRecord>,
    reguides: usize,
    iterations: usize,
    /// the unshifted inertia of the last factorization, and the residual
    /// it was taken at
    last_inertia: Option<(Inertia, f64)>,
    /// the residual before the last full unshifted step (None after any other)
    stalled_residual: Option<f64>,
}

/// The result of an inertia-controlled factorization.
struct Factored {
    delta: f64,
    s: f64,
    inertia: Inertia,
}

impl Run<'_> {
    fn frozen_index(&self) -> Option<usize> {
        self.frozen.then(|| self.cache.layout.pinned_unknown())
    }

    fn evaluate(&self, work: &mut Work, mesh: &Mesh, u: &[f64], p: f64, order: Order) {
        let frozen = self.frozen_index();
        work.pt
            .fill(self.problem, &self.cache.pattern, mesh, u, p, frozen, order);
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

    /// Move `u` along `dir` until V = V0 (secant iterations on the scalar
    /// step; the state's validity is checked by the caller).
    fn project_volume(
        &self,
        mesh: &Mesh,
        u: &mut [f64],
        base: &mut Vec<f64>,
        dir: &[f64],
        slope: f64,
    ) -> bool {
        let v0 = self.problem.target_volume;
        let tol = 1e-13 * v0.max(1e-300);
        base.clear();
        base.extend_from_slice(u);
        let mut f0 = self.volume_value(mesh, u) - v0;
        if f0.abs() <= tol {
            return true;
        }
        if slope == 0.0 || !slope.is_finite() {
            return false;
        }
        let (mut t0, mut t1) = (0.0, -f0 / slope);
        for _ in 0..40 {
            for k in 0..u.len() {
                u[k] = base[k] + t1 * dir[k];
            }
            let f1 = self.volume_value(mesh, u) - v0;
            if !f1.is_finite() {
                return false;
            }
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

    /// The start projected onto V = V0 along grad V.
    fn project_start(&self, work: &mut Work, mesh: &Mesh, u: &mut [f64]) {
        let mut v = self
            .problem
            .liquid_volume(mesh, u, &self.cache.pattern, Order::Gradient);
        // along the drop's offsets only: moving the triple point or a
        // membrane node without its label would strain the membrane (an
        // energy of order T0 the first steps would have to undo)
        let drop = mesh.layout.n_drop - 1;
        if v.grad[..drop].iter().any(|g| *g != 0.0) {
            v.grad[drop..].iter_mut().for_each(|g| *g = 0.0);
        }
        let slope: f64 = v.grad.iter().map(|g| g * g).sum();
        let dir = std::mem::take(&mut v.grad);
        work.trial.clear();
        work.trial.extend_from_slice(u);
        let mut base = std::mem::take(&mut work.base);
        let ok = self.project_volume(mesh, &mut work.trial, &mut base, &dir, slope)
            && work.check.valid_with(mesh, &work.trial, MAX_TURN_COS);
        work.base = base;
        if ok {
            u.copy_from_slice(&work.trial);
        }
    }

    /// Factor W + delta I with delta >= 0 chosen so the KKT inertia is
    /// right; leaves w = (W + delta I)^-1 g in `work.wg`.
    fn factor(&mut self, work: &mut Work) -> Result<Factored, Status> {
        let pat = &self.cache.pattern;
        let n = pat.n;
        let mean_diag = pat
            .diag
            .iter()
            .map(|&d| work.pt.w[d as usize].abs())
            .sum::<f64>()
            / n as f64;
        let scale = mean_diag.max(1e-12);
        let mut delta = 0.0;
        let mut weighted = false;
        let mut tries = 0;
        loop {
            // W + delta I in place (the shift is taken off again at once)
            // the shift of each unknown: delta times its block's weight
            // ([`block_weights`]; the drop's stiffness lies 1e6 below the
            // membrane's at T0 1e6, where one uniform shift froze the drop)
            if delta > 0.0 {
                if !weighted {
                    block_weights(
                        &self.cache.layout,
                        pat,
                        &work.pt.w,
                        scale,
                        &mut work.weights,
                    );
                    weighted = true;
                }
                for (&d, &q) in pat.diag.iter().zip(&work.weights) {
                    work.pt.w[d as usize] += delta * q;
                }
            }
            let f = bordered_inertia_into(
                &mut self.cache.ldlt,
                pat,
                &work.pt.w,
                &work.pt.v.grad,
                &mut work.wg,
            );
            if delta > 0.0 {
                for (&d, &q) in pat.diag.iter().zip(&work.weights) {
                    work.pt.w[d as usize] -= delta * q;
                }
            }
            if let Some((s, inertia)) = f {
                let right = inertia.negative == 1 && inertia.zero == 0 && s.is_finite();
                if right || !self.settings.inertia_correction() {
                    if delta > 0.0 {
                        self.cache.last_delta = delta;
                    } else if right {
                        self.cache.last_delta = 0.0;
                    }
                    return Ok(Factored { delta, s, inertia });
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

    /// Newton's method from (mesh, u, p): the start put on the constraint,
    /// then iterations until the state is converged on a guide it keeps,
    /// the budget is spent or a step fails; the returned state's inertia
    /// and one more correction (`outcome`).
    fn newton(&mut self, mesh: Mesh, mut u: Vec<f64>, p: f64) -> Outcome {
        // every buffer is sized here: the iterations allocate nothing
        let n = self.cache.pattern.n;
        let mut work = Work {
            pt: Point::empty(&self.cache.pattern),
            wg: vec![0.0; n],
            dx: vec![0.0; n],
            trial: Vec::with_capacity(n),
            base: Vec::with_capacity(n),
            weights: Vec::with_capacity(n),
            check: Checker::default(),
        };
        // start on the constraint, unless the start is a warm one (then the
        // first Newton step moves along the physical response W^-1 g to the
        // new volume, far better than a shift along grad V)
        if !self.warm {
            self.project_start(&mut work, &mesh, &mut u);
        }
        // the Hessian is assembled only when another iteration is needed
        self.evaluate(&mut work, &mesh, &u, p, Order::Full);
        let mut it = Iterate {
            history: Vec::with_capacity(self.limits.iterations.min(256) + 16),
            mesh,
            u,
            p,
            reguides: 0,
            iterations: 0,
            last_inertia: None,
            stalled_residual: None,
        };
        let status = loop {
            if self.at_tolerance(&work, &mut it) {
                if self.reguide_at_convergence(&mut work, &mut it) {
                    continue;
                }
                break Status::Converged;
            }
            if let Some(st) = self.out_of_budget(&it) {
                break st;
            }
            if let Err(st) = self.iteration(&mut work, &mut it) {
                break st;
            }
        };
        self.outcome(work, it, status)
    }

    /// Converged on this guide: at the tolerance, at the residual's
    /// rounding floor, or stalled near it (a full step that did not halve
    /// it there).
    fn at_tolerance(&self, work: &Work, it: &mut Iterate) -> bool {
        let r = work.pt.residual;
        let stalled = it
            .stalled_residual
            .is_some_and(|prev| r <= STALL_FLOOR * work.pt.floor && r > 0.5 * prev);
        it.stalled_residual = None;
        r <= self.settings.tolerance() || r <= work.pt.floor || stalled
    }

    /// At convergence, re-guide the drop if its elements drifted apart
    /// (true: re-guided, iterate on).
    fn reguide_at_convergence(&mut self, work: &mut Work, it: &mut Iterate) -> bool {
        let drifted = it.reguides < self.settings.max_reguides()
            && work.check.spacing_spread(&it.mesh, &it.u) > self.settings.spacing_tolerance();
        if !drifted {
            return false;
        }
        // W is needed next either way: by the next iteration, or by the
        // inertia of the returned state (`last_inertia` is gone with the
        // old guide)
        self.reguide_and_evaluate(work, it, 0.0);
        true
    }

    /// Re-guide the drop, evaluate W at the new guide and record it as an
    /// iteration without a step (`delta`: the last factorization's shift).
    fn reguide_and_evaluate(&mut self, work: &mut Work, it: &mut Iterate, delta: f64) {
        self.reguide(work, &mut it.mesh, &mut it.u);
        it.reguides += 1;
        it.last_inertia = None;
        self.evaluate(work, &it.mesh, &it.u, it.p, Order::Full);
        it.history.push(IterationRecord {
            kkt_residual: work.pt.residual,
            energy: work.pt.e.value,
            delta,
            step: 0.0,
            reguided: true,
            spacing_spread: 0.0,
        });
    }

    /// The iteration limit or the deadline reached.
    fn out_of_budget(&self, it: &Iterate) -> Option<Status> {
        if it.iterations >= self.limits.iterations {
            Some(Status::MaxIterations)
        } else if Instant::now() > self.limits.deadline {
            Some(Status::TimeLimit)
        } else {
            None
        }
    }

    /// One Newton iteration: W factored with the inertia control, the
    /// step, its line search, and the state moved (or re-guided when no
    /// step is acceptable).
    fn iteration(&mut self, work: &mut Work, it: &mut Iterate) -> Result<(), Status> {
        it.iterations += 1;
        if !work.pt.full {
            self.evaluate(work, &it.mesh, &it.u, it.p, Order::Full);
        }
        let f = self.factor(work)?;
        it.last_inertia = (f.delta == 0.0).then_some((f.inertia, work.pt.residual));
        let dp = self.step(work, &f);
        // quadratic convergence: from a residual below 1e-4 the next one
        // is likely below the tolerance, and its Hessian not needed
        let next_order = if work.pt.residual < 1e-4 {
            Order::Gradient
        } else {
            Order::Full
        };
        let before = work.pt.residual;
        match self.line_search(work, &it.mesh, &it.u, it.p, dp, f.s, f.delta) {
            Some(alpha) => {
                self.accept(work, it, &f, alpha * dp, alpha, next_order, before);
                Ok(())
            }
            None => self.recover(work, it, &f),
        }
    }

    /// The bordered Newton step into `work.dx`: dx = u1 + dp w,
    /// u1 = -(W + delta I)^-1 grad L, w = (W + delta I)^-1 g; returns dp.
    fn step(&mut self, work: &mut Work, f: &Factored) -> f64 {
        for (a, g) in work.dx.iter_mut().zip(&work.pt.grad_l) {
            *a = -g;
        }
        self.cache.ldlt.solve(&mut work.dx);
        let c = work.pt.v.value - self.problem.target_volume;
        let gu1: f64 = work
            .pt
            .v
            .grad
            .iter()
            .zip(&work.dx)
            .map(|(a, b)| a * b)
            .sum();
        let dp = if f.s != 0.0 { (-c - gu1) / f.s } else { 0.0 };
        for (d, w) in work.dx.iter_mut().zip(&work.wg) {
            *d += dp * w;
        }
        dp
    }

    /// Move to the line search's point (`work.trial`, p + `dp`), evaluate
    /// it, and re-guide when its spacing went far off.
    #[allow(clippy::too_many_arguments)]
    fn accept(
        &mut self,
        work: &mut Work,
        it: &mut Iterate,
        f: &Factored,
        dp: f64,
        alpha: f64,
        order: Order,
        before: f64,
    ) {
        std::mem::swap(&mut it.u, &mut work.trial);
        it.p += dp;
        self.evaluate(work, &it.mesh, &it.u, it.p, order);
        let mut reguided = false;
        let spread = work.check.spacing_spread(&it.mesh, &it.u);
        if spread > 0.5 && it.reguides < 4 * self.settings.max_reguides() {
            self.reguide(work, &mut it.mesh, &mut it.u);
            it.reguides += 1;
            reguided = true;
            it.last_inertia = None;
            self.evaluate(work, &it.mesh, &it.u, it.p, Order::Full);
        }
        if alpha == 1.0 && f.delta == 0.0 && !reguided {
            it.stalled_residual = Some(before);
        }
        it.history.push(IterationRecord {
            kkt_residual: work.pt.residual,
            energy: work.pt.e.value,
            delta: f.delta,
            step: alpha,
            reguided,
            spacing_spread: spread,
        });
    }

    /// No acceptable step: re-guide and try again, until three re-guides
    /// in a row made no step or the re-guides are used up.
    fn recover(&mut self, work: &mut Work, it: &mut Iterate, f: &Factored) -> Result<(), Status> {
        if it.reguides >= 4 * self.settings.max_reguides() {
            return Err(Status::LineSearchFailed);
        }
        self.reguide_and_evaluate(work, it, f.delta);
        let h = &it.history;
        if h.len() >= 3 && h[h.len() - 3..].iter().all(|r| r.step == 0.0) {
            return Err(Status::LineSearchFailed);
        }
        Ok(())
    }

    /// The end of a run: the KKT inertia at the returned state and, when
    /// converged, one more Newton correction.
    fn outcome(&mut self, mut work: Work, it: Iterate, status: Status) -> Outcome {
        let n = self.cache.pattern.n;
        // the KKT inertia at the returned state: that of the last unshifted
        // factorization when it was taken one short Newton step before
        // (residual <= 1e-6: the states differ by the square of that), else
        // factored here
        let reuse = match it.last_inertia {
            Some((i, r)) if status == Status::Converged && r <= 1e-6 => Some(i),
            _ => None,
        };
        let kkt_inertia = match reuse {
            Some(i) => i,
            None => {
                if !work.pt.full {
                    self.evaluate(&mut work, &it.mesh, &it.u, it.p, Order::Full);
                }
                bordered_inertia_into(
                    &mut self.cache.ldlt,
                    &self.cache.pattern,
                    &work.pt.w,
                    &work.pt.v.grad,
                    &mut work.wg,
                )
                .map(|x| x.1)
                .unwrap_or(Inertia {
                    positive: 0,
                    negative: 0,
                    zero: n + 1,
                })
            }
        };
        let stable = kkt_inertia.negative == 1 && kkt_inertia.zero == 0;
        // the one more Newton correction the remaining residual drives,
        // with the factorization at hand (that of the inertia above: the
        // last unshifted one, one short step before, or this state's own)
        let correction = (status == Status::Converged)
            .then(|| self.correction(&mut work))
            .flatten();
        Outcome {
            correction,
            energy: work.pt.e.value,
            kkt_residual: work.pt.residual,
            mesh: it.mesh,
            u: it.u,
            p: it.p,
            status,
            iterations: it.iterations,
            kkt_inertia,
            stable,
            reguides: it.reguides,
            history: it.history,
        }
    }

    /// [`bordered_correction`] with the factorization in the cache.
    fn correction(&mut self, work: &mut Work) -> Option<Correction> {
        let c = work.pt.v.value - self.problem.target_volume;
        bordered_correction(&mut self.cache.ldlt, &work.pt.grad_l, &work.pt.v.grad, c)
    }

    /// A step along `work.dx` (halved until acceptable) into `work.trial`;
    /// returns its length alpha.
    #[allow(clippy::too_many_arguments)]
    fn line_search(
        &self,
        work: &mut Work,
        mesh: &Mesh,
        u: &[f64],
        p: f64,
        dp: f64,
        s: f64,
        delta: f64,
    ) -> Option<f64> {
        // trial points are projected onto V = V0; when the current point is not
        // (a warm start at a new volume), compare with its first-order
        // projection E - p (V - V0)
        let pt = &work.pt;
        let c = pt.v.value - self.problem.target_volume;
        let phi0 = pt.e.value - pt.p * c;
        let dphi: f64 = pt.grad_l.iter().zip(&work.dx).map(|(a, b)| a * b).sum();
        let local = delta == 0.0 && pt.residual < 1e-6;
        let residual = pt.residual;
        // the energy's rounding: a change below it (a tiny drop's on a
        // membrane of energy ~ pi T0) is no evidence either way
        let noise =
            ENERGY_NOISE * (mesh.layout.elements() as f64).sqrt() * f64::EPSILON * phi0.abs();
        let plain = !self.settings.inertia_correction();
        let turn = if plain { -1.0 } else { MAX_TURN_COS };
        let mut alpha = contact_step_cap(mesh, u, &work.dx);
        let mut base = std::mem::take(&mut work.base);
        let mut found = None;
        for _ in 0..50 {
            work.trial.clear();
            work.trial
                .extend(u.iter().zip(&work.dx).map(|(a, b)| a + alpha * b));
            if work.check.valid_with(mesh, &work.trial, turn) {
                if plain {
                    found = Some(alpha);
                    break;
                }
                if self.project_volume(mesh, &mut work.trial, &mut base, &work.wg, s)
                    && work.check.valid_with(mesh, &work.trial, turn)
                {
                    let e = self.energy_value(mesh, &work.trial);
                    if e.is_finite() && (local || e <= phi0 + 1e-4 * alpha * dphi.min(0.0)) {
                        found = Some(alpha);
                        break;
                    }
                    // a decrease the energy cannot resolve: the step is
                    // judged by the KKT residual it leaves instead
                    if e.is_finite() && e <= phi0 + noise && alpha * dphi.abs() <= noise {
                        let trial = std::mem::take(&mut work.trial);
                        self.evaluate(work, mesh, &trial, p + alpha * dp, Order::Gradient);
                        work.trial = trial;
                        if work.pt.residual <= (1.0 - 1e-4 * alpha) * residual {
                            found = Some(alpha);
                            break;
                        }
                    }
                }
            }
            alpha *= 0.5;
            if alpha < 1e-12 {
                break;
            }
        }
        work.base = base;
        found
    }

    /// New guides through the current nodes (`mesh::reguided`): the drop
    /// at equal arc length, the membrane nodes at their family labels;
    /// offsets reset to zero (the shape is kept, nodes are redistributed).
    fn reguide(&self, work: &mut Work, mesh: &mut Mesh, u: &mut [f64]) {
        let (m, v) = crate::mesh::reguided(mesh, u);
        *mesh = m;
        u.copy_from_slice(&v);
        self.project_start(work, mesh, u);
    }
}

/// One Newton correction (du, dp) = -K^-1 (grad L, c), c = V - V0, for the
/// bordered K = [W, -g; -g^T, 0] by block elimination with the factored W
/// in `ldlt`: du = u1 + dp W^-1 g, u1 = -W^-1 grad L,
/// dp = (-c - g^T u1) / (g^T W^-1 g). `None` without a factorization or
/// when g^T W^-1 g vanishes.
pub(crate) fn bordered_correction(
    ldlt: &mut Ldlt,
    grad_l: &[f64],
    g: &[f64],
    c: f64,
) -> Option<Correction> {
    if !ldlt.is_factored() {
        return None;
    }
    let mut w = g.to_vec();
    ldlt.solve(&mut w);
    let s: f64 = w.iter().zip(g).map(|(a, b)| a * b).sum();
    if !(s != 0.0 && s.is_finite()) {
        return None;
    }
    let mut du: Vec<f64> = grad_l.iter().map(|x| -x).collect();
    ldlt.solve(&mut du);
    let gu1: f64 = g.iter().zip(&du).map(|(a, b)| a * b).sum();
    let dp = (-c - gu1) / s;
    for (d, wk) in du.iter_mut().zip(&w) {
        *d += dp * wk;
    }
    (du.iter().all(|x| x.is_finite()) && dp.is_finite()).then_some(Correction { du, dp })
}

/// Largest relative change of the contact radius r_T and of its label A
/// one step may make. The contact line's motion is a soft mode (the
/// membrane's nodes and labels follow it at no strain), so a full Newton
/// step from a poor start can overshoot past the saddle between the
/// attached and the detached drop; capping it keeps the iteration in the
/// basin of the minimum.
const CONTACT_STEP: f64 = 0.3;

/// The step length (at most 1) that keeps r_T and A within [`CONTACT_STEP`]
/// of their current values.
fn contact_step_cap(mesh: &Mesh, u: &[f64], dx: &[f64]) -> f64 {
    let l = mesh.layout;
    [l.r_t(), l.contact_reference()]
        .iter()
        .map(|&k| {
            let d = dx[k].abs();
            if d > CONTACT_STEP * u[k].abs() {
                CONTACT_STEP * u[k].abs() / d
            } else {
                1.0
            }
        })
        .fold(1.0, f64::min)
}

/// [`bordered_inertia`] with `w` written into a given buffer: returns
/// (s, inertia).
fn bordered_inertia_into(
    ldlt: &mut Ldlt,
    pat: &HessianPattern,
    w_values: &[f64],
    g: &[f64],
    w: &mut Vec<f64>,
) -> Option<(f64, Inertia)> {
    let mut inertia = ldlt.factor(pat, w_values).ok()?;
    w.clear();
    w.extend_from_slice(g);
    ldlt.solve(w);
    let s: f64 = w.iter().zip(g).map(|(a, b)| a * b).sum();
    if s > 0.0 {
        inertia.negative += 1;
    } else if s < 0.0 {
        inertia.positive += 1;
    } else {
        inertia.zero += 1;
    }
    Some((s, inertia))
}

/// One Newton run within the clock's budget from a warm start.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_warm(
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
    let out = newton_from(settings, problem, cache, limits, frozen, mesh, u, p, true);
    clock.spend(out.iterations);
    out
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
    let state = State {
        problem,
        mesh: out.mesh,
        u: out.u,
        p: out.p,
        frozen_contact_reference: frozen,
    };
    let info = Info {
        iterations: out.iterations,
        kkt_residual: out.kkt_residual,
        kkt_inertia: out.kkt_inertia,
        stable: out.stable,
        energy: out.energy,
        reguides: out.reguides,
        history: out.history,
        elapsed: Duration::ZERO,
        continuation: None,
        correction: out.correction,
    };
    Solution::from_run(state, out.status, info)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The blocks follow `Layout`'s order: the drop's block holds the
    /// drop's offsets and nothing of the membrane (once the membrane's
    /// nodes moved before the triple point, the drop's residual was
    /// measured against the membrane's forces: issue 18's T0 = 1e5 folds).
    #[test]
    fn the_blocks_are_the_drop_the_triple_point_the_membrane_and_a() {
        let l = Layout {
            n_drop: 12,
            n_wet: 5,
            n_dry: 7,
            rigid: false,
        };
        let [drop, tp, membrane, a] = blocks(&l);
        assert_eq!(drop, l.h(1)..l.h(l.n_drop - 1) + 1);
        assert_eq!(tp, l.r_t()..l.z_t() + 1);
        assert_eq!(a, l.contact_reference()..l.n_unknowns());
        assert_eq!(membrane.start, l.z_centre());
        assert!(membrane.contains(&l.wet_h(1)) && membrane.contains(&l.dry_ref(l.n_dry - 1)));
        assert_eq!(membrane.end, l.r_t());
        let covered = drop.len() + tp.len() + membrane.len() + a.len();
        assert_eq!(covered, l.n_unknowns(), "every unknown in one block");
    }

    /// The inertia shift's weights: uniform where the blocks' stiffnesses
    /// are alike (T0 2), each block's own where the membrane is 1e6 times
    /// stiffer than the drop (T0 1e6, the Young 178 deg pendent drop of
    /// tests/extreme_grid.rs, whose shifted steps did not move the drop
    /// under one uniform shift).
    #[test]
    fn the_shift_is_weighted_per_block_only_at_a_strong_contrast() {
        let weights = |t0: f64| {
            let scene = elastocap_model::Scene::from_toml_str(&format!(
                "kind = \"pendent\"\n[drop]\nvolume = 1.3e-6\n[membrane]\npretension = {t0}\n\
                 [surface]\ngamma_sv = 0.5\nyoung_angle_deg = 178\n[gravity]\nomega2 = 10\n"
            ))
            .unwrap();
            let problem = Problem::new(&scene);
            let layout = crate::initial_guess::layout(&problem, 400);
            let family = crate::initial_guess::family(&problem, layout);
            let (mesh, u, p) =
                crate::initial_guess::spherical_cap(&problem, layout, family, None).unwrap();
            let pat = HessianPattern::new(&mesh);
            let pt = kkt_point(&problem, &pat, &mesh, &u, p, None);
            let mean = pat
                .diag
                .iter()
                .map(|&d| pt.w[d as usize].abs())
                .sum::<f64>()
                / pat.n as f64;
            let mut out = Vec::new();
            block_weights(&layout, &pat, &pt.w, mean, &mut out);
            let [drop, _, membrane, _] = blocks(&layout);
            (out[drop.start], out[membrane.start], out.len() == pat.n)
        };
        let (drop, membrane, sized) = weights(2.0);
        assert!(sized && drop == 1.0 && membrane == 1.0, "{drop} {membrane}");
        let (drop, membrane, sized) = weights(1e6);
        assert!(sized && drop < 1e-4 && membrane > 0.5, "{drop} {membrane}");
    }
}
