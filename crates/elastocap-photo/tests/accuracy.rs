//! Surface tension, volume and contact angle recovered from frames rendered
//! from independent Young–Laplace outlines (the image crate's test support:
//! its own RK4 in arclength at 0.01 px steps, exact area coverage, a
//! Gaussian PSF, an uneven background, a bright spot inside the drop,
//! noise, 8-bit quantisation, sub-pixel offsets and tilt).

#[path = "../../elastocap-image/tests/support/mod.rs"]
mod support;

use elastocap_image::{find_outline, OutlineSettings};
use elastocap_photo::{fit_outline, PhotoSettings};
use support::render::{render_pendant, render_sessile, Look, Place};

const RHO: f64 = 1000.0;

fn settings() -> PhotoSettings {
    PhotoSettings {
        density_kg_m3: Some(RHO),
        ..Default::default()
    }
}

/// The true surface tension (mN/m) of a rendered pendant drop with the
/// needle 1 mm wide.
fn gamma_true(bond: f64, b_px: f64, needle_px: f64) -> f64 {
    let s = PhotoSettings::default();
    let b_m = b_px / needle_px * 1e-3;
    (RHO - s.outer_density_kg_m3) * s.gravity_m_s2 * b_m * b_m / bond * 1e3
}

#[test]
fn pendant_surface_tension_within_0_1_percent() {
    let cases = [
        (0.30, 0.55, 150.0, 0.0, 1.5, 1u64),
        (0.34, 0.60, 160.0, 1.5, 1.0, 2),
        (0.25, 0.60, 150.0, -2.0, 2.0, 3),
        (0.28, 0.60, 170.0, 0.7, 1.2, 4),
    ];
    for (k, &(bond, rn, b, tilt, blur, seed)) in cases.iter().enumerate() {
        let place = Place {
            apex: (320.3 + 0.37 * k as f64, 600.6 - 0.21 * k as f64),
            b_px: b,
            tilt_deg: tilt,
        };
        let r = render_pendant(bond, rn, place, &Look::real(640, 720, blur, seed), "p.png");
        let o = find_outline(
            &r.frame,
            &OutlineSettings {
                needle_diameter_mm: Some(1.0),
                ..Default::default()
            },
        )
        .unwrap();
        let f = fit_outline(&o, &settings(), None).unwrap();
        let res = &f.result;
        let g = res.surface_tension_mn_m.unwrap();
        let truth = gamma_true(bond, b, r.needle_diameter_px);
        let rel = (g.value - truth) / truth;
        eprintln!(
            "pendant bond {bond} tilt {tilt} blur {blur}: gamma {:.4} +- {:.4} (true {truth:.4}, error {:.4}%, {:.2} se), Wo {:.3}, beta {:.5} (true {bond}), b0 {:.3} px (true {b}), tilt {:.4} (true {tilt}), rms {:.4} px, {} points, {} outliers, {} iterations, inflation {:.2}",
            g.value,
            g.std_error,
            100.0 * rel,
            (g.value - truth) / g.std_error,
            res.worthington.unwrap().value,
            res.bond.unwrap().value,
            res.apex_radius_px.unwrap().value,
            res.tilt_deg.unwrap().value,
            res.residual_rms_px.unwrap(),
            res.points.unwrap(),
            res.outliers.unwrap(),
            res.iterations.unwrap(),
            res.correlation_inflation.unwrap(),
        );
        assert!(res.worthington.unwrap().value >= 0.3);
        assert!(rel.abs() < 1e-3, "gamma error {rel}");
        // the volume below the needle tip, by the trapezoid rule on the dense truth
        let prof = support::young_laplace::pendant(bond, rn, 1e-4);
        let v_b3: f64 = prof
            .pts
            .windows(2)
            .map(|w| {
                std::f64::consts::PI * 0.5 * (w[0].0 * w[0].0 + w[1].0 * w[1].0) * (w[1].1 - w[0].1)
            })
            .sum();
        let v_true = v_b3 * (b / r.needle_diameter_px).powi(3);
        let v = res.volume_ul.unwrap();
        eprintln!(
            "  volume {:.5} +- {:.5} uL (true {v_true:.5}, error {:.4}%)",
            v.value,
            v.std_error,
            100.0 * (v.value - v_true) / v_true
        );
        assert!(((v.value - v_true) / v_true).abs() < 1e-3);
    }
}

#[test]
fn sessile_contact_angle_within_0_1_degree() {
    for (k, &(theta, tilt, mirror, seed)) in [
        (40.0, 0.0, false, 11u64),
        (70.0, 1.0, false, 12),
        (120.0, -1.5, false, 13),
        (65.0, 0.5, true, 14),
        (100.0, 0.0, true, 15),
        (140.0, -0.7, true, 16),
    ]
    .iter()
    .enumerate()
    {
        let place = Place {
            apex: (320.4 + 0.13 * k as f64, if mirror { 100.7 } else { 180.7 }),
            b_px: if mirror { 130.0 } else { 170.0 },
            tilt_deg: tilt,
        };
        let r = render_sessile(
            0.4,
            theta,
            place,
            &Look::real(640, 480, 1.5, seed),
            mirror.then_some(0.3),
            "s.png",
        );
        let o = find_outline(&r.frame, &OutlineSettings::default()).unwrap();
        let f = fit_outline(&o, &settings(), None).unwrap();
        let res = &f.result;
        let a = res.contact_angle_deg.unwrap();
        eprintln!(
            "sessile theta {theta} tilt {tilt} mirror {mirror}: angle {:.4} +- {:.4} (error {:.4} deg), beta {:.4} +- {:.4} (true 0.4), b0 {:.3} (true {}), rms {:.4}, {} points, {} outliers",
            a.value,
            a.std_error,
            a.value - theta,
            res.bond.unwrap().value,
            res.bond.unwrap().std_error,
            res.apex_radius_px.unwrap().value,
            place.b_px,
            res.residual_rms_px.unwrap(),
            res.points.unwrap(),
            res.outliers.unwrap()
        );
        assert!(
            (a.value - theta).abs() < 0.1,
            "angle error {}",
            a.value - theta
        );
    }
}
