//! Numerical settings of a shooting solve (not the scene's `[solver]`
//! budget, which `work.rs` enforces).

use elastocap_model::scene::MIN_VOLUME;

use crate::ShootError;

/// Numerical settings of a shooting solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootSettings {
    /// relative tolerance of the Runge–Kutta integrator (default 1e-12)
    pub rtol: f64,
    /// absolute tolerance of the integrator (default 1e-12)
    pub atol: f64,
    /// Newton iterations allowed per solve from a start guess; each
    /// continuation corrector gets at most min(max_newton, 12) (default 40)
    pub max_newton: usize,
    /// Newton stops when the max-norm of the shooting residual is below this (default 1e-12)
    pub newton_tol: f64,
    /// relative forward-difference step of the Jacobian (default 1e-7)
    pub fd_step: f64,
    /// volume at which continuation starts from the zero-gravity closed form (default 2e-3)
    pub start_volume: f64,
    /// continuation steps allowed per stage (default 400)
    pub max_continuation_steps: usize,
}

impl Default for ShootSettings {
    fn default() -> Self {
        ShootSettings {
            rtol: 1e-12,
            atol: 1e-12,
            max_newton: 40,
            newton_tol: 1e-12,
            fd_step: 1e-7,
            start_volume: 2e-3,
            max_continuation_steps: 400,
        }
    }
}

impl ShootSettings {
    /// Refuse settings the solver cannot honour (typed, one line).
    pub fn validate(&self) -> Result<(), ShootError> {
        let check = |field, value: f64, ok: bool, allowed| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(ShootError::InvalidSettings {
                    field,
                    value,
                    allowed,
                })
            }
        };
        let st = self;
        check(
            "rtol",
            st.rtol,
            (1e-15..=1e-3).contains(&st.rtol),
            "1e-15 <= rtol <= 1e-3",
        )?;
        check(
            "atol",
            st.atol,
            (1e-16..=1e-3).contains(&st.atol),
            "1e-16 <= atol <= 1e-3",
        )?;
        check(
            "newton_tol",
            st.newton_tol,
            st.newton_tol > 0.0 && st.newton_tol < 1e-2,
            "0 < newton_tol < 1e-2",
        )?;
        check(
            "fd_step",
            st.fd_step,
            st.fd_step > 0.0 && st.fd_step < 1e-2,
            "0 < fd_step < 1e-2",
        )?;
        check(
            "start_volume",
            st.start_volume,
            (MIN_VOLUME..=1.0).contains(&st.start_volume),
            "1e-12 <= start_volume <= 1 (the model's smallest drop volume)",
        )?;
        check(
            "max_newton",
            st.max_newton as f64,
            st.max_newton >= 1,
            "max_newton >= 1",
        )?;
        check(
            "max_continuation_steps",
            st.max_continuation_steps as f64,
            st.max_continuation_steps >= 2,
            "max_continuation_steps >= 2",
        )
    }
}
