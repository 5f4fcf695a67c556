//! Axis scales (linear or log10), "nice" tick positions and tick labels.
//!
//! Tick labels come back as rich text ([`crate::text`]): log decades are
//! `10^{k}`, negative numbers use a true minus sign (U+2212).

/// A linear or logarithmic map from data values to `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale {
    /// Logarithmic (base 10).
    pub log: bool,
    /// Lower end of the range, in data units.
    pub lo: f64,
    /// Upper end of the range, in data units.
    pub hi: f64,
}

/// A major tick: position and label.
#[derive(Debug, Clone, PartialEq)]
pub struct Tick {
    /// Position in data units.
    pub value: f64,
    /// Label (rich text); empty for an unlabelled tick.
    pub label: String,
}

/// Major and minor ticks of one axis.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Ticks {
    /// Labelled ticks.
    pub major: Vec<Tick>,
    /// Short unlabelled ticks, in data units.
    pub minor: Vec<f64>,
}

impl Scale {
    /// Where `v` falls on the axis, `0` at `lo` and `1` at `hi`; NaN for a
    /// value the scale cannot show (non-finite, or `<= 0` on a log scale).
    pub fn unit(&self, v: f64) -> f64 {
        if !v.is_finite() || (self.log && v <= 0.0) {
            return f64::NAN;
        }
        if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }

    /// Ticks for an axis about `length_px` long (roughly one label per 100 px).
    pub fn ticks(&self, length_px: f64) -> Ticks {
        let target = (length_px / 100.0).clamp(2.0, 10.0);
        if self.log {
            // Decade labels are short: allow more of them.
            log_ticks(self.lo, self.hi, (length_px / 55.0).clamp(2.0, 12.0))
        } else {
            linear_ticks(self.lo, self.hi, target)
        }
    }
}

/// A tick step of 1, 2 or 5 times a power of ten giving about `target` intervals.
fn nice_step(span: f64, target: f64) -> f64 {
    let raw = span / target;
    let mag = 10f64.powf(raw.log10().floor());
    let frac = raw / mag;
    let nice = if frac < 1.5 {
        1.0
    } else if frac < 3.5 {
        2.0
    } else if frac < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

fn linear_ticks(lo: f64, hi: f64, target: f64) -> Ticks {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return Ticks::default();
    }
    let step = nice_step(span, target);
    let eps = step * 1e-9;
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    let values: Vec<f64> = (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            if v.abs() < eps {
                0.0
            } else {
                v
            }
        })
        .collect();
    let labels = format_linear(&values, step);
    let major = values
        .iter()
        .zip(labels)
        .map(|(&value, label)| Tick { value, label })
        .collect();

    // Minor ticks: 5 per major step of 1 or 5, 4 per step of 2.
    let mantissa = step / 10f64.powf(step.log10().floor());
    let sub = if (mantissa - 2.0).abs() < 1e-6 {
        4.0
    } else {
        5.0
    };
    let minor_step = step / sub;
    let mfirst = (lo / minor_step - 1e-9).ceil() as i64;
    let mlast = (hi / minor_step + 1e-9).floor() as i64;
    let minor = (mfirst..=mlast)
        .map(|k| k as f64 * minor_step)
        .filter(|v| {
            let r = v / step;
            (r - r.round()).abs() > 1e-6
        })
        .collect();
    Ticks { major, minor }
}

/// Labels for linear ticks with a common number of decimals, or a
/// `a×10^{k}` form for very large or small values.
fn format_linear(values: &[f64], step: f64) -> Vec<String> {
    let max_abs = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if max_abs >= 1e5 || (max_abs > 0.0 && max_abs < 1e-3) {
        return values.iter().map(|&v| format_sci(v, step)).collect();
    }
    let decimals = (0..=9)
        .find(|&d| {
            let f = 10f64.powi(d);
            values
                .iter()
                .all(|v| ((v * f) - (v * f).round()).abs() < 1e-6 * f.max(1.0))
        })
        .unwrap_or(9) as usize;
    values
        .iter()
        .map(|v| minus(&format!("{v:.decimals$}")))
        .collect()
}

/// `v` as `m×10^{e}` with as many digits of `m` as the step needs.
fn format_sci(v: f64, step: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    let e = v.abs().log10().floor() as i32;
    let m = v / 10f64.powi(e);
    let digits = ((e as f64) - step.abs().log10().floor()).clamp(0.0, 6.0) as usize;
    let mut s = format!("{m:.digits$}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    let mant = if s == "1" {
        String::new()
    } else if s == "-1" {
        "\u{2212}".to_string()
    } else {
        format!("{}×", minus(&s))
    };
    format!("{mant}10^{{{}}}", minus(&e.to_string()))
}

/// Replaces ASCII hyphen-minus by the typographic minus sign.
fn minus(s: &str) -> String {
    s.replace('-', "\u{2212}")
}

fn log_ticks(lo: f64, hi: f64, target: f64) -> Ticks {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Ticks::default();
    }
    let (a, b) = (lo.log10(), hi.log10());
    let first = (a - 1e-9).ceil() as i32;
    let last = (b + 1e-9).floor() as i32;
    let decades = last - first + 1;
    let within = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);

    if decades >= 2 && b - a >= 2.0 {
        // Two decades or more: label every decade, or every n-th one on long axes.
        let every = ((decades as f64 / target).ceil() as i32).max(1);
        let mut major = Vec::new();
        let mut minor = Vec::new();
        for k in (first - 1)..=last {
            let v = 10f64.powi(k);
            if k >= first {
                if (k - first) % every == 0 {
                    major.push(Tick {
                        value: v,
                        label: format!("10^{{{}}}", minus(&k.to_string())),
                    });
                } else {
                    minor.push(v);
                }
            }
            if every == 1 && b - a <= 8.0 {
                minor.extend((2..10).map(|m| m as f64 * v).filter(|&m| within(m)));
            }
        }
        return Ticks { major, minor };
    }

    // Less than two decades: label 1-2-5 (or every integer mantissa on
    // short ranges) with plain numbers.
    let mantissas: &[f64] = if b - a < 0.6 {
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
    } else {
        &[1.0, 2.0, 5.0]
    };
    let mut major_values = Vec::new();
    let mut minor = Vec::new();
    for k in (first - 1)..=last {
        let d = 10f64.powi(k);
        for m in 1..10 {
            let v = m as f64 * d;
            if !within(v) {
                continue;
            }
            if mantissas.contains(&(m as f64)) {
                major_values.push(v);
            } else {
                minor.push(v);
            }
        }
    }
    let major = major_values
        .iter()
        .map(|&v| Tick {
            value: v,
            label: format_plain(v),
        })
        .collect();
    Ticks { major, minor }
}

/// A positive number with as few digits as it needs (for log-axis labels).
fn format_plain(v: f64) -> String {
    if !(1e-4..1e5).contains(&v) {
        return format_sci(v, v);
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(t: &Ticks) -> Vec<&str> {
        t.major.iter().map(|t| t.label.as_str()).collect()
    }

    #[test]
    fn linear_ticks_are_nice_and_share_decimals() {
        let s = Scale {
            log: false,
            lo: 0.0,
            hi: 1.0,
        };
        let t = s.ticks(400.0);
        assert_eq!(labels(&t), ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        assert!(!t.minor.is_empty());
        let s = Scale {
            log: false,
            lo: -1.05,
            hi: 1.05,
        };
        let t = s.ticks(500.0);
        assert!(labels(&t).contains(&"\u{2212}0.5"), "{:?}", labels(&t));
        assert!(labels(&t).contains(&"0.0"));
    }

    #[test]
    fn linear_tick_labels_go_scientific_for_tiny_values() {
        let s = Scale {
            log: false,
            lo: 0.0,
            hi: 4e-4,
        };
        let t = s.ticks(400.0);
        assert!(labels(&t).iter().any(|l| l.contains("10^{\u{2212}4}")));
    }

    #[test]
    fn log_ticks_label_decades() {
        let s = Scale {
            log: true,
            lo: 1e-3,
            hi: 10.0,
        };
        let t = s.ticks(400.0);
        assert_eq!(
            labels(&t),
            [
                "10^{\u{2212}3}",
                "10^{\u{2212}2}",
                "10^{\u{2212}1}",
                "10^{0}",
                "10^{1}"
            ]
        );
        assert!(t.minor.contains(&0.002) || t.minor.iter().any(|m| (m - 0.002).abs() < 1e-12));
    }

    #[test]
    fn short_log_ranges_get_plain_labels() {
        let s = Scale {
            log: true,
            lo: 0.3,
            hi: 3.0,
        };
        let t = s.ticks(400.0);
        let l = labels(&t);
        assert!(
            l.contains(&"1") && l.contains(&"2") && l.contains(&"0.5"),
            "{l:?}"
        );
    }

    #[test]
    fn log_ranges_under_two_decades_label_one_two_five() {
        // 1..20 holds two decade ticks (1, 10) but spans 1.3 decades
        let s = Scale {
            log: true,
            lo: 1.0,
            hi: 20.0,
        };
        let l = labels(&s.ticks(400.0)).join(" ");
        assert_eq!(l, "1 2 5 10 20");
    }

    #[test]
    fn unit_maps_ends_and_rejects_what_it_cannot_show() {
        let s = Scale {
            log: true,
            lo: 1.0,
            hi: 100.0,
        };
        assert!((s.unit(10.0) - 0.5).abs() < 1e-12);
        assert!(s.unit(0.0).is_nan());
        assert!(s.unit(-1.0).is_nan());
        assert!(s.unit(f64::NAN).is_nan());
        let l = Scale {
            log: false,
            lo: -1.0,
            hi: 1.0,
        };
        assert_eq!(l.unit(0.0), 0.5);
    }
}
