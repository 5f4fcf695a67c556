//! The default initial guess: a spherical cap at the Young angle (90 deg
//! without surface energies) on the flat pre-stretched membrane.

use elastocap_model::zero_gravity::cap_volume_factor;
use elastocap_model::Scene;

use crate::mesh::{DropGuide, Layout, Mesh};
use crate::newton::SolveError;

/// Smallest volume the solver resolves (contact radius ~ 1e-4 r0).
pub const MIN_VOLUME: f64 = 1e-12;

/// Largest contact radius the flat-membrane guess may have.
const A_MAX: f64 = 0.75;

/// The drop's share of the elements (from the default cap, whatever the
/// initial angle, so that the discretization does not depend on the start):
/// three quarters split between drop and
/// wet membrane in proportion to the cap's arc length and contact radius.
pub fn drop_share(scene: &Scene, angle_deg: Option<f64>) -> f64 {
    let theta = cap_angle(scene, angle_deg).unwrap_or(std::f64::consts::FRAC_PI_2);
    let arc = theta / theta.sin();
    0.75 * arc / (arc + 1.0)
}

fn cap_angle(scene: &Scene, angle_deg: Option<f64>) -> Result<f64, SolveError> {
    let v = scene.volume;
    let mut theta = match (angle_deg, scene.surface) {
        (Some(d), _) => d.to_radians(),
        (None, Some(s)) => s.young_angle(),
        (None, None) => std::f64::consts::FRAC_PI_2,
    };
    if !(theta > 0.0 && theta < std::f64::consts::PI) {
        return Err(SolveError::InitialGuess(format!(
            "initial cap angle {} deg must lie strictly between 0 and 180",
            theta.to_degrees()
        )));
    }
    let radius = |th: f64| cap_radius(v, th);
    if radius(theta) > A_MAX {
        let hi_limit = 179f64.to_radians();
        if radius(hi_limit) > A_MAX {
            return Err(SolveError::InitialGuess(format!(
                "drop.volume = {v} is too large for a cap guess on the flat membrane (it would reach past r = {A_MAX})"
            )));
        }
        let (mut lo, mut hi) = (theta, hi_limit);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if radius(mid) > A_MAX {
                lo = mid
            } else {
                hi = mid
            }
        }
        theta = hi;
    }
    Ok(theta)
}

/// Contact radius of a spherical cap of volume `v` and contact angle `theta`.
fn cap_radius(v: f64, theta: f64) -> f64 {
    (v / (std::f64::consts::PI * cap_volume_factor(theta))).cbrt()
}

/// Mesh, unknowns and multiplier of the cap guess. If the cap at the
/// requested angle would reach past a = 0.75, the angle is raised until it
/// does not.
pub fn spherical_cap(
    scene: &Scene,
    layout: Layout,
    angle_deg: Option<f64>,
) -> Result<(Mesh, Vec<f64>, f64), SolveError> {
    let j = scene.kind.j();
    let v = scene.volume;
    if v < MIN_VOLUME {
        return Err(SolveError::InitialGuess(format!(
            "drop.volume = {v:e} is below {MIN_VOLUME:e}: the contact radius would be under 1e-4 r0, too small to resolve next to the clamp radius; use drop.volume >= {MIN_VOLUME:e}"
        )));
    }
    let theta = cap_angle(scene, angle_deg)?;
    let a = cap_radius(v, theta);
    let rd = a / theta.sin();
    let n = layout.n_drop;
    let pts: Vec<[f64; 2]> = (0..=n)
        .map(|i| {
            let phi = theta * i as f64 / n as f64;
            [rd * phi.sin(), j * rd * (phi.cos() - theta.cos())]
        })
        .collect();
    let mut pts = pts;
    pts[0][0] = 0.0;
    pts[n] = [a, 0.0];
    let z_apex = pts[0][1];
    let mesh = Mesh::new(layout, DropGuide::through(pts), a);
    let mut u = vec![0.0; layout.n_unknowns()];
    u[layout.r_t()] = a;
    u[layout.z_t()] = 0.0;
    u[layout.z_centre()] = 0.0;
    for i in 1..layout.n_wet {
        u[layout.wet_r(i)] = a * mesh.xi_wet[i];
    }
    for jn in 1..layout.n_dry {
        let (c, k) = mesh.dry_reference(jn);
        u[layout.dry_r(jn)] = c + k * a;
    }
    u[layout.contact_reference()] = a;
    // pressure at z = 0: Laplace pressure at the apex plus the hydrostatic head
    let beta = theta.sin() / a;
    let p = 2.0 * beta + scene.omega2.unwrap_or(0.0) * z_apex;
    Ok((mesh, u, p))
}
