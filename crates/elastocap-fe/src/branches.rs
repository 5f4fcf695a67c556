//! `--all-branches`: the stationary points found from a spread of starts.
//!
//! Where a scene has several equilibria (pendent drops near their maximum
//! volume) the inertia-controlled solver returns a minimum; plain Newton
//! (no inertia control, full steps) from caps of many angles also lands on
//! saddles and maxima of H_T. Each distinct stationary point is listed with
//! its energy and KKT inertia, lowest energy first. Every start uses the
//! same mesh (the mesh depends on the scene only), so one stationary point
//! found from several starts is recognized as one.

use elastocap_model::{Quantity, Report, Scene};

use crate::request::Request;
use crate::settings::Settings;
use crate::solver::Solver;

/// One stationary point.
#[derive(Debug, Clone)]
pub struct StationaryPoint {
    /// the stationary point's report (energy, shape quantities, stability)
    pub report: Report,
    /// initial cap angles (deg) and solver modes that reached it
    pub found_from: Vec<String>,
}

/// Initial cap angles tried, in degrees.
pub const START_ANGLES: [f64; 9] = [20.0, 35.0, 50.0, 65.0, 80.0, 95.0, 110.0, 125.0, 140.0];

/// Two reports describe the same stationary point: the drop angle within
/// 1e-3 deg (or 20 times its error estimate) and the energy within 1e-7
/// relative (or 20 times its error estimate).
fn same(a: &Report, b: &Report) -> bool {
    let est = |q: Quantity| a.error_of(q).max(b.error_of(q));
    let tol = |q: Quantity, floor: f64| {
        let e = est(q);
        if e.is_finite() {
            floor.max(20.0 * e)
        } else {
            floor
        }
    };
    (a.theta_d_deg - b.theta_d_deg).abs() <= tol(Quantity::ThetaD, 1e-3)
        && (a.energy - b.energy).abs() <= tol(Quantity::Energy, 1e-7 * a.energy.abs().max(1.0))
}

/// Stationary points of `scene` from caps at [`START_ANGLES`], with and without inertia control.
pub fn stationary_points(scene: &Scene) -> Vec<StationaryPoint> {
    let mut found: Vec<StationaryPoint> = Vec::new();
    for &angle in &START_ANGLES {
        for controlled in [true, false] {
            let settings = Settings::default()
                .with_inertia_correction(controlled)
                .with_continuation(controlled);
            let Ok(mut solver) = Solver::new(settings) else {
                continue;
            };
            // every start on the scene's one mesh (no refinement)
            let request = Request::new(scene)
                .with_initial_angle_deg(angle)
                .with_elements(scene.elements());
            let Ok(sol) = solver.solve_request(&request) else {
                continue;
            };
            if !sol.equilibrium() {
                continue;
            }
            let label = format!(
                "{angle} deg cap, {}",
                if controlled {
                    "inertia-controlled"
                } else {
                    "plain Newton"
                }
            );
            let rep = crate::report::report(&sol);
            match found.iter_mut().find(|p| same(&p.report, &rep)) {
                Some(p) => {
                    p.found_from.push(label);
                    if p.report.errors.is_none() && rep.errors.is_some() {
                        p.report = rep;
                    }
                }
                None => found.push(StationaryPoint {
                    report: rep,
                    found_from: vec![label],
                }),
            }
        }
    }
    found.sort_by(|a, b| a.report.energy.total_cmp(&b.report.energy));
    found
}
