//! The Hessian pattern by ordered sets (the construction before counting):
//! the reference for the counting construction, and its timing baseline.

use std::collections::BTreeSet;

use elastocap_fe::internals::assembly::{pair, HessianPattern, Idx, Slot, NO_SLOT, PAIRS};
use elastocap_fe::internals::mesh::{Mesh, LOCAL, NONE};

// element slots are indexed by unordered local pairs {s, t}, as in the library
#[allow(clippy::needless_range_loop)]
pub fn btree_pattern(mesh: &Mesh) -> HessianPattern {
    let n = mesh.layout.n_unknowns();
    let mut cols: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); n];
    for (k, c) in cols.iter_mut().enumerate() {
        c.insert(k);
    }
    for e in mesh.elements.iter() {
        for a in e.dofs() {
            for b in e.dofs() {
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
            let mut sl = [NO_SLOT; PAIRS];
            for s in 0..LOCAL {
                for t in s..LOCAL {
                    let (a, b) = (e.dofs()[s], e.dofs()[t]);
                    if a != NONE && b != NONE {
                        sl[pair(s, t)] = find(a.min(b), a.max(b)) as Slot;
                    }
                }
            }
            sl
        })
        .collect();
    let diag = (0..n).map(|k| find(k, k) as Idx).collect();
    HessianPattern {
        n,
        col_ptr: col_ptr.iter().map(|&x| x as Idx).collect(),
        row_idx: row_idx.iter().map(|&x| x as Idx).collect(),
        element_slots,
        diag,
    }
}
