//! The fold of a pendant drop pinned at a needle's rim: the largest
//! volume a drop of given surface tension can hold on a needle of outer
//! radius r_n (volume control loses stability at the volume's turning
//! point, Padday & Pitt 1973). In units of the capillary length
//! l = sqrt(gamma / (delta_rho g)) the family is one-parametric: the apex
//! radius b = sqrt(beta') l, the contact where the meridian first comes
//! back to x = r_n / b past its equator, the volume
//! V / l^3 = V_hat(beta') beta'^{3/2}. The fold is its first maximum past
//! the hemisphere (b = r_n) along the connected family, found on a
//! geometric grid and refined by golden sections.

use crate::profile::{Profile, Side, Stop};

/// The volume (units of l^3) of the family member `beta` on a needle of
/// radius `rn` (units of l) whose contact is the meridian's `crossing`-th
/// passage through x = r_n / b past its equator (1: on the way in, the
/// drop's side; 2: out again past the neck), or None without it.
pub fn member_volume_at(beta: f64, rn: f64, crossing: usize) -> Option<f64> {
    let b = beta.sqrt();
    let rho = rn / b;
    if !(rho > 0.0 && rho <= 1.0) {
        return None;
    }
    let half = std::f64::consts::FRAC_PI_2;
    let mut seen = 0usize;
    let mut prev_x = f64::NAN;
    let mut past_equator = false;
    let p = Profile::integrate_while(
        Side::Pendant,
        beta,
        Stop {
            z_max: f64::INFINITY,
            s_max: 20.0,
        },
        |n| {
            past_equator |= n.phi > half;
            if past_equator && prev_x.is_finite() && (prev_x - rho) * (n.x - rho) <= 0.0 {
                seen += 1;
            }
            prev_x = n.x;
            seen < crossing
        },
    );
    if seen < crossing {
        return None;
    }
    let k = p.nodes.len() - 2;
    let (a, c) = (&p.nodes[k], &p.nodes[k + 1]);
    if a.phi >= std::f64::consts::PI || c.z <= a.z {
        return None;
    }
    let t = ((a.x - rho) / (a.x - c.x)).clamp(0.0, 1.0);
    let z = a.z + t * (c.z - a.z);
    let node = p.at_height(z)?;
    Some(node.volume * beta.powf(1.5))
}

/// The member on the drop's side ([`member_volume_at`], crossing 1).
pub fn member_volume(beta: f64, rn: f64) -> Option<f64> {
    member_volume_at(beta, rn, 1)
}

/// Golden sections for the maximum of `f` on [lo, hi].
fn golden(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> Option<f64>) -> Option<f64> {
    let g = 0.618_033_988_749_895;
    for _ in 0..18 {
        let m1 = hi - g * (hi - lo);
        let m2 = lo + g * (hi - lo);
        if f(m1)? < f(m2)? {
            lo = m1;
        } else {
            hi = m2;
        }
    }
    f(0.5 * (lo + hi))
}

/// The fold volume (units of l^3) for a needle of radius `rn` (units of l):
/// the first maximum of the volume along the connected family, from the
/// hemisphere with b growing (crossing 1) and, where those members end
/// (the neck has narrowed to the needle), on with b shrinking again
/// (crossing 2).
pub fn fold_volume(rn: f64) -> Option<f64> {
    if !(rn > 1e-3 && rn < 3.0) {
        return None;
    }
    let f1 = |beta: f64| member_volume_at(beta, rn, 1);
    let f2 = |beta: f64| member_volume_at(beta, rn, 2);
    let mut beta = rn * rn * 1.0001;
    let (mut prev, mut prev_beta, mut before) = (f1(beta)?, beta, beta);
    loop {
        beta *= 1.06;
        if beta > 50.0 {
            return None;
        }
        match f1(beta) {
            Some(v) if v < prev => return golden(before, beta, f1).map(|v| v.max(prev)),
            Some(v) => {
                before = prev_beta;
                prev_beta = beta;
                prev = v;
            }
            None => break,
        }
    }
    // the members on the drop's side end where the neck narrows to the
    // needle (the meridian touches x = r_n): the family goes on through
    // that junction on the second crossing with b shrinking again
    let (mut lo, mut hi) = (prev_beta, prev_beta * 1.06);
    for _ in 0..18 {
        let m = 0.5 * (lo + hi);
        if f1(m).is_some() {
            lo = m;
        } else {
            hi = m;
        }
    }
    let mut prev = f1(lo)?.max(f2(lo).unwrap_or(0.0));
    let mut beta = lo;
    let mut before = beta;
    let mut last = beta;
    loop {
        beta /= 1.02;
        if beta <= rn * rn {
            return Some(prev);
        }
        match f2(beta) {
            Some(v) if v < prev => {
                return if before == lo {
                    Some(prev)
                } else {
                    golden(beta, before, f2).map(|v| v.max(prev))
                };
            }
            Some(v) => {
                before = last;
                last = beta;
                prev = v;
            }
            None => return Some(prev),
        }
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
        // the family's largest member: members on both crossings hold less
        let mut b = 0.3 * 1.001;
        while b < 1.5 {
            for c in [1, 2] {
                if let Some(v) = member_volume_at(b * b, 0.3, c) {
                    assert!(v <= a * (1.0 + 1e-3), "b {b} crossing {c}: {v} > {a}");
                }
            }
            b *= 1.01;
        }
    }
}
