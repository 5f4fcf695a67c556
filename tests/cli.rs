//! The command line: the default scene, JSON fields, bad input.

mod common;
use common::{elastocap, scratch_dir};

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
        .args(["solve", "--elements", "400", "--profile"])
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
        .args([
            "work-precision",
            "--meshes",
            "100,200,400",
            "--rtols",
            "1e-6",
            "--repeats",
            "1",
            "--no-tolerance-route",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rungs = v["fe"].as_array().unwrap();
    assert_eq!(rungs.len(), 3);
    let e: Vec<f64> = rungs
        .iter()
        .map(|r| r["raw"]["theta_d"]["error"].as_f64().unwrap())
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

/// Issue 8 item 6: the smaller dishonesties of main, each fixed.
#[test]
fn family_ranges_are_bounded_and_rows_carry_their_status() {
    for bad in ["1e-300:0.35:2", "0.3:0.999999999:2", "0.3:0.4:100000000"] {
        let out = elastocap()
            .args(["family", "--contact-reference", bad])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{bad}");
    }
    let out = elastocap()
        .args(["family", "--contact-reference", "0.01:0.99:6", "--json"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for m in v.as_array().unwrap() {
        assert!(m["status"].is_string() && m["volume"].is_number());
        // an equilibrium, resolved or not (the status says which), has
        // numbers; a member that did not converge shows none as if it had
        let equilibrium = m["status"] == "converged" || m["status"] == "not resolved";
        assert_eq!(m["theta_d_deg"].is_number(), equilibrium, "{m}");
        // the shooting column is the member with the same A
        if let Some(a) = m["shooting_contact_reference"].as_f64() {
            assert!((a - m["contact_reference"].as_f64().unwrap()).abs() < 1e-8);
        }
    }
}

#[test]
fn argument_errors_are_one_line_naming_what_is_allowed() {
    let cases: [(&[&str], &str); 5] = [
        (&["solve", "--elements", "-1"], "from 24 to 1000000"),
        (&["sweep", "--elements", "many"], "from 24 to 1000000"),
        (&["solve", "--bogus"], "`elastocap solve --help`"),
        (&["fit-image", "a.png", "--threads", "0"], "1..=1024"),
        (&["nonsense"], "`elastocap --help`"),
    ];
    for (args, says) in cases {
        let out = elastocap().args(args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(says),
            "{args:?}: {err}"
        );
    }
    // help is not an error
    let out = elastocap().args(["solve", "--help"]).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("--elements"));
}

#[test]
fn a_closed_pipe_ends_quietly() {
    use std::io::Read;
    use std::process::Stdio;
    let mut child = elastocap()
        .args(["family", "--contact-reference", "0.34:0.37:30"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 64];
    child
        .stdout
        .as_mut()
        .unwrap()
        .read_exact(&mut first)
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn shooting_reports_no_fake_inertia_and_all_branches_lists_each_point_once() {
    let out = elastocap().args(["shoot", "--json"]).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["kkt_negative_eigenvalues"].is_null() && v["elements"].is_null());
    assert!(v["errors"]["theta_d_deg"].is_number());
    let scene = data("pendent.toml");
    let out = elastocap()
        .args([
            "solve",
            "--all-branches",
            "--json",
            "--elements",
            "100",
            &scene,
        ])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let pts = v.as_array().unwrap();
    for (i, a) in pts.iter().enumerate() {
        for b in &pts[i + 1..] {
            let (ta, tb) = (
                a["theta_d_deg"].as_f64().unwrap(),
                b["theta_d_deg"].as_f64().unwrap(),
            );
            assert!(
                (ta - tb).abs() > 1e-2,
                "one stationary point listed twice: {ta} {tb}"
            );
        }
    }
    // --profile with --all-branches is refused, not ignored
    let out = elastocap()
        .args([
            "solve",
            "--all-branches",
            "--profile",
            "/tmp/never.csv",
            &scene,
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn refusals_read_well() {
    let dir = scratch_dir("refusals");
    // a tiny V_max is printed with its digits, not as 0.000000
    let path = dir.join("tiny-vmax.toml");
    std::fs::write(
        &path,
        "kind = \"pendent\"\n[drop]\nvolume = 0.1\n[membrane]\npretension = 1.5\n[surface]\ngamma_sv = 0.25\nyoung_angle_deg = 160\n[gravity]\nomega2 = 100\n",
    )
    .unwrap();
    let out = elastocap().arg("solve").arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        err.contains("V_max = 4.") && err.contains("e-5") && !err.contains("0.000000"),
        "{err}"
    );
    // a huge drop is a physical outcome, not "too large for a cap guess"
    let path = dir.join("huge.toml");
    std::fs::write(
        &path,
        "kind = \"sessile\"\n[drop]\nvolume = 1e6\n[membrane]\npretension = 1.5\n",
    )
    .unwrap();
    let out = elastocap()
        .args(["solve", "--json"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["reason"]["reason"], "reaches_clamp", "{v}");
    // a float where a count belongs is shown as written
    let path = dir.join("float-count.toml");
    std::fs::write(
        &path,
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n[mesh]\nelements = 400.0\n",
    )
    .unwrap();
    let out = elastocap().arg("solve").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("400.0"));
    // an endless file is refused at once
    if std::path::Path::new("/dev/zero").exists() {
        let t = std::time::Instant::now();
        let out = elastocap().args(["solve", "/dev/zero"]).output().unwrap();
        assert_eq!(out.status.code(), Some(2));
        assert!(t.elapsed().as_secs_f64() < 5.0);
    }
}

#[test]
fn verify_passes_on_every_shipped_scene_with_an_equilibrium() {
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(data(""))
        .unwrap()
        .chain(std::fs::read_dir(data("hard")).unwrap())
        .chain(std::fs::read_dir(data("si")).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    for f in files {
        let Ok(scene) = elastocap_model::Scene::from_file(&f) else {
            continue; // the catalog's refused scenes
        };
        let (sol, _) = elastocap_fe::solve(&scene).unwrap();
        let out = elastocap().arg("verify").arg(&f).output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        if sol.converged() {
            assert!(out.status.success(), "{}: {text}", f.display());
        } else {
            assert!(
                text.contains("same physical reason"),
                "{}: {text}",
                f.display()
            );
        }
    }
}

/// Issue 11 on the command line: a rigid substrate's profile is the drop
/// alone with its arc length; verify of a general membrane with gravity
/// compares the FE against the general-membrane shooting with gravity.
#[test]
fn rigid_profile_and_general_verify_with_gravity() {
    let dir = scratch_dir("issue11");
    let out = elastocap()
        .args(["solve", &data("rigid.toml"), "--profile"])
        .arg(dir.join("p.csv"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("p.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("part,r,z,R,lambda_s,lambda_phi,s,"));
    let rows: Vec<&str> = lines.collect();
    assert!(rows.len() > 300 && rows.iter().all(|l| l.starts_with("drop,")));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("apex height") && text.contains("rigid plane"),
        "{text}"
    );
    let scene = dir.join("nh.toml");
    std::fs::write(
        &scene,
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\nmaterial = \"neo-hookean\"\nalpha0 = 2\n[gravity]\nomega2 = 10\n",
    )
    .unwrap();
    // a general membrane with gravity: verified against the general shooting
    let out = elastocap().arg("verify").arg(&scene).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("(2.3) with gravity omega2 = 10")
            && text.contains("apex_height")
            && text.contains("all quantities agree within the error estimates"),
        "{text}"
    );
}

/// Issue 18: a given element count is solved as it is; a state it does not
/// resolve is `not resolved` (exit 1) with the element count, the observed
/// orders and what to change, in the JSON and on stderr.
#[test]
fn a_given_mesh_that_does_not_resolve_the_state_exits_1() {
    let out = elastocap()
        .args(["solve", "--elements", "48", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "not resolved");
    assert_eq!(v["not_resolved"]["elements"], 48);
    assert_eq!(v["not_resolved"]["cause"], "given_mesh");
    assert_eq!(v["not_resolved"]["suggested_elements"], 96);
    assert!(!v["not_resolved"]["quantities"]
        .as_array()
        .unwrap()
        .is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("not resolved") && err.contains("--elements 96"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    // the plain solve of the same scene is resolved: exit 0
    let out = elastocap().args(["solve", "--json"]).output().unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "converged");
    assert_eq!(v["errors"]["asymptotic"], true);
}

/// Issue 18 (7): `shoot` shoots a general membrane as `verify` does (the
/// general-membrane equations (2.3)), and a refusal with `--json` prints
/// the shape `solve --json` prints: the status, the typed reason and
/// `null` quantities.
#[test]
fn shoot_takes_general_membranes_and_a_json_refusal_has_the_solve_shape() {
    for f in ["mooney-rivlin.toml", "mooney-rivlin-gravity.toml"] {
        let out = elastocap()
            .args(["shoot", "--json", &data(f)])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{f}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["method"], "general-membrane shooting", "{f}");
        assert_eq!(v["status"], "converged");
        let theta = v["theta_d_deg"].as_f64().unwrap();
        assert!(theta > 0.0 && theta < 180.0, "{f}: {theta}");
        assert!(v["contact_line"]["wet"]["t_s"].is_number(), "{f}");
        assert!(v["errors"]["theta_d_deg"].is_number(), "{f}");
        // the same numbers as verify's shooting column
        let out = elastocap()
            .args(["verify", "--json", &data(f)])
            .output()
            .unwrap();
        let w: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let row = w["comparison"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["quantity"] == "theta_d_deg")
            .unwrap()
            .clone();
        assert_eq!(row["shooting"].as_f64().unwrap(), theta, "{f}");
        let text = elastocap().args(["shoot", &data(f)]).output().unwrap();
        assert!(text.status.success());
        assert!(String::from_utf8_lossy(&text.stdout).contains("general-membrane shooting"));
    }
    // no equilibrium: the same keys as solve --json, the same reason
    let scene = data("hard/pendent-too-large.toml");
    let sh = elastocap()
        .args(["shoot", "--json", &scene])
        .output()
        .unwrap();
    assert_eq!(sh.status.code(), Some(1));
    let s: serde_json::Value = serde_json::from_slice(&sh.stdout).expect("a JSON object");
    let fe = elastocap()
        .args(["solve", "--json", &scene])
        .output()
        .unwrap();
    let f: serde_json::Value = serde_json::from_slice(&fe.stdout).unwrap();
    assert_eq!(s["status"], "no equilibrium");
    assert_eq!(s["status"], f["status"]);
    assert_eq!(s["reason"]["reason"], f["reason"]["reason"]);
    assert_eq!(s["method"], "shooting");
    assert!(s["theta_d_deg"].is_null());
    let keys = |v: &serde_json::Value| {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.retain(|k| k != "continuation" && k != "errors");
        k.sort();
        k
    };
    assert_eq!(keys(&s), keys(&f));
    assert!(String::from_utf8_lossy(&sh.stderr).starts_with("error: shooting: "));
}

/// Issue 18 (7): two solvers that both ran out of budget do not
/// "disagree": `verify` says what happened, with its own outcome and exit 3.
#[test]
fn verify_says_both_ran_out_of_budget() {
    let dir = scratch_dir("verify-budget");
    let path = dir.join("budget.toml");
    std::fs::write(
        &path,
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n[surface]\n\
         gamma_sv = 0.5\nyoung_angle_deg = 75\n[gravity]\nomega2 = 10\n[solver]\nmax_iterations = 1\n",
    )
    .unwrap();
    let out = elastocap().arg("verify").arg(&path).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    println!("{text}");
    assert_eq!(out.status.code(), Some(3), "{text}");
    assert!(!text.contains("DISAGREE"), "{text}");
    assert!(text.contains("both solvers ran out of budget"), "{text}");
    let out = elastocap()
        .args(["verify", "--json"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["outcome"], "both_out_of_budget", "{v}");
    // an agreement has its outcome too
    let out = elastocap().args(["verify", "--json"]).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["outcome"], "agree");
}

/// Issue 18 (7): `--profile` and `--plot` into a folder that does not
/// exist are refused before the solve (no report printed, exit 2).
#[test]
fn output_paths_are_checked_before_the_solve() {
    for (flag, file) in [
        ("--profile", "/nonexistent/p.csv"),
        ("--plot", "/nonexistent/p.png"),
    ] {
        let t = std::time::Instant::now();
        let out = elastocap().args(["solve", flag, file]).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flag}: {err}");
        assert!(out.stdout.is_empty(), "{flag}: solved first");
        assert!(
            err.contains(flag) && err.contains("/nonexistent") && err.contains("does not exist"),
            "{err}"
        );
        assert_eq!(err.lines().count(), 1, "{err}");
        println!("{err} ({:.2} s)", t.elapsed().as_secs_f64());
    }
    // a folder given as the file
    let dir = scratch_dir("profile-dir");
    let out = elastocap()
        .args(["solve", "--profile"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    // a good path still works and the check leaves nothing behind
    let p = dir.join("p.csv");
    let out = elastocap()
        .args(["solve", "--profile"])
        .arg(&p)
        .output()
        .unwrap();
    assert!(out.status.success());
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, vec![std::ffi::OsString::from("p.csv")]);
}

#[test]
fn a_failed_write_of_the_results_is_an_error_line_and_a_closed_pipe_is_quiet() {
    // a full device: one line naming the failure, exit 2 (never a silent 0)
    if let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") {
        let out = elastocap()
            .args(["solve", "--json"])
            .stdout(full)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.starts_with("error: cannot write the results to stdout"),
            "{err}"
        );
        assert_eq!(err.lines().count(), 1, "{err}");
    }
    // a reader that closes early (`| head -1`): exit 0, nothing on stderr
    let mut child = elastocap()
        .args(["default-scene"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{:?}", out.status);
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Issue 18: `verify` on a state its mesh does not resolve (48 elements
/// given) says so, with no verdict (exit 3), instead of "the FE failed".
#[test]
fn verify_of_an_unresolved_state_says_not_resolved() {
    let out = elastocap()
        .args(["verify", "--elements", "48"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
    let text = String::from_utf8_lossy(&out.stdout);
    let last = text.lines().last().unwrap_or_default();
    assert!(
        last.contains("not resolved by its mesh") && !last.contains("FE failed"),
        "{text}"
    );
}

/// A state that is no equilibrium writes no profile, and says so on
/// stderr (through the log facade, which the CLI sends to stderr).
#[test]
fn no_profile_is_written_for_a_state_that_is_no_equilibrium() {
    let dir = scratch_dir("no-profile");
    let csv = dir.join("p.csv");
    let out = elastocap()
        .args(["solve", &data("hard/pendent-too-large.toml"), "--profile"])
        .arg(&csv)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("note: no profile or plot written"), "{err}");
    assert!(!csv.exists());
}
