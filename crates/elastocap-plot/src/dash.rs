//! Dash patterns, laid out along a polyline in screen space.
//!
//! plotters has no dash-dot and its dashed series dash each data segment on
//! its own, so dense curves come out solid. Here a pattern runs continuously
//! along the whole screen-space polyline: a curve of 200 points sampled
//! every 2 pixels still shows clean 8-pixel dashes, and a pattern looks the
//! same at any zoom of the data.

use crate::model::Dash;

/// The on/off lengths (pixels, starting with "on") of `dash` for a line of
/// `width` pixels; empty for a solid line.
///
/// Lengths grow with the line width (thin lines get a tighter pattern), with a
/// floor so hairlines still show their pattern clearly.
pub fn pattern(dash: Dash, width: f64) -> Vec<f64> {
    let u = if width.is_finite() {
        width.max(1.1)
    } else {
        1.1
    };
    match dash {
        Dash::Solid => Vec::new(),
        Dash::Dashed => vec![4.5 * u, 2.8 * u],
        Dash::DashDot => vec![5.5 * u, 2.2 * u, 1.1 * u, 2.2 * u],
        Dash::Dotted => vec![1.1 * u, 1.9 * u],
    }
}

/// Splits a polyline into the "on" pieces of a dash pattern.
///
/// `pattern` alternates on and off lengths (pixels), starting with on;
/// `phase` is how far into the pattern the polyline starts (e.g. the arc
/// length already travelled, for a curve split into several pieces). Each
/// returned piece follows the polyline through its corners. An empty,
/// non-positive or non-finite pattern means solid: the whole line comes back
/// as one piece. Non-finite points end the current piece (a gap).
pub fn split_dashes(line: &[[f64; 2]], pattern: &[f64], phase: f64) -> Vec<Vec<[f64; 2]>> {
    let finite = |p: &[f64; 2]| p[0].is_finite() && p[1].is_finite();
    let period: f64 = pattern.iter().sum();
    let valid = !pattern.is_empty()
        && pattern.iter().all(|l| l.is_finite() && *l >= 0.0)
        && period.is_finite()
        && period > 0.0;
    if !valid {
        // Solid: just drop non-finite points, splitting there.
        return line
            .split(|p| !finite(p))
            .filter(|run| run.len() >= 2)
            .map(<[[f64; 2]]>::to_vec)
            .collect();
    }

    // Where in the pattern the line starts.
    let mut idx = 0;
    let mut remaining = pattern[0];
    let mut skip = if phase.is_finite() {
        phase.rem_euclid(period)
    } else {
        0.0
    };
    while skip > 0.0 {
        if skip < remaining {
            remaining -= skip;
            skip = 0.0;
        } else {
            skip -= remaining;
            idx = (idx + 1) % pattern.len();
            remaining = pattern[idx];
        }
    }

    let mut out = Vec::new();
    let mut piece: Vec<[f64; 2]> = Vec::new();
    let mut prev: Option<[f64; 2]> = None;
    for &b in line {
        if !finite(&b) {
            flush(&mut out, &mut piece);
            prev = None;
            continue;
        }
        let Some(a) = prev else {
            if idx % 2 == 0 {
                piece.push(b);
            }
            prev = Some(b);
            continue;
        };
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = dx.hypot(dy);
        let mut t = 0.0;
        // Pattern boundaries that fall inside this segment.
        while len - t > remaining {
            t += remaining;
            let p = [a[0] + dx * t / len, a[1] + dy * t / len];
            piece.push(p);
            if idx % 2 == 0 {
                // An "on" stretch ends here; an "off" one ends by starting a piece.
                flush(&mut out, &mut piece);
            }
            idx = (idx + 1) % pattern.len();
            remaining = pattern[idx];
        }
        remaining -= len - t;
        if idx % 2 == 0 && len > 0.0 {
            piece.push(b);
        }
        prev = Some(b);
    }
    flush(&mut out, &mut piece);
    out
}

/// Moves a finished piece to `out` if it has a visible length.
fn flush(out: &mut Vec<Vec<[f64; 2]>>, piece: &mut Vec<[f64; 2]>) {
    let p = std::mem::take(piece);
    if p.len() >= 2 && polyline_length(&p) > 0.0 {
        out.push(p);
    }
}

/// Total length of a polyline (non-finite points contribute nothing).
pub fn polyline_length(line: &[[f64; 2]]) -> f64 {
    line.windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .filter(|l| l.is_finite())
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f64 = 1e-9;

    fn lengths(pieces: &[Vec<[f64; 2]>]) -> Vec<f64> {
        pieces.iter().map(|p| polyline_length(p)).collect()
    }

    /// Gaps between consecutive pieces along a straight horizontal line.
    fn gaps(pieces: &[Vec<[f64; 2]>]) -> Vec<f64> {
        pieces
            .windows(2)
            .map(|w| w[1][0][0] - w[0].last().unwrap()[0])
            .collect()
    }

    fn assert_all(values: &[f64], expected: f64) {
        for v in values {
            assert!((v - expected).abs() < EPS, "{values:?} != {expected}");
        }
    }

    #[test]
    fn dashed_straight_line_on_and_off_lengths() {
        let line = [[0.0, 0.0], [100.0, 0.0]];
        let pieces = split_dashes(&line, &[10.0, 5.0], 0.0);
        // 0-10, 15-25, ..., 90-100.
        assert_eq!(pieces.len(), 7);
        assert_all(&lengths(&pieces), 10.0);
        assert_all(&gaps(&pieces), 5.0);
        assert!((pieces[0][0][0]).abs() < EPS);
        assert!((pieces[6][1][0] - 100.0).abs() < EPS);
    }

    #[test]
    fn dense_polyline_gives_the_same_dashes_as_one_segment() {
        // 201 points 0.5 px apart: the pattern must run across the points.
        let line: Vec<[f64; 2]> = (0..=200).map(|i| [i as f64 * 0.5, 0.0]).collect();
        let pieces = split_dashes(&line, &[10.0, 5.0], 0.0);
        assert_eq!(pieces.len(), 7);
        assert_all(&lengths(&pieces), 10.0);
        assert_all(&gaps(&pieces), 5.0);
    }

    #[test]
    fn dash_dot_alternates_long_and_short_pieces() {
        let line = [[0.0, 0.0], [33.0, 0.0]];
        let pieces = split_dashes(&line, &[6.0, 2.0, 1.0, 2.0], 0.0);
        let l = lengths(&pieces);
        assert_eq!(l.len(), 6);
        for (i, v) in l.iter().enumerate() {
            let want = if i % 2 == 0 { 6.0 } else { 1.0 };
            assert!((v - want).abs() < EPS, "{l:?}");
        }
        assert_all(&gaps(&pieces), 2.0);
    }

    #[test]
    fn built_in_patterns_have_the_documented_shape() {
        assert!(pattern(Dash::Solid, 1.5).is_empty());
        for dash in [Dash::Dashed, Dash::DashDot, Dash::Dotted] {
            let p = pattern(dash, 1.5);
            assert!(p.len().is_multiple_of(2) && p.iter().all(|l| *l > 0.0));
        }
        let dd = pattern(Dash::DashDot, 2.0);
        assert!(dd[0] > 3.0 * dd[2], "dash much longer than dot: {dd:?}");
        // Thicker lines get a proportionally longer pattern.
        let thin = pattern(Dash::Dashed, 1.5);
        let thick = pattern(Dash::Dashed, 3.0);
        assert!((thick[0] / thin[0] - 2.0).abs() < EPS);

        // A dotted line 100 px long really is dotted: many short pieces.
        let line = [[0.0, 0.0], [100.0, 0.0]];
        let p = pattern(Dash::Dotted, 1.5);
        let pieces = split_dashes(&line, &p, 0.0);
        assert!(pieces.len() > 20);
        assert_all(&lengths(&pieces[..pieces.len() - 1]), p[0]);
    }

    #[test]
    fn a_dash_follows_the_polyline_round_a_corner() {
        let line = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]];
        let pieces = split_dashes(&line, &[15.0, 100.0], 0.0);
        assert_eq!(pieces.len(), 1);
        assert_eq!(pieces[0].len(), 3);
        assert!((polyline_length(&pieces[0]) - 15.0).abs() < EPS);
        let end = pieces[0][2];
        assert!((end[0] - 10.0).abs() < EPS && (end[1] - 5.0).abs() < EPS);
    }

    #[test]
    fn phase_shifts_the_pattern() {
        let line = [[0.0, 0.0], [40.0, 0.0]];
        // Phase 12 of [10, 5]: 3 px of "off" left, then on at 3.
        let pieces = split_dashes(&line, &[10.0, 5.0], 12.0);
        assert!((pieces[0][0][0] - 3.0).abs() < EPS);
        assert!((polyline_length(&pieces[0]) - 10.0).abs() < EPS);
        // Phase inside "on": the first piece is shortened.
        let pieces = split_dashes(&line, &[10.0, 5.0], 4.0);
        assert!((polyline_length(&pieces[0]) - 6.0).abs() < EPS);
        // Whole periods do not matter.
        assert_eq!(
            split_dashes(&line, &[10.0, 5.0], 30.0 + 4.0),
            split_dashes(&line, &[10.0, 5.0], 4.0)
        );
    }

    #[test]
    fn solid_or_degenerate_patterns_return_the_line() {
        let line = [[0.0, 0.0], [3.0, 4.0], [6.0, 0.0]];
        assert_eq!(split_dashes(&line, &[], 0.0), vec![line.to_vec()]);
        assert_eq!(split_dashes(&line, &[0.0, 0.0], 0.0), vec![line.to_vec()]);
        assert_eq!(
            split_dashes(&line, &[f64::NAN, 1.0], 0.0),
            vec![line.to_vec()]
        );
        assert_eq!(split_dashes(&line, &[-1.0, 2.0], 0.0), vec![line.to_vec()]);
    }

    #[test]
    fn zero_length_off_is_solid_and_zero_length_segments_are_harmless() {
        let line = [[0.0, 0.0], [5.0, 0.0], [5.0, 0.0], [10.0, 0.0]];
        let pieces = split_dashes(&line, &[2.0, 0.0], 0.0);
        let total: f64 = lengths(&pieces).iter().sum();
        assert!((total - 10.0).abs() < EPS);
    }

    #[test]
    fn non_finite_points_make_gaps_and_never_panic() {
        let line = [
            [0.0, 0.0],
            [10.0, 0.0],
            [f64::NAN, 0.0],
            [20.0, 0.0],
            [30.0, 0.0],
            [f64::INFINITY, 1.0],
        ];
        let solid = split_dashes(&line, &[], 0.0);
        assert_eq!(solid.len(), 2);
        let dashed = split_dashes(&line, &[4.0, 1.0], 0.0);
        for piece in &dashed {
            assert!(piece.iter().all(|p| p[0].is_finite()));
        }
        let total: f64 = lengths(&dashed).iter().sum();
        assert!(total > 10.0 && total < 20.0, "{total}");
        assert!(split_dashes(&[], &[1.0, 1.0], 0.0).is_empty());
        assert!(split_dashes(&[[1.0, 1.0]], &[1.0, 1.0], 0.0).is_empty());
    }
}
