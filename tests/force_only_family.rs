//! Issue #3: the force-only family of §4 and the natural boundary condition.
//! The FE with the contact line's reference radius A frozen and the shooting
//! family with the drop angle prescribed (Appendix B with (3.7), (3.10),
//! (3.15)) are the same family; along it the energy is minimal where the
//! stretch jump vanishes, at the unconstrained minimizer's drop angle.

mod common;
use common::*;
use elastocap_fe::{Request, Settings, Solver};

#[test]
fn fe_and_shooting_families_agree_and_energy_is_minimal_at_zero_jump() {
    for (kind, v) in [("sessile", 0.05), ("pendent", 0.0548)] {
        let s = scene_with(kind, v, 1.5, YOUNG75, Some(10.0));
        let (free, free_rep) = solve_n(&s, 400);
        let a_star = free.contact_reference();
        let mut solver = Solver::new(Settings::default()).unwrap();
        let mut prev: Option<elastocap_fe::Solution> = None;
        let mut members = vec![];
        for k in 0..9 {
            let a = a_star - 0.02 + 0.005 * k as f64;
            let mut req = Request::new(&s).with_frozen_contact_reference(a);
            if let Some(p) = prev.as_ref() {
                req = req.with_start(p.state());
            }
            let sol = solver.solve_request(&req).unwrap();
            assert!(sol.converged(), "{kind} A = {a}: {:?}", sol.status());
            let r = elastocap_fe::report::report(&sol);
            let sh = elastocap_shoot::shoot_family_member(
                &s,
                r.theta_d_deg.to_radians(),
                &elastocap_shoot::ShootSettings::default(),
            )
            .unwrap_or_else(|e| {
                panic!("{kind} shooting member at theta_d = {}: {e}", r.theta_d_deg)
            });
            let signed = (r.stretch_s_wet - r.stretch_s_dry) / r.stretch_s_dry;
            println!(
                "{kind} A = {a:.6}: FE theta_d {:.6} deg, jump {signed:+.4e}, H_T {:.12} | shooting A {:.6}, jump {:.4e}, H_T {:.12}",
                r.theta_d_deg, r.energy, sh.contact_reference, sh.stretch_jump, sh.energy
            );
            // the same family: at the FE's drop angle the shooting member has the FE's A and energy
            assert!(
                (sh.contact_reference - a).abs() < 1e-4,
                "{kind}: A {} vs {a}",
                sh.contact_reference
            );
            assert!(
                (sh.energy - r.energy).abs() < 1e-5 * r.energy.abs(),
                "{kind}: energy"
            );
            assert!(
                (sh.stretch_jump - r.stretch_jump).abs() < 1e-3,
                "{kind}: jump"
            );
            members.push((a, r.theta_d_deg, signed, r.energy));
            prev = Some(sol);
        }
        // nine warm-started solves on one mesh: one symbolic factorization
        assert_eq!(
            solver.symbolic_analyses(),
            1,
            "{kind}: symbolic factorization reused"
        );
        // the energy along the family is minimal at the member nearest A*, and a parabola through
        // the three lowest members puts the minimum at A* within the mesh tolerance
        let imin = (0..members.len())
            .min_by(|&i, &j| members[i].3.partial_cmp(&members[j].3).unwrap())
            .unwrap();
        assert_eq!(imin, 4, "{kind}: lowest energy at member {imin}");
        let (x0, x1) = (members[3].0, members[4].0);
        let (e0, e1, e2) = (members[3].3, members[4].3, members[5].3);
        let h = x1 - x0;
        let a_min = x1 - 0.5 * h * (e2 - e0) / (e2 - 2.0 * e1 + e0);
        // the signed stretch jump changes sign at A*
        let z = (0..members.len() - 1)
            .find(|&i| members[i].2 * members[i + 1].2 <= 0.0)
            .expect("jump changes sign");
        let (xa, ya, xb, yb) = (
            members[z].0,
            members[z].2,
            members[z + 1].0,
            members[z + 1].2,
        );
        let a_zero = xa - ya * (xb - xa) / (yb - ya);
        println!("{kind}: A* = {a_star:.6}, energy-parabola minimum {a_min:.6}, zero of the jump {a_zero:.6}, free theta_d {:.6}", free_rep.theta_d_deg);
        assert!(
            (a_min - a_star).abs() < 2e-4,
            "{kind}: parabola minimum {a_min} vs {a_star}"
        );
        assert!(
            (a_zero - a_star).abs() < 2e-4,
            "{kind}: jump zero {a_zero} vs {a_star}"
        );
        // (members are warm-started from their neighbours: their drop guides differ at the 1e-8 level)
        assert!(
            members
                .iter()
                .all(|m| m.3 >= free.info().energy() - 1e-7 * free.info().energy().abs()),
            "{kind}: the free minimum is lowest"
        );
        // the unconstrained minimizer's drop angle is the family's at A*
        let t_interp = members[4].1 + (a_star - members[4].0) / h * (members[5].1 - members[4].1);
        assert!(
            (t_interp - free_rep.theta_d_deg).abs() < 0.01,
            "{kind}: theta_d {t_interp} vs {}",
            free_rep.theta_d_deg
        );
    }
}
