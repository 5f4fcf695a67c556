//! A sweep's folder while it runs, and `--resume DIR`, which continues an
//! interrupted run from the lines already written.
//!
//! While it runs the folder holds `sweep.partial.json` (the record without
//! results: command, scene, plan, settings), `sweep.csv` growing a line's
//! rows at a time, and `sweep.lines.jsonl` (one [`LinePart`] a written
//! line, after its rows). A finished run replaces the two partial files by
//! `sweep.json`. Lines are independent paths, each started from the base
//! scene, so the rows of a resumed run equal an uninterrupted run's.

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::line::Line;
use super::line_part::LinePart;
use super::record::Record;
use super::spec::SweepError;
use super::table::{row, Table};

/// The record without results, while a sweep runs.
pub const PARTIAL: &str = "sweep.partial.json";
/// One [`LinePart`] a written line, while a sweep runs.
pub const LINES: &str = "sweep.lines.jsonl";

fn write_error(path: &Path, e: impl std::fmt::Display) -> SweepError {
    SweepError::Write {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

fn record_error(path: &Path, message: impl Into<String>) -> SweepError {
    SweepError::Record {
        path: path.display().to_string(),
        message: message.into(),
    }
}

/// Where the rows of a running sweep go.
pub struct Writer {
    /// the folder's files (`None`: rows kept for stdout only)
    files: Option<Files>,
    header: Vec<String>,
    grid: bool,
    /// rows kept in memory (no folder: `--json` without `--out`)
    kept: Vec<Vec<String>>,
    parts: Vec<LinePart>,
    /// wall time of earlier runs (a resumed sweep), s
    before_s: f64,
    t0: Instant,
}

struct Files {
    dir: PathBuf,
    csv: BufWriter<File>,
    lines: File,
}

impl Writer {
    /// Rows kept in memory, no files.
    pub fn memory(header: Vec<String>, grid: bool) -> Writer {
        Writer::new(None, header, grid, Vec::new())
    }

    /// A writer to `files` that follows the lines `parts` already written.
    fn new(files: Option<Files>, header: Vec<String>, grid: bool, parts: Vec<LinePart>) -> Writer {
        Writer {
            files,
            header,
            grid,
            kept: Vec::new(),
            before_s: parts.last().map_or(0.0, |p| p.elapsed_s),
            parts,
            t0: Instant::now(),
        }
    }

    /// A new run into `dir`: the partial record, the CSV's header, an empty
    /// line list (an earlier run's files there are replaced).
    pub fn create(
        dir: &Path,
        head: &Record,
        header: Vec<String>,
        grid: bool,
    ) -> Result<Writer, SweepError> {
        std::fs::create_dir_all(dir).map_err(|e| write_error(dir, e))?;
        let _ = std::fs::remove_file(dir.join("sweep.json"));
        let partial = dir.join(PARTIAL);
        std::fs::write(&partial, crate::output::json(head))
            .map_err(|e| write_error(&partial, e))?;
        let csv_path = dir.join("sweep.csv");
        let mut csv =
            BufWriter::new(File::create(&csv_path).map_err(|e| write_error(&csv_path, e))?);
        writeln!(csv, "{}", header.join(","))
            .and_then(|_| csv.flush())
            .map_err(|e| write_error(&csv_path, e))?;
        let lines_path = dir.join(LINES);
        let lines = File::create(&lines_path).map_err(|e| write_error(&lines_path, e))?;
        let files = Files {
            dir: dir.to_path_buf(),
            csv,
            lines,
        };
        Ok(Writer::new(Some(files), header, grid, Vec::new()))
    }

    /// The lines written so far.
    pub fn parts(&self) -> &[LinePart] {
        &self.parts
    }

    /// Write a finished line: its rows, then its part (each flushed, so an
    /// interrupted run leaves whole lines behind).
    pub fn line(&mut self, l: Line) -> Result<(), SweepError> {
        let mut part = LinePart::of(&l);
        part.elapsed_s = self.before_s + self.t0.elapsed().as_secs_f64();
        let rows = l.points.iter().map(|p| row(p, self.grid));
        match &mut self.files {
            None => self.kept.extend(rows),
            Some(f) => {
                let csv_path = f.dir.join("sweep.csv");
                let mut text = String::new();
                for r in rows {
                    text.push_str(&r.join(","));
                    text.push('\n');
                }
                f.csv
                    .write_all(text.as_bytes())
                    .and_then(|_| f.csv.flush())
                    .map_err(|e| write_error(&csv_path, e))?;
                let lines_path = f.dir.join(LINES);
                let entry = serde_json::to_string(&part).expect("a line part serializes");
                writeln!(f.lines, "{entry}")
                    .and_then(|_| f.lines.flush())
                    .map_err(|e| write_error(&lines_path, e))?;
            }
        }
        self.parts.push(part);
        Ok(())
    }

    /// The finished run: the record completed from the written lines and
    /// written as `sweep.json` (the partial files removed); the table, held
    /// or read back from `sweep.csv` when `table` asks for it.
    pub fn finish(
        self,
        mut head: Record,
        table: bool,
    ) -> Result<(Record, Option<Table>), SweepError> {
        head.summary.wall_s = self.before_s + self.t0.elapsed().as_secs_f64();
        for p in self.parts {
            head.lines.push(p.summary);
            head.folds.extend(p.folds);
            head.failures.extend(p.failures);
        }
        head.total();
        let Some(f) = self.files else {
            return Ok((
                head,
                Some(Table {
                    header: self.header,
                    rows: self.kept,
                }),
            ));
        };
        drop(f.csv);
        let json = f.dir.join("sweep.json");
        std::fs::write(&json, crate::output::json(&head)).map_err(|e| write_error(&json, e))?;
        for name in [PARTIAL, LINES] {
            let p = f.dir.join(name);
            std::fs::remove_file(&p).map_err(|e| write_error(&p, e))?;
        }
        let table = if table {
            let csv = f.dir.join("sweep.csv");
            let text =
                std::fs::read_to_string(&csv).map_err(|e| record_error(&csv, e.to_string()))?;
            Some(Table::from_csv(&text).map_err(|m| record_error(&csv, m))?)
        } else {
            None
        };
        Ok((head, table))
    }
}

/// An interrupted run in `dir`: its partial record, and a writer that
/// appends after its last whole line (a line cut off in the middle is
/// dropped from both files, to be run again).
pub fn resume(
    dir: &Path,
    header_of: impl Fn(&Record) -> Vec<String>,
) -> Result<(Record, Writer), SweepError> {
    let partial = dir.join(PARTIAL);
    if !partial.is_file() {
        let done = dir.join("sweep.json");
        return Err(record_error(
            &partial,
            if done.is_file() {
                format!("not found: the sweep in {} is complete ({} is written); allowed: the folder of an interrupted run (--rerun repeats a finished one)", dir.display(), done.display())
            } else {
                format!("not found: {} holds no interrupted sweep; allowed: the --out folder of a sweep that was stopped", dir.display())
            },
        ));
    }
    let head = Record::read(&partial)?;
    let grid = head.sweep.outer.is_some();
    let header = header_of(&head);

    // the whole lines written
    let lines_path = dir.join(LINES);
    let text = std::fs::read_to_string(&lines_path)
        .map_err(|e| record_error(&lines_path, e.to_string()))?;
    let mut parts: Vec<LinePart> = Vec::new();
    let mut kept_bytes = 0;
    for l in text.split_inclusive('\n') {
        if !l.ends_with('\n') {
            break;
        }
        match serde_json::from_str::<LinePart>(l) {
            Ok(p) => parts.push(p),
            Err(_) => break,
        }
        kept_bytes += l.len();
    }
    let expected: Vec<usize> = super::record::jobs_lines(&head);
    if let Some((i, p)) = parts
        .iter()
        .enumerate()
        .find(|(i, p)| expected.get(*i) != Some(&p.summary.line))
    {
        return Err(record_error(
            &lines_path,
            format!("its entry {} is line {}, where the sweep's order has {}; the folder was changed: start the sweep again", i + 1, p.summary.line, expected.get(i).map_or("no more lines".into(), |l| l.to_string())),
        ));
    }

    // the CSV cut after those lines' rows
    let csv_path = dir.join("sweep.csv");
    let csv_text =
        std::fs::read_to_string(&csv_path).map_err(|e| record_error(&csv_path, e.to_string()))?;
    let rows: usize = parts.iter().map(|p| p.summary.points).sum();
    // the newline that ends row `rows` (the header's is the 0th)
    let cut = csv_text.match_indices('\n').nth(rows).map(|(at, _)| at + 1);
    let Some(cut) = cut else {
        return Err(record_error(
            &csv_path,
            format!("holds fewer rows than its {} written lines ({rows} rows); the folder was changed: start the sweep again", parts.len()),
        ));
    };
    let first = csv_text.lines().next().unwrap_or_default();
    if first != header.join(",") {
        return Err(record_error(
            &csv_path,
            "its header is not this sweep's; the folder was changed: start the sweep again",
        ));
    }
    let open = |p: &Path| {
        OpenOptions::new()
            .write(true)
            .open(p)
            .map_err(|e| write_error(p, e))
    };
    let csv = open(&csv_path)?;
    csv.set_len(cut as u64)
        .map_err(|e| write_error(&csv_path, e))?;
    let lines = open(&lines_path)?;
    lines
        .set_len(kept_bytes as u64)
        .map_err(|e| write_error(&lines_path, e))?;
    let append = |p: &Path| {
        OpenOptions::new()
            .append(true)
            .open(p)
            .map_err(|e| write_error(p, e))
    };
    let files = Files {
        dir: dir.to_path_buf(),
        csv: BufWriter::new(append(&csv_path)?),
        lines: append(&lines_path)?,
    };
    let writer = Writer::new(Some(files), header, grid, parts);
    Ok((head, writer))
}
