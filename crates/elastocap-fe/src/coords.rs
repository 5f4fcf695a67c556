//! Coordinates of an FE state for the path follower: the node positions
//! (r, z) of the drop, wet and dry membrane, the membrane nodes' labels R,
//! the contact reference A and the scaled multiplier p (a secant then
//! moves the labels with the nodes: a predictor that moved the nodes alone
//! would strain the membrane by an energy of order T0). They do not depend
//! on the drop's guide, so a secant between two states stays meaningful
//! across re-guiding; they are affine in the unknowns, so a plane in them
//! is a linear constraint.

use crate::mesh::{Mesh, NodeMap, NONE};

/// The element count whose coordinate distances the path follower's step
/// sizes were set on.
const REFERENCE_ELEMENTS: f64 = 400.0;
/// A drop whose extent (apex to triple point) passes this many contact
/// radii is scaled by its extent / this (only near-180 deg necks: a cap
/// of 170 deg has about 12).
const NECK_RATIO: f64 = 32.0;

/// How node positions and p enter the coordinate vector: both scaled to
/// order one, so that a secant sees the shape change as well as the
/// parameter (a tiny drop's nodes move by tiny lengths).
#[derive(Debug, Clone, Copy)]
pub(crate) struct BranchCoords {
    /// p is divided by this
    pub p_scale: f64,
    /// positions and A are divided by this (the drop's contact radius)
    pub length_scale: f64,
}

impl BranchCoords {
    /// The scales of a branch through the state (u, p) on `mesh`. Lengths
    /// also by sqrt(elements / 400): a distance sums over every node, so
    /// that a step of the path follower is the same change of shape on
    /// every mesh (the 400-element one's); at 6400 elements the steps of
    /// the Young 178 deg pendent drop towards its fold were 4 times shorter.
    pub fn at(mesh: &Mesh, u: &[f64], p: f64) -> BranchCoords {
        let nodes = (mesh.layout.elements() as f64 / REFERENCE_ELEMENTS).sqrt();
        let l = mesh.layout;
        let a = u[l.r_t()].abs();
        // a drop hanging from a neck far narrower than itself (Young 178
        // deg: a ~ 1/70 of its height) is measured by its size, not its neck
        let apex = mesh.drop_node(1).eval(u);
        let extent = crate::mesh::dist(apex, mesh.drop_node(l.n_drop).eval(u));
        let size = a.max(extent / NECK_RATIO);
        BranchCoords {
            p_scale: p.abs().max(1e-6),
            length_scale: size.clamp(1e-4, 1.0) * nodes.max(1.0),
        }
    }
}

/// The node maps of a mesh in coordinate order (each gives two coordinates;
/// the wet centre gives only z, flagged by `centre`).
fn nodes(mesh: &Mesh) -> Vec<(NodeMap, bool)> {
    let l = mesh.layout;
    let mut v = Vec::with_capacity(l.n_drop + l.n_wet + l.n_dry);
    for i in 1..=l.n_drop {
        v.push((mesh.drop_node(i), false));
    }
    v.push((mesh.wet_node(0), true));
    for i in 1..l.n_wet {
        v.push((mesh.wet_node(i), false));
    }
    for j in 1..l.n_dry {
        v.push((mesh.dry_node(j), false));
    }
    v
}

/// The unknowns of the membrane's interior labels, wet then dry.
fn labels(mesh: &Mesh) -> impl Iterator<Item = usize> {
    let l = mesh.layout;
    (1..l.n_wet)
        .map(move |i| l.wet_ref(i))
        .chain((1..l.n_dry).map(move |j| l.dry_ref(j)))
}

impl BranchCoords {
    /// The coordinates of (u, p).
    pub fn of(&self, mesh: &Mesh, u: &[f64], p: f64) -> Vec<f64> {
        let l = self.length_scale;
        let mut y = Vec::with_capacity(3 * mesh.layout.elements() + 2);
        for (m, centre) in nodes(mesh) {
            let x = m.eval(u);
            if !centre {
                y.push(x[0] / l);
            }
            y.push(x[1] / l);
        }
        y.extend(labels(mesh).map(|k| u[k] / l));
        y.push(u[mesh.layout.contact_reference()] / l);
        y.push(p / self.p_scale);
        y
    }

    /// d(n . y)/du and d(n . y)/dp for a normal `n` in coordinates.
    pub fn plane_gradient(&self, mesh: &Mesh, n: &[f64]) -> (Vec<f64>, f64) {
        let l = self.length_scale;
        let mut g = vec![0.0; mesh.layout.n_unknowns()];
        let mut c = 0;
        for (m, centre) in nodes(mesh) {
            let (nr, nz) = if centre {
                (0.0, n[c])
            } else {
                (n[c], n[c + 1])
            };
            c += if centre { 1 } else { 2 };
            for &(k, coef) in &m.terms {
                if k != NONE {
                    g[k] += (nr * coef[0] + nz * coef[1]) / l;
                }
            }
        }
        for k in labels(mesh) {
            g[k] += n[c] / l;
            c += 1;
        }
        g[mesh.layout.contact_reference()] += n[c] / l;
        (g, n[c + 1] / self.p_scale)
    }

    /// (u, p) moved by `dy` in coordinates: the triple point, A and p
    /// directly; interior drop and membrane nodes along their normals (the
    /// tangential part of a node's move is a re-spacing).
    pub fn shift(&self, mesh: &Mesh, u: &[f64], p: f64, dy: &[f64]) -> (Vec<f64>, f64) {
        let scaled: Vec<f64> = dy.iter().map(|d| d * self.length_scale).collect();
        let dy = &scaled[..];
        let l = mesh.layout;
        let mut v = u.to_vec();
        let t = 2 * (l.n_drop - 1);
        let d_t = [dy[t], dy[t + 1]];
        v[l.r_t()] += d_t[0];
        v[l.z_t()] += d_t[1];
        for i in 1..l.n_drop {
            let (dr, dz) = (dy[2 * (i - 1)], dy[2 * (i - 1) + 1]);
            let w = mesh.guide.w[i];
            let n = mesh.guide.normal[i];
            v[l.h(i)] += n[0] * (dr - w * d_t[0]) + n[1] * (dz - w * d_t[1]);
        }
        let mut c = 2 * l.n_drop;
        v[l.z_centre()] += dy[c];
        c += 1;
        // membrane nodes along their normals, net of their guide's drag
        // (the tangential part is a re-spacing; the labels R_i stay)
        for i in 1..l.n_wet {
            let (w, n) = (mesh.wet_guide.w[i], mesh.wet_guide.normal[i]);
            v[l.wet_h(i)] += n[0] * (dy[c] - w * d_t[0]) + n[1] * (dy[c + 1] - w * d_t[1]);
            c += 2;
        }
        for j in 1..l.n_dry {
            let (w, n) = (1.0 - mesh.dry_guide.w[j], mesh.dry_guide.normal[j]);
            v[l.dry_h(j)] += n[0] * (dy[c] - w * d_t[0]) + n[1] * (dy[c + 1] - w * d_t[1]);
            c += 2;
        }
        for k in labels(mesh) {
            v[k] += dy[c];
            c += 1;
        }
        v[l.contact_reference()] += dy[c];
        (v, p + dy[c + 1] / self.length_scale * self.p_scale)
    }
}
