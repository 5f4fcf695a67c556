//! docs/cluster.md's Slurm job arrays, run through a stand-in for Slurm
//! (the array's environment: SLURM_ARRAY_TASK_ID and _COUNT): every task of
//! `scripts/slurm/sweep-array.sh` and `fit-image-array.sh`, then their
//! `merge` step, give what one unsharded run gives.

#[path = "../crates/elastocap-image/tests/support/mod.rs"]
mod support;

use std::path::{Path, PathBuf};
use std::process::Command;

use support::render::{render_pendant, Look, Place};

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("elastocap-cluster-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn script(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scripts/slurm")
        .join(name)
}

/// One array task (`task` of `count`), or the merge step (`task` None).
fn array_task(name: &str, env: &[(&str, &str)], task: Option<(usize, usize)>) {
    let mut c = Command::new("bash");
    c.arg(script(name))
        .env("ELASTOCAP", env!("CARGO_BIN_EXE_elastocap"));
    c.env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT");
    for (k, v) in env {
        c.env(k, v);
    }
    match task {
        Some((k, n)) => {
            c.env("SLURM_ARRAY_TASK_ID", k.to_string())
                .env("SLURM_ARRAY_TASK_COUNT", n.to_string());
        }
        None => {
            c.arg("merge");
        }
    }
    let o = c.output().unwrap();
    assert!(
        o.status.success(),
        "{name} {task:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// A CSV without its `solve_ms` column (wall-clock time).
fn untimed_csv(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let t = header.iter().position(|h| *h == "solve_ms").unwrap();
    text.lines()
        .map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            cells.remove(t);
            cells.join(",")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_sweep_job_array_merges_into_the_whole_grid() {
    let dir = scratch("sweep");
    let out = dir.join("array");
    let (v1, v2) = ("drop.volume=0.03:0.06:3", "membrane.pretension=1.4:2.2:5");
    let env = [
        ("OUT", out.to_str().unwrap()),
        ("VARY1", v1),
        ("VARY2", v2),
        ("ELEMENTS", "200"),
    ];
    // an array of 3 tasks over 5 lines: 2, 2 and 1 lines
    for k in 0..3 {
        array_task("sweep-array.sh", &env, Some((k, 3)));
    }
    assert!(out.join("part-3/sweep.csv").exists());
    array_task("sweep-array.sh", &env, None);
    let whole = dir.join("whole");
    let o = Command::new(env!("CARGO_BIN_EXE_elastocap"))
        .args(["sweep", "--vary", v1, "--vary", v2, "--elements", "200"])
        .args(["--out", whole.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let merged = untimed_csv(&out.join("merged/sweep.csv"));
    assert_eq!(merged, untimed_csv(&whole.join("sweep.csv")));
    assert_eq!(merged.lines().count(), 1 + 15);
}

fn frame(dir: &Path, name: &str, bond: f64, seed: u64) {
    let r = render_pendant(
        bond,
        0.6,
        Place {
            apex: (320.3, 600.6),
            b_px: 150.0,
            tilt_deg: 0.3,
        },
        &Look::real(640, 720, 1.5, seed),
        name,
    );
    let v8: Vec<u8> = r
        .values
        .iter()
        .map(|&v| (v * 255.0).round() as u8)
        .collect();
    image::GrayImage::from_raw(640, 720, v8)
        .unwrap()
        .save(dir.join(name))
        .unwrap();
}

fn untimed(mut v: serde_json::Value) -> serde_json::Value {
    for r in v.as_array_mut().unwrap() {
        for k in ["fit_ms", "frame_ms", "iterations"] {
            r[k] = serde_json::Value::Null;
        }
    }
    v
}

#[test]
fn a_fit_image_job_array_merges_into_one_run() {
    let dir = scratch("fit");
    let frames = dir.join("frames");
    std::fs::create_dir_all(&frames).unwrap();
    for (i, b) in [0.28, 0.30, 0.32].iter().enumerate() {
        frame(&frames, &format!("f{i:03}.png"), *b, i as u64 + 1);
    }
    let out = dir.join("array");
    let env = [
        ("OUT", out.to_str().unwrap()),
        ("FRAMES", frames.to_str().unwrap()),
        ("NEEDLE_MM", "1.0"),
        ("DENSITY", "1000"),
    ];
    for k in 0..2 {
        array_task("fit-image-array.sh", &env, Some((k, 2)));
    }
    array_task("fit-image-array.sh", &env, None);
    let merged: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fits.json")).unwrap()).unwrap();
    let names: Vec<String> = (0..3)
        .map(|i| {
            frames
                .join(format!("f{i:03}.png"))
                .to_str()
                .unwrap()
                .to_string()
        })
        .collect();
    let o = Command::new(env!("CARGO_BIN_EXE_elastocap"))
        .arg("fit-image")
        .args(&names)
        .args(["--needle-diameter-mm", "1.0", "--density", "1000", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let whole: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(whole.as_array().unwrap().len(), 3);
    assert_eq!(untimed(merged), untimed(whole));
}
