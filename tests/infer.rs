//! `elastocap infer` and the SI-unit scenes on the command line: the
//! README example from a fresh clone, the `--json` shape, exit codes and
//! one-line errors naming the field, the plot, and `solve` on the shipped
//! SI scenes.

mod common;
use common::{elastocap, scratch_dir};

fn data(path: &str) -> String {
    format!("{}/../../data/{path}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn the_readme_example_converges_with_the_documented_json() {
    let out = elastocap()
        .args(["infer", &data("scenes/default.toml"), "--measured"])
        .arg(data("measured/two-pretensions.toml"))
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "converged");
    for k in ["surface.gamma_sl", "surface.gamma_sv"] {
        let e = &v["estimates"][k];
        assert!(e["value"].is_f64() && e["std_error"].is_f64(), "{e}");
        assert_eq!(e["at_bound"], false);
    }
    // the data were made with gamma_sv = 0.45, gamma_sl = 0.2
    let gsv = v["estimates"]["surface.gamma_sv"]["value"]
        .as_f64()
        .unwrap();
    let se = v["estimates"]["surface.gamma_sv"]["std_error"]
        .as_f64()
        .unwrap();
    assert!((gsv - 0.45).abs() < 3.0 * se, "{gsv} +- {se}");
    let c = v["correlation"]["surface.gamma_sl"]["surface.gamma_sv"]
        .as_f64()
        .unwrap();
    assert!(c > 0.9 && c <= 1.0, "{c}");
    assert!(v["chi2_reduced"].is_f64());
    let res = v["residuals"].as_array().unwrap();
    assert_eq!(res.len(), 4);
    for f in [
        "experiment",
        "quantity",
        "measured",
        "fitted",
        "sd",
        "normalized",
    ] {
        assert!(res[0].get(f).is_some(), "missing {f}");
    }
    assert!(v["iterations"].as_u64().unwrap() >= 1);
}

#[test]
fn a_bad_measured_file_is_one_line_naming_the_field_exit_2() {
    let dir = scratch_dir("bad");
    for (text, needle) in [
        (
            "[[experiment]]\ntheta_d_deg = [46.1, 0.05]\nthetawm = [1, 2]\n[free]\n\"surface.gamma_sv\" = []\n",
            "experiment[1].thetawm",
        ),
        (
            "[[experiment]]\ntheta_d_deg = [46.1, -1]\n[free]\n\"surface.gamma_sv\" = []\n",
            "experiment[1].theta_d_deg sd",
        ),
        (
            "[[experiment]]\ntheta_d_deg = [46.1, 0.1]\n[free]\n\"surface.gama\" = []\n",
            "surface.gama",
        ),
        (
            "[[experiment]]\npretension = 0.5\ntheta_d_deg = [46.1, 0.1]\n[free]\n\"surface.gamma_sv\" = []\n",
            "experiment[1]",
        ),
        // the default scene's I2 membrane: alpha0 does not shape the drop
        (
            "[[experiment]]\ntheta_d_deg = [46.1, 0.1]\n[free]\n\"membrane.alpha0\" = []\n",
            "membrane.alpha0 cannot be identified on experiment 1's I2 membrane",
        ),
    ] {
        let path = dir.join("m.toml");
        std::fs::write(&path, text).unwrap();
        let out = elastocap()
            .args(["infer", "--measured"])
            .arg(&path)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{text}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{needle}: {err}");
    }
    let out = elastocap()
        .args(["infer", "--measured", "/nonexistent/m.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn an_unidentifiable_set_up_exits_1_naming_the_combination() {
    let dir = scratch_dir("unid");
    let path = dir.join("m.toml");
    std::fs::write(
        &path,
        "[[experiment]]\npretension = 20.0\ntheta_d_deg = [74.2, 0.05]\ntheta_wm_deg = [3.5, 0.05]\n\
         contact_radius = [0.34, 0.001]\n[free]\n\"surface.gamma_sv\" = []\n\"surface.gamma_sl\" = []\n",
    )
    .unwrap();
    let out = elastocap()
        .args(["infer", "--elements-not-an-option"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = elastocap()
        .args(["infer", "--measured"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unidentifiable")
            && err.contains("surface.gamma_sl + 0.")
            && err.contains("surface.gamma_sv"),
        "{err}"
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("unidentifiable"));
}

#[test]
fn the_plot_of_data_vs_fit_is_written() {
    let dir = scratch_dir("plot");
    let png = dir.join("fit.png");
    let out = elastocap()
        .args(["infer", &data("scenes/default.toml"), "--measured"])
        .arg(data("measured/two-pretensions.toml"))
        .arg("--plot")
        .arg(&png)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
}

#[test]
fn solve_prints_the_si_conversion_and_si_results() {
    for scene in ["si/water-pdms.toml", "si/glycerol-ecoflex.toml"] {
        let path = data(&format!("scenes/{scene}"));
        let out = elastocap().args(["solve", &path]).output().unwrap();
        assert!(
            out.status.success(),
            "{scene}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            text.contains("gravity.omega2") && text.contains("rho g r0^2 / gamma"),
            "{text}"
        );
        assert!(
            text.contains("T_wm [N/m]") && text.contains("contact radius a [mm]"),
            "{text}"
        );
        let out = elastocap()
            .args(["solve", &path, "--json"])
            .output()
            .unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["status"], "converged");
        let si = &v["si"];
        let r0 = v["units"]["units"]["r0_m"].as_f64().unwrap();
        let a = v["contact_radius"].as_f64().unwrap();
        assert!((si["contact_radius_mm"].as_f64().unwrap() - a * r0 * 1e3).abs() < 1e-12);
        let gamma = v["units"]["units"]["gamma_n_m"].as_f64().unwrap();
        let t = v["t_wm"].as_f64().unwrap();
        assert!((si["t_wm_n_m"].as_f64().unwrap() - t * gamma).abs() < 1e-15);
    }
    // the SI water drop is the nondimensional scene it converts to
    let water =
        elastocap_model::Scene::from_file(std::path::Path::new(&data("scenes/si/water-pdms.toml")))
            .unwrap();
    assert!((water.gravity() - 997.0 * 9.81 * 0.005f64.powi(2) / 0.072).abs() < 1e-14);
    // unknown fields in [units] are refused with their name
    let dir = scratch_dir("units");
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "kind = \"sessile\"\n[units]\nr0_m = 0.005\ngamma_n_m = 0.072\nvolume_ml = 5\n\
         [membrane]\npretension = 1.5\n",
    )
    .unwrap();
    let out = elastocap().arg("solve").arg(&bad).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("units.volume_ml"));
}

#[test]
fn an_si_scene_is_fitted_from_si_measurements_with_si_estimates() {
    let out = elastocap()
        .args(["infer", &data("scenes/si/water-pdms.toml"), "--measured"])
        .arg(data("measured/water-pdms-si.toml"))
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "converged");
    // the data were made with gamma_sv = 0.022 N/m, gamma_sl = 0.0475 N/m
    for (k, truth) in [("surface.gamma_sv", 0.022), ("surface.gamma_sl", 0.0475)] {
        let e = &v["estimates"][k];
        let si = &e["si"];
        assert_eq!(si["unit"], "N/m");
        let (x, se) = (
            si["value"].as_f64().unwrap(),
            si["std_error"].as_f64().unwrap(),
        );
        assert!((x - truth).abs() < 3.0 * se, "{k}: {x} +- {se}");
        // SI and nondimensional agree through gamma = 0.072 N/m
        assert!((x - 0.072 * e["value"].as_f64().unwrap()).abs() < 1e-15);
        let de = e["discretization_error"].as_f64().unwrap();
        assert!(
            de > 0.0 && de < 0.2 * e["std_error"].as_f64().unwrap(),
            "{de}"
        );
    }
    // contact_radius_mm = [1.270, 0.005] with r0 = 5 mm: 0.254 by r0
    let a = v["residuals"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["quantity"] == "contact_radius")
        .unwrap();
    assert!((a["measured"].as_f64().unwrap() - 0.254).abs() < 1e-15);
    assert!((a["sd"].as_f64().unwrap() - 0.001).abs() < 1e-15);
    // and back in the file's mm, with the SI names of the unknowns
    assert_eq!(a["si"]["unit"], "mm");
    assert!((a["si"]["measured"].as_f64().unwrap() - 1.270).abs() < 1e-15);
    assert_eq!(
        v["estimates"]["surface.gamma_sv"]["si"]["name"],
        "surface.gamma_sv_n_m"
    );
    assert!(v["residuals"][0]["si"].is_null(), "an angle has no SI form");
    assert!(v["discretization"]["method"]
        .as_str()
        .unwrap()
        .starts_with("richardson 400/200/100"));
}

#[test]
fn a_profile_from_solve_is_fitted_and_plotted_on_the_shape() {
    // `solve --profile` writes a CSV the measured file reads as it is
    let dir = scratch_dir("profile");
    let csv = dir.join("profile.csv");
    let out = elastocap()
        .args(["solve", &data("scenes/default.toml"), "--profile"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(out.status.success());
    std::fs::write(
        dir.join("m.toml"),
        "[[experiment]]\npretension = 1.7\nprofile = \"profile.csv\"\nprofile_sd = 0.002\n\
         [free]\n\"membrane.pretension\" = []\n",
    )
    .unwrap();
    let png = dir.join("fit.png");
    let out = elastocap()
        .args(["infer", &data("scenes/default.toml"), "--measured"])
        .arg(dir.join("m.toml"))
        .arg("--json")
        .arg("--plot")
        .arg(&png)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "converged");
    let e = &v["estimates"]["membrane.pretension"];
    let (x, se) = (
        e["value"].as_f64().unwrap(),
        e["std_error"].as_f64().unwrap(),
    );
    assert_eq!(e["start"].as_f64().unwrap(), 1.7);
    assert!((x - 1.5).abs() < 1e-6 && se < 0.01, "{x} +- {se}");
    assert!(v["residuals"].as_array().unwrap().len() > 300);
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
}

/// Issue 18 (8): data the model cannot explain are said so — a `poor
/// fit` with its chi^2 p-value and exit 1 — and the docs' example of the
/// measured file is a good fit (the same numbers as the shipped file).
#[test]
fn a_poor_fit_is_said_so_and_the_docs_example_fits() {
    let out = elastocap()
        .args(["infer", "--json", "--measured"])
        .arg(data("measured/inconsistent.toml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "poor fit", "{v}");
    let p = v["chi2_p_value"].as_f64().unwrap();
    assert!(p < 1e-3, "{p}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("p-value") && err.contains("+10.3 sd"), "{err}");
    // estimates are still reported
    assert!(v["estimates"]["surface.gamma_sv"]["value"].is_f64());
    // the example of docs/inverse.md's "The measured file"
    let docs = std::fs::read_to_string(format!(
        "{}/../../docs/inverse.md",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let section = docs.split("## The measured file").nth(1).unwrap();
    let example = section
        .split("```toml\n")
        .nth(1)
        .and_then(|t| t.split("```").next())
        .unwrap();
    let dir = scratch_dir("docs-example");
    let path = dir.join("m.toml");
    std::fs::write(&path, example).unwrap();
    let out = elastocap()
        .args(["infer", "--json", "--measured"])
        .arg(&path)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(0), "{v}");
    assert_eq!(v["status"], "converged");
    assert!(v["chi2_p_value"].as_f64().unwrap() > 0.05, "{v}");
    for r in v["residuals"].as_array().unwrap() {
        assert!(r["normalized"].as_f64().unwrap().abs() < 3.0, "{r}");
    }
}
