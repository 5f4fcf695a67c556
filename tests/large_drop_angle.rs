//! Test 6 of issue #2: the drop meridian is not a graph z(r); sessile drops
//! with theta_d > 90 deg converge.

mod common;
use common::*;

#[test]
fn sessile_drop_beyond_ninety_degrees_converges() {
    let cases = [
        scene_with(
            "sessile",
            0.05,
            20.0,
            "[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 120\n",
            Some(10.0),
        ),
        scene_with(
            "sessile",
            0.05,
            3.0,
            "[surface]\ngamma_sv = 0.0\ngamma_sl = 0.75\n",
            Some(10.0),
        ),
    ];
    for s in &cases {
        let (sol, r) = solve_n(s, 400);
        println!(
            "T0 = {}: theta_d {:.4} deg, theta_wm {:.4}, theta_dm {:.4}, (2.27) residual {:.2e}, stretch jump {:.2e}, {} iterations",
            s.pretension(), r.theta_d_deg, r.theta_wm_deg, r.theta_dm_deg, r.force_balance_residual, r.stretch_jump, r.newton_iterations
        );
        assert!(r.theta_d_deg > 90.0);
        assert!(sol.info().stable());
        assert!(r.force_balance_residual < 1e-4 && r.stretch_jump < 1e-3);
        // the meridian really folds back: some drop node lies outside the contact circle
        let c = sol.mesh().curves(sol.u());
        let a = r.contact_radius;
        assert!(c.drop.iter().any(|x| x[0] > a * (1.0 + 1e-6)));
    }
}
