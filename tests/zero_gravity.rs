//! Test 1 of issue #2: without gravity the FE minimizer matches the closed
//! form of docs/theory.md §2 (caps, flat dry membrane, Neumann, (3.15)).

mod common;
use common::*;
use elastocap_model::zero_gravity;

fn errors(scene: &elastocap_model::Scene, n: usize) -> [f64; 5] {
    let z = zero_gravity::solve(scene).unwrap();
    let (_, r) = solve_n(scene, n);
    assert!(
        r.effects.iter().all(|e| e != "gravity"),
        "no gravity term without [gravity]"
    );
    [
        (r.theta_d_deg.to_radians() - z.theta_d).abs(),
        (r.theta_wm_deg.to_radians() - z.theta_wm).abs(),
        (r.t_m - z.t_m).abs() / z.t_m,
        (r.contact_radius - z.contact_radius).abs() / z.contact_radius,
        r.theta_dm_deg.to_radians().abs(),
    ]
}

#[test]
fn matches_closed_form_at_second_order() {
    let cases = [
        scene_with("sessile", 0.05, 1.5, YOUNG75, None),
        scene_with("pendent", 0.05, 1.5, YOUNG75, None),
        scene_with("sessile", 0.05, 1.5, "", None),
        scene_with(
            "sessile",
            0.02,
            3.0,
            "[surface]\ngamma_sv = 0.0\ngamma_sl = 0.5\n",
            None,
        ),
    ];
    for s in &cases {
        let e400 = errors(s, 400);
        println!(
            "{:?} V={} T0={} gsv={} gsl={}: |d theta_d| = {:.2e} rad, |d theta_wm| = {:.2e} rad, t_m rel {:.2e}, a rel {:.2e}, |theta_dm| = {:.2e}",
            s.kind(), s.volume(), s.pretension(), s.gamma_sv(), s.gamma_sl(), e400[0], e400[1], e400[2], e400[3], e400[4]
        );
        assert!(
            e400[0] < 1e-4 && e400[1] < 1e-4 && e400[4] < 1e-4,
            "angles: {e400:?}"
        );
        assert!(e400[2] < 1e-5 && e400[3] < 1e-5, "t_m, a: {e400:?}");
        // refinement: three meshes, observed order >= 1.8 in every quantity
        // (but a quantity already 1e-7 off at 400 elements: t_m, from the
        // membrane's area, reaches 4e-9 there and is pre-asymptotic at 200)
        let e200 = errors(s, 200);
        let e800 = errors(s, 800);
        for q in 0..4 {
            let o = orders(&[e200[q], e400[q], e800[q]]);
            println!(
                "  quantity {q}: errors {:.2e} {:.2e} {:.2e}, observed orders {:.2} {:.2}",
                e200[q], e400[q], e800[q], o[0], o[1]
            );
            assert!(
                e400[q] < 1e-7 || o.iter().all(|&x| x >= 1.8),
                "quantity {q}: orders {o:?}"
            );
        }
    }
}
