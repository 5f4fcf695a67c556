//! Embedded Runge–Kutta integrator: Dormand–Prince 5(4) (DOPRI5 of Hairer,
//! Nørsett & Wanner, *Solving ODEs I*, §II.4–5) with step-size control, the
//! 4th-order continuous extension (dense output) and event location.
//!
//! The error estimate is the difference of the embedded 5th/4th order
//! solutions; steps advance with the 5th-order one (local extrapolation).
//! An event is located on the dense output and then refined with true RK
//! steps, so the state returned at an event is as accurate as a step end.

/// Error tolerances per component: |err_i| <= atol + rtol |y_i|.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    pub rtol: f64,
    pub atol: f64,
}

/// Why an integration stopped early.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RkError {
    /// The right-hand side or the state became NaN/inf at `s`.
    NonFinite {
        /// the independent variable reached (arc length s; R for a general membrane)
        s: f64,
    },
    /// The step size fell below roundoff at `s` (stiff or singular problem).
    StepTooSmall {
        /// the independent variable reached (arc length s; R for a general membrane)
        s: f64,
    },
    /// More than the allowed number of steps.
    TooManySteps {
        /// the independent variable reached (arc length s; R for a general membrane)
        s: f64,
    },
    /// The caller's guard rejected the state at `s`.
    Aborted {
        /// the independent variable reached (arc length s; R for a general membrane)
        s: f64,
        /// what the guard saw
        reason: Crossing,
    },
    /// The end was reached without the requested event.
    NoEvent {
        /// the independent variable reached (arc length s; R for a general membrane)
        s: f64,
    },
}

impl std::fmt::Display for RkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RkError::NonFinite { s } => write!(f, "the state became non-finite at s = {s:.6}"),
            RkError::StepTooSmall { s } => write!(f, "the step size underflowed at s = {s:.6}"),
            RkError::TooManySteps { s } => write!(f, "too many steps (stopped at s = {s:.6})"),
            RkError::Aborted { s, reason } => write!(f, "{reason} at s = {s:.6}"),
            RkError::NoEvent { s } => write!(f, "the end s = {s:.6} came before the event"),
        }
    }
}

/// End of an integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome<const N: usize> {
    /// where it stopped (the end or the event)
    pub s: f64,
    pub y: [f64; N],
    /// accepted steps
    pub steps: usize,
}

// Butcher tableau of DOPRI5.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// error coefficients b - b*
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// dense output (Shampine's continuous extension, as in DOPRI5's CONTD5)
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// One DOPRI5 step and what the dense output needs.
struct Step<const N: usize> {
    y1: [f64; N],
    err: [f64; N],
    /// continuous-extension coefficients
    rc: [[f64; N]; 5],
    /// derivative at the new point (FSAL)
    k7: [f64; N],
}

fn comb<const N: usize>(y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]) -> [f64; N] {
    let mut out = *y;
    for (i, o) in out.iter_mut().enumerate() {
        let mut acc = 0.0;
        for (c, k) in terms {
            acc += c * k[i];
        }
        *o += h * acc;
    }
    out
}

fn step<const N: usize, F>(f: &F, s: f64, y: &[f64; N], k1: &[f64; N], h: f64) -> Step<N>
where
    F: Fn(f64, &[f64; N]) -> [f64; N],
{
    let k2 = f(s + C2 * h, &comb(y, h, &[(A21, k1)]));
    let k3 = f(s + C3 * h, &comb(y, h, &[(A31, k1), (A32, &k2)]));
    let k4 = f(
        s + C4 * h,
        &comb(y, h, &[(A41, k1), (A42, &k2), (A43, &k3)]),
    );
    let k5 = f(
        s + C5 * h,
        &comb(y, h, &[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)]),
    );
    let k6 = f(
        s + h,
        &comb(
            y,
            h,
            &[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
        ),
    );
    let y1 = comb(
        y,
        h,
        &[(A71, k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)],
    );
    let k7 = f(s + h, &y1);
    let mut err = [0.0; N];
    let mut rc = [[0.0; N]; 5];
    for i in 0..N {
        err[i] = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        let dy = y1[i] - y[i];
        let bspl = h * k1[i] - dy;
        rc[0][i] = y[i];
        rc[1][i] = dy;
        rc[2][i] = bspl;
        rc[3][i] = dy - h * k7[i] - bspl;
        rc[4][i] =
            h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
    }
    Step { y1, err, rc, k7 }
}

/// Dense output at fraction `t` in [0, 1] of a step.
fn dense<const N: usize>(rc: &[[f64; N]; 5], t: f64) -> [f64; N] {
    let t1 = 1.0 - t;
    let mut y = [0.0; N];
    for (i, yi) in y.iter_mut().enumerate() {
        *yi = rc[0][i] + t * (rc[1][i] + t1 * (rc[2][i] + t * (rc[3][i] + t1 * rc[4][i])));
    }
    y
}

fn error_norm<const N: usize>(
    err: &[f64; N],
    y0: &[f64; N],
    y1: &[f64; N],
    tol: &Tolerance,
) -> f64 {
    let mut sum = 0.0;
    for i in 0..N {
        let sc = tol.atol + tol.rtol * y0[i].abs().max(y1[i].abs());
        sum += (err[i] / sc).powi(2);
    }
    (sum / N as f64).sqrt()
}

fn finite<const N: usize>(y: &[f64; N]) -> bool {
    y.iter().all(|v| v.is_finite())
}

/// Event function g(s, y); the integration stops at its first sign change.
pub type EventFn<'a, const N: usize> = &'a dyn Fn(f64, &[f64; N]) -> f64;
/// What a guard saw: a meridian left the strip 0 < r < 1, or curled up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crossing {
    /// the curve crossed the axis r = 0
    Axis,
    /// the curve crossed the clamp radius r = 1
    ClampRadius,
    /// the tangent angle passed 2 pi: the curve curls up
    Curl,
    /// the curve went beyond any drop's size (r > 1000)
    Far,
}

impl std::fmt::Display for Crossing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Crossing::Axis => "the meridian crossed the axis",
            Crossing::ClampRadius => "the meridian crossed the clamp radius r = 1",
            Crossing::Curl => "the meridian curled up (tangent angle past 2 pi)",
            Crossing::Far => "the meridian went beyond r = 1000",
        })
    }
}

/// Guard: a reason to abort, checked at every accepted step.
pub type GuardFn<'a, const N: usize> = &'a dyn Fn(&[f64; N]) -> Option<Crossing>;

/// What the integration watches besides the end point.
pub struct Watch<'a, const N: usize> {
    /// Stop at the first sign change of g(s, y) (from its sign at the start).
    pub event: Option<EventFn<'a, N>>,
    /// Abort when this returns a reason (checked at every accepted step).
    pub guard: Option<GuardFn<'a, N>>,
    pub max_steps: usize,
}

impl<const N: usize> Default for Watch<'_, N> {
    fn default() -> Self {
        Watch {
            event: None,
            guard: None,
            max_steps: 100_000,
        }
    }
}

/// Integrate y' = f(s, y) from (s0, y0) towards s_end (> s0) adaptively.
/// With an event, stops at its first root and fails with `NoEvent` when
/// s_end is reached first.
pub fn integrate<const N: usize, F>(
    f: &F,
    s0: f64,
    y0: [f64; N],
    s_end: f64,
    tol: &Tolerance,
    watch: &Watch<'_, N>,
) -> Result<Outcome<N>, RkError>
where
    F: Fn(f64, &[f64; N]) -> [f64; N],
{
    let span = s_end - s0;
    if !(span > 0.0) || !finite(&y0) {
        return Err(RkError::NonFinite { s: s0 });
    }
    let mut s = s0;
    let mut y = y0;
    let mut k1 = f(s, &y);
    if !finite(&k1) {
        return Err(RkError::NonFinite { s });
    }
    let g0 = watch.event.map(|g| g(s, &y));
    let mut g_prev = g0.unwrap_or(0.0);
    // first step: small, adaptivity grows it quickly
    let mut h = span * 1e-3;
    let mut steps = 0usize;
    let mut rejected_in_row = 0usize;
    loop {
        if steps >= watch.max_steps {
            return Err(RkError::TooManySteps { s });
        }
        let last = s + h >= s_end;
        if last {
            h = s_end - s;
        }
        if h <= 1e-15 * s.abs().max(span) {
            return Err(RkError::StepTooSmall { s });
        }
        let st = step(f, s, &y, &k1, h);
        let en = if finite(&st.y1) && finite(&st.k7) {
            error_norm(&st.err, &y, &st.y1, tol)
        } else {
            f64::INFINITY
        };
        if !(en <= 1.0) {
            rejected_in_row += 1;
            if rejected_in_row > 60 {
                return Err(RkError::NonFinite { s });
            }
            let fac = if en.is_finite() {
                (0.9 * en.powf(-0.2)).clamp(0.1, 0.9)
            } else {
                0.25
            };
            h *= fac;
            continue;
        }
        rejected_in_row = 0;
        steps += 1;
        // event on this step?
        if let Some(g) = watch.event {
            let g1 = g(s + h, &st.y1);
            if (g_prev < 0.0 && g1 >= 0.0) || (g_prev > 0.0 && g1 <= 0.0) {
                let (s_ev, y_ev) = locate(f, g, s, &y, &k1, h, &st.rc, g_prev, g1);
                return Ok(Outcome {
                    s: s_ev,
                    y: y_ev,
                    steps,
                });
            }
            g_prev = g1;
        }
        if let Some(guard) = watch.guard {
            if let Some(reason) = guard(&st.y1) {
                return Err(RkError::Aborted { s: s + h, reason });
            }
        }
        s = if last { s_end } else { s + h };
        y = st.y1;
        k1 = st.k7;
        if last {
            return if watch.event.is_some() {
                Err(RkError::NoEvent { s })
            } else {
                Ok(Outcome { s, y, steps })
            };
        }
        let fac = (0.9 * en.max(1e-10).powf(-0.2)).clamp(0.2, 5.0);
        h *= fac;
    }
}

/// Root of g on a step: Illinois regula falsi on the dense output, then a
/// few secant corrections with true RK steps of the found length.
#[allow(clippy::too_many_arguments)]
fn locate<const N: usize, F>(
    f: &F,
    g: &dyn Fn(f64, &[f64; N]) -> f64,
    s: f64,
    y: &[f64; N],
    k1: &[f64; N],
    h: f64,
    rc: &[[f64; N]; 5],
    g0: f64,
    g1: f64,
) -> (f64, [f64; N])
where
    F: Fn(f64, &[f64; N]) -> [f64; N],
{
    let (mut ta, mut tb, mut ga, mut gb) = (0.0, 1.0, g0, g1);
    let mut side = 0i32;
    let mut t = 1.0;
    for _ in 0..200 {
        t = (ta * gb - tb * ga) / (gb - ga);
        if !(t > ta && t < tb) {
            t = 0.5 * (ta + tb);
        }
        let gt = g(s + t * h, &dense(rc, t));
        if gt == 0.0 || (tb - ta) < 1e-16 {
            break;
        }
        if (gt < 0.0) == (ga < 0.0) {
            ta = t;
            ga = gt;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        } else {
            tb = t;
            gb = gt;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        }
        if (tb - ta) < 1e-15 {
            break;
        }
    }
    // refine with true steps: secant on phi(hh) = g(s + hh, RK step of length hh)
    let mut h1 = t * h;
    let mut y1 = step(f, s, y, k1, h1).y1;
    let mut p1 = g(s + h1, &y1);
    let dt = 1e-6;
    let tt = (t - dt).max(0.0);
    let slope = (g(s + t * h, &dense(rc, t)) - g(s + tt * h, &dense(rc, tt))) / ((t - tt) * h);
    if slope.is_finite() && slope != 0.0 && h1 > 0.0 {
        for _ in 0..3 {
            if p1 == 0.0 {
                break;
            }
            let h2 = h1 - p1 / slope;
            if !(h2 > 0.0 && h2 <= 1.5 * h) {
                break;
            }
            let y2 = step(f, s, y, k1, h2).y1;
            let p2 = g(s + h2, &y2);
            if !(p2.abs() < p1.abs()) || !finite(&y2) {
                break;
            }
            h1 = h2;
            y1 = y2;
            p1 = p2;
        }
    }
    (s + h1, y1)
}

#[cfg(test)]
/// n equal DOPRI5 steps from s0 to s_end (for order checks).
pub fn fixed_steps<const N: usize, F>(
    f: &F,
    s0: f64,
    y0: [f64; N],
    s_end: f64,
    n: usize,
) -> [f64; N]
where
    F: Fn(f64, &[f64; N]) -> [f64; N],
{
    let h = (s_end - s0) / n as f64;
    let mut y = y0;
    let mut k1 = f(s0, &y);
    for i in 0..n {
        let st = step(f, s0 + i as f64 * h, &y, &k1, h);
        y = st.y1;
        k1 = st.k7;
    }
    y
}

#[cfg(test)]
/// Dense output at fraction `t` of one step of length h from (s0, y0) (for tests).
pub fn dense_in_step<const N: usize, F>(f: &F, s0: f64, y0: [f64; N], h: f64, t: f64) -> [f64; N]
where
    F: Fn(f64, &[f64; N]) -> [f64; N],
{
    let k1 = f(s0, &y0);
    dense(&step(f, s0, &y0, &k1, h).rc, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIGHT: Tolerance = Tolerance {
        rtol: 1e-12,
        atol: 1e-12,
    };

    /// A circle of curvature k in arc length: r = sin(ks)/k, z = (1 - cos ks)/k.
    fn circle(k: f64) -> impl Fn(f64, &[f64; 3]) -> [f64; 3] {
        move |_s, y: &[f64; 3]| [y[2].cos(), y[2].sin(), k]
    }

    #[test]
    fn constant_curvature_integrates_to_a_circle() {
        for k in [0.7, 2.0, -3.0] {
            let f = circle(k);
            let s_end = 5.0;
            let out = integrate(&f, 0.0, [0.0; 3], s_end, &TIGHT, &Watch::default()).unwrap();
            let r = (k * s_end).sin() / k;
            let z = (1.0 - (k * s_end).cos()) / k;
            assert!((out.y[0] - r).abs() < 1e-11, "r err {}", out.y[0] - r);
            assert!((out.y[1] - z).abs() < 1e-11, "z err {}", out.y[1] - z);
            assert!((out.y[2] - k * s_end).abs() < 1e-11);
        }
    }

    #[test]
    fn fifth_order_convergence() {
        // y' = y cos s, y = exp(sin s)
        let f = |s: f64, y: &[f64; 1]| [y[0] * s.cos()];
        let exact = (2f64.sin()).exp();
        let e1 = (fixed_steps(&f, 0.0, [1.0], 2.0, 20)[0] - exact).abs();
        let e2 = (fixed_steps(&f, 0.0, [1.0], 2.0, 40)[0] - exact).abs();
        let order = (e1 / e2).log2();
        assert!(order > 4.7 && order < 5.6, "order {order}");
    }

    #[test]
    fn dense_output_is_fourth_order() {
        let f = |s: f64, y: &[f64; 1]| [y[0] * s.cos()];
        let err = |h: f64| {
            let y = dense_in_step(&f, 0.3, [0.3f64.sin().exp()], h, 0.4);
            (y[0] - (0.3 + 0.4 * h).sin().exp()).abs()
        };
        // local error of a 4th-order interpolant is O(h^5)
        let order = (err(0.2) / err(0.1)).log2();
        assert!(order > 4.5, "dense local order {order}");
    }

    #[test]
    fn event_is_located_precisely() {
        // circle of curvature 1: r = sin s reaches 0.6 at s = asin 0.6
        let f = circle(1.0);
        let g = |_s: f64, y: &[f64; 3]| y[0] - 0.6;
        let watch = Watch {
            event: Some(&g),
            ..Watch::default()
        };
        let out = integrate(&f, 0.0, [0.0; 3], 3.0, &TIGHT, &watch).unwrap();
        assert!((out.s - 0.6f64.asin()).abs() < 1e-12, "{}", out.s);
        assert!((out.y[0] - 0.6).abs() < 1e-13);
    }

    #[test]
    fn missing_event_and_guard_are_errors() {
        let f = circle(1.0);
        let g = |_s: f64, y: &[f64; 3]| y[0] - 2.0;
        let watch = Watch {
            event: Some(&g),
            ..Watch::default()
        };
        assert!(matches!(
            integrate(&f, 0.0, [0.0; 3], 3.0, &TIGHT, &watch),
            Err(RkError::NoEvent { .. })
        ));
        let guard = |y: &[f64; 3]| (y[2] > 1.0).then_some(Crossing::Axis);
        let watch = Watch {
            guard: Some(&guard),
            ..Watch::default()
        };
        assert!(matches!(
            integrate(&f, 0.0, [0.0; 3], 3.0, &TIGHT, &watch),
            Err(RkError::Aborted { .. })
        ));
    }
}
