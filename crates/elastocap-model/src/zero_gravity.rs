//! The closed-form equilibrium without gravity (derived in docs/theory.md §2).
//!
//! Without gravity the pressure is uniform: the drop and the wet membrane are
//! spherical caps, the dry membrane is flat (theta_dm = 0, the dry membrane
//! carries no vertical load), the triple point obeys Neumann's triangle (2.27)
//! with T_wm = T^m + gamma_sl + gamma_sv, T_dm = T^m + 2 gamma_sv (5.13), and
//! (V, T0) fix T^m through (3.15): T^m = T0^m (1 + a^2 tan^2(theta_wm / 2)).

use crate::scene::Scene;

/// The zero-gravity equilibrium.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZeroGravity {
    /// drop angle theta_d (rad)
    pub theta_d: f64,
    /// wet-membrane angle theta_wm at the triple point (rad)
    pub theta_wm: f64,
    /// dry-membrane angle theta_dm (rad): 0, the dry membrane is flat
    pub theta_dm: f64,
    /// uniform mechanical tension T^m, from (3.15)
    pub t_m: f64,
    /// wet-membrane total tension T_wm = T^m + gamma_sl + gamma_sv (5.13)
    pub t_wm: f64,
    /// dry-membrane total tension T_dm = T^m + 2 gamma_sv (5.13)
    pub t_dm: f64,
    /// contact radius a
    pub contact_radius: f64,
    /// reference radius A of the contact circle, from uniform T^m: r^2 = k R^2 + 1 - k on the flat dry part
    pub contact_reference: f64,
    /// beta = sin(theta_d) / a
    pub apex_curvature: f64,
    /// Laplace pressure 2 beta
    pub pressure: f64,
    /// meridional stretch at the triple point (continuous), k A / a with k = T^m / T0^m
    pub stretch_s: f64,
    /// height of the drop apex above (sessile) or below (pendent) the clamp plane, signed (z up)
    pub apex_height: f64,
    /// height of the wet membrane's centre (z up)
    pub membrane_centre_height: f64,
}

/// Why no zero-gravity equilibrium exists.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ZeroGravityError {
    /// T_wm + T_dm < 1 at every admissible T^m: the triangle cannot close.
    TriangleOpen,
    /// The contact circle would reach the clamp (a >= 1).
    ReachesClamp,
}

/// Volume of a spherical cap of base radius a and contact angle theta, over pi a^3.
pub fn cap_volume_factor(theta: f64) -> f64 {
    // 2 - 3c + c^3 = (1 - c)^2 (2 + c) with 1 - c = 2 sin^2(theta/2): no
    // cancellation at small angles
    let (s, c) = theta.sin_cos();
    let h = 2.0 * (0.5 * theta).sin().powi(2);
    h * h * (2.0 + c) / (3.0 * s * s * s)
}

struct Branch {
    theta_d: f64,
    theta_wm: f64,
    a: f64,
}

fn branch(j: f64, t_m: f64, gsv: f64, gsl: f64, volume: f64) -> Option<Branch> {
    let t_wm = t_m + gsv + gsl;
    let t_dm = t_m + 2.0 * gsv;
    if t_wm <= 0.0 || t_dm <= 0.0 {
        return None;
    }
    // theta_dm = 0 in (2.27): cos theta_d = (T_dm^2 + 1 - T_wm^2) / (2 T_dm)
    let c = (t_dm * t_dm + 1.0 - t_wm * t_wm) / (2.0 * t_dm);
    if !(c > -1.0 && c < 1.0) {
        return None;
    }
    let theta_d = c.acos();
    let theta_wm = (j * theta_d.sin()).atan2(t_dm - c);
    let f = cap_volume_factor(theta_d) + cap_volume_factor(theta_wm.abs());
    let a = (volume / (std::f64::consts::PI * f)).cbrt();
    Some(Branch {
        theta_d,
        theta_wm,
        a,
    })
}

/// Solve the zero-gravity equilibrium of `scene` (its gravity table is ignored).
pub fn solve(scene: &Scene) -> Result<ZeroGravity, ZeroGravityError> {
    let j = scene.j();
    let (gsv, gsl) = (scene.gamma_sv(), scene.gamma_sl());
    let t0m = scene.mechanical_pretension();
    let v = scene.volume();
    // g(T) = T - T0m (1 + a^2 tan^2(theta_wm/2)) on the closure domain; g(T0m) <= 0.
    let g = |t: f64| {
        branch(j, t, gsv, gsl, v).map(|b| {
            let q = (0.5 * b.theta_wm).tan();
            t - t0m * (1.0 + b.a * b.a * q * q)
        })
    };
    let mut lo = t0m;
    if g(lo).is_none() {
        // below the closure threshold: find the smallest closing T^m above T0m
        let mut hi = t0m.max(1.0) * 2.0 + 1.0;
        if g(hi).is_none() {
            return Err(ZeroGravityError::TriangleOpen);
        }
        let mut bad = lo;
        for _ in 0..200 {
            let mid = 0.5 * (bad + hi);
            if g(mid).is_some() {
                hi = mid
            } else {
                bad = mid
            }
        }
        lo = hi;
        // at the threshold the drop engulfs the membrane: g(lo) > 0 means no root
        if g(lo).is_some_and(|x| x > 0.0) {
            return Err(ZeroGravityError::TriangleOpen);
        }
    }
    let mut hi = lo;
    let mut step = lo.max(1e-3);
    while g(hi).is_some_and(|x| x < 0.0) {
        hi += step;
        step *= 2.0;
        if !hi.is_finite() {
            return Err(ZeroGravityError::TriangleOpen);
        }
    }
    let (mut a, mut b) = (lo, hi);
    for _ in 0..300 {
        let mid = 0.5 * (a + b);
        if mid == a || mid == b {
            break;
        }
        match g(mid) {
            Some(x) if x < 0.0 => a = mid,
            _ => b = mid,
        }
    }
    let t_m = 0.5 * (a + b);
    let br = branch(j, t_m, gsv, gsl, v).ok_or(ZeroGravityError::TriangleOpen)?;
    if br.a >= 1.0 {
        return Err(ZeroGravityError::ReachesClamp);
    }
    let k = t_m / t0m;
    let contact_reference = ((br.a * br.a - 1.0 + k) / k).sqrt();
    let beta = br.theta_d.sin() / br.a;
    // cap heights: h = a tan(theta/2); the drop apex lies on the liquid side (sign j),
    // the wet membrane's centre on the other side for theta_wm > 0 (sag) when sessile.
    let apex_height = j * br.a * (0.5 * br.theta_d).tan();
    let membrane_centre_height = -br.a * (0.5 * br.theta_wm).tan();
    Ok(ZeroGravity {
        theta_d: br.theta_d,
        theta_wm: br.theta_wm,
        theta_dm: 0.0,
        t_m,
        t_wm: t_m + gsv + gsl,
        t_dm: t_m + 2.0 * gsv,
        contact_radius: br.a,
        contact_reference,
        apex_curvature: beta,
        pressure: 2.0 * beta,
        stretch_s: k * contact_reference / br.a,
        apex_height,
        membrane_centre_height,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neumann;

    fn scene(kind: &str, extra: &str) -> Scene {
        Scene::from_toml_str(&format!(
            "kind = \"{kind}\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n{extra}"
        ))
        .unwrap()
    }

    #[test]
    fn cap_volume_factor_is_accurate_at_small_angles() {
        // pi a^3 f(theta) -> pi a^3 theta / 4 as theta -> 0
        for th in [1e-8, 1e-5, 1e-3] {
            let f = cap_volume_factor(th);
            assert!((f / (th / 4.0) - 1.0).abs() < 1e-5, "{th}: {f}");
        }
        let th = 1.2f64;
        let (s, c) = th.sin_cos();
        let direct = (2.0 - 3.0 * c + c * c * c) / (3.0 * s * s * s);
        assert!((cap_volume_factor(th) - direct).abs() < 1e-15);
    }

    #[test]
    fn closed_form_is_self_consistent() {
        for kind in ["sessile", "pendent"] {
            for extra in ["", "[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n"] {
                let s = scene(kind, extra);
                let z = solve(&s).unwrap();
                let j = s.j();
                let r = neumann::residual(j, z.theta_d, z.theta_wm, z.theta_dm, z.t_wm, z.t_dm);
                assert!(r[0].abs() < 1e-12 && r[1].abs() < 1e-12);
                let vol = std::f64::consts::PI
                    * z.contact_radius.powi(3)
                    * (cap_volume_factor(z.theta_d) + cap_volume_factor(z.theta_wm.abs()));
                assert!((vol - 0.05).abs() < 1e-12);
                // (3.15) with Omega = a^2/(1+cos th_wm) + (1 - a^2)/2
                let a = z.contact_radius;
                let omega = a * a / (1.0 + z.theta_wm.cos()) + 0.5 * (1.0 - a * a);
                let t0 = z.t_m / (2.0 * omega) + 2.0 * s.gamma_sv();
                assert!((t0 - 1.5).abs() < 1e-10, "{t0}");
                assert!(j * z.theta_wm > 0.0);
            }
        }
    }
}
