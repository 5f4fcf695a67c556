//! Stick-slide volume paths by shooting (the reference for the FE's
//! `sweep --hysteresis`): on a rigid plane and on a membrane.

use elastocap_model::{ContactState, Scene};
use elastocap_shoot::{hysteresis_path, shoot, ShootSettings};

const ANGLES: &str = "receding_angle_deg = 55\nadvancing_angle_deg = 95\n";

fn plane() -> Scene {
    Scene::from_toml_str(&format!(
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[substrate]\nrigid = true\n\
         [surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[gravity]\nomega2 = 10\n[contact]\n{ANGLES}"
    ))
    .unwrap()
}

fn lin(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
        .collect()
}

/// Evaporation then inflation on a rigid plane: pinned (a fixed, theta_d
/// falling), receding at theta_R (a falling), pinned again when the volume
/// grows (theta_d rising), advancing at theta_A (a growing).
#[test]
fn a_drop_on_a_plane_sticks_and_slides() {
    let st = ShootSettings::default();
    let mut vols = lin(0.05, 0.01, 21);
    vols.extend(lin(0.012, 0.12, 28));
    let path = hysteresis_path(&plane(), &vols, &st).unwrap();
    assert!(path.end.is_none(), "{:?}", path.end);
    let rows = &path.rows;
    use ContactState::*;
    let states: Vec<ContactState> = rows
        .iter()
        .map(|r| r.contact.unwrap().contact_state)
        .collect();
    eprintln!("{states:?}");
    assert_eq!(states[0], Free);
    assert!((rows[0].theta_d_deg - 75.0).abs() < 1e-7);
    let rec = states.iter().position(|s| *s == Receding).unwrap();
    let adv = states.iter().position(|s| *s == Advancing).unwrap();
    // pinned: the radius of the free drop, the angle falling
    for w in rows[1..rec].windows(2) {
        assert!((w[1].contact_radius - rows[0].contact_radius).abs() < 1e-10);
        assert!(w[1].theta_d_deg < w[0].theta_d_deg);
    }
    assert!(rows[rec - 1].theta_d_deg >= 55.0 - 1e-9);
    // receding at theta_R within its estimate, the radius falling
    for r in &rows[rec..21] {
        assert_eq!(r.contact.unwrap().contact_state, Receding);
        assert!(
            (r.theta_d_deg - 55.0).abs() < 1e-7 + r.error_of(elastocap_model::Quantity::ThetaD)
        );
    }
    assert!(rows[rec..21]
        .windows(2)
        .all(|w| w[1].contact_radius < w[0].contact_radius));
    // inflation: pinned where the line stopped, then advancing at theta_A
    assert!(states[21..adv].iter().all(|s| *s == Pinned));
    assert!(rows[21..adv]
        .iter()
        .all(|r| (r.contact_radius - rows[20].contact_radius).abs() < 1e-10));
    assert!(rows[21..adv]
        .windows(2)
        .all(|w| w[1].theta_d_deg > w[0].theta_d_deg));
    for w in rows[adv..].windows(2) {
        assert!((w[1].theta_d_deg - 95.0).abs() < 1e-7);
        assert!(w[1].contact_radius > w[0].contact_radius);
    }
    // the force: in range while pinned, at its bound while sliding
    let cos_y = 75f64.to_radians().cos();
    let (f_r, f_a) = (
        cos_y - 55f64.to_radians().cos(),
        cos_y - 95f64.to_radians().cos(),
    );
    for r in rows {
        let c = r.contact.unwrap();
        match c.contact_state {
            Pinned | Free => {
                assert!(c.pinning_force >= f_r - 1e-12 && c.pinning_force <= f_a + 1e-12)
            }
            Receding => assert!((c.pinning_force - f_r).abs() < 1e-15),
            Advancing => assert!((c.pinning_force - f_a).abs() < 1e-15),
        }
    }
}

/// A membrane pinned at the free line's A of V = 0.05: along a volume path
/// the signed stretch jump changes sign where the free equilibrium's A
/// passes the pinned one (at V = 0.05), negative below, positive above.
#[test]
fn a_pinned_membrane_path_changes_the_sign_of_its_stretch_jump() {
    let st = ShootSettings::default();
    let base = "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n\
                [surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[gravity]\nomega2 = 10\n";
    let free = Scene::from_toml_str(base).unwrap();
    let a_free = shoot(&free, &st).unwrap().contact_reference;
    let pinned = Scene::from_toml_str(&format!(
        "{base}[contact]\npinned = true\ncontact_reference = {a_free}\nreceding_angle_deg = 20\n\
         advancing_angle_deg = 130\n"
    ))
    .unwrap();
    let vols = lin(0.03, 0.07, 9);
    let path = hysteresis_path(&pinned, &vols, &st).unwrap();
    assert!(path.end.is_none());
    for (r, v) in path.rows.iter().zip(&vols) {
        let c = r.contact.unwrap();
        assert_eq!(c.contact_state, ContactState::Pinned, "V {v}");
        assert!((r.contact_reference - a_free).abs() < 1e-9);
        let a_v = shoot(&free.with_volume(*v).unwrap(), &st)
            .unwrap()
            .contact_reference;
        eprintln!(
            "V {v:.3}: jump {:+.3e} f {:+.3e} free A {a_v:.5} pinned {a_free:.5}",
            c.stretch_jump_signed, c.pinning_force
        );
        // a larger drop would spread (f > 0): the wet side stretched more
        let sign = (a_v - a_free).signum();
        if (a_v - a_free).abs() > 1e-9 {
            assert_eq!(c.stretch_jump_signed.signum(), sign, "V {v}");
            assert_eq!(c.pinning_force.signum(), sign);
        } else {
            assert!(c.stretch_jump_signed.abs() < 1e-8);
        }
    }
}

/// Stick-slide on a membrane: the same rule with the membrane's force
/// (docs/theory.md §12): receding with f = f_R held and A falling,
/// pinned again, advancing with f = f_A and A growing.
#[test]
fn a_drop_on_a_membrane_sticks_and_slides() {
    let st = ShootSettings::default();
    let scene = Scene::from_toml_str(
        "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n\
         [surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[gravity]\nomega2 = 10\n\
         [contact]\nreceding_angle_deg = 65\nadvancing_angle_deg = 85\n",
    )
    .unwrap();
    let mut vols = lin(0.05, 0.015, 8);
    vols.extend(lin(0.02, 0.09, 8));
    let path = hysteresis_path(&scene, &vols, &st).unwrap();
    assert!(path.end.is_none(), "{:?}", path.end);
    let cos_y = 75f64.to_radians().cos();
    let (f_r, f_a) = (
        cos_y - 65f64.to_radians().cos(),
        cos_y - 85f64.to_radians().cos(),
    );
    use ContactState::*;
    let mut seen = vec![];
    for (k, r) in path.rows.iter().enumerate() {
        let c = r.contact.unwrap();
        eprintln!(
            "V {:.4} {:?} A {:.5} f {:+.5} jump {:+.4}",
            vols[k], c.contact_state, r.contact_reference, c.pinning_force, c.stretch_jump_signed
        );
        if seen.last() != Some(&c.contact_state) {
            seen.push(c.contact_state);
        }
        match c.contact_state {
            Receding => assert!((c.pinning_force - f_r).abs() < 1e-9),
            Advancing => assert!((c.pinning_force - f_a).abs() < 1e-9),
            _ => assert!(c.pinning_force >= f_r - 1e-12 && c.pinning_force <= f_a + 1e-12),
        }
        if k > 0 {
            let prev = &path.rows[k - 1];
            let d = r.contact_reference - prev.contact_reference;
            match c.contact_state {
                Receding => assert!(d < 0.0),
                Advancing => assert!(d > 0.0),
                _ => assert!(d.abs() < 1e-9),
            }
        }
    }
    assert_eq!(seen, vec![Free, Pinned, Receding, Pinned, Advancing]);
}
