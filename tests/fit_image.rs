//! `elastocap fit-image` end to end: a rendered pendant frame as a PNG, the
//! JSON fields, a timeline, shards merged equal to one run, and bad input
//! (a corrupt file, a missing one, the membrane form) as one line, exit 2;
//! `--plot DIR` figures.

#[path = "../crates/elastocap-image/tests/support/mod.rs"]
mod support;

use std::path::PathBuf;
use std::process::{Command, Output};

use support::render::{render_pendant, Look, Place};

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("elastocap-fit-image-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn frame(name: &str, bond: f64, seed: u64) -> PathBuf {
    let r = render_pendant(
        bond,
        0.6,
        Place {
            apex: (320.3, 600.6),
            b_px: 150.0,
            tilt_deg: 0.5,
        },
        &Look::real(640, 720, 1.5, seed),
        name,
    );
    let v8: Vec<u8> = r
        .values
        .iter()
        .map(|&v| (v * 255.0).round() as u8)
        .collect();
    let p = dir().join(name);
    image::GrayImage::from_raw(640, 720, v8)
        .unwrap()
        .save(&p)
        .unwrap();
    p
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_elastocap"))
        .arg("fit-image")
        .args(args)
        .output()
        .unwrap()
}

const SCALE: [&str; 4] = ["--needle-diameter-mm", "1.0", "--density", "1000"];

fn untimed(mut v: serde_json::Value) -> serde_json::Value {
    for r in v.as_array_mut().unwrap() {
        for k in ["fit_ms", "frame_ms", "iterations"] {
            r[k] = serde_json::Value::Null;
        }
    }
    v
}

#[test]
fn frames_give_the_documented_json_and_shards_merge_to_one_run() {
    let a = frame("a.png", 0.28, 1);
    let b = frame("b.png", 0.32, 2);
    let c = frame("c.png", 0.30, 3);
    let paths: Vec<&str> = [&a, &b, &c].iter().map(|p| p.to_str().unwrap()).collect();
    let timeline = dir().join("timeline.csv");
    let mut args = paths.clone();
    args.extend(SCALE);
    args.extend([
        "--json",
        "--timeline",
        timeline.to_str().unwrap(),
        "--interval-s",
        "0.5",
    ]);
    let out = run(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 3);
    for r in rows {
        assert_eq!(r["status"], "converged");
        for k in [
            "image",
            "surface_tension_mn_m",
            "volume_ul",
            "area_mm2",
            "bond",
            "worthington",
            "tilt_deg",
            "residual_rms_px",
            "points",
            "fit_ms",
        ] {
            assert!(!r[k].is_null(), "{k} missing in {r}");
        }
        assert!(r["surface_tension_mn_m"]["std_error"].as_f64().unwrap() > 0.0);
    }
    assert_eq!(rows[2]["time_s"], 1.0);
    let csv = std::fs::read_to_string(&timeline).unwrap();
    assert_eq!(csv.lines().count(), 4);
    assert!(csv.starts_with("frame,image,time_s,status,kind,surface_tension_mn_m"));
    // shards 1/2 and 2/2 as JSON lines, merged: the one run's rows
    let mut parts = Vec::new();
    for k in ["1/2", "2/2"] {
        let mut args = paths.clone();
        args.extend(SCALE);
        args.extend(["--jsonl", "--shard", k, "--interval-s", "0.5"]);
        let out = run(&args);
        assert!(out.status.success());
        let p = dir().join(format!("part{}.jsonl", &k[..1]));
        std::fs::write(&p, &out.stdout).unwrap();
        parts.push(p);
    }
    let out = run(&[
        "--merge",
        parts[0].to_str().unwrap(),
        parts[1].to_str().unwrap(),
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let merged: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(untimed(merged), untimed(v));
    // nine frames on one thread and on two (chunks of four): the same rows
    let nine: Vec<&str> = paths.iter().cycle().take(9).copied().collect();
    let on = |threads: &str| {
        let mut args = nine.clone();
        args.extend(SCALE);
        args.extend(["--json", "--threads", threads]);
        let out = run(&args);
        assert!(out.status.success());
        untimed(serde_json::from_slice(&out.stdout).unwrap())
    };
    assert_eq!(on("1"), on("2"));
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let d = dir();
    let corrupt = d.join("corrupt.png");
    std::fs::write(&corrupt, b"\x89PNG\r\n\x1a\n garbage").unwrap();
    let missing = d.join("missing.png");
    let membrane = ["--scene", "m.toml", "--measured", "f.toml"];
    let cases: Vec<Vec<&str>> = vec![
        vec![corrupt.to_str().unwrap()],
        vec![missing.to_str().unwrap()],
        vec![d.to_str().unwrap(), "--shard", "3/2"],
        vec![corrupt.to_str().unwrap(), "--roi", "1,2,3"],
        vec![corrupt.to_str().unwrap(), "--density=-5"],
        vec![corrupt.to_str().unwrap(), "--threads", "0"],
        [vec![corrupt.to_str().unwrap()], membrane.to_vec()].concat(),
    ];
    for args in cases {
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        eprintln!("{args:?}: {err}");
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.starts_with("error: "), "{err}");
    }
    // a batch goes on past a bad frame: a failed row, exit 2
    let good = frame("good.png", 0.3, 9);
    let mut args = vec![corrupt.to_str().unwrap(), good.to_str().unwrap(), "--json"];
    args.extend(SCALE);
    let out = run(&args);
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v[0]["status"], "failed");
    assert!(v[0]["message"].as_str().unwrap().contains("corrupt.png"));
    assert_eq!(v[1]["status"], "converged");
}

#[test]
fn plot_writes_a_figure_per_frame_and_refuses_pdf() {
    let good = frame("plotted.png", 0.3, 5);
    let out_dir = dir().join("figures");
    let corrupt = dir().join("corrupt-plot.png");
    std::fs::write(&corrupt, b"\x89PNG\r\n\x1a\n garbage").unwrap();
    let mut args = vec![
        good.to_str().unwrap(),
        corrupt.to_str().unwrap(),
        "--plot",
        out_dir.to_str().unwrap(),
        "--format",
        "png,svg",
        "--dpi",
        "150",
        "--json",
    ];
    args.extend(SCALE);
    let out = run(&args);
    // the corrupt frame is a failed row (exit 2) and has no figure
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let png = out_dir.join("00000-plotted.png");
    let svg = out_dir.join("00000-plotted.svg");
    let img = image::open(&png).unwrap().to_rgb8();
    assert!(img.width() > 500 && img.height() > 500);
    // the photograph's dark silhouette and the fitted profile's blue
    let dark = img.pixels().filter(|p| p.0.iter().all(|&v| v < 60)).count();
    let blue = img
        .pixels()
        .filter(|p| (p.0[0] as i32) < 40 && (p.0[1] as i32 - 0x72).abs() < 40 && p.0[2] > 140)
        .count();
    assert!(dark > 10_000 && blue > 300, "dark {dark} blue {blue}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("mN/m") && text.contains("data:image/png;base64,"));
    assert_eq!(std::fs::read_dir(&out_dir).unwrap().count(), 2);
    // a PDF cannot hold the photograph: refused before any frame
    let mut args = vec![
        good.to_str().unwrap(),
        "--plot",
        out_dir.to_str().unwrap(),
        "--format",
        "pdf",
    ];
    args.extend(SCALE);
    let out = run(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("pdf") && err.trim().lines().count() == 1,
        "{err}"
    );
}

/// The membrane form end to end: a frame rendered from the shooting
/// solver's outline, the scene and its [free] table from files.
#[test]
fn membrane_form_fits_the_free_parameters_and_refuses_what_the_image_cannot_tell() {
    use elastocap_shoot::{membrane_outline, ShootSettings};
    use support::render::{render_curves, Camera};
    let d = dir();
    let scene = r#"kind = "sessile"
[units]
r0_m = 0.005
gamma_n_m = 0.072
rho_kg_m3 = 997
volume_ul = 5
pretension_n_m = 0.15
gamma_sv_n_m = 0.020
gamma_sl_n_m = 0.0446
[membrane]
material = "i2"
[mesh]
elements = 400
"#;
    let truth = elastocap_model::Scene::from_toml_str(scene).unwrap();
    let out = membrane_outline(&truth, &ShootSettings::default(), 3000).unwrap();
    let cam = Camera {
        px_per_mm: 110.0,
        r0_mm: 5.0,
        origin: (380.37, 230.61),
        tilt_deg: 0.5,
    };
    let (_, values) = render_curves(
        &out.drop,
        &out.wet,
        &out.dry,
        &cam,
        3.0,
        &Look::real(760, 420, 1.5, 3),
        "m.png",
    );
    let v8: Vec<u8> = values.iter().map(|&v| (v * 255.0).round() as u8).collect();
    let png = d.join("membrane.png");
    image::GrayImage::from_raw(760, 420, v8)
        .unwrap()
        .save(&png)
        .unwrap();
    let scene_path = d.join("membrane.toml");
    std::fs::write(&scene_path, scene).unwrap();
    let free = d.join("free.toml");
    std::fs::write(
        &free,
        "[[experiment]]\nvolume_ul = 4.5\npretension_n_m = 0.18\n[free]\n\"drop.volume_ul\" = []\n\"membrane.pretension_n_m\" = []\n",
    )
    .unwrap();
    let args = [
        png.to_str().unwrap(),
        "--scene",
        scene_path.to_str().unwrap(),
        "--measured",
        free.to_str().unwrap(),
        "--px-per-mm",
        "110",
        "--json",
    ];
    let first = run(&args);
    let err = String::from_utf8_lossy(&first.stderr);
    assert_eq!(first.status.code(), Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&first.stdout).unwrap();
    let r = &v[0];
    assert_eq!(r["kind"], "membrane");
    let p = &r["parameters"];
    for (name, si, truth) in [
        ("drop.volume", "drop.volume_ul", 5.0),
        ("membrane.pretension", "membrane.pretension_n_m", 0.15),
    ] {
        let e = &p[name]["si"];
        assert_eq!(e["name"], si);
        let (x, se) = (
            e["value"].as_f64().unwrap(),
            e["std_error"].as_f64().unwrap(),
        );
        assert!(
            (x - truth).abs() < 4.0 * se,
            "{name}: {x} +- {se} (true {truth})"
        );
    }
    // the same frame twice: the same bits
    let again = run(&args);
    let w: serde_json::Value = serde_json::from_slice(&again.stdout).unwrap();
    assert_eq!(untimed(v.clone()), untimed(w));
    // the text form names the parameters
    let text = run(&args[..7]);
    let line = String::from_utf8_lossy(&text.stdout);
    assert!(line.contains("membrane.pretension_n_m"), "{line}");
    // a measurement in the measured file is refused: the photograph is the measurement
    std::fs::write(
        &free,
        "[[experiment]]\ntheta_d_deg = [95.0, 0.1]\n[free]\n\"drop.volume_ul\" = []\n",
    )
    .unwrap();
    let out = run(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("theta_d_deg"), "{err}");
    // without the scale
    std::fs::write(&free, "[free]\n\"drop.volume_ul\" = []\n").unwrap();
    let out = run(&args[..5]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--px-per-mm"), "{err}");
}
