//! The triple point: Neumann's triangle (2.27).
//!
//! Uniform mechanical tension (5.13) fixes both membrane angles from the
//! drop angle, with the corrected closure of ERRATA item 1:
//! theta_k = -j theta_d + j arccos(c_k) (C1a,b for both j). For the
//! force-only family (§4, Appendix B) the wet tension and angle are given
//! and (2.27) yields T_dm and theta_dm as a vector sum (B1)–(B2).

use elastocap_model::neumann;

/// (theta_wm, theta_dm) from theta_d and the total tensions (C1a,b corrected);
/// `None` when 1, T_wm, T_dm cannot form a triangle.
pub fn closure(j: f64, theta_d: f64, t_wm: f64, t_dm: f64) -> Option<(f64, f64)> {
    neumann::membrane_angles(j, theta_d, t_wm, t_dm)
}

/// (T_dm, theta_dm) balancing the drop and the wet membrane, (2.27a,b):
/// T_dm (cos, sin)(theta_dm) = T_wm (cos, sin)(theta_wm) + (cos theta_d, -j sin theta_d).
pub fn dry_from_balance(j: f64, theta_d: f64, theta_wm: f64, t_wm: f64) -> (f64, f64) {
    let x = t_wm * theta_wm.cos() + theta_d.cos();
    let y = t_wm * theta_wm.sin() - j * theta_d.sin();
    (x.hypot(y), y.atan2(x))
}

/// Norm of the (2.27) residual.
pub fn balance_residual(
    j: f64,
    theta_d: f64,
    theta_wm: f64,
    theta_dm: f64,
    t_wm: f64,
    t_dm: f64,
) -> f64 {
    let r = neumann::residual(j, theta_d, theta_wm, theta_dm, t_wm, t_dm);
    r[0].hypot(r[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vector_sum_inverts_the_closure() {
        for j in [1.0, -1.0] {
            let (t_wm, t_dm, th_d) = (1.24, 1.5, 1.1);
            let (wm, dm) = closure(j, th_d, t_wm, t_dm).unwrap();
            let (t, d) = dry_from_balance(j, th_d, wm, t_wm);
            assert!((t - t_dm).abs() < 1e-13 && (d - dm).abs() < 1e-13);
            assert!(balance_residual(j, th_d, wm, dm, t_wm, t_dm) < 1e-13);
        }
    }
}
