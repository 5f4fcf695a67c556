//! `--profile`: the three curves as CSV (part, r, z, and for membrane nodes
//! R, lambda_s, lambda_phi; nodal lambda_s is the mean of the adjacent
//! elements', one-sided at the ends).

use crate::mesh::Part;
use crate::newton::Solution;
use crate::triple_point::membrane_elements;

pub fn csv(sol: &Solution) -> String {
    let c = sol.mesh.curves(&sol.u);
    let mut out = String::from("part,r,z,R,lambda_s,lambda_phi\n");
    for x in &c.drop {
        out.push_str(&format!("drop,{:.15e},{:.15e},,,\n", x[0], x[1]));
    }
    let els = membrane_elements(sol);
    let wet: Vec<f64> = els
        .iter()
        .filter(|e| e.0 == Part::Wet)
        .map(|e| e.2)
        .collect();
    let dry: Vec<f64> = els
        .iter()
        .filter(|e| e.0 == Part::Dry)
        .map(|e| e.2)
        .collect();
    let nodal = |ls: &[f64], i: usize| -> f64 {
        if i == 0 {
            ls[0]
        } else if i == ls.len() {
            ls[ls.len() - 1]
        } else {
            0.5 * (ls[i - 1] + ls[i])
        }
    };
    for (i, x) in c.wet.iter().enumerate() {
        let rr = c.wet_reference[i];
        let lphi = if i == 0 { nodal(&wet, 0) } else { x[0] / rr };
        out.push_str(&format!(
            "wet,{:.15e},{:.15e},{:.15e},{:.15e},{:.15e}\n",
            x[0],
            x[1],
            rr,
            nodal(&wet, i),
            lphi
        ));
    }
    for (i, x) in c.dry.iter().enumerate() {
        let rr = c.dry_reference[i];
        out.push_str(&format!(
            "dry,{:.15e},{:.15e},{:.15e},{:.15e},{:.15e}\n",
            x[0],
            x[1],
            rr,
            nodal(&dry, i),
            x[0] / rr
        ));
    }
    out
}
