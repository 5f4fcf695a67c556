//! elastocap-photo: drop shape analysis of side-view photographs.
//!
//! From an [`elastocap_image::Outline`] (sub-pixel edge points, needle,
//! baseline, scale), fit the axisymmetric Young–Laplace profile by
//! orthogonal distance (ADSA): a pendant drop from a needle gives the
//! surface tension, volume, area, Bond and Worthington numbers; a sessile
//! drop on a plane the apparent contact angle with the contact radius free,
//! the volume, and the surface tension where gravity shapes the drop.
//! Every estimate has a standard error from the Jacobian scaled by the
//! residual noise and inflated for the edge points' correlation.
//!
//! - [`profile`]: the dimensionless meridian and its beta-sensitivities;
//! - [`distance`]: the orthogonal distance of a point to it;
//! - [`residuals`]: the profile placed in the image, residuals and Jacobian;
//! - [`lm`]: bounded Gauss–Newton steps (clarabel QPs) and the polish;
//! - [`start`]: the cold start; [`shape_fit`]: outliers and covariance;
//! - [`pendant`], [`sessile`]: the two fits and their outputs;
//! - [`fold`]: the needle's largest stable volume;
//! - [`membrane`], [`membrane_view`]: a drop on a membrane, its scene's
//!   `[free]` parameters by the FE solver and the side view of its curves;
//! - [`batch`]: frames in order, warm starts, the fold in a growing series;
//! - [`figure`]: the per-frame figure (photograph, edges, fit, residuals).
//!
//! docs/photographs.md describes the method and its measured accuracy.

#![warn(missing_docs)]
// Dense loops index several arrays with one counter.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` on purpose: a NaN fails the check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod batch;
pub mod distance;
pub mod error;
pub mod figure;
pub mod fold;
pub mod lm;
pub mod membrane;
pub mod membrane_view;
pub mod pendant;
pub mod profile;
pub mod residuals;
pub mod result;
pub mod sessile;
pub mod settings;
pub mod shape_fit;
pub mod start;

use elastocap_image::{DropKind, Outline, Point};

pub use batch::{
    fit_frame, fit_frames_with, fit_paths, fit_paths_with, fit_sources_with, mark_fold,
    BatchSettings, FrameView,
};
pub use error::PhotoError;
pub use membrane::{fit_membrane, MembraneFit, MembraneSetup};
pub use result::{Estimate, FrameResult, FreeEstimate, SiEstimate};
pub use settings::PhotoSettings;
pub use shape_fit::ShapeFit;

/// A converged fit of one frame.
#[derive(Clone, Debug)]
pub struct DropFit {
    /// The reported result.
    pub result: FrameResult,
    /// The unknowns (apex x, y px, b0 px, beta, tilt rad): the next frame's start.
    pub x: Vec<f64>,
    /// The fit itself (profile, residuals, covariance).
    pub fit: ShapeFit,
}

impl DropFit {
    /// The fitted profile in frame px, from one contact (or the needle tip)
    /// over the apex to the other, every `step` px of arclength.
    pub fn outline_px(&self, step: f64) -> Vec<Point> {
        let x = &self.x;
        let (a, d, rt) = residuals::frame(x);
        let b0 = x[2];
        let model = &self.fit.model;
        let zeta = match model.side {
            profile::Side::Pendant => -1.0,
            profile::Side::Sessile => 1.0,
        };
        let p = &self.fit.eval.profile;
        let s_end = p
            .at_height(model.cut.height_px(x) / b0)
            .map_or(p.end().s, |n| n.s);
        let n = ((s_end * b0 / step.max(0.01)).ceil() as usize).max(2);
        let half: Vec<(f64, f64)> = (0..=n)
            .map(|k| {
                let nd = p.at_arclength(s_end * k as f64 / n as f64);
                (nd.x, nd.z)
            })
            .collect();
        let place = |u: f64, z: f64| a + rt.scale(u * b0) + d.scale(zeta * z * b0);
        let mut out: Vec<Point> = half.iter().rev().map(|&(u, z)| place(-u, z)).collect();
        out.extend(half.iter().skip(1).map(|&(u, z)| place(u, z)));
        out
    }
}

/// Fit one outline: a pendant or a sessile drop (a membrane frame needs
/// its scene: [`fit_membrane`]). `guess`: the unknowns of a previous frame; the result
/// does not depend on it (the polish, [`lm::polish`]).
pub fn fit_outline(
    outline: &Outline,
    settings: &PhotoSettings,
    guess: Option<&[f64]>,
) -> Result<DropFit, PhotoError> {
    settings.check()?;
    match outline.kind {
        DropKind::Pendant => pendant::fit_pendant(outline, settings, guess),
        DropKind::Sessile => sessile::fit_sessile(outline, settings, guess),
        DropKind::Membrane => Err(PhotoError::MembraneNotBuilt {
            image: outline.image.clone(),
        }),
    }
}
