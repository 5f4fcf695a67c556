//! A pendant drop hanging from a needle: the Young–Laplace profile from
//! its apex fitted to the drop's edge points (apex, b0, beta, tilt free),
//! the surface tension gamma = delta_rho g b0^2 / beta from the scale
//! (needle walls or a given px/mm), the volume and area below the needle
//! tip, the Bond and Worthington numbers, and the fold volume of the
//! needle.

use elastocap_image::{Needle, Outline};

use crate::error::PhotoError;
use crate::fold::fold_volume;
use crate::lm::Bounds;
use crate::profile::Side;
use crate::residuals::{Cut, Model};
use crate::result::{Estimate, FrameResult};
use crate::settings::PhotoSettings;
use crate::shape_fit::{delta_se, fit, ShapeFit};
use crate::start::scan;
use crate::DropFit;

/// The shape parameters tried by the cold start.
pub const START_BETAS: [f64; 12] = [
    0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.6, 0.8,
];

/// Bounds: b0 >= 3 px, 1e-3 <= beta <= 3, |tilt| <= 0.35 rad.
pub const BOUNDS: Bounds = [
    (f64::NEG_INFINITY, f64::INFINITY),
    (f64::NEG_INFINITY, f64::INFINITY),
    (3.0, 1e6),
    (1e-3, 3.0),
    (-0.35, 0.35),
];

/// The drop's extent (height from the apex to the tip, widest width), px.
pub fn extent(outline: &Outline, needle: &Needle) -> f64 {
    let h = (outline.apex - needle.tip).norm();
    let w = outline
        .drop_points()
        .map(|p| outline.axis.to_axis_frame(p.point()).0.abs())
        .fold(0.0, f64::max);
    h.max(2.0 * w)
}

/// Fit a pendant drop's outline (`guess`: the unknowns of a previous frame).
pub fn fit_pendant(
    outline: &Outline,
    settings: &PhotoSettings,
    guess: Option<&[f64]>,
) -> Result<DropFit, PhotoError> {
    let image = outline.image.clone();
    let needle = outline.needle.ok_or_else(|| PhotoError::FitFailed {
        image: image.clone(),
        reason: "a pendant drop without a needle".into(),
    })?;
    let size = extent(outline, &needle);
    if size < settings.min_drop_px {
        return Err(PhotoError::TooSmall {
            image,
            size_px: size,
            min_px: settings.min_drop_px,
        });
    }
    let scale = outline.scale.ok_or_else(|| PhotoError::NoScale {
        image: image.clone(),
        what: "the surface tension of a pendant drop",
    })?;
    let model = Model {
        side: Side::Pendant,
        points: outline.drop_points().map(|p| p.point()).collect(),
        cut: Cut::Tip(needle.tip),
    };
    let tilt = outline.tilt_deg.to_radians();
    let x0 = match guess {
        Some(g) => g.to_vec(),
        None => {
            let b0 = outline.apex_radius_px().unwrap_or(0.5 * needle.diameter_px);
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
    .map_err(|reason| PhotoError::FitFailed {
        image: image.clone(),
        reason,
    })?;
    let failed = |reason: String| PhotoError::FitFailed {
        image: image.clone(),
        reason,
    };
    let (b0, beta) = (f.x[2], f.x[3]);
    if beta <= BOUNDS[3].0 * 1.0001 || beta >= BOUNDS[3].1 * 0.9999 {
        return Err(failed(format!(
            "the shape parameter beta = {beta:.4} ended on its bound [{}, {}]: the outline is not a pendant drop's",
            BOUNDS[3].0, BOUNDS[3].1
        )));
    }
    // the volume and area below the needle tip, dimensionless
    let tip_z = |x: &[f64]| Cut::Tip(needle.tip).height_px(x) / x[2];
    let at_tip = |x: &[f64], p: &crate::profile::Profile| p.at_height(tip_z(x));
    let node = at_tip(&f.x, &f.eval.profile).ok_or_else(|| {
        failed("the fitted profile closes before it reaches the needle tip".into())
    })?;
    let dn = needle.diameter_px / b0;
    let wo = beta * node.volume / (std::f64::consts::PI * dn);
    let h_fd = [1e-3, 1e-3, 1e-5 * b0, 1e-6, 1e-6];
    let wo_of = |x: &[f64]| -> Option<f64> {
        let p = f.model.profile(x)?;
        let n = at_tip(x, &p)?;
        Some(x[3] * n.volume / (std::f64::consts::PI * needle.diameter_px / x[2]))
    };
    let wo_se = delta_se(&f.cov, &f.x, &h_fd, wo_of).unwrap_or(f64::NAN);
    if wo < settings.min_worthington {
        return Err(PhotoError::TooRound {
            image,
            worthington: wo,
            min: settings.min_worthington,
        });
    }
    let mut r = common(outline, &f, settings);
    r.kind = Some("pendant".into());
    r.reference_tilt_deg = Some(outline.tilt_deg);
    r.worthington = Some(Estimate::new(wo, wo_se));
    let ppm = scale.px_per_mm;
    let rel_scale = scale.std_error / ppm;
    // volume (uL = mm^3) and area (mm^2)
    let vol = |x: &[f64]| -> Option<f64> {
        let p = f.model.profile(x)?;
        Some(at_tip(x, &p)?.volume * x[2].powi(3))
    };
    let area = |x: &[f64]| -> Option<f64> {
        let p = f.model.profile(x)?;
        Some(at_tip(x, &p)?.area * x[2].powi(2))
    };
    let v_px = node.volume * b0.powi(3);
    let a_px = node.area * b0 * b0;
    let v_se = delta_se(&f.cov, &f.x, &h_fd, vol).unwrap_or(f64::NAN) / v_px;
    let a_se = delta_se(&f.cov, &f.x, &h_fd, area).unwrap_or(f64::NAN) / a_px;
    let v = v_px / ppm.powi(3);
    let a = a_px / (ppm * ppm);
    r.volume_ul = Some(Estimate::new(v, v * v_se.hypot(3.0 * rel_scale)));
    r.area_mm2 = Some(Estimate::new(a, a * a_se.hypot(2.0 * rel_scale)));
    let mut notes = Vec::new();
    if let Some(w) = settings.weight_density() {
        surface_tension(&mut r, &f, w, [ppm, rel_scale], &needle, settings);
    } else {
        notes.push("no --density: the surface tension needs the densities".to_string());
    }
    if wo < 0.3 {
        notes.push(format!(
            "weakly deformed drop (Wo = {wo:.2} < 0.3): the surface tension's error grows fast below Wo 0.3"
        ));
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

/// The surface tension (and, with `settings.fold`, the fold volume) into
/// `r`: `w` the weight density, `scale` the px per mm and its relative error.
fn surface_tension(
    r: &mut FrameResult,
    f: &ShapeFit,
    w: f64,
    scale: [f64; 2],
    needle: &Needle,
    settings: &PhotoSettings,
) {
    let [ppm, rel_scale] = scale;
    let (b0, beta) = (f.x[2], f.x[3]);
    // gamma = w b0^2 / beta, b0 in m
    let b0_m = b0 / ppm * 1e-3;
    let gamma = w * b0_m * b0_m / beta; // N/m
    let (vb, vbeta, cbb) = (f.cov[(2, 2)], f.cov[(3, 3)], f.cov[(2, 3)]);
    let rel2 = 4.0 * vb / (b0 * b0) + vbeta / (beta * beta) - 4.0 * cbb / (b0 * beta)
        + 4.0 * rel_scale * rel_scale;
    r.surface_tension_mn_m = Some(Estimate::new(
        gamma * 1e3,
        gamma * 1e3 * rel2.max(0.0).sqrt(),
    ));
    if settings.fold && gamma > 0.0 && w > 0.0 {
        let l = (gamma / w).sqrt(); // m
        let rn = 0.5 * needle.diameter_px / ppm * 1e-3 / l;
        r.fold_volume_ul = fold_volume(rn).map(|v| v * (l * 1e3).powi(3));
    }
}

/// The fields both kinds share.
pub(crate) fn common(outline: &Outline, f: &ShapeFit, settings: &PhotoSettings) -> FrameResult {
    let se = |k: usize| f.cov[(k, k)].max(0.0).sqrt();
    let (b0, beta) = (f.x[2], f.x[3]);
    let mut r = FrameResult {
        image: outline.image.clone(),
        status: "converged".into(),
        bond: Some(Estimate::new(beta, se(3))),
        apex_radius_px: Some(Estimate::new(b0, se(2))),
        apex_x_px: Some(Estimate::new(f.x[0], se(0))),
        apex_y_px: Some(Estimate::new(f.x[1], se(1))),
        tilt_deg: Some(Estimate::new(f.x[4].to_degrees(), se(4).to_degrees())),
        residual_rms_px: Some(f.residual_rms_px),
        points: Some(f.points),
        outliers: Some(f.outliers),
        correlation_inflation: Some(f.inflation),
        iterations: Some(f.iterations),
        density_kg_m3: settings.density_kg_m3,
        outer_density_kg_m3: settings.density_kg_m3.map(|_| settings.outer_density_kg_m3),
        gravity_m_s2: settings.density_kg_m3.map(|_| settings.gravity_m_s2),
        ..Default::default()
    };
    if let Some(s) = outline.scale {
        r.px_per_mm = Some(Estimate::new(s.px_per_mm, s.std_error));
        let rel = s.std_error / s.px_per_mm;
        let mm = b0 / s.px_per_mm;
        r.apex_radius_mm = Some(Estimate::new(mm, mm * (se(2) / b0).hypot(rel)));
    }
    r
}
