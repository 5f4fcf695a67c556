//! Time the photograph fit on 1280 x 1024 pendant-drop frames, one core:
//! `cargo run --release -p elastocap-photo --example fit_speed [DIR]`
//! renders a growing drop (ten frames on one needle, the last a new drop
//! after detachment) as 8-bit PNGs into DIR (default: a temporary folder),
//! then times decoding + edges + fit of one frame cold and of every
//! frame in a batch (CPU time of this thread). Time a fresh process with
//! `time elastocap fit-image DIR/frame00.png --needle-diameter-mm 1 --density 1000`.

#[path = "../../elastocap-image/tests/support/mod.rs"]
mod support;

use std::path::PathBuf;
use std::time::Instant;

use elastocap_image::OutlineSettings;
use elastocap_photo::{fit_paths, BatchSettings, FrameResult, PhotoSettings};
use support::render::{render_pendant, Look, Place};
use support::young_laplace::pendant;

fn cpu_now(wall: Instant) -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| {
            s.split_whitespace()
                .next()
                .and_then(|v| v.parse::<f64>().ok())
        })
        .map_or_else(|| wall.elapsed().as_secs_f64(), |ns| ns * 1e-9)
}

fn main() {
    let dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("elastocap-photo-speed"));
    std::fs::create_dir_all(&dir).unwrap();
    // one needle (radius 110 px), one liquid (capillary length 330 px): the
    // pinned family b -> (beta = (b / l)^2, r_n / b)
    let (rn_px, l_px, tip_y): (f64, f64, f64) = (110.0, 330.0, 60.0);
    // the family's members up to its fold (largest volume), from the library's
    // fold module; nine frames toward the fold, then a new drop
    let mut family = Vec::new();
    let mut b = 1.02 * rn_px;
    while let Some(v) = elastocap_photo::fold::member_volume((b / l_px).powi(2), rn_px / l_px) {
        if family.last().is_some_and(|&(_, w)| v < w) {
            break;
        }
        family.push((b, v));
        b += 1.0;
    }
    let top = family.len() - 1;
    let mut bs: Vec<f64> = (0..9).map(|k| family[top * (k + 1) / 10].0).collect();
    bs.push(family[top / 3].0);
    println!(
        "family to the fold: b = {:.0}..{:.0} px",
        family[0].0, family[top].0
    );
    let mut paths = Vec::new();
    for (k, &b) in bs.iter().enumerate() {
        let beta = (b / l_px) * (b / l_px);
        let rn = rn_px / b;
        let zc = pendant(beta, rn, 1e-3).pts.last().unwrap().1;
        let place = Place {
            apex: (640.3 + 0.1 * k as f64, tip_y + zc * b),
            b_px: b,
            tilt_deg: 0.8,
        };
        let r = render_pendant(beta, rn, place, &Look::real(1280, 1024, 1.5, k as u64), "f");
        let v8: Vec<u8> = r
            .values
            .iter()
            .map(|&v| (v * 255.0).round() as u8)
            .collect();
        let p = dir.join(format!("frame{k:02}.png"));
        image::GrayImage::from_raw(1280, 1024, v8)
            .unwrap()
            .save(&p)
            .unwrap();
        paths.push(p);
    }
    let settings = BatchSettings {
        outline: OutlineSettings {
            needle_diameter_mm: Some(1.0),
            ..Default::default()
        },
        photo: PhotoSettings {
            density_kg_m3: Some(1000.0),
            ..Default::default()
        },
        ..Default::default()
    };
    let wall = Instant::now();
    let t0 = cpu_now(wall);
    let cold = fit_paths(&paths[6..7], 0, &settings, |_| {});
    let t1 = cpu_now(wall);
    let rows = fit_paths(&paths, 0, &settings, |_| {});
    let t2 = cpu_now(wall);
    println!(
        "cold: frame06 decode + edges + fit {:.1} ms CPU ({} points, fit {:.1} ms)",
        (t1 - t0) * 1e3,
        cold[0].points.unwrap_or(0),
        cold[0].fit_ms
    );
    println!(
        "batch: {} frames, {:.1} ms CPU a frame",
        rows.len(),
        (t2 - t1) * 1e3 / rows.len() as f64
    );
    let mut no_fold = settings.clone();
    no_fold.photo.fold = false;
    let t3 = cpu_now(wall);
    let _ = fit_paths(&paths, 0, &no_fold, |_| {});
    let t4 = cpu_now(wall);
    println!(
        "batch without the fold volume: {:.1} ms CPU a frame",
        (t4 - t3) * 1e3 / rows.len() as f64
    );
    spread_over_cores(&paths, &settings, &rows);
    for r in &rows {
        println!(
            "{} {}: gamma {:?} V {:?} Wo {:?} fold V {:?} last before fold {:?} ({:.1} ms, fit {:.1} ms) {}",
            r.image,
            r.status,
            r.surface_tension_mn_m.map(|e| e.value),
            r.volume_ul.map(|e| e.value),
            r.worthington.map(|e| e.value),
            r.fold_volume_ul,
            r.last_before_fold,
            r.frame_ms,
            r.fit_ms,
            r.message.as_deref().unwrap_or("")
        );
    }
    println!("frames in {}", dir.display());
}

/// The batch across the cores: the same rows, the wall time a frame.
fn spread_over_cores(paths: &[PathBuf], settings: &BatchSettings, rows: &[FrameResult]) {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let parallel = BatchSettings {
        threads,
        ..settings.clone()
    };
    let w0 = Instant::now();
    let spread = fit_paths(paths, 0, &parallel, |_| {});
    let w_par = w0.elapsed().as_secs_f64();
    let w1 = Instant::now();
    let _ = fit_paths(paths, 0, settings, |_| {});
    let w_one = w1.elapsed().as_secs_f64();
    let same = spread.iter().zip(rows).all(|(a, b)| {
        a.surface_tension_mn_m == b.surface_tension_mn_m && a.volume_ul == b.volume_ul
    });
    println!(
        "batch on {threads} threads: {:.1} ms wall a frame (one thread {:.1}: {:.2}x); the same estimates: {same}",
        w_par * 1e3 / rows.len() as f64,
        w_one * 1e3 / rows.len() as f64,
        w_one / w_par
    );
}
