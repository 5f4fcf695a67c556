//! Bad images: every case is one typed error whose one-line message names
//! the file — never a panic.

mod support;

use std::path::PathBuf;

use elastocap_image::{
    find_outline, read_frame, read_outline, Expect, Frame, ImageError, OutlineSettings, ReadLimits,
    Roi,
};
use image::{GrayImage, ImageBuffer, Luma};

fn dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad_images");
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn check(e: &ImageError, path: &str) {
    let msg = e.to_string();
    assert!(msg.contains(path), "{msg:?} does not name {path}");
    assert!(!msg.contains('\n'), "{msg:?} is not one line");
    assert_eq!(e.image(), path);
    eprintln!("{msg}");
}

fn read(path: &PathBuf) -> ImageError {
    read_outline(path, &ReadLimits::default(), &OutlineSettings::default()).unwrap_err()
}

/// A 64 x 64 grey frame with a dark disk (a plausible small image).
fn disk_png(name: &str) -> (PathBuf, Vec<u8>) {
    let img = GrayImage::from_fn(64, 64, |x, y| {
        let r = ((x as f64 - 32.0).powi(2) + (y as f64 - 32.0).powi(2)).sqrt();
        Luma([if r < 20.0 { 20 } else { 230 }])
    });
    let p = dir().join(name);
    img.save(&p).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    (p, bytes)
}

fn crc32(data: &[u8]) -> u32 {
    let mut c = 0xFFFF_FFFFu32;
    for &b in data {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

fn chunk(kind: &[u8; 4], data: &[u8]) -> Vec<u8> {
    let mut out = (data.len() as u32).to_be_bytes().to_vec();
    let mut body = kind.to_vec();
    body.extend_from_slice(data);
    out.extend_from_slice(&body);
    out.extend_from_slice(&crc32(&body).to_be_bytes());
    out
}

/// A PNG whose header declares `w x h` grey 8-bit pixels, with a few bytes of data.
fn png_declaring(w: u32, h: u32) -> Vec<u8> {
    let mut v = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = w.to_be_bytes().to_vec();
    ihdr.extend_from_slice(&h.to_be_bytes());
    ihdr.extend_from_slice(&[8, 0, 0, 0, 0]);
    v.extend(chunk(b"IHDR", &ihdr));
    // a zlib stream of zeros: deflates to far more than it holds
    v.extend(chunk(
        b"IDAT",
        &[0x78, 0x9c, 0x63, 0x00, 0x00, 0x00, 0x01, 0x00, 0x01],
    ));
    v.extend(chunk(b"IEND", &[]));
    v
}

#[test]
fn missing_file() {
    let p = dir().join("no_such_frame.png");
    let e = read(&p);
    assert!(matches!(e, ImageError::Missing { .. }), "{e:?}");
    check(&e, &p.display().to_string());
}

#[test]
fn a_directory() {
    let p = dir().join("a_folder.png");
    std::fs::create_dir_all(&p).unwrap();
    let e = read(&p);
    assert!(matches!(e, ImageError::NotAFile { .. }), "{e:?}");
    check(&e, &p.display().to_string());
}

#[test]
fn empty_file() {
    let p = dir().join("empty.png");
    std::fs::write(&p, b"").unwrap();
    let e = read(&p);
    assert!(matches!(e, ImageError::EmptyFile { .. }), "{e:?}");
    check(&e, &p.display().to_string());
}

#[test]
fn not_an_image() {
    let p = dir().join("notes.png");
    std::fs::write(&p, b"volume = 180.0\n[gravity]\nomega2 = 0.0175\n").unwrap();
    let e = read(&p);
    assert!(matches!(e, ImageError::UnknownFormat { .. }), "{e:?}");
    check(&e, &p.display().to_string());
}

#[test]
fn truncated_and_corrupt_png() {
    let (_, bytes) = disk_png("whole.png");
    for (name, data) in [
        ("truncated.png", bytes[..bytes.len() / 2].to_vec()),
        ("header_only.png", bytes[..40].to_vec()),
        ("corrupt.png", {
            let mut b = bytes.clone();
            let n = b.len();
            for x in &mut b[n / 2..n / 2 + 16] {
                *x ^= 0x5a;
            }
            b
        }),
    ] {
        let p = dir().join(name);
        std::fs::write(&p, &data).unwrap();
        let e = read(&p);
        assert!(matches!(e, ImageError::Corrupt { .. }), "{name}: {e:?}");
        check(&e, &p.display().to_string());
    }
}

#[test]
fn truncated_jpeg_tiff_bmp() {
    let img = GrayImage::from_fn(64, 64, |x, y| {
        Luma([if (x as i32 - 32).pow(2) + (y as i32 - 32).pow(2) < 400 {
            20
        } else {
            230
        }])
    });
    for ext in ["jpg", "tif", "bmp"] {
        let whole = dir().join(format!("whole.{ext}"));
        img.save(&whole).unwrap();
        let bytes = std::fs::read(&whole).unwrap();
        let p = dir().join(format!("truncated.{ext}"));
        std::fs::write(&p, &bytes[..bytes.len().min(60)]).unwrap();
        let e = read(&p);
        assert!(matches!(e, ImageError::Corrupt { .. }), "{ext}: {e:?}");
        check(&e, &p.display().to_string());
    }
}

#[test]
fn one_pixel_and_zero_size_images() {
    let p = dir().join("one_pixel.png");
    GrayImage::from_pixel(1, 1, Luma([128])).save(&p).unwrap();
    let e = read(&p);
    assert!(
        matches!(
            e,
            ImageError::TooSmall {
                width: 1,
                height: 1,
                ..
            }
        ),
        "{e:?}"
    );
    check(&e, &p.display().to_string());
    let p = dir().join("zero.png");
    std::fs::write(&p, png_declaring(0, 0)).unwrap();
    let e = read(&p);
    assert!(
        matches!(e, ImageError::Corrupt { .. } | ImageError::TooSmall { .. }),
        "{e:?}"
    );
    check(&e, &p.display().to_string());
}

#[test]
fn decompression_bombs_are_refused_before_allocating() {
    // a PNG declaring 60000 x 60000 px (3.6 GB) in 70 bytes
    let p = dir().join("bomb.png");
    std::fs::write(&p, png_declaring(60_000, 60_000)).unwrap();
    let e = read(&p);
    assert!(matches!(e, ImageError::TooLarge { .. }), "{e:?}");
    check(&e, &p.display().to_string());
    // within the side limit but over the pixel count
    let p = dir().join("bomb2.png");
    std::fs::write(&p, png_declaring(16_000, 16_000)).unwrap();
    let e = read(&p);
    assert!(matches!(e, ImageError::TooLarge { .. }), "{e:?}");
    check(&e, &p.display().to_string());
    // a BMP header declaring 100000 x 100000
    let mut bmp = b"BM".to_vec();
    bmp.extend_from_slice(&(54u32 + 16).to_le_bytes());
    bmp.extend_from_slice(&[0, 0, 0, 0]);
    bmp.extend_from_slice(&54u32.to_le_bytes());
    bmp.extend_from_slice(&40u32.to_le_bytes());
    bmp.extend_from_slice(&100_000i32.to_le_bytes());
    bmp.extend_from_slice(&100_000i32.to_le_bytes());
    bmp.extend_from_slice(&1u16.to_le_bytes());
    bmp.extend_from_slice(&24u16.to_le_bytes());
    bmp.extend_from_slice(&[0u8; 24]);
    bmp.extend_from_slice(&[0u8; 16]);
    let p = dir().join("bomb.bmp");
    std::fs::write(&p, bmp).unwrap();
    let e = read(&p);
    assert!(
        matches!(e, ImageError::TooLarge { .. } | ImageError::Corrupt { .. }),
        "{e:?}"
    );
    check(&e, &p.display().to_string());
    // tighter limits refuse an ordinary frame
    let (p, _) = disk_png("ordinary.png");
    let small = ReadLimits {
        max_width: 32,
        ..ReadLimits::default()
    };
    let e = read_frame(&p, &small).unwrap_err();
    assert!(matches!(e, ImageError::TooLarge { .. }), "{e:?}");
    check(&e, &p.display().to_string());
}

#[test]
fn uniform_frames_have_no_contrast() {
    for (name, v) in [("blank.png", 200u8), ("black.png", 0), ("white.png", 255)] {
        let p = dir().join(name);
        GrayImage::from_pixel(320, 240, Luma([v])).save(&p).unwrap();
        let e = read(&p);
        assert!(matches!(e, ImageError::NoContrast { .. }), "{name}: {e:?}");
        check(&e, &p.display().to_string());
    }
    // noise only
    let mut s = 1u64;
    let noisy = GrayImage::from_fn(320, 240, |_, _| {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        Luma([200 + (s >> 61) as u8])
    });
    let p = dir().join("noise.png");
    noisy.save(&p).unwrap();
    let e = read(&p);
    assert!(matches!(e, ImageError::NoContrast { .. }), "{e:?}");
    check(&e, &p.display().to_string());
}

/// A frame with the dark set `dark` (4x4 supersampled, then a 5x5 box blur).
fn frame_of(name: &str, w: u32, h: u32, dark: impl Fn(f64, f64) -> bool) -> Frame {
    let (w, h) = (w as usize, h as usize);
    let mut v = vec![0f32; w * h];
    for y in 0..h {
        for x in 0..w {
            let mut c = 0;
            for a in 0..4 {
                for b in 0..4 {
                    c += dark(
                        x as f64 + (a as f64 - 1.5) / 4.0,
                        y as f64 + (b as f64 - 1.5) / 4.0,
                    ) as u32;
                }
            }
            v[y * w + x] = 0.9 - 0.85 * c as f32 / 16.0;
        }
    }
    let mut out = v.clone();
    for y in 0..h {
        for x in 0..w {
            let mut s = 0.0;
            for dy in -2i32..=2 {
                for dx in -2i32..=2 {
                    let xx = (x as i32 + dx).clamp(0, w as i32 - 1) as usize;
                    let yy = (y as i32 + dy).clamp(0, h as i32 - 1) as usize;
                    s += v[yy * w + xx];
                }
            }
            out[y * w + x] = s / 25.0;
        }
    }
    Frame::from_luma(name, w, h, out).unwrap()
}

#[test]
fn no_needle_no_drop_a_cut_drop() {
    // a drop floating in the middle, a needle asked for
    let f = frame_of("floating.png", 320, 240, |x, y| {
        (x - 160.0).hypot(y - 120.0) < 60.0
    });
    let s = OutlineSettings {
        expect: Expect::Pendant,
        ..Default::default()
    };
    let e = find_outline(&f, &s).unwrap_err();
    assert!(matches!(e, ImageError::NoNeedle { .. }), "{e:?}");
    check(&e, "floating.png");
    // a needle with nothing hanging from it
    let f = frame_of("needle_only.png", 320, 240, |x, y| {
        (x - 160.0).abs() < 30.0 && y < 150.0
    });
    let e = find_outline(&f, &OutlineSettings::default()).unwrap_err();
    assert!(matches!(e, ImageError::NoDrop { .. }), "{e:?}");
    check(&e, "needle_only.png");
    // a drop cut by the left edge
    let f = frame_of("cut.png", 320, 240, |x, y| {
        (x - 20.0).hypot(y - 120.0) < 60.0
    });
    let e = find_outline(&f, &OutlineSettings::default()).unwrap_err();
    assert!(
        matches!(e, ImageError::DropCut { side: "left", .. }),
        "{e:?}"
    );
    check(&e, "cut.png");
    // a pendant drop that runs out of the bottom of the frame
    let f = frame_of("cut_bottom.png", 320, 240, |x, y| {
        (x - 160.0).abs() < 30.0 || (x - 160.0).hypot(y - 220.0) < 70.0
    });
    let e = find_outline(&f, &OutlineSettings::default()).unwrap_err();
    assert!(matches!(e, ImageError::DropCut { .. }), "{e:?}");
    check(&e, "cut_bottom.png");
    // a sessile drop asked for, a drop hanging from the top edge: no baseline
    let f = frame_of("no_base.png", 320, 240, |x, y| {
        (x - 160.0).abs() < 30.0 || (x - 160.0).hypot(y - 120.0) < 60.0
    });
    let s = OutlineSettings {
        expect: Expect::Sessile,
        ..Default::default()
    };
    let e = find_outline(&f, &s).unwrap_err();
    assert!(
        matches!(e, ImageError::NoBaseline { .. } | ImageError::NoDrop { .. }),
        "{e:?}"
    );
    check(&e, "no_base.png");
}

#[test]
fn bad_settings_and_roi() {
    let f = frame_of("frame.png", 320, 240, |x, y| {
        (x - 160.0).hypot(y - 120.0) < 60.0
    });
    for s in [
        OutlineSettings {
            needle_diameter_mm: Some(-1.0),
            ..Default::default()
        },
        OutlineSettings {
            needle_diameter_mm: Some(f64::NAN),
            ..Default::default()
        },
        OutlineSettings {
            px_per_mm: Some(0.0),
            ..Default::default()
        },
        OutlineSettings {
            px_per_mm: Some(100.0),
            needle_diameter_mm: Some(0.7),
            ..Default::default()
        },
        OutlineSettings {
            corner_deg: 0.0,
            ..Default::default()
        },
    ] {
        let e = find_outline(&f, &s).unwrap_err();
        assert!(matches!(e, ImageError::Setting { .. }), "{e:?}");
        check(&e, "frame.png");
    }
    let s = OutlineSettings {
        roi: Some(Roi {
            x: 300,
            y: 0,
            w: 100,
            h: 100,
        }),
        ..Default::default()
    };
    let e = find_outline(&f, &s).unwrap_err();
    assert!(matches!(e, ImageError::RoiOutside { .. }), "{e:?}");
    check(&e, "frame.png");
    for bad in ["1,2,3", "a,b,c,d", "0,0,4,4", "-1,0,10,10", "1,2,3,4,5", ""] {
        let e = bad.parse::<Roi>().unwrap_err();
        assert!(e.to_string().contains("x,y,w,h"), "{e}");
    }
    assert_eq!(
        "10, 20,300,200".parse::<Roi>().unwrap(),
        Roi {
            x: 10,
            y: 20,
            w: 300,
            h: 200
        }
    );
}

#[test]
fn bad_arrays() {
    let e = Frame::from_luma("array", 10, 10, vec![0.5; 99]).unwrap_err();
    assert!(matches!(e, ImageError::Setting { .. }));
    check(&e, "array");
    let mut v = vec![0.5; 100];
    v[37] = f32::NAN;
    let e = Frame::from_luma("array", 10, 10, v).unwrap_err();
    assert!(
        matches!(e, ImageError::NotFinite { x: 7, y: 3, .. }),
        "{e:?}"
    );
    check(&e, "array");
    let e = Frame::from_luma("array", 1, 1, vec![0.5]).unwrap_err();
    assert!(matches!(e, ImageError::TooSmall { .. }));
    check(&e, "array");
    let _ = ImageBuffer::<Luma<u16>, Vec<u16>>::new(1, 1);
}
