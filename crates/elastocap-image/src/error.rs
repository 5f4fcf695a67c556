//! One typed error for reading a photograph and finding its outline: every
//! variant names the image and says what to change.

use thiserror::Error;

/// Why a photograph gave no outline. `image` is the file (or the name given
/// to an in-memory frame); the message is one line.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum ImageError {
    /// The path does not exist.
    #[error("{image}: no such file")]
    Missing {
        /// The file.
        image: String,
    },
    /// The path is a directory (or another non-file).
    #[error("{image}: is a directory, not an image file (give the frames inside it)")]
    NotAFile {
        /// The path.
        image: String,
    },
    /// The file could not be read.
    #[error("{image}: cannot read the file: {detail}")]
    Io {
        /// The file.
        image: String,
        /// The operating system's reason.
        detail: String,
    },
    /// The file holds no bytes.
    #[error("{image}: empty file (0 bytes)")]
    EmptyFile {
        /// The file.
        image: String,
    },
    /// Not a PNG, JPEG, TIFF or BMP file.
    #[error(
        "{image}: not a PNG, JPEG, TIFF or BMP image (format not recognised from its first bytes)"
    )]
    UnknownFormat {
        /// The file.
        image: String,
    },
    /// The decoder found the data truncated or inconsistent.
    #[error("{image}: truncated or corrupt {format} data: {detail}")]
    Corrupt {
        /// The file.
        image: String,
        /// The format the header announced.
        format: String,
        /// The decoder's reason.
        detail: String,
    },
    /// The header declares more pixels or memory than the limits allow (a
    /// decompression bomb is refused before anything is allocated).
    #[error("{image}: {detail} exceeds the decoder limits ({limits}); raise ReadLimits if the frame is genuine")]
    TooLarge {
        /// The file.
        image: String,
        /// What was too large.
        detail: String,
        /// The limits in force.
        limits: String,
    },
    /// Too few pixels to hold a drop.
    #[error(
        "{image}: {width} x {height} px is too small to hold a drop (at least {min} x {min} px)"
    )]
    TooSmall {
        /// The file.
        image: String,
        /// Its width in px.
        width: u32,
        /// Its height in px.
        height: u32,
        /// The smallest accepted side.
        min: u32,
    },
    /// The decoded values are not finite (a float TIFF with NaN or infinity).
    #[error("{image}: pixel ({x}, {y}) is not a finite number")]
    NotFinite {
        /// The image.
        image: String,
        /// Column.
        x: usize,
        /// Row.
        y: usize,
    },
    /// A setting is out of its range.
    #[error("{image}: {field} = {value} is out of range: {allowed}")]
    Setting {
        /// The image.
        image: String,
        /// The setting's name.
        field: &'static str,
        /// The value given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// The region of interest does not lie inside the frame.
    #[error("{image}: roi {roi} does not fit inside the {width} x {height} px frame")]
    RoiOutside {
        /// The image.
        image: String,
        /// The region as given (x,y,w,h).
        roi: String,
        /// Frame width.
        width: usize,
        /// Frame height.
        height: usize,
    },
    /// The frame is (nearly) uniform: no dark drop against a bright background.
    #[error("{image}: no contrast (dark-to-bright range {contrast:.3} of the background level, need >= {min}): no drop in the frame, or a blank or saturated frame")]
    NoContrast {
        /// The image.
        image: String,
        /// The measured relative contrast.
        contrast: f64,
        /// The least accepted.
        min: f64,
    },
    /// No dark object big enough to be a drop.
    #[error("{image}: no drop found: {detail}")]
    NoDrop {
        /// The image.
        image: String,
        /// What was seen instead.
        detail: String,
    },
    /// A pendant drop's needle was not found.
    #[error("{image}: no needle found: {detail}")]
    NoNeedle {
        /// The image.
        image: String,
        /// What was seen instead.
        detail: String,
    },
    /// A sessile drop's baseline (substrate line or mirror plane) was not found.
    #[error("{image}: no baseline found: {detail}")]
    NoBaseline {
        /// The image.
        image: String,
        /// What was seen instead.
        detail: String,
    },
    /// The drop is cut by the frame (or the ROI) where its outline is needed.
    #[error("{image}: the drop touches the {side} edge of the frame or roi: widen the roi or re-frame the camera")]
    DropCut {
        /// The image.
        image: String,
        /// Which side of the frame.
        side: &'static str,
    },
    /// Too few sub-pixel edge points passed the step-profile fit.
    #[error("{image}: only {found} edge points passed the step-profile fit (need {min}): the edge is too blurred, too noisy or too small")]
    TooFewEdgePoints {
        /// The image.
        image: String,
        /// Points found.
        found: usize,
        /// Points needed.
        min: usize,
    },
}

impl ImageError {
    /// The image (file or frame name) the error is about.
    pub fn image(&self) -> &str {
        match self {
            ImageError::Missing { image }
            | ImageError::NotAFile { image }
            | ImageError::Io { image, .. }
            | ImageError::EmptyFile { image }
            | ImageError::UnknownFormat { image }
            | ImageError::Corrupt { image, .. }
            | ImageError::TooLarge { image, .. }
            | ImageError::TooSmall { image, .. }
            | ImageError::NotFinite { image, .. }
            | ImageError::Setting { image, .. }
            | ImageError::RoiOutside { image, .. }
            | ImageError::NoContrast { image, .. }
            | ImageError::NoDrop { image, .. }
            | ImageError::NoNeedle { image, .. }
            | ImageError::NoBaseline { image, .. }
            | ImageError::DropCut { image, .. }
            | ImageError::TooFewEdgePoints { image, .. } => image,
        }
    }
}
