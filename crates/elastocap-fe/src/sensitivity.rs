//! Sensitivities of a converged solution to a scene parameter, by implicit
//! differentiation of the KKT system: with F(u, p; lambda) = [grad E -
//! p grad V; V - V0] = 0 at the solution,
//!   [W  -g] [du/dl]   [-dF_u/dl   ]
//!   [g^T 0] [dp/dl] = [ dV0/dl     ],
//! solved by block elimination with one factorization of W at the
//! solution: du/dl = -W^-1 F_l + W^-1 g dp/dl, dp/dl = (V0' + g^T W^-1 F_l)
//! / (g^T W^-1 g). F_l = d(grad L)/dl by central differences in lambda (the
//! energy is linear in every parameter but the Young angle and a
//! Mooney–Rivlin membrane's alpha0 and T0, which reach W through the
//! pre-stretch lambda0 of (3.1); second order in the step for all). The reported
//! quantities' derivatives follow by central differences of the report
//! along the tangent (u, p, lambda) +- eps (du, dp, 1). At a bound of the
//! parameter (gamma_sv = 0, T0 = 2 gamma_sv) the differences are one-sided.

use std::collections::BTreeMap;
use std::sync::Arc;

use elastocap_model::{Parameter, Quantity};

use crate::assembly::{Assembly, Order};
use crate::energy::add_terms;
use crate::newton::{bordered_inertia, kkt_point, Cache};
use crate::problem::Problem;
use crate::solution::{Solution, SolveError};

/// The derivatives of a solution's reported quantities with respect to one
/// scene parameter (per unit of the parameter's own unit: degrees for the
/// Young angle).
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// the scene parameter differentiated against
    pub parameter: Parameter,
    /// d q / d parameter, for every quantity of [`Quantity::ESTIMATED`] (by name)
    pub derivatives: BTreeMap<String, f64>,
    /// d p / d parameter (the volume multiplier)
    pub pressure: f64,
    /// d u / d parameter, the primal unknowns' tangent (node positions:
    /// [`crate::curve_sensitivity`])
    pub du: Vec<f64>,
}

impl Sensitivity {
    /// The derivative of quantity `q` (NaN when unknown).
    pub fn of(&self, q: &str) -> f64 {
        self.derivatives.get(q).copied().unwrap_or(f64::NAN)
    }
}

/// grad L = grad E - p grad V of `problem` at (u, p) (frozen unknown zeroed).
fn gradient_l(problem: &Problem, cache: &Cache, sol: &Solution, u: &[f64], p: f64) -> Vec<f64> {
    let pat = &cache.pattern;
    let mut e = Assembly::new(pat, Order::Gradient);
    add_terms(problem.terms(), &sol.state.mesh, u, pat, &mut e);
    let mut v = Assembly::new(pat, Order::Gradient);
    problem
        .volume_term()
        .add_to(&sol.state.mesh, u, pat, &mut v);
    let mut g: Vec<f64> = e.grad.iter().zip(&v.grad).map(|(a, b)| a - p * b).collect();
    if sol.state.frozen_contact_reference.is_some() {
        g[sol.state.mesh.layout.pinned_unknown()] = 0.0;
    }
    g
}

/// Offsets (in steps) and weights of a second-order difference in the
/// parameter: central where the scene is valid on both sides, one-sided
/// (three points) at a bound such as gamma_sv = 0 or T0 = 2 gamma_sv.
fn stencil<T>(
    value: f64,
    step: f64,
    at: &impl Fn(f64) -> Result<T, SolveError>,
) -> (Vec<f64>, Vec<f64>) {
    if at(value - step).is_ok() && at(value + step).is_ok() {
        (vec![-1.0, 1.0], vec![-0.5, 0.5])
    } else if at(value + 2.0 * step).is_ok() {
        (vec![0.0, 1.0, 2.0], vec![-1.5, 2.0, -0.5])
    } else {
        (vec![-2.0, -1.0, 0.0], vec![0.5, -2.0, 1.5])
    }
}

/// The sensitivity of `sol` to `parameter`, with `cache` holding the
/// pattern and symbolic factorization of its layout.
pub(crate) fn sensitivity(
    sol: &Solution,
    parameter: Parameter,
    cache: &mut Cache,
) -> Result<Sensitivity, SolveError> {
    let scene = sol.scene();
    let value = scene.parameter(parameter).ok_or(SolveError::Request {
        field: "parameter",
        value: f64::NAN,
        allowed: "a parameter the scene has (its effect present)",
    })?;
    let eps = 1e-6 * value.abs().max(1e-3);
    let at = |l: f64| -> Result<Arc<Problem>, SolveError> {
        Ok(Arc::new(Problem::new(&scene.with(parameter, l)?)))
    };
    let (offsets, weights) = stencil(value, eps, &at);
    let mut f_l = vec![0.0; sol.state.u.len()];
    let mut v0_l = 0.0;
    for (&o, &w) in offsets.iter().zip(&weights) {
        let pr = at(value + o * eps)?;
        let g = gradient_l(&pr, cache, sol, &sol.state.u, sol.state.p);
        for (f, gi) in f_l.iter_mut().zip(&g) {
            *f += w * gi / eps;
        }
        v0_l += w * pr.target_volume / eps;
    }
    let frozen = sol
        .state
        .frozen_contact_reference
        .map(|_| sol.state.mesh.layout.pinned_unknown());
    let pt = kkt_point(
        &sol.state.problem,
        &cache.pattern,
        &sol.state.mesh,
        &sol.state.u,
        sol.state.p,
        frozen,
    );
    let (x1, s, _) = bordered_inertia(&mut cache.ldlt, &cache.pattern, &pt.w, &pt.v.grad)
        .ok_or(SolveError::Linear(crate::linear::LinearError::ZeroPivot(0)))?;
    let mut x2: Vec<f64> = f_l.clone();
    cache.ldlt.solve(&mut x2);
    let g_x2: f64 = pt.v.grad.iter().zip(&x2).map(|(a, b)| a * b).sum();
    let dp = (v0_l + g_x2) / s;
    let du: Vec<f64> = x1.iter().zip(&x2).map(|(a, b)| dp * a - b).collect();
    // the reported quantities along the tangent
    let h = 1e-4;
    let shifted = |o: f64, problem: Arc<Problem>| {
        let mut s = sol.clone();
        s.estimate = Default::default();
        s.state.problem = problem;
        for (x, d) in s.state.u.iter_mut().zip(&du) {
            *x += o * h * d;
        }
        s.state.p += o * h * dp;
        crate::report::report(&s)
    };
    let (offsets, weights) = stencil(value, h, &at);
    let mut derivatives: BTreeMap<String, f64> = Quantity::ESTIMATED
        .iter()
        .map(|q| (q.to_string(), 0.0))
        .collect();
    for (&o, &w) in offsets.iter().zip(&weights) {
        let rep = shifted(o, at(value + o * h)?);
        for q in Quantity::ESTIMATED {
            *derivatives.get_mut(q.name()).expect("inserted") += w * q.of(&rep) / h;
        }
    }
    Ok(Sensitivity {
        parameter,
        derivatives,
        pressure: dp,
        du,
    })
}
