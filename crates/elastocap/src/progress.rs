//! The sweep's progress on a terminal: a bar over the lines of a grid, a
//! spinner for one path; nothing when stderr is not a terminal.

use std::io::IsTerminal;
use std::sync::OnceLock;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};

/// An `elastocap_app::sweep::Progress` drawn with indicatif.
pub struct Bar {
    show: bool,
    bar: OnceLock<ProgressBar>,
}

impl Bar {
    /// A bar shown only when stderr is a terminal.
    pub fn new() -> Bar {
        Bar {
            show: std::io::stderr().is_terminal(),
            bar: OnceLock::new(),
        }
    }
}

impl Default for Bar {
    fn default() -> Self {
        Bar::new()
    }
}

impl elastocap_app::sweep::Progress for Bar {
    fn start(&self, what: &str, lines: Option<usize>) {
        if !self.show {
            return;
        }
        let bar = match lines {
            Some(n) => {
                let b = ProgressBar::new(n as u64);
                if let Ok(s) = ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:32}] {pos}/{len} lines, {msg}, eta {eta}",
                ) {
                    b.set_style(s.progress_chars("=> "));
                }
                b
            }
            None => {
                let b = ProgressBar::new_spinner();
                if let Ok(s) =
                    ProgressStyle::with_template("{spinner} {elapsed_precise} following {msg}")
                {
                    b.set_style(s);
                }
                b.enable_steady_tick(Duration::from_millis(120));
                b
            }
        };
        bar.set_message(what.to_string());
        let _ = self.bar.set(bar);
    }

    fn line_done(&self) {
        if let Some(b) = self.bar.get() {
            b.inc(1);
        }
    }

    fn finish(&self) {
        if let Some(b) = self.bar.get() {
            b.finish_and_clear();
        }
    }
}
