//! Stable stand-in for the fuzz target (fuzz/fuzz_targets/image_decoder.rs):
//! the seed frames of fuzz/corpus/image_decoder with 1-4 random byte edits
//! (flips, truncations, deleted or duplicated spans, header fields set to
//! extremes) must each give an outline or one typed one-line error naming
//! the frame. `FUZZ_CASES=20000 cargo test -p elastocap-image --test mutated`.

use elastocap_image::{decode_frame, find_outline, OutlineSettings, ReadLimits};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

fn seeds() -> Vec<(String, Vec<u8>)> {
    let dir = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fuzz/corpus/image_decoder"
    );
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .expect("the seed corpus")
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("seed-")
        })
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    assert!(v.len() >= 5, "seed frames missing");
    v
}

fn mutate(rng: &mut StdRng, mut b: Vec<u8>) -> Vec<u8> {
    for _ in 0..rng.random_range(1..=4) {
        if b.is_empty() {
            break;
        }
        let n = b.len();
        let at = rng.random_range(0..n);
        match rng.random_range(0..6) {
            0 => b[at] ^= 1 << rng.random_range(0..8),
            1 => b.truncate(at),
            2 => {
                let end = (at + rng.random_range(1..64)).min(n);
                b.drain(at..end);
            }
            3 => {
                let end = (at + rng.random_range(1..64)).min(n);
                let span = b[at..end].to_vec();
                b.splice(at..at, span);
            }
            4 => {
                // a header-sized field set to an extreme
                let end = (at + 4).min(n);
                let v = [0u8, 0xff][rng.random_range(0..2)];
                b[at..end].fill(v);
            }
            _ => b[at] = rng.random(),
        }
    }
    b
}

#[test]
fn mutated_frames_never_panic() {
    let cases: usize = std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(600);
    let limits = ReadLimits {
        max_width: 2048,
        max_height: 2048,
        max_pixels: 1 << 22,
        max_alloc_bytes: 64 << 20,
        max_file_bytes: 1 << 24,
    };
    let seeds = seeds();
    let mut rng = StdRng::seed_from_u64(20261218);
    let (mut decoded, mut outlined) = (0, 0);
    for k in 0..cases {
        let (name, bytes) = &seeds[k % seeds.len()];
        let data = if k < seeds.len() {
            bytes.clone()
        } else {
            mutate(&mut rng, bytes.clone())
        };
        let res = decode_frame(name.as_str(), &data, &limits).and_then(|f| {
            decoded += 1;
            find_outline(&f, &OutlineSettings::default())
        });
        match res {
            Err(e) => {
                assert!(k >= seeds.len(), "seed {name} gives no outline: {e}");
                let msg = e.to_string();
                assert!(
                    msg.starts_with(&format!("{name}: ")) && !msg.contains('\n'),
                    "case {k}: {msg:?}"
                );
            }
            Ok(o) => {
                outlined += 1;
                assert!(
                    o.points
                        .iter()
                        .all(|p| p.x.is_finite() && p.y.is_finite() && p.sigma.is_finite()),
                    "case {k}"
                );
            }
        }
    }
    eprintln!("{cases} cases: {decoded} decoded, {outlined} outlined");
    assert!(
        outlined >= seeds.len(),
        "the unmutated seeds must give outlines"
    );
}

/// Inputs the fuzzer once crashed on (tests/data/fuzz-*): typed outcomes now.
#[test]
fn fuzz_reproducers() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");
    let limits = ReadLimits::default();
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if !name.starts_with("fuzz-") {
            continue;
        }
        n += 1;
        let bytes = std::fs::read(&p).unwrap();
        let res = decode_frame(name.as_str(), &bytes, &limits)
            .and_then(|f| find_outline(&f, &OutlineSettings::default()));
        if let Err(e) = res {
            let msg = e.to_string();
            assert!(
                msg.starts_with(&format!("{name}: ")) && !msg.contains('\n'),
                "{msg:?}"
            );
        }
    }
    assert!(n >= 1);
}
