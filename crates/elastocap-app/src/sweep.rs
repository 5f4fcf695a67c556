//! `elastocap sweep`: a scene followed through the values of one parameter
//! (a path), or of two (a grid: one path per value of the second, the
//! "lines"). Each line is one `Solver::follow` call — warm-started point
//! to point on one mesh layout, folds located (and followed around with
//! `--through-folds`), every point's stability recorded — and a failed
//! point keeps its row. Lines run in parallel, written in a fixed order;
//! `--shard K/N` runs every N-th line and `--merge` joins the parts.
//!
//! Files: `sweep.csv` (module `table`), `sweep.json` (module `record`),
//! figures (module `plot`).

mod args;
mod hysteresis;
mod line;
mod line_part;
mod merge;
mod partial;
mod plot;
mod progress;
mod record;
pub(crate) mod spec;
mod stream;
mod table;

use std::path::{Path, PathBuf};

use elastocap_model::Scene;

use crate::output::{self, CommandResult, Exit, Output};
use record::jobs_lines;

pub use args::{Args, DEFAULT_OUT};
pub use hysteresis::volumes as hysteresis_volumes;
pub use line::{refusal_name, Fold, Line, LineJob, Point, INVALID_SCENE, NOT_REACHED, SOLVE_ERROR};
pub use line_part::{Failure, LinePart, LineSummary};
pub use merge::merge;
pub use partial::{LINES as PARTIAL_LINES, PARTIAL};
pub use plot::{figures, short, symbol};
pub use progress::{Progress, Silent};
pub use record::{shell_line, Plan, Record, RunSettings, Summary, FORMAT};
pub use spec::{
    check_pair, replaced_field, Shard, SweepError, Vary, MAX_COUNT, MAX_POINTS, MAX_THREADS,
};
pub use table::{float_columns, header, report_columns, row, Table, TIMING_COLUMN};

/// `elastocap sweep`: success when every point converged, no equilibrium
/// otherwise; bad input as an error.
pub fn run(args: &Args, argv: &[String], progress: &dyn Progress) -> CommandResult {
    if args.hysteresis {
        return hysteresis::run(args);
    }
    Ok(execute(args, argv, progress)?)
}

fn conflict(
    option: &'static str,
    others: &[(&'static str, bool)],
    hint: &'static str,
) -> Result<(), SweepError> {
    match others.iter().find(|o| o.1) {
        Some(&(other, _)) => Err(SweepError::Conflict {
            option,
            other,
            hint,
        }),
        None => Ok(()),
    }
}

/// The checked options of `--plot DIR` (before any solve).
fn plot_spec(args: &Args) -> Result<Option<crate::plot_args::PlotSpec>, SweepError> {
    let Some(dir) = &args.plot else {
        return Ok(None);
    };
    let bad = |message: String| SweepError::Plot {
        path: dir.display().to_string(),
        message,
    };
    crate::plot_args::check_dir("--plot", dir).map_err(bad)?;
    args.figure
        .spec_for_dir(&[elastocap_plot::Format::Png])
        .map(Some)
        .map_err(bad)
}

fn execute(args: &Args, argv: &[String], progress: &dyn Progress) -> Result<Output, SweepError> {
    plot_spec(args)?;
    let defines = [
        ("SCENE", args.scene.is_some()),
        ("--vary", !args.vary.is_empty()),
        ("--log", args.log),
        ("--through-folds", args.through_folds),
        ("--elements", args.elements.is_some()),
    ];
    if !args.merge.is_empty() {
        let mut others = defines.to_vec();
        others.extend([
            ("--rerun", args.rerun.is_some()),
            ("--shard", args.shard.is_some()),
        ]);
        conflict(
            "--merge",
            &others,
            "it joins finished parts; allowed with it: --out, --json, --plot, --plot-format",
        )?;
        let (record, table) = merge(&args.merge, argv)?;
        return finish(args, record, table);
    }
    if let Some(dir) = &args.resume {
        let mut others = defines.to_vec();
        others.extend([
            ("--rerun", args.rerun.is_some()),
            ("--shard", args.shard.is_some()),
            ("--out", args.out.is_some()),
            ("--json", args.json),
        ]);
        conflict(
            "--resume",
            &others,
            "it continues the run recorded in its folder; allowed with it: --threads, --plot and the figure options",
        )?;
        let (head, writer) = partial::resume(dir, |r| table_header(&r.sweep))?;
        let scene = head.base_scene().expect("checked by Record::read");
        let threads = threads_of(args, head.settings.threads)?;
        let done = writer.parts().len();
        let jobs: Vec<usize> = jobs_lines(&head).into_iter().skip(done).collect();
        return run_streamed(
            args,
            &scene,
            head,
            writer,
            &jobs,
            threads,
            progress,
            Some(dir),
        );
    }
    let (scene, plan, recorded_shard) = match &args.rerun {
        Some(path) => {
            conflict(
                "--rerun",
                &defines,
                "it repeats the recorded sweep; allowed with it: --out, --json, --threads, --shard, --plot, --plot-format",
            )?;
            let r = Record::read(path)?;
            let scene = r.base_scene().expect("checked by Record::read");
            (scene, r.sweep, r.settings.shard)
        }
        None => {
            let scene = load_scene(args)?;
            (scene.clone(), plan_of(args, &scene)?, None)
        }
    };
    let lines = plan.outer.map_or(1, |o| o.count);
    let shard = match &args.shard {
        Some(text) if plan.outer.is_none() => {
            return Err(SweepError::ShardPath { text: text.clone() })
        }
        Some(text) => Some(Shard::parse(text, lines)?),
        None => recorded_shard,
    };
    let threads = threads_of(
        args,
        std::thread::available_parallelism().map_or(1, |n| n.get()),
    )?;
    let settings = RunSettings {
        threads,
        shard,
        elements: scene.elements(),
        solver: serde_json::to_value(elastocap_fe::Settings::default())
            .expect("settings serialize"),
    };
    let head = Record::new(argv, &scene, &plan, settings, &[], 0.0);
    let header = table_header(&plan);
    let out = out_dir(args);
    let writer = match &out {
        Some(dir) => partial::Writer::create(dir, &head, header, plan.outer.is_some())?,
        None => partial::Writer::memory(header, plan.outer.is_some()),
    };
    let jobs = jobs_lines(&head);
    run_streamed(
        args,
        &scene,
        head,
        writer,
        &jobs,
        threads,
        progress,
        out.as_deref(),
    )
}

/// `--threads`, or `default`.
fn threads_of(args: &Args, default: usize) -> Result<usize, SweepError> {
    match args.threads {
        Some(n) if !(1..=MAX_THREADS).contains(&n) => Err(SweepError::Threads { value: n }),
        Some(n) => Ok(n),
        None => Ok(default),
    }
}

/// The folder a sweep writes into (`None`: `--json` alone, stdout only).
fn out_dir(args: &Args) -> Option<PathBuf> {
    match (&args.out, args.json) {
        (Some(d), _) => Some(d.clone()),
        (None, false) => Some(PathBuf::from(DEFAULT_OUT)),
        (None, true) => None,
    }
}

/// The CSV header of a plan.
fn table_header(plan: &Plan) -> Vec<String> {
    header(plan.inner.parameter, plan.outer.map(|o| o.parameter))
}

/// The lines `lines` of `head`'s plan, run and written as they finish; then
/// the record, the figures, the printed summary.
#[allow(clippy::too_many_arguments)]
fn run_streamed(
    args: &Args,
    scene: &Scene,
    head: Record,
    mut writer: partial::Writer,
    lines: &[usize],
    threads: usize,
    progress: &dyn Progress,
    out: Option<&Path>,
) -> Result<Output, SweepError> {
    let plan = head.sweep.clone();
    let values = plan.inner.values();
    let outer = plan.outer_values();
    let jobs = jobs_of(scene, &plan, &values, &outer, lines);
    progress.start(&what_of(&plan), plan.outer.map(|_| jobs.len()));
    stream::ordered(&jobs, threads, progress, |l| writer.line(l))?;
    progress.finish();
    let needs_table = args.json || args.plot.is_some();
    let (record, table) = writer.finish(head, needs_table)?;
    report(args, record, table, out)
}

/// What the progress bar names.
fn what_of(plan: &Plan) -> String {
    format!(
        "{} ({} values)",
        plan.inner.parameter.field(),
        plan.inner.count
    )
}

/// The jobs of the lines `lines` of `plan`.
fn jobs_of<'a>(
    scene: &'a Scene,
    plan: &Plan,
    values: &'a [f64],
    outer: &[Option<f64>],
    lines: &[usize],
) -> Vec<LineJob<'a>> {
    lines
        .iter()
        .map(|&i| LineJob {
            base: scene,
            parameter: plan.inner.parameter,
            values,
            log: plan.inner.log,
            outer: plan
                .outer
                .map(|o| (o.parameter, outer[i].expect("a grid's line"))),
            line: i,
            through_folds: plan.through_folds,
            keep_solutions: false,
        })
        .collect()
}

/// The scene of the command line, for a sweep.
fn load_scene(args: &Args) -> Result<Scene, SweepError> {
    let mut s = match &args.scene {
        None => Scene::default_scene(),
        Some(p) => Scene::from_file(p).map_err(|e| SweepError::Record {
            path: p.display().to_string(),
            message: e.to_string(),
        })?,
    };
    if let Some(n) = args.elements {
        s = s
            .with_elements(n)
            .map_err(|_| SweepError::Elements { value: n })?;
    }
    if let Some(t) = s.mesh().tolerance {
        return Err(SweepError::Tolerance { value: t });
    }
    if let Some(field) = s.fe_unsupported() {
        return Err(SweepError::Record {
            path: args
                .scene
                .as_ref()
                .map_or("the default scene".into(), |p| p.display().to_string()),
            message: crate::load::fe_refusal(field, "sweep"),
        });
    }
    Ok(s)
}

/// The plan of `--vary` (and `--log`, `--through-folds`), checked against `scene`.
pub fn plan_of(args: &Args, scene: &Scene) -> Result<Plan, SweepError> {
    let (inner, outer) = match args.vary.as_slice() {
        [] => return Err(SweepError::Nothing),
        [a] => (Vary::parse(a, args.log)?, None),
        [a, b] => {
            let (a, b) = (Vary::parse(a, args.log)?, Vary::parse(b, false)?);
            check_pair(&a, &b)?;
            (a, Some(b))
        }
        more => return Err(SweepError::VaryCount { count: more.len() }),
    };
    inner.validate_on(scene)?;
    if let Some(o) = &outer {
        o.validate_on(scene)?;
    }
    Ok(Plan {
        inner,
        outer,
        through_folds: args.through_folds,
    })
}

/// The lines of `plan` (those of `shard`), on `threads` threads, in line order.
pub fn compute(
    scene: &Scene,
    plan: &Plan,
    shard: Option<Shard>,
    threads: usize,
    progress: &dyn Progress,
) -> Result<Vec<Line>, SweepError> {
    let outer = plan.outer_values();
    let values = plan.inner.values();
    let lines: Vec<usize> = (0..outer.len())
        .filter(|i| shard.is_none_or(|s| s.has(*i)))
        .collect();
    let jobs = jobs_of(scene, plan, &values, &outer, &lines);
    progress.start(&what_of(plan), plan.outer.map(|_| jobs.len()));
    let mut out = Vec::with_capacity(jobs.len());
    stream::ordered(&jobs, threads, progress, |l| {
        out.push(l);
        Ok(())
    })?;
    progress.finish();
    Ok(out)
}

/// Run `jobs` on `threads` worker threads, in line order; `done` after each line.
pub fn run_jobs(
    jobs: &[LineJob<'_>],
    threads: usize,
    done: impl Fn() + Sync,
) -> Result<Vec<Line>, SweepError> {
    if !(1..=MAX_THREADS).contains(&threads) {
        return Err(SweepError::Threads { value: threads });
    }
    struct Done<F>(F);
    impl<F: Fn() + Sync> Progress for Done<F> {
        fn line_done(&self) {
            (self.0)()
        }
    }
    let mut out = Vec::with_capacity(jobs.len());
    stream::ordered(jobs, threads, &Done(done), |l| {
        out.push(l);
        Ok(())
    })?;
    Ok(out)
}

/// The CSV table of computed lines.
pub fn table_of(plan: &Plan, lines: &[Line]) -> Table {
    let grid = plan.outer.is_some();
    Table {
        header: header(plan.inner.parameter, plan.outer.map(|o| o.parameter)),
        rows: lines
            .iter()
            .flat_map(|l| l.points.iter().map(|p| row(p, grid)))
            .collect(),
    }
}

fn write(path: &Path, text: &str) -> Result<(), SweepError> {
    std::fs::write(path, text).map_err(|e| SweepError::Write {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// A joined sweep (`--merge`): write its files, then [`report`].
fn finish(args: &Args, record: Record, table: Table) -> Result<Output, SweepError> {
    let out = out_dir(args);
    if let Some(dir) = &out {
        std::fs::create_dir_all(dir).map_err(|e| SweepError::Write {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
        write(&dir.join("sweep.csv"), &table.to_csv())?;
        write(&dir.join("sweep.json"), &output::json(&record))?;
    }
    report(args, record, Some(table), out.as_deref())
}

/// Plot; the text and whether every point converged. `table` is there
/// when `--json` or `--plot` needs it.
fn report(
    args: &Args,
    mut record: Record,
    table: Option<Table>,
    out: Option<&Path>,
) -> Result<Output, SweepError> {
    let figures = match (&args.plot, &table) {
        (Some(dir), Some(table)) => match plot_spec(args)? {
            Some(spec) => plot::write(&record, table, dir, &spec)?,
            None => Vec::new(),
        },
        _ => Vec::new(),
    };
    let o = Output::success(if args.json {
        record.points = table.as_ref().map(Table::to_json);
        output::json(&record)
    } else {
        summary(&record, out, args.plot.as_deref(), figures.len())
    });
    let s = &record.summary;
    Ok(if s.failed == 0 {
        o
    } else {
        o.ended(
            Exit::NoEquilibrium,
            format!(
                "{} of {} points have no converged equilibrium (their status and reason are in sweep.csv, in words under \"failures\" in sweep.json)",
                s.failed, s.points
            ),
        )
    })
}

/// The few lines printed without `--json`.
fn summary(r: &Record, out: Option<&Path>, plot: Option<&Path>, figures: usize) -> String {
    let s = &r.summary;
    let mut text = format!(
        "sweep of {} ({} values{}){}: {} points, {} converged ({} unstable), {} failed, {:.2} s\n",
        r.sweep.inner.parameter.field(),
        r.sweep.inner.count,
        if r.sweep.inner.log { ", log" } else { "" },
        r.sweep.outer.map_or(String::new(), |o| format!(
            " x {} ({} lines{})",
            o.parameter.field(),
            o.count,
            r.settings.shard.map_or(String::new(), |sh| format!(
                ", part {sh}: {} of them",
                s.lines
            ))
        )),
        s.points,
        s.converged,
        s.unstable,
        s.failed,
        s.wall_s
    );
    let st = |b: Option<bool>| b.map_or("?", |b| if b { "stable" } else { "unstable" });
    for f in &r.folds {
        text.push_str(&format!(
            "fold at {} = {}{}: {} before, {} after\n",
            r.sweep.inner.parameter.field(),
            elastocap_model::error::Num(f.value),
            f.outer_value.map_or(String::new(), |v| format!(
                " (line {}, {} = {})",
                f.line,
                r.sweep.outer.map_or("", |o| o.parameter.field()),
                v
            )),
            st(f.stable_before),
            st(f.stable_after)
        ));
    }
    for l in &r.lines {
        if let Some(m) = &l.end_message {
            let not_reached = r
                .failures
                .iter()
                .filter(|f| f.line == l.line && f.status == NOT_REACHED)
                .count();
            text.push_str(&format!(
                "path end{}: {m}{}\n",
                l.outer_value.map_or(String::new(), |v| format!(
                    " (line {}, {} = {v})",
                    l.line,
                    r.sweep.outer.map_or("", |o| o.parameter.field())
                )),
                if not_reached > 0 {
                    format!(" ({not_reached} requested values not reached on the far side)")
                } else {
                    String::new()
                }
            ));
        }
    }
    if let Some(d) = out {
        text.push_str(&format!(
            "wrote {} and {}\n",
            d.join("sweep.csv").display(),
            d.join("sweep.json").display()
        ));
    }
    if let Some(d) = plot {
        text.push_str(&format!("wrote {figures} figures into {}\n", d.display()));
    }
    text
}
