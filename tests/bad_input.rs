//! Bad input through the real binary: every malformed or physically
//! meaningless scene exits with code 2 and exactly one stderr line that
//! names the field, the value and what is allowed.

use std::path::PathBuf;
use std::process::Command;

/// A valid scene without optional tables; cases append to it or edit it.
const BASE: &str = "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n";

fn plus(extra: &str) -> String {
    format!("{BASE}{extra}")
}

fn edit(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "{from}");
    BASE.replacen(from, to, 1)
}

fn scene_file(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("elastocap-bad-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, bytes).unwrap();
    path
}

/// Run `elastocap solve` on `text`; return its single stderr line.
fn refused(name: &str, bytes: &[u8]) -> String {
    let path = scene_file(name, bytes);
    let out = Command::new(env!("CARGO_BIN_EXE_elastocap"))
        .arg("solve")
        .arg(&path)
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(
        out.status.code(),
        Some(2),
        "{name}: exit code; stderr: {err}"
    );
    assert!(out.stdout.is_empty(), "{name}: nothing on stdout");
    assert!(err.ends_with('\n'), "{name}: {err:?}");
    assert_eq!(err.lines().count(), 1, "{name}: one line: {err:?}");
    assert!(err.starts_with("error: "), "{name}: {err}");
    err.trim_end().to_string()
}

/// One case: the message must contain every needle (case-insensitive),
/// typically the field, the value and a word of what is allowed.
fn check(name: &str, text: &str, needles: &[&str]) {
    let err = refused(name, text.as_bytes());
    let lower = err.to_lowercase();
    for n in needles {
        assert!(
            lower.contains(&n.to_lowercase()),
            "{name}: {n:?} not in: {err}"
        );
    }
    eprintln!("{name}: {err}");
}

macro_rules! bad {
    ($name:ident, $text:expr, $($needle:expr),+) => {
        #[test]
        fn $name() {
            let text: String = ($text).into();
            check(stringify!($name), &text, &[$($needle),+]);
        }
    };
}

// ---- wrong types
bad!(
    string_for_number,
    edit("volume = 0.05", "volume = \"abc\""),
    "drop.volume",
    "\"abc\"",
    "wrong type",
    "allowed: a drop volume"
);
bad!(
    array_for_number,
    edit("pretension = 1.5", "pretension = [1, 2]"),
    "membrane.pretension",
    "[1, 2]",
    "allowed: a pre-tension"
);
bad!(
    number_for_table,
    "kind = \"sessile\"\nmembrane = 1.5\n[drop]\nvolume = 0.05\n",
    "membrane = 1.5",
    "wrong type",
    "allowed: a table [membrane]"
);
bad!(
    float_for_count,
    plus("[mesh]\nelements = 100.5\n"),
    "mesh.elements",
    "100.5",
    "allowed: a whole number"
);
bad!(
    bool_for_kind,
    edit("kind = \"sessile\"", "kind = true"),
    "kind = true",
    "wrong type",
    "\"sessile\" or \"pendent\""
);
bad!(
    date_for_omega2,
    plus("[gravity]\nomega2 = 1979-05-27\n"),
    "gravity.omega2",
    "1979-05-27",
    "allowed: 0 <= omega2"
);

// ---- unknown fields and values
bad!(
    unknown_field_in_table,
    edit("volume = 0.05", "volume = 0.05\nvolum = 2"),
    "drop.volum = 2",
    "not a known field",
    "allowed here: volume"
);
bad!(
    unknown_top_level_field,
    format!("colour = \"red\"\n{BASE}"),
    "colour = \"red\"",
    "not a known field",
    "allowed here: kind"
);
bad!(
    unknown_table,
    plus("[viscosity]\nmu = 1\n"),
    "viscosity",
    "mu = 1",
    "allowed here: kind, [drop]"
);
bad!(
    unknown_quoted_key,
    edit("pretension = 1.5", "pretension = 1.5\n\"pre tension\" = 2"),
    "membrane.\"pre tension\" = 2",
    "allowed here: pretension, material"
);
bad!(
    unknown_kind,
    edit("sessile", "upside-down"),
    "kind = \"upside-down\"",
    "not a known value",
    "\"sessile\" or \"pendent\""
);
bad!(
    unknown_material,
    edit(
        "pretension = 1.5",
        "pretension = 1.5\nmaterial = \"rubber\""
    ),
    "membrane.material = \"rubber\"",
    "allowed: \"i2\""
);

// ---- missing required values
bad!(
    missing_kind,
    edit("kind = \"sessile\"\n", ""),
    "kind is missing",
    "\"sessile\""
);
bad!(
    missing_drop_table,
    edit("[drop]\nvolume = 0.05\n", ""),
    "drop is missing",
    "allowed: a table [drop]"
);
bad!(
    missing_volume,
    edit("volume = 0.05\n", ""),
    "drop.volume is missing",
    "allowed: a drop volume"
);
bad!(
    missing_pretension,
    edit("pretension = 1.5\n", "material = \"i2\"\n"),
    "membrane.pretension is missing",
    "allowed: a pre-tension"
);
bad!(
    missing_omega2,
    plus("[gravity]\n"),
    "gravity.omega2 is missing",
    "allowed: 0 <= omega2"
);
bad!(
    missing_gamma_sv,
    plus("[surface]\ngamma_sl = 0.2\n"),
    "surface.gamma_sv is missing",
    "allowed: a membrane-air surface energy"
);
bad!(
    missing_gamma_sl_and_young_angle,
    plus("[surface]\ngamma_sv = 0.2\n"),
    "surface.gamma_sl is missing",
    "surface.young_angle_deg"
);

// ---- NaN and infinite numbers
bad!(
    nan_volume,
    edit("volume = 0.05", "volume = nan"),
    "drop.volume = nan",
    "not a finite number",
    "allowed: a drop volume"
);
bad!(
    inf_pretension,
    edit("pretension = 1.5", "pretension = inf"),
    "membrane.pretension = inf",
    "not a finite number"
);
bad!(
    negative_inf_omega2,
    plus("[gravity]\nomega2 = -inf\n"),
    "gravity.omega2 = -inf",
    "not a finite number"
);
bad!(
    nan_gamma_sv,
    plus("[surface]\ngamma_sv = nan\ngamma_sl = 0.1\n"),
    "surface.gamma_sv = nan",
    "not a finite number"
);
bad!(
    nan_gamma_sl,
    plus("[surface]\ngamma_sv = 0.1\ngamma_sl = -nan\n"),
    "surface.gamma_sl = nan",
    "not a finite number"
);
bad!(
    inf_young_angle,
    plus("[surface]\ngamma_sv = 0.5\nyoung_angle_deg = +inf\n"),
    "surface.young_angle_deg = inf",
    "not a finite number",
    "between 0 and 180"
);
bad!(
    nan_time_limit,
    plus("[solver]\ntime_limit_s = nan\n"),
    "solver.time_limit_s = nan",
    "not a finite number"
);

// ---- negative or zero volume, absurd magnitudes
bad!(
    negative_volume,
    edit("volume = 0.05", "volume = -0.05"),
    "drop.volume = -0.05",
    "out of range",
    "1e-12 <= v/r0^3"
);
bad!(
    volume_below_resolution,
    edit("volume = 0.05", "volume = 5e-324"),
    "drop.volume = 5e-324",
    "out of range",
    "1e-12"
);
bad!(
    zero_volume,
    edit("volume = 0.05", "volume = 0"),
    "drop.volume = 0 ",
    "out of range"
);
bad!(
    absurd_volume,
    edit("volume = 0.05", "volume = 1e300"),
    "drop.volume = 1e300 ",
    "<= 1e6"
);
bad!(
    negative_pretension,
    edit("pretension = 1.5", "pretension = -2"),
    "membrane.pretension = -2",
    "allowed: a pre-tension 0 < t0"
);
bad!(
    negative_omega2,
    plus("[gravity]\nomega2 = -1\n"),
    "gravity.omega2 = -1",
    "out of range",
    "omega2 = (r0/l_c)^2"
);

// ---- mesh and solver bounds
bad!(
    elements_below_minimum,
    plus("[mesh]\nelements = 23\n"),
    "mesh.elements = 23",
    "from 24"
);
bad!(
    negative_elements,
    plus("[mesh]\nelements = -400\n"),
    "mesh.elements = -400",
    "from 24"
);
bad!(
    absurd_elements,
    plus("[mesh]\nelements = 9223372036854775807\n"),
    "mesh.elements = 9223372036854775807",
    "to 1000000"
);
bad!(
    zero_iterations,
    plus("[solver]\nmax_iterations = 0\n"),
    "solver.max_iterations = 0",
    ">= 1"
);
bad!(
    zero_time_limit,
    plus("[solver]\ntime_limit_s = 0\n"),
    "solver.time_limit_s = 0",
    "0 < time_limit_s"
);
bad!(
    negative_time_limit,
    plus("[solver]\ntime_limit_s = -5\n"),
    "solver.time_limit_s = -5",
    "0 < time_limit_s"
);
bad!(
    absurd_time_limit,
    plus("[solver]\ntime_limit_s = 1e30\n"),
    "solver.time_limit_s = 1e30 ",
    "<= 1e6 seconds"
);

// ---- surface energies
bad!(
    gamma_sl_and_young_angle_both_given,
    plus("[surface]\ngamma_sv = 0.5\ngamma_sl = 0.2\nyoung_angle_deg = 75\n"),
    "surface.gamma_sl = 0.2",
    "surface.young_angle_deg = 75",
    "mutually exclusive",
    "only one"
);
bad!(
    young_angle_zero,
    plus("[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 0\n"),
    "surface.young_angle_deg = 0 ",
    "strictly between 0 and 180"
);
bad!(
    young_angle_above_180,
    plus("[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 200\n"),
    "surface.young_angle_deg = 200",
    "strictly between 0 and 180"
);
bad!(
    negative_gamma_sv,
    plus("[surface]\ngamma_sv = -0.1\ngamma_sl = 0.2\n"),
    "surface.gamma_sv = -0.1",
    "0 <= gamma_sv"
);
bad!(
    negative_gamma_sl,
    plus("[surface]\ngamma_sv = 0.2\ngamma_sl = -0.1\n"),
    "surface.gamma_sl = -0.1",
    "gamma_sl >= 0"
);
bad!(
    negative_gamma_sl_from_young_angle,
    plus("[surface]\ngamma_sv = 0.2\nyoung_angle_deg = 60\n"),
    "surface.young_angle_deg = 60",
    "surface.gamma_sv = 0.2",
    "gamma_sv >= cos(theta_y)"
);
bad!(
    complete_wetting,
    edit("pretension = 1.5", "pretension = 3") + "[surface]\ngamma_sv = 1.5\ngamma_sl = 0.2\n",
    "gamma_sv - surface.gamma_sl = 1.3",
    "complete wetting",
    "gamma_sv - gamma_sl < 1"
);
bad!(
    complete_drying,
    plus("[surface]\ngamma_sv = 0.1\ngamma_sl = 1.2\n"),
    "surface.gamma_sl - surface.gamma_sv = 1.1 ",
    "complete drying",
    "gamma_sl - gamma_sv < 1"
);
bad!(
    membrane_in_compression,
    edit("pretension = 1.5", "pretension = 0.8") + "[surface]\ngamma_sv = 0.5\ngamma_sl = 0.5\n",
    "membrane.pretension = 0.8",
    "surface.gamma_sv = 0.5",
    "compression",
    "pretension > 2 gamma_sv"
);

// ---- not TOML at all
bad!(
    syntax_error,
    edit("volume = 0.05", "volume = = 0.05"),
    "not valid toml",
    "line 3, column 10",
    "volume = = 0.05"
);
bad!(
    duplicate_key,
    edit("volume = 0.05", "volume = 0.05\nvolume = 0.06"),
    "not valid toml",
    "line 4",
    "`volume`",
    "duplicate key"
);
bad!(
    unterminated_string_over_lines,
    edit("kind = \"sessile\"", "kind = \"sessile\nsecond line"),
    "not valid toml",
    "line 2",
    "second line"
);
bad!(empty_file, "", "kind is missing");

// ---- pinned contact lines and needles (issue 20)
const NEEDLE: &str =
    "kind = \"pendent\"\n[drop]\nvolume = 180\n[substrate]\nneedle = true\n[gravity]\nomega2 = 0.0175\n";
bad!(
    pinned_reference_outside_the_clamp,
    plus("[contact]\npinned = true\ncontact_reference = 1.2\n"),
    "contact.contact_reference = 1.2",
    "out of range",
    "0 < contact_reference < 1"
);
bad!(
    pinned_without_its_radius,
    plus("[contact]\npinned = true\n"),
    "contact.contact_reference is missing",
    "pre-stretched state"
);
bad!(
    pinned_plane_by_a_reference_radius,
    "kind = \"sessile\"\n[drop]\nvolume = 0.05\n[substrate]\nrigid = true\n[contact]\npinned = true\ncontact_reference = 0.3\n",
    "contact.contact_reference = 0.3",
    "rigid [substrate]",
    "contact_radius"
);
bad!(
    receding_above_advancing,
    plus("[contact]\npinned = true\ncontact_reference = 0.3\nreceding_angle_deg = 95\nadvancing_angle_deg = 55\n"),
    "contact.receding_angle_deg = 95 > contact.advancing_angle_deg = 55",
    "receding_angle_deg <= advancing_angle_deg"
);
bad!(
    young_angle_outside_the_hysteresis,
    plus("[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[contact]\nreceding_angle_deg = 80\nadvancing_angle_deg = 95\n"),
    "young angle 75 deg",
    "[80, 95]",
    "receding <= young <= advancing"
);
bad!(
    needle_with_a_sessile_kind,
    NEEDLE.replace("pendent", "sessile"),
    "kind = \"sessile\"",
    "substrate.needle = true",
    "kind = \"pendent\""
);
bad!(
    needle_with_a_membrane,
    format!("{NEEDLE}[membrane]\npretension = 1.5\n"),
    "membrane.pretension = 1.5",
    "substrate.needle = true",
    "no [membrane]"
);
bad!(
    needle_with_rigid,
    NEEDLE.replace("needle = true", "needle = true\nrigid = true"),
    "substrate.rigid",
    "substrate.needle = true",
    "one support"
);
bad!(
    needle_with_contact,
    format!("{NEEDLE}[contact]\npinned = true\ncontact_radius = 0.5\n"),
    "contact = (a table)",
    "substrate.needle = true",
    "rim"
);
bad!(
    needle_scaled_by_a_clamp_radius,
    "kind = \"pendent\"\n[substrate]\nneedle = true\n[units]\nr0_m = 0.001\ngamma_n_m = 0.072\nvolume_ul = 5\n",
    "units.r0_m = 0.001",
    "needle_diameter_m"
);
bad!(
    a_drop_lighter_than_its_surroundings,
    "kind = \"pendent\"\n[substrate]\nneedle = true\n[units]\nneedle_diameter_m = 0.001\ngamma_n_m = 0.072\nrho_kg_m3 = 800\nrho_ambient_kg_m3 = 1000\nvolume_ul = 5\n",
    "units.rho_ambient_kg_m3 = 1000",
    "lighter than its surroundings"
);

#[test]
fn not_utf8_names_the_file() {
    let err = refused("not_utf8", b"kind = \"sess\xffile\"\n");
    assert!(
        err.contains("not_utf8.toml") && err.contains("UTF-8"),
        "{err}"
    );
}

#[test]
fn missing_file_names_the_file() {
    let out = Command::new(env!("CARGO_BIN_EXE_elastocap"))
        .args(["solve", "/nonexistent/elastocap/scene.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("/nonexistent/elastocap/scene.toml"), "{err}");
}

#[test]
fn shipped_scenes_are_accepted() {
    for entry in
        std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/scenes")).unwrap()
    {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let text = std::fs::read_to_string(&path).unwrap();
            if let Err(e) = elastocap_model::Scene::from_toml_str(&text) {
                panic!("{}: {e}", path.display());
            }
        }
    }
}
