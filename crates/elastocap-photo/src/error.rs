//! Why a frame gives no estimate: one line naming the image, the problem
//! and what to change.

use elastocap_image::ImageError;

/// A refusal or failure of one frame.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PhotoError {
    /// Reading the frame or finding its outline failed.
    #[error(transparent)]
    Image(#[from] ImageError),
    /// A setting out of range.
    #[error("{field} = {value} is not valid; allowed: {allowed}")]
    Setting {
        /// The setting.
        field: &'static str,
        /// Its value.
        value: String,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The drop is too small in the frame for its shape to be measured.
    #[error(
        "{image}: the drop spans {size_px:.0} px; the profile fit needs at least {min_px:.0} px \
         (>= 300 px for surface tensions to 0.1%): magnify it or move the camera closer"
    )]
    TooSmall {
        /// The image.
        image: String,
        /// The drop's larger extent, px.
        size_px: f64,
        /// The least extent.
        min_px: f64,
    },
    /// A pendant drop too round for its shape to determine the surface tension.
    #[error(
        "{image}: Worthington number {worthington:.3} < {min}: the drop is too small or round \
         for gravity to shape it measurably, so its shape cannot determine the surface tension; \
         grow it toward detachment (Wo 0.3-1 gives ~0.1%) or use a wider needle"
    )]
    TooRound {
        /// The image.
        image: String,
        /// The fitted Worthington number.
        worthington: f64,
        /// The least accepted.
        min: f64,
    },
    /// A quantity needs the image scale.
    #[error(
        "{image}: {what} needs the image scale: give --needle-diameter-mm (with the needle in \
         the frame) or --px-per-mm"
    )]
    NoScale {
        /// The image.
        image: String,
        /// The quantity.
        what: &'static str,
    },
    /// The profile fit did not converge or its result fails its checks.
    #[error("{image}: the profile fit failed: {reason}")]
    FitFailed {
        /// The image.
        image: String,
        /// Why.
        reason: String,
    },
    /// A membrane frame without its scene.
    #[error(
        "{image}: the frame shows a drop on a membrane; fitting it needs the membrane scene and \
         its unknowns: give --scene SCENE.toml --measured FREE.toml --px-per-mm S (or crop the \
         drop with --roi and fit it as a sessile drop)"
    )]
    MembraneNotBuilt {
        /// The image.
        image: String,
    },
    /// A file the membrane form reads (its scene, its measured file) cannot
    /// be read or parsed.
    #[error("{flag} {path}: {message}")]
    Input {
        /// The option naming the file (`--scene`, `--measured`).
        flag: &'static str,
        /// The file.
        path: String,
        /// What is wrong and what to change.
        message: String,
    },
    /// The photograph cannot determine the membrane scene's free parameters.
    #[error("{image}: {message}")]
    Unidentifiable {
        /// The image.
        image: String,
        /// infer's diagnosis and what to change.
        message: String,
    },
}

impl PhotoError {
    /// Whether the frame was refused (the image cannot determine the
    /// unknowns) rather than failed.
    pub fn is_refusal(&self) -> bool {
        matches!(
            self,
            PhotoError::TooSmall { .. }
                | PhotoError::TooRound { .. }
                | PhotoError::NoScale { .. }
                | PhotoError::Unidentifiable { .. }
        )
    }
}
