//! The algebraic error of a converged state: how far the remaining KKT
//! residual still moves each reported number. One more Newton correction
//! (du, dp) = -K^-1 (grad L, V - V0), with the factorization the Newton run
//! ended with, is the first-order distance to the exact discrete solution
//! (Newton converges quadratically: what is left after it is of the order
//! of its square). The change of a reported quantity under it is that
//! quantity's algebraic error — sharp, per quantity, and set by the state's
//! own conditioning (a norm bound |K^-1| |r| would be neither). To it is
//! added what rounding costs: the change of the quantity when every
//! unknown moves by a few units in its last place (positions known to
//! eps |x| make element lengths, and the stretches and tensions from them,
//! uncertain by eps |x| / h), and a few units in the last place of the
//! quantity itself. The sum is the floor of every error estimate
//! (`estimate.rs`).

use std::collections::BTreeMap;

use elastocap_model::Report;

use crate::assembly::HessianPattern;
use crate::linear::Ldlt;
use crate::newton::{bordered_correction, kkt_point, Correction};
use crate::solution::{Estimate, Info, Solution, State};

/// Units in the last place of a quantity that its last operations may cost.
const ROUNDING_ULPS: f64 = 8.0;
/// The rounding probe: every unknown moved by this many units in the last
/// place of max(|u_k|, a), a the contact radius, alternately up and down.
const PROBE_ULPS: f64 = 4.0;

/// The last-place part of a quantity's floor: ROUNDING_ULPS units in the
/// last place of max(|q|, 1).
pub fn rounding(value: f64) -> f64 {
    ROUNDING_ULPS * f64::EPSILON * value.abs().max(1.0)
}

/// One more Newton correction at `sol`: the one its Newton run left, else
/// one from a fresh factorization at the state (a state reached by a path
/// corrector). `None` when W is singular there.
pub fn correction(sol: &Solution) -> Option<Correction> {
    if let Some(c) = &sol.info.correction {
        return Some(c.clone());
    }
    let pat = HessianPattern::new(&sol.state.mesh);
    let frozen = sol
        .state
        .frozen_contact_reference
        .map(|_| sol.state.mesh.layout.pinned_unknown());
    let pt = kkt_point(
        &sol.state.problem,
        &pat,
        &sol.state.mesh,
        &sol.state.u,
        sol.state.p,
        frozen,
    );
    let mut ldlt = Ldlt::analyze(&pat).ok()?;
    ldlt.factor(&pat, &pt.w).ok()?;
    let c = pt.v.value - sol.state.problem.target_volume;
    bordered_correction(&mut ldlt, &pt.grad_l, &pt.v.grad, c)
}

/// The algebraic error of every present quantity of `sol` (report `rep`):
/// |q(u + du, p + dp) - q(u, p)| plus the rounding of q. Without a
/// correction (a singular W) every floor is infinite: nothing is known.
pub fn floors(sol: &Solution, rep: &Report) -> BTreeMap<String, f64> {
    let quantities = crate::estimate::present_quantities(&sol.state.problem);
    let Some(c) = correction(sol) else {
        return quantities
            .into_iter()
            .map(|q| (q.to_string(), f64::INFINITY))
            .collect();
    };
    // the report's energy is the Newton run's: all three re-evaluated alike
    let energy = |u: &[f64]| -> f64 {
        sol.state
            .problem
            .terms()
            .iter()
            .map(|t| t.element_values(&sol.state.mesh, u).iter().sum::<f64>())
            .sum()
    };
    let mut base = rep.clone();
    base.energy = energy(&sol.state.u);
    // one moved copy of the state serves both probes (at 1e6 elements a
    // copy of the mesh is 160 MB)
    let mut moved_state = moved(sol, &c.du, c.dp);
    let r1 = crate::report::report(&moved_state);
    let a = sol.state.mesh.layout.r_t();
    let ell = sol.state.u.get(a).map_or(1.0, |x| x.abs());
    let probe: Vec<f64> = sol
        .state
        .u
        .iter()
        .enumerate()
        .map(|(k, x)| {
            let s = if k % 2 == 0 { 1.0 } else { -1.0 };
            s * PROBE_ULPS * f64::EPSILON * x.abs().max(ell)
        })
        .collect();
    move_to(
        &mut moved_state,
        sol,
        &probe,
        PROBE_ULPS * f64::EPSILON * sol.state.p,
    );
    let r2 = crate::report::report(&moved_state);
    let r0 = base;
    quantities
        .into_iter()
        .map(|q| {
            let v = |r: &Report| q.of(r);
            let d = (v(&r1) - v(&r0)).abs() + (v(&r2) - v(&r0)).abs();
            let d = if d.is_nan() { f64::INFINITY } else { d };
            (q.to_string(), d + rounding(q.of(rep)))
        })
        .collect()
}

/// The state moved by (du, dp), its energy evaluated (the report's other
/// numbers are computed from u and p).
fn moved(sol: &Solution, du: &[f64], dp: f64) -> Solution {
    let u: Vec<f64> = sol.state.u.iter().zip(du).map(|(a, b)| a + b).collect();
    let energy = sol
        .state
        .problem
        .terms()
        .iter()
        .map(|t| t.element_values(&sol.state.mesh, &u).iter().sum::<f64>())
        .sum();
    moved_to(sol, u, dp, energy)
}

/// `state` (a copy of `sol`) moved to `sol` + (du, dp), its energy
/// evaluated: [`moved`] without another copy of the mesh.
fn move_to(state: &mut Solution, sol: &Solution, du: &[f64], dp: f64) {
    for ((x, a), b) in state.state.u.iter_mut().zip(&sol.state.u).zip(du) {
        *x = a + b;
    }
    state.state.p = sol.state.p + dp;
    state.info.energy = sol
        .state
        .problem
        .terms()
        .iter()
        .map(|t| {
            t.element_values(&sol.state.mesh, &state.state.u)
                .iter()
                .sum::<f64>()
        })
        .sum();
}

fn moved_to(sol: &Solution, u: Vec<f64>, dp: f64, energy: f64) -> Solution {
    Solution {
        state: State {
            problem: sol.state.problem.clone(),
            mesh: sol.state.mesh.clone(),
            u,
            p: sol.state.p + dp,
            frozen_contact_reference: sol.state.frozen_contact_reference,
        },
        outcome: sol.outcome.clone(),
        info: Info {
            iterations: sol.info.iterations,
            kkt_residual: sol.info.kkt_residual,
            kkt_inertia: sol.info.kkt_inertia,
            stable: sol.info.stable,
            energy,
            reguides: 0,
            history: Vec::new(),
            elapsed: sol.info.elapsed,
            continuation: None,
            correction: None,
        },
        estimate: Estimate::default(),
    }
}
