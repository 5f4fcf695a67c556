//! No list of quantity names outside `Quantity` (issue 19): the library
//! and front-end sources name a reported quantity by `Quantity`, and its
//! string only through `Quantity::name`. This reads every crate's `src/`
//! (test modules, `tests.rs` files and comments aside) and fails on a
//! string literal that is a quantity's name. The names that are also the
//! keys of scene parameters (`drop.volume`, `membrane.pretension`: the
//! scene file's input, `Parameter::field`) are the scene's words and are
//! not checked.

use std::path::{Path, PathBuf};

use elastocap_model::{Parameter, Quantity};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The names checked: every quantity's but the scene parameters' keys.
fn checked_names() -> Vec<&'static str> {
    Quantity::ALL
        .iter()
        .map(|q| q.name())
        .filter(|n| {
            !Parameter::ALL
                .iter()
                .any(|p| p.field().rsplit('.').next() == Some(*n))
        })
        .collect()
}

/// Every `.rs` file under `dir`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            // a module's test folder
            if p.file_name().is_some_and(|n| n != "tests") {
                rust_files(&p, out);
            }
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The lines of `text` that hold a quantity's name as a string literal
/// (line number, name), before its test module, comments aside.
fn literal_names(text: &str, names: &[&str]) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let code = line.trim_start();
        if code.starts_with("#[cfg(test)]") {
            break;
        }
        if code.starts_with("//") {
            continue;
        }
        for n in names {
            if code.contains(&format!("\"{n}\"")) {
                found.push((i + 1, n.to_string()));
            }
        }
    }
    found
}

#[test]
fn no_source_names_a_quantity_by_a_string() {
    let names = checked_names();
    assert!(names.len() + 2 == Quantity::ALL.len(), "{names:?}");
    let mut files = Vec::new();
    for e in std::fs::read_dir(repo().join("crates")).unwrap().flatten() {
        rust_files(&e.path().join("src"), &mut files);
    }
    assert!(files.len() > 100, "{} source files", files.len());
    let mut bad = Vec::new();
    for f in &files {
        let name = f.file_name().unwrap().to_string_lossy();
        if name == "quantity.rs" || name == "tests.rs" {
            continue;
        }
        let text = std::fs::read_to_string(f).unwrap();
        for (line, q) in literal_names(&text, &names) {
            let rel = f.strip_prefix(repo()).unwrap_or(f).display().to_string();
            bad.push(format!("{rel}:{line}: \"{q}\""));
        }
    }
    assert!(
        bad.is_empty(),
        "quantity names as string literals (use Quantity and Quantity::name):\n{}",
        bad.join("\n")
    );
}

/// The scanner finds a list, and leaves test modules and comments alone.
#[test]
fn the_scanner_finds_a_list_and_skips_tests_and_comments() {
    let names = checked_names();
    let list = "const COLUMNS: [&str; 2] = [\n    \"theta_d_deg\",\n    \"t_wm\",\n];\n";
    assert_eq!(
        literal_names(list, &names),
        [(2, "theta_d_deg".into()), (3, "t_wm".into())]
    );
    let matched = "match name { \"contact_radius\" => 1, _ => 0 }";
    assert_eq!(literal_names(matched, &names).len(), 1);
    let quiet = "// \"t_wm\" in a comment\nlet v = \"drop.volume\";\n#[cfg(test)]\nmod tests { const X: &str = \"t_wm\"; }\n";
    assert!(literal_names(quiet, &names).is_empty());
    // a scene key is the scene's word
    assert!(literal_names("get_f64(d, \"volume\")", &names).is_empty());
}
