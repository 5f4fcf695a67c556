//! Sparse symmetric factorization with inertia (faer's simplicial LDL^T).
//!
//! The symbolic analysis (ordering, elimination tree, pattern of L) is
//! done once per mesh layout and reused by every numeric factorization —
//! across Newton iterations, inertia corrections and warm-started solves.
//! The signs of D give the inertia of the factored matrix (Sylvester's law),
//! whatever the ordering.
//!
//! Ordering. The unknowns are numbered along the three chains (drop, wet,
//! dry), with the triple point's r and z and A last (every guide is dragged
//! with the triple point, and A is the label of the contact line). In that
//! natural order eliminating a chain unknown creates no fill (its
//! neighbours further on and the arrow columns r_T, z_T, A are already
//! coupled), and the arrow columns are eliminated last: L has about
//! nnz(A) entries, as with AMD, and no ordering work is needed
//! (`examples/kernels.rs` measures both). Natural is the default.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

use crate::assembly::{HessianPattern, Idx};

/// Counts of positive, negative and zero pivots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Inertia {
    /// the number of positive pivots of D
    pub positive: usize,
    /// the number of negative pivots of D
    pub negative: usize,
    /// the number of zero pivots of D
    pub zero: usize,
}

/// Why a factorization could not be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinearError {
    #[error("symbolic analysis failed: {0}")]
    /// The symbolic analysis (ordering, elimination tree) failed; faer's message.
    Symbolic(String),
    #[error("zero or non-finite pivot at position {0}")]
    /// A pivot of D was zero or not finite; its position in the elimination order.
    ZeroPivot(usize),
}

/// Fill-reducing ordering of the symbolic analysis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Ordering {
    /// the unknowns' own order (the default: no fill for these meshes)
    #[default]
    Natural,
    /// approximate minimum degree
    Amd,
}

/// A reusable LDL^T factorization of matrices with one fixed pattern.
pub struct Ldlt {
    /// (simplicial: L's column pointers are read from it)
    symbolic: SymbolicCholesky<Idx>,
    values: Vec<f64>,
    mem: MemBuffer,
    n: usize,
    factored: bool,
    ordering: Ordering,
}

impl Ldlt {
    /// Symbolic analysis of `pattern` (done once), default ordering.
    pub fn analyze(pattern: &HessianPattern) -> Result<Ldlt, LinearError> {
        Ldlt::analyze_with(pattern, Ordering::default())
    }

    /// Symbolic analysis of `pattern` with the given ordering.
    pub fn analyze_with(pattern: &HessianPattern, ordering: Ordering) -> Result<Ldlt, LinearError> {
        let n = pattern.n;
        let sym =
            SymbolicSparseColMatRef::new_checked(n, n, &pattern.col_ptr, None, &pattern.row_idx);
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SIMPLICIAL,
            ..Default::default()
        };
        let ord = match ordering {
            Ordering::Natural => SymmetricOrdering::Identity,
            Ordering::Amd => SymmetricOrdering::Amd,
        };
        let symbolic = factorize_symbolic_cholesky(sym, Side::Upper, ord, params)
            .map_err(|e| LinearError::Symbolic(format!("{e:?}")))?;
        if let SymbolicCholeskyRaw::Supernodal(_) = symbolic.raw() {
            return Err(LinearError::Symbolic(
                "expected a simplicial factorization".into(),
            ));
        }
        let mem = MemBuffer::new(scratch(&symbolic));
        let values = vec![0.0; symbolic.len_val()];
        Ok(Ldlt {
            symbolic,
            values,
            mem,
            n,
            factored: false,
            ordering,
        })
    }

    /// Free the numeric factor and the scratch (the symbolic analysis is
    /// kept): a cache that waits while other layouts are solved (the
    /// estimate's coarser levels) holds no more than its pattern. The next
    /// [`Ldlt::factor`] allocates them again.
    pub fn release(&mut self) {
        self.values = Vec::new();
        self.mem = MemBuffer::new(StackReq::EMPTY);
        self.factored = false;
    }

    /// The fill-reducing ordering the symbolic analysis used.
    pub fn ordering(&self) -> Ordering {
        self.ordering
    }

    /// L's column pointers (the diagonal first in each column).
    fn l_col_ptr(&self) -> &[Idx] {
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(s) => s.col_ptr(),
            SymbolicCholeskyRaw::Supernodal(_) => unreachable!("analyzed as simplicial"),
        }
    }

    /// Stored entries of L (diagonal included): the fill of the ordering.
    pub fn nnz_l(&self) -> usize {
        self.l_col_ptr()[self.n] as usize
    }

    /// Numeric factorization of the matrix with `values` on `pattern`'s
    /// upper triangle; returns its inertia.
    pub fn factor(
        &mut self,
        pattern: &HessianPattern,
        values: &[f64],
    ) -> Result<Inertia, LinearError> {
        self.factored = false;
        if self.values.is_empty() && self.symbolic.len_val() > 0 {
            self.values = vec![0.0; self.symbolic.len_val()];
            self.mem = MemBuffer::new(scratch(&self.symbolic));
        }
        let n = self.n;
        let sym =
            SymbolicSparseColMatRef::new_checked(n, n, &pattern.col_ptr, None, &pattern.row_idx);
        let a = SparseColMatRef::new(sym, values);
        let stack = MemStack::new(&mut self.mem);
        self.symbolic
            .factorize_numeric_ldlt(
                &mut self.values,
                a,
                Side::Upper,
                LdltRegularization::default(),
                Par::Seq,
                stack,
                Default::default(),
            )
            .map_err(|e| match e {
                faer::linalg::cholesky::ldlt::factor::LdltError::ZeroPivot { index } => {
                    LinearError::ZeroPivot(index)
                }
            })?;
        let mut inertia = Inertia::default();
        let l_col_ptr = match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(s) => s.col_ptr(),
            SymbolicCholeskyRaw::Supernodal(_) => unreachable!("analyzed as simplicial"),
        };
        for k in 0..n {
            let d = self.values[l_col_ptr[k] as usize];
            if !d.is_finite() {
                return Err(LinearError::ZeroPivot(k));
            }
            if d > 0.0 {
                inertia.positive += 1;
            } else if d < 0.0 {
                inertia.negative += 1;
            } else {
                inertia.zero += 1;
            }
        }
        self.factored = true;
        Ok(inertia)
    }

    /// Whether the last numeric factorization succeeded (a solve may follow).
    pub fn is_factored(&self) -> bool {
        self.factored
    }

    /// Solve A x = rhs in place with the last factorization.
    pub fn solve(&mut self, rhs: &mut [f64]) {
        assert!(self.factored, "solve before a successful factorization");
        let ldlt = faer::sparse::linalg::cholesky::LdltRef::new(&self.symbolic, &self.values);
        let stack = MemStack::new(&mut self.mem);
        let n = self.n;
        let m = MatMut::from_column_major_slice_mut(rhs, n, 1);
        ldlt.solve_in_place_with_conj(Conj::No, m, Par::Seq, stack);
    }
}

/// The scratch of one numeric factorization or one single-column solve.
fn scratch(symbolic: &SymbolicCholesky<Idx>) -> StackReq {
    StackReq::any_of(&[
        symbolic.factorize_numeric_ldlt_scratch::<f64>(Par::Seq, Default::default()),
        symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 1D chain with an indefinite diagonal: inertia and solve.
    #[test]
    fn inertia_and_solve_on_a_small_indefinite_matrix() {
        let n = 6;
        let mut col_ptr: Vec<Idx> = vec![0];
        let mut row_idx: Vec<Idx> = vec![];
        let mut vals = vec![];
        for c in 0..n {
            if c > 0 {
                row_idx.push(c as Idx - 1);
                vals.push(1.0);
            }
            row_idx.push(c as Idx);
            vals.push(if c == 2 { -3.0 } else { 4.0 });
            col_ptr.push(row_idx.len() as Idx);
        }
        let pattern = HessianPattern {
            n,
            col_ptr,
            row_idx,
            element_slots: vec![],
            diag: vec![],
        };
        let mut f = Ldlt::analyze(&pattern).unwrap();
        let inertia = f.factor(&pattern, &vals).unwrap();
        assert_eq!(inertia.negative, 1);
        assert_eq!(inertia.positive, 5);
        let x: Vec<f64> = (0..n).map(|i| i as f64 + 1.0).collect();
        let mut b = pattern.sym_mul(&vals, &x);
        f.solve(&mut b);
        for i in 0..n {
            assert!((b[i] - x[i]).abs() < 1e-12);
        }
        // released and factored again: the same solve
        f.release();
        assert!(!f.is_factored());
        assert_eq!(f.factor(&pattern, &vals).unwrap(), inertia);
        let mut c = pattern.sym_mul(&vals, &x);
        f.solve(&mut c);
        for i in 0..n {
            assert!((c[i] - x[i]).abs() < 1e-12);
        }
    }
}
