//! The libraries' `log` records (the solvers' verbose progress, notes such
//! as "no profile or plot written") routed to Python's `logging`, logger
//! "elastocap": a record at `log::Level::Warn` is a `logging.WARNING`,
//! `Info` an `INFO`. Python's logging configuration decides what is shown
//! (by default warnings, on stderr).

use pyo3::prelude::*;

struct ToPython;

/// Python's level number of a `log` level.
fn python_level(level: log::Level) -> u32 {
    match level {
        log::Level::Error => 40,
        log::Level::Warn => 30,
        log::Level::Info => 20,
        log::Level::Debug => 10,
        log::Level::Trace => 5,
    }
}

impl log::Log for ToPython {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Info
    }
    fn log(&self, record: &log::Record) {
        if !self.enabled(record.metadata()) {
            return;
        }
        let message = record.args().to_string();
        let level = python_level(record.level());
        // from any thread (solves run detached); not while the interpreter
        // shuts down
        Python::try_attach(|py| {
            let sent = py
                .import("logging")
                .and_then(|logging| logging.call_method1("getLogger", ("elastocap",)))
                .and_then(|logger| logger.call_method1("log", (level, message)));
            if let Err(e) = sent {
                e.write_unraisable(py, None);
            }
        });
    }
    fn flush(&self) {}
}

static BRIDGE: ToPython = ToPython;

/// Route the libraries' records to Python's `logging` (idempotent: a second
/// call, or a logger already installed in the process, is left as it is).
pub fn install() {
    if log::set_logger(&BRIDGE).is_ok() {
        log::set_max_level(log::LevelFilter::Info);
    }
}
