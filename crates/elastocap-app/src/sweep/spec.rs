//! What a sweep varies (`--vary FIELD=START:END:COUNT`), how it is split
//! (`--shard K/N`), and the typed errors of bad sweep input (exit 2).

use elastocap_model::error::Num;
use elastocap_model::{Parameter, Scene, SceneError};
use serde::{Deserialize, Serialize};

/// Most values one `--vary` may ask for.
pub const MAX_COUNT: usize = 100_000;
/// Most points of a whole sweep (the grid's product).
pub const MAX_POINTS: usize = 1_000_000;
/// Most worker threads.
pub const MAX_THREADS: usize = 1024;

/// Bad sweep input: one line naming the option, the value and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// A `--vary` that is not `FIELD=START:END:COUNT`.
    #[error("--vary {text:?} is not valid; allowed: FIELD=START:END:COUNT[:log], e.g. drop.volume=0.001:0.12:60")]
    Syntax {
        /// the text given
        text: String,
    },
    /// A `--vary` field that names no scene parameter.
    #[error("--vary {text:?}: {source}")]
    Parameter {
        /// the text given
        text: String,
        /// why the scene refuses it
        source: SceneError,
    },
    /// A `--vary` end that is not a finite number.
    #[error(
        "--vary {field}: {what} = {value:?} is not a finite number; allowed: finite START and END"
    )]
    NotFinite {
        /// the varied field
        field: &'static str,
        /// `START` or `END`
        what: &'static str,
        /// the value given
        value: String,
    },
    /// A `--vary` COUNT out of range.
    #[error("--vary {field}: COUNT = {value:?} is out of range; allowed: a whole number from 1 to {MAX_COUNT}")]
    Count {
        /// the varied field
        field: &'static str,
        /// the value given
        value: String,
    },
    /// Equal ends with more than one value.
    #[error("--vary {field}: START = END = {} with COUNT = {count}; allowed: different ends when COUNT > 1", Num(*value))]
    Degenerate {
        /// the varied field
        field: &'static str,
        /// the ends' value
        value: f64,
        /// the COUNT given
        count: usize,
    },
    /// An end that is not positive on a log scale.
    #[error("--vary {field} with --log: {what} = {} is not positive; allowed: positive ends on a log scale", Num(*value))]
    LogNotPositive {
        /// the varied field
        field: &'static str,
        /// `START` or `END`
        what: &'static str,
        /// the value given
        value: f64,
    },
    /// A varied value the scene refuses.
    #[error("--vary {field} = {}: {source}", Num(*value))]
    Value {
        /// the varied field
        field: &'static str,
        /// the value the scene refuses
        value: f64,
        /// why the scene refuses it
        source: SceneError,
    },
    /// `--vary` given other than once (a path) or twice (a grid).
    #[error("--vary is given {count} times; allowed: once (a path) or twice (a grid: the path parameter first, then the parameter of the lines)")]
    VaryCount {
        /// how many `--vary` are given
        count: usize,
    },
    /// One parameter varied twice.
    #[error("--vary {field} is given twice; allowed: two different parameters")]
    SameParameter {
        /// the varied field
        field: &'static str,
    },
    /// gamma_sl and the Young angle varied together: one number (6.1).
    #[error("--vary surface.gamma_sl and --vary surface.young_angle_deg set the same number (gamma_sl = gamma_sv - cos theta_Y); allowed: vary one of them")]
    SameNumber,
    /// A varied field that would replace the scene's other form of the same
    /// number (gamma_sl or the Young angle, (6.1)).
    #[error(
        "--vary {varied} would replace the scene's {given} = {} (one number written two ways, \
         gamma_sl = gamma_sv - cos theta_Y (6.1)); allowed: vary {given}, or write the scene \
         with {varied} in place of {given}",
        Num(*value)
    )]
    ReplacesScene {
        /// the field varied
        varied: &'static str,
        /// the field the scene gives
        given: &'static str,
        /// the scene's value of `given`
        value: f64,
    },
    /// A grid of more than [`MAX_POINTS`] points.
    #[error("the grid has {points} points; allowed: at most {MAX_POINTS} (split it into several sweeps)")]
    TooLarge {
        /// the grid's points
        points: usize,
    },
    /// A `--shard` that is not K/N within the grid's lines.
    #[error("--shard {text:?} is not valid; allowed: K/N with 1 <= K <= N <= {lines} (N at most the grid's {lines} lines)")]
    Shard {
        /// the text given
        text: String,
        /// the grid's lines
        lines: usize,
    },
    /// `--shard` on a 1-D sweep: one path is not split.
    #[error("--shard {text:?}: a 1-D sweep is one path, each point warm-started from the one before (and a fold is only found walking up to it), so it is not split; allowed: --shard with two --vary (a grid, split by lines), or run the path whole")]
    ShardPath {
        /// the text given
        text: String,
    },
    /// `--threads` out of range.
    #[error("--threads = {value}; allowed: 1 to {MAX_THREADS}")]
    Threads {
        /// the value given
        value: usize,
    },
    /// A scene with `[mesh] tolerance`: a sweep follows one mesh layout.
    #[error("mesh.tolerance = {} refines each solve on a mesh of its own; a sweep follows one mesh layout; allowed: no [mesh] tolerance (set mesh.elements or --elements instead)", Num(*value))]
    Tolerance {
        /// the scene's `[mesh] tolerance`
        value: f64,
    },
    /// `--elements` out of range.
    #[error(
        "--elements = {value} is out of range; allowed: a whole number of elements from {} to {}",
        elastocap_model::scene::MIN_ELEMENTS,
        elastocap_model::scene::MAX_ELEMENTS
    )]
    Elements {
        /// the value given
        value: usize,
    },
    /// Two options that do not go together.
    #[error("{option} cannot be combined with {other}; {hint}")]
    Conflict {
        /// the option
        option: &'static str,
        /// the option it does not go with
        other: &'static str,
        /// what to do instead
        hint: &'static str,
    },
    /// Nothing to sweep.
    #[error(
        "sweep needs --vary FIELD=START:END:COUNT (or --rerun DIR/sweep.json, or --merge DIR...)"
    )]
    Nothing,
    /// A `sweep.json` (or a part's file) that cannot be read or does not fit.
    #[error("{path}: {message}")]
    Record {
        /// the file
        path: String,
        /// why
        message: String,
    },
    /// Parts that cannot be merged.
    #[error("--merge: {message}")]
    Merge {
        /// why
        message: String,
    },
    /// A result file that cannot be written.
    #[error("cannot write {path}: {message}")]
    Write {
        /// the file
        path: String,
        /// why
        message: String,
    },
    /// A figure that cannot be drawn or written.
    #[error("cannot plot {path}: {message}")]
    Plot {
        /// the file
        path: String,
        /// why
        message: String,
    },
}

/// One varied parameter: COUNT values from START to END (END included),
/// evenly spaced, or geometrically with `log` (then the path steps in ln).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Vary {
    /// the varied parameter
    pub parameter: Parameter,
    /// the first value
    pub start: f64,
    /// the last value (included)
    pub end: f64,
    /// how many values
    pub count: usize,
    /// geometric spacing (the path then steps in ln)
    pub log: bool,
}

impl Vary {
    /// Parse `FIELD=START:END:COUNT` (a trailing `:log` spaces it
    /// geometrically; so does `log`, the `--log` flag).
    pub fn parse(text: &str, log: bool) -> Result<Vary, SweepError> {
        let syntax = || SweepError::Syntax { text: text.into() };
        let (field, range) = text.split_once('=').ok_or_else(syntax)?;
        let parameter: Parameter = field.parse().map_err(|source| SweepError::Parameter {
            text: text.into(),
            source,
        })?;
        let f = parameter.field();
        let mut parts: Vec<&str> = range.split(':').map(str::trim).collect();
        let log = log || parts.last() == Some(&"log");
        if parts.last() == Some(&"log") {
            parts.pop();
        }
        let [start, end, count] = parts[..] else {
            return Err(syntax());
        };
        let number = |what, s: &str| match s.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(SweepError::NotFinite {
                field: f,
                what,
                value: s.into(),
            }),
            Err(_) => Err(syntax()),
        };
        let (start, end) = (number("START", start)?, number("END", end)?);
        let count = match count.parse::<usize>() {
            Ok(n) if (1..=MAX_COUNT).contains(&n) => n,
            _ => {
                return Err(SweepError::Count {
                    field: f,
                    value: count.into(),
                })
            }
        };
        let v = Vary {
            parameter,
            start,
            end,
            count,
            log,
        };
        v.check()?;
        Ok(v)
    }

    /// The checks of [`Vary::parse`] on a spec read back from a record.
    pub fn check(&self) -> Result<(), SweepError> {
        let f = self.parameter.field();
        for (what, x) in [("START", self.start), ("END", self.end)] {
            if !x.is_finite() {
                return Err(SweepError::NotFinite {
                    field: f,
                    what,
                    value: x.to_string(),
                });
            }
            if self.log && x <= 0.0 {
                return Err(SweepError::LogNotPositive {
                    field: f,
                    what,
                    value: x,
                });
            }
        }
        if !(1..=MAX_COUNT).contains(&self.count) {
            return Err(SweepError::Count {
                field: f,
                value: self.count.to_string(),
            });
        }
        if self.count > 1 && self.start == self.end {
            return Err(SweepError::Degenerate {
                field: f,
                value: self.start,
                count: self.count,
            });
        }
        Ok(())
    }

    /// The values, START and END exact, the others rounded to 15
    /// significant digits (0.102, not 0.10200000000000001).
    pub fn values(&self) -> Vec<f64> {
        let tidy = |x: f64| format!("{x:.14e}").parse().unwrap_or(x);
        let n = self.count;
        (0..n)
            .map(|k| {
                if k == 0 {
                    return self.start;
                }
                if k + 1 == n {
                    return self.end;
                }
                let t = k as f64 / (n - 1) as f64;
                tidy(if self.log {
                    (self.start.ln() + t * (self.end.ln() - self.start.ln())).exp()
                } else {
                    self.start + t * (self.end - self.start)
                })
            })
            .collect()
    }

    /// Every value must make a scene of `base`, unless the refusal is
    /// physics (compression, complete wetting): that point is computed as
    /// "no equilibrium" with its reason instead.
    pub fn validate_on(&self, base: &Scene) -> Result<(), SweepError> {
        if let Some((given, value)) = replaced_field(base, self.parameter) {
            return Err(SweepError::ReplacesScene {
                varied: self.parameter.field(),
                given,
                value,
            });
        }
        for v in self.values() {
            if let Err(source) = base.with(self.parameter, v) {
                if source.no_equilibrium().is_none() {
                    return Err(SweepError::Value {
                        field: self.parameter.field(),
                        value: v,
                        source,
                    });
                }
            }
        }
        Ok(())
    }
}

/// The field of `scene` that setting `p` would silently replace:
/// surface.gamma_sl and surface.young_angle_deg are one number written two
/// ways, and the scene gives the other one (`None`: the scene writes `p`
/// itself, or has no `[surface]`).
pub fn replaced_field(scene: &Scene, p: Parameter) -> Option<(&'static str, f64)> {
    let s = scene.surface()?;
    match (p, s.young_angle_deg) {
        (Parameter::GammaSl, Some(deg)) => Some((Parameter::YoungAngleDeg.field(), deg)),
        (Parameter::YoungAngleDeg, None) => Some((Parameter::GammaSl.field(), s.gamma_sl)),
        _ => None,
    }
}

/// The K-th (1-based) of N interleaved parts of a grid's lines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// this part, 1-based
    pub k: usize,
    /// the number of parts
    pub n: usize,
}

impl Shard {
    /// Parse "K/N" for a grid of `lines` lines.
    pub fn parse(text: &str, lines: usize) -> Result<Shard, SweepError> {
        let bad = || SweepError::Shard {
            text: text.into(),
            lines,
        };
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        let s = Shard { k, n };
        s.check(lines).map_err(|_| bad())?;
        Ok(s)
    }

    /// The part is one of 1..=N, and N at most the grid's `lines`.
    pub fn check(&self, lines: usize) -> Result<(), SweepError> {
        if self.k >= 1 && self.k <= self.n && self.n <= lines {
            Ok(())
        } else {
            Err(SweepError::Shard {
                text: self.to_string(),
                lines,
            })
        }
    }

    /// Whether line `i` (0-based) is in this part: lines K-1, K-1+N, ...
    pub fn has(&self, i: usize) -> bool {
        i % self.n == self.k - 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

/// The pair of `--vary` must be two different numbers of the scene.
pub fn check_pair(inner: &Vary, outer: &Vary) -> Result<(), SweepError> {
    use Parameter::{GammaSl, YoungAngleDeg};
    if inner.parameter == outer.parameter {
        return Err(SweepError::SameParameter {
            field: inner.parameter.field(),
        });
    }
    if matches!(
        (inner.parameter, outer.parameter),
        (GammaSl, YoungAngleDeg) | (YoungAngleDeg, GammaSl)
    ) {
        return Err(SweepError::SameNumber);
    }
    let points = inner.count.saturating_mul(outer.count);
    if points > MAX_POINTS {
        return Err(SweepError::TooLarge { points });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_include_both_ends() {
        let v = Vary::parse("drop.volume=0.001:0.1:5", true).unwrap();
        let x = v.values();
        assert_eq!((x[0], x[4]), (0.001, 0.1));
        assert_eq!(x[2], 0.01);
        let v = Vary::parse("drop.volume=0.1:0.15:26", false).unwrap();
        assert_eq!(v.values()[1], 0.102);
        let v = Vary::parse("membrane.pretension = 1 : 2 : 3", false).unwrap();
        assert_eq!(v.values(), vec![1.0, 1.5, 2.0]);
        assert!(Vary::parse("drop.volume=0.1:0.2:3:log", false).unwrap().log);
    }

    #[test]
    fn bad_specs_are_typed() {
        let e = |t: &str, log| Vary::parse(t, log).unwrap_err();
        assert!(matches!(e("drop.volume", false), SweepError::Syntax { .. }));
        assert!(matches!(
            e("drop.size=1:2:3", false),
            SweepError::Parameter { .. }
        ));
        assert!(matches!(
            e("drop.volume=nan:2:3", false),
            SweepError::NotFinite { .. }
        ));
        assert!(matches!(
            e("drop.volume=1:2:0", false),
            SweepError::Count { .. }
        ));
        assert!(matches!(
            e("drop.volume=1:2:100001", false),
            SweepError::Count { .. }
        ));
        assert!(matches!(
            e("gravity.omega2=0:2:3", true),
            SweepError::LogNotPositive { .. }
        ));
        assert!(matches!(
            e("drop.volume=1:1:3", false),
            SweepError::Degenerate { .. }
        ));
    }

    #[test]
    fn shards_interleave() {
        let s = Shard::parse("2/3", 7).unwrap();
        let mine: Vec<usize> = (0..7).filter(|&i| s.has(i)).collect();
        assert_eq!(mine, vec![1, 4]);
        assert!(Shard::parse("0/3", 7).is_err());
        assert!(Shard::parse("4/3", 7).is_err());
        assert!(Shard::parse("1/8", 7).is_err());
    }
}
