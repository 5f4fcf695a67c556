//! Standard errors and correlations of the estimates: the covariance
//! (J^T W J)^-1 of the linearized model at the solution, J the Jacobian of
//! the residuals normalized by their standard deviations (so W = I).
//!
//! The standard errors are NOT scaled by the reduced chi^2: the measured
//! file's sd are taken as the measurements' true standard deviations, so
//! a std error is what the data's stated noise allows. The reduced chi^2 is
//! reported beside them as the check of that assumption (about 1 when
//! model and sd are right); `std_error_scaled` = std_error
//! sqrt(max(chi2_reduced, 1)) is the conservative choice when the sd are
//! only relative (e.g. a profile's pixel noise).
//!
//! With bounds active at the solution the covariance is that of the free
//! subspace: Z (Z^T J^T J Z)^-1 Z^T, Z a basis of the directions the active
//! constraints leave free. A parameter fixed by its active bound has no
//! standard error (it is reported at the bound).

use nalgebra::{DMatrix, SymmetricEigen};

/// The covariance of the estimates.
#[derive(Debug, Clone, PartialEq)]
pub struct Covariance {
    /// n x n, in the unknowns' own units
    pub matrix: DMatrix<f64>,
    /// `None` for a parameter an active bound fixes
    pub std_error: Vec<Option<f64>>,
    /// the correlation matrix of the estimates (n x n, unit diagonal)
    pub correlation: DMatrix<f64>,
}

/// The covariance from `j` (normalized residuals) with the active
/// constraint rows `active` (coefficient vectors, one per row); `None`
/// when the free subspace's information matrix is singular.
pub fn covariance(j: &DMatrix<f64>, active: &[Vec<(usize, f64)>]) -> Option<Covariance> {
    let n = j.ncols();
    // column scaling for a well-conditioned inversion
    let c: Vec<f64> = (0..n)
        .map(|k| {
            let s = j.column(k).norm();
            if s > 0.0 {
                s
            } else {
                1.0
            }
        })
        .collect();
    let mut jc = j.clone();
    for k in 0..n {
        jc.column_mut(k).scale_mut(1.0 / c[k]);
    }
    // a basis Z of the null space of the active rows (scaled alike)
    let z = if active.is_empty() {
        DMatrix::identity(n, n)
    } else {
        let mut a = DMatrix::zeros(active.len(), n);
        for (i, row) in active.iter().enumerate() {
            for &(k, v) in row {
                a[(i, k)] = v / c[k];
            }
            let norm = a.row(i).norm();
            if norm > 0.0 {
                a.row_mut(i).scale_mut(1.0 / norm);
            }
        }
        let eig = SymmetricEigen::new(a.transpose() * &a);
        let cols: Vec<usize> = (0..n).filter(|&i| eig.eigenvalues[i] < 1e-10).collect();
        if cols.is_empty() {
            // every direction is fixed by the active bounds
            return Some(Covariance {
                matrix: DMatrix::zeros(n, n),
                std_error: vec![None; n],
                correlation: DMatrix::identity(n, n),
            });
        }
        DMatrix::from_columns(
            &cols
                .iter()
                .map(|&i| eig.eigenvectors.column(i))
                .collect::<Vec<_>>(),
        )
    };
    let jz = &jc * &z;
    let h = jz.transpose() * &jz;
    let hinv = h.try_inverse()?;
    if hinv.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let cov_c = &z * hinv * z.transpose();
    let mut matrix = cov_c.clone();
    for a in 0..n {
        for b in 0..n {
            matrix[(a, b)] = cov_c[(a, b)] / (c[a] * c[b]);
        }
    }
    // a variance below 1e-12 of the unconstrained scale is a fixed parameter
    let std_error: Vec<Option<f64>> = (0..n)
        .map(|k| (cov_c[(k, k)] > 1e-24).then(|| matrix[(k, k)].max(0.0).sqrt()))
        .collect();
    let mut correlation = DMatrix::identity(n, n);
    for a in 0..n {
        for b in 0..n {
            if a != b {
                correlation[(a, b)] = match (std_error[a], std_error[b]) {
                    (Some(x), Some(y)) if x > 0.0 && y > 0.0 => matrix[(a, b)] / (x * y),
                    _ => 0.0,
                };
            }
        }
    }
    Some(Covariance {
        matrix,
        std_error,
        correlation,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_least_squares_covariance() {
        // y = a + b t at t = 0, 1, 2 with unit sd: cov = (X^T X)^-1
        let j = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 1.0, 1.0, 1.0, 2.0]);
        let c = covariance(&j, &[]).unwrap();
        // X^T X = [[3, 3], [3, 5]], inverse = [[5, -3], [-3, 3]] / 6
        assert!((c.matrix[(0, 0)] - 5.0 / 6.0).abs() < 1e-14);
        assert!((c.matrix[(0, 1)] + 0.5).abs() < 1e-14);
        assert!((c.correlation[(0, 1)] + 3.0 / 15f64.sqrt()).abs() < 1e-14);
        // with a active on a: b alone, variance 1 / 5
        let c = covariance(&j, &[vec![(0, 1.0)]]).unwrap();
        assert_eq!(c.std_error[0], None);
        assert!((c.std_error[1].unwrap() - (0.2f64).sqrt()).abs() < 1e-14);
    }
}
