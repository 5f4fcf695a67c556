//! Annotations: a marker on a point and its text, either at the caller's
//! offset or (with `auto_place`) on the side where it covers the least.

use plotters::prelude::DrawingBackend;

use crate::canvas::Canvas;
use crate::clip::inside;
use crate::legend::coverage;
use crate::marker;
use crate::model::Annotation;
use crate::text::{HAlign, Layout, VAlign};
use crate::PlotError;

/// Anchor of a text put on the side `d` (screen direction, y up) of a point.
fn anchor_for(d: [f64; 2]) -> (HAlign, VAlign) {
    let h = if d[0] > 1e-9 {
        HAlign::Left
    } else if d[0] < -1e-9 {
        HAlign::Right
    } else {
        HAlign::Center
    };
    let v = if d[1] >= -1e-9 {
        VAlign::Bottom
    } else {
        VAlign::Top
    };
    (h, v)
}

/// Whether two boxes overlap.
fn overlaps(a: [f64; 4], b: [f64; 4]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// Draws the annotations (`at` already mapped to the screen; NaN = not
/// shown) inside the plot box `frame`. Returns the text boxes, for the legend
/// to avoid.
pub(crate) fn draw<DB: DrawingBackend>(
    cv: &Canvas<DB>,
    frame: [f64; 4],
    notes: &[(&Annotation, [f64; 2])],
    em: f64,
    curves: &[Vec<[f64; 2]>],
) -> Result<Vec<[f64; 4]>, PlotError> {
    let mut boxes: Vec<[f64; 4]> = Vec::new();
    for &(a, at) in notes {
        if !inside(at, frame) {
            continue;
        }
        let color = a.color.rgb();
        if let Some(m) = &a.marker {
            marker::draw(cv, m, at, color)?;
        }
        let text = Layout::new(&a.text, em);
        if text.is_empty() {
            continue;
        }
        let [dx, dy] = a.offset_px.map(|v| if v.is_finite() { v } else { 0.0 });
        let mut choice = ([dx, dy], anchor_for([dx, dy]));
        if a.auto_place {
            let dist = dx.hypot(dy).max(4.0);
            let given = dy.atan2(dx);
            let mut best: Option<(f64, [f64; 2], (HAlign, VAlign))> = None;
            for k in 0..8 {
                // The given direction first, then alternating around it.
                let step = [0, 1, -1, 2, -2, 3, -3, 4][k] as f64;
                let ang = given + step * std::f64::consts::FRAC_PI_4;
                let d = [ang.cos(), ang.sin()];
                let off = [d[0] * dist, d[1] * dist];
                let anchor = anchor_for(d);
                let r = text.bbox([at[0] + off[0], at[1] - off[1]], anchor.0, anchor.1);
                let mut score = coverage(r, curves) as f64 + 0.1 * k as f64;
                if !(inside([r[0], r[1]], frame) && inside([r[2], r[3]], frame)) {
                    score += 1e4;
                }
                if boxes.iter().any(|b| overlaps(*b, r)) {
                    score += 1e3;
                }
                if best.as_ref().is_none_or(|b| score < b.0) {
                    best = Some((score, off, anchor));
                }
            }
            if let Some((_, off, anchor)) = best {
                choice = (off, anchor);
            }
        }
        let ([ox, oy], (h, v)) = choice;
        let p = [at[0] + ox, at[1] - oy];
        boxes.push(text.bbox(p, h, v));
        cv.text(&text, p, h, v, false, color)?;
    }
    Ok(boxes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn anchors_face_away_from_the_point() {
        assert_eq!(anchor_for([1.0, 1.0]), (HAlign::Left, VAlign::Bottom));
        assert_eq!(anchor_for([-1.0, -1.0]), (HAlign::Right, VAlign::Top));
        assert_eq!(anchor_for([0.0, 1.0]), (HAlign::Center, VAlign::Bottom));
        assert!(overlaps([0.0, 0.0, 2.0, 2.0], [1.0, 1.0, 3.0, 3.0]));
        assert!(!overlaps([0.0, 0.0, 1.0, 1.0], [2.0, 2.0, 3.0, 3.0]));
    }
}
