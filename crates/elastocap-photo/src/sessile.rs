//! A sessile drop on a plane: the Young–Laplace profile from its apex
//! fitted to the drop's edge points (apex, b0, beta, tilt free) and cut at
//! the baseline the image gives (the substrate line or the mirror plane).
//! The contact radius is free — where the profile meets the baseline —
//! and no Young's law is assumed: the apparent contact angle is the fitted
//! profile's angle there. The surface tension is reported only where
//! gravity deforms the drop enough to determine it.

use elastocap_image::Outline;

use crate::error::PhotoError;
use crate::lm::Bounds;
use crate::pendant::common;
use crate::profile::Side;
use crate::residuals::{Cut, Model};
use crate::result::Estimate;
use crate::settings::PhotoSettings;
use crate::shape_fit::{delta_se, fit};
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
    let size = (baseline.contact_right - baseline.contact_left).norm().max(
        outline
            .drop_points()
            .map(|p| baseline.line.offset(p.point()).abs())
            .fold(0.0, f64::max),
    );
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
    let (b0, beta) = (f.x[2], f.x[3]);
    let at_base = |x: &[f64]| -> Option<crate::profile::Node> {
        let p = f.model.profile(x)?;
        p.at_height(cut.height_px(x) / x[2])
    };
    let node = at_base(&f.x)
        .ok_or_else(|| failed("the fitted profile closes before it reaches the baseline".into()))?;
    let h_fd = [1e-3, 1e-3, 1e-5 * b0, 1e-6, 1e-6];
    let mut r = common(outline, &f, settings);
    r.kind = Some("sessile".into());
    r.reference_tilt_deg = Some(outline.tilt_deg);
    let theta = node.phi.to_degrees();
    let theta_se = delta_se(&f.cov, &f.x, &h_fd, |x| {
        at_base(x).map(|n| n.phi.to_degrees())
    })
    .unwrap_or(f64::NAN);
    r.contact_angle_deg = Some(Estimate::new(theta, theta_se));
    let rc = node.x * b0;
    let rc_se =
        delta_se(&f.cov, &f.x, &h_fd, |x| at_base(x).map(|n| n.x * x[2])).unwrap_or(f64::NAN);
    r.contact_radius_px = Some(Estimate::new(rc, rc_se));
    let mut notes = Vec::new();
    if let Some(s) = outline.scale {
        let ppm = s.px_per_mm;
        let rel = s.std_error / ppm;
        r.contact_radius_mm = Some(Estimate::new(rc / ppm, rc / ppm * (rc_se / rc).hypot(rel)));
        let v_px = node.volume * b0.powi(3);
        let a_px = node.area * b0 * b0;
        let v_se = delta_se(&f.cov, &f.x, &h_fd, |x| {
            at_base(x).map(|n| n.volume * x[2].powi(3))
        })
        .unwrap_or(f64::NAN);
        let a_se = delta_se(&f.cov, &f.x, &h_fd, |x| {
            at_base(x).map(|n| n.area * x[2] * x[2])
        })
        .unwrap_or(f64::NAN);
        let v = v_px / ppm.powi(3);
        let a = a_px / (ppm * ppm);
        r.volume_ul = Some(Estimate::new(v, v * (v_se / v_px).hypot(3.0 * rel)));
        r.area_mm2 = Some(Estimate::new(a, a * (a_se / a_px).hypot(2.0 * rel)));
        if let Some(w) = settings.weight_density() {
            let b0_m = b0 / ppm * 1e-3;
            let (vb, vbeta, cbb) = (f.cov[(2, 2)], f.cov[(3, 3)], f.cov[(2, 3)]);
            let rel2 = 4.0 * vb / (b0 * b0) + vbeta / (beta * beta) - 4.0 * cbb / (b0 * beta)
                + 4.0 * rel * rel;
            let rel_err = rel2.max(0.0).sqrt();
            if beta > 0.0 && rel_err <= settings.max_sessile_gamma_error {
                let gamma = w * b0_m * b0_m / beta * 1e3;
                r.surface_tension_mn_m = Some(Estimate::new(gamma, gamma * rel_err));
            } else {
                notes.push(format!(
                    "surface tension not determined: Bond = {beta:.3} +- {:.3} leaves it to more than {:.0}%; \
                     gravity must flatten the drop more (Bond >= ~0.5: a larger drop)",
                    f.cov[(3, 3)].max(0.0).sqrt(),
                    100.0 * settings.max_sessile_gamma_error
                ));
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
