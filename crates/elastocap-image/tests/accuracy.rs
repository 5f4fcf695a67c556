//! Edge accuracy on frames rendered from independent Young–Laplace outlines:
//! the drop's sub-pixel points against the true outline (RMS in px), the
//! needle's diameter and direction (scale and tilt), the baseline.

mod support;

use elastocap_image::{find_outline, Branch, DropKind, Expect, Outline, OutlineSettings};
use support::render::{render_membrane, render_pendant, render_sessile, Look, Place, Rendered, Truth};

fn errors(o: &Outline, r: &Rendered) -> (f64, f64, usize) {
    let truth = Truth::new(&r.drop);
    let d: Vec<f64> = o.drop_points().map(|p| truth.distance((p.x, p.y))).collect();
    let rms = (d.iter().map(|v| v * v).sum::<f64>() / d.len() as f64).sqrt();
    let max = d.iter().copied().fold(0.0, f64::max);
    (rms, max, d.len())
}

fn report(tag: &str, o: &Outline, r: &Rendered) -> (f64, f64) {
    let (rms, max, n) = errors(o, r);
    eprintln!(
        "{tag}: {n} drop points, rms {rms:.4} px, max {max:.4} px, blur {:.2}, tilt {:.4} deg (true {:.4}), near corners {}, rejected {}",
        o.stats.blur_px, o.tilt_deg, r.place.tilt_deg, o.stats.near_corners, o.stats.rejected
    );
    (rms, max)
}

fn pendant_place(tilt: f64, dx: f64) -> Place {
    Place { apex: (320.3 + dx, 420.6), b_px: 150.0, tilt_deg: tilt }
}

#[test]
fn pendant_clean_edges_within_0_05_px() {
    for blur in [1.0, 1.5, 2.0] {
        let r = render_pendant(0.3, 0.55, pendant_place(0.0, 0.0), &Look::clean(640, 512, blur), "clean.png");
        let s = OutlineSettings { needle_diameter_mm: Some(1.0), ..Default::default() };
        let o = find_outline(&r.frame, &s).unwrap();
        assert_eq!(o.kind, DropKind::Pendant);
        let (rms, _) = report(&format!("pendant blur {blur}"), &o, &r);
        assert!(rms <= 0.05, "rms {rms}");
        let n = o.needle.unwrap();
        let derr = n.diameter_px - r.needle_diameter_px;
        eprintln!("  diameter {:.4} px (true {:.4}), error {derr:.4}", n.diameter_px, r.needle_diameter_px);
        assert!(derr.abs() < 0.05, "diameter error {derr}");
        assert!(o.tilt_deg.abs() < 0.01, "tilt {}", o.tilt_deg);
        let scale = o.scale.unwrap().px_per_mm;
        assert!((scale / r.needle_diameter_px - 1.0).abs() < 1e-3);
    }
}
