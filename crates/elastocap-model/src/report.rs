//! What a solution reports: the JSON fields of `elastocap solve --json`
//! (and `elastocap shoot --json`, which fills the same fields).
//!
//! A quantity that does not exist for the scene (the membrane's angles,
//! tensions and stretches on a rigid substrate, the I2-only checks of
//! another law) is NaN, written as JSON `null` (and read back as NaN).

use std::collections::BTreeMap;

use serde::{Deserialize, Deserializer, Serialize};

use crate::hysteresis::ContactState;
use crate::outcome::{CheckFailure, NoEquilibrium, NotResolved, Status};
use crate::quantity::Quantity;

/// An f64 field that may be NaN (written as `null` by serde_json): `null` reads as NaN.
fn nan_if_null<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// The membrane on one side of the triple point (the FE's stretches are
/// extrapolated from the element midpoints, the tensions from the law).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MembraneSide {
    /// meridional stretch lambda_s from the pre-stretched state
    pub stretch_s: f64,
    /// hoop stretch lambda_phi = a / A from the pre-stretched state
    pub stretch_phi: f64,
    /// the same from the unstretched state, lambda_0 lambda_s and
    /// lambda_0 lambda_phi (2.9) (`None` when lambda_0 is not known)
    pub stretch_s_total: Option<f64>,
    /// lambda_0 lambda_phi, from the unstretched state (2.9)
    pub stretch_phi_total: Option<f64>,
    /// mechanical tensions T_s^m, T_phi^m (2.6)
    pub t_s_m: f64,
    /// hoop mechanical tension T_phi^m (2.6)
    pub t_phi_m: f64,
    /// total tensions T_s, T_phi: mechanical plus the side's surface
    /// energies (gamma_sl + gamma_sv wet, 2 gamma_sv dry)
    pub t_s: f64,
    /// hoop total tension T_phi
    pub t_phi: f64,
}

/// Both sides of the triple point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactLine {
    /// the wet membrane's side (under the drop)
    pub wet: MembraneSide,
    /// the dry membrane's side (outside the drop)
    pub dry: MembraneSide,
}

/// The contact line of a pinned or needle scene (absent from a free
/// line's report: its state is free and its force 0). NaN (JSON `null`)
/// where a number does not apply.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactReport {
    /// free, pinned, receding or advancing
    pub contact_state: ContactState,
    /// the multiplier of the pin divided by 2 pi a, positive when the line
    /// would advance (docs/theory.md §12); on a plane cos theta_Y - cos
    /// theta_d; at a bound its value there; NaN at a needle's rim
    #[serde(deserialize_with = "nan_if_null")]
    pub pinning_force: f64,
    /// (lambda_s,wet - lambda_s,dry) / lambda_s,dry at the line (membranes)
    #[serde(deserialize_with = "nan_if_null")]
    pub stretch_jump_signed: f64,
    /// needle: Wo = delta_rho g V / (pi gamma D) = V omega2 / (2 pi)
    #[serde(deserialize_with = "nan_if_null")]
    pub worthington: f64,
    /// needle: the largest volume it holds (the fold of V along the
    /// branch from small drops; NaN without gravity: none)
    #[serde(deserialize_with = "nan_if_null")]
    pub max_volume: f64,
    /// the liquid-air area of the drop
    #[serde(deserialize_with = "nan_if_null")]
    pub drop_area: f64,
}

impl ContactReport {
    /// Every number NaN, in `state`.
    pub fn empty(state: ContactState) -> ContactReport {
        ContactReport {
            contact_state: state,
            pinning_force: f64::NAN,
            stretch_jump_signed: f64::NAN,
            worthington: f64::NAN,
            max_volume: f64::NAN,
            drop_area: f64::NAN,
        }
    }
}

/// One equilibrium. Angles in degrees as in the paper (Fig 2, signs of §6:
/// theta_wm < 0 is a bulge); tensions total (mechanical + surface) unless
/// named `t_m`; lengths by r0. Quantities that do not exist for the scene
/// are NaN (JSON `null`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// "fe" (finite-element minimizer) or "shooting" (Appendix C)
    pub method: String,
    /// "converged" or how the solve ended (the JSON `status` string)
    pub status: Status,
    /// when no equilibrium exists: the physical reason, typed
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<NoEquilibrium>,
    /// the acceptance checks the returned state failed (empty when converged)
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub checks_failed: Vec<CheckFailure>,
    /// when the status is `not resolved`: which quantities, their observed
    /// orders and what to change
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub not_resolved: Option<NotResolved>,
    /// `sessile` or `pendent`
    pub kind: String,
    /// the drop volume V / r0^3
    #[serde(deserialize_with = "nan_if_null")]
    pub volume: f64,
    /// the pre-tension T0 / gamma (NaN on a rigid substrate or a needle)
    #[serde(deserialize_with = "nan_if_null")]
    pub pretension: f64,
    /// drop angle with the horizontal at the triple point
    #[serde(deserialize_with = "nan_if_null")]
    pub theta_d_deg: f64,
    /// wet-membrane angle at the triple point
    #[serde(deserialize_with = "nan_if_null")]
    pub theta_wm_deg: f64,
    /// dry-membrane angle at the triple point
    #[serde(deserialize_with = "nan_if_null")]
    pub theta_dm_deg: f64,
    /// total wet-membrane tension T_wm = T^m + gamma_sl + gamma_sv
    #[serde(deserialize_with = "nan_if_null")]
    pub t_wm: f64,
    /// total dry-membrane tension T_dm = T^m + 2 gamma_sv
    #[serde(deserialize_with = "nan_if_null")]
    pub t_dm: f64,
    /// mechanical tension T^m at the triple point
    #[serde(deserialize_with = "nan_if_null")]
    pub t_m: f64,
    /// a: current radius of the contact circle
    #[serde(deserialize_with = "nan_if_null")]
    pub contact_radius: f64,
    /// A: reference (pre-stretched) radius of the contact circle
    #[serde(deserialize_with = "nan_if_null")]
    pub contact_reference: f64,
    /// signed height z of the drop's apex above the clamp plane (z up)
    #[serde(default, deserialize_with = "nan_if_null")]
    pub apex_height: f64,
    /// beta = 1/b, curvature at the drop's apex
    #[serde(deserialize_with = "nan_if_null")]
    pub apex_curvature: f64,
    /// the volume multiplier p (pressure at the clamp level z = 0)
    #[serde(deserialize_with = "nan_if_null")]
    pub pressure: f64,
    /// H_T at the solution (strain energy relative to the pre-stretched state)
    #[serde(deserialize_with = "nan_if_null")]
    pub energy: f64,
    /// meridional stretch lambda_s (relative to the pre-stretched state), wet side of the triple point
    #[serde(deserialize_with = "nan_if_null")]
    pub stretch_s_wet: f64,
    /// meridional stretch, dry side of the triple point
    #[serde(deserialize_with = "nan_if_null")]
    pub stretch_s_dry: f64,
    /// |wet - dry| / dry; (5.12) says 0
    #[serde(deserialize_with = "nan_if_null")]
    pub stretch_jump: f64,
    /// residual of the force balance (2.27) with the reported angles and tensions
    #[serde(deserialize_with = "nan_if_null")]
    pub force_balance_residual: f64,
    /// max minus min of the element-wise mechanical tension over the membrane, divided by t_m
    #[serde(deserialize_with = "nan_if_null")]
    pub tm_variation: f64,
    /// residual of the pre-tension relation (3.15), relative to T0
    #[serde(deserialize_with = "nan_if_null")]
    pub pretension_residual: f64,
    /// the pre-stretch lambda_0 from the unstretched state ((3.14) for I2,
    /// the exact equibiaxial relation otherwise), when alpha0 is known
    #[serde(default)]
    pub lambda0: Option<f64>,
    /// the membrane at the triple point, side by side (`None` when the
    /// solver does not resolve it, and on a rigid substrate)
    #[serde(default)]
    pub contact_line: Option<ContactLine>,
    /// |(W/lambda_phi - T_s^m lambda_s)_wet - (...)_dry| / (T_s^m lambda_s)_dry:
    /// the residual of the natural boundary condition (5.9)
    #[serde(default = "nan", deserialize_with = "nan_if_null")]
    pub contact_residual: f64,
    /// the largest residual of the meridional equilibrium (2.3a),
    /// d(r T_s)/dR = T_phi dr/dR, between neighbouring membrane elements,
    /// relative to T_s
    #[serde(default = "nan", deserialize_with = "nan_if_null")]
    pub meridional_residual: f64,
    /// Newton iterations of the whole solve (every mesh level and step)
    pub newton_iterations: usize,
    /// scaled KKT residual at the returned state
    #[serde(deserialize_with = "nan_if_null")]
    pub kkt_residual: f64,
    /// true when the state is a minimum of H_T at fixed volume: for the FE
    /// the KKT matrix has exactly one negative eigenvalue; for shooting, the
    /// branch followed from small drops has passed no fold in volume
    pub stable: bool,
    /// negative eigenvalues of the KKT matrix at the solution (1 at a
    /// minimum); FE only (`None` for shooting)
    pub kkt_negative_eigenvalues: Option<usize>,
    /// element count (FE only)
    pub elements: Option<usize>,
    /// the energy terms that were assembled
    pub effects: Vec<String>,
    /// a-posteriori estimates of the discretization error of each quantity
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub errors: Option<Errors>,
    /// wall time of the solve itself in milliseconds (not process start-up)
    #[serde(default)]
    pub solve_ms: f64,
    /// the quantities are the Richardson-extrapolated values (a solve to a
    /// tolerance that extrapolation met), their `errors` those of the
    /// extrapolated values; false: the discrete solution's own values
    #[serde(default)]
    pub extrapolated: bool,
    /// the contact line of a pinned or needle scene (`None`, and no JSON
    /// fields, for a free line)
    #[serde(flatten, default, skip_serializing_if = "Option::is_none")]
    pub contact: Option<ContactReport>,
}

/// Error estimates of a report's quantities: `estimates[q]` is the
/// estimated |value - exact| of quantity q, in q's unit (degrees for angles).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Errors {
    /// how the estimate was made, e.g. "richardson 400/200 elements"
    pub method: String,
    /// the estimated |value - exact| of each quantity, by its name
    #[serde(flatten)]
    pub estimates: BTreeMap<String, f64>,
    /// convergence order observed from three meshes (None with two)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub observed_order: Option<f64>,
    /// the state is resolved: every quantity but the pointwise secondary
    /// ones (stretches and T^m at the contact line, the apex curvature) has
    /// two consecutive observed orders in the band around the scheme's
    /// order 2, or its differences at the algebraic floor (docs/theory.md
    /// §8), so the estimates can be trusted; false: the meshes are too
    /// coarse. `unresolved` lists every quantity that is not resolved.
    pub asymptotic: bool,
    /// the observed orders of each quantity, from the finest pair of
    /// differences on (`None` where the differences are at the floor)
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub orders: BTreeMap<String, Vec<Option<f64>>>,
    /// the algebraic part of each estimate: how far one more Newton
    /// correction moves the quantity (plus its rounding)
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub algebraic: BTreeMap<String, f64>,
    /// the quantities that are not resolved
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub unresolved: Vec<String>,
    /// the Richardson-extrapolated values (one order higher), when made
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extrapolated: Option<BTreeMap<String, f64>>,
    /// the estimated errors of the extrapolated values: |ext_h - ext_2h| / 7
    /// (exact for a remainder of order 3, a factor ~2 high for order 4)
    /// where the quantity converges at order 2, else the raw estimate plus
    /// the size of the extrapolation
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extrapolated_errors: Option<BTreeMap<String, f64>>,
}

impl Errors {
    /// The estimate for quantity `q` by its name (NaN when none).
    pub fn of(&self, q: &str) -> f64 {
        self.estimates.get(q).copied().unwrap_or(f64::NAN)
    }
    /// The estimate for quantity `q` (NaN when none).
    pub fn get(&self, q: Quantity) -> f64 {
        self.of(q.name())
    }
    /// Sets the estimate for quantity `q`.
    pub fn set(&mut self, q: Quantity, estimate: f64) {
        self.estimates.insert(q.name().into(), estimate);
    }
    /// Removes quantity `q` from every map and list (a quantity the scene
    /// does not have).
    pub fn remove(&mut self, q: Quantity) {
        let n = q.name();
        self.estimates.remove(n);
        self.algebraic.remove(n);
        self.orders.remove(n);
        self.unresolved.retain(|u| u != n);
        for m in [&mut self.extrapolated, &mut self.extrapolated_errors]
            .into_iter()
            .flatten()
        {
            m.remove(n);
        }
    }
    /// The largest error estimate of the extrapolated angles, in radians
    /// (infinite when there are none).
    /// (Angles that do not exist for the scene, those of the membrane on a
    /// rigid substrate, have no estimate and are left out.)
    pub fn extrapolated_angle_error_rad(&self) -> f64 {
        let Some(e) = &self.extrapolated_errors else {
            return f64::INFINITY;
        };
        let present: Vec<f64> = Quantity::ANGLES
            .iter()
            .filter(|q| self.estimates.contains_key(q.name()))
            .map(|q| {
                e.get(q.name())
                    .copied()
                    .unwrap_or(f64::INFINITY)
                    .to_radians()
            })
            .collect();
        if present.is_empty() {
            return f64::INFINITY;
        }
        present.into_iter().fold(0.0, f64::max)
    }

    /// The largest angle error estimate, in radians.
    pub fn angle_error_rad(&self) -> f64 {
        Quantity::ANGLES
            .iter()
            .map(|q| self.of(q.name()).to_radians())
            .fold(0.0, f64::max)
    }
}

fn nan() -> f64 {
    f64::NAN
}

/// Reading a quantity from a report (beside the report, so that the
/// quantities know no report).
impl Quantity {
    /// Its value in `rep` (NaN where it does not exist: a membrane
    /// quantity on a rigid plane, a contact quantity of a free line).
    pub fn of(self, rep: &Report) -> f64 {
        use Quantity::*;
        let contact = |f: fn(&ContactReport) -> f64| rep.contact.as_ref().map_or(f64::NAN, f);
        match self {
            Volume => rep.volume,
            Pretension => rep.pretension,
            ThetaD => rep.theta_d_deg,
            ThetaWm => rep.theta_wm_deg,
            ThetaDm => rep.theta_dm_deg,
            TWm => rep.t_wm,
            TDm => rep.t_dm,
            TM => rep.t_m,
            ContactRadius => rep.contact_radius,
            ContactReference => rep.contact_reference,
            ApexHeight => rep.apex_height,
            ApexCurvature => rep.apex_curvature,
            Pressure => rep.pressure,
            Energy => rep.energy,
            StretchSWet => rep.stretch_s_wet,
            StretchSDry => rep.stretch_s_dry,
            StretchJump => rep.stretch_jump,
            ForceBalanceResidual => rep.force_balance_residual,
            TmVariation => rep.tm_variation,
            PretensionResidual => rep.pretension_residual,
            ContactResidual => rep.contact_residual,
            MeridionalResidual => rep.meridional_residual,
            KktResidual => rep.kkt_residual,
            PinningForce => contact(|c| c.pinning_force),
            StretchJumpSigned => contact(|c| c.stretch_jump_signed),
            Worthington => contact(|c| c.worthington),
            MaxVolume => contact(|c| c.max_volume),
            DropArea => contact(|c| c.drop_area),
        }
    }

    /// Its error estimate in `rep`, in its unit (NaN when there is none).
    pub fn error_in(self, rep: &Report) -> f64 {
        rep.errors.as_ref().map_or(f64::NAN, |e| e.get(self))
    }
}

impl Report {
    /// The value of a quantity by its name ([`Quantity::name`]), `None`
    /// if no quantity has that name (the edges: files, JSON, Python).
    pub fn quantity(&self, name: &str) -> Option<f64> {
        Quantity::from_name(name).map(|q| q.of(self))
    }

    /// The value of quantity `q` (NaN where it does not exist).
    pub fn value(&self, q: Quantity) -> f64 {
        q.of(self)
    }

    /// Sets quantity `q` to `v`; a contact quantity only where the report
    /// has a [`ContactReport`] (else nothing changes).
    pub fn set(&mut self, q: Quantity, v: f64) {
        if let Some(slot) = self.slot(q) {
            *slot = v;
        }
    }

    /// Where quantity `q` is stored (`None`: a contact quantity of a
    /// report without a [`ContactReport`]).
    fn slot(&mut self, q: Quantity) -> Option<&mut f64> {
        use Quantity::*;
        let contact = self.contact.as_mut();
        Some(match q {
            Volume => &mut self.volume,
            Pretension => &mut self.pretension,
            ThetaD => &mut self.theta_d_deg,
            ThetaWm => &mut self.theta_wm_deg,
            ThetaDm => &mut self.theta_dm_deg,
            TWm => &mut self.t_wm,
            TDm => &mut self.t_dm,
            TM => &mut self.t_m,
            ContactRadius => &mut self.contact_radius,
            ContactReference => &mut self.contact_reference,
            ApexHeight => &mut self.apex_height,
            ApexCurvature => &mut self.apex_curvature,
            Pressure => &mut self.pressure,
            Energy => &mut self.energy,
            StretchSWet => &mut self.stretch_s_wet,
            StretchSDry => &mut self.stretch_s_dry,
            StretchJump => &mut self.stretch_jump,
            ForceBalanceResidual => &mut self.force_balance_residual,
            TmVariation => &mut self.tm_variation,
            PretensionResidual => &mut self.pretension_residual,
            ContactResidual => &mut self.contact_residual,
            MeridionalResidual => &mut self.meridional_residual,
            KktResidual => &mut self.kkt_residual,
            PinningForce => &mut contact?.pinning_force,
            StretchJumpSigned => &mut contact?.stretch_jump_signed,
            Worthington => &mut contact?.worthington,
            MaxVolume => &mut contact?.max_volume,
            DropArea => &mut contact?.drop_area,
        })
    }

    /// The contact line's state (free without a [`ContactReport`]).
    pub fn contact_state(&self) -> ContactState {
        self.contact.map_or(ContactState::Free, |c| c.contact_state)
    }

    /// A needle scene's report (its rim pin and Worthington number).
    pub fn is_needle(&self) -> bool {
        self.contact.is_some_and(|c| !c.worthington.is_nan())
    }

    /// The error estimate of quantity `q` (NaN when there is none).
    pub fn error_of(&self, q: Quantity) -> f64 {
        q.error_in(self)
    }
}

impl Report {
    /// A readable table.
    pub fn to_table(&self) -> String {
        let mut t = Rows(String::new());
        self.outcome_rows(&mut t);
        self.quantity_rows(&mut t);
        self.line_rows(&mut t);
        self.check_rows(&mut t);
        t.0
    }

    /// How the solve ended, and the scene's kind, volume and support.
    fn outcome_rows(&self, t: &mut Rows) {
        t.row("method", self.method.clone());
        t.row("status", self.status.as_str().to_string());
        if let Some(r) = &self.reason {
            t.row("reason", r.to_string());
        }
        for c in &self.checks_failed {
            t.row("failed check", c.to_string());
        }
        if let Some(n) = &self.not_resolved {
            t.row("not resolved", n.to_string());
        }
        t.row("kind", self.kind.clone());
        t.row("volume V", format!("{}", self.volume));
        if self.is_needle() {
            t.row(
                "support",
                "needle (lengths by its outer radius)".to_string(),
            );
        } else if self.pretension.is_nan() {
            t.row("support", "rigid plane (no membrane)".to_string());
        } else {
            t.row("pretension T0", format!("{}", self.pretension));
        }
    }

    /// One quantity's row: its value and error estimate (none for a
    /// membrane quantity on a rigid substrate).
    fn quantity_row(&self, t: &mut Rows, label: &str, q: Quantity, digits: usize) {
        if self.pretension.is_nan() && q.membrane_only() {
            return;
        }
        let v = q.of(self);
        let e = self
            .errors
            .as_ref()
            .map_or(String::new(), |e| format!("  +- {:.1e}", e.of(q.name())));
        t.row(label, format!("{v:<20.digits$}{e}"));
    }

    /// The reported quantities, with their error estimates.
    fn quantity_rows(&self, t: &mut Rows) {
        let mut q =
            |label: &str, q: Quantity, digits: usize| self.quantity_row(t, label, q, digits);
        if self.is_needle() {
            q("angle at the rim [deg]", Quantity::ThetaD, 8);
        } else {
            q("theta_d [deg]", Quantity::ThetaD, 8);
        }
        q("theta_wm [deg]", Quantity::ThetaWm, 8);
        q("theta_dm [deg]", Quantity::ThetaDm, 8);
        q("T_wm", Quantity::TWm, 10);
        q("T_dm", Quantity::TDm, 10);
        q("T^m", Quantity::TM, 10);
        q("contact radius a", Quantity::ContactRadius, 10);
        q("contact reference A", Quantity::ContactReference, 10);
        q("apex height z_apex", Quantity::ApexHeight, 10);
        q("apex curvature beta", Quantity::ApexCurvature, 10);
        q("pressure p", Quantity::Pressure, 10);
        q("energy H_T", Quantity::Energy, 12);
        q("stretch_s wet", Quantity::StretchSWet, 10);
        q("stretch_s dry", Quantity::StretchSDry, 10);
        if self.contact.is_some() {
            // the numbers that apply
            for (label, quantity, digits) in [
                ("pinning force f", Quantity::PinningForce, 10),
                ("stretch jump (signed)", Quantity::StretchJumpSigned, 10),
                ("Worthington number Wo", Quantity::Worthington, 10),
                ("max volume V_max", Quantity::MaxVolume, 10),
                ("drop area", Quantity::DropArea, 10),
            ] {
                if !quantity.of(self).is_nan() {
                    q(label, quantity, digits);
                }
            }
        }
    }

    /// The contact line's state, the error estimate's method, the
    /// pre-stretch and the stretches and tensions at the triple point.
    fn line_rows(&self, t: &mut Rows) {
        if let Some(c) = self.contact {
            t.row("contact state", c.contact_state.to_string());
        }
        if let Some(e) = &self.errors {
            t.row(
                "error estimate",
                format!(
                    "{} (observed order {}, {})",
                    e.method,
                    e.observed_order
                        .map_or("-".to_string(), |p| format!("{p:.2}")),
                    if e.asymptotic {
                        "asymptotic"
                    } else {
                        "NOT asymptotic: refine"
                    }
                ),
            );
        }
        if let Some(l0) = self.lambda0 {
            t.row("pre-stretch lambda0", format!("{l0:.10}"));
        }
        if let Some(c) = &self.contact_line {
            for (side, m) in [("wet", &c.wet), ("dry", &c.dry)] {
                let total = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.10}"));
                t.row(
                    &format!("{side}: lambda_s, lambda_phi"),
                    format!("{:.10}  {:.10}", m.stretch_s, m.stretch_phi),
                );
                t.row(
                    &format!("{side}: hat lambda_s, _phi"),
                    format!(
                        "{}  {}",
                        total(m.stretch_s_total),
                        total(m.stretch_phi_total)
                    ),
                );
                t.row(
                    &format!("{side}: T_s^m, T_phi^m"),
                    format!("{:.10}  {:.10}", m.t_s_m, m.t_phi_m),
                );
                t.row(
                    &format!("{side}: T_s, T_phi"),
                    format!("{:.10}  {:.10}", m.t_s, m.t_phi),
                );
            }
        }
    }

    /// The equilibrium's own checks (residuals, stability) and the work.
    fn check_rows(&self, t: &mut Rows) {
        let small = |x: f64| {
            if x.is_nan() {
                "n/a".to_string()
            } else {
                format!("{x:.3e}")
            }
        };
        t.row("stretch jump", small(self.stretch_jump));
        let pinned_on_a_plane = self.pretension.is_nan()
            && self
                .contact
                .is_some_and(|c| c.contact_state == ContactState::Pinned);
        if pinned_on_a_plane {
            t.row(
                "pin residual |a - a_pin|",
                small(self.force_balance_residual),
            );
        } else {
            t.row("(2.27) residual", small(self.force_balance_residual));
        }
        t.row("T^m variation", small(self.tm_variation));
        t.row("(3.15) residual", small(self.pretension_residual));
        if !self.contact_residual.is_nan() {
            t.row("(5.9) residual", small(self.contact_residual));
        }
        if !self.meridional_residual.is_nan() {
            t.row("(2.3a) residual", small(self.meridional_residual));
        }
        t.row("newton iterations", format!("{}", self.newton_iterations));
        t.row("KKT residual", format!("{:.3e}", self.kkt_residual));
        match self.kkt_negative_eigenvalues {
            Some(n) => t.row(
                "stable",
                format!("{} (KKT negative eigenvalues: {n})", self.stable),
            ),
            None => t.row(
                "stable",
                format!(
                    "{} (the branch from small drops passed no fold)",
                    self.stable
                ),
            ),
        }
        if let Some(n) = self.elements {
            t.row("elements", format!("{n}"));
        }
        t.row("effects", self.effects.join(", "));
        t.row("solve time [ms]", format!("{:.3}", self.solve_ms));
    }
}

/// A text table of `label value` rows.
struct Rows(String);

impl Rows {
    fn row(&mut self, k: &str, v: String) {
        self.0.push_str(&format!("{k:<26} {v}\n"));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(contact: Option<ContactReport>) -> Report {
        let text = r#"{"method":"shooting","status":"converged","kind":"pendent","volume":1.0,
            "pretension":null,"theta_d_deg":30.0,"theta_wm_deg":null,"theta_dm_deg":null,
            "t_wm":null,"t_dm":null,"t_m":null,"contact_radius":1.0,"contact_reference":null,
            "apex_height":-0.5,"apex_curvature":0.5,"pressure":1.0,"energy":3.0,
            "stretch_s_wet":null,"stretch_s_dry":null,"stretch_jump":null,
            "force_balance_residual":0.0,"tm_variation":null,"pretension_residual":null,
            "newton_iterations":3,"kkt_residual":1e-13,"stable":true,
            "kkt_negative_eigenvalues":null,"elements":null,"effects":[]}"#;
        let mut r: Report = serde_json::from_str(text).unwrap();
        r.contact = contact;
        r
    }

    /// A free line's report has no contact fields (its JSON is as before
    /// the pinned scenes); a pinned one has them, flat, and reads back.
    #[test]
    fn contact_fields_are_flat_and_only_where_they_apply() {
        let free = report(None);
        assert_eq!(free.contact_state(), ContactState::Free);
        let v = serde_json::to_value(&free).unwrap();
        assert!(v.get("contact_state").is_none() && v.get("pinning_force").is_none());
        let back: Report = serde_json::from_value(v).unwrap();
        assert!(back.contact.is_none());
        let c = ContactReport {
            pinning_force: -0.125,
            worthington: 0.5,
            ..ContactReport::empty(ContactState::Receding)
        };
        let r = report(Some(c));
        let v = serde_json::to_value(&r).unwrap();
        assert_eq!(v["contact_state"], "receding");
        assert_eq!(v["pinning_force"], -0.125);
        assert!(v["max_volume"].is_null());
        let back: Report = serde_json::from_value(v).unwrap();
        let bc = back.contact.unwrap();
        assert_eq!(bc.contact_state, ContactState::Receding);
        assert_eq!(bc.pinning_force, -0.125);
        assert!(bc.max_volume.is_nan());
        assert_eq!(back.quantity("worthington"), Some(0.5));
        assert!(back.is_needle());
        let table = r.to_table();
        assert!(
            table.contains("contact state              receding"),
            "{table}"
        );
        assert!(table.contains("angle at the rim [deg]"), "{table}");
        assert!(!table.contains("max volume"), "{table}");
    }

    /// `set` writes where `value` reads, for every quantity; a contact
    /// quantity of a free line stays absent.
    #[test]
    fn set_and_value_agree_for_every_quantity() {
        let mut r = report(Some(ContactReport::empty(ContactState::Receding)));
        let mut free = report(None);
        for (k, q) in Quantity::ALL.into_iter().enumerate() {
            let v = 0.25 + k as f64;
            r.set(q, v);
            assert_eq!(r.value(q), v, "{q}");
            free.set(q, v);
            if Quantity::CONTACT.contains(&q) {
                assert!(free.value(q).is_nan() && free.contact.is_none(), "{q}");
            } else {
                assert_eq!(free.value(q), v, "{q}");
            }
        }
    }
}
