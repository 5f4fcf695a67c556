//! Can the data determine the free parameters? The rule, on the Jacobian
//! J of the residuals normalized by their sd, with each column scaled by
//! its parameter's physical range R_k (surface energies by the liquid's
//! tension 1, the Young angle by 180 deg, the volume by itself, the
//! pre-tension and omega2 by max(value, 1)): with J_R = J diag(R) and its
//! smallest singular value s_min (right singular vector v),
//!
//! * 1 / s_min is the standard error, in units of the ranges, of the
//!   parameters' combination v that the data determine worst. When it
//!   exceeds [`MAX_WEAK_STD`] (the combination is not even known to within
//!   its whole physical range) the set-up is refused, naming v;
//! * s_min / s_max below [`MIN_SINGULAR_RATIO`] is refused whatever the sd:
//!   the sensitivities carry a relative error of ~1e-7 (central
//!   differences in the implicit differentiation), so smaller singular
//!   values are indistinguishable from an exact rank deficiency.
//!
//! Why a statistical rule and not only a rank test: one drop's angles at a
//! high pre-tension depend on gamma_sv and gamma_sl almost only through
//! gamma_sv - gamma_sl (Young, (6.1)); the strain correction that separates
//! them is small but not zero, so J is ill-conditioned (ratio ~1e-3), not
//! singular. Whether the data resolve it depends on their sd: the rule says
//! so in the parameters' own terms.

use nalgebra::DMatrix;

/// Largest acceptable standard error of the worst-determined combination,
/// in units of the parameters' physical ranges.
pub const MAX_WEAK_STD: f64 = 1.0;
/// Smallest acceptable ratio of the range-scaled Jacobian's singular values.
pub const MIN_SINGULAR_RATIO: f64 = 1e-6;

/// A set-up whose data cannot determine the free parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{diagnosis}; {advice}")]
pub struct Unidentifiable {
    /// the worst-determined combination (unit vector in the parameters'
    /// own units; names and coefficients)
    pub combination: Vec<(String, f64)>,
    /// its standard error in units of the parameters' ranges
    pub std_error: f64,
    /// s_min / s_max of the range-scaled Jacobian
    pub singular_ratio: f64,
    /// the best-determined combination, when there are two parameters
    pub determined: Option<Vec<(String, f64)>>,
    /// what the data cannot determine and why
    pub diagnosis: String,
    /// what would separate the parameters ([`crate::separation`]: from the
    /// sensitivities; a generic hint until the fit derives it)
    pub advice: String,
}

impl Unidentifiable {
    /// The same refusal with `advice` in place of the hint.
    pub fn with_advice(mut self, advice: String) -> Unidentifiable {
        self.advice = advice;
        self
    }
    /// The diagnosis and the advice, one line.
    pub fn message(&self) -> String {
        self.to_string()
    }
}

/// (1 / s_min, s_min / s_max) of the columns `cols` of `j` scaled by
/// `ranges` (per column of `j`): the standard error of the
/// worst-determined combination in range units, and the singular-value
/// ratio.
pub fn judge(j: &DMatrix<f64>, cols: &[usize], ranges: &[f64]) -> (f64, f64) {
    let s = scaled(j, cols, ranges).singular_values();
    let smin = s.iter().copied().fold(f64::INFINITY, f64::min);
    let smax = s.iter().copied().fold(0.0, f64::max);
    let ratio = if smax > 0.0 { smin / smax } else { 0.0 };
    (
        if smin > 0.0 {
            1.0 / smin
        } else {
            f64::INFINITY
        },
        ratio,
    )
}

/// J diag(R) on the columns `cols` (at least as many rows as columns).
fn scaled(j: &DMatrix<f64>, cols: &[usize], ranges: &[f64]) -> DMatrix<f64> {
    let m = j.nrows();
    let n = cols.len();
    let mut jr = DMatrix::zeros(m.max(n), n);
    for (c, &k) in cols.iter().enumerate() {
        for i in 0..m {
            jr[(i, c)] = j[(i, k)] * ranges[k];
        }
    }
    jr
}

/// "0.71 surface.gamma_sv + 0.71 surface.gamma_sl".
pub fn combination_text(c: &[(String, f64)]) -> String {
    let mut s = String::new();
    for (name, v) in c.iter().filter(|(_, v)| v.abs() >= 0.01) {
        if s.is_empty() {
            s.push_str(&format!("{v:.2} {name}"));
        } else {
            s.push_str(&format!(
                " {} {:.2} {name}",
                if *v < 0.0 { "-" } else { "+" },
                v.abs()
            ));
        }
    }
    s
}

/// A unit combination with its first visible coefficient positive.
fn unit(names: &[String], v: &[f64]) -> Vec<(String, f64)> {
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-300);
    let first = v
        .iter()
        .find(|x| x.abs() >= 0.01 * norm)
        .copied()
        .unwrap_or(1.0);
    let sign = if first < 0.0 { -1.0 } else { 1.0 };
    names
        .iter()
        .zip(v)
        .map(|(n, x)| (n.clone(), sign * x / norm))
        .collect()
}

/// Check the columns `cols` of `j` (normalized residuals) with the ranges
/// `ranges` (per column of `j`) and names.
pub fn check(
    j: &DMatrix<f64>,
    cols: &[usize],
    names: &[String],
    ranges: &[f64],
) -> Result<(), Unidentifiable> {
    if cols.is_empty() {
        return Ok(());
    }
    let n = cols.len();
    let jr = scaled(j, cols, ranges);
    let names: Vec<String> = cols.iter().map(|&k| names[k].clone()).collect();
    let svd = jr.clone().svd(false, true);
    let vt = svd.v_t.as_ref().expect("asked for V");
    let s = &svd.singular_values;
    let (mut imin, mut imax) = (0, 0);
    for i in 0..s.len() {
        if s[i] < s[imin] {
            imin = i;
        }
        if s[i] > s[imax] {
            imax = i;
        }
    }
    let (smin, smax) = (s[imin], s[imax]);
    let ratio = if smax > 0.0 { smin / smax } else { 0.0 };
    let std_error = if smin > 0.0 {
        1.0 / smin
    } else {
        f64::INFINITY
    };
    if ratio >= MIN_SINGULAR_RATIO && std_error <= MAX_WEAK_STD {
        return Ok(());
    }
    // the directions in the parameters' own units: diag(R) v (weak), v / R (determined)
    let weak_v: Vec<f64> = (0..n).map(|c| vt[(imin, c)] * ranges[cols[c]]).collect();
    let combination = unit(&names, &weak_v);
    let determined = (n == 2).then(|| {
        let v: Vec<f64> = (0..n).map(|c| vt[(imax, c)] / ranges[cols[c]]).collect();
        unit(&names, &v)
    });
    // the fit replaces this with advice from the sensitivities (separation.rs)
    let hint = "add measurements or drops that change this combination, or fix one of its \
                parameters (remove it from [free])";
    let why = format!(
        "its standard error is {std_error:.3e} in units of the parameters' physical ranges \
         (surface energies by the liquid's tension; refused above {MAX_WEAK_STD}: not pinned \
         down within its physical range){}",
        if ratio < MIN_SINGULAR_RATIO {
            format!(
                ", and the Jacobian is rank-deficient to the sensitivities' accuracy \
                 (singular-value ratio {ratio:.1e} < {MIN_SINGULAR_RATIO:.0e})"
            )
        } else {
            format!(" (singular-value ratio {ratio:.1e})")
        }
    );
    let only = match &determined {
        Some(d) => format!(
            "; the data determine only {} (not {} each)",
            combination_text(d),
            names.join(" and ")
        ),
        None => String::new(),
    };
    let diagnosis = format!(
        "unidentifiable: the data cannot determine the combination {} — {why}{only}",
        combination_text(&combination)
    );
    Err(Unidentifiable {
        combination,
        std_error,
        singular_ratio: ratio,
        determined,
        diagnosis,
        advice: hint.into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_difference_only_is_named() {
        // residuals that see only a - b
        let j = DMatrix::from_row_slice(2, 2, &[10.0, -10.0, 20.0, -20.0]);
        let names = vec![
            "surface.gamma_sv".to_string(),
            "surface.gamma_sl".to_string(),
        ];
        let e = check(&j, &[0, 1], &names, &[1.0, 1.0]).unwrap_err();
        assert!(
            e.message()
                .contains("0.71 surface.gamma_sv + 0.71 surface.gamma_sl"),
            "{}",
            e.message()
        );
        assert!(
            e.message()
                .contains("determine only 0.71 surface.gamma_sv - 0.71 surface.gamma_sl"),
            "{}",
            e.message()
        );
        assert!(e.message().ends_with(&e.advice), "{}", e.message());
        let e = e.with_advice("measure x".into());
        assert!(e.message().ends_with("; measure x") && e.message().starts_with(&e.diagnosis));
        // well-determined data pass
        let j = DMatrix::from_row_slice(2, 2, &[10.0, -10.0, 20.0, 5.0]);
        assert!(check(&j, &[0, 1], &names, &[1.0, 1.0]).is_ok());
    }
}
