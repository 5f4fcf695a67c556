//! What a running sweep reports to its front-end (a progress bar).

/// What a running sweep reports (the command line draws a bar from it);
/// every method does nothing by default.
pub trait Progress: Sync {
    /// The lines are about to run: `what` is the path parameter and its
    /// count; `lines` of a grid (`None`: one path).
    fn start(&self, what: &str, lines: Option<usize>) {
        let _ = (what, lines);
    }
    /// One line is done (from any worker thread).
    fn line_done(&self) {}
    /// Every line is done.
    fn finish(&self) {}
}

/// No progress reports.
pub struct Silent;

impl Progress for Silent {}
