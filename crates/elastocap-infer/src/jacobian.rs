//! The Jacobian of the normalized residuals, d r_i / d x_k, from the
//! forward solver's sensitivities (implicit differentiation of the KKT
//! system at each experiment's solution: one back-substitution per
//! parameter with the factorization at hand, [`elastocap_fe::sensitivity`]),
//! the node-position derivatives for the centre deflection and the
//! profile points ([`elastocap_fe::curve_sensitivity`]) and the
//! closest-point derivative ([`crate::profile_fit`]).

use elastocap_fe::curve_sensitivity::curve_derivatives;
use nalgebra::DMatrix;

use crate::measured::Observable;
use crate::profile_fit::Polylines;
use crate::residuals::{ForwardFailure, Model, RowKind, State};

impl Model {
    /// The Jacobian at `state` (rows as [`Model::rows`], columns the unknowns).
    pub fn jacobian(&mut self, state: &State) -> Result<DMatrix<f64>, ForwardFailure> {
        let n = self.setup.unknowns.len();
        let mut j = DMatrix::zeros(self.rows.len(), n);
        for e in 0..self.solvers.len() {
            let sol = &state.solutions[e];
            let needs_nodes = self.rows.iter().any(|r| {
                r.experiment == e
                    && matches!(
                        r.kind,
                        RowKind::ProfilePoint(..) | RowKind::Quantity(Observable::CentreDeflection)
                    )
            });
            for k in 0..n {
                let u = &self.setup.unknowns[k];
                if !u.affects(e) {
                    continue;
                }
                let sens = self.solvers[e]
                    .sensitivity(sol, u.parameter)
                    .map_err(|err| ForwardFailure {
                        experiment: e,
                        reason: format!("sensitivity to {}: {err}", u.name),
                    })?;
                let nodes = needs_nodes.then(|| {
                    let d = curve_derivatives(sol, &sens);
                    (d.wet[0][1], Polylines::derivatives(&d))
                });
                for (i, row) in self.rows.iter().enumerate() {
                    if row.experiment != e {
                        continue;
                    }
                    let d = match &row.kind {
                        RowKind::Quantity(Observable::CentreDeflection) => {
                            nodes.as_ref().expect("made").0
                        }
                        RowKind::Quantity(o) => sens.of(o.quantity().expect("report quantity")),
                        RowKind::ProfilePoint(..) => state.closest[i]
                            .expect("a profile row has its closest point")
                            .derivative(&nodes.as_ref().expect("made").1),
                    };
                    if !d.is_finite() {
                        return Err(ForwardFailure {
                            experiment: e,
                            reason: format!(
                                "the sensitivity of {} to {} is not finite",
                                row.label(),
                                u.name
                            ),
                        });
                    }
                    j[(i, k)] = d / row.sd;
                }
            }
        }
        Ok(j)
    }
}
