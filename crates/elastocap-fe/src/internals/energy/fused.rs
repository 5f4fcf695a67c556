//! Several energy terms assembled element by element, with one pull-back
//! of their summed Hessian per element.
//!
//! Same value, gradient, gross and Hessian as adding the terms one after
//! another with [`EnergyTerm::add_to`] (to roundoff: sums in another order):
//! the gradient and the gross are still taken term by term (the gross is a
//! sum of |term contributions|), only J^T (sum_terms H_q) J is shared.

use super::jet::{Jacobian, GEO};
use super::EnergyTerm;
use crate::assembly::{Assembly, HessianPattern, Order};
use crate::mesh::{Mesh, LOCAL, NONE};

/// Add `terms` at `u` into `asm` (of any order).
pub fn add_terms(
    terms: &[Box<dyn EnergyTerm>],
    mesh: &Mesh,
    u: &[f64],
    pattern: &HessianPattern,
    asm: &mut Assembly,
) {
    let order = asm.order;
    if order == Order::Value {
        for t in terms {
            t.add_to(mesh, u, pattern, asm);
        }
        return;
    }
    for (ei, e) in mesh.elements.iter().enumerate() {
        let local = e.gather(u);
        let g = if e.apex {
            e.geometry(&local)
        } else {
            super::jet::affine_geometry(e, &local)
        };
        let jac = Jacobian::new(e);
        let mut hess = [[0.0; GEO]; GEO];
        let mut vars = 0;
        let slots = &pattern.element_slots[ei];
        for t in terms.iter().filter(|t| t.applies_to(e.part)) {
            let (value, grad) = match t.element_geometric(e, &g, order) {
                Some(q) => {
                    if order == Order::Full {
                        for i in 0..q.vars {
                            for j in 0..q.vars {
                                hess[i][j] += q.hess[i][j];
                            }
                        }
                        vars = vars.max(q.vars);
                    }
                    (q.value, jac.gradient(&q.grad, q.vars))
                }
                None => {
                    let d = t.element_jet(e, &local, order);
                    if order == Order::Full {
                        scatter_hessian(e.dofs, slots, &d.hess, asm);
                    }
                    (d.value, d.grad)
                }
            };
            asm.value += value;
            for s in 0..LOCAL {
                let k = e.dofs[s];
                if k != NONE {
                    asm.grad[k] += grad[s];
                    asm.gross[k] += grad[s].abs();
                }
            }
        }
        if order == Order::Full && vars > 0 {
            scatter_hessian(e.dofs, slots, &jac.hessian(&hess, vars), asm);
        }
    }
}

/// Add a local Hessian to the upper-triangle values.
pub(crate) fn scatter_hessian(
    dofs: [usize; LOCAL],
    slots: &[[usize; LOCAL]; LOCAL],
    h: &[[f64; LOCAL]; LOCAL],
    asm: &mut Assembly,
) {
    for s in 0..LOCAL {
        if dofs[s] == NONE {
            continue;
        }
        for t in 0..LOCAL {
            let idx = slots[s][t];
            if idx != NONE {
                asm.hess[idx] += h[s][t];
            }
        }
    }
}
