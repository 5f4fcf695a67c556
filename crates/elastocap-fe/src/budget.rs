//! The budget of one solve: the wall clock and the Newton iterations of
//! the scene's `[solver]` table, shared by every stage (mesh levels,
//! continuation steps). The user's budget is final: once spent, no stage
//! starts.

use std::cell::Cell;
use std::time::Instant;

use elastocap_model::Budget;

#[derive(Debug)]
pub(crate) struct Clock {
    pub deadline: Instant,
    budget: usize,
    used: Cell<usize>,
}

impl Clock {
    pub fn new(budget: Budget) -> Clock {
        Clock {
            deadline: Instant::now() + budget.time_limit(),
            budget: budget.iteration_limit(),
            used: Cell::new(0),
        }
    }
    /// Iterations left.
    pub fn left(&self) -> usize {
        self.budget.saturating_sub(self.used.get())
    }
    pub fn spend(&self, n: usize) {
        self.used.set(self.used.get() + n);
    }
    pub fn used(&self) -> usize {
        self.used.get()
    }
    /// The user's budget is spent (it is final: no continuation after it).
    pub fn spent(&self) -> bool {
        self.left() == 0 || Instant::now() > self.deadline
    }
}
