//! Decoding and edges of a 1280 x 1024 pendant-drop frame (8-bit PNG).
//! `cargo bench -p elastocap-image --bench edges`

#[path = "../tests/support/mod.rs"]
mod support;

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use elastocap_image::{decode_frame, find_outline, OutlineSettings, ReadLimits};
use support::render::{render_pendant, Look, Place};

fn frame_png() -> Vec<u8> {
    let r = render_pendant(
        0.3,
        0.55,
        Place {
            apex: (640.3, 900.6),
            b_px: 260.0,
            tilt_deg: 0.8,
        },
        &Look::real(1280, 1024, 1.5, 3),
        "bench",
    );
    let v8: Vec<u8> = r
        .values
        .iter()
        .map(|&v| (v * 255.0).round() as u8)
        .collect();
    let img = image::GrayImage::from_raw(1280, 1024, v8).unwrap();
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

fn bench(c: &mut Criterion) {
    let png = frame_png();
    let limits = ReadLimits::default();
    let settings = OutlineSettings {
        needle_diameter_mm: Some(0.72),
        ..Default::default()
    };
    let frame = decode_frame("bench.png", &png, &limits).unwrap();
    c.bench_function("decode 1280x1024 png", |b| {
        b.iter(|| black_box(decode_frame("bench.png", &png, &limits).unwrap()))
    });
    c.bench_function("edges 1280x1024", |b| {
        b.iter(|| black_box(find_outline(&frame, &settings).unwrap()))
    });
    c.bench_function("decode + edges 1280x1024", |b| {
        b.iter(|| {
            let f = decode_frame("bench.png", &png, &limits).unwrap();
            black_box(find_outline(&f, &settings).unwrap())
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
