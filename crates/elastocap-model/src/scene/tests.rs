//! Tests of reading, validating and changing scenes.

use super::*;
use crate::hysteresis::Pin;
use crate::material::Material;

#[test]
fn default_scene_matches_issue() {
    let s = Scene::default_scene();
    assert_eq!(s.kind, Kind::Sessile);
    assert_eq!(s.volume, 0.05);
    assert_eq!(s.pretension(), 1.5);
    let surf = s.surface.unwrap();
    assert!((surf.gamma_sl - (0.5 - 75f64.to_radians().cos())).abs() < 1e-15);
    assert!((surf.gamma_sl - 0.2412).abs() < 1e-4);
    assert_eq!(s.omega2, Some(10.0));
    assert_eq!(s.elements(), 400);
}

#[test]
fn round_trip() {
    let s = Scene::default_scene();
    let back = Scene::from_toml_str(&s.to_toml_string()).unwrap();
    assert_eq!(s, back);
}

#[test]
fn unknown_field_is_named() {
    let text = DEFAULT_SCENE_TOML.replace("volume = 0.05", "volume = 0.05\nvolum = 1");
    let err = Scene::from_toml_str(&text).unwrap_err().to_string();
    assert!(err.contains("volum"), "{err}");
}

#[test]
fn bad_values_are_refused() {
    let cases = [
        ("volume = 0.05", "volume = -0.05", "drop.volume"),
        ("volume = 0.05", "volume = 0.0", "drop.volume"),
        ("volume = 0.05", "volume = nan", "drop.volume"),
        ("pretension = 1.5", "pretension = 0.9", "compression"),
        (
            "young_angle_deg = 75",
            "young_angle_deg = 75\ngamma_sl = 0.2",
            "exclusive",
        ),
        ("young_angle_deg = 75", "gamma_sl = -0.6", "wetting"),
        ("elements = 400", "elements = 3", "mesh.elements"),
        ("omega2 = 10.0", "omega2 = inf", "gravity.omega2"),
    ];
    for (from, to, needle) in cases {
        let text = DEFAULT_SCENE_TOML.replace(from, to);
        let err = Scene::from_toml_str(&text).unwrap_err().to_string();
        assert!(err.to_lowercase().contains(needle), "{to}: {err}");
    }
}

fn err(text: &str) -> String {
    let e = Scene::from_toml_str(text).unwrap_err().to_string();
    assert!(
        !e.contains('\n') && !e.contains('\r'),
        "not one line: {e:?}"
    );
    e
}

#[test]
fn errors_are_one_line_with_odd_keys_and_values() {
    let base = "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n";
    // a key with a newline in it
    let e = err(&format!("{base}\"a\\nb\" = 1\n"));
    assert!(e.contains("membrane.\"a\\nb\" = 1"), "{e}");
    // a multi-line string value
    let e = err(&base.replace("0.05", "\"\"\"one\ntwo\"\"\""));
    assert!(e.contains("drop.volume = \"one\\ntwo\""), "{e}");
    // a long value is cut
    let long = "x".repeat(500);
    let e = err(&base.replace("0.05", &format!("\"{long}\"")));
    assert!(e.len() < 200 && e.contains("..."), "{e}");
    // an inline table and an array of tables
    let e = err(&format!("{base}[gravity]\nomega2 = {{ a = 1 }}\n"));
    assert!(e.contains("gravity.omega2 = (a table)"), "{e}");
    let e = err(&base.replace("[drop]", "[[drop]]"));
    assert!(e.contains("drop = (an array)"), "{e}");
}

#[test]
fn syntax_errors_give_line_column_and_text() {
    let e = err("kind = \"sessile\"\n[drop]\nvolume = = 1\n");
    assert!(
        e.contains("line 3, column 10") && e.contains("volume = = 1"),
        "{e}"
    );
    // offsets are character-based and stay on char boundaries
    let e = err("k\u{e9}\u{1F600} = \u{e9}\n");
    assert!(e.contains("line 1"), "{e}");
    for text in [
        "[",
        "\"",
        "a = '",
        "\u{0}",
        "a = 1\r",
        "[a]\n[a]",
        "=\u{1F600}",
    ] {
        err(text);
    }
}

#[test]
fn counts_are_whole_numbers_in_range() {
    let base = DEFAULT_SCENE_TOML;
    let e = err(&base.replace("elements = 400", "elements = 2000000"));
    assert!(e.contains("mesh.elements = 2000000"), "{e}");
    let e = err(&format!("{base}[solver]\nmax_iterations = 1.5\n"));
    assert!(
        e.contains("solver.max_iterations = 1.5 has the wrong type"),
        "{e}"
    );
    let ok = Scene::from_toml_str(&format!("{base}[solver]\nmax_iterations = 7\n")).unwrap();
    assert_eq!(ok.budget().max_iterations, Some(7));
}

const MR: &str = "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n";

#[test]
fn general_materials_are_read_and_checked() {
    let s = Scene::from_toml_str(&format!(
        "{MR}material = \"mooney-rivlin\"\nc1 = 0.25\nalpha0 = 0.5\nwet_alpha0_ratio = 0.5\n"
    ))
    .unwrap();
    let m = s.membrane().unwrap();
    assert_eq!(
        *m.material(),
        Material::MooneyRivlin {
            c1: 0.25,
            alpha0: 0.5
        }
    );
    assert_eq!(m.wet_alpha0_ratio(), 0.5);
    let l0 = s.pre_stretch().unwrap();
    let t = 0.5 * crate::material::equibiaxial_tension(0.25, l0);
    assert!((t - 1.5).abs() < 1e-14, "{t}");
    assert_eq!(Scene::from_toml_str(&s.to_toml_string()).unwrap(), s);
    assert_eq!(
        s.effects()[1],
        "membrane_strain_mooney_rivlin_swollen".to_string()
    );
    let nh =
        Scene::from_toml_str(&format!("{MR}material = \"neo-hookean\"\nalpha0 = 2\n")).unwrap();
    assert_eq!(nh.material().unwrap().c1(), Some(1.0));
    assert_eq!(nh.membrane().unwrap().wet_alpha0_ratio(), 1.0);
    assert_eq!(Scene::from_toml_str(&nh.to_toml_string()).unwrap(), nh);
    for (extra, needles) in [
        (
            "material = \"mooney-rivlin\"\nalpha0 = 0.5\n",
            &["membrane.c1 is missing", "0 <= c1 <= 1"][..],
        ),
        (
            "material = \"mooney-rivlin\"\nc1 = 0.5\n",
            &["membrane.alpha0 is missing", "mooney-rivlin"],
        ),
        (
            "material = \"mooney-rivlin\"\nc1 = 1.5\nalpha0 = 1\n",
            &["membrane.c1 = 1.5", "out of range", "0 <= c1 <= 1"],
        ),
        (
            "material = \"neo-hookean\"\n",
            &["membrane.alpha0 is missing", "neo-hookean"],
        ),
        (
            "material = \"neo-hookean\"\nalpha0 = 2\nc1 = 0.5\n",
            &[
                "membrane.c1 = 0.5",
                "neo-hookean",
                "only with material = \"mooney-rivlin\"",
            ],
        ),
        ("c1 = 0.5\n", &["membrane.c1 = 0.5", "\"i2\""]),
        (
            "material = \"neo-hookean\"\nalpha0 = 1.5\n",
            &[
                "membrane.pretension = 1.5",
                "alpha0 = 1.5",
                "pretension < alpha0 + 2 gamma_sv = 1.5",
            ],
        ),
        (
            "wet_alpha0_ratio = 0\n",
            &[
                "membrane.wet_alpha0_ratio = 0",
                "out of range",
                "0 < wet_alpha0_ratio",
            ],
        ),
        (
            "wet_alpha0_ratio = \"soft\"\n",
            &["membrane.wet_alpha0_ratio = \"soft\"", "wrong type"],
        ),
        (
            "alpha = 1\n",
            &[
                "membrane.alpha = 1",
                "not a known field",
                "wet_alpha0_ratio",
            ],
        ),
    ] {
        let e = err(&format!("{MR}{extra}"));
        for n in needles {
            assert!(e.contains(n), "{extra:?}: {n:?} not in {e}");
        }
    }
    // the largest neo-Hookean pre-tension counts gamma_sv: alpha0 + 2 gamma_sv
    let e = err(&format!(
        "{MR}material = \"neo-hookean\"\nalpha0 = 1\n[surface]\ngamma_sv = 0.25\ngamma_sl = 0.25\n"
    ));
    assert!(e.contains("= 1.5"), "{e}");
    assert!(Scene::from_toml_str(&format!(
        "{MR}material = \"neo-hookean\"\nalpha0 = 1.01\n[surface]\ngamma_sv = 0.25\ngamma_sl = 0.25\n"
    ))
    .is_ok());
}

#[test]
fn a_rigid_substrate_replaces_the_membrane() {
    let rigid = "kind = \"pendent\"\n[drop]\nvolume = 0.05\n[substrate]\nrigid = true\n";
    let s = Scene::from_toml_str(rigid).unwrap();
    assert!(s.is_rigid() && s.membrane().is_none() && s.material().is_none());
    assert!(s.pretension().is_nan() && s.mechanical_pretension().is_nan());
    assert_eq!(s.parameter(Parameter::Pretension), None);
    assert_eq!(Scene::from_toml_str(&s.to_toml_string()).unwrap(), s);
    assert_eq!(s.effects(), vec!["drop_surface", "volume_constraint"]);
    let e = s.with_pretension(2.0).unwrap_err().to_string();
    assert!(
        e.contains("membrane.pretension = 2") && e.contains("rigid [substrate]"),
        "{e}"
    );
    // a rigid plane has no compression check: gamma_sv is the solid's
    let s = Scene::from_toml_str(&format!(
        "{rigid}[surface]\ngamma_sv = 3\nyoung_angle_deg = 150\n"
    ))
    .unwrap();
    assert_eq!(s.effects()[1], "substrate_surface");
    for (text, needles) in [
        (
            format!("{rigid}[membrane]\npretension = 1.5\n"),
            &["[membrane]", "[substrate]", "mutually exclusive"][..],
        ),
        (
            "kind = \"sessile\"\n[drop]\nvolume = 0.05\n".to_string(),
            &["membrane is missing", "[substrate] with rigid = true"],
        ),
        (
            rigid.replace("true", "false"),
            &["substrate.rigid = false", "rigid = true"],
        ),
        (
            rigid.replace("true", "1"),
            &["substrate.rigid = 1", "wrong type"],
        ),
        (
            rigid.replace("rigid = true", ""),
            &["substrate.rigid is missing"],
        ),
        (
            rigid.replace("rigid = true", "rigid = true\nstiff = 1"),
            &["substrate.stiff = 1", "not a known field"],
        ),
    ] {
        let e = err(&text);
        for n in needles {
            assert!(e.contains(n), "{text:?}: {n:?} not in {e}");
        }
    }
}

const NEEDLE: &str =
    "kind = \"pendent\"\n[drop]\nvolume = 180.0\n[substrate]\nneedle = true\n[gravity]\nomega2 = 0.0175\n";

#[test]
fn a_needle_scene_is_read_and_round_trips() {
    let s = Scene::from_toml_str(NEEDLE).unwrap();
    assert!(s.is_needle() && !s.is_rigid() && s.membrane().is_none());
    assert_eq!(s.pin(), Some(Pin::Rim));
    assert!(s.contact().is_none() && s.hysteresis().is_none());
    assert!(s.pretension().is_nan());
    assert_eq!(
        s.effects(),
        vec!["drop_surface", "gravity", "volume_constraint", "needle_rim"]
    );
    let text = s.to_toml_string();
    assert!(
        text.contains("needle = true") && !text.contains("rigid"),
        "{text}"
    );
    assert_eq!(Scene::from_toml_str(&text).unwrap(), s);
    assert_eq!(s.with_volume(100.0).unwrap().volume(), 100.0);
    // the needle's wettability (Gibbs' criterion at the rim) is optional
    let w = Scene::from_toml_str(&format!(
        "{NEEDLE}[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 60\n"
    ))
    .unwrap();
    assert_eq!(Scene::from_toml_str(&w.to_toml_string()).unwrap(), w);
    for (text, needles) in [
        (
            NEEDLE.replace("pendent", "sessile"),
            &["kind = \"sessile\"", "substrate.needle = true", "pendent"][..],
        ),
        (
            format!("{NEEDLE}[membrane]\npretension = 2\n"),
            &["membrane.pretension = 2", "needle", "only support"],
        ),
        (
            NEEDLE.replace("needle = true", "needle = true\nrigid = true"),
            &["substrate.rigid", "one support"],
        ),
        (
            format!("{NEEDLE}[contact]\nreceding_angle_deg = 30\n"),
            &["contact = (a table)", "rim"],
        ),
        (
            NEEDLE.replace("needle = true", "needle = false"),
            &["substrate.needle = false", "needle = true"],
        ),
        (
            NEEDLE.replace("needle = true", "needle = 1"),
            &["substrate.needle = 1", "wrong type"],
        ),
        (
            NEEDLE.replace("needle = true", "pointy = true"),
            &["substrate.pointy", "rigid, needle"],
        ),
    ] {
        let e = err(&text);
        for n in needles {
            assert!(e.contains(n), "{text:?}: {n:?} not in {e}");
        }
    }
}

#[test]
fn a_pinned_contact_line_is_read_and_checked() {
    let text = format!(
        "{MR}[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[contact]\npinned = true\n\
         contact_reference = 0.35\nreceding_angle_deg = 55\nadvancing_angle_deg = 95\n"
    );
    let s = Scene::from_toml_str(&text).unwrap();
    assert_eq!(s.pin(), Some(Pin::Reference(0.35)));
    let h = s.hysteresis().unwrap();
    assert_eq!(h.receding_angle_deg, Some(55.0));
    assert!((h.cos_young - 75f64.to_radians().cos()).abs() < 1e-15);
    assert_eq!(s.effects().last().unwrap(), "pinned_contact_line");
    assert_eq!(Scene::from_toml_str(&s.to_toml_string()).unwrap(), s);
    assert_eq!(
        s.with_volume(0.1).unwrap().pin(),
        Some(Pin::Reference(0.35))
    );
    // a rigid plane is pinned by its contact radius
    let rigid = "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[substrate]\nrigid = true\n\
                 [contact]\npinned = true\ncontact_radius = 0.3\n";
    let r = Scene::from_toml_str(rigid).unwrap();
    assert_eq!(r.pin(), Some(Pin::Radius(0.3)));
    assert_eq!(Scene::from_toml_str(&r.to_toml_string()).unwrap(), r);
    // angles alone: a free line with hysteresis
    let free =
        Scene::from_toml_str(&format!("{MR}[contact]\nadvancing_angle_deg = 120\n")).unwrap();
    assert_eq!(free.pin(), None);
    assert_eq!(
        free.hysteresis().unwrap().receding_force(),
        f64::NEG_INFINITY
    );
    let base = format!("{MR}[contact]\npinned = true\n");
    for (extra, needles) in [
        (
            "contact_reference = 1.2\n",
            &[
                "contact.contact_reference = 1.2",
                "out of range",
                "inside the clamp",
            ][..],
        ),
        (
            "contact_reference = 0\n",
            &["contact.contact_reference = 0", "0 < contact_reference < 1"],
        ),
        ("", &["contact.contact_reference is missing"]),
        (
            "contact_radius = 0.3\n",
            &[
                "contact.contact_radius = 0.3",
                "membrane",
                "contact_reference",
            ],
        ),
        (
            "contact_reference = 0.3\nreceding_angle_deg = 100\nadvancing_angle_deg = 60\n",
            &[
                "receding_angle_deg = 100 > contact.advancing_angle_deg = 60",
                "receding_angle_deg <= advancing_angle_deg",
            ],
        ),
        (
            "contact_reference = 0.3\nreceding_angle_deg = 100\n",
            &[
                "Young angle 90 deg",
                "[100, 180]",
                "receding <= Young <= advancing",
            ],
        ),
        (
            "contact_reference = 0.3\nadvancing_angle_deg = 180\n",
            &["contact.advancing_angle_deg = 180", "between 0 and 180"],
        ),
        (
            "contact_reference = 0.3\nslip = 1\n",
            &["contact.slip = 1", "not a known field"],
        ),
        (
            "contact_reference = \"x\"\n",
            &["contact.contact_reference = \"x\"", "wrong type"],
        ),
    ] {
        let e = err(&format!("{base}{extra}"));
        for n in needles {
            assert!(e.contains(n), "{extra:?}: {n:?} not in {e}");
        }
    }
    for (text, needle) in [
        (
            format!("{MR}[contact]\npinned = false\n"),
            "contact.pinned is missing",
        ),
        (
            format!("{MR}[contact]\ncontact_reference = 0.3\n"),
            "free contact line",
        ),
        (
            rigid.replace("contact_radius", "contact_reference"),
            "contact.contact_reference = 0.3 does not go with a rigid [substrate]",
        ),
        (
            rigid.replace("0.3", "1"),
            "contact.contact_radius = 1 is out of range",
        ),
    ] {
        let e = err(&text);
        assert!(e.contains(needle), "{needle:?} not in {e}");
    }
}

#[test]
fn numbers_in_messages_are_short() {
    use crate::error::Num;
    let cases = [
        (0.05, "0.05"),
        (-0.0, "-0"),
        (1.0999999999999999, "1.1"),
        (1e300, "1e300"),
        (5e-324, "5e-324"),
        (-2.5e-7, "-2.5e-7"),
        (123456789.0, "123456789"),
        (15.268562161466281, "15.2685621615"),
        (f64::NAN, "nan"),
        (f64::NEG_INFINITY, "-inf"),
    ];
    for (x, want) in cases {
        assert_eq!(Num(x).to_string(), want);
    }
}
