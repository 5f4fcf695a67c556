//! Sparse assembly: the fixed Hessian pattern of a mesh (upper triangle,
//! compressed columns) and the accumulators an energy term adds into.

use std::collections::BTreeSet;

use crate::mesh::{Mesh, LOCAL, NONE};

/// How much of a term to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// the value only (line searches)
    Value,
    /// value, gradient and Hessian
    Full,
}

/// The Hessian's sparsity pattern (upper triangle, CSC) with, for every
/// element, the value slot of each local pair (s, t) with dofs[s] <= dofs[t].
#[derive(Debug, Clone)]
pub struct HessianPattern {
    pub n: usize,
    pub col_ptr: Vec<usize>,
    pub row_idx: Vec<usize>,
    pub element_slots: Vec<[[usize; LOCAL]; LOCAL]>,
    /// value slot of each diagonal entry
    pub diag: Vec<usize>,
}

impl HessianPattern {
    pub fn new(mesh: &Mesh) -> HessianPattern {
        let n = mesh.layout.n_unknowns();
        let mut cols: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); n];
        for (k, c) in cols.iter_mut().enumerate() {
            c.insert(k);
        }
        for e in &mesh.elements {
            for &a in &e.dofs {
                for &b in &e.dofs {
                    if a != NONE && b != NONE && a <= b {
                        cols[b].insert(a);
                    }
                }
            }
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for c in &cols {
            row_idx.extend(c.iter().copied());
            col_ptr.push(row_idx.len());
        }
        let find = |row: usize, col: usize| -> usize {
            let s = &row_idx[col_ptr[col]..col_ptr[col + 1]];
            col_ptr[col] + s.binary_search(&row).expect("entry in pattern")
        };
        let element_slots = mesh
            .elements
            .iter()
            .map(|e| {
                let mut sl = [[NONE; LOCAL]; LOCAL];
                for s in 0..LOCAL {
                    for t in 0..LOCAL {
                        let (a, b) = (e.dofs[s], e.dofs[t]);
                        if a != NONE && b != NONE && a <= b {
                            sl[s][t] = find(a, b);
                        }
                    }
                }
                sl
            })
            .collect();
        let diag = (0..n).map(|k| find(k, k)).collect();
        HessianPattern {
            n,
            col_ptr,
            row_idx,
            element_slots,
            diag,
        }
    }

    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// y = H x for the symmetric matrix stored by its upper triangle.
    pub fn sym_mul(&self, values: &[f64], x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n];
        for col in 0..self.n {
            for idx in self.col_ptr[col]..self.col_ptr[col + 1] {
                let row = self.row_idx[idx];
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

/// Value, gradient, gross gradient (sum of |element contributions|, the
/// scale of the forces that cancel at a node) and Hessian values.
#[derive(Debug, Clone)]
pub struct Assembly {
    pub order: Order,
    pub value: f64,
    pub grad: Vec<f64>,
    pub gross: Vec<f64>,
    pub hess: Vec<f64>,
}

impl Assembly {
    pub fn new(pattern: &HessianPattern, order: Order) -> Assembly {
        let (n, nnz) = match order {
            Order::Value => (0, 0),
            Order::Full => (pattern.n, pattern.nnz()),
        };
        Assembly {
            order,
            value: 0.0,
            grad: vec![0.0; n],
            gross: vec![0.0; n],
            hess: vec![0.0; nnz],
        }
    }
}
