//! One curve: a paper scene followed through the values of one parameter
//! by the FE path follower (`Solver::follow`: each point warm-started from
//! its neighbour on one mesh layout, step control between values, a fold
//! located where the branch turns back). Every point is a full, checked
//! solve with its error estimate.

use elastocap_fe::path::PathRequest;
use elastocap_fe::{Solution, SolveError, Solver};
use elastocap_model::{NoEquilibrium, Parameter, Quantity, Report, Scene};

/// A converged point of a curve.
#[derive(Debug, Clone)]
pub struct Point {
    pub value: f64,
    pub solution: Solution,
    pub report: Report,
}

/// A requested value without an equilibrium.
#[derive(Debug, Clone)]
pub struct Missed {
    pub value: f64,
    pub status: String,
    pub reason: Option<NoEquilibrium>,
}

/// A followed curve, in path order.
#[derive(Debug, Clone)]
pub struct Traced {
    pub parameter: Parameter,
    pub entries: Vec<Result<Point, Missed>>,
    /// where the branch turned back (V_max for the volume), if it did
    pub fold: Option<f64>,
}

impl Traced {
    /// The converged points.
    pub fn points(&self) -> impl Iterator<Item = &Point> {
        self.entries.iter().filter_map(|e| e.as_ref().ok())
    }
    /// The requested values without an equilibrium.
    pub fn missed(&self) -> impl Iterator<Item = &Missed> {
        self.entries.iter().filter_map(|e| e.as_ref().err())
    }
    /// `f` at every point, broken (NaN) where a value has no equilibrium.
    pub fn xy(&self, f: impl Fn(&Point) -> [f64; 2]) -> Vec<[f64; 2]> {
        self.entries
            .iter()
            .map(|e| match e {
                Ok(p) => f(p),
                Err(_) => [f64::NAN, f64::NAN],
            })
            .collect()
    }
    /// Quantity `q` of the report against the followed parameter.
    pub fn series(&self, q: Quantity) -> Vec<[f64; 2]> {
        self.xy(|p| [p.value, p.report.value(q)])
    }
    /// The point whose value is nearest `v`.
    pub fn nearest(&self, v: f64) -> Option<&Point> {
        self.points()
            .min_by(|a, b| (a.value - v).abs().total_cmp(&(b.value - v).abs()))
    }
}

/// Follow `scene` through `values` of `parameter` (steps in ln(value) when `log`).
pub fn trace(
    solver: &mut Solver,
    scene: &Scene,
    parameter: Parameter,
    values: &[f64],
    log: bool,
) -> Result<Traced, SolveError> {
    let path = solver.follow(
        scene,
        &PathRequest {
            parameter,
            values: values.to_vec(),
            log,
            through_folds: false,
        },
    )?;
    let entries = path
        .points
        .into_iter()
        // every equilibrium of the path's one mesh, resolved by it or not
        .map(|q| match q.solution.filter(|s| s.equilibrium()) {
            Some(solution) => {
                let report = elastocap_fe::report::report(&solution);
                Ok(Point {
                    value: q.value,
                    solution,
                    report,
                })
            }
            None => Err(Missed {
                value: q.value,
                status: q.status.as_str().to_string(),
                reason: q.reason,
            }),
        })
        .collect();
    Ok(Traced {
        parameter,
        entries,
        fold: path.folds.first().map(|f| f.value),
    })
}

/// `n` values from `a` to `b`, evenly spaced.
pub fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    let n = n.max(2);
    (0..n)
        .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
        .collect()
}

/// `n` values from `a` to `b`, evenly spaced in ln.
pub fn logspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    linspace(a.ln(), b.ln(), n)
        .into_iter()
        .map(f64::exp)
        .collect()
}

/// `grid` with `extra` values merged in, in increasing order.
pub fn with_values(mut grid: Vec<f64>, extra: &[f64]) -> Vec<f64> {
    grid.extend_from_slice(extra);
    grid.sort_by(f64::total_cmp);
    grid.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
    grid
}
