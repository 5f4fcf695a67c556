//! Background flattening and the automatic threshold.
//!
//! A backlit side view is a dark silhouette on a bright, often unevenly lit
//! background. The background is modelled as a quadratic surface in x and
//! y, fitted by least squares (with outlier rejection) to grid samples that
//! lie well inside the bright class of a first Otsu split; the frame is
//! divided by it, so the background reads 1 everywhere and a shadow keeps
//! its transmission. Otsu's threshold of the flattened frame separates
//! background from drop.

/// Otsu's threshold of `values` over a 256-bin histogram between their
/// minimum and maximum: the level that maximises the between-class variance.
/// Returns `(threshold, mean below, mean above)`.
pub fn otsu(values: impl Iterator<Item = f32> + Clone) -> (f32, f32, f32) {
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for v in values.clone() {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !(hi > lo) {
        return (lo, lo, lo);
    }
    const BINS: usize = 256;
    let mut hist = [0u64; BINS];
    let mut sums = [0f64; BINS];
    let scale = (BINS as f32 - 1e-3) / (hi - lo);
    for v in values {
        let b = (((v - lo) * scale) as usize).min(BINS - 1);
        hist[b] += 1;
        sums[b] += v as f64;
    }
    let total: u64 = hist.iter().sum();
    let sum_all: f64 = sums.iter().sum();
    let (mut w0, mut s0) = (0u64, 0f64);
    let (mut best, mut best_k, mut last_k) = (-1.0f64, 0usize, 0usize);
    for k in 0..BINS - 1 {
        w0 += hist[k];
        s0 += sums[k];
        let w1 = total - w0;
        if w0 == 0 || w1 == 0 {
            continue;
        }
        let m0 = s0 / w0 as f64;
        let m1 = (sum_all - s0) / w1 as f64;
        let between = w0 as f64 * w1 as f64 * (m1 - m0).powi(2);
        if between > best * (1.0 + 1e-12) {
            best = between;
            best_k = k;
            last_k = k;
        } else if between >= best * (1.0 - 1e-12) {
            last_k = k;
        }
    }
    // a plateau of equal variance (empty bins between two modes): its middle
    let best_k = (best_k + last_k) / 2;
    let t = lo + (best_k as f32 + 1.0) / scale;
    let (mut n0, mut a0, mut n1, mut a1) = (0u64, 0f64, 0u64, 0f64);
    for (k, (&h, &s)) in hist.iter().zip(sums.iter()).enumerate() {
        if k <= best_k {
            n0 += h;
            a0 += s;
        } else {
            n1 += h;
            a1 += s;
        }
    }
    let m0 = if n0 > 0 { (a0 / n0 as f64) as f32 } else { lo };
    let m1 = if n1 > 0 { (a1 / n1 as f64) as f32 } else { hi };
    (t, m0, m1)
}

/// Every second pixel of every second row: enough for a histogram.
pub fn subsample(data: &[f32], w: usize) -> Vec<f32> {
    let h = data.len() / w.max(1);
    let mut out = Vec::with_capacity(data.len() / 4 + w);
    for j in (0..h).step_by(2) {
        let row = &data[j * w..(j + 1) * w];
        out.extend((0..w).step_by(2).map(|i| row[i]));
    }
    out
}

/// The fitted background surface `c0 + c1 u + c2 v + c3 u^2 + c4 u v + c5 v^2`
/// with `u = x / width - 1/2`, `v = y / height - 1/2`.
#[derive(Clone, Debug, PartialEq)]
pub struct Background {
    /// The six coefficients.
    pub coefficients: [f64; 6],
    /// Grid samples used.
    pub samples: usize,
    /// Relative peak-to-peak variation of the surface over the frame.
    pub variation: f64,
}

impl Background {
    fn eval(&self, u: f64, v: f64) -> f64 {
        let c = &self.coefficients;
        c[0] + c[1] * u + c[2] * v + c[3] * u * u + c[4] * u * v + c[5] * v * v
    }
}

/// Fit the background of a `w x h` frame and divide it out. Returns the
/// flattened intensities (background ~ 1) and the surface.
pub fn flatten(data: &[f32], w: usize, h: usize) -> (Vec<f32>, Background) {
    let (t0, _, _) = otsu(subsample(data, w).into_iter());
    let samples = bright_samples(data, w, h, t0);
    let (coef, used) = fit_surface(&samples);
    let mut bg = Background {
        coefficients: coef,
        samples: used,
        variation: 0.0,
    };
    // the surface must stay positive over the frame; else a constant
    let corners = [
        (-0.5, -0.5),
        (0.5, -0.5),
        (-0.5, 0.5),
        (0.5, 0.5),
        (0.0, 0.0),
    ];
    let vals: Vec<f64> = corners.iter().map(|&(u, v)| bg.eval(u, v)).collect();
    let (mn, mx) = vals
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if !(mn > 0.2 * mx) {
        bg.coefficients = [level(&samples).max(1e-6), 0.0, 0.0, 0.0, 0.0, 0.0];
    }
    bg.variation = if mx > 0.0 && mn > 0.2 * mx {
        (mx - mn) / mx
    } else {
        0.0
    };
    let mut out = vec![0f32; w * h];
    for j in 0..h {
        let v = j as f64 / h as f64 - 0.5;
        let c = &bg.coefficients;
        // the row's polynomial in u: a0 + a1 u + a2 u^2
        let a0 = c[0] + c[2] * v + c[5] * v * v;
        let a1 = c[1] + c[4] * v;
        let a2 = c[3];
        let row = &data[j * w..(j + 1) * w];
        for (i, (o, &x)) in out[j * w..(j + 1) * w].iter_mut().zip(row).enumerate() {
            let u = i as f64 / w as f64 - 0.5;
            let b = (a0 + u * (a1 + u * a2)).max(1e-6);
            *o = (x as f64 / b) as f32;
        }
    }
    (out, bg)
}

/// Background samples `(u, v, value)` (u, v in `[-0.5, 0.5]`) on a grid:
/// pixels brighter than `t0` with bright neighbours `gap` px away.
fn bright_samples(data: &[f32], w: usize, h: usize, t0: f32) -> Vec<(f64, f64, f64)> {
    let step = (w.min(h) / 64).clamp(2, 16);
    let gap = 3usize;
    let mut samples: Vec<(f64, f64, f64)> = Vec::new();
    let at = |i: usize, j: usize| data[j * w + i];
    let mut j = gap;
    while j + gap < h {
        let mut i = gap;
        while i + gap < w {
            let v = at(i, j);
            if v > t0
                && at(i - gap, j) > t0
                && at(i + gap, j) > t0
                && at(i, j - gap) > t0
                && at(i, j + gap) > t0
            {
                samples.push((
                    i as f64 / w as f64 - 0.5,
                    j as f64 / h as f64 - 0.5,
                    v as f64,
                ));
            }
            i += step;
        }
        j += step;
    }
    samples
}

/// The samples' median value (1 with none).
fn level(s: &[(f64, f64, f64)]) -> f64 {
    let mut v: Vec<f64> = s.iter().map(|p| p.2).collect();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(1.0)
}

/// The quadratic surface through the samples (three rounds, each leaving
/// out those beyond 3 robust sd), and how many it kept; the median level
/// alone with fewer than 30 samples.
fn fit_surface(samples: &[(f64, f64, f64)]) -> ([f64; 6], usize) {
    let mut coef = [0.0f64; 6];
    let mut used = samples.len();
    coef[0] = level(samples).max(1e-6);
    if samples.len() >= 30 {
        let mut keep = vec![true; samples.len()];
        for _round in 0..3 {
            let mut a = [0.0f64; 36];
            let mut b = [0.0f64; 6];
            for (s, k) in samples.iter().zip(&keep) {
                if !k {
                    continue;
                }
                let f = [1.0, s.0, s.1, s.0 * s.0, s.0 * s.1, s.1 * s.1];
                for r in 0..6 {
                    b[r] += f[r] * s.2;
                    for c in 0..6 {
                        a[r * 6 + c] += f[r] * f[c];
                    }
                }
            }
            let Some(c) = crate::geometry::solve(&mut a, &mut b, 6) else {
                break;
            };
            coef.copy_from_slice(&c);
            let bg = Background {
                coefficients: coef,
                samples: 0,
                variation: 0.0,
            };
            let mut res: Vec<f64> = samples.iter().map(|s| s.2 - bg.eval(s.0, s.1)).collect();
            let mut abs: Vec<f64> = res.iter().map(|r| r.abs()).collect();
            abs.sort_by(f64::total_cmp);
            let mad = abs[abs.len() / 2].max(1e-6) * 1.4826;
            used = 0;
            for (k, r) in keep.iter_mut().zip(res.iter_mut()) {
                *k = r.abs() < 3.0 * mad;
                used += *k as usize;
            }
            if used < 30 {
                break;
            }
        }
    }
    (coef, used)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn otsu_splits_two_levels_in_the_middle() {
        let v: Vec<f32> = (0..1000)
            .map(|k| if k % 3 == 0 { 0.1 } else { 0.9 })
            .collect();
        let (t, m0, m1) = otsu(v.iter().copied());
        assert!((t - 0.5).abs() < 0.01, "threshold {t}");
        assert!((m0 - 0.1).abs() < 1e-6 && (m1 - 0.9).abs() < 1e-6);
        let (t, _, _) = otsu([0.3f32; 10].into_iter());
        assert_eq!(t, 0.3);
    }

    #[test]
    fn flattening_removes_a_quadratic_light() {
        let (w, h) = (120, 90);
        let light = |i: usize, j: usize| {
            let (u, v) = (i as f64 / w as f64 - 0.5, j as f64 / h as f64 - 0.5);
            0.8 * (1.0 - 0.4 * u + 0.2 * v - 0.5 * (u * u + v * v))
        };
        let data: Vec<f32> = (0..w * h)
            .map(|k| {
                let (i, j) = (k % w, k / w);
                let dark = (i as f64 - 60.0).hypot(j as f64 - 45.0) < 20.0;
                (light(i, j) * if dark { 0.05 } else { 1.0 }) as f32
            })
            .collect();
        let (flat, bg) = flatten(&data, w, h);
        assert!(bg.variation > 0.3);
        for (k, &f) in flat.iter().enumerate() {
            let (i, j) = (k % w, k / w);
            let want = if (i as f64 - 60.0).hypot(j as f64 - 45.0) < 20.0 {
                0.05
            } else {
                1.0
            };
            assert!((f as f64 - want).abs() < 1e-3, "({i},{j}): {f} vs {want}");
        }
    }
}
