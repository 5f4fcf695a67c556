//! Pinned contact lines and contact-angle hysteresis, for every solver:
//! where a line is pinned ([`Pin`]), the state it is in ([`ContactState`]),
//! the range of the pinning force that holds it ([`Hysteresis`]) and the
//! stick-slide rule of a volume path ([`StickSlide`]).
//!
//! The pinning force f is the multiplier of the constraint A = A_pin (a =
//! a_pin on a rigid plane) divided by the line's length 2 pi a, signed
//! positive when the line would advance: f = -(dH_T/dA) / (2 pi a) at the
//! pinned state (docs/theory.md §12). On a plane f = cos theta_Y - cos
//! theta (tensions by gamma). The line stays pinned while
//! f_R = cos theta_Y - cos theta_R <= f <= f_A = cos theta_Y - cos theta_A
//! and slides at the bound it reaches.

use serde::{Deserialize, Serialize};

use crate::angle::cos_deg;

/// The state of a contact line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactState {
    /// not pinned: Young's law (a plane) or stretch continuity (5.12)
    Free,
    /// held where it is: the pinning force is in range (or unbounded)
    Pinned,
    /// sliding inwards at the receding bound (theta_d = theta_R on a plane)
    Receding,
    /// sliding outwards at the advancing bound (theta_d = theta_A on a plane)
    Advancing,
}

impl ContactState {
    /// The JSON `contact_state` string.
    pub fn as_str(self) -> &'static str {
        match self {
            ContactState::Free => "free",
            ContactState::Pinned => "pinned",
            ContactState::Receding => "receding",
            ContactState::Advancing => "advancing",
        }
    }
    /// The line moves at a bound (receding or advancing).
    pub fn sliding(self) -> bool {
        matches!(self, ContactState::Receding | ContactState::Advancing)
    }
}

impl std::fmt::Display for ContactState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Where a pinned contact line is held.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Pin {
    /// on a membrane: the line's radius A in the pre-stretched state (0 < A < 1)
    Reference(f64),
    /// on a rigid plane: the contact radius a (0 < a < 1)
    Radius(f64),
    /// at a needle's rim, r = 1 (lengths by the needle's outer radius)
    Rim,
}

impl Pin {
    /// The pinned coordinate: A, a, or 1 at the rim.
    pub fn value(self) -> f64 {
        match self {
            Pin::Reference(x) | Pin::Radius(x) => x,
            Pin::Rim => 1.0,
        }
    }
    /// The scene field that gives it.
    pub fn field(self) -> &'static str {
        match self {
            Pin::Reference(_) => "contact.contact_reference",
            Pin::Radius(_) => "contact.contact_radius",
            Pin::Rim => "substrate.needle",
        }
    }
}

/// The receding and advancing angles of a contact line: the range of the
/// pinning force that holds it. An angle not given is no bound on that side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Hysteresis {
    /// theta_R in degrees (`None`: the line never recedes)
    pub receding_angle_deg: Option<f64>,
    /// theta_A in degrees (`None`: the line never advances)
    pub advancing_angle_deg: Option<f64>,
    /// cos theta_Y = gamma_sv - gamma_sl (6.1)
    pub cos_young: f64,
}

impl Hysteresis {
    /// f_R = cos theta_Y - cos theta_R (<= 0); -inf without theta_R.
    pub fn receding_force(&self) -> f64 {
        self.receding_angle_deg
            .map_or(f64::NEG_INFINITY, |d| self.cos_young - cos_deg(d))
    }
    /// f_A = cos theta_Y - cos theta_A (>= 0); +inf without theta_A.
    pub fn advancing_force(&self) -> f64 {
        self.advancing_angle_deg
            .map_or(f64::INFINITY, |d| self.cos_young - cos_deg(d))
    }
    /// The state a line pinned with force `f` takes: pinned while f is in
    /// [f_R, f_A], else sliding at the bound it passed.
    pub fn state(&self, f: f64) -> ContactState {
        if f < self.receding_force() {
            ContactState::Receding
        } else if f > self.advancing_force() {
            ContactState::Advancing
        } else {
            ContactState::Pinned
        }
    }
    /// The force held at a sliding state's bound (`None` for others).
    pub fn bound_force(&self, state: ContactState) -> Option<f64> {
        match state {
            ContactState::Receding => Some(self.receding_force()),
            ContactState::Advancing => Some(self.advancing_force()),
            _ => None,
        }
        .filter(|f| f.is_finite())
    }
    /// The angle of a sliding state's bound in degrees (`None` for others):
    /// theta_d on a rigid plane.
    pub fn bound_angle_deg(&self, state: ContactState) -> Option<f64> {
        match state {
            ContactState::Receding => self.receding_angle_deg,
            ContactState::Advancing => self.advancing_angle_deg,
            _ => None,
        }
    }
}

/// What a solver computes for one step of a path, at the new parameter
/// value: the pinned state at a line position, or the sliding state at a
/// bound (the line's new position).
pub trait LineSolves {
    /// Why a solve failed.
    type Error;
    /// The pinned equilibrium with the line at `position` (A or a): its
    /// pinning force.
    fn pinned(&mut self, position: f64) -> Result<f64, Self::Error>;
    /// The equilibrium sliding at `bound` (receding or advancing): the
    /// line's position.
    fn sliding(&mut self, bound: ContactState) -> Result<f64, Self::Error>;
}

/// The stick-slide rule of a path (a volume path: evaporation, inflation):
/// the line stays where it is while its pinning force is in range; past a
/// bound it slides at that bound; a sliding line that would move back is
/// pinned again where it stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickSlide {
    /// the line's receding and advancing bounds
    pub hysteresis: Hysteresis,
    /// the line's current state
    pub state: ContactState,
    /// the line's current position (A on a membrane, a on a plane)
    pub position: f64,
}

impl StickSlide {
    /// A line pinned at `position` (a pinned scene's start).
    pub fn pinned(hysteresis: Hysteresis, position: f64) -> StickSlide {
        StickSlide {
            hysteresis,
            state: ContactState::Pinned,
            position,
        }
    }
    /// A line starting free at `position` (the free equilibrium's): from
    /// the next step on it is pinned there.
    pub fn free(hysteresis: Hysteresis, position: f64) -> StickSlide {
        StickSlide {
            hysteresis,
            state: ContactState::Free,
            position,
        }
    }

    /// One step: the state and position the line takes at the new
    /// parameter value, and which of the solver's states it is (the last
    /// one computed is the one returned: `pinned` last for a pinned state,
    /// `sliding` last for a sliding one).
    pub fn step<S: LineSolves>(&mut self, solves: &mut S) -> Result<ContactState, S::Error> {
        let h = self.hysteresis;
        if self.state.sliding() {
            let x = solves.sliding(self.state)?;
            let onward = match self.state {
                ContactState::Advancing => x >= self.position,
                _ => x <= self.position,
            };
            if onward {
                self.position = x;
                return Ok(self.state);
            }
        }
        // pinned where the line is (a sliding line that would turn back stops)
        let f = solves.pinned(self.position)?;
        let next = h.state(f);
        if next.sliding() {
            self.position = solves.sliding(next)?;
        }
        self.state = next;
        Ok(next)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plane(young: f64, rec: f64, adv: f64) -> Hysteresis {
        Hysteresis {
            receding_angle_deg: Some(rec),
            advancing_angle_deg: Some(adv),
            cos_young: cos_deg(young),
        }
    }

    #[test]
    fn force_range_and_states() {
        let h = plane(75.0, 55.0, 95.0);
        let (fr, fa) = (h.receding_force(), h.advancing_force());
        assert!(fr < 0.0 && fa > 0.0);
        assert!((fr - (75f64.to_radians().cos() - 55f64.to_radians().cos())).abs() < 1e-15);
        assert_eq!(h.state(0.0), ContactState::Pinned);
        assert_eq!(h.state(fr), ContactState::Pinned);
        assert_eq!(h.state(fa), ContactState::Pinned);
        assert_eq!(h.state(fr - 1e-9), ContactState::Receding);
        assert_eq!(h.state(fa + 1e-9), ContactState::Advancing);
        assert_eq!(h.bound_angle_deg(ContactState::Receding), Some(55.0));
        assert_eq!(h.bound_force(ContactState::Pinned), None);
        // no angles: always pinned
        let none = Hysteresis {
            receding_angle_deg: None,
            advancing_angle_deg: None,
            cos_young: 0.3,
        };
        assert_eq!(none.state(-1e9), ContactState::Pinned);
        assert_eq!(none.state(1e9), ContactState::Pinned);
        assert_eq!(none.bound_force(ContactState::Receding), None);
    }

    /// A spherical cap on a plane without gravity: V = pi a^3 f(theta).
    struct Cap {
        volume: f64,
        h: Hysteresis,
        log: Vec<&'static str>,
    }
    fn cap_angle(v: f64, a: f64) -> f64 {
        // bisection of pi a^3 f(theta) = v for theta in (0, pi)
        let f = |t: f64| (2.0 - 3.0 * t.cos() + t.cos().powi(3)) / (3.0 * t.sin().powi(3));
        let (mut lo, mut hi) = (1e-9, std::f64::consts::PI - 1e-9);
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if std::f64::consts::PI * a.powi(3) * f(m) < v {
                lo = m
            } else {
                hi = m
            }
        }
        0.5 * (lo + hi)
    }
    fn cap_radius(v: f64, theta_deg: f64) -> f64 {
        let t = theta_deg.to_radians();
        let f = (2.0 - 3.0 * t.cos() + t.cos().powi(3)) / (3.0 * t.sin().powi(3));
        (v / (std::f64::consts::PI * f)).cbrt()
    }
    impl LineSolves for Cap {
        type Error = ();
        fn pinned(&mut self, a: f64) -> Result<f64, ()> {
            self.log.push("pinned");
            Ok(self.h.cos_young - cap_angle(self.volume, a).cos())
        }
        fn sliding(&mut self, bound: ContactState) -> Result<f64, ()> {
            self.log.push("sliding");
            Ok(cap_radius(
                self.volume,
                self.h.bound_angle_deg(bound).unwrap(),
            ))
        }
    }

    /// Evaporation then inflation of a cap: pinned (theta falls), receding
    /// at theta_R (a falls), pinned again when the volume grows (theta
    /// rises), advancing at theta_A.
    #[test]
    fn a_volume_path_sticks_and_slides() {
        let h = plane(75.0, 55.0, 95.0);
        let a0 = cap_radius(0.05, 75.0);
        let mut line = StickSlide::free(h, a0);
        let mut cap = Cap {
            volume: 0.05,
            h,
            log: vec![],
        };
        let mut states = vec![];
        let mut radii = vec![];
        let vols: Vec<f64> = (0..30)
            .map(|k| 0.05 - 0.0015 * k as f64)
            .chain((0..40).map(|k| 0.0075 + 0.003 * k as f64))
            .collect();
        for v in vols {
            cap.volume = v;
            states.push(line.step(&mut cap).unwrap());
            radii.push(line.position);
        }
        use ContactState::*;
        let first = |s| states.iter().position(|x| *x == s).unwrap();
        let (r, p2, adv) = (first(Receding), 30, first(Advancing));
        // pinned first, the radius fixed
        assert!(states[..r].iter().all(|s| *s == Pinned));
        assert!(radii[..r].iter().all(|x| *x == a0));
        // receding: the radius falls, at theta_R
        assert!(states[r..30].iter().all(|s| *s == Receding));
        assert!(radii[r..30].windows(2).all(|w| w[1] < w[0]));
        // the volume grows again: pinned where it stopped, then advancing
        assert_eq!(states[p2], Pinned);
        assert!(adv > p2 && states[p2..adv].iter().all(|s| *s == Pinned));
        assert!(radii[p2..adv].iter().all(|x| *x == radii[29]));
        assert!(radii[adv..].windows(2).all(|w| w[1] > w[0]));
        // the last solve of each step is the state returned
        assert_eq!(cap.log.last(), Some(&"sliding"));
    }
}
