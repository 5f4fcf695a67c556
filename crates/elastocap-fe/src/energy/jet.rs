//! Element derivatives in geometric variables and their pull-back to the
//! element's local unknowns.
//!
//! Every term except the apex element's is a function of the geometric
//! variables q = (r_a, z_a, dr, dz, R_a, dR), dr = r_b - r_a, dz = z_b - z_a,
//! dR = R_b - R_a, and these are affine in the local unknowns l
//! (`Element::geometry`: q = q0 + J l). So the local gradient is J^T grad_q
//! and the local Hessian J^T H_q J, exactly. The differences are variables
//! of their own so that their rows of J are differences of the element's
//! coefficients, taken once: on thin elements the coefficients of the two
//! ends nearly agree (the drop's guide weights w_i, w_i+1, the membrane's
//! dR/dA) and pulling back through (r_b, R_b) would cancel, losing up to
//! (R/dR)^2 in the Hessian.

use crate::assembly::Order;
use crate::mesh::{Element, LOCAL, NONE};

/// Number of geometric variables: r_a, z_a, dr, dz, R_a, dR.
pub const GEO: usize = 6;

/// Value, gradient and Hessian (full symmetric storage) of an element term
/// in the geometric variables; only the first `vars` are used (4 for terms
/// that do not depend on the reference radii). Entries beyond `order` are zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeoJet {
    pub order: Order,
    pub vars: usize,
    pub value: f64,
    pub grad: [f64; GEO],
    pub hess: [[f64; GEO]; GEO],
}

impl GeoJet {
    pub fn zero(order: Order, vars: usize) -> GeoJet {
        debug_assert!(vars <= GEO);
        GeoJet {
            order,
            vars,
            value: 0.0,
            grad: [0.0; GEO],
            hess: [[0.0; GEO]; GEO],
        }
    }

    /// f = a b by the product rule (gradient and Hessian up to the lower
    /// order of the two).
    pub fn product(a: &GeoJet, b: &GeoJet) -> GeoJet {
        let order = lower(a.order, b.order);
        let vars = a.vars.max(b.vars);
        let mut f = GeoJet::zero(order, vars);
        f.value = a.value * b.value;
        if order == Order::Value {
            return f;
        }
        for i in 0..vars {
            f.grad[i] = a.grad[i] * b.value + a.value * b.grad[i];
        }
        if order == Order::Full {
            for i in 0..vars {
                for j in i..vars {
                    let h = a.hess[i][j] * b.value
                        + a.value * b.hess[i][j]
                        + a.grad[i] * b.grad[j]
                        + b.grad[i] * a.grad[j];
                    f.hess[i][j] = h;
                    f.hess[j][i] = h;
                }
            }
        }
        f
    }

    /// Multiply value and derivatives by a constant.
    pub fn scale(&mut self, k: f64) {
        self.value *= k;
        for i in 0..self.vars {
            self.grad[i] *= k;
            for j in 0..self.vars {
                self.hess[i][j] *= k;
            }
        }
    }
}

fn lower(a: Order, b: Order) -> Order {
    match (a, b) {
        (Order::Value, _) | (_, Order::Value) => Order::Value,
        (Order::Gradient, _) | (_, Order::Gradient) => Order::Gradient,
        _ => Order::Full,
    }
}

/// Value, gradient and Hessian of an element term in its local unknowns
/// (entries of unused slots are zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalJet {
    pub value: f64,
    pub grad: [f64; LOCAL],
    pub hess: [[f64; LOCAL]; LOCAL],
}

impl LocalJet {
    pub fn zero() -> LocalJet {
        LocalJet {
            value: 0.0,
            grad: [0.0; LOCAL],
            hess: [[0.0; LOCAL]; LOCAL],
        }
    }
}

/// J^T, row s: d q / d l_s.
fn jacobian_t(e: &Element) -> [[f64; GEO]; LOCAL] {
    let mut jt = [[0.0; GEO]; LOCAL];
    for s in 0..LOCAL {
        jt[s] = [
            e.xa[s][0],
            e.xa[s][1],
            e.xb[s][0] - e.xa[s][0],
            e.xb[s][1] - e.xa[s][1],
            e.ra[s],
            e.rb[s] - e.ra[s],
        ];
    }
    jt
}

/// Pull a geometric jet back to the local unknowns: J^T grad, J^T H J.
pub fn pull_back(e: &Element, q: &GeoJet) -> LocalJet {
    let mut out = LocalJet::zero();
    out.value = q.value;
    if q.order == Order::Value {
        return out;
    }
    let jt = jacobian_t(e);
    let n = q.vars;
    let active: [bool; LOCAL] = std::array::from_fn(|s| e.dofs[s] != NONE);
    // m[s] = H J e_s
    let mut m = [[0.0; GEO]; LOCAL];
    for s in 0..LOCAL {
        if !active[s] {
            continue;
        }
        let mut g = 0.0;
        for i in 0..n {
            g += jt[s][i] * q.grad[i];
        }
        out.grad[s] = g;
        if q.order == Order::Full {
            for j in 0..n {
                let mut acc = 0.0;
                for i in 0..n {
                    acc += q.hess[j][i] * jt[s][i];
                }
                m[s][j] = acc;
            }
        }
    }
    if q.order == Order::Full {
        for s in 0..LOCAL {
            if !active[s] {
                continue;
            }
            for t in s..LOCAL {
                if !active[t] {
                    continue;
                }
                let mut acc = 0.0;
                for j in 0..n {
                    acc += jt[t][j] * m[s][j];
                }
                out.hess[s][t] = acc;
                out.hess[t][s] = acc;
            }
        }
    }
    out
}
