//! Pinned contact lines on a membrane: the pinning force of the I2 form
//! f = [(T_wm^m)^2 - (T_dm^m)^2] / (2 T0^m lambda_phi) checked against a
//! finite difference of H_T along the force-only family, its rigid limit
//! cos theta_Y - cos theta_d, the family member at the same A, and a line
//! sliding at a bound.

use elastocap_model::{ContactState, Kind, Scene};
use elastocap_shoot::{pinned_at, pinned_state, shoot, shoot_family_member, ShootSettings};

fn membrane(kind: Kind, t0: f64, v: f64, contact: &str) -> Scene {
    Scene::from_toml_str(&format!(
        "kind = \"{}\"\n[drop]\nvolume = {v}\n[membrane]\npretension = {t0}\n\
         [surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[gravity]\nomega2 = 10\n{contact}",
        kind.name()
    ))
    .unwrap()
}

fn force(r: &elastocap_model::Report) -> f64 {
    r.contact.unwrap().pinning_force
}

/// dH_T/dA along the family at fixed (V, T0) by central differences is
/// -2 pi a f: the derivation of (5.8e) for I2, with its sign.
#[test]
fn the_pinning_force_is_minus_dh_da_over_2_pi_a() {
    let st = ShootSettings::default();
    for (kind, t0, v, a0) in [
        (Kind::Sessile, 1.5, 0.05, 0.30),
        (Kind::Sessile, 1.5, 0.05, 0.40),
        (Kind::Pendent, 2.0, 0.05, 0.30),
    ] {
        let s = membrane(kind, t0, v, "");
        let (r, a_free) = pinned_at(&s, a0, &st).unwrap();
        let h = 1e-4;
        let e = |a: f64| pinned_at(&s, a, &st).unwrap().0.energy;
        let dh = (e(a0 + h) - e(a0 - h)) / (2.0 * h);
        let predicted = -2.0 * std::f64::consts::PI * r.contact_radius * force(&r);
        eprintln!(
            "{kind:?} T0 {t0} A {a0} (free {a_free:.4}): dH/dA {dh:.10} -2 pi a f {predicted:.10} \
             f {:.6} jump {:.5}",
            force(&r),
            r.contact.unwrap().stretch_jump_signed
        );
        assert!(
            (dh - predicted).abs() < 1e-6 * predicted.abs().max(1e-3),
            "{dh} {predicted}"
        );
        // advance (f > 0) when pinned inside the free line, recede outside it
        assert_eq!(force(&r) > 0.0, a0 < a_free);
        // the stretch jump has the force's sign
        assert_eq!(
            r.contact.unwrap().stretch_jump_signed > 0.0,
            force(&r) > 0.0
        );
        assert!(r.force_balance_residual < 1e-9 && r.pretension_residual < 1e-9);
        assert!(r.errors.as_ref().unwrap().of("pinning_force") < 1e-8);
    }
}

/// T0 -> infinity: the membrane's force tends to the plane's cos theta_Y
/// - cos theta_d, as 1/T0, and to the rigid plane pinned at a = A.
#[test]
fn the_rigid_limit_of_the_pinning_force() {
    let st = ShootSettings::default();
    let cos_y = 75f64.to_radians().cos();
    let a_pin = 0.25;
    let plane = Scene::from_toml_str(&format!(
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[substrate]\nrigid = true\n\
         [surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[gravity]\nomega2 = 10\n\
         [contact]\npinned = true\ncontact_radius = {a_pin}\n"
    ))
    .unwrap();
    let f_plane = force(&pinned_state(&plane, &st).unwrap());
    let mut last = (f64::INFINITY, f64::INFINITY);
    for t0 in [1e2, 1e3, 1e4, 1e5] {
        let (r, _) = pinned_at(&membrane(Kind::Sessile, t0, 0.05, ""), a_pin, &st).unwrap();
        let f = force(&r);
        let own = (f - (cos_y - r.theta_d_deg.to_radians().cos())).abs();
        let to_plane = (f - f_plane).abs();
        eprintln!("T0 {t0:e}: f {f:.10} |f - (cos Y - cos theta_d)| {own:.3e} |f - f_plane| {to_plane:.3e}");
        assert!(
            own < 0.5 * last.0 && to_plane < 0.5 * last.1,
            "{own} {to_plane} {last:?}"
        );
        assert!(own < 20.0 / t0 && to_plane < 20.0 / t0);
        last = (own, to_plane);
    }
    assert!(last.0 < 1e-4 && last.1 < 1e-4);
}

/// A pinned scene and the family member (§4) at the drop angle it takes
/// are the same state: the same A, stretches, energy.
#[test]
fn a_pinned_scene_is_the_family_member_at_its_reference_radius() {
    let st = ShootSettings::default();
    let s = membrane(
        Kind::Sessile,
        1.5,
        0.05,
        "[contact]\npinned = true\ncontact_reference = 0.3\n",
    );
    let r = shoot(&s, &st).unwrap();
    assert_eq!(r.contact.unwrap().contact_state, ContactState::Pinned);
    let m = shoot_family_member(&s, r.theta_d_deg.to_radians(), &st).unwrap();
    assert!(
        (m.contact_reference - 0.3).abs() < 1e-9,
        "{}",
        m.contact_reference
    );
    assert!((m.stretch_s_wet - r.stretch_s_wet).abs() < 1e-9);
    assert!((m.stretch_s_dry - r.stretch_s_dry).abs() < 1e-9);
    assert!((m.energy - r.energy).abs() < 1e-9 * r.energy.abs());
    assert!((m.stretch_jump - r.stretch_jump).abs() < 1e-9);
    assert!((m.theta_wm.to_degrees() - r.theta_wm_deg).abs() < 1e-7);
}

/// With hysteresis angles a line pinned too far inside advances: the state
/// at the advancing bound, its force f_A, its line moved outwards; a line
/// inside the range stays pinned.
#[test]
fn a_line_past_its_bound_slides_there() {
    let st = ShootSettings::default();
    let cos_y = 75f64.to_radians().cos();
    let angles = "receding_angle_deg = 60\nadvancing_angle_deg = 80\n";
    let adv = shoot(
        &membrane(
            Kind::Sessile,
            1.5,
            0.05,
            &format!("[contact]\npinned = true\ncontact_reference = 0.25\n{angles}"),
        ),
        &st,
    )
    .unwrap();
    let c = adv.contact.unwrap();
    assert_eq!(c.contact_state, ContactState::Advancing);
    let f_a = cos_y - 80f64.to_radians().cos();
    assert!(
        (c.pinning_force - f_a).abs() < 1e-9,
        "{} {f_a}",
        c.pinning_force
    );
    assert!(adv.contact_reference > 0.25);
    // between the free line and the bound: still pinned
    let kept = shoot(
        &membrane(
            Kind::Sessile,
            1.5,
            0.05,
            &format!("[contact]\npinned = true\ncontact_reference = 0.35\n{angles}"),
        ),
        &st,
    )
    .unwrap();
    assert_eq!(kept.contact.unwrap().contact_state, ContactState::Pinned);
    // a free line with angles reports its state free
    let free = shoot(
        &membrane(Kind::Sessile, 1.5, 0.05, &format!("[contact]\n{angles}")),
        &st,
    )
    .unwrap();
    assert_eq!(free.contact.unwrap().contact_state, ContactState::Free);
    assert_eq!(free.contact.unwrap().pinning_force, 0.0);
}
