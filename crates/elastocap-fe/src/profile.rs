//! The [`Profile`] of a solution (`--profile`): the three curves node by
//! node (the drop alone on a rigid substrate); nodal lambda_s (and the
//! tensions, from each part's law) are the means of the adjacent
//! elements', extrapolated from the last two at the triple point and
//! one-sided at the axis and the clamp; the stretches from the unstretched
//! state when lambda_0 is known.

use elastocap_model::{Curve, MembraneLaw, Profile, ProfileRow};

use crate::mesh::Part;
use crate::solution::Solution;
use crate::triple_point::membrane_elements;

/// The solution's profile.
pub fn profile(sol: &Solution) -> Profile {
    let c = sol.state.mesh.curves(&sol.state.u);
    let mut rows = Vec::with_capacity(c.drop.len() + c.wet.len() + c.dry.len());
    let arc = |pts: &[[f64; 2]]| -> Vec<f64> {
        let mut s = vec![0.0; pts.len()];
        for i in 1..pts.len() {
            s[i] = s[i - 1] + (pts[i][0] - pts[i - 1][0]).hypot(pts[i][1] - pts[i - 1][1]);
        }
        s
    };
    for (x, s) in c.drop.iter().zip(arc(&c.drop)) {
        rows.push(ProfileRow {
            curve: Curve::Drop,
            s,
            r: x[0],
            z: x[1],
            r_ref: None,
            lambda_s: None,
            lambda_phi: None,
            t_s: None,
            t_phi: None,
            lambda_s_total: None,
            lambda_phi_total: None,
        });
    }
    let Some(model) = sol.state.problem.membrane.as_ref() else {
        // a rigid substrate: the drop alone
        return Profile {
            j: sol.state.problem.j,
            rows,
        };
    };
    let total = |x: f64| model.lambda0.map(|l0| l0 * x);
    let els = membrane_elements(&sol.state.problem, &sol.state.mesh, &sol.state.u);
    // (midpoint reference radius, lambda_s) of each element of a part
    let stretch = |part: Part| -> Vec<(f64, f64)> {
        els.iter()
            .filter(|e| e.part == part)
            .map(|e| (e.r_ref, e.lambda_s))
            .collect()
    };
    // the triple-point end: linear extrapolation from the two nearest
    // element midpoints (1.5 l_0 - 0.5 l_1 on a uniform mesh), as the
    // report's stretch_s_wet/dry; the axis and clamp ends: the end element's
    let nodal = |ls: &[(f64, f64)], i: usize, rr: f64, contact_end: bool| -> f64 {
        let n = ls.len();
        let ends = |k0: usize, k1: usize| {
            let ((x0, y0), (x1, y1)) = (ls[k0], ls[k1]);
            y0 + (y0 - y1) * (rr - x0) / (x0 - x1)
        };
        if i == 0 {
            if contact_end && n >= 2 {
                ends(0, 1)
            } else {
                ls[0].1
            }
        } else if i == n {
            if contact_end && n >= 2 {
                ends(n - 1, n - 2)
            } else {
                ls[n - 1].1
            }
        } else {
            0.5 * (ls[i - 1].1 + ls[i].1)
        }
    };
    for (curve, part, pts, refs) in [
        (Curve::Wet, Part::Wet, &c.wet, &c.wet_reference),
        (Curve::Dry, Part::Dry, &c.dry, &c.dry_reference),
    ] {
        let ls = stretch(part);
        let last = pts.len() - 1;
        for (i, (x, s)) in pts.iter().zip(arc(pts)).enumerate() {
            let rr = refs[i];
            // the wet curve ends, the dry curve starts, at the triple point
            let contact_end = (part == Part::Wet && i == last) || (part == Part::Dry && i == 0);
            let lambda_s = nodal(&ls, i, rr, contact_end);
            // on the axis lambda_phi = lambda_s (isotropy at the centre)
            let lambda_phi = if rr > 0.0 { x[0] / rr } else { lambda_s };
            let (t_s, t_phi) = model.law_of(part).tensions(lambda_s, lambda_phi);
            rows.push(ProfileRow {
                curve,
                s,
                r: x[0],
                z: x[1],
                r_ref: Some(rr),
                lambda_s: Some(lambda_s),
                lambda_phi: Some(lambda_phi),
                t_s: Some(t_s),
                t_phi: Some(t_phi),
                lambda_s_total: total(lambda_s),
                lambda_phi_total: total(lambda_phi),
            });
        }
    }
    Profile {
        j: sol.state.problem.j,
        rows,
    }
}

/// The profile as CSV.
pub fn csv(sol: &Solution) -> String {
    profile(sol).to_csv()
}
