//! `fit-image`'s logic beside the fits themselves (elastocap-photo): the
//! frames a list of paths stands for, `--shard` blocks, `--merge` of the
//! parts' outputs, and the writers of a batch's rows (the timeline CSV and
//! the table line).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use elastocap_model::Quantity;
use elastocap_photo::{Estimate, FrameResult};

/// The image files a folder holds (by extension, sorted by name).
pub const EXTENSIONS: [&str; 6] = ["png", "jpg", "jpeg", "tif", "tiff", "bmp"];

/// What `fit-image`'s frame list, shards and parts can get wrong.
#[derive(Debug, thiserror::Error)]
pub enum FitImageError {
    /// A folder that cannot be listed.
    #[error("{}: cannot list the folder ({reason})", path.display())]
    Folder {
        /// The folder.
        path: PathBuf,
        /// The system's reason.
        reason: String,
    },
    /// A folder without image files.
    #[error("{}: the folder holds no image files ({})", path.display(), EXTENSIONS.join(", "))]
    EmptyFolder {
        /// The folder.
        path: PathBuf,
    },
    /// `--shard` not `K/N` with 1 <= K <= N.
    #[error("--shard = {text:?} is not valid; allowed: K/N with 1 <= K <= N (whole numbers)")]
    Shard {
        /// The text given.
        text: String,
    },
    /// A `--merge` part that cannot be read.
    #[error("--merge {}: cannot read it ({reason})", path.display())]
    Unreadable {
        /// The part.
        path: PathBuf,
        /// The system's reason.
        reason: String,
    },
    /// A `--merge` part that is not fit-image's output.
    #[error("--merge {}: not the output of fit-image --json or --jsonl ({reason})", path.display())]
    NotAPart {
        /// The part.
        path: PathBuf,
        /// The parser's reason.
        reason: String,
    },
    /// A frame in two parts.
    #[error(
        "--merge: frame {frame} ({image}) appears in two parts; give each shard's output once"
    )]
    TwiceMerged {
        /// The frame number.
        frame: usize,
        /// Its image.
        image: String,
    },
}

/// The frames named: files as given, folders expanded (their image files
/// sorted by name).
pub fn frames(images: &[PathBuf]) -> Result<Vec<PathBuf>, FitImageError> {
    let mut out = Vec::new();
    for p in images {
        if !p.is_dir() {
            out.push(p.clone());
            continue;
        }
        let listing = std::fs::read_dir(p).map_err(|e| FitImageError::Folder {
            path: p.clone(),
            reason: e.to_string(),
        })?;
        let mut files: Vec<PathBuf> = listing
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|f| f.is_file() && is_image(f))
            .collect();
        files.sort();
        if files.is_empty() {
            return Err(FitImageError::EmptyFolder { path: p.clone() });
        }
        out.extend(files);
    }
    Ok(out)
}

fn is_image(f: &Path) -> bool {
    f.extension()
        .and_then(|x| x.to_str())
        .is_some_and(|x| EXTENSIONS.contains(&x.to_ascii_lowercase().as_str()))
}

/// `K/N` -> the 0-based block [lo, hi) of `n` frames (contiguous blocks).
pub fn shard(text: &str, n: usize) -> Result<(usize, usize), FitImageError> {
    let parsed = text
        .split_once('/')
        .and_then(|(k, m)| {
            Some((
                k.trim().parse::<usize>().ok()?,
                m.trim().parse::<usize>().ok()?,
            ))
        })
        .filter(|&(k, m)| m >= 1 && (1..=m).contains(&k));
    let (k, m) = parsed.ok_or_else(|| FitImageError::Shard {
        text: text.to_string(),
    })?;
    Ok(((k - 1) * n / m, k * n / m))
}

/// The rows of `--json` (an array) or `--jsonl` files, in frame order; a
/// frame in two parts is refused. The fold is not marked here
/// (`elastocap_photo::mark_fold` over the whole series).
pub fn read_parts(parts: &[PathBuf]) -> Result<Vec<FrameResult>, FitImageError> {
    let mut rows: Vec<FrameResult> = Vec::new();
    for p in parts {
        let text = std::fs::read_to_string(p).map_err(|e| FitImageError::Unreadable {
            path: p.clone(),
            reason: e.to_string(),
        })?;
        let parsed: Result<Vec<FrameResult>, String> = if text.trim_start().starts_with('[') {
            serde_json::from_str(&text).map_err(|e| e.to_string())
        } else {
            text.lines()
                .filter(|l| !l.trim().is_empty())
                .map(|l| serde_json::from_str(l).map_err(|e| e.to_string()))
                .collect()
        };
        rows.extend(parsed.map_err(|reason| FitImageError::NotAPart {
            path: p.clone(),
            reason,
        })?);
    }
    rows.sort_by_key(|r| r.frame);
    if let Some(w) = rows.windows(2).find(|w| w[0].frame == w[1].frame) {
        return Err(FitImageError::TwiceMerged {
            frame: w[0].frame,
            image: w[0].image.clone(),
        });
    }
    Ok(rows)
}

fn num(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite())
        .map_or(String::new(), |x| format!("{x}"))
}

fn csv_text(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A timeline column pair: the value's name, its standard error's, and
/// where the row keeps it.
type Column = (
    &'static str,
    &'static str,
    fn(&FrameResult) -> Option<Estimate>,
);

/// The estimates of a row's timeline columns, in order.
const ESTIMATES: [Column; 7] = [
    ("surface_tension_mn_m", "surface_tension_std_error", |r| {
        r.surface_tension_mn_m
    }),
    ("volume_ul", "volume_std_error", |r| r.volume_ul),
    ("area_mm2", "area_std_error", |r| r.area_mm2),
    ("bond", "bond_std_error", |r| r.bond),
    (Quantity::Worthington.name(), "worthington_std_error", |r| {
        r.worthington
    }),
    ("contact_angle_deg", "contact_angle_std_error", |r| {
        r.contact_angle_deg
    }),
    ("tilt_deg", "tilt_std_error", |r| r.tilt_deg),
];

/// A membrane-form parameter's column name and (value, standard error):
/// SI where the scene's `[units]` give it, else the scene's own.
fn parameter_column(name: &str, p: &elastocap_photo::FreeEstimate) -> (String, f64, Option<f64>) {
    match &p.si {
        Some(si) => (si.name.clone(), si.value, si.std_error),
        None => (name.to_string(), p.value, p.std_error),
    }
}

/// The timeline: one CSV row per frame — the estimates and their
/// standard errors, and for the membrane form each `[free]` parameter
/// (its SI name, then `_std_error`; empty at a bound) before the timings.
pub fn timeline(rows: &[FrameResult]) -> String {
    // the membrane form's parameters, in the order they first appear
    let mut parameters: Vec<String> = Vec::new();
    for r in rows {
        for (name, p) in r.parameters.iter().flatten() {
            let column = parameter_column(name, p).0;
            if !parameters.contains(&column) {
                parameters.push(column);
            }
        }
    }
    let mut head = vec!["frame", "image", "time_s", "status", "kind"]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
    for (value, se, _) in ESTIMATES {
        head.extend([value.to_string(), se.to_string()]);
    }
    head.extend(["residual_rms_px", "points", "last_before_fold"].map(String::from));
    for p in &parameters {
        head.extend([p.clone(), format!("{p}_std_error")]);
    }
    head.extend(["fit_ms", "message"].map(String::from));
    let mut out = head.join(",") + "\n";
    for r in rows {
        let mut cells = vec![
            r.frame.to_string(),
            csv_text(&r.image),
            num(r.time_s),
            r.status.clone(),
            r.kind.clone().unwrap_or_default(),
        ];
        for (_, _, of) in ESTIMATES {
            let e = of(r);
            cells.extend([num(e.map(|e| e.value)), num(e.map(|e| e.std_error))]);
        }
        cells.extend([
            num(r.residual_rms_px),
            r.points.map_or(String::new(), |p| p.to_string()),
            r.last_before_fold.map_or(String::new(), |b| b.to_string()),
        ]);
        let own: BTreeMap<String, (f64, Option<f64>)> = r
            .parameters
            .iter()
            .flatten()
            .map(|(name, p)| {
                let (c, v, se) = parameter_column(name, p);
                (c, (v, se))
            })
            .collect();
        for p in &parameters {
            let (v, se) = own.get(p).map_or((None, None), |&(v, se)| (Some(v), se));
            cells.extend([num(v), num(se)]);
        }
        cells.extend([
            format!("{:.1}", r.fit_ms),
            csv_text(r.message.as_deref().unwrap_or("")),
        ]);
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

fn pm(e: Option<Estimate>, digits: usize) -> String {
    e.map_or("-".into(), |e| {
        format!("{:.d$} +- {:.d$}", e.value, e.std_error, d = digits)
    })
}

/// One line of the table `fit-image` prints without `--json`.
pub fn line(r: &FrameResult) -> String {
    if r.status != "converged" {
        return format!(
            "{:>5}  {}  {}: {}",
            r.frame,
            r.image,
            r.status,
            r.message.as_deref().unwrap_or("")
        );
    }
    if let Some(params) = &r.parameters {
        return membrane_line(r, params);
    }
    let shape = match r.kind.as_deref() {
        Some("sessile") => format!("angle {} deg", pm(r.contact_angle_deg, 3)),
        _ => format!("Wo {}", pm(r.worthington, 4)),
    };
    format!(
        "{:>5}  {}  {}  gamma {} mN/m  V {} uL  Bond {}  {}  tilt {} deg  rms {:.4} px  {} pts  {:.0} ms{}{}",
        r.frame,
        r.image,
        r.kind.as_deref().unwrap_or(""),
        pm(r.surface_tension_mn_m, 4),
        pm(r.volume_ul, 5),
        pm(r.bond, 5),
        shape,
        pm(r.tilt_deg, 4),
        r.residual_rms_px.unwrap_or(f64::NAN),
        r.points.unwrap_or(0),
        r.frame_ms,
        if r.last_before_fold == Some(true) { "  LAST BEFORE THE FOLD" } else { "" },
        r.message.as_deref().map_or(String::new(), |m| format!("  ({m})")),
    )
}

/// The membrane form's table line: each `[free]` parameter (SI where the
/// scene's `[units]` give it), the angle at the line, tilt and residual.
fn membrane_line(
    r: &FrameResult,
    params: &BTreeMap<String, elastocap_photo::FreeEstimate>,
) -> String {
    let free: Vec<String> = params
        .iter()
        .map(|(name, p)| {
            let unit = p.si.as_ref().map_or("", |si| si.unit.as_str());
            let (name, value, se) = parameter_column(name, p);
            match se {
                Some(e) => format!("{name} {} {unit}", pm(Some(Estimate::new(value, e)), 6)),
                None => format!("{name} {value} {unit} (at a bound)"),
            }
        })
        .collect();
    format!(
        "{:>5}  {}  membrane  {}  theta_d {} deg  tilt {} deg  rms {:.4} px  {} pts  {:.0} ms",
        r.frame,
        r.image,
        free.join("  "),
        pm(r.contact_angle_deg, 3),
        pm(r.tilt_deg, 4),
        r.residual_rms_px.unwrap_or(f64::NAN),
        r.points.unwrap_or(0),
        r.frame_ms,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use elastocap_photo::{FreeEstimate, SiEstimate};

    fn membrane_row(frame: usize, t0: f64, at_bound: bool) -> FrameResult {
        let si = SiEstimate {
            name: "membrane.pretension_n_m".into(),
            value: 0.15 * t0,
            std_error: (!at_bound).then_some(1e-5),
            unit: "N/m".into(),
        };
        let p = FreeEstimate {
            value: t0,
            std_error: (!at_bound).then_some(1e-4),
            at_bound,
            start: 1.0,
            si: Some(si),
        };
        FrameResult {
            image: format!("f{frame}.png"),
            frame,
            status: "converged".into(),
            kind: Some("membrane".into()),
            parameters: Some(BTreeMap::from([("membrane.pretension".to_string(), p)])),
            ..Default::default()
        }
    }

    #[test]
    fn the_timeline_keeps_its_columns_and_adds_the_membrane_parameters() {
        let plain = FrameResult {
            image: "a,b.png".into(),
            status: "refused".into(),
            message: Some("too \"round\"".into()),
            ..Default::default()
        };
        let t = timeline(std::slice::from_ref(&plain));
        assert_eq!(
            t.lines().next().unwrap(),
            "frame,image,time_s,status,kind,surface_tension_mn_m,surface_tension_std_error,\
             volume_ul,volume_std_error,area_mm2,area_std_error,bond,bond_std_error,worthington,\
             worthington_std_error,contact_angle_deg,contact_angle_std_error,tilt_deg,\
             tilt_std_error,residual_rms_px,points,last_before_fold,fit_ms,message"
        );
        assert!(t
            .lines()
            .nth(1)
            .unwrap()
            .starts_with("0,\"a,b.png\",,refused,"));
        assert!(t.ends_with(",0.0,\"too \"\"round\"\"\"\n"), "{t}");
        let t = timeline(&[
            membrane_row(0, 2.0, false),
            plain,
            membrane_row(2, 3.0, true),
        ]);
        let lines: Vec<&str> = t.lines().collect();
        let head: Vec<&str> = lines[0].split(',').collect();
        let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
        let (v, se) = (
            col("membrane.pretension_n_m"),
            col("membrane.pretension_n_m_std_error"),
        );
        assert_eq!(se, v + 1);
        assert_eq!(col("fit_ms"), se + 1);
        let cells = |k: usize| lines[k].split(',').map(String::from).collect::<Vec<_>>();
        assert!((cells(1)[v].parse::<f64>().unwrap() - 0.3).abs() < 1e-15);
        assert_eq!(cells(1)[se], "0.00001");
        assert_eq!((cells(2)[v].as_str(), cells(2)[se].as_str()), ("", ""));
        // at a bound: the value, no standard error
        assert!((cells(3)[v].parse::<f64>().unwrap() - 0.45).abs() < 1e-15);
        assert_eq!(cells(3)[se], "");
        assert!(line(&membrane_row(2, 3.0, true)).contains("(at a bound)"));
    }

    #[test]
    fn shards_are_contiguous_blocks_and_bad_ones_are_refused() {
        let blocks: Vec<_> = (1..=3)
            .map(|k| shard(&format!("{k}/3"), 10).unwrap())
            .collect();
        assert_eq!(blocks, [(0, 3), (3, 6), (6, 10)]);
        for bad in ["0/3", "4/3", "1/0", "a/b", "3"] {
            let e = shard(bad, 10).unwrap_err().to_string();
            assert!(
                e.starts_with("--shard = ") && e.contains("1 <= K <= N"),
                "{e}"
            );
        }
    }

    #[test]
    fn a_frame_in_two_parts_is_refused() {
        let dir = std::env::temp_dir().join(format!("elastocap-app-parts-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (a, b) = (dir.join("a.jsonl"), dir.join("b.json"));
        let row = |k| serde_json::to_string(&membrane_row(k, 2.0, false)).unwrap();
        std::fs::write(&a, format!("{}\n{}\n", row(1), row(0))).unwrap();
        std::fs::write(&b, format!("[{}]", row(2))).unwrap();
        let rows = read_parts(&[a.clone(), b.clone()]).unwrap();
        assert_eq!(rows.iter().map(|r| r.frame).collect::<Vec<_>>(), [0, 1, 2]);
        let e = read_parts(&[a.clone(), a]).unwrap_err();
        assert!(
            matches!(e, FitImageError::TwiceMerged { frame: 0, .. }),
            "{e}"
        );
        std::fs::write(&b, "not json").unwrap();
        let e = read_parts(&[b]).unwrap_err().to_string();
        assert!(e.contains("not the output of fit-image"), "{e}");
    }
}
