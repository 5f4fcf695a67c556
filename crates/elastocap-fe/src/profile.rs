//! The [`Profile`] of a solution (`--profile`): the three curves node by
//! node (the drop alone on a rigid substrate); nodal lambda_s (and the
//! tensions, from each part's law) are the means of the adjacent
//! elements', one-sided at the ends; the stretches from the unstretched
//! state when lambda_0 is known.

use elastocap_model::{Curve, MembraneLaw, Profile, ProfileRow};

use crate::mesh::Part;
use crate::solution::Solution;
use crate::triple_point::membrane_elements;

/// The solution's profile.
pub fn profile(sol: &Solution) -> Profile {
    let c = sol.mesh.curves(&sol.u);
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
    let Some(model) = sol.problem.membrane.as_ref() else {
        // a rigid substrate: the drop alone
        return Profile {
            j: sol.problem.j,
            rows,
        };
    };
    let total = |x: f64| model.lambda0.map(|l0| l0 * x);
    let els = membrane_elements(&sol.problem, &sol.mesh, &sol.u);
    let stretch = |part: Part| -> Vec<f64> {
        els.iter()
            .filter(|e| e.part == part)
            .map(|e| e.lambda_s)
            .collect()
    };
    let nodal = |ls: &[f64], i: usize| -> f64 {
        if i == 0 {
            ls[0]
        } else if i == ls.len() {
            ls[ls.len() - 1]
        } else {
            0.5 * (ls[i - 1] + ls[i])
        }
    };
    for (curve, part, pts, refs) in [
        (Curve::Wet, Part::Wet, &c.wet, &c.wet_reference),
        (Curve::Dry, Part::Dry, &c.dry, &c.dry_reference),
    ] {
        let ls = stretch(part);
        for (i, (x, s)) in pts.iter().zip(arc(pts)).enumerate() {
            let rr = refs[i];
            let lambda_s = nodal(&ls, i);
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
        j: sol.problem.j,
        rows,
    }
}

/// The profile as CSV.
pub fn csv(sol: &Solution) -> String {
    profile(sol).to_csv()
}
