//! `elastocap work-precision`: the diagram and its JSON on a small ladder.

use std::path::Path;
use std::process::Output;

use serde_json::Value;

mod common;
use common::{elastocap, scratch_dir};

/// A 3-rung ladder at small meshes, 3 shooting tolerances, one run each.
fn work_precision(plot: &Path) -> Output {
    elastocap()
        .args([
            "work-precision",
            "--meshes",
            "100,200,400",
            "--rtols",
            "1e-5,1e-7,1e-9",
            "--repeats",
            "1",
            "--no-tolerance-route",
            "--json",
            "--plot",
        ])
        .arg(plot)
        .output()
        .unwrap()
}

fn errors(points: &Value, series: &str, q: &str) -> Vec<f64> {
    points
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let v = if series.is_empty() { p } else { &p[series] };
            v[q]["error"].as_f64().unwrap()
        })
        .collect()
}

#[test]
fn png_diagram_and_json_show_the_expected_convergence() {
    let dir = scratch_dir("png");
    let png = dir.join("wp.png");
    let out = work_precision(&png);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let var = elastocap_plot::check::png_pixel_variance(&png).unwrap();
    assert!(var > 100.0, "blank diagram: variance {var}");

    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["fe"].as_array().unwrap().len(), 3);
    assert_eq!(v["shooting"].as_array().unwrap().len(), 3);
    assert_eq!(v["needed"].as_array().unwrap().len(), 3);
    assert_eq!(
        v["reference"]["far_below_every_error"], true,
        "{}",
        v["reference"]
    );
    for q in ["theta_d", "t_wm", "contact_radius"] {
        let raw = errors(&v["fe"], "raw", q);
        let ex = errors(&v["fe"], "extrapolated", q);
        let sh = errors(&v["shooting"], "values", q);
        // order 2: the error falls by about 4 per halving of h
        for w in raw.windows(2) {
            let r = w[0] / w[1];
            assert!((3.3..=4.8).contains(&r), "{q}: raw ratio {r} ({raw:?})");
        }
        for (r, x) in raw.iter().zip(&ex) {
            assert!(x < r, "{q}: extrapolated {x} not below raw {r}");
        }
        for w in sh.windows(2) {
            assert!(w[1] < w[0], "{q}: shooting errors {sh:?} do not fall");
        }
        // each FE raw estimate tracks its true error here (asymptotic meshes)
        for p in v["fe"].as_array().unwrap().iter().skip(1) {
            let (e, est) = (
                p["raw"][q]["error"].as_f64().unwrap(),
                p["raw"][q]["estimate"].as_f64().unwrap(),
            );
            assert!(est / e > 0.5 && est / e < 2.0, "{q}: estimate {est} vs {e}");
        }
    }
    for p in v["fe"].as_array().unwrap() {
        assert!(p["solve_ms"].as_f64().unwrap() > 0.0);
    }
}

#[test]
fn svg_diagram_contains_its_labels() {
    let dir = scratch_dir("svg");
    let svg = dir.join("wp.svg");
    let out = work_precision(&svg);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    for label in [
        "solve time (ms)",
        "FE extrapolated",
        "its estimate",
        "shooting, rtol",
        "reference's own estimate",
        // the three panels' y labels, the accented one by its aria-label
        "θ",
        "aria-label=\"|T̄wm − T̄wm,ref| / T̄wm,ref\"",
    ] {
        assert!(text.contains(label), "SVG lacks {label:?}");
    }
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["reference"]["estimates"]["theta_d"].as_f64().unwrap() < 1e-12);
}

#[test]
fn markdown_tables_and_bad_arguments() {
    let run = |args: &[&str]| {
        elastocap()
            .arg("work-precision")
            .args(args)
            .output()
            .unwrap()
    };
    let out = run(&[
        "--meshes",
        "100,200",
        "--rtols",
        "1e-6",
        "--repeats",
        "1",
        "--no-tolerance-route",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("| FE extrapolated | 200 elements |"),
        "{text}"
    );
    assert!(text.contains("| shooting | rtol 1e-6 |"), "{text}");
    assert!(text.contains("| 1e-6 |"), "{text}");
    for bad in [
        &["--meshes", "10"][..],
        &["--rtols", "1e-2"],
        &["--rtols", "x"],
        &["--repeats", "0"],
        &["--reference-rtol", "1"],
        &["--plot", "wp.jpg"],
    ] {
        let out = run(bad);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        assert!(String::from_utf8_lossy(&out.stderr).starts_with("error: "));
    }
}
