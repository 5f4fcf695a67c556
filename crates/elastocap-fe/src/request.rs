//! What one solve is asked: the scene, a warm start, the cap guess's
//! angle, a held contact coordinate and the element count (the numerics
//! are the solver's [`crate::Settings`]).

use elastocap_model::Scene;

use crate::solution::{SolveError, State};

/// What to solve and from where: the problem data of one solve (the
/// numerics are the solver's [`crate::Settings`]).
#[derive(Debug, Clone, Copy)]
pub struct Request<'a> {
    /// the scene to solve
    pub scene: &'a Scene,
    /// warm start from this state (its mesh is kept); `None`: the cap guess
    pub start: Option<&'a State>,
    /// the cap guess's angle in degrees (default: the Young angle, 90 without surface energies)
    pub initial_angle_deg: Option<f64>,
    /// hold the contact line's reference radius A at this value (a member
    /// of the force-only family of §4); `None`: A is free and stretch
    /// continuity emerges
    pub frozen_contact_reference: Option<f64>,
    /// total element count (default: the scene's)
    pub elements: Option<usize>,
}

impl<'a> Request<'a> {
    /// A request for `scene` with every option at its default: the cap
    /// guess, the scene's element count, A free.
    pub fn new(scene: &'a Scene) -> Request<'a> {
        Request {
            scene,
            start: None,
            initial_angle_deg: None,
            frozen_contact_reference: None,
            elements: None,
        }
    }
    /// Warm-start from `start` (its mesh is kept).
    pub fn with_start(mut self, start: &'a State) -> Self {
        self.start = Some(start);
        self
    }
    /// Use a cap guess of angle `deg` (degrees) instead of the default.
    pub fn with_initial_angle_deg(mut self, deg: f64) -> Self {
        self.initial_angle_deg = Some(deg);
        self
    }
    /// Hold the contact line's reference radius A at `a` (by r0).
    pub fn with_frozen_contact_reference(mut self, a: f64) -> Self {
        self.frozen_contact_reference = Some(a);
        self
    }
    /// Use `n` elements in total instead of the scene's count.
    pub fn with_elements(mut self, n: usize) -> Self {
        self.elements = Some(n);
        self
    }

    pub(crate) fn validate(&self) -> Result<(), SolveError> {
        let bad = |field, value, allowed| {
            Err(SolveError::Request {
                field,
                value,
                allowed,
            })
        };
        if let Some(elastocap_model::Pin::Rim) = self.scene.pin() {
            return bad(
                "substrate.needle",
                1.0,
                "a membrane or a rigid plane: a needle's drop is solved by \
                 elastocap_fe::needle::solve (the plate pinned at its rim, docs/pinned.md)",
            );
        }
        if let Some(a) = self.frozen_contact_reference {
            if self.scene.pin().is_some() {
                return bad(
                    "frozen_contact_reference",
                    a,
                    "none on a scene with a pinned line ([contact] pinned = true holds it)",
                );
            }
            if self.scene.is_rigid() {
                return bad(
                    "frozen_contact_reference",
                    a,
                    "none on a rigid [substrate] (no membrane, no reference radius A)",
                );
            }
            if !(a > 0.0 && a < 1.0) {
                return bad(
                    "frozen_contact_reference",
                    a,
                    "a reference radius strictly between 0 and 1",
                );
            }
        }
        if let Some(d) = self.initial_angle_deg {
            if !(d > 0.0 && d < 180.0) {
                return bad(
                    "initial_angle_deg",
                    d,
                    "an initial cap angle strictly between 0 and 180 degrees",
                );
            }
        }
        if let Some(n) = self.elements {
            if !(elastocap_model::scene::MIN_ELEMENTS..=elastocap_model::scene::MAX_ELEMENTS)
                .contains(&n)
            {
                return bad(
                    "elements",
                    n as f64,
                    "a whole number of elements from 24 to 1000000",
                );
            }
        }
        Ok(())
    }
}
