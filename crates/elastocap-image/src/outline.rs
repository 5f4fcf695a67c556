//! The typed result: the outline a profile fit consumes.

use serde::Serialize;
use std::ops::{Add, Sub};

use crate::geometry::{Line, Point};
use crate::roi::Roi;

/// What the frame shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DropKind {
    /// A drop hanging from a needle that enters from the top.
    Pendant,
    /// A drop on a rigid plane (a dark substrate, its mirror image, or both).
    Sessile,
    /// A drop on (or under) a membrane seen edge-on across the frame.
    Membrane,
}

/// Which part of the scene an edge point belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Branch {
    /// The drop's outline left of its axis (seen in the image).
    DropLeft,
    /// The drop's outline right of its axis.
    DropRight,
    /// The needle's left wall.
    NeedleLeft,
    /// The needle's right wall.
    NeedleRight,
    /// The substrate's surface line beside a sessile drop.
    Substrate,
    /// The drop's mirror image in the substrate (never part of the drop).
    Mirror,
    /// The membrane's silhouette (its envelope outside the drop).
    Membrane,
}

impl Branch {
    /// Whether the point is on the drop's own outline.
    pub fn is_drop(self) -> bool {
        matches!(self, Branch::DropLeft | Branch::DropRight)
    }
}

/// One sub-pixel edge point of the outline.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EdgePoint {
    /// Position in px, frame coordinates (pixel centres at whole numbers, y down).
    pub x: f64,
    /// Row coordinate, px.
    pub y: f64,
    /// Outward unit normal, x component.
    pub nx: f64,
    /// Outward unit normal, y component.
    pub ny: f64,
    /// Standard error of the position along the normal, px (from the step fit).
    pub sigma: f64,
    /// The part of the scene.
    pub branch: Branch,
}

impl EdgePoint {
    /// The position as a point.
    pub fn point(&self) -> Point {
        Point::new(self.x, self.y)
    }
}

/// The axis of symmetry: through `origin` along `down` (unit; the
/// direction of gravity as the needle or the baseline shows it).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Axis {
    /// A point on the axis (the apex).
    pub origin: Point,
    /// Unit vector along the axis, pointing down (toward gravity).
    pub down: Point,
}

impl Axis {
    /// `p` in the axis frame: `(lateral, along)` px, `lateral` positive to
    /// the image's right of the axis, `along` positive down from `origin`.
    pub fn to_axis_frame(&self, p: Point) -> (f64, f64) {
        let d = p.sub(self.origin);
        let right = Point::new(self.down.y, -self.down.x);
        (d.dot(right), d.dot(self.down))
    }
    /// The inverse of [`Axis::to_axis_frame`].
    pub fn from_axis_frame(&self, lateral: f64, along: f64) -> Point {
        let right = Point::new(self.down.y, -self.down.x);
        self.origin
            .add(right.scale(lateral))
            .add(self.down.scale(along))
    }
}

/// The needle as its two walls show it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Needle {
    /// The left wall line (direction down).
    pub left: Line,
    /// The right wall line (direction down).
    pub right: Line,
    /// The needle's axis (midline, direction down).
    pub axis: Line,
    /// The outer diameter in px (perpendicular distance of the walls).
    pub diameter_px: f64,
    /// Its standard error, px.
    pub diameter_error_px: f64,
    /// Angle between the walls, degrees (0 for a straight needle).
    pub wall_angle_deg: f64,
    /// Where the drop leaves the left wall.
    pub contact_left: Point,
    /// Where the drop leaves the right wall.
    pub contact_right: Point,
    /// The needle tip: the axis point level with the two contact points.
    pub tip: Point,
    /// Length of each wall seen, px.
    pub wall_length_px: [f64; 2],
}

/// The substrate's line under a sessile drop.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Baseline {
    /// The line (direction: to the image's right).
    pub line: Line,
    /// The left contact point.
    pub contact_left: Point,
    /// The right contact point.
    pub contact_right: Point,
    /// Whether the drop's mirror image was seen below it.
    pub mirror: bool,
    /// Whether a substrate surface line was seen beside the drop.
    pub substrate: bool,
}

/// Where the scale came from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ScaleSource {
    /// The needle's width in px over its given outer diameter.
    Needle {
        /// The given outer diameter, mm.
        diameter_mm: f64,
    },
    /// Given by the caller (`--px-per-mm`).
    Given,
}

/// The image scale.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Scale {
    /// px per mm.
    pub px_per_mm: f64,
    /// Its standard error (0 for a given scale).
    pub std_error: f64,
    /// Its source.
    pub source: ScaleSource,
}

/// How the edges were found: the numbers a reader needs to trust them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EdgeStats {
    /// Otsu's threshold (flattened frame, background 1).
    pub threshold: f64,
    /// Relative contrast between drop and background.
    pub contrast: f64,
    /// Peak-to-peak variation of the flattened-out background (relative).
    pub background_variation: f64,
    /// Median fitted blur sigma, px.
    pub blur_px: f64,
    /// Median residual RMS of the step fits (flattened units).
    pub noise: f64,
    /// Median position standard error of the drop's points, px.
    pub median_sigma_px: f64,
    /// Crossings whose step fit was rejected (corners, the frame's border).
    pub rejected: usize,
    /// Points dropped near corners (contact points, needle rim).
    pub near_corners: usize,
    /// Adjacent points share pixels within this arclength, px: their errors
    /// are correlated over it (count independent points per this length).
    pub correlation_length_px: f64,
}

/// The outline of one frame, ready to be fitted by orthogonal distance to a
/// computed profile. All coordinates in px of the full frame (the ROI's
/// offset added back).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Outline {
    /// The image (file) name.
    pub image: String,
    /// Frame width and height, px.
    pub frame_size: [usize; 2],
    /// The region searched, if one was given.
    pub roi: Option<Roi>,
    /// What the frame shows.
    pub kind: DropKind,
    /// The edge points in boundary order, each with its branch.
    pub points: Vec<EdgePoint>,
    /// The axis of symmetry (origin at the apex).
    pub axis: Axis,
    /// Camera tilt, degrees: the angle of `axis.down` from the image's +y
    /// (positive when it leans to +x).
    pub tilt_deg: f64,
    /// The drop's apex (its extreme point along the axis: lowest for a
    /// pendant drop, highest for a sessile one).
    pub apex: Point,
    /// Whether the apex is seen (false when a needle dipped into a sessile
    /// drop hides it: `apex` is then the axis point level with where the
    /// drop meets the needle).
    pub apex_visible: bool,
    /// The needle, when one was found.
    pub needle: Option<Needle>,
    /// The baseline of a sessile drop (or the membrane's contact line).
    pub baseline: Option<Baseline>,
    /// The scale, if known.
    pub scale: Option<Scale>,
    /// How the edges were found.
    pub stats: EdgeStats,
}

impl Outline {
    /// The drop's own edge points (both sides).
    pub fn drop_points(&self) -> impl Iterator<Item = &EdgePoint> {
        self.points.iter().filter(|p| p.branch.is_drop())
    }
    /// The points of one branch.
    pub fn branch(&self, b: Branch) -> impl Iterator<Item = &EdgePoint> {
        self.points.iter().filter(move |p| p.branch == b)
    }
    /// The drop's points in mm in the axis frame (lateral, along; along
    /// positive down from the apex), or None without a scale.
    pub fn drop_points_mm(&self) -> Option<Vec<(f64, f64)>> {
        let s = self.scale?.px_per_mm;
        Some(
            self.drop_points()
                .map(|p| {
                    let (u, v) = self.axis.to_axis_frame(p.point());
                    (u / s, v / s)
                })
                .collect(),
        )
    }
    /// The drop's own axis of symmetry, from the midpoints of its left and
    /// right branches at equal heights along [`Outline::axis`] (where both
    /// branches are steeper than 30 degrees from the axis' normal): an
    /// estimate of the direction of gravity that does not assume the needle
    /// or the substrate is true. None with too few such heights.
    pub fn symmetry_axis(&self) -> Option<Line> {
        // chords perpendicular to the current axis; their midpoints give the
        // next; at the fixed point the chords are perpendicular to the drop's
        // own axis (a tilted chord's midpoint is off a symmetric shape's axis)
        let mut axis = self.axis;
        let mut line = None;
        for _ in 0..20 {
            let l = self.midline(&axis)?;
            let turn = l.dir.cross(axis.down).abs();
            axis = Axis {
                origin: l.point,
                down: l.dir,
            };
            line = Some(l);
            if turn < 1e-9 {
                break;
            }
        }
        line
    }

    fn midline(&self, axis: &Axis) -> Option<Line> {
        let side = |b: Branch| -> Vec<(f64, f64)> {
            let mut v: Vec<(f64, f64)> = self
                .branch(b)
                .map(|p| axis.to_axis_frame(p.point()))
                .map(|(u, v)| (v, u))
                .collect();
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            v
        };
        let (l, r) = (side(Branch::DropLeft), side(Branch::DropRight));
        if l.len() < 10 || r.len() < 10 {
            return None;
        }
        let interp = |s: &[(f64, f64)], v: f64| -> Option<(f64, f64)> {
            let k = s.partition_point(|p| p.0 < v);
            if k == 0 || k >= s.len() {
                return None;
            }
            let (a, b) = (s[k - 1], s[k]);
            let dv = b.0 - a.0;
            if dv <= 1e-9 || dv > 3.0 {
                return None;
            }
            let t = (v - a.0) / dv;
            Some((a.1 + t * (b.1 - a.1), (b.1 - a.1) / dv))
        };
        let (mut vs, mut us) = (Vec::new(), Vec::new());
        for &(v, _) in &l {
            if let (Some((ul, sl)), Some((ur, sr))) = (interp(&l, v), interp(&r, v)) {
                if sl.abs() < 1.7 && sr.abs() < 1.7 {
                    vs.push(v);
                    us.push(0.5 * (ul + ur));
                }
            }
        }
        if vs.len() < 10 {
            return None;
        }
        let fit = crate::geometry::fit_poly(&vs, &us, 1)?;
        let slope = fit.slope(0.0);
        let origin = axis.from_axis_frame(fit.eval(0.0), 0.0);
        let right = Point::new(axis.down.y, -axis.down.x);
        let dir = axis.down.add(right.scale(slope)).unit();
        Some(Line { point: origin, dir })
    }

    /// The drop's apex radius of curvature estimated from the points near the apex, px
    /// (a starting value for a fit).
    pub fn apex_radius_px(&self) -> Option<f64> {
        let pts: Vec<(f64, f64)> = self
            .drop_points()
            .map(|p| self.axis.to_axis_frame(p.point()))
            .collect();
        let width = pts.iter().map(|p| p.0.abs()).fold(0.0, f64::max);
        let near: Vec<&(f64, f64)> = pts.iter().filter(|p| p.0.abs() < 0.3 * width).collect();
        let xs: Vec<f64> = near.iter().map(|p| p.0).collect();
        let ys: Vec<f64> = near.iter().map(|p| p.1).collect();
        let poly = crate::geometry::fit_poly(&xs, &ys, 2)?;
        let c2 = 0.5 * (poly.slope(1.0) - poly.slope(-1.0)) / 2.0;
        (c2.abs() > 1e-12).then(|| 1.0 / (2.0 * c2.abs()))
    }
}
