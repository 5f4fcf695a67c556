//! The work one solve may do: the scene's `[solver]` table, one meaning for
//! both solvers — `max_iterations` Newton iterations over every stage
//! (default: no limit), `time_limit_s` of wall clock (default 60 s). Once
//! either is spent the solve stops: no further stage starts.

use std::time::{Duration, Instant};

use elastocap_model::Budget;

use crate::ShootError;

/// Iterations and time spent so far against the scene's budget.
#[derive(Debug, Clone)]
pub struct Work {
    start: Instant,
    limit: Duration,
    max_iterations: usize,
    /// Newton iterations spent, over every stage
    pub used: usize,
    /// max-norm of the residual at the last Newton iterate
    pub last_residual: f64,
}

impl Work {
    pub fn new(budget: Budget) -> Work {
        Work {
            start: Instant::now(),
            limit: budget.time_limit(),
            max_iterations: budget.iteration_limit(),
            used: 0,
            last_residual: f64::INFINITY,
        }
    }

    /// Iterations still allowed.
    pub fn remaining(&self) -> usize {
        self.max_iterations.saturating_sub(self.used)
    }

    /// Charge one Newton solve.
    pub fn charge(&mut self, iterations: usize, residual: f64) {
        self.used += iterations;
        self.last_residual = residual;
    }

    pub fn out_of_time(&self) -> bool {
        self.start.elapsed() > self.limit
    }

    /// True once the iterations or the time are spent.
    pub fn spent(&self) -> bool {
        self.remaining() == 0 || self.out_of_time()
    }

    /// The typed error of a spent budget (`None` while it lasts).
    pub fn error(&self) -> Option<ShootError> {
        if self.out_of_time() {
            Some(ShootError::TimeLimit {
                seconds: self.limit.as_secs_f64(),
            })
        } else if self.remaining() == 0 {
            Some(ShootError::NoConvergence {
                residual: self.last_residual,
                iterations: self.used,
            })
        } else {
            None
        }
    }
}
