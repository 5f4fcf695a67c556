//! The command line: the default scene, JSON fields, bad input.

use std::process::Command;

fn elastocap() -> Command {
    Command::new(env!("CARGO_BIN_EXE_elastocap"))
}

/// A fresh scratch folder for one test.
fn scratch_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("elastocap-cli-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A file under data/scenes/.
fn data(path: &str) -> String {
    format!("{}/../../data/scenes/{path}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn solve_default_scene_json_has_the_documented_fields() {
    let out = elastocap().args(["solve", "--json"]).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for f in [
        "kind",
        "volume",
        "pretension",
        "theta_d_deg",
        "theta_wm_deg",
        "theta_dm_deg",
        "t_wm",
        "t_dm",
        "t_m",
        "contact_radius",
        "contact_reference",
        "apex_curvature",
        "pressure",
        "energy",
        "stretch_s_wet",
        "stretch_s_dry",
        "stretch_jump",
        "newton_iterations",
        "kkt_residual",
        "stable",
        "elements",
        "effects",
    ] {
        assert!(v.get(f).is_some(), "missing field {f}");
    }
    assert_eq!(v["kind"], "sessile");
    assert_eq!(v["stable"], true);
    assert!(v["kkt_residual"].as_f64().unwrap() <= 1e-10);
    let effects: Vec<&str> = v["effects"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e.as_str().unwrap())
        .collect();
    assert!(effects.contains(&"gravity") && effects.contains(&"membrane_surface"));
}

#[test]
fn profile_csv_is_written() {
    let dir = scratch_dir("profile");
    let path = dir.join("profile.csv");
    let out = elastocap()
        .args(["solve", "--elements", "100", "--profile"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("part,r,z,R,lambda_s,lambda_phi"));
    assert!(
        text.lines().any(|l| l.starts_with("drop,")) && text.lines().any(|l| l.starts_with("dry,"))
    );
}

#[test]
fn bad_scenes_exit_non_zero_naming_the_field() {
    let dir = scratch_dir("bad");
    let cases = [
        ("kind = \"sessile\"\n[drop]\nvolume = -1\n[membrane]\npretension = 1.5\n", "drop.volume"),
        ("kind = \"sessile\"\n[drop]\nvolume = 0.05\nvolum = 2\n[membrane]\npretension = 1.5\n", "volum"),
        ("kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 0.8\n[surface]\ngamma_sv = 0.5\ngamma_sl = 0.5\n", "compression"),
        ("kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 3\n[surface]\ngamma_sv = 1.5\ngamma_sl = 0.2\n", "wetting"),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        let path = dir.join(format!("bad{i}.toml"));
        std::fs::write(&path, text).unwrap();
        let out = elastocap().arg("solve").arg(&path).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "case {i}");
        let err = String::from_utf8_lossy(&out.stderr).to_lowercase();
        assert!(err.contains(needle), "case {i}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    }
}

#[test]
fn shoot_verify_family_and_branches_commands() {
    let out = elastocap().args(["shoot", "--json"]).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["method"], "shooting");

    let out = elastocap().args(["verify", "--json"]).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["all_pass"], true);
    assert!(v["comparison"].as_array().unwrap().len() >= 6);

    let out = elastocap()
        .args(["family", "--contact-reference", "0.34:0.37:4", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let members = v.as_array().unwrap();
    assert_eq!(members.len(), 4);
    for m in members {
        for f in ["contact_reference", "theta_d_deg", "stretch_jump", "energy"] {
            assert!(m[f].is_number(), "{f}");
        }
    }

    let scene = data("pendent.toml");
    let out = elastocap()
        .args(["solve", "--all-branches", "--json", &scene])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let pts = v.as_array().unwrap();
    assert!(pts.len() >= 2);
    let e: Vec<f64> = pts.iter().map(|p| p["energy"].as_f64().unwrap()).collect();
    assert!(e.windows(2).all(|w| w[0] <= w[1]), "lowest energy first");
    assert_eq!(pts[0]["stable"], true);
}

#[test]
fn no_equilibrium_is_a_non_zero_exit_with_the_reason() {
    let scene = data("hard/pendent-too-large.toml");
    let out = elastocap().args(["solve", &scene]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("maximum volume") && err.contains("detaches"),
        "{err}"
    );
    let scene = data("hard/neumann-edge-open.toml");
    let out = elastocap().args(["solve", &scene]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("engulf"));
}

#[test]
fn work_precision_ladder_converges() {
    let out = elastocap()
        .args(["work-precision", "--meshes", "100,200,400", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rungs = v.as_array().unwrap();
    assert_eq!(rungs.len(), 3);
    let e: Vec<f64> = rungs
        .iter()
        .map(|r| r["theta_d"].as_f64().unwrap())
        .collect();
    assert!(
        e[0] > 3.0 * e[1] && e[1] > 3.0 * e[2],
        "second order: {e:?}"
    );
}

#[test]
fn bounded_work_ends_with_a_status_and_the_last_residual() {
    let dir = scratch_dir("bounded");
    for (table, needle) in [
        ("time_limit_s = 0.0005", "wall-clock limit"),
        ("max_iterations = 2", "maximum iterations"),
    ] {
        let path = dir.join("bounded.toml");
        std::fs::write(
            &path,
            format!("kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n[mesh]\nelements = 3200\n[solver]\n{table}\n"),
        )
        .unwrap();
        let out = elastocap()
            .args(["solve", "--json"])
            .arg(&path)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{table}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(needle) && err.contains("residual"),
            "{table}: {err}"
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert!(v["kkt_residual"].as_f64().unwrap().is_finite());
    }
}
