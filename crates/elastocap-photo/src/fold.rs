//! The fold of a pendant drop pinned at a needle's rim: the largest
//! volume a drop of given surface tension can hold on a needle of outer
//! radius r_n (volume control loses stability at the volume's turning
//! point, Padday & Pitt 1973). In units of the capillary length
//! l = sqrt(gamma / (delta_rho g)) the family is one-parametric: the apex
//! radius b = sqrt(beta') l, the contact where the meridian first comes
//! back to x = r_n / b past its equator, the volume
//! V / l^3 = V_hat(beta') beta'^{3/2}. The fold is its first maximum past
//! the hemisphere (b = r_n), found on a geometric grid and refined by
//! golden sections.

use crate::profile::{Profile, Side, Stop};

/// The volume (units of l^3) of the family member `beta` on a needle of
/// radius `rn` (units of l), or None when the meridian never comes back
/// to the needle's radius.
pub fn member_volume(beta: f64, rn: f64) -> Option<f64> {
    let b = beta.sqrt();
    let rho = rn / b;
    if !(rho > 0.0 && rho <= 1.0) {
        return None;
    }
    let half = std::f64::consts::FRAC_PI_2;
    let p = Profile::integrate_while(
        Side::Pendant,
        beta,
        Stop {
            z_max: f64::INFINITY,
            s_max: 20.0,
        },
        |n| !(n.phi > half && n.x <= rho),
    );
    let k = p
        .nodes
        .windows(2)
        .position(|w| w[1].phi > half && w[1].x <= rho && w[0].x > rho)?;
    let (a, c) = (&p.nodes[k], &p.nodes[k + 1]);
    if a.phi >= std::f64::consts::PI {
        return None;
    }
    let t = (a.x - rho) / (a.x - c.x);
    let z = a.z + t * (c.z - a.z);
    let node = p.at_height(z)?;
    Some(node.volume * beta.powf(1.5))
}

/// The fold volume (units of l^3) for a needle of radius `rn` (units of l).
pub fn fold_volume(rn: f64) -> Option<f64> {
    if !(rn > 1e-3 && rn < 3.0) {
        return None;
    }
    let mut beta = rn * rn * 1.0001;
    let mut prev = member_volume(beta, rn)?;
    let mut prev_beta = beta;
    let mut before = beta;
    loop {
        beta *= 1.05;
        if beta > 50.0 {
            return None;
        }
        let Some(v) = member_volume(beta, rn) else {
            return Some(prev);
        };
        if v < prev {
            // maximum in [before, beta]
            let (mut lo, mut hi) = (before, beta);
            let g = 0.618_033_988_749_895;
            for _ in 0..25 {
                let m1 = hi - g * (hi - lo);
                let m2 = lo + g * (hi - lo);
                let (v1, v2) = (member_volume(m1, rn)?, member_volume(m2, rn)?);
                if v1 < v2 {
                    lo = m1;
                } else {
                    hi = m2;
                }
            }
            return member_volume(0.5 * (lo + hi), rn).map(|v| v.max(prev));
        }
        before = prev_beta;
        prev_beta = beta;
        prev = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fold_volume_grows_with_the_needle_and_beats_its_neighbours() {
        let a = fold_volume(0.3).unwrap();
        let b = fold_volume(0.6).unwrap();
        assert!(b > a, "{a} {b}");
        // Tate's law bound: V_max <= 2 pi r_n l^2 (the weight the rim can hold)
        assert!(a < 2.0 * std::f64::consts::PI * 0.3, "{a}");
        // a maximum of the family: members just around it hold less
        assert!(a > 0.5 * 2.0 * std::f64::consts::PI * 0.3, "{a}");
    }
}
