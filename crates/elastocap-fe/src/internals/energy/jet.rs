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
use crate::mesh::{Element, Geometry, Target, LOCAL};

/// Number of geometric variables: r_a, z_a, dr, dz, R_a, dR.
pub const GEO: usize = 6;

/// Value, gradient and Hessian (full symmetric storage) of an element term
/// in the geometric variables; only the first `vars` are used (4 for terms
/// that do not depend on the reference radii). Entries beyond `order` are zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeoJet {
    /// the highest derivative order held
    pub order: Order,
    /// the number of geometric variables used (at most `GEO`)
    pub vars: usize,
    /// the term's value
    pub value: f64,
    /// the gradient in the geometric variables (r_a, z_a, dr, dz, R_a, dR)
    pub grad: [f64; GEO],
    /// the Hessian in the geometric variables, full symmetric storage
    pub hess: [[f64; GEO]; GEO],
}

impl GeoJet {
    /// A zero jet of `order` in the first `vars` geometric variables.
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

    /// self <- self b for b a function of the K variables `vars` only,
    /// given by its value, gradient and Hessian in those: the product rule
    /// touches only their rows and columns besides scaling self.
    pub fn mul_sparse<const K: usize>(
        &mut self,
        vars: [usize; K],
        value: f64,
        grad: [f64; K],
        hess: [[f64; K]; K],
    ) {
        let a = self.value;
        self.value = a * value;
        if self.order == Order::Value {
            return;
        }
        if self.order == Order::Full {
            for row in self.hess.iter_mut() {
                for h in row.iter_mut() {
                    *h *= value;
                }
            }
            for (x, &k) in vars.iter().enumerate() {
                for (y, &l) in vars.iter().enumerate() {
                    self.hess[k][l] += a * hess[x][y];
                }
                for i in 0..GEO {
                    let c = self.grad[i] * grad[x];
                    self.hess[i][k] += c;
                    self.hess[k][i] += c;
                }
            }
        }
        for g in self.grad.iter_mut() {
            *g *= value;
        }
        for (x, &k) in vars.iter().enumerate() {
            self.grad[k] += a * grad[x];
        }
        self.vars = self
            .vars
            .max(vars.iter().map(|&k| k + 1).max().unwrap_or(0));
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

/// `Element::geometry` in f64 for an element whose nodes are affine in its
/// unknowns (not the apex element), over its nonzero coefficients: the
/// terms `Element::geometry` skips are exact zeros, so for finite unknowns
/// every coordinate is the same number (up to the sign of a zero).
pub fn affine_geometry(e: &Element, l: &[f64; LOCAL]) -> Geometry<f64> {
    debug_assert!(!e.apex);
    let (xa, xb, ra, rb) = e.base();
    let mut g = Geometry { xa, xb, ra, rb };
    e.for_each_coefficient(|s, t, c| g.add(t, l[s] * c));
    g
}

/// Value, gradient and Hessian of an element term in its local unknowns
/// (entries of unused slots are zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalJet {
    /// the term's value
    pub value: f64,
    /// the gradient in the local unknowns, by slot
    pub grad: [f64; LOCAL],
    /// the Hessian in the local unknowns, by slot pair (full symmetric storage)
    pub hess: [[f64; LOCAL]; LOCAL],
}

impl LocalJet {
    /// A zero jet.
    pub fn zero() -> LocalJet {
        LocalJet {
            value: 0.0,
            grad: [0.0; LOCAL],
            hess: [[0.0; LOCAL]; LOCAL],
        }
    }
}

/// The element's affine map in geometric variables, by local slot:
/// `jt[s]` = J e_s = d q / d l_s.
pub struct Jacobian {
    jt: [[f64; GEO]; LOCAL],
}

impl Jacobian {
    /// The Jacobian of the geometric variables with respect to `e`'s local unknowns.
    pub fn new(e: &Element) -> Jacobian {
        // row s: (r_a, z_a, r_b - r_a, z_b - z_a, R_a, R_b - R_a) of slot s;
        // a slot's a-coefficients come first, so a difference is (0 - a) + b,
        // the same number as b - a
        let mut jt = [[0.0; GEO]; LOCAL];
        e.for_each_coefficient(|s, t, c| match t {
            Target::Ra => {
                jt[s][0] = c;
                jt[s][2] -= c;
            }
            Target::Za => {
                jt[s][1] = c;
                jt[s][3] -= c;
            }
            Target::Rb => jt[s][2] += c,
            Target::Zb => jt[s][3] += c,
            Target::RefA => {
                jt[s][4] = c;
                jt[s][5] -= c;
            }
            Target::RefB => jt[s][5] += c,
        });
        Jacobian { jt }
    }

    /// J^T grad over the first `vars` geometric variables.
    pub fn gradient(&self, grad: &[f64; GEO], vars: usize) -> [f64; LOCAL] {
        if vars <= 4 {
            self.gradient_n::<4>(grad)
        } else {
            self.gradient_n::<GEO>(grad)
        }
    }

    /// J^T H J over the first `vars` geometric variables.
    pub fn hessian(&self, hess: &[[f64; GEO]; GEO], vars: usize) -> [[f64; LOCAL]; LOCAL] {
        if vars <= 4 {
            self.hessian_n::<4>(hess)
        } else {
            self.hessian_n::<GEO>(hess)
        }
    }

    fn gradient_n<const N: usize>(&self, grad: &[f64; GEO]) -> [f64; LOCAL] {
        std::array::from_fn(|s| (0..N).map(|i| self.jt[s][i] * grad[i]).sum())
    }

    fn hessian_n<const N: usize>(&self, hess: &[[f64; GEO]; GEO]) -> [[f64; LOCAL]; LOCAL] {
        // hj[t] = H J e_t (H symmetric), h[s][t] = (J e_s) . hj[t], s <= t mirrored
        let mut hj = [[0.0; N]; LOCAL];
        for t in 0..LOCAL {
            for i in 0..N {
                let a = self.jt[t][i];
                for j in 0..N {
                    hj[t][j] += a * hess[i][j];
                }
            }
        }
        let mut h = [[0.0; LOCAL]; LOCAL];
        for s in 0..LOCAL {
            for t in s..LOCAL {
                let acc: f64 = (0..N).map(|j| self.jt[s][j] * hj[t][j]).sum();
                h[s][t] = acc;
                h[t][s] = acc;
            }
        }
        h
    }
}

/// Pull a geometric jet back to the local unknowns: J^T grad, J^T H J.
/// Unused slots have zero columns in J and get zeros (finite jets).
pub fn pull_back(e: &Element, q: &GeoJet) -> LocalJet {
    let mut out = LocalJet::zero();
    out.value = q.value;
    if q.order == Order::Value {
        return out;
    }
    let jac = Jacobian::new(e);
    out.grad = jac.gradient(&q.grad, q.vars);
    if q.order == Order::Full {
        out.hess = jac.hessian(&q.hess, q.vars);
    }
    out
}
