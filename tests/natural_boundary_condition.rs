//! Test 4 of issue #2: the natural boundary condition (5.12) is not
//! imposed. With the contact line's reference radius A frozen away from
//! its optimum the solver still converges to a force-balanced state, (2.27)
//! still holds, but the stretch jumps; only the free A removes the jump, and
//! it has the lowest energy of the family.

mod common;
use common::*;
use elastocap_fe::{Request, Settings, Solver};

#[test]
fn stretch_continuity_comes_from_varying_a() {
    let s = scene_with("sessile", 0.05, 1.5, YOUNG75, Some(10.0));
    let (free, free_rep) = solve_n(&s, 400);
    let a_star = free.contact_reference();
    println!(
        "free: A = {a_star:.8}, stretch jump {:.2e}, energy {:.12}",
        free_rep.stretch_jump,
        free.info().energy()
    );
    assert!(free_rep.stretch_jump < 1e-4);
    for da in [-0.03, -0.01, 0.01, 0.03] {
        let sol = Solver::new(Settings::default())
            .unwrap()
            .solve_request(&Request::new(&s).with_frozen_contact_reference(a_star + da))
            .unwrap();
        assert!(
            sol.converged(),
            "frozen A = {}: {:?}",
            a_star + da,
            sol.status()
        );
        let rep = elastocap_fe::report::report(&sol);
        println!(
            "A = {:.5}: theta_d {:.4} deg, stretch jump {:.3e}, (2.27) residual {:.2e}, energy {:.12}",
            a_star + da,
            rep.theta_d_deg,
            rep.stretch_jump,
            rep.force_balance_residual,
            sol.info().energy()
        );
        assert!(
            (sol.contact_reference() - (a_star + da)).abs() < 1e-15,
            "A moved"
        );
        assert!(
            rep.force_balance_residual < 1e-4,
            "(2.27) must hold on the force-only family"
        );
        assert!(
            rep.stretch_jump > 1e-3 && rep.stretch_jump.is_finite(),
            "jump {}",
            rep.stretch_jump
        );
        assert!(
            sol.info().energy() > free.info().energy(),
            "the free A has the lowest energy"
        );
        assert!(
            (rep.theta_d_deg - free_rep.theta_d_deg).abs() > 1e-3,
            "a different member of the family"
        );
    }
}
