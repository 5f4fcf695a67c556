//! Cosines of angles given in degrees, exact where they are rational.

/// cos of an angle in degrees, exact where the cosine is rational (multiples
/// of 60 and 90 degrees), so that gamma_sv - cos(theta_Y) is exactly 0 for
/// gamma_sv = 0, theta_Y = 90 or gamma_sv = 1/2, theta_Y = 60.
pub fn cos_deg(deg: f64) -> f64 {
    let r = deg.rem_euclid(360.0);
    match r {
        0.0 => 1.0,
        60.0 | 300.0 => 0.5,
        90.0 | 270.0 => 0.0,
        120.0 | 240.0 => -0.5,
        180.0 => -1.0,
        _ => deg.to_radians().cos(),
    }
}
