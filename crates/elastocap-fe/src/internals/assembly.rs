//! Sparse assembly: the fixed Hessian pattern of a mesh (upper triangle,
//! compressed columns) and the accumulators an energy term adds into.

use crate::mesh::{Mesh, LOCAL, NONE};

/// A value slot of the Hessian pattern, as stored per element.
pub type Slot = u32;
/// The slot of a pair an element does not have.
pub const NO_SLOT: Slot = Slot::MAX;
/// A row or column index, or an offset, of the pattern (and of the
/// factorization: u32 halves the index memory of usize at a million
/// elements).
pub type Idx = u32;
/// Unordered local pairs {s, t} of an element.
pub const PAIRS: usize = LOCAL * (LOCAL + 1) / 2;

/// The index of the local pair {s, t}, s <= t, in an element's slots.
#[inline]
pub const fn pair(s: usize, t: usize) -> usize {
    s * LOCAL - s * (s + 1) / 2 + t
}

/// How much of a term to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// the value only (line searches)
    Value,
    /// value, gradient and gross gradient, no Hessian (projections)
    Gradient,
    /// value, gradient and Hessian
    Full,
}

/// The Hessian's sparsity pattern (upper triangle, CSC) with, for every
/// element, the value slot of each unordered local pair {s, t}.
#[derive(Debug, Clone)]
pub struct HessianPattern {
    /// the number of unknowns (the matrix is n x n)
    pub n: usize,
    /// CSC column pointers: column c's entries are `col_ptr[c]..col_ptr[c + 1]`
    pub col_ptr: Vec<Idx>,
    /// the row of each stored entry (upper triangle: row <= column)
    pub row_idx: Vec<Idx>,
    /// per element, the value slot of the entry (min, max) of each local
    /// pair {s, t} of used slots, by [`pair`], or [`NO_SLOT`] (u32, and 15
    /// pairs, not 25 ordered ones: 60 bytes per element)
    pub element_slots: Vec<[Slot; PAIRS]>,
    /// value slot of each diagonal entry
    pub diag: Vec<Idx>,
}

impl HessianPattern {
    /// The pattern by counting, O(nnz + n): rows are visited in increasing
    /// order, so every column's rows come out sorted, a duplicate (row, col)
    /// is recognised by the last row seen in that column, and each element
    /// pair learns its value slot as the entry is created.
    pub fn new(mesh: &Mesh) -> HessianPattern {
        let n = mesh.layout.n_unknowns();
        // the elements' unknowns, compact (the walks below touch only these)
        let dofs: Vec<[usize; LOCAL]> = mesh.elements.iter().map(|e| e.dofs()).collect();
        // the (element, slot) pairs of each unknown, as element * LOCAL + slot,
        // elements ascending
        let mut at_ptr = vec![0usize; n + 1];
        for d in &dofs {
            for &k in d.iter().filter(|&&k| k != NONE) {
                at_ptr[k + 1] += 1;
            }
        }
        for k in 0..n {
            at_ptr[k + 1] += at_ptr[k];
        }
        let mut at = vec![0usize; at_ptr[n]];
        let mut next = at_ptr[..n].to_vec();
        for (ei, d) in dofs.iter().enumerate() {
            for (s, &k) in d.iter().enumerate() {
                if k != NONE {
                    at[next[k]] = ei * LOCAL + s;
                    next[k] += 1;
                }
            }
        }
        // pass 1: distinct rows per column
        let mut last = vec![NONE; n];
        let mut col_ptr = vec![0usize; n + 1];
        for a in 0..n {
            row_entries(&dofs, &at[at_ptr[a]..at_ptr[a + 1]], a, |b, _| {
                if last[b] != a {
                    last[b] = a;
                    col_ptr[b + 1] += 1;
                }
            });
        }
        for k in 0..n {
            col_ptr[k + 1] += col_ptr[k];
        }
        assert!(
            col_ptr[n] < NO_SLOT as usize,
            "a Hessian of more than 4e9 entries"
        );
        // pass 2: fill rows; the current entry of column b is (a, b)
        let mut row_idx: Vec<Idx> = vec![0; col_ptr[n]];
        let mut element_slots = vec![[NO_SLOT; PAIRS]; mesh.elements.len()];
        let mut diag: Vec<Idx> = vec![0; n];
        let mut fill = col_ptr[..n].to_vec();
        let mut current = vec![NONE; n];
        last.fill(NONE);
        for a in 0..n {
            row_entries(&dofs, &at[at_ptr[a]..at_ptr[a + 1]], a, |b, at| {
                if last[b] != a {
                    last[b] = a;
                    current[b] = fill[b];
                    row_idx[fill[b]] = a as Idx;
                    fill[b] += 1;
                }
                match at {
                    Some((ei, s, t)) => {
                        element_slots[ei][pair(s.min(t), s.max(t))] = current[b] as Slot
                    }
                    None => diag[a] = current[b] as Idx,
                }
            });
        }
        drop((at, at_ptr, next, last, current, fill, dofs));
        HessianPattern {
            n,
            col_ptr: col_ptr.into_iter().map(|x| x as Idx).collect(),
            row_idx,
            element_slots,
            diag,
        }
    }

    /// The number of stored entries (the upper triangle).
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// The value slots of column `col`.
    pub fn col(&self, col: usize) -> std::ops::Range<usize> {
        self.col_ptr[col] as usize..self.col_ptr[col + 1] as usize
    }

    /// y = H x for the symmetric matrix stored by its upper triangle.
    pub fn sym_mul(&self, values: &[f64], x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n];
        for col in 0..self.n {
            for idx in self.col(col) {
                let row = self.row_idx[idx] as usize;
                let v = values[idx];
                y[row] += v * x[col];
                if row != col {
                    y[col] += v * x[row];
                }
            }
        }
        y
    }
}

/// The upper-triangle entries (a, b), b >= a, of row `a`: the diagonal
/// (pair None), then for each (element, slot s) holding unknown a (`at`,
/// as element * LOCAL + s) every slot t with dofs[t] >= a (pair
/// Some((element, s, t))).
fn row_entries(
    dofs: &[[usize; LOCAL]],
    at: &[usize],
    a: usize,
    mut f: impl FnMut(usize, Option<(usize, usize, usize)>),
) {
    f(a, None);
    for &p in at {
        let (ei, s) = (p / LOCAL, p % LOCAL);
        for (t, &b) in dofs[ei].iter().enumerate() {
            if b != NONE && b >= a {
                f(b, Some((ei, s, t)));
            }
        }
    }
}

/// Value, gradient, gross gradient (sum of |element contributions|, the
/// scale of the forces that cancel at a node) and Hessian values.
#[derive(Debug, Clone)]
pub struct Assembly {
    /// what is assembled: value, gradient, Hessian
    pub order: Order,
    /// the assembled energy's value
    pub value: f64,
    /// the gradient with respect to the unknowns (empty for `Order::Value`)
    pub grad: Vec<f64>,
    /// the gross gradient, the sum of |element contributions| per unknown
    /// (empty for `Order::Value`)
    pub gross: Vec<f64>,
    /// the Hessian's values in the pattern's slots (empty unless `Order::Full`)
    pub hess: Vec<f64>,
}

impl Assembly {
    /// Zeroed accumulators for an assembly of `order` on `pattern`.
    pub fn new(pattern: &HessianPattern, order: Order) -> Assembly {
        let mut a = Assembly {
            order,
            value: 0.0,
            grad: Vec::new(),
            gross: Vec::new(),
            hess: Vec::new(),
        };
        a.reset(pattern, order);
        a
    }

    /// Zero the accumulators for a new evaluation of `order`, reusing the
    /// buffers: no allocation once they have held a `Full` assembly.
    pub fn reset(&mut self, pattern: &HessianPattern, order: Order) {
        let (n, nnz) = match order {
            Order::Value => (0, 0),
            Order::Gradient => (pattern.n, 0),
            Order::Full => (pattern.n, pattern.nnz()),
        };
        self.order = order;
        self.value = 0.0;
        for (v, len) in [
            (&mut self.grad, n),
            (&mut self.gross, n),
            (&mut self.hess, nnz),
        ] {
            v.clear();
            v.resize(len, 0.0);
        }
    }
}
