//! The zero-gravity drop on a general hyperelastic membrane (T_s != T_phi),
//! by shooting the membrane equations (2.3) in the pre-stretched radius R:
//! the cross-check of the FE's non-I2 materials (issue 11, check (e)).
//!
//! Without gravity the drop is a spherical cap (p = 2 beta) but the wet
//! membrane is not: its curvature and tensions vary along it. The wet part
//! is shot from its centre (regular series, equibiaxial stretch lambda_c)
//! to R = A, the dry part from R = A to the clamp R = 1. Newton on six
//! unknowns imposes the triple point, (2.27), (5.9), the clamp and the
//! volume (B4) (`shot.rs`). The start is the I2 closed form
//! (`elastocap_model::zero_gravity`) for the dry law's rest tension, and
//! the workspace's path follower (`follow_natural`) moves both laws from
//! that I2 law to the given ones, W_t = (1 - t) W_I2 + t W. Laws must be
//! isotropic (W symmetric), stretches measured from the pre-stretched
//! state, as `MembraneLaw` says. See docs/shooting.md, "General membranes".
//!
//! With gravity ([`with_gravity`]) the drop is the Young–Laplace meridian
//! and the wet membrane carries its hydrostatic pressure (`gravity.rs`,
//! seven unknowns), continued in omega2 from this zero-gravity state
//! (`with_gravity.rs`).

mod gravity;
mod law;
mod ode;
mod quantity;
mod shot;
mod with_gravity;

pub use quantity::{GeneralQuantity, GENERAL_QUANTITIES};
pub use with_gravity::with_gravity;

use std::collections::BTreeMap;
use std::time::Instant;

use elastocap_model::material::I2Law;
use elastocap_model::scene::{MAX_VOLUME, MIN_VOLUME};
use elastocap_model::zero_gravity::{self, ZeroGravityError};
use elastocap_model::{
    Check, CheckFailure, Errors, Kind, MembraneLaw, NoEquilibrium, Parameter, Quantity, Scene,
};
use elastocap_path::{follow_natural, Branch, End, Options};

use crate::branch::{array, coords, step_in_coords};
use crate::newton::{self, NewtonFailure, NewtonParams};
use crate::rk::Tolerance;
use crate::settings::ShootSettings;
use crate::shape::Shot;
use crate::ShootError;
use law::Blend;
use ode::{Part, N, PSI, R, Z};
use shot::{Shape, System, M};

/// One point of a membrane meridian (heights from the clamp plane).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MembranePoint {
    /// pre-stretched radius R
    pub reference: f64,
    /// radius r (by r0)
    pub r: f64,
    /// height z above the clamp plane (by r0)
    pub z: f64,
    /// tangent angle from the outward radial direction
    pub psi: f64,
    /// meridional stretch lambda_s
    pub lambda_s: f64,
    /// hoop stretch lambda_phi = r / R
    pub lambda_phi: f64,
    /// mechanical meridional tension T_s^m = W_1 / lambda_phi (2.6)
    pub t_s_m: f64,
    /// mechanical hoop tension T_phi^m = W_2 / lambda_s (2.6)
    pub t_phi_m: f64,
    /// total meridional tension (mechanical + surface)
    pub t_s: f64,
    /// total hoop tension
    pub t_phi: f64,
    /// meridional curvature dpsi/ds
    pub kappa_s: f64,
    /// hoop curvature sin(psi) / r
    pub kappa_phi: f64,
}

/// The zero-gravity equilibrium on a general membrane. Angles in degrees
/// (signs of §6), tensions by gamma (total unless `_m`), lengths by r0,
/// stretches from the pre-stretched state; "wet"/"dry": the two sides of
/// the contact line R = A.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralReport {
    /// sessile or pendent
    pub kind: Kind,
    /// the drop's volume V (by r0^3)
    pub volume: f64,
    /// the Bond number omega^2 (0: [`zero_gravity()`])
    pub omega2: f64,
    /// solid–vapour surface energy (by gamma)
    pub gamma_sv: f64,
    /// solid–liquid surface energy (by gamma)
    pub gamma_sl: f64,
    /// T0 = T0^m + 2 gamma_sv, T0^m = T_s^m(1, 1) of the dry law
    pub pretension: f64,
    /// the drop's angle at the triple point (deg)
    pub theta_d_deg: f64,
    /// the wet membrane's angle (deg; < 0: a bulge)
    pub theta_wm_deg: f64,
    /// the dry membrane's angle (deg)
    pub theta_dm_deg: f64,
    /// total meridional tension at the contact line, wet side
    pub t_s_wet: f64,
    /// total hoop tension at the contact line, wet side
    pub t_phi_wet: f64,
    /// total meridional tension at the contact line, dry side
    pub t_s_dry: f64,
    /// total hoop tension at the contact line, dry side
    pub t_phi_dry: f64,
    /// mechanical meridional tension at the contact line, wet side
    pub t_s_m_wet: f64,
    /// mechanical hoop tension at the contact line, wet side
    pub t_phi_m_wet: f64,
    /// mechanical meridional tension at the contact line, dry side
    pub t_s_m_dry: f64,
    /// mechanical hoop tension at the contact line, dry side
    pub t_phi_m_dry: f64,
    /// a
    pub contact_radius: f64,
    /// A
    pub contact_reference: f64,
    /// signed height of the drop's apex above the clamp plane
    pub apex_height: f64,
    /// beta; the pressure is 2 beta
    pub apex_curvature: f64,
    /// the liquid's pressure at the clamp level (2 beta without gravity)
    pub pressure: f64,
    /// height of the wet membrane's centre
    pub membrane_centre_height: f64,
    /// equibiaxial stretch at the centre
    pub centre_stretch: f64,
    /// total tension at the centre (T_s = T_phi there)
    pub centre_tension: f64,
    /// meridional stretch at the contact line, wet side
    pub stretch_s_wet: f64,
    /// meridional stretch at the contact line, dry side
    pub stretch_s_dry: f64,
    /// lambda_phi = a / A (continuous)
    pub stretch_phi: f64,
    /// |lambda_s,wet - lambda_s,dry| / lambda_s,dry ((5.9) decides it)
    pub stretch_jump: f64,
    /// H_T (5.1): drop area, surface energies, 2 pi * integral of W R dR
    /// with W as the laws give it (their constants included)
    pub energy: f64,
    /// norm of (2.27) with the meridional total tensions
    pub force_balance_residual: f64,
    /// |(5.9) wet - dry|, from the laws' `contact_invariant`
    pub contact_invariant_residual: f64,
    /// largest |r T_s sin psi - integral of q r dr| (wet; j p r^2 / 2
    /// without gravity) or |r T_s sin psi - omega2 V / (2 pi)| (dry) over
    /// the profile: the vertical force balance, an exact first integral of
    /// (2.3b)
    pub vertical_balance_residual: f64,
    /// (max - min) of kappa_s and kappa_phi over the wet membrane divided
    /// by the centre curvature: 0 for a spherical cap
    pub wet_curvature_spread: f64,
    /// largest |T_s^m - T_phi^m| over the membrane, divided by T0^m
    pub tension_anisotropy: f64,
    /// max-norm of the shooting residuals (six, or seven with gravity)
    pub shooting_residual: f64,
    /// Newton iterations of the whole solve
    pub newton_iterations: usize,
    /// continuation steps in the blend parameter t (0: none needed)
    pub continuation_steps: usize,
    /// the wet membrane, centre to contact line, and the dry one, contact
    /// line to clamp ([`GeneralSettings::profile_points`] + 1 rows each)
    pub wet_profile: Vec<MembranePoint>,
    /// the dry membrane, contact line to clamp
    pub dry_profile: Vec<MembranePoint>,
    /// a-posteriori error estimates of [`GENERAL_QUANTITIES`]
    pub errors: Option<Errors>,
    /// wall-clock time of the solve (ms)
    pub solve_ms: f64,
}

impl GeneralReport {
    /// The value of quantity `q`.
    pub fn get(&self, q: GeneralQuantity) -> f64 {
        q.of(self)
    }

    /// A quantity by name (those of [`GENERAL_QUANTITIES`]; the edges).
    pub fn quantity(&self, name: &str) -> Option<f64> {
        GeneralQuantity::from_name(name).map(|q| q.of(self))
    }

    /// The error estimate of quantity `q` (NaN when none).
    pub fn error(&self, q: GeneralQuantity) -> f64 {
        self.errors.as_ref().map_or(f64::NAN, |e| e.of(q.name()))
    }

    /// The counterpart of a report's quantity
    /// ([`GeneralQuantity::counterpart`]; NaN where there is none).
    pub fn value(&self, q: Quantity) -> f64 {
        GeneralQuantity::counterpart(q).map_or(f64::NAN, |g| self.get(g))
    }

    /// The error estimate of a report's quantity's counterpart (NaN when none).
    pub fn error_of(&self, q: Quantity) -> f64 {
        GeneralQuantity::counterpart(q).map_or(f64::NAN, |g| self.error(g))
    }
}

/// Numerical settings: the crate's [`ShootSettings`] (integrator and Newton
/// tolerances, Newton iterations, continuation steps; `start_volume` is not
/// used) and the profile's resolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneralSettings {
    /// integrator and Newton settings
    pub shoot: ShootSettings,
    /// intervals of each part's profile (default 100; at least 2)
    pub profile_points: usize,
    /// attach error estimates (two re-solves at loosened tolerances and a
    /// Newton step; default true)
    pub estimate: bool,
}

impl Default for GeneralSettings {
    fn default() -> Self {
        GeneralSettings {
            shoot: ShootSettings::default(),
            profile_points: 100,
            estimate: true,
        }
    }
}

impl From<ShootSettings> for GeneralSettings {
    fn from(shoot: ShootSettings) -> Self {
        GeneralSettings {
            shoot,
            ..GeneralSettings::default()
        }
    }
}

/// The problem without its laws.
#[derive(Debug, Clone, Copy)]
struct Params {
    j: f64,
    omega2: f64,
    volume: f64,
    gamma_sv: f64,
    gamma_sl: f64,
}

impl Params {
    fn system<'a, LW, LD>(&self, wet: &'a LW, dry: &'a LD, tol: Tolerance) -> System<'a, LW, LD> {
        System {
            j: self.j,
            omega2: self.omega2,
            volume: self.volume,
            gamma_sv: self.gamma_sv,
            gamma_sl: self.gamma_sl,
            wet,
            dry,
            tol,
        }
    }
}

fn tolerance(st: &ShootSettings) -> Tolerance {
    Tolerance {
        rtol: st.rtol,
        atol: st.atol,
    }
}

fn params(st: &ShootSettings, max_iter: usize) -> NewtonParams {
    NewtonParams {
        tol: st.newton_tol,
        max_iter,
        fd_step: st.fd_step,
        floor: 0.1,
    }
}

/// Newton on the system with both laws blended at t.
fn solve_blended<LW: MembraneLaw, LD: MembraneLaw>(
    p: &Params,
    (wet, dry, i2): (&LW, &LD, I2Law),
    t: f64,
    tol: Tolerance,
    x0: &[f64; M],
    prm: &NewtonParams,
) -> Result<([f64; M], usize), NewtonFailure> {
    let (bw, bd) = (Blend { law: wet, i2, t }, Blend { law: dry, i2, t });
    let sys = p.system(&bw, &bd, tol);
    let f = |x: &[f64]| sys.residual(&array(x)).map(|r| r.to_vec());
    newton::solve(f, x0, prm).map(|s| (array(&s.x), s.iterations))
}

/// The blend t from the I2 law to the given ones, as a path-follower branch.
struct Blending<'a, LW, LD> {
    p: Params,
    laws: (&'a LW, &'a LD, I2Law),
    tol: Tolerance,
    prm: NewtonParams,
    iterations: usize,
    last: usize,
    failure: Option<NewtonFailure>,
}

impl<LW: MembraneLaw, LD: MembraneLaw> Branch for Blending<'_, LW, LD> {
    type State = [f64; M];
    type Failure = NewtonFailure;

    fn solve_at(&mut self, t: f64, guess: &[f64; M]) -> Result<[f64; M], NewtonFailure> {
        match solve_blended(&self.p, self.laws, t, self.tol, guess, &self.prm) {
            Ok((x, it)) => {
                self.iterations += it;
                self.last = it;
                Ok(x)
            }
            Err(e) => {
                self.iterations += e.iterations;
                self.last = e.iterations;
                self.failure = Some(e);
                Err(e)
            }
        }
    }

    fn coords(&self, x: &[f64; M]) -> Vec<f64> {
        coords(x)
    }

    fn predict(&self, base: &[f64; M], dy: &[f64]) -> [f64; M] {
        step_in_coords(base, dy)
    }

    fn last_iterations(&self) -> usize {
        self.last
    }
}

fn invalid(field: &'static str, value: f64, allowed: &'static str) -> ShootError {
    ShootError::InvalidScene {
        field,
        value,
        allowed,
    }
}

/// The I2 closed form for the dry law's rest tension, as unknowns.
fn start(p: &Params, kind: Kind, t0m: f64) -> Result<[f64; M], ShootError> {
    let text = format!(
        "kind = \"{}\"\n[drop]\nvolume = {:?}\n[membrane]\npretension = {:?}\n\
         [surface]\ngamma_sv = {:?}\ngamma_sl = {:?}\n",
        kind.name(),
        p.volume,
        t0m + 2.0 * p.gamma_sv,
        p.gamma_sv,
        p.gamma_sl
    );
    let scene = Scene::from_toml_str(&text)
        .map_err(|_| invalid("scene", p.volume, "a scene the model accepts"))?;
    let z = zero_gravity::solve(&scene).map_err(|e| match e {
        ZeroGravityError::TriangleOpen => ShootError::NoEquilibrium {
            reason: NoEquilibrium::NeumannOpen {
                t_wm: t0m + p.gamma_sv + p.gamma_sl,
                t_dm: t0m + 2.0 * p.gamma_sv,
            },
            detail: "the I2 start (zero-gravity closed form) of the general membrane".into(),
        },
        ZeroGravityError::ReachesClamp => ShootError::NoEquilibrium {
            reason: NoEquilibrium::ReachesClamp {
                parameter: Parameter::Volume,
                reached: p.volume,
                requested: p.volume,
                contact_radius: 1.0,
            },
            detail: "the I2 start (zero-gravity closed form) of the general membrane".into(),
        },
    })?;
    Ok([
        z.apex_curvature,
        z.theta_d,
        (z.t_m / t0m).sqrt(),
        z.contact_reference,
        0.0,
        z.stretch_s,
    ])
}

/// The equilibrium of a zero-gravity drop of volume `volume` on a membrane
/// whose wet part (R < A) follows `wet_law` and dry part `dry_law`.
///
/// `kind`: sessile (j = +1) or pendent (j = -1); `gamma_sv`, `gamma_sl`:
/// the solid surface energies by gamma; the laws give W(lambda_s,
/// lambda_phi) per pre-stretched area, stretches from the pre-stretched
/// state (the model's `MembraneLaw`), isotropic. The pre-tension is the
/// dry law's: T0 = T_s^m(1, 1) + 2 gamma_sv. Same law both sides and I2:
/// the closed form. Errors are typed as for [`crate::shoot`]: bad input
/// `InvalidScene`, no start `NoEquilibrium`, Newton or the continuation
/// failing `NoConvergence`, a converged state failing its checks `Rejected`.
#[allow(clippy::too_many_arguments)]
pub fn zero_gravity<LW: MembraneLaw, LD: MembraneLaw>(
    kind: Kind,
    volume: f64,
    gamma_sv: f64,
    gamma_sl: f64,
    wet_law: &LW,
    dry_law: &LD,
    settings: &GeneralSettings,
) -> Result<GeneralReport, ShootError> {
    let clock = Instant::now();
    let st = &settings.shoot;
    let (p, t0m) = validate(
        kind, volume, 0.0, gamma_sv, gamma_sl, wet_law, dry_law, settings,
    )?;
    let tol = tolerance(st);
    let z = solve_zero(&p, kind, t0m, wet_law, dry_law, st)?;
    let sys = p.system(wet_law, dry_law, tol);
    let s = sys.shape(&z.x).map_err(|_| unshootable())?;
    let mut r = report(&sys, kind, t0m, &s, settings.profile_points).ok_or_else(unshootable)?;
    wrinkle_free(&r, "general membrane without gravity")?;
    r.newton_iterations = z.iterations;
    r.continuation_steps = z.steps;
    let checks = acceptance(&r, st);
    if !checks.is_empty() {
        return Err(ShootError::Rejected { checks });
    }
    if settings.estimate {
        r.errors = zero_gravity_estimate(&p, (wet_law, dry_law), kind, t0m, &z.x, st, &r);
    }
    r.solve_ms = clock.elapsed().as_secs_f64() * 1e3;
    Ok(r)
}

/// The most compressive total principal tension along the shot profiles,
/// when one is negative: a membrane carries no compression, it would
/// wrinkle ([`NoEquilibrium::Wrinkles`], the FE's reason for the same state).
pub(crate) fn wrinkles(r: &GeneralReport) -> Option<NoEquilibrium> {
    let mut worst: Option<(f64, f64, bool, bool)> = None;
    for (wet, profile) in [(true, &r.wet_profile), (false, &r.dry_profile)] {
        for pt in profile {
            for (t, hoop) in [(pt.t_phi, true), (pt.t_s, false)] {
                if t < 0.0 && worst.is_none_or(|w| t < w.0) {
                    worst = Some((t, pt.r, wet, hoop));
                }
            }
        }
    }
    worst.map(|(tension, radius, wet, hoop)| NoEquilibrium::Wrinkles {
        tension,
        radius,
        wet,
        hoop,
    })
}

/// `Err` with [`wrinkles`] when the state would wrinkle.
pub(crate) fn wrinkle_free(r: &GeneralReport, what: &str) -> Result<(), ShootError> {
    match wrinkles(r) {
        Some(reason) => Err(ShootError::NoEquilibrium {
            reason,
            detail: format!("{what} at V = {}", r.volume),
        }),
        None => Ok(()),
    }
}

/// Refuse input the shooting cannot honour; the problem and the dry law's
/// rest tension T0^m.
#[allow(clippy::too_many_arguments)]
fn validate<LW: MembraneLaw, LD: MembraneLaw>(
    kind: Kind,
    volume: f64,
    omega2: f64,
    gamma_sv: f64,
    gamma_sl: f64,
    wet_law: &LW,
    dry_law: &LD,
    settings: &GeneralSettings,
) -> Result<(Params, f64), ShootError> {
    settings.shoot.validate()?;
    if settings.profile_points < 2 {
        return Err(ShootError::InvalidSettings {
            field: "profile_points",
            value: settings.profile_points as f64,
            allowed: "profile_points >= 2",
        });
    }
    if !(MIN_VOLUME..=MAX_VOLUME).contains(&volume) {
        return Err(invalid("volume", volume, "1e-12 <= V <= 1e6"));
    }
    if !(omega2 >= 0.0 && omega2.is_finite()) {
        return Err(invalid(
            "omega2",
            omega2,
            "0 <= omega2, finite (the drop's side is `kind`)",
        ));
    }
    if !(gamma_sv >= 0.0 && gamma_sv.is_finite()) {
        return Err(invalid("gamma_sv", gamma_sv, "0 <= gamma_sv, finite"));
    }
    if !(gamma_sl >= 0.0 && gamma_sl.is_finite() && (gamma_sv - gamma_sl).abs() < 1.0) {
        return Err(invalid(
            "gamma_sl",
            gamma_sl,
            "0 <= gamma_sl with |gamma_sv - gamma_sl| < 1",
        ));
    }
    let (t0m, t0phi) = dry_law.tensions(1.0, 1.0);
    if !(t0m > 0.0 && t0m.is_finite()) {
        return Err(invalid(
            "dry_law",
            t0m,
            "a law in tension at rest, T_s^m(1, 1) > 0 (else the membrane wrinkles)",
        ));
    }
    if (t0m - t0phi).abs() > 1e-10 * t0m {
        return Err(invalid(
            "dry_law",
            t0phi - t0m,
            "an isotropic law, T_s^m(1, 1) = T_phi^m(1, 1)",
        ));
    }
    let (tw, tw_phi) = wet_law.tensions(1.0, 1.0);
    if (tw - tw_phi).abs() > 1e-10 * tw.abs().max(1e-300) {
        return Err(invalid(
            "wet_law",
            tw_phi - tw,
            "an isotropic law, T_s^m(1, 1) = T_phi^m(1, 1)",
        ));
    }
    let p = Params {
        j: kind.j(),
        omega2,
        volume,
        gamma_sv,
        gamma_sl,
    };
    Ok((p, t0m))
}

/// A converged zero-gravity state and what it cost.
struct ZeroState {
    x: [f64; M],
    iterations: usize,
    steps: usize,
}

/// The zero-gravity state of `p` (its omega2 ignored): the I2 closed form,
/// polished, then the blend t from I2 to the given laws.
fn solve_zero<LW: MembraneLaw, LD: MembraneLaw>(
    p: &Params,
    kind: Kind,
    t0m: f64,
    wet_law: &LW,
    dry_law: &LD,
    st: &ShootSettings,
) -> Result<ZeroState, ShootError> {
    let p = Params { omega2: 0.0, ..*p };
    let i2 = I2Law { t0m };
    let laws = (wet_law, dry_law, i2);
    let tol = tolerance(st);
    let x0 = start(&p, kind, t0m)?;
    // the I2 start, polished
    let (x, mut iterations) = solve_blended(&p, laws, 0.0, tol, &x0, &params(st, st.max_newton))
        .map_err(|e| ShootError::NoConvergence {
            residual: e.residual,
            iterations: e.iterations,
        })?;
    // continuation in t from I2 to the given laws
    let mut b = Blending {
        p,
        laws,
        tol,
        prm: params(st, st.max_newton.min(crate::solve::CORRECTOR_ITERATIONS)),
        iterations: 0,
        last: 0,
        failure: None,
    };
    let path = follow_natural(&mut b, x, 0.0, &[1.0], &path_options(st), true);
    iterations += b.iterations;
    match (&path.end, path.last()) {
        (End::Reached, Some(pt)) => Ok(ZeroState {
            x: pt.state,
            iterations,
            steps: path.steps,
        }),
        _ => {
            let (t, last) = path.last().map_or((0.0, x), |pt| (pt.lambda, pt.state));
            Err(classify(&p, laws, tol, (t, &last), b.failure, iterations))
        }
    }
}

/// The path follower's steps (fractions of the parameter's range).
fn path_options(st: &ShootSettings) -> Options {
    Options {
        first_step: 0.25,
        min_step: 1e-4,
        max_step: 1.0,
        grow: 2.0,
        cheap_iterations: 4,
        max_steps: st.max_continuation_steps,
        through_folds: false,
        window: None,
    }
}

fn unshootable() -> ShootError {
    ShootError::Rejected {
        checks: vec![CheckFailure {
            check: Check::Geometry,
            value: 1.0,
            allowed: 0.0,
        }],
    }
}

/// Why the continuation from I2 to the given laws ended short of t = 1,
/// typed from the last converged state (at t) and the failure there
/// ([`end_of_path`]; else `NoConvergence`).
fn classify<LW: MembraneLaw, LD: MembraneLaw>(
    p: &Params,
    (wet, dry, i2): (&LW, &LD, I2Law),
    tol: Tolerance,
    (t, x): (f64, &[f64; M]),
    failure: Option<NewtonFailure>,
    iterations: usize,
) -> ShootError {
    let residual = failure.map_or(f64::INFINITY, |f| f.residual);
    let shot = failure.and_then(|f| f.cause.shot());
    let (bw, bd) = (Blend { law: wet, i2, t }, Blend { law: dry, i2, t });
    let sys = p.system(&bw, &bd, tol);
    let Ok(s) = sys.shape(x) else {
        return ShootError::NoConvergence {
            residual,
            iterations,
        };
    };
    end_of_path(
        &s,
        p.volume,
        format!("general membrane, law blend t = {t:.4} from I2"),
        shot,
        (Parameter::Volume, p.volume, p.volume),
        ShootError::NoConvergence {
            residual,
            iterations,
        },
    )
}

/// The typed end of a continuation at the last converged shape `s`, with
/// the failing shot there (the rules of `classify.rs`): the contact circle
/// at the clamp (a >= 0.98, or the failing shots cross r = 1) is
/// `ReachesClamp` in `clamp` = (parameter, reached, requested); Neumann's
/// triangle at its closing edge (theta_d < 1 deg, or an open triangle or
/// theta_d <= 0 in the failing shots) is `NeumannOpen`; else `otherwise`.
fn end_of_path(
    s: &Shape,
    volume: f64,
    what: String,
    shot: Option<Shot>,
    (parameter, reached, requested): (Parameter, f64, f64),
    otherwise: ShootError,
) -> ShootError {
    let detail = format!(
        "{what}: theta_d = {:.3} deg, theta_wm = {:.3} deg, T_wm = {:.5}, T_dm = {:.5}, a = \
         {:.4}, V = {volume}",
        s.theta_d.to_degrees(),
        s.theta_wm.to_degrees(),
        s.wet.t_s,
        s.dry.t_s,
        s.a,
    );
    let clamp = s.a >= 0.98 || shot.is_some_and(|f| f.reaches_clamp());
    let edge = s.theta_d < 1f64.to_radians()
        || matches!(
            shot,
            Some(Shot::TriangleOpen { .. }) | Some(Shot::DropAngle { .. })
        );
    if clamp {
        ShootError::NoEquilibrium {
            reason: NoEquilibrium::ReachesClamp {
                parameter,
                reached,
                requested,
                contact_radius: s.a,
            },
            detail,
        }
    } else if edge {
        ShootError::NoEquilibrium {
            reason: NoEquilibrium::NeumannOpen {
                t_wm: s.wet.t_s,
                t_dm: s.dry.t_s,
            },
            detail,
        }
    } else {
        otherwise
    }
}

/// Acceptance, recomputed from the report: finite numbers, the shooting
/// residual, (2.27), (5.9) and the vertical balance.
fn acceptance(r: &GeneralReport, st: &ShootSettings) -> Vec<CheckFailure> {
    let allowed = (1e3 * st.newton_tol).max(1e-9);
    let mut out = Vec::new();
    let mut check = |check, value: f64, allowed: f64| {
        if !(value <= allowed) {
            out.push(CheckFailure {
                check,
                value,
                allowed,
            });
        }
    };
    let bad = GENERAL_QUANTITIES
        .iter()
        .filter(|q| !r.get(**q).is_finite())
        .count();
    check(Check::Finite, bad as f64, 0.0);
    let scale = r.t_s_wet.max(r.t_s_dry).max(1.0);
    check(
        Check::ForceBalance,
        r.force_balance_residual / scale,
        allowed,
    );
    check(
        Check::ForceBalance,
        r.contact_invariant_residual / scale,
        allowed,
    );
    check(Check::Geometry, r.shooting_residual, allowed);
    out
}

/// A profile point at R of `part` in state y (heights translated by dz).
fn point<L: MembraneLaw>(part: &Part<'_, L>, rr: f64, y: &[f64; N], dz: f64) -> MembranePoint {
    let c = part.local(rr, y);
    MembranePoint {
        reference: rr,
        r: y[R],
        z: y[Z] + dz,
        psi: y[PSI],
        lambda_s: y[ode::LS],
        lambda_phi: c.lambda_phi,
        t_s_m: c.t_s_m,
        t_phi_m: c.t_phi_m,
        t_s: c.t_s,
        t_phi: c.t_phi,
        kappa_s: c.kappa_s,
        kappa_phi: c.kappa_phi,
    }
}

/// The two profiles, integrated piece by piece (n intervals each), and
/// the largest vertical-balance residual along them: the first integral of
/// (2.3b), r T_s sin psi = integral of q r dr on the wet part (j p r^2 / 2
/// without gravity) and the liquid's weight omega2 V / (2 pi) on the dry.
fn profiles<LW: MembraneLaw, LD: MembraneLaw>(
    sys: &System<'_, LW, LD>,
    s: &Shape,
    n: usize,
) -> Option<(Vec<MembranePoint>, Vec<MembranePoint>, f64)> {
    let wet = sys.wet_part(s.p_centre);
    let c = &s.centre;
    let aa = s.aa;
    let mut vertical = 0.0_f64;
    let mut balance = |q: &MembranePoint, load: f64| {
        vertical = vertical.max((q.r * q.t_s * q.psi.sin() - load).abs());
    };
    let kc = c.c1 / c.lambda_c;
    let mut w = vec![MembranePoint {
        reference: 0.0,
        r: 0.0,
        z: s.z_c,
        psi: 0.0,
        lambda_s: c.lambda_c,
        lambda_phi: c.lambda_c,
        t_s_m: c.t_c - wet.gamma,
        t_phi_m: c.t_c - wet.gamma,
        t_s: c.t_c,
        t_phi: c.t_c,
        kappa_s: kc,
        kappa_phi: kc,
    }];
    let mut r0 = c.r_start(aa);
    let mut y = c.state(r0);
    for k in 1..=n {
        let r1 = aa * k as f64 / n as f64;
        y = ode::integrate(&wet, r0, y, r1, &sys.tol, true).ok()?.y;
        r0 = r1;
        let q = point(&wet, r1, &y, s.z_c);
        balance(&q, y[ode::LOAD]);
        w.push(q);
    }
    let dry = sys.dry_part();
    let weight = sys.omega2 * s.volume / (2.0 * std::f64::consts::PI);
    let mut y = shot::dry_start(&y, s.theta_dm, s.ls_dry);
    let mut d = vec![point(&dry, aa, &y, s.z_c)];
    balance(&d[0], weight);
    let mut r0 = aa;
    for k in 1..=n {
        let r1 = aa + (1.0 - aa) * k as f64 / n as f64;
        y = ode::integrate(&dry, r0, y, r1, &sys.tol, false).ok()?.y;
        r0 = r1;
        let q = point(&dry, r1, &y, s.z_c);
        balance(&q, weight);
        d.push(q);
    }
    Some((w, d, vertical))
}

/// The report of shape s (`n` profile intervals; 0: no profile).
fn report<LW: MembraneLaw, LD: MembraneLaw>(
    sys: &System<'_, LW, LD>,
    kind: Kind,
    t0m: f64,
    s: &Shape,
    n: usize,
) -> Option<GeneralReport> {
    let j = sys.j;
    let lp = s.lambda_phi;
    // the laws' own tensions and (5.9), as the FE computes them
    let (tsw, tpw) = sys.wet.tensions(s.ls_wet, lp);
    let (tsd, tpd) = sys.dry.tensions(s.ls_dry, lp);
    let gw = sys.gamma_sl + sys.gamma_sv;
    let gd = 2.0 * sys.gamma_sv;
    let inv =
        (sys.wet.contact_invariant(s.ls_wet, lp) - sys.dry.contact_invariant(s.ls_dry, lp)).abs();
    let (wm, dm, d) = (s.theta_wm, s.theta_dm, s.theta_d);
    let fb = elastocap_model::neumann::residual(j, d, wm, dm, tsw + gw, tsd + gd);
    let (wp, dp, vertical) = if n > 0 {
        profiles(sys, s, n)?
    } else {
        (Vec::new(), Vec::new(), 0.0)
    };
    let (lo, hi) = wp
        .iter()
        .flat_map(|q| [q.kappa_s, q.kappa_phi])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), k| {
            (a.min(k), b.max(k))
        });
    let kc = s.centre.c1 / s.centre.lambda_c;
    let anis = wp
        .iter()
        .chain(&dp)
        .map(|q| (q.t_s_m - q.t_phi_m).abs())
        .fold(0.0, f64::max)
        / t0m;
    Some(GeneralReport {
        kind,
        volume: s.volume,
        omega2: sys.omega2,
        gamma_sv: sys.gamma_sv,
        gamma_sl: sys.gamma_sl,
        pretension: t0m + 2.0 * sys.gamma_sv,
        theta_d_deg: d.to_degrees(),
        theta_wm_deg: wm.to_degrees(),
        theta_dm_deg: dm.to_degrees(),
        t_s_wet: tsw + gw,
        t_phi_wet: tpw + gw,
        t_s_dry: tsd + gd,
        t_phi_dry: tpd + gd,
        t_s_m_wet: tsw,
        t_phi_m_wet: tpw,
        t_s_m_dry: tsd,
        t_phi_m_dry: tpd,
        contact_radius: s.a,
        contact_reference: s.aa,
        apex_height: s.z_apex,
        apex_curvature: s.beta,
        pressure: s.pressure,
        membrane_centre_height: s.z_c,
        centre_stretch: s.centre.lambda_c,
        centre_tension: s.centre.t_c,
        stretch_s_wet: s.ls_wet,
        stretch_s_dry: s.ls_dry,
        stretch_phi: lp,
        stretch_jump: (s.ls_wet - s.ls_dry).abs() / s.ls_dry,
        energy: s.energy,
        force_balance_residual: fb[0].hypot(fb[1]),
        contact_invariant_residual: inv,
        vertical_balance_residual: vertical,
        wet_curvature_spread: if n > 0 { (hi - lo) / kc.abs() } else { 0.0 },
        tension_anisotropy: anis,
        shooting_residual: s.residual,
        newton_iterations: 0,
        continuation_steps: 0,
        wet_profile: wp,
        dry_profile: dp,
        errors: None,
        solve_ms: 0.0,
    })
}

/// Error estimates as the crate's others (`estimate.rs`): re-solves with
/// the integrator loosened by 1e2 and 1e3 (`resolve(tol, newton_tol)`; the
/// global error of DOPRI5 is proportional to the tolerance), the pending
/// Newton step (`corrected`), roundoff.
fn estimate(
    base: &GeneralReport,
    st: &ShootSettings,
    resolve: impl Fn(Tolerance, f64) -> Option<GeneralReport>,
    corrected: Option<GeneralReport>,
) -> Option<Errors> {
    let tol = tolerance(st);
    let mut loose = Vec::new();
    for level in crate::estimate::LEVELS {
        let lt = crate::estimate::loosened(tol, level);
        loose.push((lt.rtol, resolve(lt, st.newton_tol.max(1e-2 * lt.rtol))?));
    }
    let closure = (f64::EPSILON * base.t_s_wet.max(base.t_s_dry).max(1.0)).to_degrees();
    let mut estimates = BTreeMap::new();
    for q in GENERAL_QUANTITIES {
        let v = base.get(q);
        let of = |r: &GeneralReport| (r.get(q) - v).abs();
        let integrator = loose
            .iter()
            .map(|(lt, r)| of(r) / (lt / tol.rtol - 1.0))
            .fold(0.0, f64::max);
        let newton = corrected.as_ref().map_or(0.0, of);
        let angle = if q.is_angle() { closure } else { 0.0 };
        estimates.insert(
            q.to_string(),
            integrator + newton + 4.0 * f64::EPSILON * v.abs() + angle,
        );
    }
    Some(Errors {
        method: format!(
            "general shooting, rtol {:e} vs {:e} and {:e}, + pending Newton step",
            tol.rtol, loose[0].0, loose[1].0
        ),
        estimates,
        observed_order: None,
        asymptotic: true,
        extrapolated: None,
        extrapolated_errors: None,
        ..Default::default()
    })
}

/// The zero-gravity estimate: re-solves of the six-unknown cap system.
fn zero_gravity_estimate<LW: MembraneLaw, LD: MembraneLaw>(
    p: &Params,
    (wet, dry): (&LW, &LD),
    kind: Kind,
    t0m: f64,
    x: &[f64; M],
    st: &ShootSettings,
    base: &GeneralReport,
) -> Option<Errors> {
    let resolve = |lt: Tolerance, ntol: f64| {
        let sys = p.system(wet, dry, lt);
        let prm = NewtonParams {
            tol: ntol,
            ..params(st, crate::solve::CORRECTOR_ITERATIONS)
        };
        let f = |u: &[f64]| sys.residual(&array(u)).map(|r| r.to_vec());
        let xl = array(&newton::solve(f, x, &prm).ok()?.x);
        report(&sys, kind, t0m, &sys.shape(&xl).ok()?, 0)
    };
    let sys = p.system(wet, dry, tolerance(st));
    let corrected = corrected(
        x,
        st,
        |y| sys.residual(y),
        |y| report(&sys, kind, t0m, &sys.shape(y).ok()?, 0),
    );
    estimate(base, st, resolve, corrected)
}

/// The report at `x` after one more Newton correction of `residual` (the
/// estimate's measure of what the solve's own convergence leaves).
fn corrected<const K: usize>(
    x: &[f64; K],
    st: &ShootSettings,
    residual: impl Fn(&[f64; K]) -> Result<[f64; K], Shot>,
    reported: impl Fn(&[f64; K]) -> Option<GeneralReport>,
) -> Option<GeneralReport> {
    let f = |u: &[f64]| residual(&array(u)).map(|r| r.to_vec());
    newton::correction(f, x, &params(st, 1)).and_then(|d| {
        let mut y = *x;
        for (a, b) in y.iter_mut().zip(&d) {
            *a += b;
        }
        reported(&y)
    })
}
