//! `sweep.csv`: one row per point in path order, lines in order. Cells
//! are plain (numbers in their shortest round-trip form, `true`/`false`,
//! words); a value that does not exist (a failed point, a NaN) is an empty
//! cell. `solve_ms` is the last column, the only one that depends on timing.

use elastocap_model::{Parameter, Quantity};

use super::line::Point;

/// The report's numeric columns, in `solve --json` order (after the
/// identification columns): the scene's volume and pre-tension, the
/// quantities with an estimate, the residuals of the triple point and the
/// clamp ([`Quantity::ALL`] up to the pre-tension residual).
pub fn report_columns() -> &'static [Quantity] {
    let end = Quantity::ALL
        .iter()
        .position(|&q| q == Quantity::PretensionResidual)
        .expect("listed");
    &Quantity::ALL[..=end]
}

/// The float columns beside the parameters' (a table reader's): the
/// report's, the KKT residual, the timing and the error estimates.
pub fn float_columns() -> Vec<String> {
    let mut c: Vec<String> = report_columns().iter().map(|q| q.to_string()).collect();
    c.push(Quantity::KktResidual.to_string());
    c.push(TIMING_COLUMN.into());
    c.extend(Quantity::ESTIMATED.iter().map(|q| format!("err_{q}")));
    c
}

/// The timing column (excluded when runs are compared).
pub const TIMING_COLUMN: &str = "solve_ms";

/// A table of cells (the CSV as read or to be written).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// the column names
    pub header: Vec<String>,
    /// the rows, cell by cell
    pub rows: Vec<Vec<String>>,
}

/// The columns of a sweep over `inner` (and `outer`, a grid).
pub fn header(inner: Parameter, outer: Option<Parameter>) -> Vec<String> {
    let mut h: Vec<String> = vec![inner.field().into()];
    if let Some(o) = outer {
        h.push(o.field().into());
    }
    for c in [
        "line",
        "point",
        "status",
        "reason",
        "stable",
        "kkt_negative_eigenvalues",
        "past_fold",
    ] {
        h.push(c.into());
    }
    h.extend(report_columns().iter().map(|c| c.to_string()));
    h.push("newton_iterations".into());
    h.push(Quantity::KktResidual.to_string());
    h.push("elements".into());
    h.extend(Quantity::ESTIMATED.iter().map(|q| format!("err_{q}")));
    h.push("errors_asymptotic".into());
    h.push(TIMING_COLUMN.into());
    h
}

/// A number, shortest round-trip form; exponent form outside 1e-4..1e15.
fn num(x: f64) -> String {
    if !x.is_finite() {
        String::new()
    } else if x == 0.0 || (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn opt<T: ToString>(x: Option<T>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}

/// The cells of one point, in [`header`] order.
pub fn row(p: &Point, grid: bool) -> Vec<String> {
    let mut r = vec![num(p.inner)];
    if grid {
        r.push(p.outer.map_or(String::new(), num));
    }
    r.push(p.line.to_string());
    r.push(p.index.to_string());
    r.push(p.status.clone());
    r.push(opt(p.reason));
    r.push(opt(p.stable));
    r.push(opt(p.negatives));
    r.push(p.past_fold.to_string());
    let rep = p.report.as_ref();
    for &c in report_columns() {
        r.push(rep.map_or(String::new(), |r| num(r.value(c))));
    }
    r.push(opt(p.newton_iterations));
    r.push(p.kkt_residual.map_or(String::new(), num));
    r.push(opt(rep.and_then(|r| r.elements)));
    let errors = rep.and_then(|r| r.errors.as_ref());
    for q in Quantity::ESTIMATED {
        r.push(errors.map_or(String::new(), |e| num(e.of(q.name()))));
    }
    r.push(opt(errors.map(|e| e.asymptotic)));
    r.push(p.solve_ms.map_or(String::new(), num));
    r
}

impl Table {
    /// The CSV text (no cell holds a comma, a quote or a newline).
    pub fn to_csv(&self) -> String {
        let mut s = self.header.join(",");
        s.push('\n');
        for r in &self.rows {
            s.push_str(&r.join(","));
            s.push('\n');
        }
        s
    }

    /// Read CSV text written by [`Table::to_csv`].
    pub fn from_csv(text: &str) -> Result<Table, String> {
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .ok_or("empty file")?
            .split(',')
            .map(String::from)
            .collect();
        let mut rows = Vec::new();
        for (i, l) in lines.enumerate() {
            let r: Vec<String> = l.split(',').map(String::from).collect();
            if r.len() != header.len() {
                return Err(format!(
                    "row {} has {} cells, the header {}",
                    i + 1,
                    r.len(),
                    header.len()
                ));
            }
            rows.push(r);
        }
        Ok(Table { header, rows })
    }

    /// Index of a column.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// A column as numbers (NaN for an empty cell).
    pub fn numbers(&self, name: &str) -> Vec<f64> {
        let Some(c) = self.column(name) else {
            return vec![f64::NAN; self.rows.len()];
        };
        self.rows
            .iter()
            .map(|r| r[c].parse().unwrap_or(f64::NAN))
            .collect()
    }

    /// The rows as JSON objects (empty cells `null`, numbers and booleans typed).
    pub fn to_json(&self) -> Vec<serde_json::Value> {
        self.rows
            .iter()
            .map(|r| {
                let mut m = serde_json::Map::new();
                for (h, c) in self.header.iter().zip(r) {
                    let v = if c.is_empty() {
                        serde_json::Value::Null
                    } else if let Ok(b) = c.parse::<bool>() {
                        serde_json::Value::Bool(b)
                    } else if let Ok(i) = c.parse::<i64>() {
                        serde_json::json!(i)
                    } else if let Ok(n) = c.parse::<f64>() {
                        serde_json::json!(n)
                    } else {
                        serde_json::Value::String(c.clone())
                    };
                    m.insert(h.clone(), v);
                }
                serde_json::Value::Object(m)
            })
            .collect()
    }
}
