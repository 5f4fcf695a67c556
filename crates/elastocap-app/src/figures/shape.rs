//! An FE equilibrium as the plot crate's to-scale [`Shape`].

use elastocap_fe::Solution;
use elastocap_model::{Curve, Report};
use elastocap_plot::Shape;

/// The drop, wet and dry curves of `solution` with its angles and `label`.
pub fn shape(solution: &Solution, report: &Report, label: String) -> Shape {
    let prof = elastocap_fe::profile::profile(solution);
    Shape {
        j: prof.j,
        drop: prof.points(Curve::Drop),
        wet: prof.points(Curve::Wet),
        dry: prof.points(Curve::Dry),
        theta_d_deg: report.theta_d_deg,
        theta_wm_deg: report.theta_wm_deg,
        theta_dm_deg: report.theta_dm_deg,
        label,
        rigid: solution.scene().is_rigid(),
        needle: false,
    }
}

/// The drop of a needle solve (`elastocap_fe::needle::solve`) in the
/// needle's units, hanging from the rim `(±1, 0)`, with its rim angle.
pub fn needle_shape(solution: &Solution, report: &Report, label: String) -> Shape {
    let prof = elastocap_fe::needle::profile(solution);
    Shape {
        j: prof.j,
        drop: prof.points(Curve::Drop),
        theta_d_deg: report.theta_d_deg,
        label,
        rigid: true,
        needle: true,
        ..Shape::default()
    }
}
