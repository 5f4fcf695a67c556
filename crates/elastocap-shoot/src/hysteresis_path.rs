//! Volume paths with contact-angle hysteresis (stick-slide) by shooting:
//! the reference for the FE's `sweep --hysteresis`. At each volume, in
//! the order given, the model's rule ([`StickSlide`]) decides from the
//! pinned state's force and the sliding state's line position: pinned
//! while f lies in [f_R, f_A], then sliding at the bound reached (theta_d
//! = theta_R or theta_A on a plane, the force held on a membrane), pinned
//! again where a sliding line would turn back.

use elastocap_model::hysteresis::LineSolves;
use elastocap_model::{ContactState, Hysteresis, Report, Scene, StickSlide};

use crate::{ShootError, ShootSettings};

/// The rows of a path, and why it stopped early (`None`: every volume).
#[derive(Debug, Clone)]
pub struct HysteresisPath {
    /// one report per volume reached, its `contact_state` the line's
    pub rows: Vec<Report>,
    /// why the path stopped before its last volume (`None`: it did not)
    pub end: Option<ShootError>,
}

/// The solves of one volume for the rule: the pinned and sliding states
/// of the scene at that volume; the last one computed is kept.
struct AtVolume<'a> {
    scene: Scene,
    h: Hysteresis,
    st: &'a ShootSettings,
    last: Option<Report>,
}

impl AtVolume<'_> {
    fn position(&self, r: &Report) -> f64 {
        if self.scene.membrane().is_some() {
            r.contact_reference
        } else {
            r.contact_radius
        }
    }
}

impl LineSolves for AtVolume<'_> {
    type Error = ShootError;
    fn pinned(&mut self, position: f64) -> Result<f64, ShootError> {
        let s = self
            .scene
            .with_pin(Some(position))
            .map_err(|_| ShootError::InvalidScene {
                field: "contact.contact_reference",
                value: position,
                allowed: "a line position inside the clamp (0 < A, a < 1)",
            })?;
        let r = if s.membrane().is_some() {
            crate::pinning::pinned_at(&s, position, self.st)?.0
        } else {
            crate::pinned_plane::pinned_state(&s, self.st)?
        };
        let f = r.value(elastocap_model::Quantity::PinningForce);
        self.last = Some(r);
        Ok(f)
    }
    fn sliding(&mut self, bound: ContactState) -> Result<f64, ShootError> {
        let r = if self.scene.membrane().is_some() {
            let f = self.h.bound_force(bound).unwrap_or(f64::NAN);
            crate::pinning::sliding_at(&self.scene, f, bound, self.st)?
        } else {
            crate::pinned_plane::sliding(&self.scene, bound, self.st)?
        };
        let x = self.position(&r);
        self.last = Some(r);
        Ok(x)
    }
}

/// Follow `scene` (a membrane or a rigid plane with `[contact]` angles)
/// through `volumes` in order: a pinned scene starts pinned at its
/// `[contact]` radius, a free one at its free equilibrium, pinned there
/// from the next volume on.
pub fn hysteresis_path(
    scene: &Scene,
    volumes: &[f64],
    st: &ShootSettings,
) -> Result<HysteresisPath, ShootError> {
    let h = scene.hysteresis().ok_or(ShootError::InvalidScene {
        field: "contact",
        value: f64::NAN,
        allowed: "a scene with [contact] receding_angle_deg and/or advancing_angle_deg",
    })?;
    if scene.is_needle() {
        return Err(ShootError::InvalidScene {
            field: "substrate.needle",
            value: 1.0,
            allowed: "a membrane or a rigid plane (a needle pins its line at the rim)",
        });
    }
    let mut rows = Vec::new();
    let mut line: Option<StickSlide> = scene.pin().map(|p| StickSlide::pinned(h, p.value()));
    for (k, &v) in volumes.iter().enumerate() {
        let at = scene.with_volume(v).map_err(|_| ShootError::InvalidScene {
            field: "drop.volume",
            value: v,
            allowed: "a drop volume 1e-12 <= V <= 1e6",
        })?;
        let mut solves = AtVolume {
            scene: at.with_pin(None).unwrap_or_else(|_| at.clone()),
            h,
            st,
            last: None,
        };
        let step = match line.as_mut() {
            // the first volume of a free scene: its free equilibrium
            None => crate::shoot(&solves.scene, st).map(|r| {
                line = Some(StickSlide::free(h, solves.position(&r)));
                solves.last = Some(r);
                ContactState::Free
            }),
            Some(l) => l.step(&mut solves),
        };
        match step {
            Ok(state) => {
                let mut r = solves.last.take().expect("a state was solved");
                if let Some(c) = r.contact.as_mut() {
                    c.contact_state = state;
                }
                rows.push(r);
            }
            Err(e) if k > 0 => {
                return Ok(HysteresisPath { rows, end: Some(e) });
            }
            Err(e) => return Err(e),
        }
    }
    Ok(HysteresisPath { rows, end: None })
}
