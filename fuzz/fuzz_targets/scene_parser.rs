//! Fuzz the scene parser: any UTF-8 text must give a scene or a one-line
//! error, never a panic; an accepted scene must be valid and round-trip.
#![no_main]

use elastocap_model::Scene;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Scene::from_toml_str(text) {
        Err(e) => {
            let msg = e.to_string();
            assert!(!msg.is_empty() && !msg.contains('\n') && !msg.contains('\r'));
        }
        Ok(s) => {
            assert!(s.volume().is_finite() && s.volume() > 0.0);
            // a membrane is in tension (a rigid plane has none)
            if s.membrane().is_some() {
                assert!(s.mechanical_pretension() > 0.0);
            }
            assert!(s.elements() >= elastocap_model::scene::MIN_ELEMENTS);
            assert_eq!(Scene::from_toml_str(&s.to_toml_string()).as_ref(), Ok(&s));
        }
    }
});
