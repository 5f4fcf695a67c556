//! Frames from files: the same image twice gives the same bits, a warm
//! start gives the cold fit's bits, an ROI holding the drop does not change
//! the result, bad frames are rows with their reasons, refusals where the
//! image cannot determine the surface tension, and the standard errors'
//! coverage over seeded trials.

#[path = "../../elastocap-image/tests/support/mod.rs"]
mod support;

use std::path::PathBuf;

use elastocap_image::{find_outline, OutlineSettings, Roi};
use elastocap_photo::{
    fit_outline, fit_paths, BatchSettings, FrameResult, PhotoError, PhotoSettings,
};
use support::render::{render_membrane, render_pendant, Look, Place, Rendered};

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("elastocap-photo-frames-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn png(r: &Rendered, name: &str) -> PathBuf {
    let p = dir().join(name);
    let (w, h) = (r.frame.width() as u32, r.frame.height() as u32);
    let v8: Vec<u8> = r
        .values
        .iter()
        .map(|&v| (v * 255.0).round() as u8)
        .collect();
    image::GrayImage::from_raw(w, h, v8)
        .unwrap()
        .save(&p)
        .unwrap();
    p
}

fn pendant(bond: f64, rn: f64, b: f64, tilt: f64, dx: f64, seed: u64) -> Rendered {
    let place = Place {
        apex: (320.3 + dx, 600.6 - 0.7 * dx),
        b_px: b,
        tilt_deg: tilt,
    };
    render_pendant(bond, rn, place, &Look::real(640, 720, 1.5, seed), "p.png")
}

fn settings() -> BatchSettings {
    BatchSettings {
        outline: OutlineSettings {
            needle_diameter_mm: Some(1.0),
            ..Default::default()
        },
        photo: PhotoSettings {
            density_kg_m3: Some(1000.0),
            ..Default::default()
        },
        ..Default::default()
    }
}

/// The row without its timings, frame number and iteration count (the
/// only fields a start may change).
fn untimed(r: &FrameResult) -> String {
    let mut r = r.clone();
    r.iterations = None;
    r.fit_ms = 0.0;
    r.frame_ms = 0.0;
    r.frame = 0;
    r.last_before_fold = None;
    serde_json::to_string(&r).unwrap()
}

#[test]
fn the_same_image_twice_and_a_warm_start_give_the_cold_bits() {
    let a = png(&pendant(0.27, 0.6, 150.0, 0.4, 0.0, 21), "a.png");
    let b = png(&pendant(0.33, 0.6, 150.0, -0.9, 3.3, 22), "b.png");
    let s = settings();
    let cold = fit_paths(std::slice::from_ref(&b), 0, &s, |_| {});
    let batch = fit_paths(&[a.clone(), b.clone(), b.clone()], 0, &s, |_| {});
    assert_eq!(cold[0].status, "converged", "{:?}", cold[0].message);
    assert_eq!(batch[0].status, "converged");
    // b after a (warm from a), b after b (warm from itself), b cold: the same bits
    assert_eq!(untimed(&batch[1]), untimed(&cold[0]));
    assert_eq!(untimed(&batch[2]), untimed(&cold[0]));
    // and the reverse order
    let rev = fit_paths(&[b.clone(), a.clone()], 0, &s, |_| {});
    let cold_a = fit_paths(&[a], 0, &s, |_| {});
    assert_eq!(untimed(&rev[1]), untimed(&cold_a[0]));
}

#[test]
fn threads_give_the_rows_of_one_thread_in_frame_order() {
    let a = png(&pendant(0.27, 0.6, 150.0, 0.4, 0.0, 23), "ta.png");
    let b = png(&pendant(0.33, 0.6, 150.0, -0.9, 3.3, 24), "tb.png");
    let missing = dir().join("t-missing.png");
    // two windows of two chunks on 2 threads (CHUNK = 4): a chunk's first frame cold
    let paths = [&a, &b, &missing, &b, &a, &a, &b, &a, &b, &b]
        .map(|p| p.to_path_buf())
        .to_vec();
    let one = settings();
    let two = BatchSettings {
        threads: 2,
        ..settings()
    };
    let serial = fit_paths(&paths, 5, &one, |_| {});
    let mut seen = Vec::new();
    let parallel = fit_paths(&paths, 5, &two, |r| seen.push(r.frame));
    assert_eq!(seen, (5..15).collect::<Vec<_>>(), "rows in frame order");
    assert_eq!(serial.len(), parallel.len());
    for (s, p) in serial.iter().zip(&parallel) {
        assert_eq!(untimed(s), untimed(p));
        assert_eq!((s.frame, s.last_before_fold), (p.frame, p.last_before_fold));
    }
    assert_eq!(parallel[2].status, "failed");
    assert_eq!(
        parallel.iter().filter(|r| r.status == "converged").count(),
        9
    );
}

#[test]
fn an_roi_holding_the_drop_does_not_change_the_result() {
    let r = pendant(0.3, 0.55, 150.0, 0.6, 1.1, 31);
    let s = settings();
    let full = fit_outline(&find_outline(&r.frame, &s.outline).unwrap(), &s.photo, None).unwrap();
    let roi = OutlineSettings {
        roi: Some(Roi {
            x: 100,
            y: 0,
            w: 450,
            h: 700,
        }),
        ..s.outline.clone()
    };
    let cut = fit_outline(&find_outline(&r.frame, &roi).unwrap(), &s.photo, None).unwrap();
    let (g0, g1) = (
        full.result.surface_tension_mn_m.unwrap(),
        cut.result.surface_tension_mn_m.unwrap(),
    );
    eprintln!("full {g0:?} roi {g1:?}");
    assert!(
        (g0.value - g1.value).abs() < 0.05 * g0.std_error,
        "{g0:?} {g1:?}"
    );
}

#[test]
fn bad_frames_are_rows_with_their_reasons_and_the_batch_goes_on() {
    let d = dir();
    let missing = d.join("missing.png");
    let folder = d.join("folder.png");
    std::fs::create_dir_all(&folder).unwrap();
    let corrupt = d.join("corrupt.png");
    std::fs::write(&corrupt, b"\x89PNG\r\n\x1a\nnot really a png at all").unwrap();
    let one = d.join("one.png");
    image::GrayImage::from_raw(1, 1, vec![200])
        .unwrap()
        .save(&one)
        .unwrap();
    let blank = d.join("blank.png");
    image::GrayImage::from_raw(200, 200, vec![220; 40000])
        .unwrap()
        .save(&blank)
        .unwrap();
    let good = png(&pendant(0.3, 0.55, 150.0, 0.0, 0.0, 41), "good.png");
    let paths = [missing, folder, corrupt, one, blank, good];
    let rows = fit_paths(&paths, 0, &settings(), |_| {});
    for (r, p) in rows.iter().zip(&paths).take(5) {
        let m = r.message.as_deref().unwrap();
        eprintln!("{}: {} {m}", p.display(), r.status);
        assert_eq!(r.status, "failed");
        assert!(m.starts_with(&p.display().to_string()), "{m}");
        assert!(!m.contains('\n'));
        assert!(r.surface_tension_mn_m.is_none());
    }
    assert_eq!(rows[5].status, "converged");
}

#[test]
fn refusals_where_the_image_cannot_determine_the_surface_tension() {
    let s = settings();
    // a drop of 60 px
    let small = pendant(0.3, 0.55, 25.0, 0.0, 0.0, 51);
    let o = find_outline(&small.frame, &s.outline).unwrap();
    let e = fit_outline(&o, &s.photo, None).unwrap_err();
    eprintln!("{e}");
    assert!(matches!(e, PhotoError::TooSmall { .. }), "{e:?}");
    // a nearly spherical drop on a wide needle: Wo < 0.1
    let round = pendant(0.01, 0.9, 150.0, 0.0, 0.0, 52);
    let o = find_outline(&round.frame, &s.outline).unwrap();
    match fit_outline(&o, &s.photo, None) {
        Err(e) => {
            eprintln!("{e}");
            assert!(matches!(e, PhotoError::TooRound { .. }), "{e:?}");
        }
        Ok(f) => panic!("a round drop gave {:?}", f.result.surface_tension_mn_m),
    }
    // a drop on a membrane: the membrane form is not built
    let m = render_membrane(
        0.4,
        80.0,
        Place {
            apex: (320.4, 150.7),
            b_px: 120.0,
            tilt_deg: 0.0,
        },
        8.0,
        0.15,
        &Look::real(640, 480, 1.5, 53),
        "membrane.png",
    );
    let o = find_outline(&m.frame, &OutlineSettings::default()).unwrap();
    let e = fit_outline(&o, &s.photo, None).unwrap_err();
    assert!(matches!(e, PhotoError::MembraneNotBuilt { .. }), "{e:?}");
}

/// Fraction of trials with the truth within 1 and 2 standard errors.
fn coverage(trials: u64, first_seed: u64) -> (f64, f64, Vec<f64>) {
    let s = settings();
    let mut z = Vec::new();
    for t in 0..trials {
        let seed = first_seed + t;
        let u = |k: u64| ((seed * 2654435761 + k * 40503) % 1000) as f64 / 1000.0;
        let (bond, b, tilt, dx) = (
            0.26 + 0.1 * u(1),
            140.0 + 20.0 * u(2),
            4.0 * u(3) - 2.0,
            3.0 * u(4),
        );
        let r = pendant(bond, 0.6, b, tilt, dx, seed);
        let o = find_outline(&r.frame, &s.outline).unwrap();
        let f = fit_outline(&o, &s.photo, None).unwrap();
        let g = f.result.surface_tension_mn_m.unwrap();
        let st = PhotoSettings::default();
        let b_m = b / r.needle_diameter_px * 1e-3;
        let truth = (1000.0 - st.outer_density_kg_m3) * st.gravity_m_s2 * b_m * b_m / bond * 1e3;
        z.push((g.value - truth) / g.std_error);
    }
    let n = z.len() as f64;
    let c1 = z.iter().filter(|v| v.abs() <= 1.0).count() as f64 / n;
    let c2 = z.iter().filter(|v| v.abs() <= 2.0).count() as f64 / n;
    (c1, c2, z)
}

#[test]
fn standard_errors_hold_fast() {
    let (c1, c2, z) = coverage(12, 100);
    eprintln!("coverage: {c1:.2} within 1 se, {c2:.2} within 2 se; z {z:.2?}");
    assert!(c1 >= 0.4, "{c1}");
    assert!(c2 >= 0.8, "{c2}");
}

/// The full study: `cargo test --release -p elastocap-photo --test frames -- --ignored --nocapture`.
#[test]
#[ignore]
fn standard_errors_hold_full_study() {
    let (c1, c2, z) = coverage(120, 1000);
    let mean = z.iter().sum::<f64>() / z.len() as f64;
    let sd = (z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (z.len() - 1) as f64).sqrt();
    eprintln!(
        "coverage over {}: {c1:.3} within 1 se, {c2:.3} within 2 se; z mean {mean:.3}, sd {sd:.3}",
        z.len()
    );
    assert!((0.6..=0.76).contains(&c1), "{c1}");
    assert!(c2 >= 0.95, "{c2}");
}

#[test]
fn a_growing_drop_marks_the_last_frame_before_the_fold() {
    // one needle (radius 60 px), one liquid (capillary length 180 px): the
    // pinned family's members b -> (beta = (b / l)^2, r_n / b) up to the fold
    let (rn_px, l_px, tip_y): (f64, f64, f64) = (60.0, 180.0, 40.0);
    let mut family = Vec::new();
    let mut b = 1.02 * rn_px;
    while let Some(v) = elastocap_photo::fold::member_volume((b / l_px).powi(2), rn_px / l_px) {
        if family.last().is_some_and(|&(_, w)| v < w) {
            break;
        }
        family.push((b, v));
        b += 0.5;
    }
    let top = family.len() - 1;
    let bs = [
        family[top / 2].0,
        family[3 * top / 4].0,
        family[top - 2].0,
        family[top / 2].0,
    ];
    let mut paths = Vec::new();
    for (k, &b) in bs.iter().enumerate() {
        let (beta, rn) = ((b / l_px).powi(2), rn_px / b);
        let zc = support::young_laplace::pendant(beta, rn, 1e-3)
            .pts
            .last()
            .unwrap()
            .1;
        let place = Place {
            apex: (320.3, tip_y + zc * b),
            b_px: b,
            tilt_deg: 0.3,
        };
        let r = render_pendant(
            beta,
            rn,
            place,
            &Look::real(640, 720, 1.5, 60 + k as u64),
            "g",
        );
        paths.push(png(&r, &format!("grow{k}.png")));
    }
    let rows = fit_paths(&paths, 0, &settings(), |_| {});
    let marks: Vec<Option<bool>> = rows.iter().map(|r| r.last_before_fold).collect();
    for r in &rows {
        eprintln!(
            "{}: V {:?} fold {:?} Wo {:?} {:?}",
            r.image, r.volume_ul, r.fold_volume_ul, r.worthington, r.last_before_fold
        );
    }
    assert_eq!(marks, [Some(false), Some(false), Some(true), Some(false)]);
    // the fold volume is the family's largest: the frame near it holds less, but > 90% of it
    let (v, vf) = (
        rows[2].volume_ul.unwrap().value,
        rows[2].fold_volume_ul.unwrap(),
    );
    assert!(v < vf && v > 0.9 * vf, "{v} {vf}");
}
