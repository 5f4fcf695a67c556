//! Reading a photograph: PNG, JPEG, TIFF or BMP, 8 or 16 bit (float TIFF
//! too), grey or colour, through the `image` crate under decoder limits.
//! Colour is reduced to luma with the Rec. 709 weights on the stored
//! values (no gamma is undone: scientific cameras store linear values);
//! alpha is ignored.

use std::io::Cursor;
use std::path::Path;

use image::{DynamicImage, ImageReader};

use crate::error::ImageError;
use crate::frame::{Frame, MIN_SIDE};

/// Decoder limits: a header that declares more than this is refused
/// before any pixel buffer is allocated (a decompression bomb is a
/// [`ImageError::TooLarge`], not an out-of-memory abort).
#[derive(Clone, Debug, PartialEq)]
pub struct ReadLimits {
    /// Largest width in px. Default 16384.
    pub max_width: u32,
    /// Largest height in px. Default 16384.
    pub max_height: u32,
    /// Largest number of pixels. Default 64 Mpx.
    pub max_pixels: u64,
    /// Largest memory the decoder may allocate, in bytes. Default 1 GiB.
    pub max_alloc_bytes: u64,
    /// Largest file size, in bytes. Default 1 GiB.
    pub max_file_bytes: u64,
}

impl Default for ReadLimits {
    fn default() -> ReadLimits {
        ReadLimits {
            max_width: 16384,
            max_height: 16384,
            max_pixels: 64 << 20,
            max_alloc_bytes: 1 << 30,
            max_file_bytes: 1 << 30,
        }
    }
}

impl ReadLimits {
    fn describe(&self) -> String {
        format!(
            "at most {} x {} px, {} px, {} MiB decoded",
            self.max_width,
            self.max_height,
            self.max_pixels,
            self.max_alloc_bytes >> 20
        )
    }
    fn to_image(&self) -> image::Limits {
        let mut l = image::Limits::default();
        l.max_image_width = Some(self.max_width);
        l.max_image_height = Some(self.max_height);
        l.max_alloc = Some(self.max_alloc_bytes);
        l
    }
}

/// Read the frame at `path` as grey intensities in `[0, 1]`. Every failure
/// is one [`ImageError`] naming the file: missing, a directory, empty,
/// unknown format, truncated or corrupt, over the limits, too small.
pub fn read_frame(path: impl AsRef<Path>, limits: &ReadLimits) -> Result<Frame, ImageError> {
    let path = path.as_ref();
    let name = path.display().to_string();
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(ImageError::Missing { image: name })
        }
        Err(e) => {
            return Err(ImageError::Io {
                image: name,
                detail: e.to_string(),
            })
        }
    };
    if !meta.is_file() {
        return Err(ImageError::NotAFile { image: name });
    }
    if meta.len() > limits.max_file_bytes {
        return Err(ImageError::TooLarge {
            image: name,
            detail: format!("a file of {} bytes", meta.len()),
            limits: format!("files of at most {} bytes", limits.max_file_bytes),
        });
    }
    let bytes = std::fs::read(path).map_err(|e| ImageError::Io {
        image: name.clone(),
        detail: e.to_string(),
    })?;
    decode_frame(name, &bytes, limits)
}

/// Decode an image held in memory (`name` is used in messages). The same
/// checks as [`read_frame`] after the file is read; never panics.
pub fn decode_frame(
    name: impl Into<String>,
    bytes: &[u8],
    limits: &ReadLimits,
) -> Result<Frame, ImageError> {
    let name = name.into();
    if bytes.is_empty() {
        return Err(ImageError::EmptyFile { image: name });
    }
    let reader = |name: &str| -> Result<ImageReader<Cursor<&[u8]>>, ImageError> {
        let mut r = ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| ImageError::Io {
                image: name.to_string(),
                detail: e.to_string(),
            })?;
        if r.format().is_none() {
            return Err(ImageError::UnknownFormat {
                image: name.to_string(),
            });
        }
        r.limits(limits.to_image());
        Ok(r)
    };
    let probe = reader(&name)?;
    let format = format!("{:?}", probe.format().expect("checked above")).to_uppercase();
    let (w, h) = probe
        .into_dimensions()
        .map_err(|e| convert(e, &name, &format, limits))?;
    if w < MIN_SIDE || h < MIN_SIDE {
        return Err(ImageError::TooSmall {
            image: name,
            width: w,
            height: h,
            min: MIN_SIDE,
        });
    }
    if u64::from(w) * u64::from(h) > limits.max_pixels {
        return Err(ImageError::TooLarge {
            image: name,
            detail: format!("{w} x {h} px"),
            limits: limits.describe(),
        });
    }
    let img = reader(&name)?
        .decode()
        .map_err(|e| convert(e, &name, &format, limits))?;
    to_frame(name, img)
}

fn convert(e: image::ImageError, name: &str, format: &str, limits: &ReadLimits) -> ImageError {
    use image::ImageError as E;
    match e {
        E::Limits(_) => ImageError::TooLarge {
            image: name.to_string(),
            detail: "the declared image size".to_string(),
            limits: limits.describe(),
        },
        // decoders with a hard limit of their own (BMP: 65535 px a side)
        E::Decoding(d) if d.to_string().to_lowercase().contains("too large") => {
            ImageError::TooLarge {
                image: name.to_string(),
                detail: format!("the declared image size ({})", one_line(&d.to_string())),
                limits: limits.describe(),
            }
        }
        E::Unsupported(u) => ImageError::Corrupt {
            image: name.to_string(),
            format: format.to_string(),
            detail: format!("unsupported variant: {u}"),
        },
        E::IoError(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => ImageError::Corrupt {
            image: name.to_string(),
            format: format.to_string(),
            detail: "the data end early (truncated file)".to_string(),
        },
        other => ImageError::Corrupt {
            image: name.to_string(),
            format: format.to_string(),
            detail: one_line(&other.to_string()),
        },
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

const R: f32 = 0.2126;
const G: f32 = 0.7152;
const B: f32 = 0.0722;

fn to_frame(name: String, img: DynamicImage) -> Result<Frame, ImageError> {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let s8 = 1.0 / 255.0;
    let s16 = 1.0 / 65535.0;
    let (data, bits): (Vec<f32>, u8) = match img {
        DynamicImage::ImageLuma8(b) => {
            let lut: Vec<f32> = (0..256).map(|v| v as f32 * s8).collect();
            (
                b.into_raw().into_iter().map(|v| lut[v as usize]).collect(),
                8,
            )
        }
        DynamicImage::ImageLumaA8(b) => (
            b.into_raw()
                .chunks_exact(2)
                .map(|p| p[0] as f32 * s8)
                .collect(),
            8,
        ),
        DynamicImage::ImageRgb8(b) => (
            b.into_raw()
                .chunks_exact(3)
                .map(|p| rgb(p[0] as f32, p[1] as f32, p[2] as f32) * s8)
                .collect(),
            8,
        ),
        DynamicImage::ImageRgba8(b) => (
            b.into_raw()
                .chunks_exact(4)
                .map(|p| rgb(p[0] as f32, p[1] as f32, p[2] as f32) * s8)
                .collect(),
            8,
        ),
        DynamicImage::ImageLuma16(b) => (
            b.into_raw().into_iter().map(|v| v as f32 * s16).collect(),
            16,
        ),
        DynamicImage::ImageLumaA16(b) => (
            b.into_raw()
                .chunks_exact(2)
                .map(|p| p[0] as f32 * s16)
                .collect(),
            16,
        ),
        DynamicImage::ImageRgb16(b) => (
            b.into_raw()
                .chunks_exact(3)
                .map(|p| rgb(p[0] as f32, p[1] as f32, p[2] as f32) * s16)
                .collect(),
            16,
        ),
        DynamicImage::ImageRgba16(b) => (
            b.into_raw()
                .chunks_exact(4)
                .map(|p| rgb(p[0] as f32, p[1] as f32, p[2] as f32) * s16)
                .collect(),
            16,
        ),
        DynamicImage::ImageRgb32F(b) => (
            b.into_raw()
                .chunks_exact(3)
                .map(|p| rgb(p[0], p[1], p[2]))
                .collect(),
            32,
        ),
        DynamicImage::ImageRgba32F(b) => (
            b.into_raw()
                .chunks_exact(4)
                .map(|p| rgb(p[0], p[1], p[2]))
                .collect(),
            32,
        ),
        other => (other.to_luma32f().into_raw(), 32),
    };
    if let Some(k) = data.iter().position(|v| !v.is_finite()) {
        return Err(ImageError::NotFinite {
            image: name,
            x: k % w,
            y: k / w,
        });
    }
    Ok(Frame::from_parts(name, w, h, data, bits))
}

fn rgb(r: f32, g: f32, b: f32) -> f32 {
    R * r + G * g + B * b
}
