//! Angles, tensions and stretches at the triple point, evaluated at the
//! scheme's full order.
//!
//! Angles and total tensions come from the consistent nodal reactions: the
//! derivative of each part's discrete energy (drop; wet membrane with its
//! pressure and gravity load; dry membrane) with respect to the triple
//! point's position alone. For the exact solution that derivative is the
//! part's flux -2 pi a T t exactly (the interior residual against the
//! hat function vanishes), so the discrete reaction converges like the
//! energy, at second order; the slope of the last element alone would be
//! first order. Stretches are element-wise constants, second-order at
//! element midpoints, extrapolated linearly to the triple point.

use elastocap_model::{neumann, MembraneLaw};

use crate::mesh::{Element, Mesh, Part, LOCAL};
use crate::problem::Problem;
use crate::solution::Solution;

/// Quantities at the contact line.
#[derive(Debug, Clone, Copy)]
pub struct TriplePoint {
    /// the drop angle theta_d with the horizontal (radians; Fig 2, (2.27))
    pub theta_d: f64,
    /// |reaction| / (2 pi a) of the drop: 1 at convergence
    pub t_drop: f64,
    /// the contact radius a, the triple point's r (by r0)
    pub contact_radius: f64,
    /// the triple point's z (by r0)
    pub height: f64,
    /// on a membrane: norm of (2.27) with the drop's tension 1; on a rigid
    /// plane: |cos theta_d - cos theta_Y| (Young's law, the horizontal balance)
    pub force_balance_residual: f64,
    /// the membrane's side of the contact line (`None` on a rigid substrate)
    pub membrane: Option<MembraneContact>,
}

/// The membrane at the contact line.
#[derive(Debug, Clone, Copy)]
pub struct MembraneContact {
    /// the wet membrane's angle theta_wm at the triple point (radians;
    /// Fig 2, (2.27))
    pub theta_wm: f64,
    /// the dry membrane's angle theta_dm at the triple point (radians;
    /// Fig 2, (2.27))
    pub theta_dm: f64,
    /// |reaction| / (2 pi a) of the wet membrane: its total tension T_wm
    /// there, by the liquid-air tension
    pub t_wm: f64,
    /// |reaction| / (2 pi a) of the dry membrane: its total tension T_dm
    /// there, by the liquid-air tension
    pub t_dm: f64,
    /// the wet side at R = A
    pub wet: Side,
    /// the dry side at R = A
    pub dry: Side,
    /// lambda_phi = a / A (continuous)
    pub stretch_phi: f64,
    /// the contact line's reference radius A (by r0)
    pub contact_reference: f64,
    /// |Q_wet - Q_dry| / (T_s^m lambda_s)_dry, Q = W / lambda_phi - T_s^m
    /// lambda_s: the residual of (5.9)
    pub contact_residual: f64,
}

/// One side of the contact line: the stretch extrapolated to R = A and the
/// side's law there.
#[derive(Debug, Clone, Copy)]
pub struct Side {
    /// the meridional stretch lambda_s from the pre-stretched state,
    /// extrapolated to R = A (the two sides' values agree at a solution:
    /// (5.12))
    pub stretch_s: f64,
    /// meridional mechanical tension T_s^m (2.6), by the liquid-air tension
    pub t_s_m: f64,
    /// hoop mechanical tension T_phi^m (2.6), by the liquid-air tension
    pub t_phi_m: f64,
    /// W / lambda_phi - T_s^m lambda_s, (5.9)
    pub contact_invariant: f64,
}

/// One membrane element's midpoint data.
#[derive(Debug, Clone, Copy)]
pub struct MembraneElement {
    /// the membrane part, wet or dry
    pub part: Part,
    /// midpoint reference radius
    pub r_ref: f64,
    /// midpoint current radius
    pub r: f64,
    /// the element's meridional stretch lambda_s (constant on the element)
    pub lambda_s: f64,
    /// lambda_phi at the midpoint
    pub lambda_phi: f64,
    /// the meridional mechanical tension T_s^m (2.6), by the liquid-air
    /// tension
    pub t_s: f64,
    /// the hoop mechanical tension T_phi^m (2.6), by the liquid-air tension
    pub t_phi: f64,
}

/// Element-wise membrane data (stretches from the pre-stretched state; none
/// on a rigid substrate).
pub fn membrane_elements(problem: &Problem, mesh: &Mesh, u: &[f64]) -> Vec<MembraneElement> {
    let Some(m) = problem.membrane.as_ref() else {
        return Vec::new();
    };
    mesh.elements
        .iter()
        .filter(|e| matches!(e.part, Part::Wet | Part::Dry))
        .map(|e| {
            let g = e.geometry(&e.gather(u));
            let ls = g.length() / (g.rb - g.ra);
            let rm = 0.5 * (g.ra + g.rb);
            let r = 0.5 * (g.xa[0] + g.xb[0]);
            let lphi = r / rm;
            let (t_s, t_phi) = m.law_of(e.part).tensions(ls, lphi);
            MembraneElement {
                part: e.part,
                r_ref: rm,
                r,
                lambda_s: ls,
                lambda_phi: lphi,
                t_s,
                t_phi,
            }
        })
        .collect()
}

/// The largest residual of the meridional equilibrium (2.3a) between
/// neighbouring elements of one part, in the form d(r T_s)/dR = T_phi dr/dR
/// (the surface energies cancel: they are uniform per part), relative to
/// T_s dR: [(r T_s^m)_{k+1} - (r T_s^m)_k - (T_phi^m)_mean (r_{k+1} - r_k)]
/// / (T_s^m (R_{k+1} - R_k)) from the element midpoints. For an I2 law it
/// is the relative change of T^m between neighbours. NaN without a membrane.
pub fn meridional_residual(els: &[MembraneElement]) -> f64 {
    if els.is_empty() {
        return f64::NAN;
    }
    els.windows(2)
        .filter(|w| w[0].part == w[1].part)
        .map(|w| {
            let (a, b) = (&w[0], &w[1]);
            let d = b.r * b.t_s - a.r * a.t_s - 0.5 * (a.t_phi + b.t_phi) * (b.r - a.r);
            (d / (0.5 * (a.t_s + b.t_s) * (b.r_ref - a.r_ref))).abs()
        })
        .fold(0.0, f64::max)
}

/// Reaction of one part on the triple point: d(part's energy)/d(x_TP) with
/// all other nodes fixed. Surface and strain terms are local and taken from
/// their element gradients. The liquid load (pressure p minus the
/// hydrostatic head omega^2 z) is taken as its local virtual work on the
/// element, int phi_TP (omega^2 z - p) (n . dx) dA, the swept-volume form:
/// the closed-curve volume formula splits the volume between drop and wet
/// membrane non-locally (its per-segment derivatives carry pi a^2 terms
/// that cancel only in the sum), the swept form is the same sum split locally.
fn reaction(
    problem: &Problem,
    e: &Element,
    local: &[f64; LOCAL],
    node_b: bool,
    p: f64,
) -> [f64; 2] {
    let mut f = [0.0; 2];
    let (o0, o1) = if node_b { (2, 3) } else { (0, 1) };
    for t in problem.terms() {
        // the liquid's load is added below in its local form
        if !t.is_local() {
            continue;
        }
        let (_, g) = t.element_gradient(e, local);
        f[0] += g[o0];
        f[1] += g[o1];
    }
    if matches!(e.part, Part::Drop | Part::Wet) && node_b {
        let sigma = crate::energy::liquid_side(e.part, problem.j);
        let omega2 = problem.omega2;
        let (xa, xb) = ([local[0], local[1]], [local[2], local[3]]);
        if problem.membrane.is_none() {
            // a rigid substrate: the load of its midpoint-rule liquid terms
            let load = crate::energy::axis_consistent_liquid::node_b_load(xa, xb, p, omega2, sigma);
            return [f[0] + load[0], f[1] + load[1]];
        }
        let (dr, dz) = (xb[0] - xa[0], xb[1] - xa[1]);
        let l = dr.hypot(dz);
        let nu = [-dz / l, dr / l];
        // int_0^1 t r(t) (omega^2 z(t) - p) dt, cubic: two-point Gauss is exact
        let q = 0.5 / 3f64.sqrt();
        let mut integral = 0.0;
        for t in [0.5 - q, 0.5 + q] {
            let r = xa[0] + t * dr;
            let z = xa[1] + t * dz;
            integral += 0.5 * t * r * (omega2 * z - p);
        }
        let k = -sigma * 2.0 * std::f64::consts::PI * l * integral;
        f[0] += k * nu[0];
        f[1] += k * nu[1];
    }
    f
}

fn extrapolate(x1: f64, y1: f64, x2: f64, y2: f64, x: f64) -> f64 {
    y1 + (y1 - y2) * (x - x1) / (x1 - x2)
}

/// Evaluate the triple point of a solution.
pub fn analyze(sol: &Solution) -> TriplePoint {
    analyze_state(
        &sol.state.problem,
        &sol.state.mesh,
        &sol.state.u,
        sol.state.p,
    )
}

/// Evaluate the triple point of the state (u, p) on `mesh`.
pub fn analyze_state(problem: &Problem, mesh: &Mesh, u: &[f64], p: f64) -> TriplePoint {
    let l = mesh.layout;
    let c = mesh.curves(u);
    let xt = c.drop[l.n_drop];
    let a = xt[0];
    let two_pi_a = 2.0 * std::f64::consts::PI * a;
    let j = problem.j;
    // drop: last element, triple point is node b
    let d0 = c.drop[l.n_drop - 1];
    let e = Element::cartesian(Part::Drop, l.n_drop - 1, (0.0, 0.0), false);
    let fd = reaction(
        problem,
        &e,
        &[d0[0], d0[1], xt[0], xt[1], 0.0, 0.0],
        true,
        p,
    );
    let td = [-fd[0] / two_pi_a, -fd[1] / two_pi_a];
    // drop tension along (-cos th_d, j sin th_d) (Fig 2, (2.27))
    let theta_d = (j * td[1]).atan2(-td[0]);
    let t_drop = td[0].hypot(td[1]);
    let Some(model) = problem.membrane.as_ref() else {
        // Young's law, cos theta_Y = gamma_sv - gamma_sl (6.1): the plane
        // takes the vertical load
        let cos_young = problem.gamma_dry - problem.gamma_wet;
        return TriplePoint {
            theta_d,
            t_drop,
            contact_radius: a,
            height: xt[1],
            force_balance_residual: (theta_d.cos() - cos_young).abs(),
            membrane: None,
        };
    };
    let a_ref = u[l.contact_reference()];
    // wet: last element, triple point is node b
    let w0 = c.wet[l.n_wet - 1];
    let e = Element::cartesian(
        Part::Wet,
        l.n_wet - 1,
        (c.wet_reference[l.n_wet - 1], a_ref),
        l.n_wet == 1,
    );
    let fw = reaction(
        problem,
        &e,
        &[w0[0], w0[1], xt[0], xt[1], 0.0, 0.0],
        true,
        p,
    );
    // dry: first element, triple point is node a
    let y1 = c.dry[1];
    let e = Element::cartesian(Part::Dry, 0, (a_ref, c.dry_reference[1]), false);
    let fy = reaction(
        problem,
        &e,
        &[xt[0], xt[1], y1[0], y1[1], 0.0, 0.0],
        false,
        p,
    );
    let tw = [-fw[0] / two_pi_a, -fw[1] / two_pi_a];
    let ty = [-fy[0] / two_pi_a, -fy[1] / two_pi_a];
    // wet along (-cos th_wm, -sin th_wm); dry along (cos th_dm, sin th_dm) (Fig 2, (2.27))
    let theta_wm = (-tw[1]).atan2(-tw[0]);
    let theta_dm = ty[1].atan2(ty[0]);
    let t_wm = tw[0].hypot(tw[1]);
    let t_dm = ty[0].hypot(ty[1]);
    // stretches: element midpoints, extrapolated to R = A
    let els = membrane_elements(problem, mesh, u);
    let wet: Vec<_> = els.iter().filter(|x| x.part == Part::Wet).collect();
    let dry: Vec<_> = els.iter().filter(|x| x.part == Part::Dry).collect();
    let (w1, w2) = (wet[wet.len() - 1], wet[wet.len() - 2]);
    let (y1, y2) = (dry[0], dry[1]);
    let stretch_s_wet = extrapolate(w1.r_ref, w1.lambda_s, w2.r_ref, w2.lambda_s, a_ref);
    let stretch_s_dry = extrapolate(y1.r_ref, y1.lambda_s, y2.r_ref, y2.lambda_s, a_ref);
    let stretch_phi = a / a_ref;
    let side = |law: &elastocap_model::Law, stretch_s: f64| {
        let (t_s_m, t_phi_m) = law.tensions(stretch_s, stretch_phi);
        Side {
            stretch_s,
            t_s_m,
            t_phi_m,
            contact_invariant: law.contact_invariant(stretch_s, stretch_phi),
        }
    };
    let wet = side(&model.wet_law, stretch_s_wet);
    let dry = side(&model.law, stretch_s_dry);
    let r = neumann::residual(j, theta_d, theta_wm, theta_dm, t_wm, t_dm);
    TriplePoint {
        theta_d,
        t_drop,
        contact_radius: a,
        height: xt[1],
        force_balance_residual: r[0].hypot(r[1]),
        membrane: Some(MembraneContact {
            theta_wm,
            theta_dm,
            t_wm,
            t_dm,
            wet,
            dry,
            stretch_phi,
            contact_reference: a_ref,
            contact_residual: (wet.contact_invariant - dry.contact_invariant).abs()
                / (dry.t_s_m * dry.stretch_s).abs(),
        }),
    }
}
