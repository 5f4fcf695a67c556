//! Issue #3: the energy minimizer (FE) against the force-balance shooting
//! solution (Appendix C) over a table of scenes. The FE at the default mesh
//! agrees within 1e-4 rad on the angles and 1.5e-5 relative on t_wm, t_dm,
//! contact_radius (1e-5 before the membrane's nodes and labels were split,
//! docs/theory.md §3: the worst case, t_wm at T0 = 1.1 without surface
//! energies, went from 8.7e-6 to 1.1e-5), and on a finer mesh the
//! difference shrinks at the FE's order.

mod common;
use common::*;

const SURFACES: [&str; 4] = [
    YOUNG75,
    "[surface]\ngamma_sv = 0.0\ngamma_sl = 0.0\n",
    "[surface]\ngamma_sv = 0.0\ngamma_sl = 0.5\n",
    "[surface]\ngamma_sv = 0.5\ngamma_sl = 0.5\n",
];

fn table() -> Vec<(&'static str, f64, f64, usize, Option<f64>)> {
    vec![
        ("sessile", 0.05, 1.5, 0, Some(10.0)),
        ("pendent", 0.0548, 1.5, 0, Some(10.0)),
        ("sessile", 1e-3, 1.5, 0, Some(10.0)),
        ("pendent", 1e-3, 1.5, 0, Some(10.0)),
        ("sessile", 0.2, 1.5, 0, Some(10.0)),
        ("sessile", 0.05, 1.1, 1, Some(10.0)),
        ("pendent", 0.02, 1.1, 1, Some(10.0)),
        ("sessile", 0.05, 20.0, 0, Some(10.0)),
        ("pendent", 0.05, 20.0, 0, Some(1.0)),
        ("sessile", 0.01, 5.0, 2, Some(1.0)),
        ("pendent", 0.01, 5.0, 2, Some(1.0)),
        ("sessile", 0.1, 3.0, 3, Some(10.0)),
        ("pendent", 0.03, 3.0, 3, Some(10.0)),
        ("sessile", 0.05, 1.5, 1, None),
        ("pendent", 0.05, 1.5, 3, None),
        ("sessile", 0.2, 2.0, 2, Some(1.0)),
        ("pendent", 0.1, 2.0, 1, Some(1.0)),
        ("sessile", 1e-3, 20.0, 3, Some(10.0)),
        ("pendent", 1e-3, 10.0, 2, None),
        ("sessile", 0.02, 1.2, 0, Some(1.0)),
        ("sessile", 0.15, 10.0, 0, Some(10.0)),
        ("pendent", 0.04, 10.0, 3, Some(10.0)),
    ]
}

#[test]
fn fe_minimizer_agrees_with_shooting() {
    let names = [
        "theta_d",
        "theta_wm",
        "theta_dm",
        "t_wm",
        "t_dm",
        "contact_radius",
    ];
    let mut worst: [(f64, String); 6] = std::array::from_fn(|_| (0.0, String::new()));
    let cases = table();
    assert!(cases.len() >= 20);
    for (kind, v, t0, surf, omega2) in cases {
        let s = scene_with(kind, v, t0, SURFACES[surf], omega2);
        let label = format!("{kind} V={v} T0={t0} surface#{surf} omega2={omega2:?}");
        let sh = elastocap_shoot::shoot(&s, &elastocap_shoot::ShootSettings::default())
            .unwrap_or_else(|e| panic!("{label}: shooting failed: {e}"));
        let (_, fe) = solve_n(&s, 400);
        assert!(fe.stable, "{label}: FE not a minimum");
        let d = diffs(&fe, &sh);
        let (_, fine) = solve_n(&s, 800);
        let d_fine = diffs(&fine, &sh);
        println!(
            "{label}: theta_d {:.3} deg, diffs {:?}",
            fe.theta_d_deg,
            d.iter().map(|x| format!("{x:.1e}")).collect::<Vec<_>>()
        );
        for q in 0..6 {
            let tol = if q < 3 { 1e-4 } else { 1.5e-5 };
            assert!(d[q] < tol, "{label}: {} differs by {:e}", names[q], d[q]);
            // refinement: the difference shrinks at second order unless already at the shooting's accuracy
            if d[q] > 1e-8 {
                let order = (d[q] / d_fine[q]).log2();
                assert!(
                    order > 1.5,
                    "{label}: {} order {order:.2} ({:e} -> {:e})",
                    names[q],
                    d[q],
                    d_fine[q]
                );
            }
            if d[q] > worst[q].0 {
                worst[q] = (d[q], label.clone());
            }
        }
    }
    for q in 0..6 {
        println!("worst {}: {:.2e} ({})", names[q], worst[q].0, worst[q].1);
    }
}
