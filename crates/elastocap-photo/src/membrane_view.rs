//! The side view of a drop on a clamped membrane: what a camera looking
//! along the clamp plane sees of the FE solution's curves, placed in the
//! frame, and the orthogonal distance of an edge point to it.
//!
//! A surface of revolution seen from the side covers, at lateral distance
//! |u| from the axis, the heights its points at radius r >= |u| take. The
//! drop's body so shows its meridian; the membrane (a thin film) a band
//! between its envelopes
//!
//!   top(a) = max_{r >= a} z(r) + h,   bottom(a) = min_{r >= a} z(r) - h,
//!
//! (z up from the clamp plane, h the film's apparent half-thickness, a
//! vertical offset): where z(r) is the running extreme the envelope is the
//! membrane itself (under a sessile drop the bottom edge shows the wet
//! membrane's sag), elsewhere a plateau at the height of a ridge further
//! out (the ridge circle seen edge-on). The drop hides the band's top
//! behind a sessile drop, the bottom behind a pendent one: edge points of
//! the drop are matched to its meridian, those of the membrane to the
//! top or the bottom envelope by their outward normal (up or down).
//!
//! The frame: scene lengths by r0 become px by `s = px_per_mm * r0_mm`;
//! the axis point on the clamp plane sits at `origin`, gravity points
//! along `down = (sin t, cos t)` (t the tilt, positive toward +x), so the
//! scene point (u, z) is at `origin + s (u right - z down)` with
//! `right = (cos t, -sin t)`.

use elastocap_image::Point;
use elastocap_infer::profile_fit::segment_distance;

/// The image's own unknowns, after the scene's in the fit's vector.
pub const IMAGE_UNKNOWNS: usize = 4;
/// Their names (the fit's JSON keys).
pub const IMAGE_NAMES: [&str; IMAGE_UNKNOWNS] = [
    "axis_x_px",
    "clamp_y_px",
    "tilt_deg",
    "film_half_thickness_px",
];

/// Where the scene sits in the frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// px per scene length unit (r0).
    pub scale: f64,
    /// The axis point on the clamp plane, px.
    pub origin: Point,
    /// Tilt of gravity from the image's +y, rad (positive toward +x).
    pub tilt: f64,
    /// The film's apparent half-thickness, px.
    pub half_px: f64,
}

impl Placement {
    /// From the image unknowns `[x0, y0, tilt rad, h px]` at `scale`.
    pub fn new(scale: f64, p: &[f64]) -> Placement {
        Placement {
            scale,
            origin: Point::new(p[0], p[1]),
            tilt: p[2],
            half_px: p[3],
        }
    }
    fn down(&self) -> Point {
        Point::new(self.tilt.sin(), self.tilt.cos())
    }
    fn right(&self) -> Point {
        Point::new(self.tilt.cos(), -self.tilt.sin())
    }
    /// A frame point in scene coordinates (u lateral signed, z up).
    pub fn to_scene(&self, p: Point) -> (f64, f64) {
        let q = p - self.origin;
        (
            q.dot(self.right()) / self.scale,
            -q.dot(self.down()) / self.scale,
        )
    }
    /// A scene point (u, z) in the frame.
    pub fn to_frame(&self, u: f64, z: f64) -> Point {
        self.origin + self.right().scale(self.scale * u) - self.down().scale(self.scale * z)
    }
}

/// Which computed curve an edge point is matched to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The drop's meridian.
    Drop,
    /// The membrane band's top edge (an edge point whose outward normal
    /// points up, against gravity).
    Top,
    /// The band's bottom edge (outward normal down).
    Bottom,
}

/// The visible curves in scene coordinates (a = |u| >= 0, z up), each a
/// polyline.
#[derive(Clone, Debug, PartialEq)]
pub struct View {
    /// The drop's meridian, apex -> triple point.
    pub drop: Vec<[f64; 2]>,
    /// The band's top edge, clamp -> axis.
    pub top: Vec<[f64; 2]>,
    /// The band's bottom edge, clamp -> axis.
    pub bottom: Vec<[f64; 2]>,
}

/// The envelope `sign * max_{r >= a} sign * z(r)` of the membrane polyline
/// `m` (centre -> clamp, r increasing), from the clamp to the axis.
pub fn envelope(m: &[[f64; 2]], sign: f64) -> Vec<[f64; 2]> {
    let n = m.len();
    let mut out = vec![m[n - 1]];
    let mut best = sign * m[n - 1][1];
    let mut on_curve = true;
    for i in (0..n - 1).rev() {
        let zi = sign * m[i][1];
        if zi >= best {
            if !on_curve {
                // the curve rises back through the plateau inside this segment
                let zo = sign * m[i + 1][1];
                let t = ((best - zo) / (zi - zo)).clamp(0.0, 1.0);
                let r = m[i + 1][0] + t * (m[i][0] - m[i + 1][0]);
                out.push([r, sign * best]);
            }
            out.push(m[i]);
            best = zi;
            on_curve = true;
        } else {
            on_curve = false;
        }
    }
    if !on_curve {
        out.push([0.0, sign * best]);
    }
    out
}

impl View {
    /// The view of the FE curves (drop apex -> triple point, membrane
    /// centre -> clamp) with the film's half-thickness `half` (scene units).
    pub fn new(drop: &[[f64; 2]], membrane: &[[f64; 2]], half: f64) -> View {
        let mut top = envelope(membrane, 1.0);
        let mut bottom = envelope(membrane, -1.0);
        for p in &mut top {
            p[1] += half;
        }
        for p in &mut bottom {
            p[1] -= half;
        }
        View {
            drop: drop.to_vec(),
            top,
            bottom,
        }
    }

    /// The signed distance (scene units, outward positive) of the scene
    /// point (a, z) to the curve(s) of `part`.
    pub fn distance(&self, part: Part, a: f64, z: f64) -> f64 {
        match part {
            Part::Drop => nearest(&self.drop, [a, z]),
            // both edges run clamp -> axis: the outside lies right of the
            // top (above it), left of the bottom (below it)
            Part::Top => -nearest(&self.top, [a, z]),
            Part::Bottom => nearest(&self.bottom, [a, z]),
        }
    }

    /// The curves in frame px (both sides of the axis), for the figure:
    /// the drop from one side over the apex to the other, then each envelope.
    pub fn frame_polylines(&self, place: &Placement) -> Vec<Vec<Point>> {
        let both = |c: &[[f64; 2]]| -> Vec<Point> {
            let mut v: Vec<Point> = c
                .iter()
                .rev()
                .map(|p| place.to_frame(-p[0], p[1]))
                .collect();
            v.extend(c.iter().skip(1).map(|p| place.to_frame(p[0], p[1])));
            v
        };
        vec![both(&self.drop), both(&self.top), both(&self.bottom)]
    }
}

/// The signed distance of `q` to the nearest segment of polyline `c`.
fn nearest(c: &[[f64; 2]], q: [f64; 2]) -> f64 {
    let mut best = f64::INFINITY;
    for w in c.windows(2) {
        let (s, _, _) = segment_distance(q, w[0], w[1]);
        if s.abs() < best.abs() {
            best = s;
        }
    }
    best
}

/// The residuals (px) of edge points `points` (frame px, with their parts)
/// against `view` placed by `place`: scale times the signed distance of
/// each point's (|u|, z) to its part's curve.
pub fn residuals(view: &View, place: &Placement, points: &[(Point, Part)]) -> Vec<f64> {
    points
        .iter()
        .map(|&(p, part)| {
            let (u, z) = place.to_scene(p);
            place.scale * view.distance(part, u.abs(), z)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn envelope_of_a_ridge_has_a_plateau_inside_it() {
        // a ridge at r = 0.4 (z = 0.3), the centre at z = 0.1, the clamp at 0
        let m = [[0.0, 0.1], [0.2, 0.2], [0.4, 0.3], [0.7, 0.1], [1.0, 0.0]];
        let top = envelope(&m, 1.0);
        assert_eq!(top, vec![[1.0, 0.0], [0.7, 0.1], [0.4, 0.3], [0.0, 0.3]]);
        let bottom = envelope(&m, -1.0);
        assert_eq!(bottom, vec![[1.0, 0.0], [0.0, 0.0]]);
        // a centre that rises above the ridge again crosses the plateau
        let m = [[0.0, 0.5], [0.2, 0.2], [0.4, 0.3], [1.0, 0.0]];
        let top = envelope(&m, 1.0);
        assert_eq!(top.len(), 4);
        assert!(
            (top[2][0] - 0.2 * (1.0 - 1.0 / 3.0)).abs() < 1e-12,
            "{top:?}"
        );
        assert!((top[2][1] - 0.3).abs() < 1e-15);
        assert_eq!(top[3], [0.0, 0.5]);
    }

    #[test]
    fn placement_round_trips_and_distances_are_outward() {
        let place = Placement::new(400.0, &[320.5, 210.25, 0.01, 1.5]);
        let p = place.to_frame(-0.3, 0.1);
        let (u, z) = place.to_scene(p);
        assert!((u + 0.3).abs() < 1e-12 && (z - 0.1).abs() < 1e-12);
        let m = [[0.0, -0.1], [0.5, -0.05], [1.0, 0.0]];
        let v = View::new(&[[0.0, 0.2], [0.3, 0.0]], &m, 0.01);
        // above the top edge at the axis: outside, positive
        assert!((v.distance(Part::Top, 0.0, 0.05) - 0.04).abs() < 1e-12);
        // below the bottom edge under the centre: outside, positive
        assert!((v.distance(Part::Bottom, 0.0, -0.15) - 0.04).abs() < 1e-12);
        // inside the band: negative
        assert!(v.distance(Part::Top, 0.9, -0.005) < 0.0);
        assert!(v.distance(Part::Bottom, 0.9, -0.005) < 0.0);
    }
}
