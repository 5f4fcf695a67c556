//! Property tests of the whole pipeline on random scenes, and a stable-Rust
//! stand-in for the `cargo fuzz` target (fuzz/): mutated scene files.
//!
//! `random_scenes` draws `PROPTEST_CASES` scenes (default 2000) over wide
//! ranges with invalid values mixed in. Each either is refused with a
//! one-line `SceneError`, or is solved by the FE library on a small mesh
//! (48 elements, <= 100 Newton iterations, 2 s), which either fails to start
//! with a typed one-line `SolveError`, or returns a solution whose outputs
//! are all finite and which, when converged, has a KKT residual <= 1e-10
//! and a (2.27) residual below `FORCE_BALANCE_BOUND`.
//!
//! `mutated_scene_files` feeds `FUZZ_CASES` (default 20000) mutations of
//! data/scenes/*.toml to the parser: no panic, one-line errors, and any
//! accepted scene is valid.
//!
//! More by hand, with a seed of your own:
//! `PROPTEST_CASES=20000 PROPTEST_RNG_SEED=7 FUZZ_CASES=100000 cargo test -p elastocap --test property`
//! (add `ELASTOCAP_PROPERTY_REPORT_ONLY=1` and `-- --nocapture` to list
//! every solve and violation instead of stopping at the first).

use std::fmt::Write as _;

use elastocap_fe::{Settings, Solver};
use elastocap_model::Scene;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRng};

/// Bound on `force_balance_residual` of a converged 48-element solve. The
/// (2.27) residual is a discretization error, O(h^2): over 22000 drawn
/// scenes the largest at 48 elements was 1.09e-2 (a sessile drop at
/// theta_d ~ 160 deg under omega2 ~ 40: 2.9e-3 and 7.5e-4 at 96 and 192
/// elements); 3e-2 leaves a margin of ~3.
const FORCE_BALANCE_BOUND: f64 = 3e-2;

/// The seed CI draws with (`PROPTEST_RNG_SEED` overrides it).
const SEED: u64 = 20_261_213;

fn env_count(name: &str, default: u32) -> u32 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

// ---------------------------------------------------------------- scenes

/// A number in [lo, hi], log-uniform.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..=hi.ln()).prop_map(f64::exp)
}

/// Values no field accepts, or that sit on the edge of what it accepts.
fn special() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(-1.0),
        Just(-1e-3),
        Just(1e300),
        Just(-1e300),
        Just(5e-324),
    ]
}

/// Mostly `good`, sometimes a special value.
fn mostly(good: impl Strategy<Value = f64>) -> impl Strategy<Value = f64> {
    prop_oneof![12 => good, 1 => special()]
}

#[derive(Debug, Clone)]
enum SurfaceSpec {
    GammaSl(f64, f64),
    Young(f64, f64),
    Both(f64, f64, f64),
}

/// One drawn scene, rendered by [`SceneSpec::toml`].
#[derive(Debug, Clone)]
struct SceneSpec {
    kind: &'static str,
    volume: f64,
    pretension: f64,
    surface: Option<SurfaceSpec>,
    omega2: Option<f64>,
    elements: Option<i64>,
    /// a stray line dropped into a table (wrong type, unknown key, ...)
    stray: Option<(usize, &'static str)>,
}

/// TOML spelling of a float.
fn num(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:?}")
    }
}

impl SceneSpec {
    fn toml(&self) -> String {
        let mut t = String::new();
        let stray = |t: &mut String, at: usize| {
            if let Some((i, line)) = self.stray {
                if i == at {
                    t.push_str(line);
                    t.push('\n');
                }
            }
        };
        writeln!(t, "kind = \"{}\"", self.kind).unwrap();
        stray(&mut t, 0);
        writeln!(t, "[drop]\nvolume = {}", num(self.volume)).unwrap();
        stray(&mut t, 1);
        writeln!(t, "[membrane]\npretension = {}", num(self.pretension)).unwrap();
        stray(&mut t, 2);
        match &self.surface {
            None => {}
            Some(SurfaceSpec::GammaSl(sv, sl)) => writeln!(
                t,
                "[surface]\ngamma_sv = {}\ngamma_sl = {}",
                num(*sv),
                num(*sl)
            )
            .unwrap(),
            Some(SurfaceSpec::Young(sv, deg)) => writeln!(
                t,
                "[surface]\ngamma_sv = {}\nyoung_angle_deg = {}",
                num(*sv),
                num(*deg)
            )
            .unwrap(),
            Some(SurfaceSpec::Both(sv, sl, deg)) => writeln!(
                t,
                "[surface]\ngamma_sv = {}\ngamma_sl = {}\nyoung_angle_deg = {}",
                num(*sv),
                num(*sl),
                num(*deg)
            )
            .unwrap(),
        }
        if let Some(w) = self.omega2 {
            writeln!(t, "[gravity]\nomega2 = {}", num(w)).unwrap();
        }
        if let Some(n) = self.elements {
            writeln!(t, "[mesh]\nelements = {n}").unwrap();
        }
        t
    }
}

fn surface() -> impl Strategy<Value = Option<SurfaceSpec>> {
    let gsv = || mostly(0.0..=1.5f64);
    prop_oneof![
        3 => Just(None),
        4 => (gsv(), mostly(-0.5..=1.5f64)).prop_map(|(a, b)| Some(SurfaceSpec::GammaSl(a, b))),
        4 => (gsv(), mostly(5.0..=175.0f64)).prop_map(|(a, b)| Some(SurfaceSpec::Young(a, b))),
        1 => (gsv(), 0.0..=1.0f64, 5.0..=175.0f64)
            .prop_map(|(a, b, c)| Some(SurfaceSpec::Both(a, b, c))),
    ]
}

fn scene_spec() -> impl Strategy<Value = SceneSpec> {
    (
        prop_oneof![10 => Just("sessile"), 10 => Just("pendent"), 1 => Just("upside-down")],
        mostly(log_uniform(1e-4, 0.3)),
        mostly(log_uniform(0.5, 100.0)),
        surface(),
        prop_oneof![1 => Just(None), 2 => mostly(0.0..=50.0f64).prop_map(Some)],
        prop_oneof![12 => Just(None), 1 => (-10i64..=60).prop_map(Some)],
        prop_oneof![
            20 => Just(None),
            1 => (0usize..3, prop_oneof![
                Just("volume = \"abc\""),
                Just("colour = 3"),
                Just("material = \"rubber\""),
                Just("material = \"i2\""),
                Just("pretension = true"),
            ]).prop_map(Some),
        ],
    )
        .prop_map(
            |(kind, volume, pretension, surface, omega2, elements, stray)| SceneSpec {
                kind,
                volume,
                pretension,
                surface,
                omega2,
                elements,
                stray,
            },
        )
}

fn assert_one_line(what: &str, msg: &str, text: &str) {
    assert!(!msg.trim().is_empty(), "{what}: empty message for\n{text}");
    assert!(
        !msg.contains('\n') && !msg.contains('\r'),
        "{what}: not one line: {msg:?} for\n{text}"
    );
}

/// The report's f64 fields that are not finite.
fn nonfinite_fields(r: &elastocap_model::Report) -> Vec<&'static str> {
    [
        ("volume", r.volume),
        ("pretension", r.pretension),
        ("theta_d_deg", r.theta_d_deg),
        ("theta_wm_deg", r.theta_wm_deg),
        ("theta_dm_deg", r.theta_dm_deg),
        ("t_wm", r.t_wm),
        ("t_dm", r.t_dm),
        ("t_m", r.t_m),
        ("contact_radius", r.contact_radius),
        ("contact_reference", r.contact_reference),
        ("apex_curvature", r.apex_curvature),
        ("pressure", r.pressure),
        ("energy", r.energy),
        ("stretch_s_wet", r.stretch_s_wet),
        ("stretch_s_dry", r.stretch_s_dry),
        ("stretch_jump", r.stretch_jump),
        ("force_balance_residual", r.force_balance_residual),
        ("tm_variation", r.tm_variation),
        ("pretension_residual", r.pretension_residual),
        ("kkt_residual", r.kkt_residual),
    ]
    .into_iter()
    .filter(|(_, x)| !x.is_finite())
    .map(|(k, _)| k)
    .collect()
}

/// With `ELASTOCAP_PROPERTY_REPORT_ONLY` set (by hand), violations are
/// printed (`VIOLATION ...`) instead of failing, and every solve prints a
/// `SOLVED ...` line, to survey a large run.
fn report_only() -> bool {
    std::env::var_os("ELASTOCAP_PROPERTY_REPORT_ONLY").is_some()
}

macro_rules! require {
    ($cond:expr, $($msg:tt)+) => {
        let ok: bool = $cond;
        if !ok {
            if report_only() {
                eprintln!("VIOLATION {}", format!($($msg)+).replace('\n', " | "));
                return;
            }
            panic!($($msg)+);
        }
    };
}

/// Solve a parsed scene at 48 elements and check the outputs.
fn solve_and_check(scene: Scene, text: &str) {
    let s = scene
        .with_elements(48)
        .and_then(|s| {
            s.with_budget(elastocap_model::Budget {
                max_iterations: Some(100),
                time_limit_s: Some(2.0),
            })
        })
        .unwrap();
    let start = std::time::Instant::now();
    let sol = match Solver::new(Settings::default()).unwrap().solve(&s) {
        Ok(sol) => sol,
        Err(e) => {
            // a typed refusal to start: fine, if it reads as one line
            assert_one_line("SolveError", &e.to_string(), text);
            return;
        }
    };
    let rep = elastocap_fe::report::report(&sol);
    if report_only() {
        eprintln!(
            "SOLVED status={:?} fb={:e} kkt={:e} it={} ms={:.1} | {}",
            rep.status,
            rep.force_balance_residual,
            sol.info().kkt_residual(),
            sol.info().iterations(),
            start.elapsed().as_secs_f64() * 1e3,
            text.replace('\n', " | ")
        );
    }
    let bad = nonfinite_fields(&rep);
    require!(
        bad.is_empty(),
        "non-finite report fields {bad:?} (status {}) for\n{text}",
        rep.status
    );
    require!(
        sol.u().iter().all(|x| x.is_finite())
            && sol.p().is_finite()
            && sol.info().energy().is_finite(),
        "non-finite unknowns (status {}) for\n{text}",
        rep.status
    );
    let csv = elastocap_fe::profile::csv(&sol);
    require!(
        !csv.contains("NaN") && !csv.contains("inf"),
        "non-finite profile (status {}) for\n{text}",
        rep.status
    );
    if sol.converged() {
        require!(
            sol.info().kkt_residual() <= 1e-10,
            "converged with KKT residual {:e} for\n{text}",
            sol.info().kkt_residual()
        );
        require!(
            rep.force_balance_residual < FORCE_BALANCE_BOUND,
            "(2.27) residual {:e} for\n{text}",
            rep.force_balance_residual
        );
    }
}

proptest! {
    #![proptest_config(Config {
        cases: env_count("PROPTEST_CASES", 2000),
        failure_persistence: None,
        rng_seed: if std::env::var_os("PROPTEST_RNG_SEED").is_some() {
            Config::default().rng_seed
        } else {
            RngSeed::Fixed(SEED)
        },
        .. Config::default()
    })]

    #[test]
    fn random_scenes(spec in scene_spec()) {
        let text = spec.toml();
        match Scene::from_toml_str(&text) {
            Err(e) => assert_one_line("SceneError", &e.to_string(), &text),
            Ok(scene) => solve_and_check(scene, &text),
        }
    }
}

// ---------------------------------------------------------------- mutated files

const SEEDS: [&str; 5] = [
    include_str!("../data/scenes/default.toml"),
    include_str!("../data/scenes/obtuse.toml"),
    include_str!("../data/scenes/pendent.toml"),
    include_str!("../data/scenes/zero-gravity.toml"),
    elastocap_model::scene::DEFAULT_SCENE_TOML,
];

/// Fragments that TOML and the scene format treat specially.
const TOKENS: [&str; 28] = [
    "=",
    "[",
    "]",
    "[[",
    "]]",
    "\"",
    "'",
    "'''",
    "\"\"\"",
    "#",
    "\n",
    "\r\n",
    "\t",
    ",",
    ".",
    "nan",
    "-inf",
    "1e400",
    "-0",
    "0x1f",
    "1979-05-27T07:32:00Z",
    "{ a = 1 }",
    "[drop]",
    "[[drop]]",
    "\\u0000",
    "\u{0}",
    "é",
    "\u{1F600}",
];

/// One random edit of `text` (kept UTF-8: edits happen at char boundaries,
/// byte flips are repaired lossily).
fn mutate(text: &str, rng: &mut TestRng) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let boundary = |rng: &mut TestRng| {
        let mut i = rng.random_range(0..=text.len());
        while !text.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    match rng.random_range(0..7u32) {
        // flip a byte
        0 => {
            let mut b = text.as_bytes().to_vec();
            if !b.is_empty() {
                let i = rng.random_range(0..b.len());
                b[i] ^= 1 << rng.random_range(0..8u32);
            }
            String::from_utf8_lossy(&b).into_owned()
        }
        // truncate
        1 => text[..boundary(rng)].to_string(),
        // duplicate a line
        2 if !lines.is_empty() => {
            let i = rng.random_range(0..lines.len());
            let mut l = lines.clone();
            l.insert(i, lines[i]);
            l.join("\n")
        }
        // delete a line
        3 if !lines.is_empty() => {
            let mut l = lines.clone();
            l.remove(rng.random_range(0..lines.len()));
            l.join("\n")
        }
        // insert a token
        4 => {
            let i = boundary(rng);
            let tok = TOKENS[rng.random_range(0..TOKENS.len())];
            format!("{}{tok}{}", &text[..i], &text[i..])
        }
        // delete a span
        5 => {
            let (a, b) = (boundary(rng), boundary(rng));
            let (a, b) = (a.min(b), a.max(b));
            format!("{}{}", &text[..a], &text[b..])
        }
        // swap two lines
        _ if lines.len() >= 2 => {
            let mut l = lines.clone();
            let (i, j) = (
                rng.random_range(0..lines.len()),
                rng.random_range(0..lines.len()),
            );
            l.swap(i, j);
            l.join("\n")
        }
        _ => text.to_string(),
    }
}

/// A scene the parser accepts is a valid one.
fn assert_valid(s: &Scene, text: &str) {
    let finite = [
        s.volume(),
        s.pretension(),
        s.gamma_sv(),
        s.gamma_sl(),
        s.omega2().unwrap_or(0.0),
    ];
    assert!(
        finite.iter().all(|x| x.is_finite()),
        "accepted {s:?} from\n{text}"
    );
    assert!(s.volume() > 0.0 && s.mechanical_pretension() > 0.0, "{s:?}");
    assert!(
        s.elements() >= elastocap_model::scene::MIN_ELEMENTS,
        "{s:?}"
    );
    assert!((s.gamma_sv() - s.gamma_sl()).abs() < 1.0, "{s:?}");
    // and it round-trips
    assert_eq!(Scene::from_toml_str(&s.to_toml_string()).as_ref(), Ok(s));
}

#[test]
fn mutated_scene_files() {
    let cases = env_count("FUZZ_CASES", 20000);
    let mut rng = TestRng::deterministic_rng(proptest::test_runner::RngAlgorithm::ChaCha);
    let (mut accepted, mut refused) = (0, 0);
    for k in 0..cases {
        let mut text = SEEDS[k as usize % SEEDS.len()].to_string();
        for _ in 0..rng.random_range(1..=4u32) {
            text = mutate(&text, &mut rng);
        }
        match std::panic::catch_unwind(|| Scene::from_toml_str(&text)) {
            Err(_) => panic!("the parser panicked on\n{text:?}"),
            Ok(Err(e)) => {
                refused += 1;
                assert_one_line("SceneError", &e.to_string(), &text);
            }
            Ok(Ok(s)) => {
                accepted += 1;
                assert_valid(&s, &text);
            }
        }
    }
    eprintln!("mutated scene files: {accepted} accepted, {refused} refused");
    assert!(refused > 0 && accepted > 0);
}
