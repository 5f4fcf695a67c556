//! The shape of a solution, node by node: the drop (apex to triple point),
//! the wet membrane (centre to triple point) and the dry membrane (triple
//! point to clamp), with the membrane's reference radius, stretches and
//! tensions — what `--profile` writes and what the plots draw.

use serde::{Deserialize, Serialize};

/// Which curve a node is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Curve {
    /// The drop's liquid–air surface, apex to triple point.
    Drop,
    /// The wet membrane under the drop, centre to triple point.
    Wet,
    /// The dry membrane, triple point to clamp.
    Dry,
}

impl Curve {
    /// The curve's name in `--profile` files: `drop`, `wet` or `dry`.
    pub fn name(self) -> &'static str {
        match self {
            Curve::Drop => "drop",
            Curve::Wet => "wet",
            Curve::Dry => "dry",
        }
    }
}

/// One node. Membrane quantities are `None` on the drop (and there are no
/// membrane rows on a rigid substrate).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ProfileRow {
    /// the curve the node is on
    pub curve: Curve,
    /// arc length along the curve from its start (the apex, the centre, the triple point)
    pub s: f64,
    /// radius, r / r0
    pub r: f64,
    /// height, z up from the clamp plane
    pub z: f64,
    /// reference (pre-stretched) radius R
    pub r_ref: Option<f64>,
    /// stretches from the pre-stretched state
    pub lambda_s: Option<f64>,
    /// circumferential stretch lambda_phi = r / R from the pre-stretched state
    pub lambda_phi: Option<f64>,
    /// mechanical tensions T_s^m, T_phi^m (2.6)
    pub t_s: Option<f64>,
    /// circumferential mechanical tension T_phi^m (2.6)
    pub t_phi: Option<f64>,
    /// stretches from the unstretched state, lambda_0 lambda_s and
    /// lambda_0 lambda_phi (2.9), when lambda_0 is known
    #[serde(default)]
    pub lambda_s_total: Option<f64>,
    /// lambda_0 lambda_phi, from the unstretched state (2.9)
    #[serde(default)]
    pub lambda_phi_total: Option<f64>,
}

/// A solution's three curves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    /// +1 sessile, -1 pendent
    pub j: f64,
    /// the nodes, drop first, then the wet and the dry membrane
    pub rows: Vec<ProfileRow>,
}

impl Profile {
    /// The (r, z) points of one curve, in order.
    pub fn points(&self, curve: Curve) -> Vec<[f64; 2]> {
        self.rows
            .iter()
            .filter(|r| r.curve == curve)
            .map(|r| [r.r, r.z])
            .collect()
    }

    /// The CSV of `--profile`: part, r, z, R, lambda_s, lambda_phi (the
    /// original columns first), then s, T_s^m, T_phi^m and the stretches
    /// from the unstretched state (empty where a quantity does not exist).
    pub fn to_csv(&self) -> String {
        let mut out = String::from(
            "part,r,z,R,lambda_s,lambda_phi,s,t_s,t_phi,lambda_s_total,lambda_phi_total\n",
        );
        let o = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:.15e}"));
        for r in &self.rows {
            out.push_str(&format!(
                "{},{:.15e},{:.15e},{},{},{},{:.15e},{},{},{},{}\n",
                r.curve.name(),
                r.r,
                r.z,
                o(r.r_ref),
                o(r.lambda_s),
                o(r.lambda_phi),
                r.s,
                o(r.t_s),
                o(r.t_phi),
                o(r.lambda_s_total),
                o(r.lambda_phi_total)
            ));
        }
        out
    }
}
