//! The optional region of interest `x,y,w,h` (px, from the top-left corner)
//! and a frame cropped to it.

use std::fmt;
use std::str::FromStr;

use crate::error::ImageError;
use crate::frame::{Frame, MIN_SIDE};

/// A rectangle of whole pixels: columns `x..x+w`, rows `y..y+h`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Roi {
    /// First column.
    pub x: usize,
    /// First row.
    pub y: usize,
    /// Width in px.
    pub w: usize,
    /// Height in px.
    pub h: usize,
}

impl fmt::Display for Roi {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{},{},{},{}", self.x, self.y, self.w, self.h)
    }
}

/// Why a `--roi` string is not `x,y,w,h`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("roi {given:?}: expected x,y,w,h as four whole numbers of px with w, h >= {min}")]
pub struct RoiParseError {
    /// The text given.
    pub given: String,
    /// The least width and height.
    pub min: u32,
}

impl FromStr for Roi {
    type Err = RoiParseError;
    fn from_str(s: &str) -> Result<Roi, RoiParseError> {
        let err = || RoiParseError {
            given: s.to_string(),
            min: MIN_SIDE,
        };
        let v: Vec<usize> = s
            .split(',')
            .map(|p| p.trim().parse::<usize>())
            .collect::<Result<_, _>>()
            .map_err(|_| err())?;
        match v[..] {
            [x, y, w, h] if w >= MIN_SIDE as usize && h >= MIN_SIDE as usize => {
                Ok(Roi { x, y, w, h })
            }
            _ => Err(err()),
        }
    }
}

impl Roi {
    /// Check that the region lies inside `frame` and is large enough.
    pub fn check(&self, frame: &Frame) -> Result<(), ImageError> {
        let fits = self.w >= MIN_SIDE as usize
            && self.h >= MIN_SIDE as usize
            && self
                .x
                .checked_add(self.w)
                .is_some_and(|e| e <= frame.width())
            && self
                .y
                .checked_add(self.h)
                .is_some_and(|e| e <= frame.height());
        if fits {
            Ok(())
        } else {
            Err(ImageError::RoiOutside {
                image: frame.name().to_string(),
                roi: self.to_string(),
                width: frame.width(),
                height: frame.height(),
            })
        }
    }
}

impl Frame {
    /// The region `roi` as a frame of its own (coordinates then relative to
    /// the region's corner), or an error if it does not fit.
    pub fn crop(&self, roi: &Roi) -> Result<Frame, ImageError> {
        roi.check(self)?;
        let mut data = Vec::with_capacity(roi.w * roi.h);
        for j in roi.y..roi.y + roi.h {
            let row = j * self.width();
            data.extend_from_slice(&self.data()[row + roi.x..row + roi.x + roi.w]);
        }
        Ok(Frame::from_parts(
            self.name().to_string(),
            roi.w,
            roi.h,
            data,
            self.bits(),
        ))
    }
}
