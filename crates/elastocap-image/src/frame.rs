//! A grey frame: one `f32` intensity per pixel, 0 (black) to 1 (the
//! format's full scale), row-major. Pixel `(i, j)` is column `i`, row `j`;
//! its centre has the coordinates `(i, j)` and it covers `[i-1/2, i+1/2] x
//! [j-1/2, j+1/2]` (x to the right, y down, in px).

use crate::error::ImageError;

/// The smallest frame side accepted: a drop needs room for an outline.
pub const MIN_SIDE: u32 = 8;

/// A decoded grey frame (see the module docs for the pixel convention).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    name: String,
    width: usize,
    height: usize,
    data: Vec<f32>,
    bits: u8,
}

impl Frame {
    /// A frame from intensities in `[0, 1]` (row-major, `width * height`
    /// values), e.g. a numpy array. `name` is used in error messages. NaN or
    /// infinity, a wrong length or a side under [`MIN_SIDE`] is an error.
    pub fn from_luma(
        name: impl Into<String>,
        width: usize,
        height: usize,
        data: Vec<f32>,
    ) -> Result<Frame, ImageError> {
        let name = name.into();
        if width < MIN_SIDE as usize || height < MIN_SIDE as usize {
            return Err(ImageError::TooSmall {
                image: name,
                width: width.min(u32::MAX as usize) as u32,
                height: height.min(u32::MAX as usize) as u32,
                min: MIN_SIDE,
            });
        }
        if data.len() != width * height {
            return Err(ImageError::Setting {
                image: name,
                field: "data",
                value: format!("{} values", data.len()),
                allowed: format!("width * height = {} values", width * height),
            });
        }
        if let Some(k) = data.iter().position(|v| !v.is_finite()) {
            return Err(ImageError::NotFinite {
                image: name,
                x: k % width,
                y: k / width,
            });
        }
        Ok(Frame {
            name,
            width,
            height,
            data,
            bits: 32,
        })
    }

    pub(crate) fn from_parts(
        name: String,
        width: usize,
        height: usize,
        data: Vec<f32>,
        bits: u8,
    ) -> Frame {
        Frame {
            name,
            width,
            height,
            data,
            bits,
        }
    }

    /// The name used in messages (the file path for a read frame).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Width in px.
    pub fn width(&self) -> usize {
        self.width
    }
    /// Height in px.
    pub fn height(&self) -> usize {
        self.height
    }
    /// Bits per sample of the source (8, 16 or 32 for float / in-memory data).
    pub fn bits(&self) -> u8 {
        self.bits
    }
    /// The intensities, row-major.
    pub fn data(&self) -> &[f32] {
        &self.data
    }
    /// The intensity of pixel `(i, j)`.
    pub fn at(&self, i: usize, j: usize) -> f32 {
        self.data[j * self.width + i]
    }
}
