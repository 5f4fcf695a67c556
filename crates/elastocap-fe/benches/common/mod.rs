//! Shared by the benches: times recorded from criterion's own samples
//! (`iter_custom`), medians, fitted exponents, and the Markdown regions that
//! `scripts/performance.sh` copies into docs/performance.md.
//!
//! Times are the thread's CPU time (Linux, x86-64), so that other jobs on
//! the machine do not inflate them; the wall time is kept beside it
//! (`<id>#wall`). Elsewhere: wall time.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::sync::Mutex;
use std::time::{Duration, Instant};

static TIMES: Mutex<BTreeMap<String, Vec<f64>>> = Mutex::new(BTreeMap::new());

/// Record one measured time per run (seconds) under `id`.
pub fn record(id: &str, seconds: f64) {
    TIMES
        .lock()
        .unwrap()
        .entry(id.to_string())
        .or_default()
        .push(seconds);
}

/// This thread's CPU time so far: clock_gettime(CLOCK_THREAD_CPUTIME_ID)
/// by a raw system call (no libc crate), exact to the nanosecond.
#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
pub fn cpu_now() -> Option<Duration> {
    const CLOCK_GETTIME: i64 = 228;
    const CLOCK_THREAD_CPUTIME_ID: i64 = 3;
    let mut ts = [0i64; 2];
    let ret: i64;
    // SAFETY: the kernel writes one `struct timespec` (two i64) into `ts`;
    // `syscall` clobbers rcx and r11 and touches no user stack.
    unsafe {
        std::arch::asm!(
            "syscall",
            inlateout("rax") CLOCK_GETTIME => ret,
            in("rdi") CLOCK_THREAD_CPUTIME_ID,
            in("rsi") ts.as_mut_ptr(),
            lateout("rcx") _,
            lateout("r11") _,
            options(nostack),
        );
    }
    (ret == 0).then(|| Duration::new(ts[0] as u64, ts[1] as u32))
}

/// Elsewhere: none (the benches fall back to wall time).
#[cfg(not(all(target_os = "linux", target_arch = "x86_64")))]
pub fn cpu_now() -> Option<Duration> {
    None
}

/// A started stopwatch: wall and thread CPU time.
pub struct Clock {
    wall: Instant,
    cpu: Option<Duration>,
}

impl Clock {
    pub fn start() -> Clock {
        Clock {
            cpu: cpu_now(),
            wall: Instant::now(),
        }
    }
    /// (CPU time, or wall time without schedstat; wall time)
    pub fn stop(&self) -> (Duration, Duration) {
        let wall = self.wall.elapsed();
        let cpu = match (self.cpu, cpu_now()) {
            (Some(a), Some(b)) => b.saturating_sub(a),
            _ => wall,
        };
        (cpu, wall)
    }
}

/// Record a measurement of `runs` runs under `id` (and its wall time under
/// `id#wall`); the CPU time for criterion.
pub fn record_runs(id: &str, runs: f64, (cpu, wall): (Duration, Duration)) -> Duration {
    record(id, cpu.as_secs_f64() / runs);
    record(&format!("{id}#wall"), wall.as_secs_f64() / runs);
    cpu
}

/// criterion's routine: `iters` runs of `f`, the time per run recorded.
pub fn timed<T>(id: &str, iters: u64, mut f: impl FnMut() -> T) -> Duration {
    let c = Clock::start();
    for _ in 0..iters {
        std::hint::black_box(f());
    }
    record_runs(id, iters.max(1) as f64, c.stop())
}

/// "cpu (wall)" medians of `id`.
pub fn both(id: &str) -> Option<String> {
    let cpu = median(id)?;
    let wall =
        median(&format!("{id}#wall")).map_or(String::new(), |w| format!(" (wall {})", time(w)));
    Some(format!("{}{wall}", time(cpu)))
}

/// Median of the times recorded under `id` (seconds), if any.
pub fn median(id: &str) -> Option<f64> {
    let mut v = TIMES.lock().unwrap().get(id)?.clone();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

/// Least-squares slope of ln y against ln x.
pub fn exponent(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (lx, ly): (Vec<f64>, Vec<f64>) = x.iter().zip(y).map(|(a, b)| (a.ln(), b.ln())).unzip();
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// A time in the unit that fits it.
pub fn time(s: f64) -> String {
    if s >= 1.0 {
        format!("{s:.2} s")
    } else if s >= 1e-3 {
        format!("{:.3} ms", s * 1e3)
    } else {
        format!("{:.1} µs", s * 1e6)
    }
}

pub fn status(met: bool) -> &'static str {
    if met {
        "met"
    } else {
        "**missed**"
    }
}

/// Print a Markdown region for docs/performance.md.
pub fn region(name: &str, body: &str) {
    println!("\n<!-- region {name} -->\n{}<!-- end {name} -->", body);
}
