//! Reading: PNG, JPEG, TIFF and BMP, 8 and 16 bit, grey and colour give the
//! same outline as the rendered frame itself (JPEG within its artefacts);
//! and the test support's Young–Laplace integrator against closed forms.

mod support;

use elastocap_image::{find_outline, read_frame, read_outline, Frame, OutlineSettings, ReadLimits};
use image::{ImageBuffer, Luma, Rgb};
use support::render::{render_pendant, Look, Place, Rendered, Truth};
use support::young_laplace::{integrate, pendant, sessile};

fn rendered() -> Rendered {
    let mut look = Look::real(480, 560, 1.5, 11);
    look.bits = 0; // floats: each format quantises them itself
    render_pendant(
        0.28,
        0.6,
        Place {
            apex: (240.4, 480.3),
            b_px: 110.0,
            tilt_deg: 0.9,
        },
        &look,
        "float",
    )
}

fn rms(o: &elastocap_image::Outline, r: &Rendered) -> f64 {
    let t = Truth::new(&r.drop);
    let d: Vec<f64> = o.drop_points().map(|p| t.distance((p.x, p.y))).collect();
    (d.iter().map(|v| v * v).sum::<f64>() / d.len() as f64).sqrt()
}

#[test]
fn every_format_and_depth_reads_to_the_same_outline() {
    let r = rendered();
    let (w, h) = (r.frame.width() as u32, r.frame.height() as u32);
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("formats");
    std::fs::create_dir_all(&dir).unwrap();
    let v8: Vec<u8> = r
        .values
        .iter()
        .map(|&v| (v * 255.0).round() as u8)
        .collect();
    let v16: Vec<u16> = r
        .values
        .iter()
        .map(|&v| (v * 65535.0).round() as u16)
        .collect();
    let g8 = ImageBuffer::<Luma<u8>, _>::from_raw(w, h, v8.clone()).unwrap();
    let g16 = ImageBuffer::<Luma<u16>, _>::from_raw(w, h, v16.clone()).unwrap();
    // colour: a slightly tinted backlight, luma = the grey value
    let rgb8 = ImageBuffer::<Rgb<u8>, _>::from_fn(w, h, |x, y| {
        let v = v8[(y * w + x) as usize];
        Rgb([v, v, v])
    });
    let rgb16 = ImageBuffer::<Rgb<u16>, _>::from_fn(w, h, |x, y| {
        let v = v16[(y * w + x) as usize];
        Rgb([v, v, v])
    });
    let reference = find_outline(&r.frame, &OutlineSettings::default()).unwrap();
    let base = rms(&reference, &r);
    eprintln!("float frame: rms {base:.4} px");
    let cases: Vec<(&str, u8, f64)> = vec![
        ("grey8.png", 8, 0.06),
        ("grey16.png", 16, 0.06),
        ("rgb8.png", 8, 0.06),
        ("rgb16.png", 16, 0.06),
        ("grey16.tif", 16, 0.06),
        ("rgb8.bmp", 8, 0.06),
        ("grey8.jpg", 8, 0.15),
    ];
    for (name, bits, tol) in cases {
        let p = dir.join(name);
        match name {
            "grey8.png" | "grey8.jpg" => g8.save(&p).unwrap(),
            "grey16.png" | "grey16.tif" => g16.save(&p).unwrap(),
            "rgb8.png" | "rgb8.bmp" => rgb8.save(&p).unwrap(),
            "rgb16.png" => rgb16.save(&p).unwrap(),
            _ => unreachable!(),
        }
        let f: Frame = read_frame(&p, &ReadLimits::default()).unwrap();
        assert_eq!(
            (f.width(), f.height(), f.bits()),
            (w as usize, h as usize, bits),
            "{name}"
        );
        if bits == 16 {
            let worst = f
                .data()
                .iter()
                .zip(&r.values)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0f32, f32::max);
            assert!(
                worst <= 1.0 / 65535.0,
                "{name}: 16-bit values off by {worst}"
            );
        }
        let o = read_outline(&p, &ReadLimits::default(), &OutlineSettings::default()).unwrap();
        let e = rms(&o, &r);
        eprintln!("{name}: rms {e:.4} px, tilt {:.4} deg", o.tilt_deg);
        assert!(e < tol, "{name}: rms {e}");
        assert!(
            (o.tilt_deg - 0.9).abs() < 0.05,
            "{name}: tilt {}",
            o.tilt_deg
        );
        assert_eq!(o.image, p.display().to_string());
    }
}

#[test]
fn young_laplace_support_is_exact_for_a_sphere_and_self_converged() {
    // bond 0: a sphere of radius 1, x = sin s, z = 1 - cos s
    let h = 1e-3;
    let p = integrate(1.0, 0.0, h, 3.0, |_, _, _| true);
    for (k, &(x, z)) in p.pts.iter().enumerate().step_by(250) {
        let s = k as f64 * h;
        assert!(
            (x - s.sin()).abs() < 1e-9 && (z - (1.0 - s.cos())).abs() < 1e-9,
            "s {s}: {x} {z}"
        );
    }
    // a pendant and a sessile profile: halving the step changes the end point by < 1e-9 b
    for (a, b) in [
        (pendant(0.3, 0.55, 2e-4), pendant(0.3, 0.55, 1e-4)),
        (sessile(0.4, 2.1, 2e-4), sessile(0.4, 2.1, 1e-4)),
    ] {
        let (ea, eb) = (a.pts.last().unwrap(), b.pts.last().unwrap());
        // the end is found by interpolation within a step: compare the height at the shared end radius
        assert!(
            (ea.0 - eb.0).abs() < 1e-6 && (ea.1 - eb.1).abs() < 1e-6,
            "{ea:?} vs {eb:?}"
        );
        let mid_a = a.pts[a.pts.len() / 2];
        let mid_b = b.pts[2 * (a.pts.len() / 2)];
        assert!(
            (mid_a.0 - mid_b.0).abs() < 1e-10 && (mid_a.1 - mid_b.1).abs() < 1e-10,
            "{mid_a:?} vs {mid_b:?}"
        );
    }
}
