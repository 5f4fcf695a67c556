//! Byte-identical outputs: the commands' stdout, stderr, exit codes and
//! written files on the shipped scenes, against the committed baseline in
//! data/baseline/ (docs/reproducibility.md). Only wall-clock fields are
//! masked, by name; the binary's path and the scratch folder are written as
//! `elastocap` and `{out}`.
//!
//! `ELASTOCAP_BLESS=1 cargo test -p elastocap --test output_baseline`
//! rewrites the baseline: commit it only with the physical reason the
//! numbers changed.

mod common;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// JSON keys and CSV columns that hold wall-clock time.
const WALL_CLOCK_KEYS: &[&str] = &["solve_ms", "wall_ms", "wall_s", "time_s", "seconds"];

/// JSON keys whose whole value is chosen by measured time (work-precision's
/// cheapest route per target).
const CHOSEN_BY_TIME_KEYS: &[&str] = &["needed"];

/// The masked value of a wall-clock field.
const MASK: &str = "<wall-clock>";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Command lines run in order from the workspace root; `{out}` in an
/// argument is the case's scratch folder, and `files` (relative to it) are
/// recorded after the last.
struct Case {
    name: String,
    steps: Vec<Vec<String>>,
    files: Vec<&'static str>,
}

fn case(name: impl Into<String>, args: &[&str], files: &[&'static str]) -> Case {
    steps(name, &[args], files)
}

fn steps(name: impl Into<String>, steps: &[&[&str]], files: &[&'static str]) -> Case {
    Case {
        name: name.into(),
        steps: steps
            .iter()
            .map(|args| args.iter().map(|a| a.to_string()).collect())
            .collect(),
        files: files.to_vec(),
    }
}

/// Every shipped scene under data/scenes, sorted, relative to the root.
fn shipped_scenes() -> Vec<String> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "toml") {
                out.push(p);
            }
        }
    }
    let base = root().join("data/scenes");
    let mut paths = Vec::new();
    walk(&base, &mut paths);
    let mut names: Vec<String> = paths
        .iter()
        .map(|p| {
            let rel = p.strip_prefix(&base).unwrap().to_string_lossy();
            format!("data/scenes/{}", rel.replace('\\', "/"))
        })
        .collect();
    names.sort();
    names
}

fn cases() -> Vec<Case> {
    let mut v = Vec::new();
    for scene in shipped_scenes() {
        let tag = scene
            .trim_start_matches("data/scenes/")
            .trim_end_matches(".toml")
            .replace('/', "_");
        v.push(case(
            format!("solve-json/{tag}"),
            &["solve", &scene, "--json"],
            &[],
        ));
        v.push(case(format!("solve-table/{tag}"), &["solve", &scene], &[]));
        v.push(case(
            format!("verify-json/{tag}"),
            &["verify", &scene, "--json"],
            &[],
        ));
    }
    let d = "data/scenes/default.toml";
    v.extend([
        case("default-scene", &["default-scene"], &[]),
        case(
            "solve-profile",
            &[
                "solve",
                "--elements",
                "200",
                "--profile",
                "{out}/profile.csv",
            ],
            &["profile.csv"],
        ),
        case("solve-all-branches", &["solve", "--all-branches"], &[]),
        case("verify-table/default", &["verify", d], &[]),
        case(
            "verify-table/pinned_plane",
            &["verify", "data/scenes/pinned/plane.toml"],
            &[],
        ),
        case("shoot-json/default", &["shoot", d, "--json"], &[]),
        case("shoot-table/default", &["shoot", d], &[]),
        case(
            "sweep/path-json",
            &["sweep", d, "--vary", "drop.volume=0.03:0.07:5", "--json"],
            &[],
        ),
        case(
            "sweep/grid",
            &[
                "sweep",
                d,
                "--vary",
                "drop.volume=0.03:0.07:4",
                "--vary",
                "membrane.pretension=1.5:3:3",
                "--threads",
                "2",
                "--out",
                "{out}",
            ],
            &["sweep.csv", "sweep.json"],
        ),
        steps(
            "sweep/shards-merged",
            &[
                &[
                    "sweep",
                    d,
                    "--vary",
                    "drop.volume=0.03:0.07:4",
                    "--vary",
                    "membrane.pretension=1.5:3:3",
                    "--shard",
                    "1/2",
                    "--out",
                    "{out}/1",
                ],
                &[
                    "sweep",
                    d,
                    "--vary",
                    "drop.volume=0.03:0.07:4",
                    "--vary",
                    "membrane.pretension=1.5:3:3",
                    "--shard",
                    "2/2",
                    "--out",
                    "{out}/2",
                ],
                &["sweep", "--out", "{out}/m", "--merge", "{out}/1", "{out}/2"],
            ],
            &["2/sweep.csv", "m/sweep.csv", "m/sweep.json"],
        ),
        case(
            "sweep/hysteresis",
            &[
                "sweep",
                "data/scenes/pinned/hysteresis-plane.toml",
                "--hysteresis",
                "--vary",
                "drop.volume=0.05:0.08:4;0.08:0.04:5",
                "--json",
            ],
            &[],
        ),
        case(
            "family/json",
            &["family", d, "--contact-reference", "0.34:0.37:4", "--json"],
            &[],
        ),
        case(
            "family/table",
            &["family", d, "--contact-reference", "0.34:0.37:4"],
            &[],
        ),
        case(
            "infer/two-pretensions-json",
            &[
                "infer",
                d,
                "--measured",
                "data/measured/two-pretensions.toml",
                "--json",
            ],
            &[],
        ),
        case(
            "infer/two-pretensions-table",
            &[
                "infer",
                d,
                "--measured",
                "data/measured/two-pretensions.toml",
            ],
            &[],
        ),
        case(
            "infer/water-pdms-si-json",
            &[
                "infer",
                "data/scenes/si/water-pdms.toml",
                "--measured",
                "data/measured/water-pdms-si.toml",
                "--json",
            ],
            &[],
        ),
        case(
            "infer/inconsistent-json",
            &[
                "infer",
                "--measured",
                "data/measured/inconsistent.toml",
                "--json",
            ],
            &[],
        ),
        // the Markdown tables pick the cheapest route by time: JSON only
        case(
            "work-precision/json",
            &[
                "work-precision",
                d,
                "--meshes",
                "50,100,200",
                "--rtols",
                "1e-6,1e-8",
                "--repeats",
                "1",
                "--no-tolerance-route",
                "--json",
            ],
            &[],
        ),
        case(
            "figures/elements-100",
            &[
                "figures",
                "--elements",
                "100",
                "--format",
                "svg",
                "--out",
                "{out}",
            ],
            &["values.json", "captions.md"],
        ),
        // bad input: one line, exit 2
        case("bad/missing-scene", &["solve", "no/such/scene.toml"], &[]),
        case("bad/elements", &["solve", "--elements", "3"], &[]),
        case(
            "bad/meshes",
            &["work-precision", "--meshes", "50,x", "--json"],
            &[],
        ),
        case(
            "bad/contact-reference",
            &["family", "--contact-reference", "0.3:0.2"],
            &[],
        ),
        case(
            "bad/vary",
            &["sweep", "--vary", "drop.nope=1:2:3", "--json"],
            &[],
        ),
        case(
            "bad/measured",
            &["infer", "--measured", "no/such/measured.toml"],
            &[],
        ),
    ]);
    v
}

/// `"key": value` with the value (a number or null) replaced by [`MASK`].
fn mask_json_key(text: &str, key: &str) -> String {
    let pat = format!("\"{key}\":");
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find(&pat) {
        let (head, tail) = rest.split_at(i + pat.len());
        out.push_str(head);
        let spaces = tail.len() - tail.trim_start_matches(' ').len();
        out.push_str(&tail[..spaces]);
        let tail = &tail[spaces..];
        let end = tail.find([',', '}', ']', '\n', '\r']).unwrap_or(tail.len());
        out.push_str(&format!("\"{MASK}\""));
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// `"key": [...]` or `"key": {...}` with the whole value replaced by [`MASK`].
fn mask_json_block(text: &str, key: &str) -> String {
    let pat = format!("\"{key}\": ");
    let Some(i) = text.find(&pat) else {
        return text.to_string();
    };
    let start = i + pat.len();
    let (mut depth, mut quoted, mut end) = (0usize, false, text.len());
    for (j, c) in text[start..].char_indices() {
        match c {
            '"' => quoted = !quoted,
            '[' | '{' if !quoted => depth += 1,
            ']' | '}' if !quoted => {
                depth -= 1;
                if depth == 0 {
                    end = start + j + 1;
                    break;
                }
            }
            _ if depth == 0 => {
                end = start + j;
                break;
            }
            _ => {}
        }
    }
    format!("{}\"{MASK}\"{}", &text[..start], &text[end..])
}

/// One CSV line split at the commas outside quotes.
fn csv_cells(line: &str) -> Vec<&str> {
    let (mut cells, mut start, mut quoted) = (Vec::new(), 0, false);
    for (i, c) in line.char_indices() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => {
                cells.push(&line[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    cells.push(&line[start..]);
    cells
}

/// The wall-clock columns of a CSV (by the header's names) masked.
fn mask_csv(text: &str) -> String {
    let mut lines = text.split_inclusive('\n');
    let Some(header) = lines.next() else {
        return String::new();
    };
    let names = csv_cells(header.trim_end());
    let masked: Vec<usize> = names
        .iter()
        .enumerate()
        .filter(|(_, n)| WALL_CLOCK_KEYS.contains(n))
        .map(|(i, _)| i)
        .collect();
    let mut out = header.to_string();
    for line in lines {
        let body = line.trim_end_matches(['\n', '\r']);
        let cells: Vec<String> = csv_cells(body)
            .iter()
            .enumerate()
            .map(|(i, c)| {
                if masked.contains(&i) && !c.is_empty() {
                    MASK.to_string()
                } else {
                    c.to_string()
                }
            })
            .collect();
        out.push_str(&cells.join(","));
        out.push_str(&line[body.len()..]);
    }
    out
}

/// Wall-clock numbers in the human-readable tables and summaries.
fn mask_text_line(line: &str) -> String {
    // `solve time [ms]   12.345` (the report table)
    if let Some(rest) = line.strip_prefix("solve time [ms]") {
        let pad = rest.len() - rest.trim_start().len();
        return format!("solve time [ms]{}{MASK}", &rest[..pad]);
    }
    // `iterations   5 (12 forward solves, 0.08 s)` (infer)
    if let Some(i) = line.find(" forward solves, ") {
        if line.ends_with(" s)") {
            return format!("{} forward solves, {MASK} s)", &line[..i]);
        }
    }
    // `timing: fig3: 0.80 s ...` and `wrote 10 files to DIR in 3.0 s (...)` (figures)
    // `sweep of ...: 12 points, ..., 0 failed, 0.33 s` (sweep)
    if line.starts_with("sweep of ") && line.ends_with(" s") {
        if let Some(i) = line[..line.len() - 2].rfind(", ") {
            return format!("{}, {MASK} s", &line[..i]);
        }
    }
    if line.starts_with("timing: ") {
        return format!("timing: {MASK}");
    }
    if line.starts_with("wrote ") {
        if let (Some(a), Some(b)) = (line.rfind(" in "), line.rfind(" s (")) {
            if a < b {
                return format!("{} in {MASK}{}", &line[..a], &line[b + 2..]);
            }
        }
    }
    line.to_string()
}

fn mask(text: &str, is_csv: bool) -> String {
    if is_csv {
        return mask_csv(text);
    }
    let mut t = text.to_string();
    for key in WALL_CLOCK_KEYS {
        t = mask_json_key(&t, key);
    }
    for key in CHOSEN_BY_TIME_KEYS {
        t = mask_json_block(&t, key);
    }
    t.split_inclusive('\n')
        .map(|l| {
            let body = l.trim_end_matches('\n');
            format!("{}{}", mask_text_line(body), &l[body.len()..])
        })
        .collect()
}

/// The recorded text of one case.
fn record(case: &Case, scratch: &Path) -> String {
    let out_dir = scratch.join(case.name.replace('/', "_"));
    let _ = std::fs::remove_dir_all(&out_dir);
    std::fs::create_dir_all(&out_dir).unwrap();
    let out_str = out_dir.to_string_lossy().to_string();
    let bin = env!("CARGO_BIN_EXE_elastocap");
    let clean = |bytes: &[u8]| {
        String::from_utf8_lossy(bytes)
            .replace(bin, "elastocap")
            .replace(&out_str, "{out}")
    };
    let mut text = String::new();
    for step in &case.steps {
        let args: Vec<String> = step.iter().map(|a| a.replace("{out}", &out_str)).collect();
        let output = common::elastocap()
            .args(&args)
            .current_dir(root())
            .env_remove("ELASTOCAP_BLESS")
            .output()
            .unwrap();
        text.push_str(&format!(
            "$ elastocap {}\nexit: {}\n--- stdout\n{}\n--- stderr\n{}\n",
            step.join(" "),
            output
                .status
                .code()
                .map_or("signal".to_string(), |c| c.to_string()),
            mask(&clean(&output.stdout), false),
            mask(&clean(&output.stderr), false),
        ));
    }
    for f in &case.files {
        let body = std::fs::read(out_dir.join(f))
            .map(|b| mask(&clean(&b), f.ends_with(".csv")))
            .unwrap_or_else(|e| format!("<not written: {e}>"));
        text.push_str(&format!("--- file {f}\n{body}\n"));
    }
    let _ = std::fs::remove_dir_all(&out_dir);
    text
}

/// The first line where `got` and `want` differ, for the failure message.
fn first_difference(want: &str, got: &str) -> String {
    let (w, g): (Vec<&str>, Vec<&str>) = (want.lines().collect(), got.lines().collect());
    for i in 0..w.len().max(g.len()) {
        let (a, b) = (w.get(i), g.get(i));
        if a != b {
            return format!(
                "line {}:\n  baseline: {}\n  now:      {}",
                i + 1,
                a.unwrap_or(&"<end>"),
                b.unwrap_or(&"<end>")
            );
        }
    }
    "line endings or trailing bytes differ".to_string()
}

/// The SIMD level faer's kernels dispatch on (the baseline is byte for
/// byte on a machine of the recording one's level).
fn simd_level() -> String {
    #[cfg(target_arch = "x86_64")]
    {
        let mut v = vec!["x86_64"];
        if std::arch::is_x86_feature_detected!("avx2") {
            v.push("avx2");
        }
        if std::arch::is_x86_feature_detected!("fma") {
            v.push("fma");
        }
        if std::arch::is_x86_feature_detected!("avx512f") {
            v.push("avx512f");
        }
        v.join(" ") + "\n"
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        std::env::consts::ARCH.to_string() + "\n"
    }
}

/// The same text but for numbers that differ in their last bits (relative
/// 1e-9, or 1e-12 absolute for values at rounding level).
fn within_rounding(want: &str, got: &str) -> bool {
    let split = |t: &str| -> Vec<String> {
        t.split(|c: char| c.is_whitespace() || ",:[]{}\"()=|".contains(c))
            .filter(|x| !x.is_empty())
            .map(str::to_string)
            .collect()
    };
    let (a, b) = (split(want), split(got));
    a.len() == b.len()
        && a.iter().zip(&b).all(|(x, y)| {
            x == y
                || match (x.parse::<f64>(), y.parse::<f64>()) {
                    (Ok(u), Ok(v)) => (u - v).abs() <= 1e-9 * u.abs().max(v.abs()) + 1e-12,
                    _ => false,
                }
        })
}

#[test]
fn within_rounding_accepts_last_bits_only() {
    assert!(within_rounding(
        "a 1.0000000000001, b",
        "a 1.0000000000002, b"
    ));
    assert!(!within_rounding("a 1.0001", "a 1.0002"));
    assert!(!within_rounding("converged 1.0", "stalled 1.0"));
}

#[test]
fn outputs_are_byte_identical_to_the_baseline() {
    let bless = std::env::var_os("ELASTOCAP_BLESS").is_some_and(|v| v == "1");
    let cases = cases();
    let base = root().join("data/baseline");
    let scratch = common::scratch_dir("baseline");
    let next = AtomicUsize::new(0);
    let results = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(c) = cases.get(i) else { break };
                let text = record(c, &scratch);
                results.lock().unwrap().push((i, text));
            });
        }
    });
    let simd_file = base.join("simd.cpu");
    if bless {
        std::fs::create_dir_all(&base).unwrap();
        std::fs::write(&simd_file, simd_level()).unwrap();
    }
    let same_machine = std::fs::read_to_string(&simd_file).is_ok_and(|t| t == simd_level());
    let mut results = results.into_inner().unwrap();
    results.sort_by_key(|r| r.0);
    let mut failures = Vec::new();
    let mut expected_files = std::collections::BTreeSet::new();
    for (i, got) in results {
        let file = base.join(format!("{}.txt", cases[i].name));
        expected_files.insert(file.clone());
        if bless {
            std::fs::create_dir_all(file.parent().unwrap()).unwrap();
            std::fs::write(&file, &got).unwrap();
            continue;
        }
        match std::fs::read_to_string(&file) {
            Ok(want) if want == got => {}
            // another SIMD level than the recording machine's: faer picks its
            // kernels at run time, so the last bits of sums may differ
            Ok(want) if !same_machine && within_rounding(&want, &got) => {}
            Ok(want) => {
                // the output as it is now, beside the build, for a diff
                let now = root()
                    .join("target/baseline-now")
                    .join(format!("{}.txt", cases[i].name));
                let _ = std::fs::create_dir_all(now.parent().unwrap());
                let _ = std::fs::write(&now, &got);
                failures.push(format!(
                    "{}: {} (now: {})",
                    cases[i].name,
                    first_difference(&want, &got),
                    now.display()
                ))
            }
            Err(e) => failures.push(format!("{}: no baseline ({e})", cases[i].name)),
        }
    }
    // a recorded case no longer run is a failure too (or removed by blessing)
    let mut stack = vec![base.clone()];
    while let Some(dir) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for e in entries {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "txt") && !expected_files.contains(&p) {
                if bless {
                    std::fs::remove_file(&p).unwrap();
                } else {
                    failures.push(format!("{}: recorded but not run", p.display()));
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    assert!(
        failures.is_empty(),
        "{} of {} outputs differ from data/baseline (ELASTOCAP_BLESS=1 rewrites it; \
         docs/reproducibility.md says when that is allowed):\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

#[test]
fn masking_touches_only_wall_clock_fields() {
    let json = "{\n  \"solve_ms\": 12.5,\n  \"solve_msx\": 1,\n  \"a\": {\"wall_s\": null}\n}";
    assert_eq!(
        mask(json, false),
        "{\n  \"solve_ms\": \"<wall-clock>\",\n  \"solve_msx\": 1,\n  \"a\": {\"wall_s\": \"<wall-clock>\"}\n}"
    );
    assert_eq!(
        mask(
            "{\n  \"needed\": [\n    {\"a\": \"x]\"}\n  ],\n  \"b\": 1\n}",
            false
        ),
        "{\n  \"needed\": \"<wall-clock>\",\n  \"b\": 1\n}"
    );
    let csv = "a,solve_ms,b\n1,2.5,\"x,y\"\n3,,4\n";
    assert_eq!(
        mask(csv, true),
        "a,solve_ms,b\n1,<wall-clock>,\"x,y\"\n3,,4\n"
    );
    assert_eq!(
        mask("solve time [ms]            34.358\nenergy   4.2\n", false),
        "solve time [ms]            <wall-clock>\nenergy   4.2\n"
    );
    assert_eq!(
        mask_text_line("iterations                 5 (12 forward solves, 0.08 s)"),
        "iterations                 5 (12 forward solves, <wall-clock> s)"
    );
    assert_eq!(
        mask_text_line("wrote 10 files to D in 3.0 s (100 elements, 60 points per curve)"),
        "wrote 10 files to D in <wall-clock> (100 elements, 60 points per curve)"
    );
    assert_eq!(
        mask_text_line(
            "sweep of v (4 values): 4 points, 4 converged (0 unstable), 0 failed, 0.33 s"
        ),
        "sweep of v (4 values): 4 points, 4 converged (0 unstable), 0 failed, <wall-clock> s"
    );
}
