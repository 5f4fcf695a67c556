//! [`shoot`]: a scene solved by shooting (Appendix C), by the system its
//! support and contact line ask for: a needle's rim, a rigid plane (pinned
//! or free), a membrane (pinned or free).

use std::time::Instant;

use elastocap_model::{ContactReport, ContactState, Report, Scene};

use crate::estimate;
use crate::membrane::Membrane;
use crate::report;
use crate::shape::M;
use crate::solve::{equilibrium, supported, tolerance};
use crate::stage::{Shooting, Stage};
use crate::work::Work;
use crate::{ShootError, ShootSettings};

/// A free line's contact report: none without `[contact]`; with its
/// hysteresis angles the state free and the force 0.
pub fn free_line(scene: &Scene) -> Option<ContactReport> {
    scene.contact().map(|_| ContactReport {
        pinning_force: 0.0,
        stretch_jump_signed: if scene.membrane().is_some() {
            0.0
        } else {
            f64::NAN
        },
        ..ContactReport::empty(ContactState::Free)
    })
}

/// Solve the scene by shooting (Appendix C) and report the equilibrium,
/// with an a-posteriori error estimate of every quantity (`estimate.rs`).
pub fn shoot(scene: &Scene, settings: &ShootSettings) -> Result<Report, ShootError> {
    let clock = Instant::now();
    settings.validate()?;
    if scene.is_needle() {
        return crate::needle::needle_drop(scene, settings);
    }
    if scene.is_rigid() {
        if scene.pin().is_some() {
            return crate::pinned_plane::pinned_plane(scene, settings);
        }
        let mut r = crate::rigid::rigid_plane(scene, settings)?;
        r.contact = free_line(scene);
        return Ok(r);
    }
    supported(scene)?;
    if scene.pin().is_some() {
        return crate::pinning::pinned_membrane(scene, settings);
    }
    let mut work = Work::new(scene.budget());
    let (v, w2) = (scene.volume(), scene.gravity());
    let sys = Membrane::new(scene, tolerance(settings), Stage::Volume { omega2: w2 });
    let x: [f64; M] = equilibrium(&sys, &mut work, settings, v, w2)?;
    let mut r = report::membrane(&sys, (w2, v), &x, settings, work.used)?;
    let at = sys.at(Stage::Gravity { volume: v });
    r.errors = estimate::natural(&at, w2, &x, settings, &r, |s, y| {
        estimate::membrane_report(s, w2, y)
    });
    r.contact = free_line(scene);
    r.solve_ms = clock.elapsed().as_secs_f64() * 1e3;
    Ok(r)
}
