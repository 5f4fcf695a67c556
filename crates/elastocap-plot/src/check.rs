//! Helpers for testing rendered figures: decode a PNG, measure how much is
//! drawn on it.

use std::path::Path;

use crate::PlotError;

/// A decoded 8-bit RGB image.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RgbImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major RGB bytes.
    pub data: Vec<u8>,
}

impl RgbImage {
    /// The RGB value at `(x, y)`.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = (y as usize * self.width as usize + x as usize) * 3;
        [self.data[i], self.data[i + 1], self.data[i + 2]]
    }

    /// Variance of the pixels' grey level (0..255 scale): 0 for a blank image.
    pub fn variance(&self) -> f64 {
        let n = (self.width as usize * self.height as usize).max(1) as f64;
        let grey = |c: &[u8]| (f64::from(c[0]) + f64::from(c[1]) + f64::from(c[2])) / 3.0;
        let mean = self.data.chunks_exact(3).map(grey).sum::<f64>() / n;
        self.data
            .chunks_exact(3)
            .map(|c| (grey(c) - mean).powi(2))
            .sum::<f64>()
            / n
    }

    /// Fraction of pixels darker than `threshold` (0..255).
    pub fn dark_fraction(&self, threshold: u8) -> f64 {
        let n = (self.width as usize * self.height as usize).max(1) as f64;
        let dark = self
            .data
            .chunks_exact(3)
            .filter(|c| c.iter().all(|v| *v < threshold))
            .count();
        dark as f64 / n
    }
}

/// Decodes PNG bytes (any bit depth and colour type) into 8-bit RGB.
pub fn decode_png(bytes: &[u8]) -> Result<RgbImage, PlotError> {
    let err = |e: png::DecodingError| PlotError::Png(e.to_string());
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().map_err(err)?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| PlotError::Png("image too large to decode".into()))?;
    let mut buf = vec![0; size];
    let info = reader.next_frame(&mut buf).map_err(err)?;
    buf.truncate(info.buffer_size());
    let (w, h) = (info.width, info.height);
    let data = match info.color_type {
        png::ColorType::Rgb => buf,
        png::ColorType::Rgba => buf
            .chunks_exact(4)
            .flat_map(|c| [c[0], c[1], c[2]])
            .collect(),
        png::ColorType::Grayscale => buf.iter().flat_map(|&g| [g, g, g]).collect(),
        png::ColorType::GrayscaleAlpha => buf
            .chunks_exact(2)
            .flat_map(|c| [c[0], c[0], c[0]])
            .collect(),
        png::ColorType::Indexed => {
            return Err(PlotError::Png("palette PNG after expansion".into()));
        }
    };
    Ok(RgbImage {
        width: w,
        height: h,
        data,
    })
}

/// Reads and decodes a PNG file.
pub fn read_png(path: &Path) -> Result<RgbImage, PlotError> {
    let bytes = std::fs::read(path).map_err(|e| PlotError::io(path, e))?;
    decode_png(&bytes)
}

/// Variance of the grey level of a PNG file's pixels: 0 for a blank image,
/// a few hundred or more for a figure with text and curves.
pub fn png_pixel_variance(path: &Path) -> Result<f64, PlotError> {
    Ok(read_png(path)?.variance())
}
