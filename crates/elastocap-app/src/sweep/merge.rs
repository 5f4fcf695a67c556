//! `sweep --merge DIR...`: the parts of a sharded grid joined into the one
//! sweep the unsharded run writes (rows in line order, each line's rows in
//! path order), after checking from their records that they are all the
//! parts of one sweep, each once.

use std::path::{Path, PathBuf};

use super::record::{shell_line, Record};
use super::spec::SweepError;
use super::table::Table;

fn merge_error(message: String) -> SweepError {
    SweepError::Merge { message }
}

/// One part: its record and its table.
fn read_part(dir: &Path) -> Result<(Record, Table), SweepError> {
    let record = Record::read(&dir.join("sweep.json"))?;
    let csv = dir.join("sweep.csv");
    let text = std::fs::read_to_string(&csv).map_err(|e| SweepError::Record {
        path: csv.display().to_string(),
        message: e.to_string(),
    })?;
    let table = Table::from_csv(&text).map_err(|message| SweepError::Record {
        path: csv.display().to_string(),
        message,
    })?;
    Ok((record, table))
}

/// Join the parts in `dirs`.
pub fn merge(dirs: &[PathBuf], argv: &[String]) -> Result<(Record, Table), SweepError> {
    let parts: Vec<(Record, Table)> = dirs
        .iter()
        .map(|d| read_part(d))
        .collect::<Result<_, _>>()?;
    let name = |i: usize| dirs[i].display().to_string();
    let (first, first_table) = &parts[0];
    let n = match first.settings.shard {
        Some(s) => s.n,
        None => {
            return Err(merge_error(format!(
                "{} holds a whole sweep (it was run without --shard); allowed: the parts of one sharded grid",
                name(0)
            )))
        }
    };
    let mut seen = vec![None; n];
    for (i, (r, t)) in parts.iter().enumerate() {
        if r.scene != first.scene || r.sweep != first.sweep || t.header != first_table.header {
            return Err(merge_error(format!(
                "{} is not a part of the same sweep as {} (its scene, --vary or --through-folds differ)",
                name(i),
                name(0)
            )));
        }
        let Some(s) = r.settings.shard.filter(|s| s.n == n) else {
            return Err(merge_error(format!(
                "{} is not one of the {n} parts of {} (shard {})",
                name(i),
                name(0),
                r.settings.shard.map_or("none".into(), |s| s.to_string())
            )));
        };
        if let Some(j) = seen[s.k - 1] {
            return Err(merge_error(format!(
                "{} and {} are both part {s}",
                name(j),
                name(i)
            )));
        }
        seen[s.k - 1] = Some(i);
    }
    let missing: Vec<String> = (1..=n)
        .filter(|k| seen[k - 1].is_none())
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        return Err(merge_error(format!(
            "missing part(s) {}; allowed: every part 1/{n} .. {n}/{n} once",
            missing.join(", ")
        )));
    }

    let col = first_table
        .column("line")
        .ok_or_else(|| merge_error(format!("{}: sweep.csv has no line column", name(0))))?;
    let lines = first.sweep.outer_values().len();
    let mut rows: Vec<Vec<Vec<String>>> = vec![Vec::new(); lines];
    let mut record = first.clone();
    record.lines.clear();
    record.folds.clear();
    record.failures.clear();
    record.summary.wall_s = 0.0;
    for (r, t) in &parts {
        for row in &t.rows {
            let i: usize = row[col]
                .parse()
                .ok()
                .filter(|&i| i < lines)
                .ok_or_else(|| merge_error(format!("a row has line = {:?}", row[col])))?;
            rows[i].push(row.clone());
        }
        record.lines.extend(r.lines.iter().cloned());
        record.folds.extend(r.folds.iter().cloned());
        record.failures.extend(r.failures.iter().cloned());
        record.summary.wall_s += r.summary.wall_s;
        record.settings.threads = record.settings.threads.max(r.settings.threads);
    }
    record.lines.sort_by_key(|l| l.line);
    record.folds.sort_by_key(|f| f.line);
    record.failures.sort_by_key(|f| f.line);
    if record.lines.len() != lines || record.lines.iter().enumerate().any(|(i, l)| l.line != i) {
        return Err(merge_error(format!(
            "the parts hold {} lines; the sweep has {lines}",
            record.lines.len()
        )));
    }
    record.command = shell_line(argv);
    record.argv = argv.to_vec();
    record.settings.shard = None;
    record.parts = Some(dirs.iter().map(|d| d.display().to_string()).collect());
    record.points = None;
    record.total();
    let table = Table {
        header: first_table.header.clone(),
        rows: rows.into_iter().flatten().collect(),
    };
    Ok((record, table))
}
