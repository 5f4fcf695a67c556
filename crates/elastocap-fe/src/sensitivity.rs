//! Sensitivities of a converged solution to a scene parameter, by implicit
//! differentiation of the KKT system: with F(u, p; lambda) = [grad E -
//! p grad V; V - V0] = 0 at the solution,
//!   [W  -g] [du/dl]   [-dF_u/dl   ]
//!   [g^T 0] [dp/dl] = [ dV0/dl     ],
//! solved by block elimination with one factorization of W at the
//! solution: du/dl = -W^-1 F_l + W^-1 g dp/dl, dp/dl = (V0' + g^T W^-1 F_l)
//! / (g^T W^-1 g). F_l = d(grad L)/dl by central differences in lambda (the
//! energy is linear in every parameter but the Young angle). The reported
//! quantities' derivatives follow by central differences of the report
//! along the tangent (u, p, lambda) +- eps (du, dp, 1).

use std::collections::BTreeMap;
use std::sync::Arc;

use elastocap_model::report::QUANTITIES;
use elastocap_model::Parameter;

use crate::assembly::{Assembly, Order};
use crate::energy::add_terms;
use crate::energy::EnergyTerm;
use crate::newton::{bordered_inertia, kkt_point, Cache};
use crate::problem::Problem;
use crate::solution::{Solution, SolveError};

/// The derivatives of a solution's reported quantities with respect to one
/// scene parameter (per unit of the parameter's own unit: degrees for the
/// Young angle).
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    pub parameter: Parameter,
    /// d q / d parameter, for every quantity of [`QUANTITIES`]
    pub derivatives: BTreeMap<String, f64>,
    /// d p / d parameter (the volume multiplier)
    pub pressure: f64,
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
    add_terms(problem.terms(), &sol.mesh, u, pat, &mut e);
    let mut v = Assembly::new(pat, Order::Gradient);
    problem.volume_term().add_to(&sol.mesh, u, pat, &mut v);
    let mut g: Vec<f64> = e.grad.iter().zip(&v.grad).map(|(a, b)| a - p * b).collect();
    if sol.frozen_contact_reference.is_some() {
        g[sol.mesh.layout.contact_reference()] = 0.0;
    }
    g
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
    let (pp, pm) = (at(value + eps)?, at(value - eps)?);
    let (gp, gm) = (
        gradient_l(&pp, cache, sol, &sol.u, sol.p),
        gradient_l(&pm, cache, sol, &sol.u, sol.p),
    );
    let f_l: Vec<f64> = gp
        .iter()
        .zip(&gm)
        .map(|(a, b)| (a - b) / (2.0 * eps))
        .collect();
    let v0_l = (pp.target_volume - pm.target_volume) / (2.0 * eps);
    let frozen = sol
        .frozen_contact_reference
        .map(|_| sol.mesh.layout.contact_reference());
    let pt = kkt_point(
        &sol.problem,
        &cache.pattern,
        &sol.mesh,
        &sol.u,
        sol.p,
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
    let shifted = |sign: f64, problem: Arc<Problem>| {
        let mut s = sol.clone();
        s.errors = None;
        s.extrapolated = false;
        s.problem = problem;
        for (x, d) in s.u.iter_mut().zip(&du) {
            *x += sign * h * d;
        }
        s.p += sign * h * dp;
        crate::report::report(&s)
    };
    let (hp, hm) = (at(value + h)?, at(value - h)?);
    let (rp, rm) = (shifted(1.0, hp), shifted(-1.0, hm));
    let mut derivatives = BTreeMap::new();
    for q in QUANTITIES {
        let d =
            (rp.quantity(q).unwrap_or(f64::NAN) - rm.quantity(q).unwrap_or(f64::NAN)) / (2.0 * h);
        derivatives.insert(q.to_string(), d);
    }
    Ok(Sensitivity {
        parameter,
        derivatives,
        pressure: dp,
    })
}
