//! Fuzz the image decoder and the outline finder: any bytes must give an
//! outline or one typed, one-line error naming the frame, never a panic,
//! an abort on a huge allocation, or a non-finite coordinate.
#![no_main]

use elastocap_image::{decode_frame, find_outline, OutlineSettings, ReadLimits};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // limits small enough for the fuzzer's memory cap
    let limits = ReadLimits {
        max_width: 2048,
        max_height: 2048,
        max_pixels: 1 << 22,
        max_alloc_bytes: 64 << 20,
        max_file_bytes: 1 << 24,
    };
    let frame = match decode_frame("fuzz.img", data, &limits) {
        Ok(f) => f,
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.starts_with("fuzz.img: ") && !msg.contains('\n'),
                "{msg:?}"
            );
            return;
        }
    };
    assert!(frame.data().iter().all(|v| v.is_finite()));
    match find_outline(&frame, &OutlineSettings::default()) {
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.starts_with("fuzz.img: ") && !msg.contains('\n'),
                "{msg:?}"
            );
        }
        Ok(o) => {
            assert!(o
                .points
                .iter()
                .all(|p| p.x.is_finite() && p.y.is_finite() && p.sigma.is_finite()));
            assert!(o.apex.x.is_finite() && o.apex.y.is_finite() && o.tilt_deg.is_finite());
        }
    }
});
