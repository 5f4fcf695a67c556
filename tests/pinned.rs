//! Pinned contact lines and needle drops on the command line (issue 20,
//! the shooting side): `shoot` solves them and reports the line's state,
//! force and (needle) Worthington number and largest volume, in SI with
//! `[units]`; the FE commands refuse them (one line, exit 2) until the FE
//! solves them; a free scene's JSON carries no contact fields.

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

#[test]
fn the_fe_commands_refuse_what_only_the_shooting_solves() {
    for args in [
        vec!["solve"],
        vec!["verify"],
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
        .args(["solve", &data("pinned/membrane.toml")])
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
