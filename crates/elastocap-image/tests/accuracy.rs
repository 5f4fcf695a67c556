//! Edge accuracy on frames rendered from independent Young–Laplace outlines:
//! the drop's sub-pixel points against the true outline (RMS in px), the
//! needle's diameter and direction (scale and tilt), the baseline.

mod support;

use elastocap_image::{find_outline, Branch, DropKind, Expect, Outline, OutlineSettings, Roi};
use support::render::{
    render_membrane, render_pendant, render_pendant_bent, render_sessile, render_sessile_needle,
    Look, Place, Rendered, Truth,
};

fn errors(o: &Outline, r: &Rendered) -> (f64, f64, usize) {
    let truth = Truth::new(&r.drop);
    let d: Vec<f64> = o
        .drop_points()
        .map(|p| truth.distance((p.x, p.y)))
        .collect();
    let rms = (d.iter().map(|v| v * v).sum::<f64>() / d.len() as f64).sqrt();
    let max = d.iter().copied().fold(0.0, f64::max);
    (rms, max, d.len())
}

/// RMS of the drop points' distances to the truth over their own sigma.
fn z_rms(o: &Outline, r: &Rendered) -> f64 {
    let truth = Truth::new(&r.drop);
    let z: Vec<f64> = o
        .drop_points()
        .map(|p| truth.distance((p.x, p.y)) / p.sigma)
        .collect();
    (z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64).sqrt()
}

fn report(tag: &str, o: &Outline, r: &Rendered) -> (f64, f64) {
    let (rms, max, n) = errors(o, r);
    eprintln!(
        "{tag}: median sigma {:.4} px, rms(error/sigma) {:.2}",
        o.stats.median_sigma_px,
        z_rms(o, r)
    );
    eprintln!(
        "{tag}: {n} drop points, rms {rms:.4} px, max {max:.4} px, blur {:.2}, tilt {:.4} deg (true {:.4}), near corners {}, rejected {}",
        o.stats.blur_px, o.tilt_deg, r.place.tilt_deg, o.stats.near_corners, o.stats.rejected
    );
    (rms, max)
}

fn pendant_place(tilt: f64, dx: f64) -> Place {
    Place {
        apex: (320.3 + dx, 560.6),
        b_px: 150.0,
        tilt_deg: tilt,
    }
}

#[test]
fn pendant_clean_edges_within_0_05_px() {
    for blur in [1.0, 1.5, 2.0] {
        let r = render_pendant(
            0.3,
            0.55,
            pendant_place(0.0, 0.0),
            &Look::clean(640, 640, blur),
            "clean.png",
        );
        let s = OutlineSettings {
            needle_diameter_mm: Some(1.0),
            ..Default::default()
        };
        let o = find_outline(&r.frame, &s).unwrap();
        assert_eq!(o.kind, DropKind::Pendant);
        let (rms, _) = report(&format!("pendant blur {blur}"), &o, &r);
        assert!(rms <= 0.05, "rms {rms}");
        let n = o.needle.unwrap();
        let derr = n.diameter_px - r.needle_diameter_px;
        eprintln!(
            "  diameter {:.4} px (true {:.4}), error {derr:.4}",
            n.diameter_px, r.needle_diameter_px
        );
        assert!(derr.abs() < 0.05, "diameter error {derr}");
        assert!(o.tilt_deg.abs() < 0.01, "tilt {}", o.tilt_deg);
        let scale = o.scale.unwrap().px_per_mm;
        assert!((scale / r.needle_diameter_px - 1.0).abs() < 1e-3);
    }
}

#[test]
fn pendant_real_noise_tilt_spot_uneven_light() {
    // 8 bit, 1% noise, 25% uneven background, a bright spot, tilt, sub-pixel offsets
    for (seed, tilt, dx) in [(1u64, 1.5, 0.37), (2, -2.0, -0.81), (3, 0.7, 0.5)] {
        let r = render_pendant(
            0.3,
            0.55,
            pendant_place(tilt, dx),
            &Look::real(640, 640, 1.5, seed),
            "real.png",
        );
        let s = OutlineSettings {
            needle_diameter_mm: Some(1.0),
            ..Default::default()
        };
        let o = find_outline(&r.frame, &s).unwrap();
        let (rms, _) = report(&format!("pendant real tilt {tilt}"), &o, &r);
        assert!(rms <= 0.08, "rms {rms}");
        assert!(
            (o.tilt_deg - tilt).abs() < 0.02,
            "tilt {} vs {tilt}",
            o.tilt_deg
        );
        let n = o.needle.unwrap();
        let derr = n.diameter_px - r.needle_diameter_px;
        eprintln!(
            "  diameter error {derr:.4} px (+- {:.4})",
            n.diameter_error_px
        );
        assert!(derr.abs() < 0.1, "diameter error {derr}");
        // contact points on the rim, the apex on the outline
        for (c, t) in [
            (n.contact_left, r.contacts[0]),
            (n.contact_right, r.contacts[1]),
        ] {
            let e = (c.x - t.0).hypot(c.y - t.1);
            eprintln!("  contact error {e:.3} px");
            assert!(e < 0.5, "contact {c:?} vs {t:?}");
        }
        let (ax, ay) = r.place.apex;
        assert!(
            (o.apex.x - ax).hypot(o.apex.y - ay) < 0.5,
            "apex {:?} vs {:?}",
            o.apex,
            r.place.apex
        );
        // the branches: both sides of the drop and both walls present, no stray branch
        for b in [
            Branch::DropLeft,
            Branch::DropRight,
            Branch::NeedleLeft,
            Branch::NeedleRight,
        ] {
            assert!(o.branch(b).count() > 30, "{b:?}");
        }
        assert!(o.points.iter().all(|p| !matches!(
            p.branch,
            Branch::Mirror | Branch::Substrate | Branch::Membrane
        )));
        // the drop's own symmetry axis: the same tilt without the needle
        let sym = o.symmetry_axis().unwrap();
        let sym_tilt = sym.dir.x.atan2(sym.dir.y).to_degrees();
        eprintln!("  symmetry-axis tilt {sym_tilt:.4} deg");
        assert!(
            (sym_tilt - tilt).abs() < 0.1,
            "symmetry tilt {sym_tilt} vs {tilt}"
        );
        // the apex-radius starting value
        let b0 = o.apex_radius_px().unwrap();
        assert!((b0 / 150.0 - 1.0).abs() < 0.05, "apex radius {b0}");
    }
}

#[test]
fn roi_holding_the_drop_gives_the_same_outline() {
    let r = render_pendant(
        0.3,
        0.55,
        pendant_place(0.8, 0.2),
        &Look::real(640, 640, 1.2, 7),
        "roi.png",
    );
    let full = find_outline(&r.frame, &OutlineSettings::default()).unwrap();
    let s = OutlineSettings {
        roi: Some(Roi {
            x: 100,
            y: 0,
            w: 440,
            h: 630,
        }),
        ..Default::default()
    };
    let part = find_outline(&r.frame, &s).unwrap();
    let (a, _) = report("full", &full, &r);
    let (b, _) = report("roi", &part, &r);
    assert!(a < 0.08 && b < 0.08);
    assert!((full.apex.x - part.apex.x).abs() < 0.05 && (full.apex.y - part.apex.y).abs() < 0.05);
    assert!((full.tilt_deg - part.tilt_deg).abs() < 0.01);
    // the same frame twice: the same bits
    let again = find_outline(&r.frame, &OutlineSettings::default()).unwrap();
    assert_eq!(full, again);
}

fn sessile_place(tilt: f64) -> Place {
    Place {
        apex: (320.4, 180.7),
        b_px: 170.0,
        tilt_deg: tilt,
    }
}

#[test]
fn sessile_on_a_dark_substrate() {
    for (theta, tilt, seed) in [(70.0, 0.0, 1u64), (120.0, 1.2, 2), (40.0, -1.0, 3)] {
        let r = render_sessile(
            0.4,
            theta,
            sessile_place(tilt),
            &Look::real(640, 480, 1.5, seed),
            None,
            "sessile.png",
        );
        let o = find_outline(&r.frame, &OutlineSettings::default()).unwrap();
        assert_eq!(o.kind, DropKind::Sessile);
        let (rms, _) = report(&format!("sessile theta {theta}"), &o, &r);
        assert!(rms <= 0.08, "rms {rms}");
        let b = o.baseline.unwrap();
        assert!(b.substrate && !b.mirror);
        for (c, t) in [
            (b.contact_left, r.contacts[0]),
            (b.contact_right, r.contacts[1]),
        ] {
            let e = (c.x - t.0).hypot(c.y - t.1);
            eprintln!("  contact error {e:.3} px");
            assert!(e < 0.4, "contact {c:?} vs {t:?}");
        }
        assert!(
            (o.tilt_deg - tilt).abs() < 0.03,
            "tilt {} vs {tilt}",
            o.tilt_deg
        );
        assert!(o.branch(Branch::Substrate).count() > 50);
    }
}

#[test]
fn sessile_with_its_mirror_image() {
    for (theta, tilt, seed) in [(100.0, 0.0, 4u64), (65.0, 1.5, 5), (140.0, -0.6, 6)] {
        let mut look = Look::real(640, 600, 1.5, seed);
        look.spot = 0.5;
        let place = Place {
            apex: (320.4, 100.7),
            b_px: 130.0,
            tilt_deg: tilt,
        };
        let r = render_sessile(0.4, theta, place, &look, Some(0.3), "mirror.png");
        let o = find_outline(&r.frame, &OutlineSettings::default()).unwrap();
        assert_eq!(o.kind, DropKind::Sessile);
        let (rms, _) = report(&format!("mirror theta {theta}"), &o, &r);
        assert!(rms <= 0.08, "rms {rms}");
        let b = o.baseline.unwrap();
        assert!(b.mirror && !b.substrate);
        for (c, t) in [
            (b.contact_left, r.contacts[0]),
            (b.contact_right, r.contacts[1]),
        ] {
            let e = (c.x - t.0).hypot(c.y - t.1);
            eprintln!("  contact error {e:.3} px");
            assert!(e < 0.4, "contact {c:?} vs {t:?}");
        }
        assert!(
            (o.tilt_deg - tilt).abs() < 0.1,
            "tilt {} vs {tilt}",
            o.tilt_deg
        );
        // the mirror image is never taken for the drop
        // offset > 0 is below the baseline (its direction points right)
        let below = o
            .drop_points()
            .filter(|p| b.line.offset(p.point()) > 0.5)
            .count();
        assert_eq!(below, 0, "drop points below the baseline");
        assert!(o.branch(Branch::Mirror).count() > 50);
    }
}

#[test]
fn drop_on_a_membrane() {
    let place = Place {
        apex: (320.2, 150.4),
        b_px: 120.0,
        tilt_deg: 0.5,
    };
    let r = render_membrane(
        0.3,
        75.0,
        place,
        8.0,
        0.12,
        &Look::real(640, 400, 1.3, 9),
        "membrane.png",
    );
    let o = find_outline(&r.frame, &OutlineSettings::default()).unwrap();
    assert_eq!(o.kind, DropKind::Membrane);
    let (rms, _) = report("membrane", &o, &r);
    assert!(rms <= 0.08, "rms {rms}");
    let b = o.baseline.unwrap();
    for (c, t) in [
        (b.contact_left, r.contacts[0]),
        (b.contact_right, r.contacts[1]),
    ] {
        let e = (c.x - t.0).hypot(c.y - t.1);
        eprintln!("  contact error {e:.3} px");
        assert!(e < 0.5, "contact {c:?} vs {t:?}");
    }
    assert!(o.branch(Branch::Membrane).count() > 500);
    assert!(o.drop_points().count() > 300);
    let _ = Expect::Membrane;
}

#[test]
fn sessile_with_the_needle_in_it() {
    for (theta, tilt, seed) in [(80.0, 0.0, 21u64), (110.0, 1.0, 22)] {
        let look = Look::real(640, 480, 1.5, seed);
        let r = render_sessile_needle(
            0.4,
            theta,
            sessile_place(tilt),
            30.0,
            &look,
            "needle-in.png",
        );
        let s = OutlineSettings {
            needle_diameter_mm: Some(0.5),
            ..Default::default()
        };
        let o = find_outline(&r.frame, &s).unwrap();
        assert_eq!(o.kind, DropKind::Sessile);
        assert!(!o.apex_visible);
        let (rms, _) = report(&format!("needle in, theta {theta}"), &o, &r);
        assert!(rms <= 0.08, "rms {rms}");
        let b = o.baseline.unwrap();
        for (c, t) in [
            (b.contact_left, r.contacts[0]),
            (b.contact_right, r.contacts[1]),
        ] {
            let e = (c.x - t.0).hypot(c.y - t.1);
            eprintln!("  contact error {e:.3} px");
            assert!(e < 0.4, "contact {c:?} vs {t:?}");
        }
        assert!(
            (o.tilt_deg - tilt).abs() < 0.03,
            "tilt {} vs {tilt}",
            o.tilt_deg
        );
        let n = o.needle.unwrap();
        assert!(
            (n.diameter_px - 60.0).abs() < 0.05,
            "needle {}",
            n.diameter_px
        );
        assert!((o.scale.unwrap().px_per_mm - 120.0).abs() < 0.1);
        for br in [
            Branch::DropLeft,
            Branch::DropRight,
            Branch::NeedleLeft,
            Branch::NeedleRight,
            Branch::Substrate,
        ] {
            assert!(o.branch(br).count() > 30, "{br:?}");
        }
    }
}

#[test]
fn pendant_hard_light_noise_and_blur() {
    // 3% noise, a 50% light gradient with vignetting, blur 2 px, 8 bit
    let mut look = Look::real(640, 640, 2.0, 31);
    look.noise = 0.03;
    look.uneven = 0.5;
    let r = render_pendant(0.3, 0.55, pendant_place(-1.2, 0.3), &look, "hard.png");
    let s = OutlineSettings {
        needle_diameter_mm: Some(1.0),
        ..Default::default()
    };
    let o = find_outline(&r.frame, &s).unwrap();
    let (rms, _) = report("pendant hard", &o, &r);
    assert!(rms <= 0.12, "rms {rms}");
    assert!(
        o.stats.background_variation > 0.3,
        "the gradient was flattened out"
    );
    assert!((o.tilt_deg + 1.2).abs() < 0.03, "tilt {}", o.tilt_deg);
    let n = o.needle.unwrap();
    assert!((n.diameter_px - r.needle_diameter_px).abs() < 0.1);
}

#[test]
fn a_needle_that_is_not_vertical() {
    // a level camera, the needle leaning 1.5 deg: the walls give the needle's
    // direction, the drop's symmetry axis gravity's
    let r = render_pendant_bent(
        0.3,
        0.55,
        pendant_place(0.0, 0.2),
        1.5,
        &Look::real(640, 640, 1.5, 41),
        "bent.png",
    );
    let o = find_outline(&r.frame, &OutlineSettings::default()).unwrap();
    let (rms, _) = report("bent needle", &o, &r);
    assert!(rms <= 0.08, "rms {rms}");
    assert!(
        (o.tilt_deg - 1.5).abs() < 0.03,
        "needle direction {}",
        o.tilt_deg
    );
    let sym = o.symmetry_axis().unwrap();
    let sym_tilt = sym.dir.x.atan2(sym.dir.y).to_degrees();
    eprintln!(
        "  needle {:.4} deg, symmetry axis {sym_tilt:.4} deg",
        o.tilt_deg
    );
    assert!(sym_tilt.abs() < 0.1, "symmetry axis {sym_tilt}");
    assert!((o.needle.unwrap().diameter_px - r.needle_diameter_px).abs() < 0.1);
}
