//! `sweep --hysteresis`: a drop's volume path with contact-angle hysteresis
//! (stick-slide, issue 20), in the order the values are given — shrinking
//! for evaporation, growing for inflation, a reversing path as segments
//! `drop.volume=0.05:0.02:30;0.02:0.06:40`. The line stays pinned while its
//! pinning force lies in [f_R, f_A] and slides at the bound it reaches;
//! every row says `contact_state`. Solved by the finite elements
//! (`elastocap_fe::hysteresis_path`: the pin's multiplier, the sliding
//! state held at the bound's force); the shooting's path is the
//! cross-check in the tests (docs/pinned.md).

use std::path::Path;

use elastocap_fe::hysteresis_path::hysteresis_path;
use elastocap_fe::{Settings, SolveError, Solver};
use elastocap_model::{Quantity, Report, Scene};

use super::args::{Args, DEFAULT_OUT};
use super::spec::MAX_COUNT;
use crate::output::{self, AppError, CommandResult, Exit, Output};

/// The volumes of `FIELD=SEG;SEG;...`, each SEG `START:END:COUNT`
/// (linear, COUNT >= 2), a segment's first value dropped when it repeats
/// the previous segment's last.
pub fn volumes(spec: &str) -> Result<Vec<f64>, String> {
    let Some(list) = spec.strip_prefix("drop.volume=") else {
        return Err(format!(
            "--vary {spec}: --hysteresis follows a volume path; allowed: \
             --vary drop.volume=START:END:COUNT[;START:END:COUNT...]"
        ));
    };
    let mut out: Vec<f64> = Vec::new();
    for seg in list.split(';') {
        let parts: Vec<&str> = seg.split(':').map(str::trim).collect();
        let parsed = match parts.as_slice() {
            [a, b, n] => a
                .parse::<f64>()
                .ok()
                .zip(b.parse::<f64>().ok())
                .zip(n.parse::<usize>().ok()),
            _ => None,
        };
        let Some(((a, b), n)) = parsed.filter(|&((a, b), n)| {
            a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0 && (2..=MAX_COUNT).contains(&n)
        }) else {
            return Err(format!(
                "--vary drop.volume={list}: segment `{seg}` is not START:END:COUNT with positive \
                 volumes and 2 <= COUNT <= {}; allowed: e.g. drop.volume=0.05:0.02:30;0.02:0.06:40",
                MAX_COUNT
            ));
        };
        for k in 0..n {
            let v = a + (b - a) * k as f64 / (n - 1) as f64;
            if k == 0 && out.last().is_some_and(|&l| (l - v).abs() <= 1e-14 * v) {
                continue;
            }
            out.push(v);
        }
    }
    Ok(out)
}

/// A column of a hysteresis path's CSV: a quantity, the contact line's
/// state, or a quantity's error estimate (`<name>_error`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    /// a report's quantity
    Value(Quantity),
    /// the contact line's state (pinned, receding, advancing)
    ContactState,
    /// a quantity's error estimate
    Error(Quantity),
}

impl Column {
    /// The CSV header.
    pub fn name(self) -> String {
        match self {
            Column::Value(q) => q.name().into(),
            Column::ContactState => "contact_state".into(),
            Column::Error(q) => format!("{q}_error"),
        }
    }

    /// The cell of report `r` (a NaN is an empty cell).
    fn cell(self, r: &Report) -> String {
        let x = match self {
            Column::Value(q) => r.value(q),
            Column::ContactState => return r.contact_state().to_string(),
            Column::Error(q) => r.error_of(q),
        };
        if x.is_nan() {
            String::new()
        } else {
            format!("{x:.12e}")
        }
    }
}

/// The CSV columns of a hysteresis path.
pub const COLUMNS: [Column; 9] = [
    Column::Value(Quantity::Volume),
    Column::ContactState,
    Column::Value(Quantity::ThetaD),
    Column::Value(Quantity::ContactRadius),
    Column::Value(Quantity::ContactReference),
    Column::Value(Quantity::PinningForce),
    Column::Value(Quantity::StretchJumpSigned),
    Column::Value(Quantity::Energy),
    Column::Error(Quantity::ThetaD),
];

fn cells(r: &Report) -> Vec<String> {
    COLUMNS.map(|c| c.cell(r)).to_vec()
}

/// `sweep --hysteresis`: success when every volume was reached, no
/// equilibrium when the path ended early (the reason said); bad input.
pub fn run(args: &Args) -> CommandResult {
    let refused = [
        ("--log", args.log),
        ("--through-folds", args.through_folds),
        ("--shard", args.shard.is_some()),
        ("--merge", !args.merge.is_empty()),
        ("--rerun", args.rerun.is_some()),
        ("--plot", args.plot.is_some()),
        ("--elements", args.elements.is_some()),
        ("--threads", args.threads.is_some()),
    ];
    if let Some((flag, _)) = refused.iter().find(|f| f.1) {
        return Err(AppError::BadInput(format!(
            "sweep --hysteresis {flag}: a hysteresis path is one volume path; \
             allowed with it: SCENE, one --vary drop.volume=..., --out, --json"
        )));
    }
    let spec = match args.vary.as_slice() {
        [one] => one,
        _ => return Err(AppError::BadInput(
            "sweep --hysteresis: give one --vary drop.volume=START:END:COUNT[;...] (a grid has \
                 no hysteresis path)"
                .into(),
        )),
    };
    let vs = volumes(spec).map_err(AppError::BadInput)?;
    let scene = crate::load::scene(&args.scene, crate::load::Overrides::default())?;
    if scene.hysteresis().is_none() || scene.is_needle() {
        return Err(AppError::BadInput(
            "sweep --hysteresis: the scene has no [contact] receding_angle_deg / \
             advancing_angle_deg on a membrane or a rigid plane; allowed: such a scene \
             (data/scenes/pinned/hysteresis-plane.toml)"
                .into(),
        ));
    }
    let mut solver = Solver::new(Settings::default()).expect("default settings are valid");
    let path = match hysteresis_path(&mut solver, &scene, &vs) {
        Ok(p) => p,
        Err(e @ SolveError::Request { .. }) => {
            return Err(AppError::BadInput(format!("sweep --hysteresis: {e}")))
        }
        Err(e) => return Err(AppError::Failed(format!("sweep --hysteresis: {e}"))),
    };
    let end = path.end.as_ref().map(|e| {
        format!(
            "the path ended after {} of {} volumes: {e}",
            path.rows.len(),
            vs.len()
        )
    });
    let json = serde_json::json!({
        "solver": "fe",
        "hysteresis": true,
        "vary": spec,
        "scene": scene_text(&scene),
        "volumes": vs,
        "complete": end.is_none(),
        "end_message": end,
        "rows": path.rows,
    });
    let mut csv = COLUMNS.map(Column::name).join(",") + "\n";
    for r in &path.rows {
        csv.push_str(&cells(r).join(","));
        csv.push('\n');
    }
    let out_dir = match (&args.out, args.json) {
        (Some(d), _) => Some(d.clone()),
        (None, false) => Some(DEFAULT_OUT.into()),
        (None, true) => None,
    };
    if let Some(dir) = &out_dir {
        if let Err(e) = write(dir, &csv, &json) {
            return Err(AppError::BadInput(format!("--out {}: {e}", dir.display())));
        }
    }
    let mut o = Output::new();
    if args.json {
        o.push(&output::json(&json));
    } else {
        o.line(&format!("{:<26} fe", "solver"));
        o.line(&format!(
            "{:>14} {:>10} {:>14} {:>14} {:>14} {:>14} {:>14}",
            "V", "state", "theta_d [deg]", "a", "A", "f", "jump (signed)"
        ));
        for r in &path.rows {
            let c = r.contact;
            o.line(&format!(
                "{:>14.8} {:>10} {:>14.8} {:>14.10} {:>14.10} {:>14.8} {:>14.6e}",
                r.volume,
                r.contact_state().as_str(),
                r.theta_d_deg,
                r.contact_radius,
                r.contact_reference,
                c.map_or(f64::NAN, |c| c.pinning_force),
                c.map_or(f64::NAN, |c| c.stretch_jump_signed),
            ));
        }
        if let Some(dir) = &out_dir {
            o.line(&format!(
                "wrote {0}/sweep.csv and {0}/sweep.json",
                dir.display()
            ));
        }
    }
    Ok(match end {
        Some(m) => o.ended(Exit::NoEquilibrium, m),
        None => o,
    })
}

fn scene_text(scene: &Scene) -> serde_json::Value {
    scene.to_toml_string().into()
}

fn write(dir: &Path, csv: &str, json: &serde_json::Value) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    std::fs::write(dir.join("sweep.csv"), csv)?;
    std::fs::write(dir.join("sweep.json"), output::json(json))
}
