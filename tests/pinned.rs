//! Pinned contact lines and needle drops on the command line (issue 20,
//! the shooting side): `shoot` solves them and reports the line's state,
//! force and (needle) Worthington number and largest volume, in SI with
//! `[units]`; `solve` gives the FE's pinned line (held or sliding) and
//! the FE's needle drop (its largest volume, the fold past it); `verify`
//! compares the FE's pinned line (held or sliding) and its needle drop
//! with the shooting's; `sweep --hysteresis` follows stick-slide paths by the FE; the other FE
//! commands refuse them (one line, exit 2); a free scene's JSON carries no
//! contact fields.

mod common;
use common::{elastocap, scratch_dir};

fn data(path: &str) -> String {
    format!("{}/../../data/scenes/{path}", env!("CARGO_MANIFEST_DIR"))
}

fn shoot_json(path: &str) -> (Option<i32>, serde_json::Value, String) {
    let out = elastocap()
        .args(["shoot", path, "--json"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    let v = serde_json::from_slice(&out.stdout).unwrap_or(serde_json::Value::Null);
    (out.status.code(), v, err)
}

#[test]
fn shoot_solves_the_shipped_pinned_scenes() {
    let (code, v, err) = shoot_json(&data("pinned/needle.toml"));
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(v["contact_state"], "pinned");
    assert_eq!(v["method"], "shooting (needle)");
    let wo = v["worthington"].as_f64().unwrap();
    assert!((wo - 180.0 * 0.0175 / (2.0 * std::f64::consts::PI)).abs() < 1e-14);
    let vmax = v["max_volume"].as_f64().unwrap();
    assert!(vmax > 295.0 && vmax < 296.0, "{vmax}");
    assert!(v["errors"]["max_volume"].as_f64().unwrap() < 1e-6);
    assert!(v["apex_height"].as_f64().unwrap() < 0.0);
    assert!(v["pinning_force"].is_null() && v["pretension"].is_null());
    let (code, v, err) = shoot_json(&data("pinned/needle-water-si.toml"));
    assert_eq!(code, Some(0), "{err}");
    assert!(v["units"]["units"]["needle"].as_bool().unwrap());
    let vmax_ul = v["si"]["max_volume_ul"].as_f64().unwrap();
    assert!(vmax_ul > 12.0 && vmax_ul < 16.0, "{vmax_ul}");
    let (code, v, err) = shoot_json(&data("pinned/membrane.toml"));
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(v["contact_state"], "pinned");
    assert!((v["contact_reference"].as_f64().unwrap() - 0.3).abs() < 1e-12);
    let f = v["pinning_force"].as_f64().unwrap();
    let jump = v["stretch_jump_signed"].as_f64().unwrap();
    assert!(f > 0.0 && jump > 0.0);
    assert!((v["stretch_jump"].as_f64().unwrap() - jump.abs()).abs() < 1e-15);
    let (code, v, err) = shoot_json(&data("pinned/plane.toml"));
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(v["contact_state"], "advancing");
    assert!((v["theta_d_deg"].as_f64().unwrap() - 60.0).abs() < 1e-7);
    assert!(v["contact_radius"].as_f64().unwrap() > 0.3);
    // the text table names the state and the rim
    let out = elastocap()
        .args(["shoot", &data("pinned/needle.toml")])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("angle at the rim") && text.contains("Worthington number"),
        "{text}"
    );
}

/// A needle's drop is the FE's (the plate pinned at the rim): the
/// shooting's numbers within the estimates, its largest volume with its
/// estimate.
#[test]
fn solve_gives_the_fe_s_needle_drop() {
    let out = elastocap()
        .args(["solve", &data("pinned/needle.toml"), "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let (_, s, _) = shoot_json(&data("pinned/needle.toml"));
    assert_eq!(v["method"], "fe (needle)");
    assert!(v.get("solver").is_none());
    for q in [
        "apex_curvature",
        "apex_height",
        "theta_d_deg",
        "drop_area",
        "max_volume",
    ] {
        let (a, b) = (v[q].as_f64().unwrap(), s[q].as_f64().unwrap());
        let e = v["errors"][q].as_f64().unwrap();
        assert!((a - b).abs() <= 3.0 * e, "{q}: {a} vs {b} +- {e}");
    }
    assert_eq!(v["worthington"], s["worthington"]);
    // a line that slides (plane.toml advances) is the FE's
    let out = elastocap()
        .args(["solve", &data("pinned/plane.toml"), "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (v["method"].as_str(), v["contact_state"].as_str()),
        (Some("fe"), Some("advancing"))
    );
    let (_, s, _) = shoot_json(&data("pinned/plane.toml"));
    let (a, b) = (
        v["theta_d_deg"].as_f64().unwrap(),
        s["theta_d_deg"].as_f64().unwrap(),
    );
    assert!(
        (a - b).abs() <= 3.0 * v["errors"]["theta_d_deg"].as_f64().unwrap(),
        "{a} vs {b}"
    );
    // --all-branches (free lines' starts) is refused before solving
    let out = elastocap()
        .arg("solve")
        .arg(data("pinned/needle.toml"))
        .arg("--all-branches")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--all-branches") && err.lines().count() == 1,
        "{err}"
    );
}

/// A needle drop's profile and plot are in the needle's units: the rim at
/// (1, 0), the apex at the reported apex height, the drop wider than the
/// needle, and the volume the profile encloses the scene's.
#[test]
fn a_needle_drop_s_profile_hangs_from_the_rim_in_needle_units() {
    let dir = std::env::temp_dir().join(format!("elastocap-needle-profile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, png) = (dir.join("p.csv"), dir.join("p.svg"));
    let out = elastocap()
        .arg("solve")
        .arg(data("pinned/needle.toml"))
        .arg("--json")
        .arg("--profile")
        .arg(&csv)
        .arg("--plot")
        .arg(&png)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let (r, z) = (col("r"), col("z"));
    let pts: Vec<[f64; 2]> = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            [f[r].parse().unwrap(), f[z].parse().unwrap()]
        })
        .collect();
    assert!(pts.len() > 100, "{} rows", pts.len());
    let (apex, rim) = (pts[0], pts[pts.len() - 1]);
    assert_eq!(apex[0], 0.0);
    // (the report is extrapolated over the levels, the profile the mesh's)
    let h = v["apex_height"].as_f64().unwrap();
    assert!((apex[1] - h).abs() < 1e-4 * h.abs(), "{apex:?} vs {h}");
    assert!(
        (rim[0] - 1.0).abs() < 1e-12 && rim[1].abs() < 1e-12,
        "{rim:?}"
    );
    let widest = pts.iter().map(|p| p[0]).fold(0.0, f64::max);
    assert!(widest > 1.5, "widest {widest}");
    // the enclosed volume: sum of pi r^2 dz over the profile (trapezoid)
    let vol: f64 = pts
        .windows(2)
        .map(|w| {
            std::f64::consts::PI * 0.5 * (w[0][0].powi(2) + w[1][0].powi(2)) * (w[1][1] - w[0][1])
        })
        .sum();
    assert!((vol - 180.0).abs() < 0.05, "volume {vol}");
    let svg = std::fs::read_to_string(&png).unwrap();
    assert!(
        svg.contains("needle") && svg.contains("Wo"),
        "the plot names the needle"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A line that holds (pinned on a membrane or a plane) is the FE's own
/// constrained minimum, reported like any FE solve with its estimates.
#[test]
fn solve_gives_the_fe_s_pinned_line() {
    let out = elastocap()
        .args(["solve", &data("pinned/membrane.toml"), "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["method"], "fe");
    assert!(v.get("solver").is_none());
    assert_eq!(v["contact_state"], "pinned");
    assert_eq!(v["contact_reference"], 0.3);
    let (_, s, _) = shoot_json(&data("pinned/membrane.toml"));
    for q in [
        "pinning_force",
        "stretch_jump_signed",
        "theta_d_deg",
        "contact_radius",
    ] {
        let (a, b) = (v[q].as_f64().unwrap(), s[q].as_f64().unwrap());
        let e = v["errors"][q].as_f64().unwrap();
        assert!(
            (a - b).abs() <= 3.0 * e && e < 1e-3,
            "{q}: {a} vs {b} +- {e}"
        );
    }
    // the plane pinned without its angles: the pinned state, f = cos theta_Y - cos theta_d
    let dir = scratch_dir("pinned-plane");
    let path = dir.join("plane.toml");
    let text = std::fs::read_to_string(data("pinned/plane.toml")).unwrap();
    let text: String = text
        .lines()
        .filter(|l| !l.contains("ing_angle_deg = "))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&path, text).unwrap();
    let out = elastocap()
        .args(["solve", path.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (v["method"].as_str(), v["contact_state"].as_str()),
        (Some("fe"), Some("pinned"))
    );
    let th = v["theta_d_deg"].as_f64().unwrap().to_radians();
    let f = v["pinning_force"].as_f64().unwrap();
    assert!(
        (f - (45f64.to_radians().cos() - th.cos())).abs() < 1e-6,
        "{f}"
    );
    // --all-branches has no pinned starts: refused in one line
    let out = elastocap()
        .args(["solve", &data("pinned/membrane.toml"), "--all-branches"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1);
}

#[test]
fn verify_compares_the_pinned_states_the_fe_has() {
    let run = |p: &str| {
        let out = elastocap()
            .args(["verify", &data(p), "--json"])
            .output()
            .unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap_or_default();
        (
            out.status.code(),
            v,
            String::from_utf8_lossy(&out.stderr).to_string(),
        )
    };
    // pinned on a membrane: the FE's pinned solve
    let (code, v, err) = run("pinned/membrane.toml");
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(v["outcome"], "agree");
    let rows = v["comparison"].as_array().unwrap();
    let f = rows
        .iter()
        .find(|r| r["quantity"] == "pinning_force")
        .unwrap();
    assert!(f["pass"].as_bool().unwrap() && f["difference"].as_f64().unwrap() < 1e-5);
    // the multiplier: -(dH_T/dA)/(2 pi a) of the FE's pinned solves, beside f
    let by_h = v["fe_energy_derivative_force"].as_f64().unwrap();
    assert!(
        (by_h - f["shooting"].as_f64().unwrap()).abs() < 1e-4,
        "{by_h}"
    );
    // sliding on a plane: the FE's sliding state, the same state
    let (code, v, err) = run("pinned/plane.toml");
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(v["shooting"]["contact_state"], "advancing");
    assert_eq!(v["fe"]["contact_state"], "advancing");
    // a needle: the FE's plate pinned at the rim against the shooting's needle
    let (code, v, err) = run("pinned/needle.toml");
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(v["outcome"], "agree");
    assert_eq!(v["fe"]["method"], "fe (needle)");
    let rows = v["comparison"].as_array().unwrap();
    let apex = rows
        .iter()
        .find(|r| r["quantity"] == "apex_curvature")
        .unwrap();
    assert!(apex["difference"].as_f64().unwrap() < 1e-8, "{apex}");
}

#[test]
fn a_hysteresis_cycle_sticks_and_slides() {
    let dir = scratch_dir("pinned-cycle");
    let out = elastocap()
        .args([
            "sweep",
            &data("pinned/hysteresis-plane.toml"),
            "--hysteresis",
        ])
        .args([
            "--vary",
            "drop.volume=0.05:0.02:31;0.02:0.06:41",
            "--json",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["solver"], "fe");
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 71); // the turning volume once
    let mut stages: Vec<&str> = rows
        .iter()
        .map(|r| r["contact_state"].as_str().unwrap())
        .collect();
    stages.dedup();
    assert_eq!(
        stages,
        ["free", "pinned", "receding", "pinned", "advancing"]
    );
    for r in rows {
        let th = r["theta_d_deg"].as_f64().unwrap();
        match r["contact_state"].as_str().unwrap() {
            "receding" | "advancing" => {
                let bound = if r["contact_state"] == "receding" {
                    30.0
                } else {
                    60.0
                };
                let e = r["errors"]["theta_d_deg"].as_f64().unwrap();
                assert!((th - bound).abs() <= 3.0 * e && e < 1e-3, "{th} +- {e}");
            }
            "pinned" => assert!((30.0..=60.0).contains(&th)),
            _ => {}
        }
    }
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 72);
    assert!(csv.starts_with("volume,contact_state,"));
    // a membrane's cycle: pinned, receding, pinned, advancing; the signed
    // stretch jump changes sign where the pinned path passes the free A
    let out = elastocap()
        .args([
            "sweep",
            &data("pinned/hysteresis-membrane.toml"),
            "--hysteresis",
        ])
        .args(["--vary", "drop.volume=0.05:0.02:16;0.02:0.06:21", "--json"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v["rows"].as_array().unwrap();
    let mut stages: Vec<&str> = rows
        .iter()
        .map(|r| r["contact_state"].as_str().unwrap())
        .collect();
    stages.dedup();
    assert_eq!(
        stages,
        ["free", "pinned", "receding", "pinned", "advancing"]
    );
    let jumps: Vec<f64> = rows
        .iter()
        .filter(|r| r["contact_state"] == "pinned")
        .map(|r| r["stretch_jump_signed"].as_f64().unwrap())
        .collect();
    assert!(jumps.iter().any(|&j| j < -0.1) && jumps.iter().any(|&j| j > 0.1));
    // bad input: a volume spec that is not one, another field, a flag of FE sweeps
    for extra in [
        vec!["--vary", "drop.volume=0.05:0.02"],
        vec!["--vary", "membrane.pretension=1:2:3"],
        vec!["--vary", "drop.volume=0.05:0.02:3", "--through-folds"],
    ] {
        let out = elastocap()
            .args([
                "sweep",
                &data("pinned/hysteresis-plane.toml"),
                "--hysteresis",
                "--json",
            ])
            .args(&extra)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{extra:?}");
        assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1);
    }
}

#[test]
fn the_fe_commands_refuse_what_only_the_shooting_solves() {
    for args in [
        vec!["family", "--contact-reference", "0.1:0.3:3"],
        vec!["sweep", "--vary", "drop.volume=100:200:3"],
    ] {
        let mut cmd = elastocap();
        cmd.arg(args[0])
            .arg(data("pinned/needle.toml"))
            .args(&args[1..]);
        if args[0] == "sweep" {
            cmd.arg("--out").arg(scratch_dir("pinned-sweep"));
        }
        let out = cmd.output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.contains("substrate.needle = true") && err.contains("elastocap shoot"),
            "{err}"
        );
    }
    let out = elastocap()
        .args([
            "family",
            &data("pinned/membrane.toml"),
            "--contact-reference",
            "0.1:0.3:3",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("contact.pinned = true"));
}

#[test]
fn a_needle_drop_past_its_largest_volume_detaches() {
    let dir = scratch_dir("pinned-detach");
    let path = dir.join("big.toml");
    std::fs::write(
        &path,
        "kind = \"pendent\"\n[drop]\nvolume = 400\n[substrate]\nneedle = true\n[gravity]\nomega2 = 0.0175\n",
    )
    .unwrap();
    let (code, v, err) = shoot_json(path.to_str().unwrap());
    assert_eq!(code, Some(1), "{err}");
    assert_eq!(v["status"], "no equilibrium");
    assert_eq!(v["reason"]["reason"], "fold");
    assert!(
        err.contains("V_max = 295.59") && err.contains("detach"),
        "{err}"
    );
    // the FE's solve: the same typed fold, its limit with an estimate
    let out = elastocap()
        .args(["solve", path.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "no equilibrium");
    assert_eq!(v["reason"]["reason"], "fold");
    assert_eq!(v["reason"]["requested"], 400.0);
    let (l, e) = (
        v["reason"]["limit"].as_f64().unwrap(),
        v["reason"]["limit_error"].as_f64().unwrap(),
    );
    assert!(
        (l - 295.5917239669).abs() <= 3.0 * e && e < 1e-3,
        "{l} +- {e}"
    );
    assert!(
        err.contains("V_max = 295.59") && err.contains("detach"),
        "{err}"
    );
}

#[test]
fn a_free_scene_reports_no_contact_fields() {
    let (code, v, _) = shoot_json(&data("default.toml"));
    assert_eq!(code, Some(0));
    assert!(v.get("contact_state").is_none() && v.get("pinning_force").is_none());
    let out = elastocap().args(["solve", "--json"]).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v.get("contact_state").is_none());
}
