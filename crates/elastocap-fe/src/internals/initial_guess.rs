//! The default initial guess: a spherical cap at the Young angle (90 deg
//! without surface energies) on the flat pre-stretched membrane.

use elastocap_model::zero_gravity::cap_volume_factor;

use crate::mesh::{Guide, Layout, Mesh, MeshFamily};
use crate::problem::Problem;

/// Largest contact radius the flat-membrane guess may have.
const A_MAX: f64 = 0.75;

/// Why there is no cap guess for a scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GuessError {
    /// even a 179 deg cap of this volume reaches past r = 0.75: start from
    /// a smaller drop (continuation in volume)
    TooLarge {
        /// the drop volume V / r0^3 asked for
        volume: f64,
    },
}

/// The cap angle for `volume`: `angle` (or the problem's default), raised
/// until the cap's contact radius is at most 0.75.
fn cap_angle(volume: f64, angle: f64) -> Result<f64, GuessError> {
    let radius = |th: f64| cap_radius(volume, th);
    if radius(angle) <= A_MAX {
        return Ok(angle);
    }
    let hi_limit = 179f64.to_radians();
    if radius(hi_limit) > A_MAX {
        return Err(GuessError::TooLarge { volume });
    }
    let (mut lo, mut hi) = (angle, hi_limit);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if radius(mid) > A_MAX {
            lo = mid
        } else {
            hi = mid
        }
    }
    Ok(hi)
}

/// The layout of `elements` elements for `problem`: the drop's share from
/// the default cap (whatever the initial angle of a solve, so that starts
/// from different caps reach the same discrete minimum): three quarters
/// split between drop and wet membrane in proportion to the cap's arc
/// length and contact radius.
pub fn layout(problem: &Problem, elements: usize) -> Layout {
    let theta = cap_angle(problem.target_volume, problem.default_angle)
        .unwrap_or(std::f64::consts::FRAC_PI_2);
    let arc = theta / theta.sin();
    Layout::split(elements, 0.75 * arc / (arc + 1.0)).on_rigid(problem.membrane.is_none())
}

/// Contact radius of a spherical cap of volume `v` and contact angle `theta`.
pub fn cap_radius(v: f64, theta: f64) -> f64 {
    (v / (std::f64::consts::PI * cap_volume_factor(theta))).cbrt()
}

/// The angle of the spherical cap of volume `v` whose contact radius is
/// `a` (a pinned line's start), by bisection in (0.5, 179) deg: the cap's
/// radius falls with its angle. `None` when no cap in that range has it.
pub fn pinned_cap_angle(v: f64, a: f64) -> Option<f64> {
    let (mut lo, mut hi) = (0.5f64.to_radians(), 179f64.to_radians());
    if !(cap_radius(v, hi) <= a && a <= cap_radius(v, lo)) {
        return None;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if cap_radius(v, mid) > a {
            lo = mid
        } else {
            hi = mid
        }
    }
    Some(0.5 * (lo + hi))
}

/// The largest volume a cap guess exists for (a 179 deg cap of contact radius 0.75).
pub fn largest_cap_volume() -> f64 {
    let th = 179f64.to_radians();
    std::f64::consts::PI * A_MAX.powi(3) * cap_volume_factor(th)
}

/// The contact radius the mesh family of `problem` is graded for: the
/// default cap's (0.75 when no cap fits), so that the mesh depends on the
/// scene and the element count only — a warm-started re-solve and a cold
/// solve of the same scene use the same mesh.
pub fn reference_radius(problem: &Problem) -> f64 {
    let v = problem.target_volume;
    cap_angle(v, problem.default_angle).map_or(A_MAX, |th| cap_radius(v, th))
}

/// The mesh family of `problem` whose finest layout is `finest`: graded
/// for the default cap's contact radius ([`reference_radius`]).
pub fn family(problem: &Problem, finest: Layout) -> MeshFamily {
    MeshFamily::new(finest, reference_radius(problem))
}

/// How far (a factor either way) the contact radius of a state may be from
/// the one its mesh family was built for before it is better remeshed.
pub const FAMILY_DRIFT: f64 = 2.0;

/// Whether a state of contact radius `a` lies outside the range its mesh
/// family was built for ([`FAMILY_DRIFT`]): the dry grading's first
/// element then no longer matches the wet ones (it was a / n_wet at
/// `family.a_ref`).
pub fn family_drifted(family: &MeshFamily, a: f64) -> bool {
    let q = a / family.a_ref;
    !(1.0 / FAMILY_DRIFT..=FAMILY_DRIFT).contains(&q)
}

/// Mesh, unknowns and multiplier of the cap guess at the problem's volume.
/// `angle` (radians) defaults to the problem's; the mesh belongs to
/// `family` (the nested iteration's grading).
pub fn spherical_cap(
    problem: &Problem,
    layout: Layout,
    family: MeshFamily,
    angle: Option<f64>,
) -> Result<(Mesh, Vec<f64>, f64), GuessError> {
    let j = problem.j;
    let v = problem.target_volume;
    let theta = cap_angle(v, angle.unwrap_or(problem.default_angle))?;
    let a = cap_radius(v, theta);
    let rd = a / theta.sin();
    let n = layout.n_drop;
    let mut pts: Vec<[f64; 2]> = (0..=n)
        .map(|i| {
            let phi = theta * i as f64 / n as f64;
            [rd * phi.sin(), j * rd * (phi.cos() - theta.cos())]
        })
        .collect();
    pts[0][0] = 0.0;
    pts[n] = [a, 0.0];
    let z_apex = pts[0][1];
    // the flat membrane, each node at its label
    let (xi_wet, xi_dry) = family.labels(layout);
    let wet: Vec<[f64; 2]> = xi_wet.iter().map(|xi| [a * xi, 0.0]).collect();
    let dry: Vec<[f64; 2]> = xi_dry.iter().map(|xi| [xi + (1.0 - xi) * a, 0.0]).collect();
    let guides = [
        Guide::through(pts),
        Guide::through(wet.clone()),
        Guide::through(dry.clone()),
    ];
    let mesh = Mesh::new(layout, guides, family);
    let mut u = vec![0.0; layout.n_unknowns()];
    u[layout.r_t()] = a;
    u[layout.z_t()] = 0.0;
    u[layout.z_centre()] = 0.0;
    for i in 1..layout.n_wet {
        u[layout.wet_ref(i)] = wet[i][0];
    }
    for jn in 1..layout.n_dry {
        u[layout.dry_ref(jn)] = dry[jn][0];
    }
    u[layout.contact_reference()] = a;
    // pressure at z = 0: Laplace pressure at the apex plus the hydrostatic head
    let beta = theta.sin() / a;
    let p = 2.0 * beta + problem.omega2 * z_apex;
    Ok((mesh, u, p))
}

/// The default cap state of `scene` on `layout` (its own mesh family): the
/// starting point tests and benchmarks differentiate and time at.
pub fn cap_state(scene: &elastocap_model::Scene, layout: Layout) -> (Mesh, Vec<f64>, f64) {
    let problem = Problem::new(scene);
    let family = self::family(&problem, layout);
    spherical_cap(&problem, layout, family, None).expect("the scene's cap fits")
}
