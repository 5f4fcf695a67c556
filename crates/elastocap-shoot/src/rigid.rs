//! The rigid-plane limit: a drop on (sessile, j = +1) or under (pendent,
//! j = -1) a rigid flat plane with the Young contact angle — the
//! Bashforth–Adams problem, the same equations for both kinds. The drop's
//! meridian (2.19) is shot from the apex in arc length; Newton on
//! (beta, s_d) imposes the contact angle psi(s_d) = -j theta_Y and the
//! volume V = -j Q_d (discs between the drop and the plane). The path is
//! the membrane's (`solve::equilibrium`): the spherical cap at a small
//! volume, gravity switched on, the volume grown; a pendent drop past its
//! largest volume is a fold (`Detaches`).

use std::f64::consts::PI;
use std::time::Instant;

use elastocap_model::error::Num;
use elastocap_model::zero_gravity::cap_volume_factor;
use elastocap_model::{Budget, Kind, NoEquilibrium, Parameter, Report, Scene, Status};

use crate::drop;
use crate::estimate;
use crate::meridian::{Meridian, MOM, PSI, R, VOL, Z};
use crate::rk::{self, Tolerance, Watch};
use crate::shape::Shot;
use crate::solve::{equilibrium, tolerance};
use crate::stage::{Shooting, Stage};
use crate::work::Work;
use crate::{ShootError, ShootSettings};

/// Points of [`RigidDrop::profile`].
const PROFILE_POINTS: usize = 200;

/// A drop on a rigid plane (lengths by r0, z from the plane, z up).
#[derive(Debug, Clone, PartialEq)]
pub struct RigidDrop {
    /// beta, the curvature at the apex
    pub apex_curvature: f64,
    /// a
    pub contact_radius: f64,
    /// |z_apex|: the apex height above (sessile) or depth below (pendent) the plane
    pub height: f64,
    /// the drop's arc length from the apex to the contact line
    pub arc_length: f64,
    /// (r, z) from the apex to the contact line, equally spaced in arc
    /// length, z measured from the plane (positive above it)
    pub profile: Vec<[f64; 2]>,
    /// tangent angle psi at the profile points (for Hermite interpolation)
    pub tangent: Vec<f64>,
    /// the contact angle reached (equals the Young angle)
    pub contact_angle: f64,
    /// Newton iterations of the whole solve
    pub newton_iterations: usize,
}

impl RigidDrop {
    /// The point (r, z) at arc-length fraction `f` in [0, 1] from the apex
    /// (cubic Hermite interpolation with the exact tangents).
    pub fn point_at_arc_fraction(&self, f: f64) -> [f64; 2] {
        let n = self.profile.len();
        if n < 2 || !f.is_finite() {
            return self.profile.first().copied().unwrap_or([0.0, 0.0]);
        }
        let x = f.clamp(0.0, 1.0) * (n - 1) as f64;
        let k = (x.floor() as usize).min(n - 2);
        let t = x - k as f64;
        let h = self.arc_length / (n - 1) as f64;
        let (p0, p1) = (self.profile[k], self.profile[k + 1]);
        let (d0, d1) = (self.tangent[k], self.tangent[k + 1]);
        let (h00, h10, h01, h11) = (
            2.0 * t * t * t - 3.0 * t * t + 1.0,
            t * t * t - 2.0 * t * t + t,
            -2.0 * t * t * t + 3.0 * t * t,
            t * t * t - t * t,
        );
        [
            h00 * p0[0] + h10 * h * d0.cos() + h01 * p1[0] + h11 * h * d1.cos(),
            h00 * p0[1] + h10 * h * d0.sin() + h01 * p1[1] + h11 * h * d1.sin(),
        ]
    }

    /// z (from the plane) at arc-length fraction `f` from the apex.
    pub fn z_at_arc_fraction(&self, f: f64) -> f64 {
        self.point_at_arc_fraction(f)[1]
    }

    /// r at arc-length fraction `f` from the apex.
    pub fn r_at_arc_fraction(&self, f: f64) -> f64 {
        self.point_at_arc_fraction(f)[0]
    }
}

/// The drop on a rigid plane as a [`Shooting`] system: x = [beta, s_d],
/// the apex at z = 0 (z up), the plane at z_t = z_d(s_d).
#[derive(Debug, Clone, Copy)]
pub struct RigidPlane {
    pub j: f64,
    /// the Young angle theta_Y (radians)
    pub theta: f64,
    pub tol: Tolerance,
    pub stage: Stage,
}

impl RigidPlane {
    fn end(&self, omega2: f64, x: &[f64; 2]) -> Result<[f64; crate::meridian::N], Shot> {
        if !(x[1] > 0.0) {
            return Err(Shot::Length);
        }
        let d = drop::shoot(self.j, x[0], 0.0, omega2, x[1], &self.tol).map_err(Shot::Drop)?;
        Ok(d.y)
    }
}

impl Shooting<2> for RigidPlane {
    fn stage(&self) -> Stage {
        self.stage
    }
    fn at(&self, stage: Stage) -> RigidPlane {
        RigidPlane { stage, ..*self }
    }
    fn kind(&self) -> Kind {
        if self.j > 0.0 {
            Kind::Sessile
        } else {
            Kind::Pendent
        }
    }
    fn tol(&self) -> Tolerance {
        self.tol
    }
    fn with_tol(&self, tol: Tolerance) -> RigidPlane {
        RigidPlane { tol, ..*self }
    }
    fn residual(&self, lambda: f64, x: &[f64; 2]) -> Result<[f64; 2], Shot> {
        let (omega2, volume) = self.stage.omega2_volume(lambda);
        let y = self.end(omega2, x)?;
        Ok([
            y[PSI] + self.j * self.theta,
            (-self.j * y[VOL] - volume) / volume,
        ])
    }
    /// The spherical cap: V = pi a^3 f(theta).
    fn zero_gravity(&self, volume: f64) -> Result<[f64; 2], ShootError> {
        let f = cap_volume_factor(self.theta);
        let a = (volume / (PI * f)).cbrt();
        if !(a < 1.0) {
            return Err(ShootError::NoEquilibrium {
                reason: NoEquilibrium::ReachesClamp {
                    parameter: Parameter::Volume,
                    reached: PI * f,
                    requested: volume,
                    contact_radius: 1.0,
                },
                detail: "spherical cap on the rigid plane".into(),
            });
        }
        let beta = self.theta.sin() / a;
        Ok([beta, self.theta / beta])
    }
    fn contact_radius(&self, lambda: f64, x: &[f64; 2]) -> Option<f64> {
        let (omega2, _) = self.stage.omega2_volume(lambda);
        self.end(omega2, x).ok().map(|y| y[R])
    }
    fn wrapped(&self, _lambda: f64, _x: &[f64; 2]) -> bool {
        false
    }
    fn describe(&self, lambda: f64, x: &[f64; 2]) -> String {
        let (omega2, volume) = self.stage.omega2_volume(lambda);
        match self.end(omega2, x) {
            Ok(y) => format!(
                "rigid plane: beta = {:.5}, a = {:.4}, apex height {:.4} at V = {}, omega2 = {}",
                x[0],
                y[R],
                -y[Z],
                Num(volume),
                Num(omega2)
            ),
            Err(e) => format!("rigid plane: a state that cannot be shot ({e})"),
        }
    }
}

/// The drop of volume `volume` on a rigid plane with contact angle
/// `young_angle` (radians, in (0, pi)), gravity `omega2` (None: none) and
/// j = +1 (sessile, on the plane) or -1 (pendent, under it).
pub fn rigid_sessile_drop(
    volume: f64,
    young_angle: f64,
    omega2: Option<f64>,
    j: f64,
    settings: &ShootSettings,
) -> Result<RigidDrop, ShootError> {
    let bad = |field, value, allowed| {
        Err(ShootError::InvalidScene {
            field,
            value,
            allowed,
        })
    };
    if !(volume > 0.0 && volume.is_finite()) {
        return bad("volume", volume, "a drop volume V > 0");
    }
    if !(young_angle > 0.0 && young_angle < PI) {
        return bad(
            "young_angle",
            young_angle,
            "a contact angle strictly between 0 and pi (radians)",
        );
    }
    let w2 = omega2.unwrap_or(0.0);
    if !(w2 >= 0.0 && w2.is_finite()) {
        return bad("omega2", w2, "omega2 >= 0");
    }
    if !(j == 1.0 || j == -1.0) {
        return bad("j", j, "+1 (sessile) or -1 (pendent)");
    }
    settings.validate()?;
    let sys = RigidPlane {
        j,
        theta: young_angle,
        tol: tolerance(settings),
        stage: Stage::Volume { omega2: w2 },
    };
    let mut work = Work::new(Budget::default());
    let x = equilibrium(&sys, &mut work, settings, volume, w2)?;
    profile(j, w2, x, young_angle, &sys.tol, work.used)
}

/// The rigid-plane equilibrium of a scene as a [`Report`] (both kinds; the
/// cross-check of the FE's rigid substrate). The plane is the clamp plane
/// z = 0, the contact angle the scene's Young angle (90 deg without
/// `[surface]`). A rigid plate does not stretch: theta_wm = theta_dm = 0,
/// both stretches 1, A = a, and the tensions are those of the flat
/// pre-stretched membrane (T^m = T0 - 2 gamma_sv, T_wm = T^m + gamma_sl +
/// gamma_sv, T_dm = T0). `energy` is H_T without the (constant) strain
/// energy: drop area + omega2 int z dV + (gamma_sl + gamma_sv) pi a^2 +
/// 2 gamma_sv pi (1 - a^2). `force_balance_residual` is the Young
/// condition's |theta_d - theta_Y| (the plate takes the vertical load).
pub fn rigid_plane(scene: &Scene, settings: &ShootSettings) -> Result<Report, ShootError> {
    let theta = scene.surface().map_or(PI / 2.0, |s| s.young_angle());
    rigid_plane_at(scene, theta, settings)
}

/// [`rigid_plane`] with the contact angle `theta` (radians) in place of
/// the Young angle: a line sliding at a receding or advancing angle.
pub fn rigid_plane_at(
    scene: &Scene,
    theta: f64,
    settings: &ShootSettings,
) -> Result<Report, ShootError> {
    let clock = Instant::now();
    settings.validate()?;
    let (v, w2) = (scene.volume(), scene.gravity());
    let sys = RigidPlane {
        j: scene.j(),
        theta,
        tol: tolerance(settings),
        stage: Stage::Volume { omega2: w2 },
    };
    let mut work = Work::new(scene.budget());
    let x = equilibrium(&sys, &mut work, settings, v, w2)?;
    let at = sys.at(Stage::Gravity { volume: v });
    let mut r =
        plane_report(scene, &at, w2, &x, work.used).ok_or_else(crate::report::unshootable)?;
    // (a rigid [substrate] has no membrane numbers: they are NaN)
    let present = |q: &f64| !(scene.is_rigid() && q.is_nan());
    let bad = crate::report::numbers(&r)
        .iter()
        .filter(|q| present(q) && !q.is_finite())
        .count();
    if bad > 0 || !(r.contact_radius > 0.0 && r.contact_radius < 1.0) {
        return Err(crate::report::unshootable());
    }
    r.errors = estimate::natural(&at, w2, &x, settings, &r, |s, y| {
        plane_report(scene, s, w2, y, 0)
    });
    r.solve_ms = clock.elapsed().as_secs_f64() * 1e3;
    Ok(r)
}

/// The report of a rigid-plane state at lambda = omega2 of `sys` (a
/// `Stage::Gravity` system at the scene's volume).
fn plane_report(
    scene: &Scene,
    sys: &RigidPlane,
    w2: f64,
    x: &[f64; 2],
    iterations: usize,
) -> Option<Report> {
    let (j, v) = (sys.j, scene.volume());
    let y = sys.end(w2, x).ok()?;
    let res = sys.residual(w2, x).ok()?;
    let (a, z_t) = (y[R], y[Z]);
    // apex at 0, plane at z_t: heights from the plane are z - z_t
    let apex = -z_t;
    let theta_d = -j * y[PSI];
    let (gsv, gsl) = (scene.gamma_sv(), scene.gamma_sl());
    let t0m = scene.mechanical_pretension();
    // int z dV over the liquid, z from the plane: -j Q_mom - z_t V (Q_mom in the apex frame)
    let z_moment = -j * y[MOM] - z_t * v;
    // on a rigid [substrate] the FE's H_T: the wetted disc replaces the
    // plane's dry surface, (gamma_sl - gamma_sv) pi a^2
    let surface = if scene.is_rigid() {
        (gsl - gsv) * PI * a * a
    } else {
        (gsl + gsv) * PI * a * a + 2.0 * gsv * PI * (1.0 - a * a)
    };
    let energy = 2.0 * PI * y[crate::meridian::AREA] + w2 * z_moment + surface;
    // membrane numbers: none on a rigid [substrate] (NaN, JSON null)
    let m = |x: f64| if scene.is_rigid() { f64::NAN } else { x };
    let mut effects: Vec<String> = scene
        .effects()
        .into_iter()
        .filter(|e| !e.starts_with("membrane_strain"))
        .collect();
    effects.insert(1, "rigid_plane".into());
    Some(Report {
        method: "shooting (rigid plane)".into(),
        status: Status::Converged,
        reason: None,
        checks_failed: Vec::new(),
        not_resolved: None,
        kind: scene.kind().name().into(),
        volume: v,
        pretension: scene.pretension(),
        theta_d_deg: theta_d.to_degrees(),
        theta_wm_deg: m(0.0),
        theta_dm_deg: m(0.0),
        t_wm: m(t0m + gsl + gsv),
        t_dm: m(t0m + 2.0 * gsv),
        t_m: m(t0m),
        contact_radius: a,
        contact_reference: m(a),
        apex_height: apex,
        apex_curvature: x[0],
        // P(z) = 2 beta - omega2 (z - z_apex) at the plane z = 0
        pressure: 2.0 * x[0] + w2 * apex,
        energy,
        stretch_s_wet: m(1.0),
        stretch_s_dry: m(1.0),
        stretch_jump: m(0.0),
        force_balance_residual: (theta_d - sys.theta).abs(),
        tm_variation: m(0.0),
        pretension_residual: m(0.0),
        newton_iterations: iterations,
        kkt_residual: res.iter().fold(0.0_f64, |m, q| m.max(q.abs())),
        // the branch from the small cap, no fold passed (as `report::fill`)
        stable: true,
        kkt_negative_eigenvalues: None,
        elements: None,
        effects,
        errors: None,
        solve_ms: 0.0,
        extrapolated: false,
        lambda0: scene.pre_stretch(),
        contact_line: None,
        contact_residual: f64::NAN,
        meridional_residual: f64::NAN,
        contact: None,
    })
}

fn profile(
    j: f64,
    w2: f64,
    x: [f64; 2],
    th: f64,
    tol: &Tolerance,
    iterations: usize,
) -> Result<RigidDrop, ShootError> {
    let (beta, s_d) = (x[0], x[1]);
    let bad = |_| crate::report::unshootable();
    let end = drop::shoot(j, beta, 0.0, w2, s_d, tol).map_err(bad)?;
    let z_t = end.y[Z];
    // the profile: from the start of the series, step by step
    let m = Meridian {
        z0: 0.0,
        f0: -2.0 * j * beta,
        f1: j * w2,
    };
    let rhs = |_s: f64, y: &[f64; crate::meridian::N]| m.rhs(y);
    let h = s_d / (PROFILE_POINTS - 1) as f64;
    let s0 = m.s_start().min(0.25 * h);
    let mut y = m.series(s0);
    let mut s = s0;
    let mut pts = vec![[0.0, -z_t]];
    let mut tan = vec![0.0];
    for k in 1..PROFILE_POINTS {
        let sk = if k == PROFILE_POINTS - 1 {
            s_d
        } else {
            k as f64 * h
        };
        let o = rk::integrate(&rhs, s, y, sk, tol, &Watch::default()).map_err(bad)?;
        s = o.s;
        y = o.y;
        pts.push([y[R], y[Z] - z_t]);
        tan.push(y[PSI]);
    }
    let r = RigidDrop {
        apex_curvature: beta,
        contact_radius: end.y[R],
        height: z_t.abs(),
        arc_length: s_d,
        profile: pts,
        tangent: tan,
        contact_angle: -j * end.y[PSI],
        newton_iterations: iterations,
    };
    let finite = [
        r.apex_curvature,
        r.contact_radius,
        r.height,
        r.contact_angle,
    ]
    .iter()
    .all(|v| v.is_finite())
        && r.profile
            .iter()
            .all(|p| p[0].is_finite() && p[1].is_finite());
    if !finite || (r.contact_angle - th).abs() > 1e-6 {
        return Err(crate::report::unshootable());
    }
    Ok(r)
}
