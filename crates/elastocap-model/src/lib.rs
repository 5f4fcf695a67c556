//! elastocap-model: what a scene is and what a solution reports, shared by the
//! finite-element minimizer (`elastocap-fe`) and the shooting cross-check
//! (`elastocap-shoot`). No solver lives here.
//!
//! - [`scene`]: scene files and their validation into a [`Scene`];
//! - [`contact`], [`hysteresis`]: pinned contact lines, hysteresis angles,
//!   the line's state and the stick-slide rule of a path;
//! - [`material`]: the membrane laws W(lambda_s, lambda_phi) ([`MembraneLaw`]):
//!   I2, Mooney–Rivlin, neo-Hookean;
//! - [`outcome`]: how a solve ends ([`Status`], [`NoEquilibrium`]);
//! - [`report`]: the reported numbers ([`Report`]) and their error estimates;
//! - [`quantity`]: each reported quantity once ([`Quantity`]: name, symbol,
//!   unit, error estimate, how to read it from a report);
//! - [`units`]: SI-unit scenes (`[units]`); [`si_report`]: SI results;
//! - [`neumann`], [`zero_gravity`]: the triple-point balance and the closed form.

#![warn(missing_docs)]

mod angle;
pub mod contact;
pub mod error;
mod field;
pub mod hysteresis;
mod kind;
pub mod material;
pub mod neumann;
pub mod outcome;
mod parameter;
pub mod profile;
pub mod quantity;
pub mod report;
pub mod scene;
pub mod si_report;
pub mod units;
pub mod zero_gravity;

pub use contact::Contact;
pub use error::SceneError;
pub use hysteresis::{ContactState, Hysteresis, Pin, StickSlide};
pub use kind::Kind;
pub use material::{Law, Material, MembraneLaw};
pub use outcome::{
    Check, CheckFailure, FoldMechanism, NoEquilibrium, NotResolved, Status, Unresolved,
    UnresolvedQuantity,
};
pub use parameter::Parameter;
pub use profile::{Curve, Profile, ProfileRow};
pub use quantity::{Dimension, Quantity};
pub use report::{ContactLine, ContactReport, Errors, MembraneSide, Report};
pub use scene::{Budget, Membrane, MeshSpec, Scene, SceneFile, Support, Surface};
