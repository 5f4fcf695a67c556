//! Docs that stay true: every repository path that README.md or a
//! docs/*.md cites exists. A path from the repository root
//! (`crates/...`, `tests/...`, `data/...`, `docs/...`, `scripts/...`,
//! `python/...`, `fuzz/...`, `.ci/...`) must exist as written; a source
//! file cited by a shorter path (`estimate.rs`, `energy/gravity.rs`,
//! `src/rk.rs`) must end the path of some file under crates/, tests/ or
//! fuzz/; a Markdown link resolves from its document. Placeholders
//! (`SCENE.toml`, `DIR/sweep.json`) and files a command writes
//! (`sweep.csv`) are not paths of the repository and are not checked.

use std::path::{Path, PathBuf};

const ROOTS: [&str; 8] = [
    "crates/", "tests/", "data/", "docs/", "scripts/", "python/", "fuzz/", ".ci/",
];

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every file under `dir` (relative to the repository), build output aside.
fn files(root: &Path, dir: &str, out: &mut Vec<String>) {
    let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name == "target" || name.starts_with('.') && name != ".ci" {
            continue;
        }
        let rel = if dir.is_empty() {
            name
        } else {
            format!("{dir}/{name}")
        };
        if e.path().is_dir() {
            files(root, &rel, out);
        } else {
            out.push(rel);
        }
    }
}

/// The path-like words of a text: split at spaces and Markdown or
/// punctuation delimiters, a trailing full stop dropped.
fn words(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines().enumerate().flat_map(|(i, line)| {
        line.split(|c: char| c.is_whitespace() || "`()[]{},;:\"'<>|*=!?".contains(c) && c != '.')
            .map(move |w| (i + 1, w.trim_end_matches('.')))
            .filter(|(_, w)| !w.is_empty())
    })
}

fn is_placeholder(w: &str) -> bool {
    // FILE.toml, SCENE.toml, DIR/..., NNNNN-STEM.png, crash-<hash>
    w.split('/').any(|part| {
        let stem = part.split('.').next().unwrap_or("");
        stem.len() > 1
            && stem
                .chars()
                .all(|c| c.is_ascii_uppercase() || c == '-' || c == '_')
    }) || w.ends_with('-')
        || w.contains("$")
}

fn source_like(w: &str) -> bool {
    w.ends_with(".rs") && w.len() > 3
}

/// The citations of `doc` that name no file of the repository.
fn missing(root: &Path, doc: &str, all: &[String]) -> Vec<String> {
    let text = std::fs::read_to_string(root.join(doc)).unwrap();
    let dir = Path::new(doc).parent().unwrap();
    let mut bad = Vec::new();
    // Markdown links: ](target)
    for (i, line) in text.lines().enumerate() {
        for part in line.split("](").skip(1) {
            let target = part.split(')').next().unwrap_or("");
            let target = target.split('#').next().unwrap_or("");
            if target.is_empty() || target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            if !root.join(dir).join(target).exists() {
                bad.push(format!("{doc}:{}: link {target}", i + 1));
            }
        }
    }
    for (line, w) in words(&text) {
        if w.contains("://") || is_placeholder(w) {
            continue;
        }
        let w = w.strip_prefix("./").unwrap_or(w);
        if ROOTS.iter().any(|r| w.starts_with(r)) {
            if !root.join(w).exists() {
                bad.push(format!("{doc}:{line}: {w}"));
            }
        } else if source_like(w) && !w.starts_with("../") {
            let found = all.iter().any(|f| f == w || f.ends_with(&format!("/{w}")));
            if !found {
                bad.push(format!("{doc}:{line}: {w} (no file ends so)"));
            }
        }
    }
    bad
}

#[test]
fn every_path_the_docs_cite_exists() {
    let root = repo();
    let mut all = Vec::new();
    for d in ["crates", "tests", "fuzz"] {
        files(&root, d, &mut all);
    }
    assert!(all.iter().any(|f| f == "tests/doc_paths.rs"));
    let mut docs = vec!["README.md".to_string()];
    let mut in_docs = Vec::new();
    files(&root, "docs", &mut in_docs);
    docs.extend(
        in_docs
            .into_iter()
            .filter(|f| f.ends_with(".md") && !f.starts_with("docs/figures/")),
    );
    assert!(docs.len() > 10, "{docs:?}");
    let bad: Vec<String> = docs.iter().flat_map(|d| missing(&root, d, &all)).collect();
    assert!(
        bad.is_empty(),
        "paths cited in the docs that do not exist (fix the doc or the path):\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_checker_finds_a_missing_path() {
    let all = vec!["crates/elastocap-fe/src/internals/energy/gravity.rs".to_string()];
    let dir = std::env::temp_dir().join(format!("doc-paths-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let doc = dir.join("probe.md");
    std::fs::write(
        &doc,
        "See `crates/elastocap-fe/src/nowhere.rs`, `energy/gravity.rs`, \
         `energy/levity.rs`, [x](missing.md), `SCENE.toml` and `Cargo.toml`.\n",
    )
    .unwrap();
    let rel = doc
        .strip_prefix("/")
        .unwrap()
        .to_string_lossy()
        .into_owned();
    let bad = missing(Path::new("/"), &rel, &all);
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(bad.len(), 3, "{bad:?}");
    assert!(bad[0].contains("link missing.md"), "{bad:?}");
    assert!(
        bad[1].ends_with("crates/elastocap-fe/src/nowhere.rs"),
        "{bad:?}"
    );
    assert!(bad[2].contains("energy/levity.rs"), "{bad:?}");
}
