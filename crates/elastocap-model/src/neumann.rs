//! The triple-point force balance (2.27), Neumann's triangle, with the
//! corrected closure of ERRATA item 1 (valid for sessile and pendent drops).

/// Residual of (2.27a,b) with the liquid–air tension 1:
/// `T_dm cos th_dm - cos th_d - T_wm cos th_wm` and
/// `T_dm sin th_dm + j sin th_d - T_wm sin th_wm`.
pub fn residual(
    j: f64,
    theta_d: f64,
    theta_wm: f64,
    theta_dm: f64,
    t_wm: f64,
    t_dm: f64,
) -> [f64; 2] {
    [
        t_dm * theta_dm.cos() - theta_d.cos() - t_wm * theta_wm.cos(),
        t_dm * theta_dm.sin() + j * theta_d.sin() - t_wm * theta_wm.sin(),
    ]
}

/// The cosines that close the triangle of sides 1, T_wm, T_dm (ERRATA item 1):
/// `cos(th_d + j th_wm) = c_wm`, `cos(th_dm + j th_d) = c_dm`.
/// `None` when the three tensions cannot form a triangle.
pub fn closure_cosines(t_wm: f64, t_dm: f64) -> Option<(f64, f64)> {
    let c_wm = (t_dm * t_dm - t_wm * t_wm - 1.0) / (2.0 * t_wm);
    let c_dm = (t_dm * t_dm + 1.0 - t_wm * t_wm) / (2.0 * t_dm);
    if t_wm > 0.0 && t_dm > 0.0 && c_wm.abs() <= 1.0 && c_dm.abs() <= 1.0 {
        Some((c_wm, c_dm))
    } else {
        None
    }
}

/// [`closure_cosines`] for one uniform mechanical tension T^m (5.13):
/// T_wm = T^m + gamma_wet, T_dm = T^m + gamma_dry, with the difference
/// T_dm^2 - T_wm^2 = (gamma_dry - gamma_wet)(T_dm + T_wm) formed exactly, so
/// that at large tensions (1e5) rounding cannot open a closed triangle.
pub fn closure_cosines_uniform(t_m: f64, gamma_wet: f64, gamma_dry: f64) -> Option<(f64, f64)> {
    let (t_wm, t_dm) = (t_m + gamma_wet, t_m + gamma_dry);
    let diff = (gamma_dry - gamma_wet) * (t_dm + t_wm);
    let c_wm = (diff - 1.0) / (2.0 * t_wm);
    let c_dm = (diff + 1.0) / (2.0 * t_dm);
    if t_wm > 0.0 && t_dm > 0.0 && c_wm.abs() <= 1.0 && c_dm.abs() <= 1.0 {
        Some((c_wm, c_dm))
    } else {
        None
    }
}

/// Membrane angles from the drop angle and the two total tensions:
/// th_k = -j th_d + j arccos(c_k) (ERRATA item 1). Returns (th_wm, th_dm).
pub fn membrane_angles(j: f64, theta_d: f64, t_wm: f64, t_dm: f64) -> Option<(f64, f64)> {
    let (c_wm, c_dm) = closure_cosines(t_wm, t_dm)?;
    Some((
        -j * theta_d + j * c_wm.acos(),
        -j * theta_d + j * c_dm.acos(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closure_satisfies_balance_for_both_kinds_and_any_rotation() {
        for j in [1.0, -1.0] {
            for &(t_wm, t_dm) in &[(1.2, 1.46), (2.0, 2.1), (1.0, 1.0), (0.8, 0.5)] {
                for th_d in [0.1, 0.9, 1.4, 2.2] {
                    let (wm, dm) = membrane_angles(j, th_d, t_wm, t_dm).unwrap();
                    let r = residual(j, th_d, wm, dm, t_wm, t_dm);
                    assert!(r[0].abs() < 1e-12 && r[1].abs() < 1e-12, "{r:?} j={j}");
                }
            }
        }
    }

    #[test]
    fn uniform_closure_is_exact_at_large_tensions() {
        // gamma_sv = 0.5, Young 175 deg: T_dm - T_wm = cos 175 deg, T ~ 1e5
        let (gsv, gsl) = (0.5, 0.5 - 175f64.to_radians().cos());
        let (c_wm, _) = closure_cosines_uniform(1e5, gsv + gsl, 2.0 * gsv).unwrap();
        assert!((c_wm - 175f64.to_radians().cos()).abs() < 1e-4);
        assert!(closure_cosines_uniform(0.2, 0.0, 0.0).is_none());
    }

    #[test]
    fn open_triangle_is_none() {
        assert!(closure_cosines(0.2, 0.2).is_none());
        assert!(closure_cosines(1.0, 2.5).is_none());
    }
}
