//! elastocap-image: side-view photographs of drops, read and outlined for a
//! profile fit.
//!
//! A backlit drop is a dark silhouette on a bright background. This crate
//! reads the frame ([`read_frame`]: PNG, JPEG, TIFF, BMP, 8/16 bit, grey or
//! colour, under decoder limits), flattens its background, thresholds it
//! (Otsu), takes the silhouette's outer boundary (the bright spot inside a
//! lit drop is filled, never an edge) and refines every boundary crossing
//! to sub-pixel accuracy by fitting a blurred step along the edge normal.
//! It then finds what the frame shows ([`find_outline`]): a needle's two
//! walls (scale and tilt), the contact points where the drop leaves the
//! needle, a sessile drop's baseline (a substrate line or the mirror plane
//! of its reflection) or a membrane's silhouette, the axis and the apex.
//! The result, [`Outline`], holds the edge points by branch, ready for an
//! orthogonal-distance fit of a computed profile.
//!
//! - [`read`]: decoding and its typed refusals; [`frame`]: the grey frame; [`roi`];
//! - [`background`]: flattening and Otsu; [`silhouette`]; [`contour`]: pixel-level boundary;
//! - [`refine`]: the step-profile fit; [`edges`]: the refined chains; `corners`: kinks;
//! - [`detect`]: settings and the scene's parts; [`outline`]: the result types.
//!
//! docs/image.md describes the method and what a frame must show.

#![warn(missing_docs)]
// Dense loops index several arrays with one counter.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` on purpose: a NaN fails the check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod background;
pub mod contour;
pub(crate) mod corners;
pub mod detect;
pub mod edges;
pub mod error;
pub mod frame;
pub mod geometry;
pub mod outline;
pub mod read;
pub mod refine;
pub mod roi;
pub mod silhouette;

pub use detect::{find_outline, read_outline, Expect, OutlineSettings};
pub use error::ImageError;
pub use frame::Frame;
pub use geometry::{Line, Point};
pub use outline::{
    Axis, Baseline, Branch, DropKind, EdgePoint, EdgeStats, Needle, Outline, Scale, ScaleSource,
};
pub use read::{decode_frame, read_frame, ReadLimits};
pub use roi::Roi;
