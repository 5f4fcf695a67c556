//! The force-only family of §4: at the drop angle of the full solution the
//! member coincides with `shoot` (no stretch jump), and H_T along the family
//! is minimal there (5.12).

use elastocap_model::{Kind, Scene};
use elastocap_shoot::{shoot, shoot_family_member, ShootError, ShootSettings};

#[test]
fn family_member_at_the_solution_is_the_solution_and_the_energy_minimum() {
    let st = ShootSettings::default();
    for (kind, v) in [(Kind::Sessile, 0.05), (Kind::Pendent, 0.0548)] {
        let sc = Scene::default_scene()
            .with_kind(kind)
            .with_volume(v)
            .unwrap();
        let r = shoot(&sc, &st).unwrap();
        let th = r.theta_d_deg.to_radians();
        let m = shoot_family_member(&sc, th, &st).unwrap();
        assert!(m.stretch_jump < 1e-9, "{kind:?}: jump {}", m.stretch_jump);
        assert!((m.contact_reference - r.contact_reference).abs() < 1e-9);
        assert!((m.energy - r.energy).abs() < 1e-10);
        assert!((m.t_wm_m - m.t_dm_m).abs() < 1e-9);
        assert!(m.force_balance_residual < 1e-10);
        let mut prev_left = m.energy;
        let mut prev_right = m.energy;
        for d in [0.5f64, 2.0, 6.0] {
            let lo = shoot_family_member(&sc, th - d.to_radians(), &st).unwrap();
            let hi = shoot_family_member(&sc, th + d.to_radians(), &st).unwrap();
            // energy grows away from the solution on both sides, stretch jumps
            assert!(
                lo.energy > prev_left && hi.energy > prev_right,
                "{kind:?} d={d}"
            );
            assert!(lo.stretch_jump > 1e-3 && hi.stretch_jump > 1e-3);
            assert!(lo.force_balance_residual < 1e-10 && hi.force_balance_residual < 1e-10);
            // (3.7) and (3.10) put the contact circle at the same A on both sides
            assert!(
                lo.contact_reference > m.contact_reference
                    && hi.contact_reference < m.contact_reference
            );
            prev_left = lo.energy;
            prev_right = hi.energy;
        }
        // stationary: the centred slope vanishes to O(d^2)
        let d = 0.2f64.to_radians();
        let lo = shoot_family_member(&sc, th - d, &st).unwrap().energy;
        let hi = shoot_family_member(&sc, th + d, &st).unwrap().energy;
        let slope = (hi - lo) / (2.0 * d);
        let curv = (hi + lo - 2.0 * m.energy) / (d * d);
        assert!(
            curv > 0.0 && slope.abs() < 2e-3 * curv,
            "{kind:?}: slope {slope} curvature {curv}"
        );
    }
}

#[test]
fn bad_family_angle_is_a_typed_error() {
    let sc = Scene::default_scene();
    let e = shoot_family_member(&sc, 4.0, &ShootSettings::default()).unwrap_err();
    assert!(matches!(
        e,
        ShootError::InvalidSettings {
            field: "theta_d",
            ..
        }
    ));
}
