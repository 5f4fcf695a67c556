//! What would separate parameters the data cannot tell apart: advice for
//! an unidentifiable set-up derived from the sensitivities, not a fixed
//! list. Each candidate addition is one more row block of the Jacobian —
//!
//! * a quantity of the report (theta_d, theta_wm, theta_dm, the contact
//!   radius, the apex height) that an experiment does not measure yet:
//!   its row from the sensitivities already at hand;
//! * a second drop like an experiment's but at another condition — a
//!   mechanical pre-tension T0 - 2 gamma_sv of 0.1, 0.5, 2 or 20 (those
//!   not within a factor 2 of an experiment's), a quarter or four times
//!   the volume, the other kind (sessile/pendent) — measuring what that
//!   experiment measures: one forward solve and its sensitivities (an
//!   unknown that is the experiment's own, such as its volume, is a new
//!   unknown of the new drop) —
//!
//! with the sd the file gives the same (or a like) quantity. The augmented
//! range-scaled Jacobian is judged by the identifiability rule itself
//! ([`crate::identifiability::judge`]); the additions that pass are named,
//! best first (smallest standard error of the worst combination).

use elastocap_fe::Solver;
use elastocap_model::{Kind, Parameter, Scene};
use nalgebra::DMatrix;

use crate::identifiability::{judge, MAX_WEAK_STD, MIN_SINGULAR_RATIO};
use crate::measured::Observable;
use crate::residuals::{settings, Model, RowKind, State};

/// The report quantities a candidate measurement can add.
const CANDIDATES: [Observable; 5] = [
    Observable::ThetaD,
    Observable::ThetaWm,
    Observable::ThetaDm,
    Observable::ContactRadius,
    Observable::ApexHeight,
];

/// Mechanical pre-tensions T0 - 2 gamma_sv of a candidate second drop
/// (by the liquid's tension: slack to stiff).
const PRETENSIONS_M: [f64; 4] = [0.1, 0.5, 2.0, 20.0];

/// sd of an added angle (degrees) and length (by r0) when the file
/// measures nothing alike.
const DEFAULT_SD_ANGLE: f64 = 0.1;
const DEFAULT_SD_LENGTH: f64 = 0.002;

/// Advice shown at most.
const SHOWN: usize = 3;

/// One candidate addition and how well the augmented set-up determines
/// the worst combination.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// "measure theta_dm_deg in experiment 1 (sd 0.05)"
    pub what: String,
    /// the worst combination's standard error, in range units
    pub std_error: f64,
    /// the smallest over the largest singular value of the augmented scaled Jacobian
    pub singular_ratio: f64,
}

impl Candidate {
    /// Does this addition determine every combination well enough?
    pub fn separates(&self) -> bool {
        self.std_error <= MAX_WEAK_STD && self.singular_ratio >= MIN_SINGULAR_RATIO
    }
}

fn angle(o: Observable) -> bool {
    matches!(
        o,
        Observable::ThetaD | Observable::ThetaWm | Observable::ThetaDm
    )
}

/// The sd an added measurement of `o` gets: the smallest the file gives
/// `o`, else the smallest of a like quantity (angle or length), else a default.
fn sd_for(model: &Model, o: Observable) -> f64 {
    let sds = |f: &dyn Fn(Observable) -> bool| {
        model
            .rows
            .iter()
            .filter_map(|r| match r.kind {
                RowKind::Quantity(q) if f(q) => Some(r.sd),
                _ => None,
            })
            .fold(f64::INFINITY, f64::min)
    };
    let same = sds(&|q| q == o);
    if same.is_finite() {
        return same;
    }
    let like = sds(&|q| angle(q) == angle(o));
    if like.is_finite() {
        like
    } else if angle(o) {
        DEFAULT_SD_ANGLE
    } else {
        DEFAULT_SD_LENGTH
    }
}

/// d q / d x_k of experiment `e` at `state`, for every unknown (0 for
/// those that do not set e's scene); `None` when a sensitivity fails.
fn sensitivities(
    solver: &mut Solver,
    unknowns: &[crate::free::Unknown],
    sol: &elastocap_fe::Solution,
    e: usize,
) -> Option<Vec<Option<elastocap_fe::sensitivity::Sensitivity>>> {
    unknowns
        .iter()
        .map(|u| {
            if u.affects(e) {
                solver.sensitivity(sol, u.parameter).ok().map(Some)
            } else {
                Some(None)
            }
        })
        .collect()
}

/// The judged set-up: `j` (normalized residual rows) with `extra` rows,
/// its columns `cols` plus `new_cols` (appended, with their ranges).
fn judged(
    j: &DMatrix<f64>,
    cols: &[usize],
    ranges: &[f64],
    extra: &[Vec<f64>],
    new_ranges: &[f64],
) -> (f64, f64) {
    let n = j.ncols();
    let m = j.nrows();
    let total = n + new_ranges.len();
    let mut a = DMatrix::zeros(m + extra.len(), total);
    for i in 0..m {
        for k in 0..n {
            a[(i, k)] = j[(i, k)];
        }
    }
    for (i, row) in extra.iter().enumerate() {
        for (k, &v) in row.iter().enumerate() {
            a[(m + i, k)] = v;
        }
    }
    let mut all_cols = cols.to_vec();
    all_cols.extend(n..total);
    let mut all_ranges = ranges.to_vec();
    all_ranges.extend_from_slice(new_ranges);
    judge(&a, &all_cols, &all_ranges)
}

/// The conditions of a candidate second drop like experiment `e`'s scene
/// at `x`, each with its description.
fn conditions(model: &Model, x: &[f64], e: usize) -> Vec<(Scene, String)> {
    let Ok(scene) = model.setup.scene_at(x, e) else {
        return Vec::new();
    };
    let free = |p: Parameter| {
        model
            .setup
            .unknowns
            .iter()
            .any(|u| u.parameter == p && u.affects(e))
    };
    let mut out = Vec::new();
    if scene.membrane().is_some() && !free(Parameter::Pretension) {
        let two_gsv = 2.0 * scene.gamma_sv();
        let existing: Vec<f64> = (0..model.setup.scenes.len())
            .filter_map(|k| model.setup.scene_at(x, k).ok())
            .filter(|s| s.membrane().is_some())
            .map(|s| s.mechanical_pretension())
            .collect();
        for t0m in PRETENSIONS_M {
            if existing.iter().any(|&t| t0m / t < 2.0 && t / t0m < 2.0) {
                continue;
            }
            let t0 = t0m + two_gsv;
            if let Ok(s) = scene.with(Parameter::Pretension, t0) {
                out.push((
                    s,
                    format!(
                        "a second drop like experiment {}'s at membrane.pretension = {} (T0 - 2 \
                         gamma_sv = {t0m})",
                        e + 1,
                        elastocap_model::error::Num(t0)
                    ),
                ));
            }
        }
    }
    if !free(Parameter::Volume) {
        for f in [0.25, 4.0] {
            let v = scene.volume() * f;
            if let Ok(s) = scene.with(Parameter::Volume, v) {
                out.push((
                    s,
                    format!(
                        "a second drop like experiment {}'s of drop.volume = {} ({f} times)",
                        e + 1,
                        elastocap_model::error::Num(v)
                    ),
                ));
            }
        }
    }
    if scene.omega2().is_some() {
        let other = match scene.kind() {
            Kind::Sessile => Kind::Pendent,
            Kind::Pendent => Kind::Sessile,
        };
        out.push((
            scene.with_kind(other),
            format!(
                "experiment {}'s drop also {} (the membrane turned over)",
                e + 1,
                other.name()
            ),
        ));
    }
    out
}

/// Every candidate addition, judged (may solve: the candidate drops).
pub fn candidates(
    model: &mut Model,
    state: &State,
    j: &DMatrix<f64>,
    cols: &[usize],
) -> Vec<Candidate> {
    let ranges = model.setup.ranges(&state.x);
    let n = model.setup.unknowns.len();
    let mut out = Vec::new();
    let experiments = model.setup.scenes.len();
    for e in 0..experiments {
        let Some(sens) = sensitivities(
            &mut model.solvers[e],
            &model.setup.unknowns,
            &state.solutions[e],
            e,
        ) else {
            continue;
        };
        let measured: Vec<Observable> = model
            .rows
            .iter()
            .filter(|r| r.experiment == e)
            .filter_map(|r| match r.kind {
                RowKind::Quantity(o) => Some(o),
                _ => None,
            })
            .collect();
        // one more quantity of this experiment
        for o in CANDIDATES {
            let q = o.quantity().expect("a report quantity");
            if measured.contains(&o) || !state.reports[e].quantity(q).is_some_and(f64::is_finite) {
                continue;
            }
            let sd = sd_for(model, o);
            let row: Vec<f64> = sens
                .iter()
                .map(|s| s.as_ref().map_or(0.0, |s| s.of(q) / sd))
                .collect();
            if row.iter().any(|v| !v.is_finite()) {
                continue;
            }
            let (std_error, singular_ratio) = judged(j, cols, &ranges, &[row], &[]);
            out.push(Candidate {
                what: format!(
                    "measure {} in experiment {} (sd {})",
                    o.key(),
                    e + 1,
                    elastocap_model::error::Num(sd)
                ),
                std_error,
                singular_ratio,
            });
        }
        // a second drop at another condition, measuring the same quantities
        let observed: Vec<Observable> = if measured.is_empty() {
            vec![Observable::ThetaD, Observable::ContactRadius]
        } else {
            measured
                .iter()
                .copied()
                .filter(|o| o.quantity().is_some())
                .collect()
        };
        let mut solver = Solver::new(settings()).expect("valid settings");
        for (scene, what) in conditions(model, &state.x, e) {
            model.solves += 1;
            let Ok(sol) = solver.solve(&scene) else {
                continue;
            };
            if !sol.converged() {
                continue;
            }
            let rep = elastocap_fe::report::report(&sol);
            let Some(s2) = sensitivities(&mut solver, &model.setup.unknowns, &sol, e) else {
                continue;
            };
            // the experiment's own unknowns are the new drop's own too: new columns
            let own: Vec<usize> = (0..n)
                .filter(|&k| model.setup.unknowns[k].experiment == Some(e))
                .collect();
            let mut rows = Vec::new();
            for o in &observed {
                let q = o.quantity().expect("a report quantity");
                if !rep.quantity(q).is_some_and(f64::is_finite) {
                    continue;
                }
                let sd = sd_for(model, *o);
                let mut row = vec![0.0; n + own.len()];
                for k in 0..n {
                    let d = s2[k].as_ref().map_or(0.0, |s| s.of(q) / sd);
                    match own.iter().position(|&c| c == k) {
                        Some(i) => row[n + i] = d,
                        None => row[k] = d,
                    }
                }
                rows.push(row);
            }
            if rows.is_empty() || rows.iter().flatten().any(|v| !v.is_finite()) {
                continue;
            }
            let new_ranges: Vec<f64> = own.iter().map(|&k| ranges[k]).collect();
            let (std_error, singular_ratio) = judged(j, cols, &ranges, &rows, &new_ranges);
            out.push(Candidate {
                what,
                std_error,
                singular_ratio,
            });
        }
    }
    out.sort_by(|a, b| a.std_error.total_cmp(&b.std_error));
    out
}

/// The advice in one clause: the additions that separate the parameters,
/// best first, or that none of those tried does.
pub fn advice(candidates: &[Candidate]) -> String {
    let good: Vec<&Candidate> = candidates.iter().filter(|c| c.separates()).collect();
    if good.is_empty() {
        return match candidates.first() {
            Some(best) => format!(
                "no single addition tried separates them (another measured quantity of an \
                 experiment, a second drop at another pre-tension, volume or kind); the best, \
                 {}, leaves the combination's standard error at {:.3e} range units; fix one of \
                 the parameters (remove it from [free]) or measure a profile",
                best.what, best.std_error
            ),
            None => "fix one of the parameters (remove it from [free])".into(),
        };
    }
    let listed: Vec<String> = good
        .iter()
        .take(SHOWN)
        .map(|c| format!("{} (std error {:.2e})", c.what, c.std_error))
        .collect();
    format!(
        "what would separate them, from the sensitivities at these values (each addition \
         alone: a second drop measures what its experiment measures, with the file's sd; the \
         worst combination's standard error then, in range units): {}; or fix one of the \
         parameters (remove it from [free])",
        listed.join("; ")
    )
}
