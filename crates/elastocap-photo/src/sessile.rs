//! A sessile drop on a plane: the Young–Laplace profile from its apex
//! fitted to the drop's edge points (apex, b0, beta, tilt free) and cut at
//! the baseline the image gives (the substrate line or the mirror plane).
//! The contact radius is free — where the profile meets the baseline —
//! and no Young's law is assumed: the apparent contact angle is the fitted
//! profile's angle there. The surface tension is reported only where
//! gravity deforms the drop enough to determine it.

use elastocap_image::{Branch, Outline, Point};

use crate::error::PhotoError;
use crate::lm::Bounds;
use crate::pendant::common;
use crate::profile::{Node, Side};
use crate::residuals::{Cut, Model};
use crate::result::Estimate;
use crate::settings::PhotoSettings;
use crate::shape_fit::{delta_se, density, fit, inflation, ShapeFit};
use crate::start::scan;
use crate::DropFit;

/// The shape parameters tried by the cold start.
pub const START_BETAS: [f64; 10] = [0.0, 0.05, 0.15, 0.3, 0.6, 1.2, 2.5, 5.0, 10.0, 20.0];

/// Bounds: b0 >= 3 px, 0 <= beta <= 1000, |tilt| <= 0.35 rad.
pub const BOUNDS: Bounds = [
    (f64::NEG_INFINITY, f64::INFINITY),
    (f64::NEG_INFINITY, f64::INFINITY),
    (3.0, 1e6),
    (0.0, 1e3),
    (-0.35, 0.35),
];

/// Fit a sessile drop's outline (`guess`: the unknowns of a previous frame).
pub fn fit_sessile(
    outline: &Outline,
    settings: &PhotoSettings,
    guess: Option<&[f64]>,
) -> Result<DropFit, PhotoError> {
    let image = outline.image.clone();
    let failed = |reason: String| PhotoError::FitFailed {
        image: image.clone(),
        reason,
    };
    let baseline = outline
        .baseline
        .ok_or_else(|| failed("a sessile drop without a baseline".into()))?;
    let cut = Cut::Baseline(baseline.line);
    let size = drop_size(outline, &baseline);
    if size < settings.min_drop_px {
        return Err(PhotoError::TooSmall {
            image,
            size_px: size,
            min_px: settings.min_drop_px,
        });
    }
    let model = Model {
        side: Side::Sessile,
        points: outline.drop_points().map(|p| p.point()).collect(),
        cut,
    };
    let tilt = outline.tilt_deg.to_radians();
    let x0 = match guess {
        Some(g) => g.to_vec(),
        None => {
            let b0 = outline
                .apex_radius_px()
                .unwrap_or(0.5 * (baseline.contact_right - baseline.contact_left).norm());
            scan(&model, outline.apex, tilt, b0, &START_BETAS)
        }
    };
    let f = fit(
        &model,
        &x0,
        &BOUNDS,
        outline.stats.correlation_length_px,
        settings.max_iterations,
    )
    .map_err(&failed)?;
    let b0 = f.x[2];
    let ab = AtBaseline {
        f: &f,
        baseline,
        cut,
        mid: pivot(&baseline),
        cov: baseline_cov(outline, &f),
    };
    let node = ab
        .at(&f.x, [0.0, 0.0])
        .ok_or_else(|| failed("the fitted profile closes before it reaches the baseline".into()))?;
    let se = |g: &dyn Fn(&Node, &[f64]) -> f64| ab.se(g);
    let mut r = common(outline, &f, settings);
    r.kind = Some("sessile".into());
    r.reference_tilt_deg = Some(outline.tilt_deg);
    let theta = node.phi.to_degrees();
    let theta_se = se(&|n, _| n.phi.to_degrees());
    r.contact_angle_deg = Some(Estimate::new(theta, theta_se));
    let rc = node.x * b0;
    let rc_se = se(&|n, x| n.x * x[2]);
    r.contact_radius_px = Some(Estimate::new(rc, rc_se));
    let mut notes = Vec::new();
    if let Some(s) = outline.scale {
        let ppm = s.px_per_mm;
        let rel = s.std_error / ppm;
        r.contact_radius_mm = Some(Estimate::new(rc / ppm, rc / ppm * (rc_se / rc).hypot(rel)));
        let v_px = node.volume * b0.powi(3);
        let a_px = node.area * b0 * b0;
        let v_se = se(&|n, x| n.volume * x[2].powi(3));
        let a_se = se(&|n, x| n.area * x[2] * x[2]);
        let v = v_px / ppm.powi(3);
        let a = a_px / (ppm * ppm);
        r.volume_ul = Some(Estimate::new(v, v * (v_se / v_px).hypot(3.0 * rel)));
        r.area_mm2 = Some(Estimate::new(a, a * (a_se / a_px).hypot(2.0 * rel)));
        if let Some(w) = settings.weight_density() {
            match surface_tension(&f, w, ppm, rel, settings) {
                Ok(gamma) => r.surface_tension_mn_m = Some(gamma),
                Err(note) => notes.push(note),
            }
        }
    } else {
        notes.push(
            "no scale (--px-per-mm or a needle): volume, area and surface tension need it".into(),
        );
    }
    if !notes.is_empty() {
        r.message = Some(notes.join("; "));
    }
    Ok(DropFit {
        result: r,
        x: f.x.clone(),
        fit: f,
    })
}

/// The quantities at the baseline, as functions of the unknowns and of
/// the baseline's offset (px, along its normal) and turn (rad) about
/// the contacts' midpoint: the profile fit does not depend on the
/// baseline, so the two uncertainties add.
struct AtBaseline<'a> {
    f: &'a ShapeFit,
    baseline: elastocap_image::Baseline,
    /// The cut at the baseline as found.
    cut: Cut,
    /// The pivot of the baseline's turn.
    mid: Point,
    /// The baseline's covariance in (offset, turn), when known.
    cov: Option<[[f64; 2]; 2]>,
}

impl AtBaseline<'_> {
    /// The baseline moved by `q` = (offset, turn).
    fn moved(&self, q: [f64; 2]) -> Cut {
        if q == [0.0, 0.0] {
            return self.cut;
        }
        let (d, n) = (self.baseline.line.dir, self.baseline.line.dir.perp());
        let (sa, ca) = q[1].sin_cos();
        Cut::Baseline(elastocap_image::Line {
            point: self.mid + n.scale(q[0]),
            dir: d.scale(ca) + n.scale(sa),
        })
    }

    /// The profile of unknowns `x` where it meets the baseline moved by `q`.
    fn at(&self, x: &[f64], q: [f64; 2]) -> Option<Node> {
        let p = self.f.model.profile(x)?;
        p.at_height(self.moved(q).height_px(x) / x[2])
    }

    /// Delta-method standard error of g over the unknowns and the baseline.
    fn se(&self, g: &dyn Fn(&Node, &[f64]) -> f64) -> f64 {
        let f = self.f;
        let h_fd = [1e-3, 1e-3, 1e-5 * f.x[2], 1e-6, 1e-6];
        let fit_se = delta_se(&f.cov, &f.x, &h_fd, |x| {
            self.at(x, [0.0, 0.0]).map(|n| g(&n, x))
        })
        .unwrap_or(f64::NAN);
        let Some(c) = self.cov else {
            return fit_se;
        };
        let hq = [1e-3, 1e-6];
        let mut grad = [0.0; 2];
        for k in 0..2 {
            let (mut qp, mut qm) = ([0.0; 2], [0.0; 2]);
            qp[k] = hq[k];
            qm[k] = -hq[k];
            match (self.at(&f.x, qp), self.at(&f.x, qm)) {
                (Some(a), Some(b)) => grad[k] = (g(&a, &f.x) - g(&b, &f.x)) / (2.0 * hq[k]),
                _ => return f64::NAN,
            }
        }
        let v = grad[0] * grad[0] * c[0][0]
            + 2.0 * grad[0] * grad[1] * c[0][1]
            + grad[1] * grad[1] * c[1][1];
        (fit_se * fit_se + v.max(0.0)).sqrt()
    }
}

/// The drop's size, px: the larger of its contacts' distance and its height
/// over the baseline.
fn drop_size(outline: &Outline, baseline: &elastocap_image::Baseline) -> f64 {
    (baseline.contact_right - baseline.contact_left).norm().max(
        outline
            .drop_points()
            .map(|p| baseline.line.offset(p.point()).abs())
            .fold(0.0, f64::max),
    )
}

/// The surface tension, mN/m, gamma = w b0^2 / beta (`w`: the weight
/// density, `ppm` the scale and `rel` its relative error), or why gravity
/// does not determine it.
fn surface_tension(
    f: &ShapeFit,
    w: f64,
    ppm: f64,
    rel: f64,
    settings: &PhotoSettings,
) -> Result<Estimate, String> {
    let (b0, beta) = (f.x[2], f.x[3]);
    let b0_m = b0 / ppm * 1e-3;
    let (vb, vbeta, cbb) = (f.cov[(2, 2)], f.cov[(3, 3)], f.cov[(2, 3)]);
    let rel2 =
        4.0 * vb / (b0 * b0) + vbeta / (beta * beta) - 4.0 * cbb / (b0 * beta) + 4.0 * rel * rel;
    let rel_err = rel2.max(0.0).sqrt();
    if beta > 0.0 && rel_err <= settings.max_sessile_gamma_error {
        let gamma = w * b0_m * b0_m / beta * 1e3;
        Ok(Estimate::new(gamma, gamma * rel_err))
    } else {
        Err(format!(
            "surface tension not determined: Bond = {beta:.3} +- {:.3} leaves it to more than {:.0}%; \
             gravity must flatten the drop more (Bond >= ~0.5: a larger drop)",
            f.cov[(3, 3)].max(0.0).sqrt(),
            100.0 * settings.max_sessile_gamma_error
        ))
    }
}

/// The baseline's point between the contacts (the contacts' midpoint
/// projected onto it): the pivot of its turn.
fn pivot(b: &elastocap_image::Baseline) -> Point {
    let m = (b.contact_left + b.contact_right).scale(0.5);
    b.line.point + b.line.dir.scale((m - b.line.point).dot(b.line.dir))
}

/// The baseline's covariance in (offset px along its normal, turn rad
/// about the contacts' midpoint). A substrate line: the line fit to the
/// substrate's edge points beside the drop. A mirror plane: the plane
/// across which the mirror image's points fall on the fitted profile
/// (their orthogonal distances, linearised in the two). Both scaled by
/// the residual noise and inflated for the points' correlation along the
/// edge, as the drop's fit is. None when too few points show it.
pub fn baseline_cov(outline: &Outline, f: &ShapeFit) -> Option<[[f64; 2]; 2]> {
    let b = outline.baseline?;
    let mid = pivot(&b);
    let (d, n) = (b.line.dir, b.line.dir.perp());
    let branch = if b.substrate {
        Branch::Substrate
    } else {
        Branch::Mirror
    };
    let pts: Vec<Point> = outline.branch(branch).map(|p| p.point()).collect();
    if pts.len() < 10 {
        return None;
    }
    // residuals r(q) and their Jacobian in q = (offset, turn) at q = 0
    let (r, jac): (Vec<f64>, Vec<[f64; 2]>) = if b.substrate {
        pts.iter()
            .map(|&p| {
                let q = p - mid;
                (q.dot(n) - (b.line.point - mid).dot(n), [-1.0, -q.dot(d)])
            })
            .unzip()
    } else {
        mirror_residuals(&pts, mid, d, n, f)?
    };
    // the mirror image's points that fall on the drop (not those beyond
    // its seen outline, nor outliers): within 5 robust sd
    let mut abs: Vec<f64> = r.iter().map(|v| v.abs()).collect();
    abs.sort_by(f64::total_cmp);
    let limit = (5.0 * 1.4826 * abs[abs.len() / 2]).max(0.05);
    let keep: Vec<usize> = (0..r.len()).filter(|&i| r[i].abs() <= limit).collect();
    if keep.len() < 10 {
        return None;
    }
    let (mut a, mut g) = ([[0.0; 2]; 2], [0.0; 2]);
    for &i in &keep {
        for u in 0..2 {
            g[u] += jac[i][u] * r[i];
            for v in 0..2 {
                a[u][v] += jac[i][u] * jac[i][v];
            }
        }
    }
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    if !(det > 0.0) {
        return None;
    }
    let inv = [
        [a[1][1] / det, -a[0][1] / det],
        [-a[1][0] / det, a[0][0] / det],
    ];
    // residuals about the best (h, turn): r - J dq
    let dq = [
        -(inv[0][0] * g[0] + inv[0][1] * g[1]),
        -(inv[1][0] * g[0] + inv[1][1] * g[1]),
    ];
    let ss: f64 = keep
        .iter()
        .map(|&i| (r[i] + jac[i][0] * dq[0] + jac[i][1] * dq[1]).powi(2))
        .sum();
    let s2 = ss / (keep.len() - 2) as f64;
    let kept: Vec<Point> = keep.iter().map(|&i| pts[i]).collect();
    let rk: Vec<f64> = keep
        .iter()
        .map(|&i| r[i] + jac[i][0] * dq[0] + jac[i][1] * dq[1])
        .collect();
    let max_lag = (4.0 * outline.stats.correlation_length_px * density(&kept))
        .ceil()
        .max(1.0) as usize;
    let c = s2 * inflation(&kept, &rk, max_lag);
    Some([
        [c * inv[0][0], c * inv[0][1]],
        [c * inv[1][0], c * inv[1][1]],
    ])
}

/// The residuals of the mirror image's points reflected across the plane
/// moved by q = (offset, turn) and their Jacobian in q at q = 0 (central
/// differences); `mid` the pivot, `d` and `n` the plane's direction and normal.
fn mirror_residuals(
    pts: &[Point],
    mid: Point,
    d: Point,
    n: Point,
    f: &ShapeFit,
) -> Option<(Vec<f64>, Vec<[f64; 2]>)> {
    let reflect = |q: [f64; 2]| -> Vec<Point> {
        let (sa, ca) = q[1].sin_cos();
        let dir = d.scale(ca) + n.scale(sa);
        let nn = dir.perp();
        let o = mid + n.scale(q[0]);
        pts.iter()
            .map(|&p| p - nn.scale(2.0 * (p - o).dot(nn)))
            .collect()
    };
    let resid = |q: [f64; 2]| -> Option<Vec<f64>> {
        let m = Model {
            points: reflect(q),
            ..f.model.clone()
        };
        Some(m.evaluate(&f.x, false)?.r)
    };
    let r0 = resid([0.0, 0.0])?;
    let h = [1e-3, 1e-6];
    let mut cols = Vec::new();
    for k in 0..2 {
        let (mut qp, mut qm) = ([0.0; 2], [0.0; 2]);
        qp[k] = h[k];
        qm[k] = -h[k];
        let (a, c) = (resid(qp)?, resid(qm)?);
        cols.push(
            a.iter()
                .zip(&c)
                .map(|(a, c)| (a - c) / (2.0 * h[k]))
                .collect::<Vec<f64>>(),
        );
    }
    Some((
        r0.clone(),
        (0..r0.len()).map(|i| [cols[0][i], cols[1][i]]).collect(),
    ))
}
