//! The per-frame figure: the photograph under the edge points and the
//! fitted profile (their colours on the drop's boundary in the PNG), the
//! residual panel, the fitted numbers in the key; a frame whose fit failed
//! still shows its outline and the reason.

#[path = "../../elastocap-image/tests/support/mod.rs"]
mod support;

use elastocap_image::{find_outline, OutlineSettings};
use elastocap_photo::figure::frame_figure;
use elastocap_photo::{fit_outline, FrameResult, PhotoSettings};
use elastocap_plot::check::decode_png;
use elastocap_plot::{render_png, render_svg};
use support::render::{render_pendant, render_sessile, Look, Place};

fn count(png: &elastocap_plot::check::RgbImage, c: [u8; 3]) -> usize {
    (0..png.height)
        .flat_map(|y| (0..png.width).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let p = png.pixel(x, y);
            (0..3).all(|k| (p[k] as i32 - c[k] as i32).abs() <= 40)
        })
        .count()
}

#[test]
fn a_pendant_frame_shows_photo_edges_fit_needle_and_numbers() {
    let r = render_pendant(
        0.3,
        0.6,
        Place {
            apex: (320.3, 600.6),
            b_px: 150.0,
            tilt_deg: 0.5,
        },
        &Look::real(640, 720, 1.5, 1),
        "pendant.png",
    );
    let o = find_outline(
        &r.frame,
        &OutlineSettings {
            needle_diameter_mm: Some(1.0),
            ..Default::default()
        },
    )
    .unwrap();
    let s = PhotoSettings {
        density_kg_m3: Some(1000.0),
        ..Default::default()
    };
    let f = fit_outline(&o, &s, None).unwrap();
    let fig = frame_figure(&r.frame, &o, Some(&f), &f.result);
    assert_eq!(fig.panels.len(), 2, "the photo and the residuals");
    let svg = render_svg(&fig).unwrap();
    for t in [
        "mN/m",
        "µL",
        "Wo",
        "needle walls",
        "fitted profile",
        "converged",
    ] {
        assert!(svg.contains(t), "the key lacks {t:?}");
    }
    let png = decode_png(&render_png(&fig, 200.0).unwrap()).unwrap();
    // the photograph: the drop's dark silhouette fills a good part
    assert!(png.dark_fraction(60) > 0.03, "{}", png.dark_fraction(60));
    // the fitted profile (blue) and edge points (orange) are drawn, in quantity
    let blue = count(&png, [0x00, 0x72, 0xB2]);
    let orange = count(&png, [0xE6, 0x9F, 0x00]);
    let green = count(&png, [0x00, 0x9E, 0x73]);
    assert!(
        blue > 500 && orange > 200 && green > 100,
        "{blue} {orange} {green}"
    );
    // the residual panel's points: every drop point (inliers + outliers)
    let n = o.drop_points().count();
    let res_pts = fig.panels[1]
        .curves
        .iter()
        .map(|c| c.points.len())
        .sum::<usize>();
    assert_eq!(res_pts, n);
    let rms = f.result.residual_rms_px.unwrap();
    let worst = fig.panels[1].curves[0]
        .points
        .iter()
        .fold(0.0f64, |m, p| m.max(p[1].abs()));
    assert!(worst < 10.0 * rms.max(0.05), "{worst} vs rms {rms}");
}

#[test]
fn a_sessile_frame_shows_the_baseline_and_a_failed_one_its_reason() {
    let r = render_sessile(
        0.4,
        70.0,
        Place {
            apex: (320.4, 180.7),
            b_px: 170.0,
            tilt_deg: 1.0,
        },
        &Look::real(640, 480, 1.5, 12),
        None,
        "sessile.png",
    );
    let o = find_outline(&r.frame, &OutlineSettings::default()).unwrap();
    let f = fit_outline(&o, &PhotoSettings::default(), None).unwrap();
    let fig = frame_figure(&r.frame, &o, Some(&f), &f.result);
    let svg = render_svg(&fig).unwrap();
    assert!(
        svg.contains("baseline") && svg.contains("°"),
        "no baseline or angle"
    );
    let png = decode_png(&render_png(&fig, 150.0).unwrap()).unwrap();
    assert!(
        count(&png, [0xCC, 0x79, 0xA7]) > 50,
        "the baseline is drawn"
    );
    // a refused frame: the outline, no fit, the reason in the key
    let row = FrameResult {
        image: "sessile.png".into(),
        status: "refused".into(),
        message: Some("the drop spans 12 px".into()),
        ..Default::default()
    };
    let fig = frame_figure(&r.frame, &o, None, &row);
    assert_eq!(fig.panels.len(), 1);
    assert!(render_svg(&fig).unwrap().contains("the drop spans 12 px"));
}
