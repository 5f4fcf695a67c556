//! Issue 9: `elastocap figures` — every figure of the paper written and
//! not blank, and every point of its data equal to a cold solve of the
//! same scene at the same element count (reduced mesh and curve density).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use elastocap::figures::{generate, Format, Options, Sample};
use elastocap_fe::{Request, Settings, Solver};
use elastocap_plot::check::png_pixel_variance;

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

fn options() -> Options {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("figures");
    let mut o = Options::new(&out);
    o.scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes/paper");
    o.format = Format::Both;
    o.elements = 120;
    o.points = 8;
    o
}

/// The sample solved again by a fresh solver, cold (a force-only family
/// member with its frozen A too: the solver reaches it from the free
/// equilibrium by itself when the cap guess fails).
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
        sol.status
    );
    elastocap_fe::report::report(&sol)
}

#[test]
fn every_figure_is_written_and_its_points_equal_cold_solves() {
    let opts = options();
    let g = generate(&opts).expect("the figures are made");
    println!("{} files in {:.2} s", g.files.len(), g.seconds);
    for stem in FIGURES {
        let png = opts.out.join(format!("{stem}.png"));
        let var = png_pixel_variance(&png).unwrap_or_else(|e| panic!("{stem}.png: {e}"));
        assert!(var > 100.0, "{stem}.png looks blank (variance {var})");
        let svg = std::fs::read_to_string(opts.out.join(format!("{stem}.svg"))).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("<text"),
            "{stem}.svg"
        );
        assert!(g.files.contains(&png));
    }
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
        "timing",
    ] {
        assert!(values.get(key).is_some(), "values.json lacks {key}");
    }

    // every point of every curve against its cold solve
    let mut per_curve: BTreeMap<(String, String), usize> = BTreeMap::new();
    let mut worst: f64 = 0.0;
    for s in &g.samples {
        let c = cold(s);
        for q in QUANTITIES {
            let (w, k) = (s.report.quantity(q).unwrap(), c.quantity(q).unwrap());
            // the same state: within 5 % of its own discretization-error
            // estimate, or the Newton tolerance's 2e-7 relative
            let e = c.error_of(q);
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

    // key values against the cold solves' numbers
    let fig5 = &g.values["fig5"]["sessile"][0];
    let s = g
        .samples
        .iter()
        .find(|s| s.figure == "fig5" && s.scene.volume() == 0.0104)
        .unwrap();
    assert_eq!(fig5["theta_d_deg"].as_f64().unwrap(), s.report.theta_d_deg);
    let fold = values["fig6_fig7"]["pendent"]["fold_v_max"]
        .as_f64()
        .unwrap();
    let shot = values["fig6_fig7"]["pendent"]["fold_v_max_shooting"]
        .as_f64()
        .unwrap();
    assert!((fold - shot).abs() < 1e-2 * shot, "V_max {fold} vs {shot}");
    let stated = &values["fig3"]["stated_setting"];
    assert_eq!(stated["fe_status"], "no equilibrium");
    assert!(stated["fe_v_max"].as_f64().unwrap() < 1.0);
    assert!(values["cross_checks"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c["all_pass"] == true));
}
