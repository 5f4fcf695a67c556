//! Numerical settings of the FE solver, with a documented default per
//! field and validation (problem data — the scene, the mesh, the start —
//! is not here: see [`crate::Request`]). The work budget is the scene's
//! `[solver]` table ([`elastocap_model::Budget`]), shared with the
//! shooting solver.

/// A setting out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SettingsError {
    #[error("setting {field} = {value} is invalid; allowed: {allowed}")]
    /// A setting's value lies outside its allowed range.
    Invalid {
        /// the setting's name
        field: &'static str,
        /// the rejected value (an integer setting as f64)
        value: f64,
        /// the allowed range, as text
        allowed: &'static str,
    },
}

/// FE solver settings. Build with `Settings::default()` and the `with_*`
/// methods; [`crate::Solver::new`] and [`crate::Solver::update_settings`]
/// validate them. Serialized as an object of its fields (a sweep records
/// them in sweep.json).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Settings {
    tolerance: f64,
    max_newton_iterations: usize,
    inertia_correction: bool,
    continuation: bool,
    spacing_tolerance: f64,
    max_reguides: usize,
    error_estimate: bool,
    verbose: bool,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            tolerance: 1e-10,
            max_newton_iterations: 200,
            inertia_correction: true,
            continuation: true,
            spacing_tolerance: 0.002,
            max_reguides: 12,
            error_estimate: true,
            verbose: false,
        }
    }
}

impl Settings {
    /// Stop when the scaled KKT residual is at most this (default 1e-10;
    /// allowed 1e-15 ..= 1e-4).
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }
    /// Newton iterations of one Newton run — one mesh level or one
    /// continuation step (default 200). The scene's `[solver]
    /// max_iterations` bounds the whole solve on top of this.
    pub fn max_newton_iterations(&self) -> usize {
        self.max_newton_iterations
    }
    /// Shift the Hessian until the KKT inertia is that of a minimum
    /// (default true). With false: plain Newton with full steps, which may
    /// converge to saddles (used to list stationary points).
    pub fn inertia_correction(&self) -> bool {
        self.inertia_correction
    }
    /// When the direct solve fails, continue from an easier scene (a
    /// smaller volume, a mechanical pre-tension of at least 0.5) to the
    /// requested one (default true).
    pub fn continuation(&self) -> bool {
        self.continuation
    }
    /// Re-guide the drop mesh at convergence until its element lengths vary
    /// by at most this fraction (default 0.002; allowed 1e-6 ..= 0.5).
    pub fn spacing_tolerance(&self) -> f64 {
        self.spacing_tolerance
    }
    /// Drop re-guidings allowed per Newton run (default 12).
    pub fn max_reguides(&self) -> usize {
        self.max_reguides
    }
    /// Estimate the discretization error of every reported number from the
    /// solution on the mesh of half the elements (default true).
    pub fn error_estimate(&self) -> bool {
        self.error_estimate
    }
    /// Print continuation steps on stderr (default false).
    pub fn verbose(&self) -> bool {
        self.verbose
    }

    /// Set the tolerance on the scaled KKT residual (see [`Settings::tolerance`]).
    pub fn with_tolerance(mut self, t: f64) -> Settings {
        self.tolerance = t;
        self
    }
    /// Set the Newton iterations per Newton run (see [`Settings::max_newton_iterations`]).
    pub fn with_max_newton_iterations(mut self, n: usize) -> Settings {
        self.max_newton_iterations = n;
        self
    }
    /// Switch the inertia correction on or off (see [`Settings::inertia_correction`]).
    pub fn with_inertia_correction(mut self, on: bool) -> Settings {
        self.inertia_correction = on;
        self
    }
    /// Switch the continuation fallback on or off (see [`Settings::continuation`]).
    pub fn with_continuation(mut self, on: bool) -> Settings {
        self.continuation = on;
        self
    }
    /// Set the drop-mesh spacing tolerance, a fraction (see [`Settings::spacing_tolerance`]).
    pub fn with_spacing_tolerance(mut self, t: f64) -> Settings {
        self.spacing_tolerance = t;
        self
    }
    /// Set the drop re-guidings per Newton run (see [`Settings::max_reguides`]).
    pub fn with_max_reguides(mut self, n: usize) -> Settings {
        self.max_reguides = n;
        self
    }
    /// Switch the discretization error estimate on or off (see [`Settings::error_estimate`]).
    pub fn with_error_estimate(mut self, on: bool) -> Settings {
        self.error_estimate = on;
        self
    }
    /// Switch printing of continuation steps on or off (see [`Settings::verbose`]).
    pub fn with_verbose(mut self, on: bool) -> Settings {
        self.verbose = on;
        self
    }

    /// Every field in its allowed range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let bad = |field, value, allowed| {
            Err(SettingsError::Invalid {
                field,
                value,
                allowed,
            })
        };
        if !(1e-15..=1e-4).contains(&self.tolerance) {
            return bad("tolerance", self.tolerance, "1e-15 <= tolerance <= 1e-4");
        }
        if self.max_newton_iterations == 0 {
            return bad(
                "max_newton_iterations",
                0.0,
                "at least one Newton iteration per run",
            );
        }
        if !(1e-6..=0.5).contains(&self.spacing_tolerance) {
            return bad(
                "spacing_tolerance",
                self.spacing_tolerance,
                "1e-6 <= spacing_tolerance <= 0.5",
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_refused() {
        assert!(Settings::default().validate().is_ok());
        for s in [
            Settings::default().with_tolerance(0.0),
            Settings::default().with_tolerance(f64::NAN),
            Settings::default().with_max_newton_iterations(0),
            Settings::default().with_spacing_tolerance(2.0),
        ] {
            assert!(s.validate().is_err(), "{s:?}");
        }
    }
}
