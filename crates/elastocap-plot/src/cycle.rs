//! The automatic style cycle, designed for grey-scale print.
//!
//! Curves are told apart by dash pattern first (the paper's own convention:
//! solid, dashed, dash-dot, dotted), then by marker shape and grey level, never
//! by colour alone. Twelve curves get twelve different (dash, marker, grey)
//! combinations; after that the cycle repeats.

use crate::model::{Color, Dash, Marker, MarkerShape, Style};

const DASHES: [Dash; 4] = [Dash::Solid, Dash::Dashed, Dash::DashDot, Dash::Dotted];
/// Number of distinct automatic styles.
pub const CYCLE_LEN: usize = 12;

/// The `index`-th automatic style (wraps after [`CYCLE_LEN`]).
///
/// 0–3: black solid, dashed, dash-dot, dotted (no markers);
/// 4–7: the same patterns in dark grey with open circle, square, triangle, diamond;
/// 8–11: the same patterns in black with filled circle, square, triangle, diamond.
pub fn auto_style(index: usize) -> Style {
    let i = index % CYCLE_LEN;
    let dash = DASHES[i % 4];
    let shape = [
        MarkerShape::Circle,
        MarkerShape::Square,
        MarkerShape::TriangleUp,
        MarkerShape::Diamond,
    ][i % 4];
    match i / 4 {
        0 => Style {
            dash,
            color: Color::Grey(0.0),
            width: 1.0,
            marker: None,
        },
        1 => Style {
            dash,
            color: Color::Grey(0.42),
            width: 1.0,
            marker: Some(Marker::new(shape, false)),
        },
        _ => Style {
            dash,
            color: Color::Grey(0.0),
            width: 0.9,
            marker: Some(Marker {
                size: 3.2,
                ..Marker::new(shape, true)
            }),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twelve_styles_are_distinct_without_colour() {
        let key = |s: &Style| {
            let m = s.marker.map(|m| (m.shape as u8, m.filled));
            let grey = s.color.rgb(false)[0];
            (s.dash, m, grey)
        };
        let keys: Vec<_> = (0..CYCLE_LEN).map(|i| key(&auto_style(i))).collect();
        for i in 0..keys.len() {
            for j in 0..i {
                assert_ne!(keys[i], keys[j], "styles {i} and {j} look the same");
            }
        }
        // Every style is grey (R = G = B), so the cycle survives grey print.
        for i in 0..CYCLE_LEN {
            let c = auto_style(i).color.rgb(false);
            assert!(c[0] == c[1] && c[1] == c[2]);
        }
        assert_eq!(auto_style(CYCLE_LEN), auto_style(0));
    }
}
