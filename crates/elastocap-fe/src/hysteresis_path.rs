//! Volume paths with contact-angle hysteresis (stick-slide, issue 20) by
//! the finite elements: at each volume, in the order given, the model's
//! rule ([`StickSlide`]) decides from the held state's pinning force (the
//! pin's KKT multiplier, `pinning.rs`) and the sliding state's line
//! position (`sliding.rs`): pinned while f lies in [f_R, f_A], sliding at
//! the bound it reaches (theta_d = theta_R or theta_A on a plane, the
//! force held at the bound on a membrane), pinned again where a sliding
//! line would turn back. The shooting's `hysteresis_path` is the
//! cross-check (a test).

use elastocap_model::hysteresis::LineSolves;
use elastocap_model::{ContactState, NoEquilibrium, Report, Scene, StickSlide};

use crate::request::Request;
use crate::solution::{Solution, SolveError, Status};
use crate::solver::Solver;

/// Why a path stopped before its last volume: the solve at `volume` was
/// no equilibrium (its status and typed reason).
#[derive(Debug, Clone, PartialEq)]
pub struct PathEnd {
    /// the volume V / r0^3 whose solve found no equilibrium
    pub volume: f64,
    /// how that solve ended
    pub status: Status,
    /// the typed reason there is no equilibrium, when known
    pub reason: Option<NoEquilibrium>,
}

impl std::fmt::Display for PathEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = elastocap_model::error::Num(self.volume);
        match &self.reason {
            Some(r) => write!(f, "at V = {v}: no equilibrium: {r}"),
            None => write!(f, "at V = {v}: the solve ended {}", self.status),
        }
    }
}

/// The rows of a path (one report per volume reached, `contact_state`
/// the line's) and why it stopped early (`None`: every volume).
#[derive(Debug, Clone)]
pub struct HysteresisPath {
    /// one report per volume reached, in the order given
    pub rows: Vec<Report>,
    /// why the path stopped early; `None` when every volume was reached
    pub end: Option<PathEnd>,
}

/// Why a step failed: bad input, or no equilibrium there.
enum Stop {
    Input(SolveError),
    End(PathEnd),
}

impl From<SolveError> for Stop {
    fn from(e: SolveError) -> Stop {
        Stop::Input(e)
    }
}

impl From<elastocap_model::SceneError> for Stop {
    fn from(e: elastocap_model::SceneError) -> Stop {
        Stop::Input(e.into())
    }
}

/// The solves of one volume for the rule; the last state computed is kept.
struct AtVolume<'s> {
    solver: &'s mut Solver,
    /// the scene at this volume, its line free (the angles kept)
    scene: Scene,
    /// the line's position before the step
    from: f64,
    /// the held state at `from`, once solved
    held: Option<Solution>,
    last: Option<Report>,
}

impl AtVolume<'_> {
    fn end(&self, sol: &Solution) -> Stop {
        Stop::End(PathEnd {
            volume: self.scene.volume(),
            status: sol.status(),
            reason: sol.outcome().reason().cloned(),
        })
    }

    /// The state held at `x` (a converged one, else the path's end).
    fn held_at(&mut self, x: f64) -> Result<Solution, Stop> {
        let at = self.scene.with_pin(Some(x))?;
        let sol = self.solver.solve_held(&Request::new(&at))?;
        if !sol.converged() {
            return Err(self.end(&sol));
        }
        Ok(sol)
    }
}

/// The line's position in a report: A on a membrane, a on a plane.
fn position(scene: &Scene, r: &Report) -> f64 {
    if scene.membrane().is_some() {
        r.contact_reference
    } else {
        r.contact_radius
    }
}

impl LineSolves for AtVolume<'_> {
    type Error = Stop;
    fn pinned(&mut self, x: f64) -> Result<f64, Stop> {
        let sol = self.held_at(x)?;
        let r = crate::report::report(&sol);
        let f = r.contact.map_or(f64::NAN, |c| c.pinning_force);
        if x == self.from {
            self.held = Some(sol);
        }
        self.last = Some(r);
        Ok(f)
    }
    fn sliding(&mut self, bound: ContactState) -> Result<f64, Stop> {
        let held = match self.held.take() {
            Some(s) => s,
            None => self.held_at(self.from)?,
        };
        let at = self.scene.with_pin(Some(self.from))?;
        let sol = crate::sliding::slide_to(self.solver, &Request::new(&at), held, bound)?;
        if !sol.converged() {
            return Err(self.end(&sol));
        }
        let r = crate::report::report(&sol);
        let x = position(&self.scene, &r);
        self.last = Some(r);
        Ok(x)
    }
}

/// Follow `scene` (a membrane or a rigid plane with `[contact]` angles)
/// through `volumes` in order: a pinned scene starts pinned at its
/// `[contact]` position, a free one at its free equilibrium, pinned there
/// from the next volume on. Bad input (no angles, a needle, a volume out
/// of range) is a `SolveError::Request`; a volume without equilibrium
/// ends the path (`end`; no rows when it is the first).
pub fn hysteresis_path(
    solver: &mut Solver,
    scene: &Scene,
    volumes: &[f64],
) -> Result<HysteresisPath, SolveError> {
    let bad = |field, value, allowed| SolveError::Request {
        field,
        value,
        allowed,
    };
    let h = scene.hysteresis().ok_or(bad(
        "contact",
        f64::NAN,
        "a scene with [contact] receding_angle_deg and/or advancing_angle_deg",
    ))?;
    if scene.is_needle() {
        return Err(bad(
            "substrate.needle",
            1.0,
            "a membrane or a rigid plane (a needle pins its line at the rim)",
        ));
    }
    let mut rows = Vec::new();
    let mut line: Option<StickSlide> = scene.pin().map(|p| StickSlide::pinned(h, p.value()));
    for &v in volumes {
        let at = scene.with_volume(v)?;
        let free = at.with_pin(None)?;
        let mut solves = AtVolume {
            solver: &mut *solver,
            scene: free.clone(),
            from: line.map_or(f64::NAN, |l| l.position),
            held: None,
            last: None,
        };
        let step = match line.as_mut() {
            // the first volume of a free scene: its free equilibrium
            None => match solves.solver.solve(&free) {
                Ok(sol) if sol.converged() => {
                    let r = crate::report::report(&sol);
                    line = Some(StickSlide::free(h, position(&free, &r)));
                    solves.last = Some(r);
                    Ok(ContactState::Free)
                }
                Ok(sol) => Err(solves.end(&sol)),
                Err(e) => Err(Stop::Input(e)),
            },
            Some(l) => l.step(&mut solves),
        };
        match step {
            Ok(state) => {
                let mut r = solves.last.take().expect("a state was solved");
                let mut c = r
                    .contact
                    .unwrap_or_else(|| elastocap_model::ContactReport::empty(state));
                c.contact_state = state;
                r.contact = Some(c);
                rows.push(r);
            }
            Err(Stop::Input(e)) => return Err(e),
            Err(Stop::End(end)) => {
                return Ok(HysteresisPath {
                    rows,
                    end: Some(end),
                })
            }
        }
    }
    Ok(HysteresisPath { rows, end: None })
}
