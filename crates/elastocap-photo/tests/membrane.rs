//! The membrane form of fit-image on frames rendered from the shooting
//! solver's outline (elastocap-shoot's Appendix C integration, independent
//! of the FE model the fit uses): the drop's body (its meridian over the
//! wet membrane) and the membrane's band (its envelopes over r >= |u|,
//! a film of a few px) by exact area coverage, an uneven background, a
//! bright spot inside the drop, a Gaussian point-spread of 1-2 px, noise,
//! 8-bit quantisation, sub-pixel offsets and a small tilt. The free
//! parameters (volume, pre-tension) must come back within their standard
//! errors.

#[path = "../../elastocap-image/tests/support/mod.rs"]
mod support;

use std::path::Path;

use elastocap_image::{find_outline, Expect, Frame, OutlineSettings};
use elastocap_infer::measured::Measured;
use elastocap_model::units::Conversion;
use elastocap_model::Scene;
use elastocap_photo::{fit_membrane, MembraneFit, MembraneSetup};
use elastocap_shoot::{membrane_outline, ShootOutline, ShootSettings};
use support::render::{render_curves, Camera, Look};

/// A 5 uL water drop on a PDMS film clamped on r0 = 5 mm (data/scenes/si/water-pdms.toml).
fn scene_text(kind: &str, volume_ul: f64, pretension_n_m: f64) -> String {
    format!(
        r#"kind = "{kind}"
[units]
r0_m = 0.005
gamma_n_m = 0.072
rho_kg_m3 = 997
volume_ul = {volume_ul}
pretension_n_m = {pretension_n_m}
gamma_sv_n_m = 0.020
gamma_sl_n_m = 0.0446
[membrane]
material = "i2"
[mesh]
elements = 400
"#
    )
}

/// The measured file: the start (overrides) and the unknowns.
const MEASURED: &str = r#"
[[experiment]]
volume_ul = 4.4
pretension_n_m = 0.19

[free]
"drop.volume_ul" = []
"membrane.pretension_n_m" = []
"#;

/// The frame of a shooting outline (the support's renderer).
fn render(out: &ShootOutline, cam: &Camera, half_px: f64, look: &Look) -> Frame {
    render_curves(
        &out.drop,
        &out.wet,
        &out.dry,
        cam,
        half_px,
        look,
        "membrane.png",
    )
    .0
}

struct Case {
    kind: &'static str,
    volume_ul: f64,
    pretension_n_m: f64,
    cam: Camera,
    half_px: f64,
    blur: f64,
    seed: u64,
}

/// Render the case from the shooting solution and fit it.
fn run(c: &Case) -> (MembraneFit, f64, f64) {
    let text = scene_text(c.kind, c.volume_ul, c.pretension_n_m);
    let truth = Scene::from_toml_str(&text).unwrap();
    let out = membrane_outline(&truth, &ShootSettings::default(), 3000).unwrap();
    let look = Look::real(760, 420, c.blur, c.seed);
    let frame = render(&out, &c.cam, c.half_px, &look);
    let o = find_outline(
        &frame,
        &OutlineSettings {
            expect: Expect::Membrane,
            px_per_mm: Some(c.cam.px_per_mm),
            ..Default::default()
        },
    )
    .unwrap();
    let units = Conversion::from_toml_str(&text).unwrap().map(|c| c.units);
    let measured = Measured::for_image_str(MEASURED, Path::new("."), units.as_ref()).unwrap();
    let ms = MembraneSetup::new(&truth, units.as_ref(), &measured, Some(c.cam.px_per_mm)).unwrap();
    let f = fit_membrane(&o, &ms, None).unwrap();
    (f, c.volume_ul, c.pretension_n_m)
}

/// (value - truth) / std_error of the SI estimate `name`.
fn z_of(f: &MembraneFit, key: &str, truth: f64) -> (f64, f64, f64) {
    let p = &f.result.parameters.as_ref().unwrap()[key];
    let si = p.si.as_ref().unwrap();
    let se = si.std_error.unwrap();
    (si.value, se, (si.value - truth) / se)
}

fn report(label: &str, f: &MembraneFit, v: f64, t: f64) -> [f64; 2] {
    let r = &f.result;
    let (vv, vs, vz) = z_of(f, "drop.volume", v);
    let (tv, ts, tz) = z_of(f, "membrane.pretension", t);
    eprintln!(
        "{label}: V {vv:.5} +- {vs:.5} uL (true {v}, {vz:+.2} se), T0 {tv:.6} +- {ts:.6} N/m \
         (true {t}, {tz:+.2} se), theta_d {:.3} +- {:.3}, tilt {:.4} +- {:.4}, rms {:.4} px, \
         {} points, {} outliers, inflation {:.2}, {} iterations, {:.0} ms; {}",
        r.contact_angle_deg.unwrap().value,
        r.contact_angle_deg.unwrap().std_error,
        r.tilt_deg.unwrap().value,
        r.tilt_deg.unwrap().std_error,
        r.residual_rms_px.unwrap(),
        r.points.unwrap(),
        r.outliers.unwrap(),
        r.correlation_inflation.unwrap(),
        r.iterations.unwrap(),
        r.fit_ms,
        r.message.as_deref().unwrap_or("")
    );
    [vz, tz]
}

#[test]
fn sessile_drop_on_a_membrane_recovers_volume_and_pretension() {
    let c = Case {
        kind: "sessile",
        volume_ul: 5.0,
        pretension_n_m: 0.15,
        cam: Camera {
            px_per_mm: 110.0,
            r0_mm: 5.0,
            origin: (380.37, 230.61),
            tilt_deg: 0.8,
        },
        half_px: 3.0,
        blur: 1.5,
        seed: 7,
    };
    let (f, v, t) = run(&c);
    let [vz, tz] = report("sessile", &f, v, t);
    assert_eq!(f.result.kind.as_deref(), Some("membrane"));
    assert!(vz.abs() < 3.0 && tz.abs() < 3.0, "{vz} {tz}");
    let (vv, vs, _) = z_of(&f, "drop.volume", v);
    let (_, ts, _) = z_of(&f, "membrane.pretension", t);
    // honest but useful errors
    assert!(vs > 0.0 && vs < 0.01 * vv, "volume se {vs}");
    assert!(ts > 0.0 && ts < 0.05 * t, "pretension se {ts}");
    let tilt = f.result.tilt_deg.unwrap();
    assert!(
        (tilt.value - 0.8).abs() < 3.0 * tilt.std_error + 1e-3,
        "{tilt:?}"
    );
    assert!(f.result.residual_rms_px.unwrap() < 0.2);
}

#[test]
fn pendent_drop_under_a_membrane_recovers_volume_and_pretension() {
    let c = Case {
        kind: "pendent",
        volume_ul: 5.0,
        pretension_n_m: 0.15,
        cam: Camera {
            px_per_mm: 110.0,
            r0_mm: 5.0,
            origin: (379.71, 150.42),
            tilt_deg: -0.6,
        },
        half_px: 3.0,
        blur: 1.2,
        seed: 11,
    };
    let (f, v, t) = run(&c);
    let [vz, tz] = report("pendent", &f, v, t);
    assert!(vz.abs() < 3.0 && tz.abs() < 3.0, "{vz} {tz}");
}

/// The seeded study: sub-pixel offsets, tilts up to 1.5 deg, blur 1-2 px,
/// fresh noise; the truth within 1 and 2 standard errors.
/// `cargo test --release -p elastocap-photo --test membrane -- --ignored --nocapture`
#[test]
#[ignore]
fn membrane_standard_errors_hold_over_seeded_frames() {
    let trials = 24;
    let mut zs = Vec::new();
    for k in 0..trials {
        let q = k as f64;
        let c = Case {
            kind: "sessile",
            volume_ul: 4.6 + 0.05 * (k % 5) as f64,
            pretension_n_m: 0.14 + 0.005 * (k % 3) as f64,
            cam: Camera {
                px_per_mm: 110.0,
                r0_mm: 5.0,
                origin: (380.0 + 0.37 * q % 1.0, 230.0 + (0.61 * q) % 1.0),
                tilt_deg: 1.5 * ((q * 0.77).sin()),
            },
            half_px: 4.0,
            blur: 1.0 + (k % 4) as f64 / 3.0,
            seed: 100 + k as u64,
        };
        let (f, v, t) = run(&c);
        zs.extend(report(&format!("trial {k}"), &f, v, t));
    }
    let n = zs.len() as f64;
    let within = |m: f64| zs.iter().filter(|z| z.abs() <= m).count() as f64 / n;
    let mean = zs.iter().sum::<f64>() / n;
    let sd = (zs.iter().map(|z| (z - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    eprintln!(
        "coverage over {trials} frames (volume and pre-tension): within 1 se {:.1}%, within 2 se \
         {:.1}%, z mean {mean:+.2}, sd {sd:.2}",
        100.0 * within(1.0),
        100.0 * within(2.0)
    );
    assert!(within(1.0) >= 0.55 && within(2.0) >= 0.9);
}

/// What one side view cannot separate is refused, naming the combination.
#[test]
fn surface_energies_with_the_pretension_free_are_refused_as_unidentifiable() {
    let c = Case {
        kind: "sessile",
        volume_ul: 5.0,
        pretension_n_m: 0.15,
        cam: Camera {
            px_per_mm: 110.0,
            r0_mm: 5.0,
            origin: (380.37, 230.61),
            tilt_deg: 0.3,
        },
        half_px: 4.0,
        blur: 1.2,
        seed: 5,
    };
    let text = scene_text(c.kind, c.volume_ul, c.pretension_n_m);
    let truth = Scene::from_toml_str(&text).unwrap();
    let out = membrane_outline(&truth, &ShootSettings::default(), 3000).unwrap();
    let frame = render(
        &out,
        &c.cam,
        c.half_px,
        &Look::real(760, 420, c.blur, c.seed),
    );
    let o = find_outline(
        &frame,
        &OutlineSettings {
            expect: Expect::Membrane,
            px_per_mm: Some(c.cam.px_per_mm),
            ..Default::default()
        },
    )
    .unwrap();
    let units = Conversion::from_toml_str(&text).unwrap().map(|c| c.units);
    let measured = Measured::for_image_str(
        "[free]\n\"drop.volume_ul\" = []\n\"membrane.pretension_n_m\" = []\n\"surface.gamma_sv_n_m\" = []\n\"surface.gamma_sl_n_m\" = []\n",
        Path::new("."),
        units.as_ref(),
    )
    .unwrap();
    let ms = MembraneSetup::new(&truth, units.as_ref(), &measured, Some(110.0)).unwrap();
    // the side view fixes the tensions' balance, not gamma_sv + gamma_sl
    // apart from the pre-tension: infer's rule refuses, naming them
    let e = fit_membrane(&o, &ms, None).unwrap_err();
    eprintln!("refused: {e}");
    assert!(e.is_refusal(), "{e}");
    let text = e.to_string();
    assert!(text.contains("unidentifiable"), "{text}");
    assert!(
        text.contains("surface.gamma_sv") && text.contains("surface.gamma_sl"),
        "{text}"
    );
}
