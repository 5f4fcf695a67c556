//! Where the libraries' verbose progress and notes go on the command line:
//! they emit them through the `log` facade (progress only when
//! `Settings::verbose` asks for it), and `main` installs this sink, which
//! writes each record to stderr.

struct Stderr;

impl log::Log for Stderr {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Info
    }
    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            eprintln!("{}", record.args());
        }
    }
    fn flush(&self) {}
}

static SINK: Stderr = Stderr;

/// Send the libraries' progress messages to stderr (idempotent: a second
/// call, or a logger the host already installed, is left as it is).
pub fn install() {
    if log::set_logger(&SINK).is_ok() {
        log::set_max_level(log::LevelFilter::Info);
    }
}
