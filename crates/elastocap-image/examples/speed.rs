//! Time decoding and edges of 1280 x 1024 frames, one core:
//! `cargo run --release -p elastocap-image --example speed [FRAME.png ...]`
//! Without arguments it renders a synthetic pendant-drop frame.

#[path = "../tests/support/mod.rs"]
mod support;

use std::time::Instant;

use elastocap_image::{decode_frame, find_outline, OutlineSettings, ReadLimits};

/// This thread's time on a CPU, s (Linux: /proc/thread-self/schedstat),
/// so that a busy machine does not inflate the figures; else the wall clock.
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
use support::render::{render_pendant, Look, Place};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let frames: Vec<(String, Vec<u8>)> = if args.is_empty() {
        let r = render_pendant(
            0.3,
            0.55,
            Place {
                apex: (640.3, 900.6),
                b_px: 260.0,
                tilt_deg: 0.8,
            },
            &Look::real(1280, 1024, 1.5, 3),
            "synthetic",
        );
        let v8: Vec<u8> = r
            .values
            .iter()
            .map(|&v| (v * 255.0).round() as u8)
            .collect();
        let img = image::GrayImage::from_raw(1280, 1024, v8).unwrap();
        let mut out = std::io::Cursor::new(Vec::new());
        img.write_to(&mut out, image::ImageFormat::Png).unwrap();
        vec![("synthetic 1280x1024.png".into(), out.into_inner())]
    } else {
        args.iter()
            .map(|a| (a.clone(), std::fs::read(a).expect("readable frame")))
            .collect()
    };
    let limits = ReadLimits::default();
    let settings = OutlineSettings::default();
    for (name, bytes) in &frames {
        let mut best = [f64::INFINITY; 2];
        let mut first = [0.0; 2];
        let n = 20;
        let mut points = 0;
        let wall = Instant::now();
        for k in 0..n {
            let t0 = cpu_now(wall);
            let f = decode_frame(name.as_str(), bytes, &limits).unwrap();
            let t1 = cpu_now(wall);
            let o = find_outline(&f, &settings).unwrap();
            let t2 = cpu_now(wall);
            let d = [(t1 - t0) * 1e3, (t2 - t1) * 1e3];
            if k == 0 {
                first = d;
            }
            best = [best[0].min(d[0]), best[1].min(d[1])];
            points = o.points.len();
        }
        println!(
            "{name}: {points} edge points; decode {:.1} ms, edges {:.1} ms CPU time (first run {:.1} + {:.1} ms; best of {n})",
            best[0], best[1], first[0], first[1]
        );
    }
}
