//! elastocap-model: what a scene is and what a solution reports, shared by the
//! finite-element minimizer (`elastocap-fe`) and the shooting cross-check
//! (`elastocap-shoot`). No solver lives here.

pub mod error;
pub mod neumann;
pub mod report;
pub mod scene;
pub mod zero_gravity;

pub use error::SceneError;
pub use report::Report;
pub use scene::{Kind, Material, Scene, Surface};
