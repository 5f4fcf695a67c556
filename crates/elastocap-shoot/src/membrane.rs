//! The drop on the membrane as a [`Shooting`] system: the six unknowns of
//! `shape.rs` over a continuation stage, its zero-gravity start (the closed
//! form of docs/theory.md §2) and the physical reading of its states.

use elastocap_model::error::Num;
use elastocap_model::scene::MIN_VOLUME;
use elastocap_model::zero_gravity::{self, ZeroGravityError};
use elastocap_model::{Kind, NoEquilibrium, Parameter, Scene};

use crate::error::Stall;
use crate::newton::Cause;
use crate::rk::Tolerance;
use crate::shape::{Closure, Problem, Shape, Shot, M};
use crate::stage::{Shooting, Stage};
use crate::ShootError;

/// Angles of the Engulfs rule (`classify.rs`): the membrane wraps the liquid
/// (j theta_wm > 90 deg) and the liquid wedge theta_d + j theta_wm > 150 deg.
const WRAP: f64 = std::f64::consts::FRAC_PI_2;
const WEDGE: f64 = 150.0 * std::f64::consts::PI / 180.0;

/// The contact line of the gravity and volume stages.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Line {
    /// stretch continuity (5.12): the equilibrium of a free line
    Free,
    /// pinned at the reference radius A
    Pinned(f64),
    /// sliding with the pinning force f held
    Force(f64),
}

/// The membrane system of a scene over one stage.
#[derive(Debug, Clone)]
pub struct Membrane {
    pub scene: Scene,
    pub tol: Tolerance,
    pub stage: Stage,
    /// the line of the gravity and volume stages (free for `new`)
    pub line: Line,
}

impl Membrane {
    pub fn new(scene: &Scene, tol: Tolerance, stage: Stage) -> Membrane {
        Membrane {
            scene: scene.clone(),
            tol,
            stage,
            line: Line::Free,
        }
    }

    /// The physical problem at lambda.
    pub fn problem(&self, lambda: f64) -> Problem {
        let (omega2, volume) = self.stage.omega2_volume(lambda);
        let closure = match self.stage {
            Stage::Angle { .. } => Closure::Family { theta_d: lambda },
            Stage::Reference { .. } => Closure::Pinned { a_ref: lambda },
            Stage::Force { .. } => Closure::Sliding { force: lambda },
            Stage::Gravity { .. } | Stage::Volume { .. } => match self.line {
                Line::Free => Closure::Uniform,
                Line::Pinned(a_ref) => Closure::Pinned { a_ref },
                Line::Force(force) => Closure::Sliding { force },
            },
        };
        Problem::new(&self.scene, self.tol, omega2, volume, closure)
    }

    pub fn shape(&self, lambda: f64, x: &[f64; M]) -> Result<Shape, Shot> {
        self.problem(lambda).shape(x)
    }

    /// The zero-gravity closed form at `volume` could not be built: typed.
    fn closed_form_error(&self, volume: f64, e: ZeroGravityError) -> ShootError {
        let sc = &self.scene;
        match e {
            // the membrane at rest (T^m = T0^m) cannot close the triangle,
            // and no stretch the drop can give it closes it (rule (a))
            ZeroGravityError::TriangleOpen => ShootError::NoEquilibrium {
                reason: NoEquilibrium::NeumannOpen {
                    t_wm: sc.mechanical_pretension() + sc.gamma_wet(),
                    t_dm: sc.mechanical_pretension() + sc.gamma_dry(),
                },
                detail: format!("zero-gravity closed form at V = {volume}"),
            },
            ZeroGravityError::ReachesClamp => ShootError::NoEquilibrium {
                reason: NoEquilibrium::ReachesClamp {
                    parameter: Parameter::Volume,
                    reached: self.clamp_volume(volume),
                    requested: volume,
                    contact_radius: 1.0,
                },
                detail: "zero-gravity closed form".into(),
            },
        }
    }

    /// The volume at which the zero-gravity contact circle reaches the
    /// clamp (bisection in ln V below `failing`, which is past it).
    fn clamp_volume(&self, failing: f64) -> f64 {
        let inside = |v: f64| {
            self.scene.with_volume(v).is_ok_and(|s| {
                !matches!(zero_gravity::solve(&s), Err(ZeroGravityError::ReachesClamp))
            })
        };
        let (mut lo, mut hi) = ((failing * 1e-6).max(MIN_VOLUME), failing);
        if !inside(lo) {
            return failing;
        }
        for _ in 0..60 {
            let mid = (lo * hi).sqrt();
            if inside(mid) {
                lo = mid
            } else {
                hi = mid
            }
        }
        hi
    }
}

impl Shooting<M> for Membrane {
    fn stage(&self) -> Stage {
        self.stage
    }
    fn at(&self, stage: Stage) -> Membrane {
        Membrane {
            stage,
            ..self.clone()
        }
    }
    fn kind(&self) -> Kind {
        self.scene.kind()
    }
    fn tol(&self) -> Tolerance {
        self.tol
    }
    fn with_tol(&self, tol: Tolerance) -> Membrane {
        Membrane {
            tol,
            ..self.clone()
        }
    }
    fn residual(&self, lambda: f64, x: &[f64; M]) -> Result<[f64; M], Shot> {
        self.problem(lambda).residual(x)
    }

    /// Shooting unknowns of the closed form: a spherical cap drop with
    /// s_d = theta_d / beta; s_w by event location (`Problem::with_wet_arc_length`).
    fn zero_gravity(&self, volume: f64) -> Result<[f64; M], ShootError> {
        let at = self
            .scene
            .with_volume(volume)
            .map_err(|_| ShootError::InvalidSettings {
                field: "start_volume",
                value: volume,
                allowed: "a volume the scene accepts (>= 1e-12)",
            })?;
        let z = zero_gravity::solve(&at).map_err(|e| self.closed_form_error(volume, e))?;
        let x = [
            z.apex_curvature,
            z.theta_d / z.apex_curvature,
            z.apex_height,
            z.membrane_centre_height,
            z.t_m,
        ];
        Problem::new(&self.scene, self.tol, 0.0, volume, Closure::Uniform)
            .with_wet_arc_length(x, z.theta_wm)
            .map_err(|shot| ShootError::Stalled {
                parameter: Some(Parameter::Volume),
                reached: volume,
                requested: volume,
                stall: Stall::Corrector(Cause::Start(shot)),
            })
    }

    fn contact_radius(&self, lambda: f64, x: &[f64; M]) -> Option<f64> {
        self.shape(lambda, x).ok().map(|s| s.a)
    }

    fn wrapped(&self, lambda: f64, x: &[f64; M]) -> bool {
        let j = self.scene.j();
        self.shape(lambda, x)
            .is_ok_and(|s| j * s.theta_wm > WRAP && s.theta_d + j * s.theta_wm > WEDGE)
    }

    fn describe(&self, lambda: f64, x: &[f64; M]) -> String {
        let (omega2, volume) = self.stage.omega2_volume(lambda);
        match self.shape(lambda, x) {
            Ok(s) => format!(
                "theta_d = {:.2} deg, theta_wm = {:.2} deg, theta_dm = {:.2} deg, T^m = {:.5}, \
                 a = {:.4} at V = {}, omega2 = {}",
                s.theta_d.to_degrees(),
                s.theta_wm.to_degrees(),
                s.theta_dm.to_degrees(),
                s.t_wm_m,
                s.a,
                Num(volume),
                Num(omega2)
            ),
            Err(e) => format!(
                "a state that cannot be shot ({e}) at V = {}, omega2 = {}",
                Num(volume),
                Num(omega2)
            ),
        }
    }
}
