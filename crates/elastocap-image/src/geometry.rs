//! Points, lines and the small least-squares fits the detectors share.

use serde::Serialize;
use std::ops::{Add, Sub};

/// A point (or a vector) in image px: x to the right, y down.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Point {
    /// Column coordinate.
    pub x: f64,
    /// Row coordinate.
    pub y: f64,
}

impl Point {
    /// `(x, y)`.
    pub const fn new(x: f64, y: f64) -> Point {
        Point { x, y }
    }
    /// Dot product.
    pub fn dot(self, o: Point) -> f64 {
        self.x * o.x + self.y * o.y
    }
    /// z-component of the cross product `self x o`.
    pub fn cross(self, o: Point) -> f64 {
        self.x * o.y - self.y * o.x
    }
    /// Length.
    pub fn norm(self) -> f64 {
        self.x.hypot(self.y)
    }
    /// `s * self`.
    pub fn scale(self, s: f64) -> Point {
        Point::new(self.x * s, self.y * s)
    }
    /// The unit vector along `self` (itself if zero).
    pub fn unit(self) -> Point {
        let n = self.norm();
        if n > 0.0 {
            self.scale(1.0 / n)
        } else {
            self
        }
    }
    /// `self` turned by +90 degrees in image axes: `(-y, x)`.
    pub fn perp(self) -> Point {
        Point::new(-self.y, self.x)
    }
}

impl std::ops::Sub for Point {
    type Output = Point;
    fn sub(self, o: Point) -> Point {
        Point::new(self.x - o.x, self.y - o.y)
    }
}

impl std::ops::Add for Point {
    type Output = Point;
    fn add(self, o: Point) -> Point {
        Point::new(self.x + o.x, self.y + o.y)
    }
}

/// A straight line through `point` along the unit vector `dir`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Line {
    /// A point on the line (the centroid of the points it was fitted to).
    pub point: Point,
    /// Unit direction.
    pub dir: Point,
}

impl Line {
    /// Signed distance of `p` from the line, positive on the `dir.perp()` side.
    pub fn offset(&self, p: Point) -> f64 {
        p.sub(self.point).dot(self.dir.perp())
    }
    /// The point at parameter `t` (px along `dir` from `point`).
    pub fn at(&self, t: f64) -> Point {
        self.point.add(self.dir.scale(t))
    }
    /// Where `self` crosses `o` (None if parallel).
    pub fn intersect(&self, o: &Line) -> Option<Point> {
        let den = self.dir.cross(o.dir);
        if den.abs() < 1e-12 {
            return None;
        }
        let t = o.point.sub(self.point).cross(o.dir) / den;
        Some(self.at(t))
    }
}

/// A total-least-squares line fit with the spread of the points about it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineFit {
    /// The fitted line (through the centroid).
    pub line: Line,
    /// RMS perpendicular distance of the points, px.
    pub rms: f64,
    /// Number of points.
    pub n: usize,
    /// Standard error of the line's perpendicular position at its centroid, px.
    pub offset_error: f64,
    /// Standard error of its direction, rad.
    pub angle_error: f64,
}

/// Fit a line to `pts` by orthogonal distance (principal axis). `dir` is
/// oriented to have a non-negative dot product with `hint`.
pub fn fit_line(pts: &[Point], hint: Point) -> Option<LineFit> {
    let n = pts.len();
    if n < 2 {
        return None;
    }
    let nf = n as f64;
    let c = pts
        .iter()
        .fold(Point::new(0.0, 0.0), |a, p| a.add(*p))
        .scale(1.0 / nf);
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in pts {
        let d = p.sub(c);
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
    }
    let theta = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let mut dir = Point::new(theta.cos(), theta.sin());
    if dir.dot(hint) < 0.0 {
        dir = dir.scale(-1.0);
    }
    let line = Line { point: c, dir };
    let ss: f64 = pts.iter().map(|p| line.offset(*p).powi(2)).sum();
    let spread: f64 = pts.iter().map(|p| p.sub(c).dot(dir).powi(2)).sum();
    let dof = (n as f64 - 2.0).max(1.0);
    let s2 = ss / dof;
    Some(LineFit {
        line,
        rms: (ss / nf).sqrt(),
        n,
        offset_error: (s2 / nf).sqrt(),
        angle_error: if spread > 0.0 {
            (s2 / spread).sqrt()
        } else {
            f64::INFINITY
        },
    })
}

/// Least-squares polynomial `y = sum c_k x^k` of degree `deg` (small), by
/// normal equations on centred, scaled abscissae. Returns the coefficients
/// in the original `x` (as a closure-friendly evaluator) or None.
pub fn fit_poly(xs: &[f64], ys: &[f64], deg: usize) -> Option<Poly> {
    let n = xs.len();
    if n <= deg {
        return None;
    }
    let x0 = xs.iter().sum::<f64>() / n as f64;
    let sx = xs
        .iter()
        .map(|x| (x - x0).abs())
        .fold(0.0, f64::max)
        .max(1e-12);
    let m = deg + 1;
    let mut a = vec![0.0; m * m];
    let mut b = vec![0.0; m];
    for (x, y) in xs.iter().zip(ys) {
        let t = (x - x0) / sx;
        let mut pw = vec![1.0; m];
        for k in 1..m {
            pw[k] = pw[k - 1] * t;
        }
        for i in 0..m {
            b[i] += pw[i] * y;
            for j in 0..m {
                a[i * m + j] += pw[i] * pw[j];
            }
        }
    }
    let c = solve(&mut a, &mut b, m)?;
    Some(Poly { x0, sx, c })
}

/// A polynomial in `(x - x0) / sx`.
#[derive(Clone, Debug, PartialEq)]
pub struct Poly {
    x0: f64,
    sx: f64,
    c: Vec<f64>,
}

impl Poly {
    /// Value at `x`.
    pub fn eval(&self, x: f64) -> f64 {
        let t = (x - self.x0) / self.sx;
        self.c.iter().rev().fold(0.0, |acc, c| acc * t + c)
    }
    /// Derivative at `x`.
    pub fn slope(&self, x: f64) -> f64 {
        let t = (x - self.x0) / self.sx;
        let mut d = 0.0;
        for k in (1..self.c.len()).rev() {
            d = d * t + k as f64 * self.c[k];
        }
        d / self.sx
    }
}

/// Solve the dense `m x m` system `a x = b` by Gaussian elimination with
/// partial pivoting (None if singular).
pub fn solve(a: &mut [f64], b: &mut [f64], m: usize) -> Option<Vec<f64>> {
    for col in 0..m {
        let piv =
            (col..m).max_by(|&i, &j| a[i * m + col].abs().total_cmp(&a[j * m + col].abs()))?;
        if a[piv * m + col].abs() < 1e-300 || !a[piv * m + col].is_finite() {
            return None;
        }
        if piv != col {
            for k in 0..m {
                a.swap(piv * m + k, col * m + k);
            }
            b.swap(piv, col);
        }
        for r in col + 1..m {
            let f = a[r * m + col] / a[col * m + col];
            for k in col..m {
                a[r * m + k] -= f * a[col * m + k];
            }
            b[r] -= f * b[col];
        }
    }
    let mut x = vec![0.0; m];
    for r in (0..m).rev() {
        let s: f64 = (r + 1..m).map(|k| a[r * m + k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r * m + r];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}
