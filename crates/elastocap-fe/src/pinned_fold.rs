//! The largest volume a pinned line holds (issue 20): the fold of V along
//! the held branch (A = A_pin, a = a_pin, or a needle's rim), as
//! `continuation.rs` locates it for a free line.
//!
//! Along the branch of held minima, W du - g dp = 0 and dV = g^T du, so
//! dV/dp = s = g^T W^-1 g, the Schur complement of the bordered KKT matrix
//! (W with the pinned row and column the identity's, `newton.rs`). The
//! fold is where s = 0 (W itself lost its positive definiteness at the
//! pressure maximum before it: s < 0 there, rising to 0). Warm held solves
//! in V give samples (V, p, s); between the last two, s is linear in p,
//! and V(p) = V_2 + s_2 x + c x^2 / 2 (x = p - p_2, c = ds/dp) has its
//! maximum V_2 - s_2^2 / (2 c) ahead of them. The walk steps 70 % of the
//! way there (halved where a step finds no held minimum) until the
//! prediction is within 1e-9 of the last state: the discrete fold.
//!
//! Its error: the fold located again on the halved and the quarter
//! layouts; the limit is the Richardson value at order 2,
//! R_h = L_h + (L_h - L_2h) / 3, its estimate |R_h - R_2h| where the three
//! show order 2 ((L_2h - L_4h) / (L_h - L_2h) in [3, 5]: the extrapolated
//! values converge faster, so R_2h's error bounds R_h's), else
//! |L_h - L_2h| / 3 (a free drop's, `solver.rs`).

use elastocap_model::Scene;

use crate::budget::Clock;
use crate::mesh::{Layout, Mesh};
use crate::newton::{bordered_inertia, kkt_point, newton, Cache, Limits};
use crate::problem::Problem;
use crate::settings::Settings;
use crate::solution::{Solution, Status};

/// Newton iterations a step of the walk may take.
const STEP_ITERATIONS: usize = 40;
/// The walk's steps (held solves) at most.
const MAX_STEPS: usize = 120;
/// The growth of V per step before a fold is seen.
const GROWTH: f64 = 1.3;
/// The fraction of the way to the predicted fold a step takes.
const APPROACH: f64 = 0.7;
/// The prediction is the fold once this close (relative) to the last state.
const CLOSE: f64 = 1e-9;

/// One held state of the walk.
#[derive(Debug, Clone, Copy)]
struct Sample {
    v: f64,
    p: f64,
    /// dV/dp = g^T W^-1 g
    s: f64,
}

/// dV/dp at a held state (`None`: W singular there).
fn slope(problem: &Problem, cache: &mut Cache, mesh: &Mesh, u: &[f64], p: f64) -> Option<f64> {
    let k = mesh.layout.pinned_unknown();
    let pt = kkt_point(problem, &cache.pattern, mesh, u, p, Some(k));
    bordered_inertia(&mut cache.ldlt, &cache.pattern, &pt.w, &pt.v.grad)
        .map(|x| x.1)
        .filter(|s| s.is_finite())
}

/// The fold's volume predicted from the last two samples (`None`: none
/// ahead of them).
fn predicted(a: Sample, b: Sample) -> Option<f64> {
    let c = (b.s - a.s) / (b.p - a.p);
    if !(c.is_finite() && c < 0.0) {
        return None;
    }
    // the maximum of V(p) at x = -s_b / c, ahead in the walk's direction
    let x = -b.s / c;
    if x * (b.p - a.p) <= 0.0 {
        return None;
    }
    let top = b.v - b.s * b.s / (2.0 * c);
    (top.is_finite() && top > b.v).then_some(top)
}

/// The discrete fold of the held branch of `scene` on the layout of
/// `mesh`, walked from its held minimum (u, p) at `scene`'s volume.
fn fold_on(
    settings: &Settings,
    clock: &Clock,
    scene: &Scene,
    (mesh, u, p): (Mesh, Vec<f64>, f64),
    pin: f64,
) -> Option<f64> {
    let mut cache = Cache::new(&mesh).ok()?;
    // the held minimum at volume v from (mesh, u, p), with its dV/dp
    let held = |cache: &mut Cache, v: f64, (mesh, u, p): (&Mesh, &[f64], f64)| {
        let problem = Problem::new(&scene.with_volume(v).ok()?);
        let limits = Limits {
            iterations: STEP_ITERATIONS.min(clock.left()),
            deadline: clock.deadline,
        };
        let out = newton(
            settings,
            &problem,
            cache,
            limits,
            Some(pin),
            mesh.clone(),
            u.to_vec(),
            p,
        );
        clock.spend(out.iterations);
        if out.status != Status::Converged || !out.stable {
            return None;
        }
        // (W singular at the pressure maximum: no slope, no prediction)
        let s = slope(&problem, cache, &out.mesh, &out.u, out.p).unwrap_or(f64::NAN);
        Some((out.mesh, out.u, out.p, s))
    };
    // the start, re-solved on this layout
    let v0 = scene.volume();
    let mut state = held(&mut cache, v0, (&mesh, &u, p))?;
    let mut last = Sample {
        v: v0,
        p: state.2,
        s: state.3,
    };
    let mut before: Option<Sample> = None;
    let mut growth = GROWTH.ln();
    let mut fraction = APPROACH;
    for _ in 0..MAX_STEPS {
        if clock.spent() {
            return None;
        }
        let ahead = before.and_then(|b| predicted(b, last));
        if let Some(top) = ahead {
            if top - last.v <= CLOSE * last.v {
                return Some(top);
            }
        }
        let next = match ahead {
            Some(top) => (last.v + fraction * (top - last.v)).min(last.v * growth.exp()),
            None => last.v * growth.exp(),
        };
        if !(next <= elastocap_model::scene::MAX_VOLUME) {
            return None;
        }
        match held(&mut cache, next, (&state.0, &state.1, state.2)) {
            Some(n) => {
                before = Some(last);
                last = Sample {
                    v: next,
                    p: n.2,
                    s: n.3,
                };
                state = n;
                fraction = APPROACH;
            }
            None => {
                // past the fold, or too long a step: a shorter one
                match ahead {
                    Some(top) if top - last.v <= 1e-6 * last.v => return Some(top),
                    Some(_) => fraction *= 0.5,
                    None => growth *= 0.5,
                }
                if growth < 1e-6 || fraction < 1e-4 {
                    return ahead;
                }
            }
        }
    }
    None
}

/// The largest volume the held line of `sol` holds (a converged or at
/// least equilibrium held state before its fold): (V_max, its estimated
/// error), the fold on `sol`'s layout and the coarser ones extrapolated.
/// `None` when either walk meets no fold (or the budget runs out).
pub fn max_volume(settings: &Settings, sol: &Solution) -> Option<(f64, f64)> {
    let pin = sol.state.frozen_contact_reference?;
    sol.state.problem.pin?;
    let scene = sol.scene();
    let clock = Clock::new(scene.budget());
    let fine = fold_on(
        settings,
        &clock,
        scene,
        (sol.state.mesh.clone(), sol.state.u.clone(), sol.state.p),
        pin,
    )?;
    // the fold again on the halved layout, and on the quarter one
    let mut limits = vec![fine];
    let mut from = (sol.state.mesh.clone(), sol.state.u.clone());
    for _ in 0..2 {
        let layout: Layout = from.0.layout.halved();
        if layout == from.0.layout || !layout.is_level() {
            break;
        }
        let (mesh, u) = crate::mesh::prolongate(&from.0, &from.1, layout);
        let Some(l) = fold_on(
            settings,
            &clock,
            scene,
            (mesh.clone(), u.clone(), sol.state.p),
            pin,
        ) else {
            break;
        };
        limits.push(l);
        from = (mesh, u);
    }
    if settings.verbose() {
        log::info!("held line's fold on {} layouts: {limits:?}", limits.len());
    }
    // the locator stops within CLOSE of the discrete fold
    let rounding = (CLOSE + 4.0 * f64::EPSILON) * fine;
    match limits[..] {
        [_] => None,
        [h, h2] => Some((h + (h - h2) / 3.0, (h - h2).abs() / 3.0 + rounding)),
        [h, h2, h4, ..] => {
            let (r1, r2) = (h + (h - h2) / 3.0, h2 + (h2 - h4) / 3.0);
            // order 2 seen (the differences' ratio near 4): the
            // extrapolated values' difference bounds the finer one's error
            let ratio = (h2 - h4) / (h - h2);
            let error = if (3.0..=5.0).contains(&ratio) {
                (r1 - r2).abs()
            } else {
                (h - h2).abs() / 3.0
            };
            Some((r1, error + rounding))
        }
        [] => None,
    }
}
