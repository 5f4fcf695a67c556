//! Figure points solved again by shooting (Appendix C): each quantity's
//! FE–shooting difference beside both solvers' error estimates (the
//! `verify` comparison).

use elastocap_model::{Quantity, Report, Scene};
use serde_json::json;

use crate::compare::{compare, shooting_report};

/// A figure point to cross-check.
#[derive(Debug, Clone)]
pub struct Pending {
    pub label: String,
    pub scene: Scene,
    pub fe: Report,
}

/// Quantities quoted per point.
const QUOTED: [Quantity; 6] = [
    Quantity::ThetaD,
    Quantity::ThetaWm,
    Quantity::ThetaDm,
    Quantity::TWm,
    Quantity::TDm,
    Quantity::ContactRadius,
];

/// Shoot every pending point and compare.
pub fn run(pending: &[Pending]) -> serde_json::Value {
    let rows: Vec<serde_json::Value> = pending
        .iter()
        .map(|p| match shooting_report(&p.scene) {
            Ok(sh) => {
                let rows = compare(&p.fe, &sh);
                let all_pass = rows.iter().all(|r| r.pass);
                let quoted: Vec<_> = rows
                    .iter()
                    .filter(|r| QUOTED.contains(&r.quantity))
                    .collect();
                json!({
                    "point": p.label,
                    "all_pass": all_pass,
                    "max_ratio_to_fe_estimate": rows
                        .iter()
                        .filter(|r| r.fe_error_estimate > 0.0)
                        .map(|r| r.difference / r.fe_error_estimate)
                        .fold(0.0, f64::max),
                    "quantities": quoted,
                })
            }
            Err(e) => json!({"point": p.label, "all_pass": false, "shooting": e.to_string()}),
        })
        .collect();
    serde_json::Value::Array(rows)
}

/// One line: how many points agree within the error estimates.
pub fn summary(checks: &serde_json::Value) -> String {
    let list = checks.as_array().map_or(&[][..], |v| v.as_slice());
    let pass = list.iter().filter(|c| c["all_pass"] == true).count();
    format!(
        "cross-check: {pass} of {} figure points agree with shooting within 3 x (FE + shooting error estimates)",
        list.len()
    )
}
