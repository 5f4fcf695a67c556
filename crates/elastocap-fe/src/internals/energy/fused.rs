//! Several energy terms assembled element by element, with one pull-back
//! of their summed Hessian per element.
//!
//! Same value, gradient, gross and Hessian as adding the terms one after
//! another with [`EnergyTerm::add_to`] (to roundoff: sums in another order):
//! the gradient and the gross are still taken term by term (the gross is a
//! sum of |term contributions|), only J^T (sum_terms H_q) J is shared.

use super::jet::{Jacobian, GEO};
use super::EnergyTerm;
use crate::assembly::{pair, Assembly, HessianPattern, Order, Slot, NO_SLOT, PAIRS};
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
        let dofs = e.dofs();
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
                        scatter_hessian(dofs, slots, &d.hess, asm);
                    }
                    (d.value, d.grad)
                }
            };
            asm.value += value;
            for s in 0..LOCAL {
                let k = dofs[s];
                if k != NONE {
                    asm.grad[k] += grad[s];
                    asm.gross[k] += grad[s].abs();
                }
            }
        }
        if order == Order::Full && vars > 0 {
            scatter_hessian(dofs, slots, &jac.hessian(&hess, vars), asm);
        }
    }
}

/// One term of one element: its value and local gradient; its Hessian,
/// times `scale`, either summed into `hess` (closed form in geometric
/// variables, `vars` of them) or scattered into `w` (the num-dual path).
#[allow(clippy::too_many_arguments)]
fn one_term(
    t: &dyn EnergyTerm,
    el: &crate::mesh::Element,
    g: &crate::mesh::Geometry<f64>,
    local: &[f64; LOCAL],
    jac: &Jacobian,
    order: Order,
    scale: f64,
    hess: &mut [[f64; GEO]; GEO],
    vars: &mut usize,
    slots: &[Slot; PAIRS],
    w: &mut Assembly,
) -> (f64, [f64; LOCAL]) {
    match t.element_geometric(el, g, order) {
        Some(q) => {
            if order == Order::Full {
                for i in 0..q.vars {
                    for j in 0..q.vars {
                        hess[i][j] += scale * q.hess[i][j];
                    }
                }
                *vars = (*vars).max(q.vars);
            }
            (q.value, jac.gradient(&q.grad, q.vars))
        }
        None => {
            let d = t.element_jet(el, local, order);
            if order == Order::Full {
                let mut h = d.hess;
                for row in h.iter_mut() {
                    for x in row.iter_mut() {
                        *x *= scale;
                    }
                }
                scatter_hessian(el.dofs(), slots, &h, w);
            }
            (d.value, d.grad)
        }
    }
}

/// Add a value and local gradient into an assembly's value, gradient and gross.
fn accumulate(asm: &mut Assembly, dofs: &[usize; LOCAL], value: f64, grad: &[f64; LOCAL]) {
    asm.value += value;
    for s in 0..LOCAL {
        let k = dofs[s];
        if k != NONE {
            asm.grad[k] += grad[s];
            asm.gross[k] += grad[s].abs();
        }
    }
}

/// The Lagrangian's parts in one pass over the elements: E (the `terms`)
/// into `e` and V (`volume`) into `v` — values, gradients and gross
/// gradients — and, when `e` is of `Order::Full`, the Hessian
/// W = Hess E - p Hess V of L = E - p (V - V0) into `e.hess`, with one
/// pull-back per element and no separate volume Hessian (`v` must be of
/// `Order::Gradient` then; of `e`'s order otherwise).
#[allow(clippy::too_many_arguments)]
pub fn add_lagrangian(
    terms: &[Box<dyn EnergyTerm>],
    volume: &dyn EnergyTerm,
    p: f64,
    mesh: &Mesh,
    u: &[f64],
    pattern: &HessianPattern,
    e: &mut Assembly,
    v: &mut Assembly,
) {
    let order = e.order;
    if order == Order::Value {
        for t in terms {
            t.add_to(mesh, u, pattern, e);
        }
        volume.add_to(mesh, u, pattern, v);
        return;
    }
    for (ei, el) in mesh.elements.iter().enumerate() {
        let dofs = el.dofs();
        let local = el.gather(u);
        let g = if el.apex {
            el.geometry(&local)
        } else {
            super::jet::affine_geometry(el, &local)
        };
        let jac = Jacobian::new(el);
        let mut hess = [[0.0; GEO]; GEO];
        let mut vars = 0;
        let slots = &pattern.element_slots[ei];
        for t in terms.iter().filter(|t| t.applies_to(el.part)) {
            let (value, grad) = one_term(
                t.as_ref(),
                el,
                &g,
                &local,
                &jac,
                order,
                1.0,
                &mut hess,
                &mut vars,
                slots,
                e,
            );
            accumulate(e, &dofs, value, &grad);
        }
        if volume.applies_to(el.part) {
            let (value, grad) = one_term(
                volume, el, &g, &local, &jac, order, -p, &mut hess, &mut vars, slots, e,
            );
            accumulate(v, &dofs, value, &grad);
        }
        if order == Order::Full && vars > 0 {
            scatter_hessian(dofs, slots, &jac.hessian(&hess, vars), e);
        }
    }
}

/// Add a local Hessian to the upper-triangle values: each unordered pair
/// {s, t} once, as the entry (dofs[s], dofs[t]) with dofs[s] <= dofs[t].
pub(crate) fn scatter_hessian(
    dofs: [usize; LOCAL],
    slots: &[Slot; PAIRS],
    h: &[[f64; LOCAL]; LOCAL],
    asm: &mut Assembly,
) {
    for s in 0..LOCAL {
        if dofs[s] == NONE {
            continue;
        }
        for t in s..LOCAL {
            let idx = slots[pair(s, t)];
            if idx != NO_SLOT {
                let v = if dofs[s] <= dofs[t] { h[s][t] } else { h[t][s] };
                asm.hess[idx as usize] += v;
            }
        }
    }
}
