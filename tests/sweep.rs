//! Issue 9: `elastocap sweep` — paths equal to cold solves, the pendent
//! fold located, the far branch followed, shard + merge equal to the
//! whole run, failed points kept in place, exit codes, figures.

mod common;
use common::*;

use std::path::{Path, PathBuf};
use std::process::Output;

use elastocap_app::sweep::{compute, Plan, Vary, TIMING_COLUMN};
use elastocap_model::{Parameter, Scene, Status};

fn run(args: &[&str]) -> Output {
    elastocap().args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A file under data/scenes/.
fn data_scene(path: &str) -> String {
    format!("{}/../../data/scenes/{path}", env!("CARGO_MANIFEST_DIR"))
}

/// The paper's pendent setting (T0 1.5, gamma_sv 0.5, Young 75, omega2 10).
fn pendent(elements: usize) -> Scene {
    scene_with("pendent", 0.1, 1.5, YOUNG75, Some(10.0))
        .with_elements(elements)
        .unwrap()
}

fn write_scene(dir: &Path, scene: &Scene) -> PathBuf {
    let p = dir.join("scene.toml");
    std::fs::write(&p, scene.to_toml_string()).unwrap();
    p
}

fn vary(parameter: Parameter, start: f64, end: f64, count: usize) -> Vary {
    Vary {
        parameter,
        start,
        end,
        count,
        log: false,
    }
}

/// sweep.csv without the timing column.
fn csv_without_timing(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let t = header.iter().position(|h| *h == TIMING_COLUMN).unwrap();
    text.lines()
        .map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            cells.remove(t);
            cells.join(",")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn a_path_of_30_points_equals_cold_solves() {
    let scene = Scene::default_scene().with_elements(400).unwrap();
    let plan = Plan {
        inner: vary(Parameter::Volume, 0.02, 0.1, 30),
        outer: None,
        through_folds: false,
    };
    let lines = compute(&scene, &plan, None, 1, &elastocap_app::sweep::Silent).unwrap();
    assert_eq!(lines.len(), 1);
    let line = &lines[0];
    assert_eq!(line.points.len(), 30);
    assert_eq!(
        (line.symbolic_analyses, line.follows),
        (1, 1),
        "one path on one layout"
    );
    let mut worst: f64 = 0.0;
    for p in &line.points {
        assert!(p.converged() && p.stable == Some(true), "V = {}", p.inner);
        let r = p.report.as_ref().unwrap();
        let (_, cold) = elastocap_fe::solve(&scene.with_volume(p.inner).unwrap()).unwrap();
        for (a, b) in [
            (r.theta_d_deg, cold.theta_d_deg),
            (r.theta_wm_deg, cold.theta_wm_deg),
            (r.theta_dm_deg, cold.theta_dm_deg),
        ] {
            worst = worst.max((a - b).abs().to_radians());
        }
        assert!((r.t_wm - cold.t_wm).abs() < 1e-8 && (r.energy - cold.energy).abs() < 1e-8);
        // the error estimate too (the coarse levels re-solved from the point)
        let (e, c) = (
            r.error_of(elastocap_model::Quantity::ThetaD),
            cold.error_of(elastocap_model::Quantity::ThetaD),
        );
        assert!((e - c).abs() <= 1e-2 * c.abs(), "{e} vs {c}");
    }
    println!("largest angle difference to cold solves: {worst:.2e} rad");
    assert!(worst < 1e-8, "{worst:e}");
}

#[test]
fn the_pendent_fold_is_located_and_points_past_it_say_so() {
    let dir = scratch_dir("fold");
    let scene = write_scene(&dir, &pendent(400));
    let out = dir.join("out");
    let o = run(&[
        "sweep",
        s(&scene),
        "--vary",
        "drop.volume=0.12:0.15:16",
        "--out",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let rec = json(&out.join("sweep.json"));
    let folds = rec["folds"].as_array().unwrap();
    assert_eq!(folds.len(), 1, "{folds:?}");
    let v_fold = folds[0]["value"].as_f64().unwrap();
    let vmax = elastocap_shoot::pendent_max_volume(&pendent(400), &Default::default())
        .unwrap()
        .volume;
    println!("fold at V = {v_fold:.6}, shooting V_max = {vmax:.6}");
    assert!((v_fold - vmax).abs() < 1e-3 * vmax);
    assert_eq!(folds[0]["stable_before"], true);
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 16);
    for r in &rows {
        let v: f64 = r[0].parse().unwrap();
        if v < v_fold {
            // within a few percent of the fold the 400 elements of the
            // sweep's one layout may not resolve the apex (issue 18): said
            // so in the row, with the numbers and no refinement
            let near = v > 0.95 * v_fold && r[3] == "not resolved";
            let status = if near { "not resolved" } else { "converged" };
            assert_eq!((r[3], r[4], r[5]), (status, "", "true"), "{r:?}");
        } else {
            assert_eq!((r[3], r[4]), ("no equilibrium", "fold"), "{r:?}");
            // no number for a point that has no equilibrium, and never NaN
            assert!(r[8..r.len() - 1].iter().all(|c| c.is_empty()), "{r:?}");
        }
    }
    assert!(!csv.to_lowercase().contains("nan"));
    let fails = rec["failures"].as_array().unwrap();
    assert!(fails.iter().any(|f| f["message"]
        .as_str()
        .unwrap()
        .contains("maximum volume V_max")));
}

#[test]
fn through_folds_comes_back_on_the_far_branch() {
    let plan = Plan {
        inner: vary(Parameter::Volume, 0.124, 0.148, 7),
        outer: None,
        through_folds: true,
    };
    let lines = compute(&pendent(400), &plan, None, 1, &elastocap_app::sweep::Silent).unwrap();
    let line = &lines[0];
    assert_eq!(line.folds.len(), 1);
    let f = &line.folds[0];
    assert_eq!((f.stable_before, f.stable_after), (Some(true), Some(false)));
    let mut far = 0;
    let mut crossed = false;
    for p in &line.points {
        println!(
            "V = {}: {} stable {:?} past fold {}",
            p.inner, p.status, p.stable, p.past_fold
        );
        if p.status == Status::NotResolved.as_str() {
            // near the fold 400 elements may not resolve the apex: said so,
            // with the numbers (issue 18)
            assert!((p.inner - f.value).abs() < 0.05 * f.value, "{}", p.inner);
            assert!(p.report.is_some());
            continue;
        }
        if !p.converged() {
            // the requested values beyond V_max, after the path
            assert!(p.inner > f.value && p.reason == Some("fold"));
            continue;
        }
        if p.past_fold {
            crossed = true;
            far += 1;
            assert!(p.inner < f.value);
            assert_eq!((p.stable, p.negatives), (Some(false), Some(2)));
        } else {
            assert!(!crossed, "the near branch comes first");
            assert_eq!((p.stable, p.negatives), (Some(true), Some(1)));
        }
    }
    assert!(far >= 5, "back along the far branch: {far} points");
    assert_eq!(line.symbolic_analyses, 1);
}

#[test]
fn shards_merged_equal_the_whole_run() {
    let dir = scratch_dir("shard");
    let scene = write_scene(&dir, &Scene::default_scene().with_elements(400).unwrap());
    let grid = [
        "sweep",
        s(&scene),
        "--vary",
        "drop.volume=0.03:0.07:5",
        "--vary",
        "membrane.pretension=1.3:1.9:4",
    ];
    let whole = dir.join("whole");
    let o = elastocap()
        .args(grid)
        .args(["--threads", "2", "--out", s(&whole)])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let mut parts = Vec::new();
    for k in 1..=3 {
        let d = dir.join(format!("part{k}"));
        let o = elastocap()
            .args(grid)
            .args([
                "--threads",
                "1",
                "--shard",
                &format!("{k}/3"),
                "--out",
                s(&d),
            ])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        parts.push(d);
    }
    // part 2 of 3 holds line 1 only
    let p2 = json(&parts[1].join("sweep.json"));
    assert_eq!(p2["lines"].as_array().unwrap().len(), 1);
    assert_eq!(p2["lines"][0]["line"], 1);
    let merged = dir.join("merged");
    let mut args: Vec<&str> = vec!["sweep", "--out", s(&merged), "--merge"];
    args.extend(parts.iter().rev().map(|p| s(p)));
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        csv_without_timing(&merged.join("sweep.csv")),
        csv_without_timing(&whole.join("sweep.csv"))
    );
    let (m, w) = (
        json(&merged.join("sweep.json")),
        json(&whole.join("sweep.json")),
    );
    for k in ["scene", "sweep", "folds", "failures"] {
        assert_eq!(m[k], w[k], "{k}");
    }
    assert_eq!(m["summary"]["points"], 20);
    // every line on one layout
    for l in w["lines"].as_array().unwrap() {
        assert_eq!(l["symbolic_analyses"], 1);
    }

    // parts missing, repeated, or of another sweep are refused (exit 2)
    for bad in [
        vec![s(&parts[0]), s(&parts[1])],
        vec![s(&parts[0]), s(&parts[0]), s(&parts[1])],
        vec![s(&parts[0]), s(&parts[1]), s(&whole)],
    ] {
        let mut args = vec!["sweep", "--out", s(&merged), "--merge"];
        args.extend(bad);
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    }

    // a run repeats from its own record
    let again = dir.join("again");
    let o = run(&[
        "sweep",
        "--rerun",
        s(&whole.join("sweep.json")),
        "--out",
        s(&again),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        csv_without_timing(&again.join("sweep.csv")),
        csv_without_timing(&whole.join("sweep.csv"))
    );
}

#[test]
fn a_failed_line_keeps_its_rows_and_the_others_run() {
    let dir = scratch_dir("failed");
    let scene = write_scene(&dir, &Scene::default_scene().with_elements(400).unwrap());
    let out = dir.join("out");
    // T0 = 0.9 <= 2 gamma_sv: the membrane is in compression on line 0
    let o = run(&[
        "sweep",
        s(&scene),
        "--vary",
        "drop.volume=0.03:0.06:4",
        "--vary",
        "membrane.pretension=0.9:1.7:3",
        "--out",
        s(&out),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 12);
    for p in points {
        if p["line"] == 0 {
            assert_eq!(p["status"], "no equilibrium");
            assert_eq!(p["reason"], "compression");
            assert!(p["theta_d_deg"].is_null() && p["stable"].is_null());
        } else {
            assert_eq!(p["status"], "converged", "{p}");
            assert!(p["theta_d_deg"].as_f64().unwrap() > 0.0);
        }
    }
    assert_eq!(v["summary"]["failed"], 4);
    assert!(v["failures"][0]["message"]
        .as_str()
        .unwrap()
        .contains("compression"));
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert!(!csv.to_lowercase().contains("nan"));

    // combinations the scene refuses: theta_Y = 60, 70 with gamma_sv = 0.3
    // give gamma_sl < 0 (each value alone is fine); the line goes on after them
    let plan = Plan {
        inner: vary(Parameter::YoungAngleDeg, 60.0, 90.0, 4),
        outer: Some(vary(Parameter::GammaSv, 0.3, 0.5, 2)),
        through_folds: false,
    };
    let base = Scene::default_scene().with_elements(400).unwrap();
    let lines = compute(&base, &plan, None, 2, &elastocap_app::sweep::Silent).unwrap();
    let first = &lines[0].points;
    for p in &first[..2] {
        assert_eq!(p.status, elastocap_app::sweep::INVALID_SCENE);
        assert_eq!(p.reason, Some("negative_gamma_sl"));
    }
    assert!(first[2..].iter().all(|p| p.converged()));
    assert!(lines[1].points.iter().all(|p| p.converged()));
}

#[test]
fn exit_codes_and_one_line_refusals() {
    let dir = scratch_dir("codes");
    let out = dir.join("ok");
    let o = run(&[
        "sweep",
        "--elements",
        "400",
        "--vary",
        "drop.volume=0.01:0.05:5",
        "--log",
        "--out",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("5 converged"));
    let rec = json(&out.join("sweep.json"));
    assert_eq!(rec["sweep"]["inner"]["log"], true);
    assert!(rec["command"].as_str().unwrap().contains("--log"));
    let refused = [
        vec!["--vary", "drop.volume=0.01:0.05"],
        vec!["--vary", "drop.size=0.01:0.05:5"],
        vec!["--vary", "drop.volume=nan:0.05:5"],
        vec!["--vary", "drop.volume=0.01:0.05:0"],
        vec!["--vary", "drop.volume=0.01:0.05:100001"],
        vec!["--vary", "drop.volume=0:0.05:5", "--log"],
        vec!["--vary", "drop.volume=0.1:2e6:5"],
        vec!["--vary", "surface.young_angle_deg=20:90:5"],
        vec!["--vary", "drop.volume=0.01:0.05:5", "--shard", "1/2"],
        vec![
            "--vary",
            "drop.volume=0.01:0.05:5",
            "--vary",
            "drop.volume=0.01:0.05:3",
        ],
        vec![
            "--vary",
            "drop.volume=0.01:0.05:5",
            "--vary",
            "membrane.pretension=1.3:1.9:2",
            "--shard",
            "3/2",
        ],
        vec!["--vary", "drop.volume=0.01:0.05:5", "--threads", "0"],
        vec![],
    ];
    for extra in refused {
        let mut args = vec!["sweep", "--out", s(&dir)];
        args.extend(extra.iter().copied());
        let o = run(&args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert_eq!(e.lines().count(), 1, "{args:?}: {e}");
        assert!(e.starts_with("error: "), "{e}");
        println!("{e}");
    }
}

#[test]
fn figures_are_written_and_not_blank() {
    let dir = scratch_dir("plot");
    let scene = write_scene(&dir, &pendent(400));
    let figs = dir.join("figs");
    let o = elastocap()
        .current_dir(&dir)
        .args([
            "sweep",
            s(&scene),
            "--vary",
            "drop.volume=0.11:0.15:9",
            "--through-folds",
            "--json",
            "--plot",
            s(&figs),
            "--plot-format",
            "both",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        !dir.join("sweep-out").exists(),
        "--json alone writes no files"
    );
    for f in [
        "angles",
        "tensions",
        "contact_radius",
        "apex_height",
        "pressure",
        "energy",
        "stretches",
    ] {
        let png = figs.join(format!("{f}.png"));
        let var = elastocap_plot::check::png_pixel_variance(&png).unwrap();
        assert!(var > 50.0, "{f}: pixel variance {var}");
        let svg = std::fs::read_to_string(figs.join(format!("{f}.svg"))).unwrap();
        assert!(svg.contains("<svg") && svg.contains("V̄"), "{f}");
    }
    let svg = std::fs::read_to_string(figs.join("angles.svg")).unwrap();
    assert!(svg.contains("max"), "the fold is labelled V̄_max");

    // a grid: one curve per line, legend of the outer value
    let grid = dir.join("grid");
    let o = run(&[
        "sweep",
        "--elements",
        "400",
        "--vary",
        "drop.volume=0.02:0.06:4",
        "--vary",
        "membrane.pretension=1.4:2:2",
        "--json",
        "--plot",
        s(&grid),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let var = elastocap_plot::check::png_pixel_variance(&grid.join("tensions.png")).unwrap();
    assert!(var > 50.0);
}

/// membrane.alpha0 sweeps a Mooney–Rivlin membrane's stiffness at fixed T0
/// (the pre-stretch follows from (3.1)): the path equals cold solves, and
/// a neo-Hookean sweep into T0 - 2 gamma_sv >= alpha0 is refused up front
/// with the reachable limit.
#[test]
fn a_path_in_alpha0_equals_cold_solves() {
    let mr = Scene::from_toml_str(
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n\
         material = \"mooney-rivlin\"\nc1 = 0.3\nalpha0 = 0.5\n[surface]\ngamma_sv = 0.5\n\
         young_angle_deg = 75\n[gravity]\nomega2 = 5.0\n[mesh]\nelements = 400\n",
    )
    .unwrap();
    let inner = Vary::parse("membrane.alpha0=0.3:3:6:log", false).unwrap();
    assert_eq!(inner.parameter, Parameter::Alpha0);
    inner.validate_on(&mr).unwrap();
    let plan = Plan {
        inner,
        outer: None,
        through_folds: false,
    };
    let lines = compute(&mr, &plan, None, 1, &elastocap_app::sweep::Silent).unwrap();
    let points = &lines[0].points;
    assert_eq!(points.len(), 6);
    let mut angles = Vec::new();
    for p in points {
        assert!(p.converged(), "alpha0 = {}", p.inner);
        let r = p.report.as_ref().unwrap();
        let s = mr.with(Parameter::Alpha0, p.inner).unwrap();
        let (_, cold) = elastocap_fe::solve(&s).unwrap();
        assert!(
            (r.theta_d_deg - cold.theta_d_deg).abs() < 1e-6
                && (r.contact_radius - cold.contact_radius).abs() < 1e-8,
            "alpha0 = {}: {} vs {}",
            p.inner,
            r.theta_d_deg,
            cold.theta_d_deg
        );
        angles.push(r.theta_wm_deg);
    }
    // a stiffer membrane (at the same T0) deflects less: theta_wm falls
    assert!(angles.windows(2).all(|w| w[1] < w[0]), "{angles:?}");
    // neo-Hookean: T0 - 2 gamma_sv = 0.5 needs alpha0 > 0.5
    let nh = Scene::from_toml_str(
        &mr.to_toml_string()
            .replace("material = \"mooney-rivlin\"", "material = \"neo-hookean\"")
            .replace("c1 = 0.3\n", "")
            .replace("alpha0 = 0.5", "alpha0 = 2.0"),
    )
    .unwrap();
    let err = Vary::parse("membrane.alpha0=0.4:2:5", false)
        .unwrap()
        .validate_on(&nh)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("membrane.alpha0") && err.contains("alpha0 + 2 gamma_sv"),
        "{err}"
    );
}

/// Issue 18 (7): the paper's pendent drop through its V_max and back: the
/// far branch ends before V = 0.01 (its contact circle narrows towards a
/// neck the mesh cannot follow), and the sweep says why — a typed `end`
/// per line in sweep.json, the sentence in the output, a `not reached`
/// row for each value met on the near side only.
#[test]
fn a_far_branch_that_ends_early_says_why() {
    let dir = scratch_dir("far-end");
    let out_dir = dir.join("out");
    let o = run(&[
        "sweep",
        &data_scene("pendent.toml"),
        "--vary",
        "drop.volume=0.01:0.15:15",
        "--through-folds",
        "--out",
        s(&out_dir),
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    println!("{text}");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let rec = json(&out_dir.join("sweep.json"));
    let line = &rec["lines"][0];
    let end = &line["end"];
    assert_ne!(end["end"], "complete", "{line}");
    let at = end["value"].as_f64().unwrap();
    assert!(at > 0.01 && at < 0.142, "{end}");
    let msg = line["end_message"].as_str().unwrap();
    assert!(
        msg.contains("drop.volume") && msg.contains("contact radius"),
        "{msg}"
    );
    assert!(text.contains("path end: ") && text.contains(msg), "{text}");
    // the values below the end: met on the near side, not on the far one
    let csv = std::fs::read_to_string(out_dir.join("sweep.csv")).unwrap();
    let not_reached: Vec<f64> = csv
        .lines()
        .filter(|l| l.contains(",not reached,"))
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(!not_reached.is_empty(), "{csv}");
    assert!(
        not_reached.iter().all(|&v| v < at),
        "{not_reached:?} vs {at}"
    );
    for l in csv.lines().filter(|l| l.contains(",not reached,")) {
        assert!(
            l.contains(&format!(",{},", end["end"].as_str().unwrap())),
            "{l}"
        );
        assert!(l.contains(",true,"), "past_fold: {l}");
    }
    let failures = rec["failures"].as_array().unwrap();
    assert!(failures
        .iter()
        .any(|f| f["status"] == "not reached" && f["message"].as_str().unwrap().contains(msg)));
    // settings.solver is the solver's settings as JSON, not a debug string
    let solver = &rec["settings"]["solver"];
    assert_eq!(solver["tolerance"].as_f64(), Some(1e-10), "{solver}");
    assert_eq!(solver["error_estimate"], true);
}

/// Issue 18 (7): gamma_sl and the Young angle are one number written two
/// ways; varying the one the scene does not give would silently replace
/// the scene's: refused (one line naming both, exit 2) unless the scene
/// gives the varied field itself.
#[test]
fn varying_gamma_sl_on_a_young_angle_scene_is_refused() {
    let dir = scratch_dir("gsl-young");
    let o = run(&[
        "sweep",
        "--vary",
        "surface.gamma_sl=0.1:0.3:3",
        "--out",
        s(&dir),
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(
        e.contains("surface.gamma_sl") && e.contains("surface.young_angle_deg = 75"),
        "{e}"
    );
    assert!(!dir.join("sweep.csv").exists());
    let default = Scene::default_scene();
    let gsl = vary(Parameter::GammaSl, 0.1, 0.3, 3);
    assert!(gsl.validate_on(&default).is_err());
    // the scene written with gamma_sl: varied as it says
    let energies = scene(
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n[surface]\n\
         gamma_sv = 0.5\ngamma_sl = 0.25\n",
    );
    assert!(gsl.validate_on(&energies).is_ok());
    let young = vary(Parameter::YoungAngleDeg, 60.0, 80.0, 3);
    assert!(young.validate_on(&default).is_ok());
    let e = young.validate_on(&energies).unwrap_err().to_string();
    assert!(e.contains("surface.gamma_sl = 0.25"), "{e}");
}

/// Issue 23: a grid killed while it runs leaves whole lines in its folder
/// (rows streamed to sweep.csv a line at a time); `--resume DIR` runs the
/// rest and ends with the files of an uninterrupted run, row for row.
#[test]
fn a_killed_grid_resumes_to_the_uninterrupted_rows() {
    let dir = scratch_dir("resume");
    let scene = write_scene(&dir, &Scene::default_scene().with_elements(400).unwrap());
    let grid = [
        "sweep",
        s(&scene),
        "--vary",
        "drop.volume=0.02:0.08:8",
        "--vary",
        "membrane.pretension=1.3:3:16",
        "--threads",
        "1",
    ];
    let whole = dir.join("whole");
    let o = elastocap()
        .args(grid)
        .args(["--out", s(&whole)])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!whole.join("sweep.partial.json").exists());
    assert!(!whole.join("sweep.lines.jsonl").exists());

    // killed after its third line is written
    let cut = dir.join("cut");
    let mut child = elastocap()
        .args(grid)
        .args(["--out", s(&cut)])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let lines = cut.join("sweep.lines.jsonl");
    let t = std::time::Instant::now();
    while std::fs::read_to_string(&lines).map_or(0, |t| t.lines().count()) < 3 {
        assert!(t.elapsed().as_secs() < 120, "no line written in 120 s");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        cut.join("sweep.partial.json").exists() && !cut.join("sweep.json").exists(),
        "the run ended before it was killed: make the grid larger"
    );
    let written = std::fs::read_to_string(&lines).unwrap().lines().count();
    assert!(written < 16, "{written} lines written");
    // a line cut off while it was written: half a row, half an entry
    use std::io::Write;
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(cut.join("sweep.csv"))
        .unwrap();
    f.write_all(b"0.02,1.3,15,0,conv").unwrap();
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(&lines)
        .unwrap();
    f.write_all(b"{\"summary\":{\"line\":").unwrap();

    let o = run(&["sweep", "--resume", s(&cut), "--threads", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!cut.join("sweep.partial.json").exists());
    assert!(!lines.exists());
    assert_eq!(
        csv_without_timing(&cut.join("sweep.csv")),
        csv_without_timing(&whole.join("sweep.csv"))
    );
    let (r, w) = (
        json(&cut.join("sweep.json")),
        json(&whole.join("sweep.json")),
    );
    for k in ["scene", "sweep", "folds", "failures"] {
        assert_eq!(r[k], w[k], "{k}");
    }
    for k in ["lines", "points", "converged", "unstable", "failed"] {
        assert_eq!(r["summary"][k], w["summary"][k], "{k}");
    }
    let line_numbers = |v: &serde_json::Value| -> Vec<u64> {
        v["lines"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l["line"].as_u64().unwrap())
            .collect()
    };
    assert_eq!(line_numbers(&r), line_numbers(&w));

    // a finished folder, an empty one, or --resume with a new definition: one line, exit 2
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    for (args, says) in [
        (vec!["sweep", "--resume", s(&cut)], "is complete"),
        (vec!["sweep", "--resume", s(&empty)], "no interrupted sweep"),
        (
            vec![
                "sweep",
                "--resume",
                s(&cut),
                "--vary",
                "drop.volume=0.01:0.02:2",
            ],
            "cannot be combined with --vary",
        ),
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = stderr(&o);
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(e.contains(says), "{e}");
    }
}
