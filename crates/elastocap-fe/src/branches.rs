//! `--all-branches`: the stationary points found from a spread of starts.
//!
//! Where a scene has several equilibria (pendent drops near their maximum
//! volume) the inertia-controlled solver returns a minimum; plain Newton
//! (no inertia control, full steps) from caps of many angles also lands on
//! saddles and maxima of H_T. Each distinct stationary point is listed with
//! its energy and KKT inertia, lowest energy first.

use elastocap_model::{Report, Scene};

use crate::newton::{Settings, Solution, Solver};

/// One stationary point.
#[derive(Debug, Clone)]
pub struct StationaryPoint {
    pub report: Report,
    /// initial cap angles (deg) and solver modes that reached it
    pub found_from: Vec<String>,
}

/// Initial cap angles tried, in degrees.
pub const START_ANGLES: [f64; 9] = [20.0, 35.0, 50.0, 65.0, 80.0, 95.0, 110.0, 125.0, 140.0];

/// Stationary points of `scene` from caps at [`START_ANGLES`], with and without inertia control.
pub fn stationary_points(scene: &Scene) -> Vec<StationaryPoint> {
    let mut found: Vec<(Solution, StationaryPoint)> = Vec::new();
    for &angle in &START_ANGLES {
        for controlled in [true, false] {
            let mut settings = Settings::from_scene(scene);
            settings.initial_angle_deg = Some(angle);
            settings.inertia_correction = controlled;
            settings.continuation = controlled;
            let Ok(sol) = Solver::new(settings).solve(scene, None) else {
                continue;
            };
            if !sol.converged() {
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
            let same = found.iter_mut().find(|(s, p)| {
                (s.energy - sol.energy).abs() <= 1e-7 * sol.energy.abs().max(1.0)
                    && (p.report.theta_d_deg - rep.theta_d_deg).abs() < 1e-3
            });
            match same {
                Some((_, p)) => p.found_from.push(label),
                None => found.push((
                    sol,
                    StationaryPoint {
                        report: rep,
                        found_from: vec![label],
                    },
                )),
            }
        }
    }
    let mut out: Vec<StationaryPoint> = found.into_iter().map(|(_, p)| p).collect();
    out.sort_by(|a, b| a.report.energy.total_cmp(&b.report.energy));
    out
}
