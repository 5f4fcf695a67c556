//! Continuation in volume and pre-tension, and the fold of a branch in V.
//!
//! When the direct solve from the cap fails, the solver starts from an
//! easier scene and walks to the requested one with warm starts on one mesh
//! (docs/theory.md §7). A path that stalls while dV/dp -> 0 has met a fold:
//! past the branch's maximum volume no equilibrium connected to small drops
//! exists.

use std::time::Instant;

use elastocap_model::Scene;

use crate::newton::{Solution, SolveError, Solver, Status};

/// How a solve got there when the direct solve failed.
#[derive(Debug, Clone, PartialEq)]
pub struct Continuation {
    /// the easier scene the path started from
    pub from_volume: f64,
    pub from_pretension: f64,
    /// the scene the path reached (the requested one unless stalled)
    pub reached_volume: f64,
    pub reached_pretension: f64,
    pub target_volume: f64,
    pub target_pretension: f64,
    /// accepted continuation steps
    pub steps: usize,
    /// when stalled with dV/dp -> 0 along the path (a fold): the maximum
    /// volume of the branch, from a quadratic fit V(p) through the last
    /// accepted states
    pub fold_volume: Option<f64>,
    pub pendent: bool,
}

impl Continuation {
    /// One line for the output.
    pub fn describe(&self) -> String {
        if let Some(vmax) = self.fold_volume {
            return format!(
                "no equilibrium found beyond V = {:.6} (T0 = {:.6}) on the branch from V = {:.6}: the branch turns back at its maximum volume V_max ~ {:.6} (dp/dV -> -inf, a fold), so the requested V = {} has no equilibrium connected to smaller drops{}",
                self.reached_volume,
                self.reached_pretension,
                self.from_volume,
                vmax,
                self.target_volume,
                if self.pendent {
                    " (a pendent drop past its maximum volume detaches)"
                } else {
                    " (the drop sinks further into its pouch than any axisymmetric equilibrium allows)"
                }
            );
        }
        format!(
            "continued from V = {:.6}, T0 = {:.6} to V = {:.6}, T0 = {:.6} in {} steps (target V = {}, T0 = {})",
            self.from_volume,
            self.from_pretension,
            self.reached_volume,
            self.reached_pretension,
            self.steps,
            self.target_volume,
            self.target_pretension
        )
    }
}

impl Solver {
    /// Continuation in volume and pre-tension: solve an easier scene (the
    /// volume halved until the direct solve converges, a mechanical
    /// pre-tension of at least 0.5), then walk geometrically to the requested
    /// (V, T0) with warm starts on one mesh (one symbolic factorization),
    /// adapting the step; every accepted state is a converged, stable minimum.
    pub(crate) fn continue_to(
        &mut self,
        scene: &Scene,
        failed: Solution,
        t0: Instant,
    ) -> Result<Solution, SolveError> {
        let gsv = scene.gamma_sv();
        let t0m = scene.mechanical_pretension();
        let t0m_start = t0m.max(0.5);
        let mut easy = scene.clone();
        easy.pretension = t0m_start + 2.0 * gsv;
        let mut start = None;
        let mut factor = 1.0;
        for _ in 0..12 {
            if t0.elapsed() > self.settings.time_limit {
                break;
            }
            let sol = self.solve_direct(&easy, None)?;
            if sol.converged() && sol.stable {
                start = Some(sol);
                break;
            }
            factor *= 0.5;
            easy.volume = scene.volume * factor;
        }
        let Some(mut prev) = start else {
            return Ok(failed);
        };
        let (v0, v1) = (easy.volume, scene.volume);
        let (p0, p1) = (t0m_start, t0m);
        let at = |t: f64| {
            let mut s = scene.clone();
            s.volume = v0.powf(1.0 - t) * v1.powf(t);
            s.pretension = p0.powf(1.0 - t) * p1.powf(t) + 2.0 * gsv;
            if t >= 1.0 {
                s.volume = v1;
                s.pretension = scene.pretension;
            }
            s
        };
        let (mut t, mut dt, mut steps) = (0.0f64, 0.25f64, 0usize);
        let mut iterations = prev.iterations;
        let mut stalled = false;
        let mut path: Vec<(f64, f64)> = vec![(prev.p, prev.scene.volume)];
        // a warm-started step that needs many iterations is a failed step
        let max_iterations = self.settings.max_iterations;
        self.settings.max_iterations = max_iterations.min(30);
        while t < 1.0 {
            if t0.elapsed() > self.settings.time_limit {
                prev.status = Status::TimeLimit;
                stalled = true;
                break;
            }
            let t_new = (t + dt).min(1.0);
            let target = at(t_new);
            let sol = self.solve_direct(&target, Some(&prev))?;
            if self.settings.verbose {
                eprintln!(
                    "continuation t = {t_new:.5} V = {:.6} T0 = {:.6}: {:?} after {} its, residual {:.2e}, stable {}, p = {:.10}",
                    target.volume, target.pretension, sol.status, sol.iterations, sol.kkt_residual, sol.stable, sol.p
                );
            }
            iterations += sol.iterations;
            if sol.converged() && sol.stable {
                prev = sol;
                path.push((prev.p, prev.scene.volume));
                t = t_new;
                steps += 1;
                dt = (dt * 1.5).min(0.5);
            } else {
                dt *= 0.5;
                if dt < 2e-3 {
                    stalled = true;
                    prev.status = Status::ContinuationStalled;
                    break;
                }
            }
        }
        self.settings.max_iterations = max_iterations;
        prev.iterations = iterations;
        let fold_volume = if stalled { fold_estimate(&path) } else { None };
        prev.continuation = Some(Continuation {
            from_volume: v0,
            from_pretension: p0 + 2.0 * gsv,
            reached_volume: prev.scene.volume,
            reached_pretension: prev.scene.pretension,
            target_volume: scene.volume,
            target_pretension: scene.pretension,
            steps,
            fold_volume,
            pendent: scene.kind == elastocap_model::Kind::Pendent,
        });
        if !stalled {
            prev.scene = scene.clone();
        }
        Ok(prev)
    }
}

/// Maximum of V(p) from the last three accepted (p, V) states when the path
/// approaches a fold (|dV/dp| shrinking to a small fraction of its earlier
/// value); None otherwise.
fn fold_estimate(path: &[(f64, f64)]) -> Option<f64> {
    if path.len() < 4 {
        return None;
    }
    let n = path.len();
    let slope = |i: usize| (path[i + 1].1 - path[i].1) / (path[i + 1].0 - path[i].0);
    let (s_early, s_late) = (slope(n - 4).abs(), slope(n - 2).abs());
    if s_late.is_nan() || s_late >= 0.5 * s_early {
        return None;
    }
    // quadratic through the last three points, V = c0 + c1 p + c2 p^2
    let [(x0, y0), (x1, y1), (x2, y2)] = [path[n - 3], path[n - 2], path[n - 1]];
    let d01 = (y1 - y0) / (x1 - x0);
    let d12 = (y2 - y1) / (x2 - x1);
    let c2 = (d12 - d01) / (x2 - x0);
    let c1 = d01 - c2 * (x0 + x1);
    let c0 = y0 - c1 * x0 - c2 * x0 * x0;
    if c2 >= 0.0 {
        return None;
    }
    let p_star = -c1 / (2.0 * c2);
    let v = c0 + c1 * p_star + c2 * p_star * p_star;
    (v.is_finite() && v >= y2).then_some(v)
}
