//! A drop whose contact line is pinned on a rigid plane at a given radius
//! a, the angle free: on (sessile) or under (pendent) the plane of a
//! `[contact] pinned = true` scene, and the pendent drop hanging from a
//! needle's rim (a = 1, lengths by the needle's outer radius; `needle.rs`).
//! The drop's meridian (2.19) is shot from the apex in arc length; Newton
//! on x = [beta, s_d] imposes r(s_d) = a and the volume V = -j Q_d. The
//! path is the plane's (`solve::equilibrium`): the spherical cap pinned at
//! a at a small volume, gravity switched on, the volume grown.
//!
//! The pinning force on a plane is f = cos theta_Y - cos theta_d
//! (docs/theory.md §12): with `[contact]` angles the line stays pinned
//! while f lies in [f_R, f_A], else it slides at the bound it passed, and
//! the report is that of the drop at theta_R or theta_A (`rigid.rs`).

use std::cell::RefCell;
use std::f64::consts::PI;
use std::time::Instant;

use elastocap_model::error::Num;
use elastocap_model::zero_gravity::cap_volume_factor;
use elastocap_model::{
    Check, CheckFailure, ContactReport, ContactState, Kind, NoEquilibrium, Report, Scene, Status,
};

use crate::estimate;
use crate::meridian::{Meridian, AREA, MOM, N, PSI, R, VOL, Z};
use crate::rk::{self, Crossing, Outcome, Tolerance, Watch};
use crate::shape::Shot;
use crate::solve::{equilibrium, tolerance};
use crate::stage::{Shooting, Stage};
use crate::touch;
use crate::work::Work;
use crate::{ShootError, ShootSettings};

/// Beyond this radius no meridian is a drop (a runaway trial state).
const FAR_RADIUS: f64 = 1e3;

/// The pinned drop as a [`Shooting`] system: x = [beta, s_d], the apex at
/// z = 0 (z up), the plane (or the needle's tip) at z_t = z_d(s_d).
#[derive(Debug, Clone, Copy)]
pub struct PinnedPlane {
    pub j: f64,
    /// the pinned contact radius a
    pub radius: f64,
    pub tol: Tolerance,
    pub stage: Stage,
    /// the drop hangs from a needle (its solid occupies r < 1 above the rim)
    pub needle: bool,
    /// refuse shots whose meridian touches itself or the needle (the far
    /// branch of a needle drop, `needle.rs`)
    pub watch_touch: bool,
}

impl PinnedPlane {
    /// The drop of `scene` (pinned at its `[contact]` radius, or a needle's rim).
    pub fn of(scene: &Scene, tol: Tolerance, stage: Stage) -> PinnedPlane {
        PinnedPlane {
            j: scene.j(),
            radius: scene.pin().map_or(1.0, |p| p.value()),
            tol,
            stage,
            needle: scene.is_needle(),
            watch_touch: false,
        }
    }

    /// The meridian of state x at gravity omega2, and (watching touches)
    /// the polyline of its steps.
    pub fn shot(&self, omega2: f64, x: &[f64; 2]) -> Result<(Outcome<N>, Vec<[f64; 2]>), Shot> {
        if x.iter().any(|v| !v.is_finite()) {
            return Err(Shot::NonFinite);
        }
        if !(x[1] > 0.0) {
            return Err(Shot::Length);
        }
        let m = Meridian {
            z0: 0.0,
            f0: -2.0 * self.j * x[0],
            f1: self.j * omega2,
        };
        let s0 = m.s_start().min(0.5 * x[1]);
        let y0 = m.series(s0);
        let points = RefCell::new(vec![[0.0, 0.0], [y0[R], y0[Z]]]);
        let watch = self.watch_touch;
        let guard = |y: &[f64; N]| {
            if watch {
                points.borrow_mut().push([y[R], y[Z]]);
            }
            if y[R] <= 0.0 {
                Some(Crossing::Axis)
            } else if y[PSI].abs() > 2.0 * PI {
                Some(Crossing::Curl)
            } else if y[R] > FAR_RADIUS {
                Some(Crossing::Far)
            } else {
                None
            }
        };
        let f = |_s: f64, y: &[f64; N]| m.rhs(y);
        let w = Watch {
            guard: Some(&guard),
            ..Watch::default()
        };
        let out = rk::integrate(&f, s0, y0, x[1], &self.tol, &w).map_err(Shot::Drop)?;
        let points = points.into_inner();
        if watch {
            if let Some(t) = touch::touch(&points, out.y[Z], self.needle) {
                return Err(Shot::Touches(t));
            }
        }
        Ok((out, points))
    }

    fn end(&self, omega2: f64, x: &[f64; 2]) -> Result<[f64; N], Shot> {
        self.shot(omega2, x).map(|(o, _)| o.y)
    }
}

impl Shooting<2> for PinnedPlane {
    fn stage(&self) -> Stage {
        self.stage
    }
    fn at(&self, stage: Stage) -> PinnedPlane {
        PinnedPlane { stage, ..*self }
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
    fn with_tol(&self, tol: Tolerance) -> PinnedPlane {
        PinnedPlane { tol, ..*self }
    }
    fn residual(&self, lambda: f64, x: &[f64; 2]) -> Result<[f64; 2], Shot> {
        let (omega2, volume) = self.stage.omega2_volume(lambda);
        let y = self.end(omega2, x)?;
        Ok([y[R] - self.radius, (-self.j * y[VOL] - volume) / volume])
    }
    /// The spherical cap pinned at a: pi a^3 f(theta) = V.
    fn zero_gravity(&self, volume: f64) -> Result<[f64; 2], ShootError> {
        let theta = pinned_cap_angle(volume, self.radius);
        let beta = theta.sin() / self.radius;
        Ok([beta, theta / beta])
    }
    /// The clamp rule does not apply to a pinned line.
    fn contact_radius(&self, _lambda: f64, _x: &[f64; 2]) -> Option<f64> {
        None
    }
    fn wrapped(&self, _lambda: f64, _x: &[f64; 2]) -> bool {
        false
    }
    fn describe(&self, lambda: f64, x: &[f64; 2]) -> String {
        let (omega2, volume) = self.stage.omega2_volume(lambda);
        match self.end(omega2, x) {
            Ok(y) => format!(
                "pinned at a = {}: beta = {:.5}, angle {:.3} deg, apex height {:.4} at V = {}, \
                 omega2 = {}",
                Num(self.radius),
                x[0],
                (-self.j * y[PSI]).to_degrees(),
                -y[Z],
                Num(volume),
                Num(omega2)
            ),
            Err(e) => format!("pinned line: a state that cannot be shot ({e})"),
        }
    }
}

/// The contact angle theta in (0, pi) of the spherical cap of volume `v`
/// pinned at radius `a`: pi a^3 f(theta) = v (f increasing; bisection).
pub fn pinned_cap_angle(v: f64, a: f64) -> f64 {
    let target = v / (PI * a * a * a);
    let (mut lo, mut hi) = (0.0_f64, PI);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if cap_volume_factor(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The range of the angle at the pin, degrees: Gibbs' criterion at a
/// needle's sharp rim [theta_Y, theta_Y + 90] for the needle's Young angle
/// (`[surface]`), [0, 270] for any wettability; (0, 180) on a plane.
pub fn angle_range_deg(scene: &Scene) -> (f64, f64) {
    if scene.is_needle() {
        match scene.surface() {
            Some(s) => {
                let y = s.young_angle().to_degrees();
                (y, y + 90.0)
            }
            None => (0.0, 270.0),
        }
    } else {
        (0.0, 180.0)
    }
}

/// The report of a pinned state of `sys` (a `Stage::Gravity { volume }`
/// system) at lambda = omega2, without checks and estimates.
pub fn pinned_report(
    scene: &Scene,
    sys: &PinnedPlane,
    w2: f64,
    x: &[f64; 2],
    iterations: usize,
) -> Option<Report> {
    let (omega2_check, v) = sys.stage.omega2_volume(w2);
    debug_assert_eq!(omega2_check, w2);
    let j = sys.j;
    let y = sys.end(w2, x).ok()?;
    let res = sys.residual(w2, x).ok()?;
    let (a, z_t) = (y[R], y[Z]);
    let apex = -z_t;
    let theta_d = -j * y[PSI];
    let (gsv, gsl) = (scene.gamma_sv(), scene.gamma_sl());
    let z_moment = -j * y[MOM] - z_t * v;
    // H_T: the drop's area, its weight and (a plane) the wetted disc; the
    // wetted tip face of a needle is a constant
    let surface = if sys.needle {
        0.0
    } else {
        (gsl - gsv) * PI * a * a
    };
    let area = 2.0 * PI * y[AREA];
    let energy = area + w2 * z_moment + surface;
    let nan = f64::NAN;
    let force = if sys.needle {
        nan
    } else {
        (gsv - gsl) - theta_d.cos()
    };
    Some(Report {
        method: if sys.needle {
            "shooting (needle)"
        } else {
            "shooting (pinned line)"
        }
        .into(),
        status: Status::Converged,
        reason: None,
        checks_failed: Vec::new(),
        not_resolved: None,
        kind: scene.kind().name().into(),
        volume: v,
        pretension: nan,
        theta_d_deg: theta_d.to_degrees(),
        theta_wm_deg: nan,
        theta_dm_deg: nan,
        t_wm: nan,
        t_dm: nan,
        t_m: nan,
        contact_radius: a,
        contact_reference: nan,
        apex_height: apex,
        apex_curvature: x[0],
        // P(z) = 2 beta - omega2 (z - z_apex) at the plane z = 0
        pressure: 2.0 * x[0] + w2 * apex,
        energy,
        stretch_s_wet: nan,
        stretch_s_dry: nan,
        stretch_jump: nan,
        // the pin's own residual |a - a_pin| (the line's force is the multiplier)
        force_balance_residual: (a - sys.radius).abs(),
        tm_variation: nan,
        pretension_residual: nan,
        newton_iterations: iterations,
        kkt_residual: res.iter().fold(0.0_f64, |m, q| m.max(q.abs())),
        // the branch from the small cap, no fold passed
        stable: true,
        kkt_negative_eigenvalues: None,
        elements: None,
        effects: scene.effects(),
        errors: None,
        solve_ms: 0.0,
        extrapolated: false,
        lambda0: None,
        contact_line: None,
        contact_residual: nan,
        meridional_residual: nan,
        contact: Some(ContactReport {
            pinning_force: force,
            worthington: if sys.needle { v * w2 / (2.0 * PI) } else { nan },
            drop_area: area,
            ..ContactReport::empty(ContactState::Pinned)
        }),
    })
}

/// The checks of a pinned state: finite numbers, the volume, the pin, the
/// angle in the range the pin allows (typed: `LeavesPin`) and, at a
/// needle, a surface clear of itself and the needle (`Touches`).
fn checked(
    scene: &Scene,
    sys: &PinnedPlane,
    (w2, x): (f64, &[f64; 2]),
    r: Report,
    st: &ShootSettings,
) -> Result<Report, ShootError> {
    let allowed = (1e3 * st.newton_tol).max(1e-9);
    let finite = [
        r.theta_d_deg,
        r.contact_radius,
        r.apex_height,
        r.apex_curvature,
        r.pressure,
        r.energy,
        r.kkt_residual,
    ]
    .iter()
    .all(|q| q.is_finite());
    let mut checks = Vec::new();
    if !finite {
        checks.push(CheckFailure {
            check: Check::Finite,
            value: 1.0,
            allowed: 0.0,
        });
    }
    if !(r.force_balance_residual <= allowed) {
        checks.push(CheckFailure {
            check: Check::Geometry,
            value: r.force_balance_residual,
            allowed,
        });
    }
    if !checks.is_empty() {
        return Err(ShootError::Rejected { checks });
    }
    let (lo, hi) = angle_range_deg(scene);
    let th = r.theta_d_deg;
    let out = if scene.is_needle() {
        th < lo || th > hi
    } else {
        th <= lo || th >= hi
    };
    if out {
        return Err(ShootError::NoEquilibrium {
            reason: NoEquilibrium::LeavesPin {
                angle_deg: th,
                min_deg: lo,
                max_deg: hi,
                needle: scene.is_needle(),
            },
            detail: format!("at V = {}", Num(r.volume)),
        });
    }
    let watching = PinnedPlane {
        watch_touch: true,
        ..*sys
    };
    if let Err(Shot::Touches(t)) = watching.shot(w2, x) {
        return Err(ShootError::NoEquilibrium {
            reason: NoEquilibrium::Touches {
                needle: t == touch::Touch::Needle,
            },
            detail: format!(
                "at V = {}, apex height {}",
                Num(r.volume),
                Num(r.apex_height)
            ),
        });
    }
    Ok(r)
}

/// The pinned equilibrium of `scene` (a `[contact]` radius on a rigid
/// plane, or a needle's rim) on the branch from small drops, checked, with
/// error estimates; its state is pinned (`contact_state`).
pub fn pinned_state(scene: &Scene, settings: &ShootSettings) -> Result<Report, ShootError> {
    let clock = Instant::now();
    settings.validate()?;
    if scene.pin().is_none() || scene.membrane().is_some() {
        return Err(ShootError::InvalidScene {
            field: "contact.pinned",
            value: 0.0,
            allowed: "a rigid plane with a pinned contact line or a needle here",
        });
    }
    let (v, w2) = (scene.volume(), scene.gravity());
    let sys = PinnedPlane::of(scene, tolerance(settings), Stage::Volume { omega2: w2 });
    let mut work = Work::new(scene.budget());
    let x = equilibrium(&sys, &mut work, settings, v, w2)?;
    let at = sys.at(Stage::Gravity { volume: v });
    let r = pinned_report(scene, &at, w2, &x, work.used).ok_or_else(crate::report::unshootable)?;
    let mut r = checked(scene, &at, (w2, &x), r, settings)?;
    r.errors = estimate::natural(&at, w2, &x, settings, &r, |s, y| {
        pinned_report(scene, s, w2, y, 0)
    });
    r.solve_ms = clock.elapsed().as_secs_f64() * 1e3;
    Ok(r)
}

/// A pinned line on a rigid plane with its hysteresis: the pinned state
/// when its force lies in [f_R, f_A] (or without `[contact]` angles), else
/// the drop sliding at the bound it passed (theta_d = theta_R or theta_A),
/// its force the bound's.
pub fn pinned_plane(scene: &Scene, settings: &ShootSettings) -> Result<Report, ShootError> {
    let clock = Instant::now();
    let pinned = pinned_state(scene, settings)?;
    let Some(h) = scene.hysteresis() else {
        return Ok(pinned);
    };
    let f = pinned.value(elastocap_model::Quantity::PinningForce);
    let state = h.state(f);
    if !state.sliding() {
        return Ok(pinned);
    }
    sliding(scene, state, settings).map(|mut r| {
        r.solve_ms = clock.elapsed().as_secs_f64() * 1e3;
        r
    })
}

/// The drop on the plane sliding at `state`'s bound: the free drop at
/// theta_R or theta_A (`rigid::rigid_plane_at`), its state and force.
pub fn sliding(
    scene: &Scene,
    state: ContactState,
    settings: &ShootSettings,
) -> Result<Report, ShootError> {
    let h = scene.hysteresis().ok_or(ShootError::InvalidScene {
        field: "contact",
        value: 0.0,
        allowed: "a scene with receding_angle_deg or advancing_angle_deg",
    })?;
    let (Some(deg), Some(force)) = (h.bound_angle_deg(state), h.bound_force(state)) else {
        return Err(ShootError::InvalidScene {
            field: "contact",
            value: 0.0,
            allowed: "the angle of the bound the line slides at",
        });
    };
    let mut r = crate::rigid::rigid_plane_at(scene, deg.to_radians(), settings)?;
    r.method = "shooting (sliding line)".into();
    r.contact = Some(ContactReport {
        pinning_force: force,
        ..ContactReport::empty(state)
    });
    Ok(r)
}
