//! A contact line pinned on an I2 membrane (`[contact] pinned = true,
//! contact_reference = A`) and its pinning force.
//!
//! With A held the state is force-balanced ((2.27) holds) but the
//! meridional stretch jumps at the line: a member of the force-only family
//! of §4 (`family.rs`), the one at the reference radius A. The multiplier
//! of A = A_pin is dH_T/dA, the end-point term (5.8e):
//!
//!   dH_T/dA = 2 pi A [(W - lambda_s W_,s)_wet - (W - lambda_s W_,s)_dry]
//!           = 2 pi a (Q_wet - Q_dry),   Q = W / lambda_phi - T_s^m lambda_s (5.9),
//!
//! so the pinning force per current length, positive when the line would
//! advance, is f = -(dH_T/dA) / (2 pi a) = Q_dry - Q_wet. For I2,
//! W = (T0^m / 2)(lambda_s lambda_phi)^2 per pre-stretched area and
//! T^m = T0^m lambda_s lambda_phi on each side, Q = -(T^m)^2 / (2 T0^m lambda_phi):
//!
//!   f = [(T_wm^m)^2 - (T_dm^m)^2] / (2 T0^m lambda_phi),   lambda_phi = a / A.
//!
//! As T0 -> inf the membrane is flat, (2.27a) gives T_dm - T_wm -> cos
//! theta_d, i.e. T_dm^m - T_wm^m -> cos theta_d - cos theta_Y, and
//! (T_wm^m + T_dm^m) / (2 T0^m lambda_phi) -> 1: f -> cos theta_Y - cos
//! theta_d, the rigid plane's (docs/theory.md §12). A line sliding at a
//! bound holds f there ([`Closure::Sliding`]).

use std::time::Instant;

use elastocap_model::report::{ContactLine, MembraneSide};
use elastocap_model::{ContactReport, ContactState, Report, Scene};
use elastocap_path::{follow_natural, Options};

use crate::classify;
use crate::energy::reference_radius_sq;
use crate::estimate;
use crate::membrane::{Line, Membrane};
use crate::report::{acceptance, fill, unshootable};
use crate::shape::{Problem, Shape, M};
use crate::solve::{corrector, equilibrium, supported, tolerance};
use crate::stage::{Shooting, Stage};
use crate::work::Work;
use crate::{ShootError, ShootSettings};

/// The pinning force f = [(T_wm^m)^2 - (T_dm^m)^2] / (2 T0^m lambda_phi)
/// of an I2 membrane (module header), tensions mechanical.
pub fn pinning_force(t_wm_m: f64, t_dm_m: f64, t0m: f64, lambda_phi: f64) -> f64 {
    (t_wm_m - t_dm_m) * (t_wm_m + t_dm_m) / (2.0 * t0m * lambda_phi)
}

/// The report of a membrane shape whose mechanical tension may jump at
/// the line (pinned or sliding), in `state`: both sides' stretches and
/// tensions, the force, the signed jump.
pub fn line_report(
    scene: &Scene,
    pb: &Problem,
    s: &Shape,
    state: ContactState,
    iterations: usize,
) -> Report {
    let mut r = fill(scene, pb, s, iterations);
    let t0m = scene.mechanical_pretension();
    let a_ref = reference_radius_sq(s, t0m).sqrt();
    let lam_phi = s.a / a_ref;
    let (sw, sd) = (s.t_wm_m / t0m / lam_phi, s.t_dm_m / t0m / lam_phi);
    let t_m = 0.5 * (s.t_wm_m + s.t_dm_m);
    r.t_m = t_m;
    r.stretch_s_wet = sw;
    r.stretch_s_dry = sd;
    r.stretch_jump = (sw - sd).abs() / sd;
    r.tm_variation = (s.t_wm_m - s.t_dm_m).abs() / t_m;
    let l0 = scene.pre_stretch();
    let side = |stretch: f64, tm: f64, gamma: f64| MembraneSide {
        stretch_s: stretch,
        stretch_phi: lam_phi,
        stretch_s_total: l0.map(|l| l * stretch),
        stretch_phi_total: l0.map(|l| l * lam_phi),
        t_s_m: tm,
        t_phi_m: tm,
        t_s: tm + gamma,
        t_phi: tm + gamma,
    };
    r.contact_line = Some(ContactLine {
        wet: side(sw, s.t_wm_m, scene.gamma_wet()),
        dry: side(sd, s.t_dm_m, scene.gamma_dry()),
    });
    r.contact = Some(ContactReport {
        pinning_force: pinning_force(s.t_wm_m, s.t_dm_m, t0m, lam_phi),
        stretch_jump_signed: (sw - sd) / sd,
        drop_area: 2.0 * std::f64::consts::PI * s.omega_d,
        ..ContactReport::empty(state)
    });
    r
}

/// The (unchecked) report of a state of `sys` (a gravity-stage system at
/// the scene's volume) at lambda = omega2.
fn state_report(sys: &Membrane, omega2: f64, x: &[f64; M], state: ContactState) -> Option<Report> {
    let pb = sys.problem(omega2);
    let s = pb.shape(x).ok()?;
    let scene = sys.scene.with_volume(pb.volume).ok()?;
    Some(line_report(&scene, &pb, &s, state, 0))
}

/// The checked report of state x of `sys` with its estimates.
fn finished(
    sys: &Membrane,
    (w2, v): (f64, f64),
    x: &[f64; M],
    state: ContactState,
    st: &ShootSettings,
    iterations: usize,
) -> Result<Report, ShootError> {
    let at = sys.at(Stage::Gravity { volume: v });
    let pb = at.problem(w2);
    let s = pb.shape(x).map_err(|_| unshootable())?;
    let mut r = line_report(&sys.scene, &pb, &s, state, iterations);
    let mut checks = acceptance(&r, &s, &pb, st);
    if let Line::Pinned(a) = sys.line {
        let allowed = (1e3 * st.newton_tol).max(1e-9);
        let off = (r.contact_reference - a).abs();
        if !(off <= allowed) {
            checks.push(elastocap_model::CheckFailure {
                check: elastocap_model::Check::Geometry,
                value: off,
                allowed,
            });
        }
    }
    if !checks.is_empty() {
        return Err(ShootError::Rejected { checks });
    }
    r.errors = estimate::natural(&at, w2, x, st, &r, |s, y| state_report(s, w2, y, state));
    Ok(r)
}

/// One natural walk of `sys` over `stage` (lambda = A or f) from the
/// state x0 at lambda0 to `target`.
fn walk(
    sys: &Membrane,
    stage: Stage,
    work: &mut Work,
    st: &ShootSettings,
    (lambda0, x0): (f64, [f64; M]),
    target: f64,
) -> Result<[f64; M], ShootError> {
    if lambda0 == target {
        return Ok(x0);
    }
    // a walk shorter than the follower's smallest step stalls (a pinned
    // line at, to rounding, its free A): out past the target and back
    const SHORT: f64 = 1e-3;
    if (target - lambda0).abs() < SHORT {
        let past = target + SHORT * (target - lambda0).signum();
        let x = walk(sys, stage, work, st, (lambda0, x0), past)?;
        return walk(sys, stage, work, st, (past, x), target);
    }
    let mut b = corrector(sys.at(stage), work, st);
    let opts = Options {
        first_step: 0.25,
        min_step: 1e-4,
        cheap_iterations: 4,
        max_steps: st.max_continuation_steps,
        ..Options::default()
    };
    let path = follow_natural(&mut b, x0, lambda0, &[target], &opts, false);
    classify::finish(&b, &path, (lambda0, x0), target)
}

/// The free equilibrium of the scene and its reference radius A.
fn free(
    scene: &Scene,
    st: &ShootSettings,
    work: &mut Work,
) -> Result<(Membrane, [f64; M], f64), ShootError> {
    let (v, w2) = (scene.volume(), scene.gravity());
    let sys = Membrane::new(scene, tolerance(st), Stage::Volume { omega2: w2 });
    let x = equilibrium(&sys, work, st, v, w2)?;
    let s = sys
        .at(Stage::Gravity { volume: v })
        .shape(w2, &x)
        .map_err(|_| unshootable())?;
    let a_free = reference_radius_sq(&s, scene.mechanical_pretension()).sqrt();
    Ok((sys, x, a_free))
}

/// The state pinned at reference radius `a_pin` of the scene's (V,
/// omega2): from the free equilibrium, A moved to `a_pin`. Also the free
/// state's A.
pub fn pinned_at(
    scene: &Scene,
    a_pin: f64,
    st: &ShootSettings,
) -> Result<(Report, f64), ShootError> {
    settings_and_scene(scene, st)?;
    let mut work = Work::new(scene.budget());
    let (v, w2) = (scene.volume(), scene.gravity());
    let (sys, x, a_free) = free(scene, st, &mut work)?;
    let stage = Stage::Reference {
        omega2: w2,
        volume: v,
    };
    let x = walk(&sys, stage, &mut work, st, (a_free, x), a_pin)?;
    let pinned = Membrane {
        line: Line::Pinned(a_pin),
        ..sys
    };
    let r = finished(&pinned, (w2, v), &x, ContactState::Pinned, st, work.used)?;
    Ok((r, a_free))
}

/// The state sliding with the pinning force `force` held, at the scene's
/// (V, omega2): from the free equilibrium (f = 0), f moved to `force`.
pub fn sliding_at(
    scene: &Scene,
    force: f64,
    state: ContactState,
    st: &ShootSettings,
) -> Result<Report, ShootError> {
    settings_and_scene(scene, st)?;
    let mut work = Work::new(scene.budget());
    let (v, w2) = (scene.volume(), scene.gravity());
    let (sys, x, _) = free(scene, st, &mut work)?;
    let stage = Stage::Force {
        omega2: w2,
        volume: v,
    };
    let x = walk(&sys, stage, &mut work, st, (0.0, x), force)?;
    let sliding = Membrane {
        line: Line::Force(force),
        ..sys
    };
    finished(&sliding, (w2, v), &x, state, st, work.used)
}

fn settings_and_scene(scene: &Scene, st: &ShootSettings) -> Result<(), ShootError> {
    st.validate()?;
    supported(scene)
}

/// A pinned membrane scene: the state pinned at its `contact_reference`
/// when the force lies in the hysteresis range (or without angles), else
/// the state sliding at the bound it passed.
pub fn pinned_membrane(scene: &Scene, st: &ShootSettings) -> Result<Report, ShootError> {
    let clock = Instant::now();
    let Some(elastocap_model::Pin::Reference(a_pin)) = scene.pin() else {
        return Err(ShootError::InvalidScene {
            field: "contact.contact_reference",
            value: f64::NAN,
            allowed: "a membrane scene with a pinned line (contact.pinned = true)",
        });
    };
    let (mut r, _) = pinned_at(scene, a_pin, st)?;
    if let Some(h) = scene.hysteresis() {
        let f = r.value(elastocap_model::Quantity::PinningForce);
        let state = h.state(f);
        if let Some(fb) = h.bound_force(state) {
            r = sliding_at(scene, fb, state, st)?;
        }
    }
    r.solve_ms = clock.elapsed().as_secs_f64() * 1e3;
    Ok(r)
}
