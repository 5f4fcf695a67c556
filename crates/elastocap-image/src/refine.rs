//! Sub-pixel edges: the blurred-step model fitted along the edge normal.
//!
//! Near an edge point `c` with outward unit normal `n`, tangent `t` and
//! curvature `kappa` (positive where the object is convex), every pixel
//! centre `p` within `|t.(p-c)| <= half_along` and `|d| <= half_across` has
//! the signed distance `d = n.(p-c) + kappa (t.(p-c))^2 / 2` to the locally
//! curved edge. The pixel values of the flattened frame are fitted by
//! least squares (Levenberg–Marquardt, 4 unknowns) to the image of a straight
//! step seen through a Gaussian point-spread function and the pixel's area,
//!
//!   I(d) = a + b Phi((d - s) / w),
//!
//! `a` the drop's level, `b` the contrast, `w` the blur, `s` the edge's
//! offset along `n`. A Gaussian blur moves the half level of a curved edge
//! inward by `kappa w^2 / 2` (curve-shortening by the heat flow); that is
//! added back. No interpolation: only measured pixel values enter the fit.
use std::ops::Sub;

use crate::geometry::Point;

/// A frame's intensities, row-major, `width x height`.
#[derive(Clone, Copy, Debug)]
pub struct Pixels<'a> {
    /// The values.
    pub data: &'a [f32],
    /// Width, px.
    pub width: usize,
    /// Height, px.
    pub height: usize,
}

/// What the step fit gives at one edge point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepFit {
    /// Edge offset along the normal from the start point, px (curvature bias corrected).
    pub offset: f64,
    /// Blur width (Gaussian sigma of the step's profile, pixel area included), px.
    pub width: f64,
    /// The level on the inside (drop).
    pub low: f64,
    /// The contrast (outside minus inside level).
    pub contrast: f64,
    /// Standard error of `offset`, px.
    pub offset_error: f64,
    /// RMS of the fit's residuals (intensity units).
    pub rms: f64,
    /// Pixels fitted.
    pub n: usize,
}

/// The fit window and its acceptance limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepSettings {
    /// Half-length of the window along the edge, px. Default 2.0.
    pub half_along: f64,
    /// Half-length across the edge, px. Default 5.0 (covers a blur sigma up to ~2.5 px).
    pub half_across: f64,
    /// Largest accepted blur sigma, px. Default 4.0.
    pub max_width: f64,
    /// Largest accepted correction of the start point, px. Default 2.5.
    pub max_offset: f64,
    /// Least accepted contrast (flattened units: background 1). Default 0.15.
    pub min_contrast: f64,
}

impl Default for StepSettings {
    fn default() -> StepSettings {
        StepSettings {
            half_along: 2.0,
            half_across: 5.0,
            max_width: 4.0,
            max_offset: 2.5,
            min_contrast: 0.15,
        }
    }
}

/// Fit the step at `c` along `n` (unit, outward) with curvature `kappa`,
/// from `start` (a nearby fit's levels, offset and blur) if given.
/// None where the window does not look like one clean step (a corner, a
/// second edge, the frame's border, too little contrast).
pub fn fit_step(
    px: &Pixels,
    c: Point,
    n: Point,
    kappa: f64,
    s: &StepSettings,
    start: Option<&StepFit>,
) -> Option<StepFit> {
    let kappa = kappa.clamp(-0.5, 0.5);
    let win = Window::sample(px, c, n, kappa, s)?;
    let m = win.m;
    let (ds, vs) = (&win.ds[..m], &win.vs[..m]);
    if m < 12 {
        return None;
    }
    // start: the plateaus and the half-level crossing
    let (mut lo, mut nlo, mut hi, mut nhi) = (0.0, 0, 0.0, 0);
    for (&d, &v) in ds.iter().zip(vs) {
        if d < -0.6 * s.half_across {
            lo += v;
            nlo += 1;
        } else if d > 0.6 * s.half_across {
            hi += v;
            nhi += 1;
        }
    }
    if nlo == 0 || nhi == 0 {
        return None;
    }
    let (a0, b0) = (lo / nlo as f64, hi / nhi as f64 - lo / nlo as f64);
    if b0 < s.min_contrast {
        return None;
    }
    // the offset from the bright fraction of the window (uniform in d over +-half_across)
    let bright = vs
        .iter()
        .map(|&v| ((v - a0) / b0).clamp(0.0, 1.0))
        .sum::<f64>()
        / m as f64;
    let s0 = (s.half_across * (1.0 - 2.0 * bright)).clamp(-1.5, 1.5);
    let p = start.map_or([a0, b0, s0, 1.0], |g| {
        [g.low, g.contrast, g.offset, g.width]
    });
    let (p, f, jtj) = levenberg_marquardt(ds, vs, p, s.max_width)?;
    let dof = (m - 4) as f64;
    let s2 = f / dof;
    let (width, contrast) = (p[3], p[1]);
    let rms = s2.sqrt();
    if contrast < s.min_contrast || rms >= 0.2 * contrast {
        return None;
    }
    if width < 0.25 {
        // a step sharper than the pixel grid (a binarised or synthetic
        // frame): the edge lies between two pixel centres, known to the
        // grid's uniform error 1/sqrt(12) px
        return (p[2].abs() <= s.max_offset).then(|| StepFit {
            offset: p[2],
            width,
            low: p[0],
            contrast,
            offset_error: 12f64.sqrt().recip(),
            rms,
            n: m,
        });
    }
    // covariance of the offset: (J^T J)^-1 [2][2] s2
    let mut a = jtj;
    let mut e = [0.0, 0.0, 1.0, 0.0];
    let var = crate::geometry::solve(&mut a, &mut e, 4).map(|x| x[2] * s2)?;
    let ok = width <= s.max_width && p[2].abs() <= s.max_offset && var.is_finite() && var >= 0.0;
    ok.then(|| StepFit {
        offset: p[2] + 0.5 * kappa * width * width,
        width,
        low: p[0],
        contrast,
        offset_error: var.sqrt(),
        rms,
        n: m,
    })
}

/// The pixels of a step's window: each one's distance `d` across the
/// (curved) edge and its value; `m` of them.
struct Window {
    ds: [f64; 1024],
    vs: [f64; 1024],
    m: usize,
}

impl Window {
    /// The pixels within `s.half_along` along and `s.half_across` across the
    /// edge at `c` (normal `n`, curvature `kappa`); None at the frame's border.
    fn sample(px: &Pixels, c: Point, n: Point, kappa: f64, s: &StepSettings) -> Option<Window> {
        let (img, w, h) = (px.data, px.width, px.height);
        let t = n.perp();
        let r = s.half_along.hypot(s.half_across);
        let (i0, i1) = (
            (c.x - r).floor().max(0.0) as usize,
            (c.x + r).ceil().min(w as f64 - 1.0) as usize,
        );
        let (j0, j1) = (
            (c.y - r).floor().max(0.0) as usize,
            (c.y + r).ceil().min(h as f64 - 1.0) as usize,
        );
        if c.x - r < 0.0 || c.y - r < 0.0 || c.x + r > (w - 1) as f64 || c.y + r > (h - 1) as f64 {
            return None;
        }
        let mut ds = [0.0f64; 1024];
        let mut vs = [0.0f64; 1024];
        let mut m = 0;
        for j in j0..=j1 {
            for i in i0..=i1 {
                let q = Point::new(i as f64, j as f64).sub(c);
                let along = q.dot(t);
                if along.abs() > s.half_along {
                    continue;
                }
                let d = q.dot(n) + 0.5 * kappa * along * along;
                if d.abs() > s.half_across || m == ds.len() {
                    continue;
                }
                ds[m] = d;
                vs[m] = img[j * w + i] as f64;
                m += 1;
            }
        }
        Some(Window { ds, vs, m })
    }
}

/// Cost, J^T J and J^T r at p, in one pass (the model `v = low + contrast
/// Phi((d - offset) / width)`).
fn eval(ds: &[f64], vs: &[f64], p: &[f64; 4]) -> (f64, [f64; 16], [f64; 4]) {
    // cost, J^T J and J^T r at p, in one pass
    let (mut f, mut jtj, mut jtr) = (0.0, [0.0f64; 16], [0.0f64; 4]);
    let iw = 1.0 / p[3];
    for (&d, &v) in ds.iter().zip(vs) {
        let z = (d - p[2]) * iw;
        let (cdf, pdf) = phi_pdf(z);
        let r = v - p[0] - p[1] * cdf;
        f += r * r;
        let gs = -p[1] * pdf * iw;
        let g = [1.0, cdf, gs, gs * z];
        for a in 0..4 {
            jtr[a] += g[a] * r;
            for b in a..4 {
                jtj[a * 4 + b] += g[a] * g[b];
            }
        }
    }
    for a in 0..4 {
        for b in 0..a {
            jtj[a * 4 + b] = jtj[b * 4 + a];
        }
    }
    (f, jtj, jtr)
}

/// Damped Gauss–Newton from `p` (the width kept in `[0.08, 2 max_width]`):
/// the parameters, the cost and J^T J there.
fn levenberg_marquardt(
    ds: &[f64],
    vs: &[f64],
    mut p: [f64; 4],
    max_width: f64,
) -> Option<([f64; 4], f64, [f64; 16])> {
    let (mut f, mut jtj, mut jtr) = eval(ds, vs, &p);
    let mut lambda = 1e-3;
    for _ in 0..40 {
        let mut moved = None;
        for _ in 0..10 {
            let mut a = jtj;
            for k in 0..4 {
                a[k * 5] *= 1.0 + lambda;
                a[k * 5] += 1e-12;
            }
            let mut b = jtr;
            let dp = crate::geometry::solve(&mut a, &mut b, 4)?;
            let mut q = p;
            for k in 0..4 {
                q[k] += dp[k];
            }
            q[3] = q[3].clamp(0.08, 2.0 * max_width);
            let (fq, jq, rq) = eval(ds, vs, &q);
            if fq <= f {
                moved = Some((q[2] - p[2]).abs().max((q[3] - p[3]).abs()));
                (p, f, jtj, jtr) = (q, fq, jq, rq);
                lambda = (lambda * 0.2).max(1e-9);
                break;
            }
            lambda *= 8.0;
        }
        match moved {
            Some(step) if step > 1e-4 => {}
            _ => break,
        }
    }
    Some((p, f, jtj))
}

/// The standard normal distribution function and density at `z`, with one
/// exponential (Abramowitz & Stegun 26.2.17, absolute error < 7.5e-8).
fn phi_pdf(z: f64) -> (f64, f64) {
    let pdf = (-0.5 * z * z).exp() * 0.398_942_280_401_432_7;
    let t = 1.0 / (1.0 + 0.231_641_9 * z.abs());
    let tail = pdf
        * t
        * (0.319_381_530
            + t * (-0.356_563_782
                + t * (1.781_477_937 + t * (-1.821_255_978 + t * 1.330_274_429))));
    (if z >= 0.0 { 1.0 - tail } else { tail }, pdf)
}

/// The standard normal distribution function.
pub fn phi(z: f64) -> f64 {
    0.5 * erfc(-z * std::f64::consts::FRAC_1_SQRT_2)
}

/// The complementary error function (Chebyshev fit, relative error < 1.2e-7).
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.265_512_23
            + t * (1.000_023_68
                + t * (0.374_091_96
                    + t * (0.096_784_18
                        + t * (-0.186_288_06
                            + t * (0.278_868_07
                                + t * (-1.135_203_98
                                    + t * (1.488_515_87
                                        + t * (-0.822_152_23 + t * 0.170_872_77)))))))))
            .exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_distribution_functions() {
        // reference values of Phi
        for (z, want) in [
            (0.0, 0.5),
            (1.0, 0.841_344_746_068_543),
            (-1.0, 0.158_655_253_931_457),
            (2.5, 0.993_790_334_674_224),
            (-3.7, 1.077_997_334_773e-4),
        ] {
            assert!((phi(z) - want).abs() < 1e-7, "phi({z}) = {}", phi(z));
            assert!((phi_pdf(z).0 - want).abs() < 1e-7, "phi_pdf({z})");
        }
        // the density is the derivative of the distribution
        for z in [-2.0, -0.3, 0.0, 0.7, 1.9] {
            let fd = (phi_pdf(z + 1e-5).0 - phi_pdf(z - 1e-5).0) / 2e-5;
            assert!(
                (fd - phi_pdf(z).1).abs() < 1e-4,
                "z {z}: {fd} vs {}",
                phi_pdf(z).1
            );
        }
    }

    #[test]
    fn a_blurred_straight_edge_is_found_to_1e_3_px() {
        // an edge at x = 20.37 seen through a Gaussian of sigma 1.3 (area-sampled by quadrature)
        let (w, h) = (40, 20);
        let (x0, sig) = (20.37, 1.3);
        let data: Vec<f32> = (0..w * h)
            .map(|k| {
                let x = (k % w) as f64;
                let v: f64 = (0..20)
                    .map(|q| phi((x - 0.5 + (q as f64 + 0.5) / 20.0 - x0) / sig))
                    .sum::<f64>()
                    / 20.0;
                (0.1 + 0.8 * v) as f32
            })
            .collect();
        let px = Pixels {
            data: &data,
            width: w,
            height: h,
        };
        let f = fit_step(
            &px,
            Point::new(20.5, 10.0),
            Point::new(1.0, 0.0),
            0.0,
            &StepSettings::default(),
            None,
        )
        .unwrap();
        assert!(
            (20.5 + f.offset - x0).abs() < 1e-3,
            "edge at {}",
            20.5 + f.offset
        );
        assert!(
            (f.width - (sig * sig + 1.0 / 12.0).sqrt()).abs() < 0.02,
            "width {}",
            f.width
        );
        assert!((f.contrast - 0.8).abs() < 1e-3 && (f.low - 0.1).abs() < 1e-3);
        // no step: rejected
        let flat = vec![0.5f32; w * h];
        let px = Pixels {
            data: &flat,
            width: w,
            height: h,
        };
        assert!(fit_step(
            &px,
            Point::new(20.5, 10.0),
            Point::new(1.0, 0.0),
            0.0,
            &StepSettings::default(),
            None
        )
        .is_none());
    }
}
