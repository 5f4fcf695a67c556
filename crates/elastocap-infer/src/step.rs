//! One bounded Gauss–Newton / Levenberg–Marquardt step as a convex QP,
//! solved by clarabel:
//!
//!   minimize 1/2 |J d + r|^2 + mu/2 |D d|^2
//!   subject to value_c + a_c . d >= 0   (the physical and user bounds, linearized)
//!              |D_k d_k| <= Delta_k      (the trust-region box)
//!
//! in the scaled step delta = D d (D the Jacobian's column norms, Moré's
//! scaling). The bounds are constraints of the QP, so a parameter whose
//! bound is active at the solution (a true gamma_sv = 0) ends on it with a
//! positive multiplier — it is never clipped. After clarabel's interior
//! point solve the active set it identifies is polished: the equality-
//! constrained QP on those rows is solved directly, so an active bound is
//! met to rounding, and its multipliers are checked >= 0.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{DMatrix, DVector};

use crate::free::Constraint;

/// A solved step.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// the step d in the unknowns' own units
    pub d: Vec<f64>,
    /// 1/2 |r|^2 - 1/2 |J d + r|^2
    pub predicted: f64,
    /// the active constraints (index into the constraint list) and their
    /// multipliers (>= 0; d(1/2 chi^2) per unit relaxation)
    pub active: Vec<(usize, f64)>,
    /// some trust-region box face is active
    pub box_active: bool,
}

/// Why a step QP could not be solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// the bounds admit no step (the violated constraints' labels)
    #[error("the step QP is infeasible: the bounds at the current point admit no step ({0})")]
    Infeasible(String),
    /// the QP solver failed (its status)
    #[error("the step QP solver failed: {0}")]
    Solver(String),
}

/// A dense matrix as CSC (only the upper triangle when `upper`).
fn csc(a: &DMatrix<f64>, upper: bool) -> CscMatrix<f64> {
    let (m, n) = a.shape();
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for j in 0..n {
        for i in 0..m {
            if upper && i > j {
                break;
            }
            let v = a[(i, j)];
            if v != 0.0 {
                rowval.push(i);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(m, n, colptr, rowval, nzval)
}

/// The step at residual `r` with Jacobian `j`: column scales `scale`
/// (D, > 0), box radii `radius` (on D d, per unknown), damping `mu`.
pub fn solve_step(
    j: &DMatrix<f64>,
    r: &[f64],
    constraints: &[Constraint],
    scale: &[f64],
    radius: &[f64],
    mu: f64,
) -> Result<Step, StepError> {
    let n = j.ncols();
    let dinv = DMatrix::from_diagonal(&DVector::from_iterator(n, scale.iter().map(|s| 1.0 / s)));
    let js = j * &dinv;
    let rv = DVector::from_column_slice(r);
    let jtj = js.transpose() * &js;
    let p = &jtj + DMatrix::identity(n, n) * mu;
    let q = js.transpose() * &rv;
    // rows: constraints (-a_c D^-1 delta <= value_c), then the box
    let nc = constraints.len();
    let m = nc + 2 * n;
    let mut a = DMatrix::zeros(m, n);
    let mut b = vec![0.0; m];
    for (i, c) in constraints.iter().enumerate() {
        for &(k, v) in &c.coeffs {
            a[(i, k)] -= v / scale[k];
        }
        b[i] = c.value;
    }
    for k in 0..n {
        a[(nc + 2 * k, k)] = 1.0;
        a[(nc + 2 * k + 1, k)] = -1.0;
        b[nc + 2 * k] = radius[k];
        b[nc + 2 * k + 1] = radius[k];
    }
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-12)
        .tol_gap_rel(1e-12)
        .tol_feas(1e-12)
        .max_iter(200)
        .presolve_enable(false)
        .build()
        .map_err(|e| StepError::Solver(format!("{e:?}")))?;
    let cones = [SupportedConeT::NonnegativeConeT(m)];
    let mut solver = DefaultSolver::new(
        &csc(&p, true),
        q.as_slice(),
        &csc(&a, false),
        &b,
        &cones,
        settings,
    )
    .map_err(|e| StepError::Solver(format!("{e:?}")))?;
    solver.solve();
    let sol = &solver.solution;
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            return Err(StepError::Infeasible(
                constraints
                    .iter()
                    .filter(|c| c.value < 0.0)
                    .map(|c| c.label.clone())
                    .collect::<Vec<_>>()
                    .join("; "),
            ))
        }
        s => return Err(StepError::Solver(format!("{s:?}"))),
    }
    let mut delta = DVector::from_column_slice(&sol.x);
    let zmax = sol.z.iter().fold(0.0f64, |a, z| a.max(z.abs())).max(1e-300);
    // the active set clarabel found: complementarity decides each row
    let active: Vec<usize> = (0..m)
        .filter(|&i| sol.z[i] > sol.s[i] && sol.z[i] > 1e-12 * zmax.max(1.0))
        .collect();
    let mut multipliers: Vec<f64> = active.iter().map(|&i| sol.z[i]).collect();
    if let Some((d, lam)) = polish(&p, &q, &a, &b, &active) {
        let feasible = (0..m).all(|i| {
            let ad: f64 = (0..n).map(|k| a[(i, k)] * d[k]).sum();
            ad <= b[i] + 1e-12 * (1.0 + b[i].abs())
        });
        if feasible && lam.iter().all(|&l| l >= -1e-12) {
            delta = d;
            multipliers = lam.iter().map(|l| l.max(0.0)).collect();
        }
    }
    let jd = &js * &delta;
    let predicted = -(q.dot(&delta) + 0.5 * jd.dot(&jd));
    let d = (0..n).map(|k| delta[k] / scale[k]).collect();
    Ok(Step {
        d,
        predicted,
        active: active
            .iter()
            .zip(&multipliers)
            .filter(|(&i, _)| i < nc)
            .map(|(&i, &l)| (i, l))
            .collect(),
        box_active: active.iter().any(|&i| i >= nc),
    })
}

/// The equality-constrained QP on the rows `active` (as equalities):
/// [P A^T; A 0] [delta; lambda] = [-q; b].
fn polish(
    p: &DMatrix<f64>,
    q: &DVector<f64>,
    a: &DMatrix<f64>,
    b: &[f64],
    active: &[usize],
) -> Option<(DVector<f64>, Vec<f64>)> {
    let n = p.nrows();
    let na = active.len();
    if na > n {
        return None;
    }
    let mut k = DMatrix::zeros(n + na, n + na);
    let mut rhs = DVector::zeros(n + na);
    k.view_mut((0, 0), (n, n)).copy_from(p);
    for i in 0..n {
        rhs[i] = -q[i];
    }
    for (r, &row) in active.iter().enumerate() {
        for c in 0..n {
            k[(n + r, c)] = a[(row, c)];
            k[(c, n + r)] = a[(row, c)];
        }
        rhs[n + r] = b[row];
    }
    let x = k.lu().solve(&rhs)?;
    if x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some((
        x.rows(0, n).into_owned(),
        x.rows(n, na).iter().copied().collect(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bound(k: usize, value: f64) -> Constraint {
        Constraint {
            label: format!("x{k} >= ..."),
            value,
            coeffs: vec![(k, 1.0)],
            at: Some(0.0),
        }
    }

    #[test]
    fn an_active_bound_is_met_exactly_with_a_positive_multiplier() {
        // minimize 1/2 |x - (-0.3, 0.4)|^2 from x = (0.2, 0.1), x0 >= 0
        let j = DMatrix::identity(2, 2);
        let r = [0.2 + 0.3, 0.1 - 0.4];
        let s = solve_step(&j, &r, &[bound(0, 0.2)], &[1.0, 1.0], &[10.0, 10.0], 0.0).unwrap();
        assert!((0.2 + s.d[0]).abs() < 1e-15, "{:?}", s.d);
        assert!((s.d[1] - 0.3).abs() < 1e-12);
        assert_eq!(s.active.len(), 1);
        assert!((s.active[0].1 - 0.3).abs() < 1e-9, "{:?}", s.active);
        assert!(!s.box_active);
    }

    #[test]
    fn the_trust_region_box_limits_the_step() {
        let j = DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 1.0]);
        let r = [4.0, 0.5];
        let s = solve_step(&j, &r, &[], &[2.0, 1.0], &[1.0, 1.0], 0.0).unwrap();
        assert!((s.d[0] + 0.5).abs() < 1e-12, "{:?}", s.d);
        assert!((s.d[1] + 0.5).abs() < 1e-12, "{:?}", s.d);
        assert!(s.box_active);
        assert!(s.predicted > 0.0);
    }

    #[test]
    fn a_linear_inequality_in_two_unknowns() {
        // T0 - 2 gsv >= 0 with the unconstrained optimum beyond it
        let j = DMatrix::identity(2, 2);
        let x = [1.5, 0.5];
        let target = [1.0, 0.7];
        let r = [x[0] - target[0], x[1] - target[1]];
        let c = Constraint {
            label: "T0 > 2 gsv".into(),
            value: x[0] - 2.0 * x[1],
            coeffs: vec![(0, 1.0), (1, -2.0)],
            at: None,
        };
        let s = solve_step(&j, &r, &[c], &[1.0, 1.0], &[10.0, 10.0], 0.0).unwrap();
        let (t, g) = (x[0] + s.d[0], x[1] + s.d[1]);
        assert!((t - 2.0 * g).abs() < 1e-14, "{t} {g}");
        assert!(s.active[0].1 > 0.0);
    }
}
