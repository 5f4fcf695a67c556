//! The arclength corrector of the FE: Newton on the KKT system of
//! min H_T at V = V0(lambda), extended by the parameter lambda and one
//! equation, the path follower's hyperplane in the branch's coordinates.
//!
//! Unknowns (u, p, lambda). Linearized:
//!   W du - g dp + F_l dlambda = -R_u,   R_u = grad E - p g,
//!   g^T du      - V0' dlambda = -R_p,   R_p = V - V0(lambda),
//!   a^T du + a_p dp + a_l dlambda = -R_s (the plane),
//! solved by block elimination with one sparse LDL^T of W (the branch may
//! be unstable there: no inertia shift, plain Newton from the predictor).
//! F_l = d R_u / d lambda and V0' by central differences in lambda (the
//! energy is linear in every scene parameter but the Young angle).

use elastocap_model::Scene;
use elastocap_path::Plane;

use crate::coords::BranchCoords;
use crate::mesh::Mesh;
use crate::mesh_quality::valid;
use crate::newton::{bordered_inertia, kkt_point, Cache};
use crate::problem::Problem;

/// A corrector result: the state, lambda, the problem there and the
/// Newton iterations used.
pub(crate) struct OnPlane {
    pub u: Vec<f64>,
    pub p: f64,
    pub lambda: f64,
    pub problem: Problem,
    pub iterations: usize,
}

/// Why the corrector failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum PlaneFailure {
    Scene,
    Singular,
    NoDecrease,
    Iterations,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Solve on `plane` from (u, p, lambda).
#[allow(clippy::too_many_arguments)]
pub(crate) fn correct(
    cache: &mut Cache,
    scene_at: &dyn Fn(f64) -> Option<Scene>,
    coords: &BranchCoords,
    mesh: &Mesh,
    plane: &Plane,
    mut u: Vec<f64>,
    mut p: f64,
    mut lambda: f64,
    tolerance: f64,
    max_iterations: usize,
) -> Result<OnPlane, PlaneFailure> {
    let problem_at = |l: f64| scene_at(l).map(|s| Problem::new(&s));
    let plane_residual = |u: &[f64], p: f64, l: f64| plane.distance(&coords.of(mesh, u, p), l);
    // the plane's gradient in (u, p) is constant: coordinates are affine in them
    let (a_u, a_p) = coords.plane_gradient(mesh, &plane.normal);
    let a_l = plane.normal_lambda / plane.lambda_scale;
    let mut problem = problem_at(lambda).ok_or(PlaneFailure::Scene)?;
    let mut best = f64::INFINITY;
    for it in 0..=max_iterations {
        let pt = kkt_point(&problem, &cache.pattern, mesh, &u, p, None);
        let rs = plane_residual(&u, p, lambda);
        let res = pt.residual.max(rs.abs());
        if pt.residual <= tolerance && rs.abs() <= 1e-12 {
            return Ok(OnPlane {
                u,
                p,
                lambda,
                problem,
                iterations: it,
            });
        }

        if it == max_iterations {
            return Err(PlaneFailure::Iterations);
        }
        best = best.min(res);
        // d R / d lambda by central differences
        let eps = 1e-6 * lambda.abs().max(1.0);
        let (pp, pm) = (
            problem_at(lambda + eps).ok_or(PlaneFailure::Scene)?,
            problem_at(lambda - eps).ok_or(PlaneFailure::Scene)?,
        );
        let (hp, hm) = (
            kkt_point(&pp, &cache.pattern, mesh, &u, p, None),
            kkt_point(&pm, &cache.pattern, mesh, &u, p, None),
        );
        let f_l: Vec<f64> = hp
            .grad_l
            .iter()
            .zip(&hm.grad_l)
            .map(|(a, b)| (a - b) / (2.0 * eps))
            .collect();
        let v0_l = (pp.target_volume - pm.target_volume) / (2.0 * eps);
        let r_p = pt.v.value - problem.target_volume;
        // block elimination with W
        let Some((x1, s, _)) = bordered_inertia(&mut cache.ldlt, &cache.pattern, &pt.w, &pt.v.grad)
        else {
            return Err(PlaneFailure::Singular);
        };

        let mut x0: Vec<f64> = pt.grad_l.iter().map(|g| -g).collect();
        cache.ldlt.solve(&mut x0);
        let mut x2: Vec<f64> = f_l.iter().map(|g| -g).collect();
        cache.ldlt.solve(&mut x2);
        let g = &pt.v.grad;
        // [ g.x1        g.x2 - V0'      ] [dp]   [ -R_p - g.x0 ]
        // [ a.x1 + a_p  a.x2 + a_l      ] [dl] = [ -R_s - a.x0 ]
        let (m11, m12) = (s, dot(g, &x2) - v0_l);
        let (m21, m22) = (dot(&a_u, &x1) + a_p, dot(&a_u, &x2) + a_l);
        let (b1, b2) = (-r_p - dot(g, &x0), -rs - dot(&a_u, &x0));
        let det = m11 * m22 - m12 * m21;
        if !(det.abs() > 0.0) || !det.is_finite() {
            return Err(PlaneFailure::Singular);
        }
        let dp = (b1 * m22 - m12 * b2) / det;
        let dl = (m11 * b2 - m21 * b1) / det;
        let du: Vec<f64> = (0..u.len())
            .map(|k| x0[k] + x1[k] * dp + x2[k] * dl)
            .collect();
        // damped: the residual must not grow much (the predictor is close)
        let mut alpha = 1.0;
        let mut accepted = false;
        for _ in 0..12 {
            let ut: Vec<f64> = u.iter().zip(&du).map(|(a, b)| a + alpha * b).collect();
            let (pt_, lt) = (p + alpha * dp, lambda + alpha * dl);
            if valid(mesh, &ut) {
                if let Some(pb) = problem_at(lt) {
                    let q = kkt_point(&pb, &cache.pattern, mesh, &ut, pt_, None);
                    let rq = q.residual.max(plane_residual(&ut, pt_, lt).abs());

                    if rq.is_finite() && (rq < res || (alpha == 1.0 && rq < 10.0 * res)) {
                        u = ut;
                        p = pt_;
                        lambda = lt;
                        problem = pb;
                        accepted = true;
                        break;
                    }
                }
            }
            alpha *= 0.5;
        }
        if !accepted {
            return Err(PlaneFailure::NoDecrease);
        }
        if it > 8 && res > 1e3 * best {
            return Err(PlaneFailure::NoDecrease);
        }
    }
    Err(PlaneFailure::Iterations)
}
