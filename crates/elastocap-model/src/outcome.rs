//! How a solve ends, shared by the FE minimizer and the shooting solver:
//! [`Status`] (serialized as the JSON `status` string), the physical
//! reason when no equilibrium exists ([`NoEquilibrium`]), and the
//! acceptance checks a converged state must pass ([`CheckFailure`]).

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::error::{Num, SceneError};
use crate::kind::Kind;
use crate::parameter::Parameter;

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Status {
    /// an equilibrium that passed every acceptance check
    #[serde(rename = "converged")]
    Converged,
    /// no equilibrium exists; the reason is a [`NoEquilibrium`]
    #[serde(rename = "no equilibrium")]
    NoEquilibrium,
    /// the iteration budget (`[solver] max_iterations`) ran out
    #[serde(rename = "maximum iterations reached")]
    MaxIterations,
    /// the wall-clock budget (`[solver] time_limit_s`) ran out
    #[serde(rename = "wall-clock limit reached")]
    TimeLimit,
    /// no acceptable step along the Newton direction
    #[serde(rename = "line search failed")]
    LineSearchFailed,
    /// the Hessian could not be shifted to the inertia of a minimum
    #[serde(rename = "inertia correction failed")]
    InertiaCorrectionFailed,
    /// continuation from an easier scene stopped without a physical reason
    #[serde(rename = "continuation stalled")]
    ContinuationStalled,
    /// a stationary state that failed an acceptance check ([`CheckFailure`])
    #[serde(rename = "acceptance checks failed")]
    Rejected,
    /// an equilibrium of the discrete problem that the mesh does not
    /// resolve: its error estimates cannot be trusted ([`NotResolved`])
    #[serde(rename = "not resolved")]
    NotResolved,
}

impl Status {
    /// The JSON `status` string.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::NoEquilibrium => "no equilibrium",
            Status::MaxIterations => "maximum iterations reached",
            Status::TimeLimit => "wall-clock limit reached",
            Status::LineSearchFailed => "line search failed",
            Status::InertiaCorrectionFailed => "inertia correction failed",
            Status::ContinuationStalled => "continuation stalled",
            Status::Rejected => "acceptance checks failed",
            Status::NotResolved => "not resolved",
        }
    }
    /// A resolved equilibrium that passed every check: the only state
    /// reported as an answer.
    pub fn converged(self) -> bool {
        self == Status::Converged
    }
    /// An equilibrium of the discrete problem that passed the acceptance
    /// checks, resolved or not (a start for warm solves and continuation).
    pub fn equilibrium(self) -> bool {
        matches!(self, Status::Converged | Status::NotResolved)
    }
    /// The user's budget (iterations or time) ran out.
    pub fn budget_spent(self) -> bool {
        matches!(self, Status::MaxIterations | Status::TimeLimit)
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// What a drop does past a fold of its branch (descriptive; the typed
/// outcome is the fold itself).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FoldMechanism {
    /// a pendent drop too heavy for its contact line detaches
    Detaches,
    /// a sessile drop sinks into a pouch that closes over it
    Sinks,
    /// the membrane wraps the drop, Neumann's triangle at its closing edge
    Engulfs,
}

/// Why no equilibrium exists: the physical reason, typed. FE and shooting
/// give the same variant for the same scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum NoEquilibrium {
    /// The branch that starts at small drops turns back at a fold in
    /// `parameter`: no equilibrium on it beyond `limit` (for the volume,
    /// V_max) towards the requested value.
    Fold {
        /// the parameter the branch folds in
        parameter: Parameter,
        /// its value at the fold (V_max for the volume)
        limit: f64,
        /// the value asked for
        requested: f64,
        /// what the drop does past the fold
        mechanism: FoldMechanism,
        /// the estimated error of `limit` (the FE: Richardson from the fold
        /// located on two nested meshes; `None` where none was made)
        #[serde(default, skip_serializing_if = "Option::is_none")]
        limit_error: Option<f64>,
    },
    /// The contact circle reaches the clamp (a -> 1): the liquid would
    /// spill over the clamped edge.
    ReachesClamp {
        /// the parameter followed
        parameter: Parameter,
        /// the parameter's value where the contact radius reached `contact_radius`
        reached: f64,
        /// the value asked for
        requested: f64,
        /// the contact radius a reached (about 1)
        contact_radius: f64,
    },
    /// The total tensions T_wm, T_dm and the liquid's 1 cannot form
    /// Neumann's triangle (2.27): the drop would engulf the membrane.
    NeumannOpen {
        /// the wet membrane's total tension T_wm
        t_wm: f64,
        /// the dry membrane's total tension T_dm
        t_dm: f64,
    },
    /// The membrane would be in compression (T0 <= 2 gamma_sv): it wrinkles.
    Compression {
        /// the pre-tension T0
        pretension: f64,
        /// the membrane–air energy gamma_sv
        gamma_sv: f64,
    },
    /// An equilibrium of the axisymmetric membrane equations would carry a
    /// compressive total tension (a law with T_s != T_phi, e.g. a swollen
    /// wet part): a membrane cannot, it wrinkles, and the tension-only
    /// model has no equilibrium. `tension` is the most compressive total
    /// principal tension (by gamma), at current radius `radius`, on the
    /// wet side or the dry one, in the hoop (phi) or the meridional (s)
    /// direction.
    Wrinkles {
        /// the most compressive total principal tension (by gamma)
        tension: f64,
        /// the current radius r where it is
        radius: f64,
        /// on the wet side (else the dry one)
        wet: bool,
        /// in the hoop direction (else the meridional one)
        hoop: bool,
    },
    /// gamma_sv - gamma_sl >= 1: the liquid spreads into a film.
    CompleteWetting {
        /// the membrane–air energy gamma_sv
        gamma_sv: f64,
        /// the membrane–liquid energy gamma_sl
        gamma_sl: f64,
    },
    /// The angle at a pinned line leaves what its pin allows: at a
    /// needle's rim Gibbs' criterion [theta_Y, theta_Y + 90 deg] of its
    /// sharp edge ([0, 270] deg for any wettability), on a rigid plane
    /// (0, 180) deg. Above: the line would climb the needle's outer wall
    /// (the liquid would overhang the plane); below: recede onto the tip.
    LeavesPin {
        /// the angle the pinned line would have (deg)
        angle_deg: f64,
        /// the least angle the pin allows (deg)
        min_deg: f64,
        /// the largest angle the pin allows (deg)
        max_deg: f64,
        /// the pin is a needle's rim (else a line on a rigid plane)
        needle: bool,
    },
    /// The drop's surface would pass through itself or through the needle
    /// it hangs from (a heavy drop under a wide tip sags around a raised
    /// centre).
    Touches {
        /// the needle (else the surface itself)
        needle: bool,
    },
}

impl NoEquilibrium {
    /// The variant's name, for comparing outcomes of two solvers.
    pub fn name(&self) -> &'static str {
        match self {
            NoEquilibrium::Fold { .. } => "fold",
            NoEquilibrium::ReachesClamp { .. } => "reaches_clamp",
            NoEquilibrium::NeumannOpen { .. } => "neumann_open",
            NoEquilibrium::Compression { .. } => "compression",
            NoEquilibrium::Wrinkles { .. } => "wrinkles",
            NoEquilibrium::CompleteWetting { .. } => "complete_wetting",
            NoEquilibrium::LeavesPin { .. } => "leaves_pin",
            NoEquilibrium::Touches { .. } => "touches",
        }
    }

    /// The mechanism of a fold, from the kind of drop and the state at the fold.
    pub fn fold_mechanism(kind: Kind, wrapped: bool) -> FoldMechanism {
        match (wrapped, kind) {
            (true, _) => FoldMechanism::Engulfs,
            (false, Kind::Pendent) => FoldMechanism::Detaches,
            (false, Kind::Sessile) => FoldMechanism::Sinks,
        }
    }
}

impl fmt::Display for NoEquilibrium {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            NoEquilibrium::Fold {
                parameter,
                limit,
                requested,
                mechanism,
                limit_error,
            } => {
                write_fold(f, parameter, limit, requested, limit_error)?;
                f.write_str(mechanism.past_it())
            }
            NoEquilibrium::ReachesClamp {
                parameter,
                reached,
                requested,
                contact_radius,
            } => write!(
                f,
                "the contact circle reaches the clamp (a = {} at {} = {}, {} requested): the \
                 liquid would spill over the clamped edge; use a smaller drop",
                Num(contact_radius),
                parameter.field(),
                Num(reached),
                Num(requested)
            ),
            NoEquilibrium::NeumannOpen { t_wm, t_dm } => write!(
                f,
                "the total tensions T_wm = {}, T_dm = {} and the liquid's 1 cannot close \
                 Neumann's triangle (2.27): the drop would engulf the membrane; raise \
                 membrane.pretension or the surface energies",
                Num(t_wm),
                Num(t_dm)
            ),
            NoEquilibrium::Compression {
                pretension,
                gamma_sv,
            } => write!(
                f,
                "the membrane is in compression (T0 = {} <= 2 gamma_sv = {}): it wrinkles; \
                 raise membrane.pretension",
                Num(pretension),
                Num(2.0 * gamma_sv)
            ),
            NoEquilibrium::Wrinkles {
                tension,
                radius,
                wet,
                hoop,
            } => write!(
                f,
                "the membrane's {} total tension would be compressive ({} = {} on the {} side \
                 at r = {}): a membrane carries no compression, it wrinkles, and this \
                 axisymmetric model has no equilibrium; lower the contrast \
                 membrane.wet_alpha0_ratio, or raise membrane.pretension",
                if hoop { "hoop" } else { "meridional" },
                if hoop { "T_phi" } else { "T_s" },
                Num(tension),
                if wet { "wet" } else { "dry" },
                Num(radius)
            ),
            NoEquilibrium::CompleteWetting { gamma_sv, gamma_sl } => write!(
                f,
                "complete wetting (gamma_sv - gamma_sl = {} >= 1): the liquid spreads into a \
                 film; lower gamma_sv or raise gamma_sl",
                Num(gamma_sv - gamma_sl)
            ),
            NoEquilibrium::LeavesPin {
                angle_deg,
                min_deg,
                max_deg,
                needle,
            } => {
                let (what, advice) = leaves_pin(needle, angle_deg > max_deg);
                write!(
                    f,
                    "the angle at the pinned line would be {} deg, outside [{}, {}] deg: {what}; \
                     {advice}",
                    Num(angle_deg),
                    Num(min_deg),
                    Num(max_deg)
                )
            }
            NoEquilibrium::Touches { needle } => write!(
                f,
                "the drop's surface would pass through {}: no such drop hangs there; use a \
                 narrower needle (a smaller gravity.omega2) or another volume",
                if needle { "the needle" } else { "itself" }
            ),
        }
    }
}

/// The first part of a fold's message: where the branch turns back, and on
/// which side of it the requested value lies.
fn write_fold(
    f: &mut fmt::Formatter<'_>,
    parameter: Parameter,
    limit: f64,
    requested: f64,
    limit_error: Option<f64>,
) -> fmt::Result {
    let pm = limit_error.map_or(String::new(), |e| format!(" +- {e:.1e}"));
    // the side of the fold the requested value lies on: a branch
    // followed down in a parameter (a pre-tension lowered) turns
    // back at a minimum, and the requested value lies below it
    let below = requested < limit;
    if parameter == Parameter::Volume {
        write!(
            f,
            "the branch of equilibria from small drops turns back at its {} \
             volume {} = {}{pm} (a fold), so the requested V = {} has no \
             equilibrium on it; ",
            if below { "minimum" } else { "maximum" },
            if below { "V_min" } else { "V_max" },
            Num(limit),
            Num(requested)
        )?;
    } else {
        write!(
            f,
            "the branch of equilibria turns back at a fold in {} (its {} {} = {}{pm}): \
             no equilibrium {} it ({} requested); ",
            parameter.field(),
            if below { "minimum" } else { "maximum" },
            parameter.symbol(),
            Num(limit),
            if below { "below" } else { "above" },
            Num(requested)
        )?;
    }
    Ok(())
}

/// What a line pinned at a needle's rim (`needle`) or on a plane would do
/// with its angle above (`above`) or below its range, and what to change.
fn leaves_pin(needle: bool, above: bool) -> (&'static str, &'static str) {
    match (needle, above) {
        (true, true) => (
            "the line would climb the needle's outer wall (Gibbs' criterion at its \
             sharp rim; not modelled)",
            "use a smaller drop or a more wettable needle",
        ),
        (true, false) => (
            "the line would recede from the rim onto the tip face (not modelled)",
            "use a larger drop or a more wettable needle",
        ),
        (false, true) => (
            "the liquid would overhang the pinned line and touch the plane outside it",
            "use a smaller volume or a larger contact radius",
        ),
        (false, false) => (
            "the drop would lie flat on the plane",
            "use a larger volume or a smaller contact radius",
        ),
    }
}

impl FoldMechanism {
    /// What happens past the fold, and what to change.
    pub fn past_it(self) -> &'static str {
        match self {
            FoldMechanism::Detaches => {
                "past it the pendent drop detaches (its weight exceeds what the contact \
                 line holds); use a smaller drop or weaker gravity (on a membrane, also a stiffer one)"
            }
            FoldMechanism::Sinks => {
                "past it the sessile drop sinks into a pouch that closes over it; use a \
                 smaller drop, a higher pre-tension or weaker gravity"
            }
            FoldMechanism::Engulfs => {
                "past it the membrane wraps the drop (Neumann's triangle at its closing \
                 edge); raise the pre-tension or use a smaller drop"
            }
        }
    }
}

/// Why an equilibrium of the discrete problem is not reported as converged:
/// the observed orders of convergence of some reported quantities over the
/// nested meshes are not the scheme's (docs/theory.md §8), so their error
/// estimates would be guesses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NotResolved {
    /// the element count of the state
    pub elements: usize,
    /// the quantities that are not resolved, with their observed orders
    /// (finest pair of levels first; `None` where a difference is at the
    /// algebraic floor)
    pub quantities: Vec<UnresolvedQuantity>,
    /// the band of observed orders that counts as resolved
    pub band: (f64, f64),
    /// how the element count was chosen
    pub cause: Unresolved,
    /// the element count to try next (`None`: none would help within the budget)
    pub suggested_elements: Option<usize>,
}

/// A quantity that is not resolved and its observed orders.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnresolvedQuantity {
    /// the quantity's name ([`crate::Quantity::name`])
    pub quantity: String,
    /// the convergence orders observed between successive meshes
    pub orders: Vec<Option<f64>>,
}

/// Why the state stayed unresolved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Unresolved {
    /// the element count was given (`--elements`, `[mesh] elements`, a
    /// sweep's one layout, a fit): nothing is refined behind the user's back
    GivenMesh,
    /// the solve refined by itself up to its budget of elements
    RefinementBudget,
    /// the mesh has too few elements for the four nested levels the test needs
    TooFewLevels,
}

impl fmt::Display for NotResolved {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let list: Vec<String> = self
            .quantities
            .iter()
            .map(|q| {
                let o: Vec<String> = q
                    .orders
                    .iter()
                    .map(|o| o.map_or("-".into(), |p| format!("{p:.2}")))
                    .collect();
                format!("{} ({})", q.quantity, o.join(", "))
            })
            .collect();
        write!(
            f,
            "the mesh does not resolve the state: at {} elements ",
            self.elements
        )?;
        if self.cause == Unresolved::TooFewLevels {
            f.write_str("there are too few nested levels to observe two orders of convergence")?;
        } else {
            write!(
                f,
                "the observed orders of convergence of {} are not the scheme's 2 (band {}-{}), so \
                 their error estimates cannot be trusted",
                list.join(", "),
                self.band.0,
                self.band.1
            )?;
        }
        match (self.cause, self.suggested_elements) {
            (Unresolved::RefinementBudget, _) => write!(
                f,
                "; the solve refined by itself up to {} elements, its budget, without resolving it \
                 (a fold, a contact line near the axis or the clamp, or a membrane near \
                 compression is a singular place): give more elements with --elements or \
                 [mesh] elements, or a larger [solver] time_limit_s",
                self.elements
            ),
            (_, Some(n)) => write!(
                f,
                "; use --elements {n} (or [mesh] elements = {n}), or leave the element count \
                 out so that `solve` refines by itself"
            ),
            (_, None) => f.write_str("; use more elements"),
        }
    }
}

/// An acceptance check of a stationary state, independent of the Newton
/// residual.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Check {
    /// every reported number is finite
    Finite,
    /// the liquid volume is the requested one
    Volume,
    /// the triple-point force balance (2.27) holds to discretization accuracy
    ForceBalance,
    /// the pre-tension relation (3.15) holds to discretization accuracy
    Pretension,
    /// the meridional equilibrium (2.3a) holds along the membrane to
    /// discretization accuracy (a law with T_s != T_phi)
    Meridional,
    /// the natural boundary condition (5.9) holds to discretization accuracy
    ContactCondition,
    /// the state lies inside the clamp, every element valid
    Geometry,
    /// the state is a minimum (KKT inertia), not a saddle
    Stability,
}

/// A failed acceptance check: the measured value and what was allowed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CheckFailure {
    /// the check that failed
    pub check: Check,
    /// the value measured
    pub value: f64,
    /// the largest value the check allows
    pub allowed: f64,
}

impl fmt::Display for CheckFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.check {
            Check::Finite => "non-finite values in the state",
            Check::Volume => "volume off the requested one (relative)",
            Check::ForceBalance => "triple-point force balance (2.27) residual",
            Check::Pretension => "pre-tension relation (3.15) residual (relative)",
            Check::Meridional => "meridional equilibrium (2.3a) residual (relative)",
            Check::ContactCondition => "natural boundary condition (5.9) residual (relative)",
            Check::Geometry => "state outside the clamp or with a collapsed element",
            Check::Stability => "negative eigenvalues of the KKT matrix beyond one (a saddle)",
        };
        write!(
            f,
            "{what}: {} > allowed {}",
            Num(self.value),
            Num(self.allowed)
        )
    }
}

/// A scene refused for a physical reason is a no-equilibrium outcome.
impl SceneError {
    /// The physical no-equilibrium reason behind a refused scene, when the
    /// refusal is physics (compression, complete wetting), not a typo.
    pub fn no_equilibrium(&self) -> Option<NoEquilibrium> {
        match *self {
            SceneError::Compression {
                pretension,
                gamma_sv,
            } => Some(NoEquilibrium::Compression {
                pretension,
                gamma_sv,
            }),
            SceneError::CompleteWetting { gamma_sv, gamma_sl } => {
                Some(NoEquilibrium::CompleteWetting { gamma_sv, gamma_sl })
            }
            SceneError::FromUnits { ref inner, .. } => inner.no_equilibrium(),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fold(parameter: Parameter, limit: f64, requested: f64) -> String {
        NoEquilibrium::Fold {
            parameter,
            limit,
            requested,
            mechanism: FoldMechanism::Sinks,
            limit_error: None,
        }
        .to_string()
    }

    #[test]
    fn a_fold_message_says_on_which_side_the_request_lies() {
        // a pre-tension lowered to 1.2 past the branch's minimum 1.2059
        let m = fold(Parameter::Pretension, 1.2059, 1.2);
        assert!(m.contains("minimum T0 = 1.2059"), "{m}");
        assert!(m.contains("no equilibrium below it (1.2 requested)"), "{m}");
        assert!(!m.contains("beyond") && !m.contains("above"), "{m}");
        let m = fold(Parameter::Omega2, 12.5, 20.0);
        assert!(m.contains("maximum omega^2 = 12.5"), "{m}");
        assert!(m.contains("no equilibrium above it (20 requested)"), "{m}");
        let m = fold(Parameter::Volume, 0.142, 0.15);
        assert!(m.contains("maximum volume V_max = 0.142"), "{m}");
        let m = fold(Parameter::Volume, 0.03, 0.01);
        assert!(m.contains("minimum volume V_min = 0.03"), "{m}");
    }
}
