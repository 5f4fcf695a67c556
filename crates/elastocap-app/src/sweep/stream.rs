//! Lines run on worker threads and handed on in line order as they finish,
//! so that a grid's rows go to `sweep.csv` while it runs: only the lines
//! that wait for an earlier, slower one are held (at most a window of a
//! few lines a thread), never the whole grid. What a finished line leaves
//! for `sweep.json` is small ([`LinePart`](super::line_part::LinePart): its summary,
//! folds, failures).

use std::collections::BTreeMap;
use std::sync::{Condvar, Mutex};

use super::line::{Line, LineJob};
use super::progress::Progress;
use super::spec::SweepError;

/// Lines a worker may run ahead of the first unfinished one, per thread.
const AHEAD_PER_THREAD: usize = 4;

struct Shared<S> {
    /// finished lines waiting for an earlier one, by job index
    ready: BTreeMap<usize, Line>,
    /// jobs handed on so far (every job before this index)
    written: usize,
    /// the next job to start
    next: usize,
    sink: S,
    error: Option<SweepError>,
}

/// Run `jobs` on `threads` workers and give each line to `sink` in job
/// order (`progress.line_done` after each). A worker waits rather than run
/// more than a window of lines ahead of the first unfinished one. The
/// first error of `sink` stops the start of new lines and is returned.
pub fn ordered<S>(
    jobs: &[LineJob<'_>],
    threads: usize,
    progress: &dyn Progress,
    sink: S,
) -> Result<(), SweepError>
where
    S: FnMut(Line) -> Result<(), SweepError> + Send,
{
    let window = threads.max(1).saturating_mul(AHEAD_PER_THREAD);
    let state = Mutex::new(Shared {
        ready: BTreeMap::new(),
        written: 0,
        next: 0,
        sink,
        error: None,
    });
    let turn = Condvar::new();
    let lock = || state.lock().unwrap_or_else(|e| e.into_inner());
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1).min(jobs.len().max(1)) {
            scope.spawn(|| loop {
                let i = {
                    let mut s = lock();
                    while s.error.is_none() && s.next < jobs.len() && s.next >= s.written + window {
                        s = turn.wait(s).unwrap_or_else(|e| e.into_inner());
                    }
                    if s.error.is_some() || s.next >= jobs.len() {
                        return;
                    }
                    s.next += 1;
                    s.next - 1
                };
                let line = jobs[i].run();
                progress.line_done();
                let mut s = lock();
                s.ready.insert(i, line);
                // hand on every line that is now next in order
                while s.error.is_none() {
                    let w = s.written;
                    let Some(l) = s.ready.remove(&w) else { break };
                    if let Err(e) = (s.sink)(l) {
                        s.error = Some(e);
                    }
                    s.written += 1;
                }
                drop(s);
                turn.notify_all();
            });
        }
    });
    let s = state.into_inner().unwrap_or_else(|e| e.into_inner());
    match s.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}
