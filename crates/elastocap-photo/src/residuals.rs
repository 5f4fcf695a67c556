//! The edge points' orthogonal distances to the drop's profile placed in
//! the image, and their Jacobian in the unknowns
//! x = [apex x (px), apex y (px), b0 (px), beta, tilt (rad)].
//!
//! The drop's axis points along D = (sin t, cos t) (gravity, image y
//! down), its right R = (cos t, -sin t). A point p has lateral
//! u = (p - A) . R and along-axis v = (p - A) . D; in the meridian plane
//! X = |u| / b0 and Z = zeta v / b0 (zeta = -1 pendant: z up from the
//! apex; +1 sessile). Its residual is r = b0 d(X, Z; beta) px, with the
//! derivatives (N the profile's outward normal at the foot, S = dC/dbeta):
//!
//!   dr/dA = -N_x sign(u) R - N_z zeta D,   dr/db0 = d - N . (X, Z),
//!   dr/dbeta = -b0 N . S,                  dr/dt = -N_x sign(u) v + N_z zeta u.

use elastocap_image::{Line, Point};
use nalgebra::DMatrix;

use crate::profile::{Profile, Side, Stop};

/// Number of unknowns.
pub const UNKNOWNS: usize = 5;
/// Their names (JSON and messages).
pub const NAMES: [&str; UNKNOWNS] = ["apex_x_px", "apex_y_px", "b0_px", "beta", "tilt_rad"];

/// Where the drop's profile ends (its volume is counted to there).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cut {
    /// A pendant drop: the needle tip's height.
    Tip(Point),
    /// A sessile drop: the baseline.
    Baseline(Line),
}

/// The drop's axis frame from the unknowns.
pub fn frame(x: &[f64]) -> (Point, Point, Point) {
    let (st, ct) = x[4].sin_cos();
    (
        Point::new(x[0], x[1]),
        Point::new(st, ct),
        Point::new(ct, -st),
    )
}

impl Cut {
    /// The cut's height from the apex into the drop, px.
    pub fn height_px(&self, x: &[f64]) -> f64 {
        let (a, d, _) = frame(x);
        match self {
            Cut::Tip(tip) => (a - *tip).dot(d),
            Cut::Baseline(line) => {
                let nb = line.dir.perp();
                let den = d.dot(nb);
                if den.abs() < 1e-12 {
                    f64::NAN
                } else {
                    (line.point - a).dot(nb) / den
                }
            }
        }
    }
}

/// The model: the points and how the profile is placed.
#[derive(Clone, Debug)]
pub struct Model {
    /// Pendant or sessile.
    pub side: Side,
    /// Edge points, px.
    pub points: Vec<Point>,
    /// Where the profile ends.
    pub cut: Cut,
}

/// The residuals (px), with the Jacobian when asked, and the profile.
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// Residual of each point, px.
    pub r: Vec<f64>,
    /// d r / d x (points x unknowns).
    pub j: Option<DMatrix<f64>>,
    /// The profile used.
    pub profile: Profile,
}

impl Model {
    fn zeta(&self) -> f64 {
        match self.side {
            Side::Pendant => -1.0,
            Side::Sessile => 1.0,
        }
    }

    /// The profile for `x`, long enough for every point and for the cut.
    pub fn profile(&self, x: &[f64]) -> Option<Profile> {
        let (a, d, _) = frame(x);
        let b0 = x[2];
        if !(b0 > 0.0) || !x.iter().all(|v| v.is_finite()) {
            return None;
        }
        let zeta = self.zeta();
        let mut zmax = self.cut.height_px(x);
        if !zmax.is_finite() {
            return None;
        }
        for p in &self.points {
            zmax = zmax.max(zeta * (*p - a).dot(d));
        }
        let z_max = zmax / b0 + 0.05;
        Some(Profile::integrate(
            self.side,
            x[3],
            Stop { z_max, s_max: 25.0 },
        ))
    }

    /// Residuals (and the Jacobian with `jacobian`) at `x`.
    pub fn evaluate(&self, x: &[f64], jacobian: bool) -> Option<Evaluation> {
        let profile = self.profile(x)?;
        let (a, d, rt) = frame(x);
        let (b0, zeta) = (x[2], self.zeta());
        let n = self.points.len();
        let mut r = Vec::with_capacity(n);
        let mut j = jacobian.then(|| DMatrix::zeros(n, UNKNOWNS));
        for (i, p) in self.points.iter().enumerate() {
            let q = *p - a;
            let (u, v) = (q.dot(rt), q.dot(d));
            let su = if u >= 0.0 { 1.0 } else { -1.0 };
            let (xx, zz) = (su * u / b0, zeta * v / b0);
            let f = profile.foot(xx, zz);
            r.push(b0 * f.d);
            if let Some(j) = j.as_mut() {
                let (nx, nz) = f.n;
                j[(i, 0)] = -nx * su * rt.x - nz * zeta * d.x;
                j[(i, 1)] = -nx * su * rt.y - nz * zeta * d.y;
                j[(i, 2)] = f.d - (nx * xx + nz * zz);
                j[(i, 3)] = -b0 * (nx * f.node.dx + nz * f.node.dz);
                j[(i, 4)] = -nx * su * v + nz * zeta * u;
            }
        }
        if !r.iter().all(|v| v.is_finite()) {
            return None;
        }
        Some(Evaluation { r, j, profile })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobian_matches_finite_differences() {
        for side in [Side::Pendant, Side::Sessile] {
            let x = [400.0, 300.0, 150.0, 0.4, 0.02];
            let zeta = if side == Side::Pendant { -1.0 } else { 1.0 };
            // points near a slightly different drop, both sides
            let truth = Profile::integrate(
                side,
                0.42,
                Stop {
                    z_max: 1.6,
                    s_max: 20.0,
                },
            );
            let (a, d, rt) = frame(&[401.0, 299.5, 152.0, 0.42, 0.025]);
            let points: Vec<Point> = truth
                .nodes
                .iter()
                .step_by(37)
                .enumerate()
                .map(|(k, n)| {
                    let su = if k % 2 == 0 { 1.0 } else { -1.0 };
                    a + rt.scale(su * n.x * 152.0) + d.scale(zeta * n.z * 152.0)
                })
                .collect();
            let cut = match side {
                Side::Pendant => Cut::Tip(a - d.scale(1.5 * 152.0)),
                Side::Sessile => Cut::Baseline(Line {
                    point: a + d.scale(1.5 * 152.0),
                    dir: rt,
                }),
            };
            let m = Model { side, points, cut };
            let e = m.evaluate(&x, true).unwrap();
            let j = e.j.unwrap();
            let steps = [1e-5, 1e-5, 1e-5, 1e-7, 1e-8];
            for k in 0..UNKNOWNS {
                let (mut xp, mut xm) = (x, x);
                xp[k] += steps[k];
                xm[k] -= steps[k];
                let rp = m.evaluate(&xp, false).unwrap().r;
                let rm = m.evaluate(&xm, false).unwrap().r;
                for i in 0..rp.len() {
                    let fd = (rp[i] - rm[i]) / (2.0 * steps[k]);
                    let tol = 1e-5 * (1.0 + fd.abs()) * if k == 3 { 100.0 } else { 1.0 };
                    assert!(
                        (j[(i, k)] - fd).abs() < tol,
                        "{side:?} point {i} unknown {}: {} vs {fd}",
                        NAMES[k],
                        j[(i, k)]
                    );
                }
            }
        }
    }
}
