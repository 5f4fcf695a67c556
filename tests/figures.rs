//! `elastocap figures` and every other figure the command line draws:
//! the committed docs/figures (SVG, values.json, captions.md) are what the
//! code draws now; every figure passes the print checks (no text box over a
//! curve, a reference line, the frame or another text; no hidden curve;
//! text >= 7 pt, scripts >= 5.25 pt, lines >= 0.5 pt) at the text and the
//! column width; every point of the figures' data equals a cold solve.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use elastocap_app::figures::{generate, Generated, Options, Sample};
use elastocap_app::plot_args::PlotSpec;
use elastocap_fe::{Request, Settings, Solver};
use elastocap_plot::check::print_problems;
use elastocap_plot::{Figure, Format};

const FIGURES: [&str; 8] = [
    "fig3a", "fig3b", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10",
];

/// Quantities compared with the cold solve.
const QUANTITIES: [&str; 7] = [
    "theta_d_deg",
    "theta_wm_deg",
    "theta_dm_deg",
    "t_wm",
    "t_dm",
    "contact_radius",
    "energy",
];

fn docs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/figures")
}

fn options(out: &str, formats: Vec<Format>) -> Options {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(out);
    let mut o = Options::new(&out);
    o.scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes/paper");
    o.plot = PlotSpec {
        formats,
        ..PlotSpec::default()
    };
    o
}

/// The print problems of `fig` at the text and the column width, in grey and colour.
fn problems(name: &str, fig: &Figure) -> Vec<String> {
    let mut out = Vec::new();
    for (width, color) in [(13.5, false), (8.5, false), (13.5, true)] {
        let f = Figure {
            width_cm: width,
            color,
            ..fig.clone()
        };
        match print_problems(&f) {
            Ok(p) => out.extend(p.into_iter().map(|p| format!("{name} at {width} cm: {p}"))),
            Err(e) => out.push(format!("{name} at {width} cm: {e}")),
        }
    }
    out
}

/// Numbers in two texts equal within `tol` (relative to 1 and the value),
/// everything else equal.
fn same_numbers(a: &str, b: &str, tol: f64) -> Result<(), String> {
    let split = |s: &str| -> Vec<String> {
        let mut out = Vec::new();
        let mut cur = String::new();
        let mut num = false;
        for c in s.chars() {
            let n = c.is_ascii_digit() || c == '.' || c == '-' || c == 'e' && num;
            if n != num && !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
            num = n;
            cur.push(c);
        }
        out.push(cur);
        out
    };
    let (ta, tb) = (split(a), split(b));
    if ta.len() != ta.len().max(tb.len()) || ta.len() != tb.len() {
        return Err(format!("{} tokens vs {}", ta.len(), tb.len()));
    }
    for (x, y) in ta.iter().zip(&tb) {
        if x == y {
            continue;
        }
        match (x.parse::<f64>(), y.parse::<f64>()) {
            (Ok(u), Ok(v)) if (u - v).abs() <= tol * (1.0 + u.abs()) => {}
            _ => return Err(format!("{x:?} vs {y:?}")),
        }
    }
    Ok(())
}

/// The shipped figures are what the code draws: docs/figures/*.svg,
/// values.json and captions.md regenerate within print precision (0.02 pt
/// in the SVG; 1e-9 relative in the values). Refresh them with
/// `cargo run --release -- figures --format svg,png`.
#[test]
fn committed_figures_are_what_the_code_draws() {
    let opts = options("figures-docs", vec![Format::Svg]);
    let g = generate(&opts).expect("the figures are made");
    println!("{} files in {:.2} s", g.files.len(), g.seconds);
    for stem in FIGURES {
        let new = std::fs::read_to_string(opts.out.join(format!("{stem}.svg"))).unwrap();
        let old = std::fs::read_to_string(docs().join(format!("{stem}.svg")))
            .unwrap_or_else(|e| panic!("docs/figures/{stem}.svg: {e}"));
        if let Err(e) = same_numbers(&old, &new, 2e-4) {
            panic!("docs/figures/{stem}.svg differs from what the code draws ({e}): regenerate it");
        }
    }
    for file in ["values.json", "captions.md"] {
        let new = std::fs::read_to_string(opts.out.join(file)).unwrap();
        let old = std::fs::read_to_string(docs().join(file)).unwrap();
        if let Err(e) = same_numbers(&old, &new, 1e-9) {
            panic!("docs/figures/{file} differs from what the code computes ({e}): regenerate it");
        }
    }
    // the print checks on every figure of the command
    let mut all = Vec::new();
    for (stem, fig) in &g.figures {
        all.extend(problems(stem, fig));
    }
    assert!(all.is_empty(), "{}", all.join("\n"));
    check_contents(&g);
}

/// What the issue asked to see on the figures.
fn check_contents(g: &Generated) {
    let fig = |stem: &str| &g.figures.iter().find(|f| f.0 == stem).unwrap().1;
    let labels = |f: &Figure| -> Vec<String> {
        f.panels
            .iter()
            .flat_map(|a| a.curves.iter().map(|c| c.label.clone()))
            .chain(f.legend.iter().map(|c| c.label.clone()))
            .collect()
    };
    // Fig 7: the numbered guide lines and their bands
    let f7 = fig("fig7");
    for ax in &f7.panels {
        assert_eq!(ax.bands.len(), 2);
        let numbered = ax
            .ref_lines
            .iter()
            .filter(|r| r.label.starts_with('('))
            .count();
        assert_eq!(numbered, 4);
    }
    // Figs 9(a), 10(b) in T (not T / T0) by default
    assert!(!fig("fig9").panels[0].y_label.contains("/T̄_0"));
    assert!(!fig("fig10").panels[1].y_label.contains("/T̄_0"));
    // Fig 10(b): the coinciding tensions are both visible and the legend says so
    assert!(labels(fig("fig10"))
        .iter()
        .any(|l| l.contains("T̄_{dm} = T̄_{wm}")));
    // wet and dry greys keyed on the shapes
    for stem in ["fig3a", "fig5"] {
        let l = labels(fig(stem));
        assert!(
            l.iter().any(|x| x == "wet membrane") && l.iter().any(|x| x == "dry membrane"),
            "{stem}: {l:?}"
        );
    }
    // no parameters in the figures: they are in the captions
    for (stem, f) in &g.figures {
        for ax in &f.panels {
            assert!(
                ax.panel_label.is_none(),
                "{stem}: panels are labelled (a), (b) by position"
            );
        }
    }
}

/// The sample solved again by a fresh solver, cold.
fn cold(s: &Sample) -> elastocap_model::Report {
    let mut solver = Solver::new(Settings::default()).unwrap();
    let mut req = Request::new(&s.scene);
    if let Some(a) = s.frozen_contact_reference {
        req = req.with_frozen_contact_reference(a);
    }
    let sol = solver.solve_request(&req).unwrap();
    // (the figures' one mesh of 120 elements need not resolve a state)
    assert!(
        sol.equilibrium(),
        "{} {} (A = {:?}): fresh solve {}",
        s.figure,
        s.curve,
        s.frozen_contact_reference,
        sol.status()
    );
    elastocap_fe::report::report(&sol)
}

#[test]
fn every_figure_is_written_and_its_points_equal_cold_solves() {
    let mut opts = options("figures", vec![Format::Svg, Format::Pdf, Format::Png]);
    opts.elements = 120;
    opts.points = 8;
    opts.plot.dpi = 100.0;
    opts.normalize = true;
    let g = generate(&opts).expect("the figures are made");
    for stem in FIGURES {
        for ext in ["png", "svg", "pdf"] {
            assert!(
                g.files.contains(&opts.out.join(format!("{stem}.{ext}"))),
                "{stem}.{ext}"
            );
        }
        let var = elastocap_plot::check::png_pixel_variance(&opts.out.join(format!("{stem}.png")))
            .unwrap();
        assert!(var > 100.0, "{stem}.png looks blank (variance {var})");
    }
    // --normalize draws T / T0
    let f10 = &g.figures.iter().find(|f| f.0 == "fig10").unwrap().1;
    assert!(f10.panels[1].y_label.contains("/T̄_0"));
    let values: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(opts.out.join("values.json")).unwrap())
            .unwrap();
    for key in [
        "fig3",
        "fig5",
        "fig6_fig7",
        "fig8",
        "fig9",
        "fig10",
        "cross_checks",
        "settings",
    ] {
        assert!(values.get(key).is_some(), "values.json lacks {key}");
    }
    assert!(
        values.get("timing").is_none(),
        "values.json holds no timings (they change every run)"
    );

    // every point of every curve against its cold solve
    let mut per_curve: BTreeMap<(String, String), usize> = BTreeMap::new();
    let mut worst: f64 = 0.0;
    for s in &g.samples {
        let c = cold(s);
        for q in QUANTITIES {
            let (w, k) = (s.report.quantity(q).unwrap(), c.quantity(q).unwrap());
            let e = c.error_of(q.parse().unwrap());
            let tol = (0.05 * if e.is_finite() { e } else { 0.0 }).max(2e-7 * k.abs().max(1.0));
            worst = worst.max((w - k).abs() / tol);
            assert!(
                (w - k).abs() <= tol,
                "{} {} ({} = {}): {q} {w} on the path, {k} cold",
                s.figure,
                s.curve,
                s.scene.kind().name(),
                s.scene.volume()
            );
        }
        *per_curve
            .entry((s.figure.to_string(), s.curve.clone()))
            .or_default() += 1;
    }
    println!("{per_curve:?}; largest difference / tolerance {worst:.3}");
    assert!(per_curve.len() >= 12, "curves: {per_curve:?}");
    let fold = values["fig6_fig7"]["pendent"]["fold_v_max"]
        .as_f64()
        .unwrap();
    let shot = values["fig6_fig7"]["pendent"]["fold_v_max_shooting"]
        .as_f64()
        .unwrap();
    assert!((fold - shot).abs() < 1e-2 * shot, "V_max {fold} vs {shot}");
    let stated = &values["fig3"]["stated_setting"];
    assert_eq!(stated["fe_status"], "no equilibrium");
    assert!(values["cross_checks"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c["all_pass"] == true));
}

/// The other commands' figures: `solve --plot` on the shipped scenes
/// (acute, obtuse, pendent, rigid, Mooney–Rivlin), `sweep --plot` (a fold
/// followed through), `infer --plot` and `work-precision --plot`.
#[test]
fn every_other_figure_passes_the_print_checks() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes");
    let mut all = Vec::new();
    for name in [
        "default.toml",
        "obtuse.toml",
        "pendent.toml",
        "rigid.toml",
        "mooney-rivlin.toml",
    ] {
        let scene = elastocap_model::Scene::from_file(&root.join(name)).unwrap();
        let (sol, rep) = elastocap_fe::solve(&scene).unwrap();
        assert!(sol.converged(), "{name}");
        let fig = elastocap_app::solve::shape_figure(&scene, &sol, &rep);
        let label = &fig.panels[0].curves[0].label;
        assert!(!label.contains("nan"), "{name}: {label}");
        if scene.is_rigid() {
            assert!(fig.panels[0]
                .curves
                .iter()
                .all(|c| !c.label.contains("membrane") && c.label != "clamp"));
        }
        if name.starts_with("mooney") {
            assert!(label.contains("Mooney–Rivlin"), "{label}");
        }
        all.extend(problems(name, &fig));
    }
    // data vs fit of `infer --plot`
    let measured = elastocap_infer::Measured::from_file_in(
        &root.join("../measured/two-pretensions.toml"),
        None,
    )
    .unwrap();
    let scene = elastocap_model::Scene::from_file(&root.join("default.toml")).unwrap();
    let inf = elastocap_infer::infer(&scene, &measured, None, &Default::default()).unwrap();
    let fig = elastocap_app::infer::figure(&inf).unwrap();
    let keys: Vec<&str> = fig.panels[0]
        .curves
        .iter()
        .map(|c| c.label.as_str())
        .collect();
    assert!(
        keys.iter().any(|k| k.starts_with("fit: ")),
        "fitted values on the plot: {keys:?}"
    );
    for ax in &fig.panels[1..] {
        let ticks = ax
            .x_ticks
            .as_ref()
            .expect("one labelled tick per measurement");
        assert!(ticks.iter().all(|t| t.at.fract() == 0.0));
    }
    all.extend(problems("infer", &fig));
    // a pendent drop followed through its fold: the unstable branch keyed
    let dir = common::scratch_dir("figures-sweep");
    let o = common::elastocap()
        .current_dir(&dir)
        .args(["sweep"])
        .arg(root.join("pendent.toml"))
        .args([
            "--vary",
            "drop.volume=0.02:0.15:12",
            "--through-folds",
            "--elements",
            "120",
            "--out",
            "out",
        ])
        .output()
        .unwrap();
    assert!(
        o.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let record = elastocap_app::sweep::Record::read(&dir.join("out/sweep.json")).unwrap();
    let table = elastocap_app::sweep::Table::from_csv(
        &std::fs::read_to_string(dir.join("out/sweep.csv")).unwrap(),
    )
    .unwrap();
    let figs = elastocap_app::sweep::figures(&record, &table).unwrap();
    let angles = &figs.iter().find(|f| f.0 == "angles").unwrap().1;
    assert!(
        angles.panels[0]
            .ref_lines
            .iter()
            .any(|r| r.label.contains("max")),
        "the fold is marked"
    );
    for (stem, fig) in &figs {
        all.extend(problems(&format!("sweep {stem}"), fig));
    }
    assert!(all.is_empty(), "{}", all.join("\n"));
}

/// The committed PNGs (600 dpi at 13.5 cm) are what the code renders: same
/// size, and within 1 % of the pixels differing by more than a quarter of
/// the grey range (anti-aliasing may shift by a rounding). Slow (every PNG
/// at print resolution): `cargo test --test figures -- --ignored`.
#[test]
#[ignore]
fn committed_pngs_are_what_the_code_renders() {
    let opts = options("figures-png", vec![Format::Png]);
    generate(&opts).expect("the figures are made");
    for stem in FIGURES {
        let new = elastocap_plot::check::read_png(&opts.out.join(format!("{stem}.png"))).unwrap();
        let old = elastocap_plot::check::read_png(&docs().join(format!("{stem}.png"))).unwrap();
        assert_eq!(
            (new.width, new.height),
            (old.width, old.height),
            "{stem}.png size"
        );
        let differ = new
            .data
            .chunks_exact(3)
            .zip(old.data.chunks_exact(3))
            .filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| x.abs_diff(*y) > 64))
            .count();
        let frac = differ as f64 / (new.width as f64 * new.height as f64);
        assert!(
            frac < 0.01,
            "{stem}.png: {:.3} % of the pixels differ",
            100.0 * frac
        );
    }
}

/// Figure options and paths are checked before any solve: one line, exit 2.
#[test]
fn figure_options_and_paths_are_refused_before_the_solve() {
    let dir = common::scratch_dir("figure-options");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes/default.toml");
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "solve".into(),
                scene.display().to_string(),
                "--plot".into(),
                "/nonexistent-dir/x.png".into(),
            ],
            "does not exist",
        ),
        (
            vec![
                "solve".into(),
                scene.display().to_string(),
                "--plot".into(),
                "x.xyz".into(),
            ],
            "allowed: .png, .svg, .pdf",
        ),
        (
            vec![
                "solve".into(),
                scene.display().to_string(),
                "--plot".into(),
                "x.png".into(),
                "--format".into(),
                "svg".into(),
            ],
            "--format asks for svg",
        ),
        (
            vec![
                "solve".into(),
                scene.display().to_string(),
                "--plot".into(),
                "x.pdf".into(),
                "--width-cm".into(),
                "100".into(),
            ],
            "--width-cm = 100",
        ),
        (
            vec![
                "figures".into(),
                "--out".into(),
                dir.join("f").display().to_string(),
                "--format".into(),
                "png,eps".into(),
            ],
            "--format",
        ),
        (
            vec![
                "figures".into(),
                "--out".into(),
                "/nonexistent-dir/a/b".into(),
            ],
            "does not exist",
        ),
        (
            vec![
                "sweep".into(),
                scene.display().to_string(),
                "--vary".into(),
                "drop.volume=0.01:0.02:3".into(),
                "--plot".into(),
                "/nonexistent-dir/a/b".into(),
            ],
            "does not exist",
        ),
        (
            vec![
                "sweep".into(),
                scene.display().to_string(),
                "--vary".into(),
                "drop.volume=0.01:0.02:3".into(),
                "--plot".into(),
                "p".into(),
                "--plot-format".into(),
                "gif".into(),
            ],
            "--format",
        ),
    ];
    for (args, want) in cases {
        let t = std::time::Instant::now();
        let o = common::elastocap()
            .current_dir(&dir)
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(want) && err.lines().count() == 1,
            "{args:?}: {err}"
        );
        assert!(
            t.elapsed().as_secs_f64() < 2.0,
            "{args:?}: refused before any solve"
        );
        assert!(!dir.join("x.png").exists() && !dir.join("p").exists());
    }
    // a PDF from solve --plot, at a column's width
    let o = common::elastocap()
        .current_dir(&dir)
        .args(["solve"])
        .arg(&scene)
        .args(["--plot", "shape.pdf", "--width-cm", "8.5", "--color"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let pdf = std::fs::read(dir.join("shape.pdf")).unwrap();
    assert!(pdf.starts_with(b"%PDF") && String::from_utf8_lossy(&pdf).contains("/FontFile"));
}
