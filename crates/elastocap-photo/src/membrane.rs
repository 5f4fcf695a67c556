//! The membrane form of fit-image: a drop on (or under) a clamped
//! pre-stretched membrane, its scene's `[free]` parameters (as `infer`
//! reads them: the measured file's `[free]` table, bounds, the physical
//! constraints) and the image's own unknowns (the axis column, the clamp
//! plane's row, the tilt, the film's apparent half-thickness) fitted by
//! orthogonal distance from the edge points to the side view of the
//! forward FE solution ([`crate::membrane_view`]).
//!
//! - the forward model: one `elastocap_fe::Solver`, warm-started between
//!   the steps; its Jacobian columns from the solver's sensitivities (the
//!   KKT system's implicit derivative, the nodes' tangents) carried through
//!   the view by central differences of the (cheap) geometry, the image
//!   unknowns' columns by central differences of the placement;
//! - the steps: bounded Gauss–Newton / Levenberg–Marquardt, each the
//!   clarabel QP of `elastocap_infer::step` under the `[free]` bounds, the
//!   physical constraints (`elastocap_infer::free`) and a trust-region box;
//! - outliers (> [`crate::shape_fit::OUTLIER_SD`] robust sd) left out and
//!   the fit repeated; the polish: the unknowns rounded to a fixed grid,
//!   a fresh (cold) solve there and [`crate::lm::POLISH_STEPS`]
//!   Gauss–Newton steps, so the same frame gives the same bits whatever
//!   the start (a batch's warm start included);
//! - standard errors: `C = c s^2 (J^T J)^-1` on the free subspace, s^2 the
//!   residual noise, c the correlation inflation of [`crate::shape_fit`];
//!   a set-up the image cannot determine is refused with `infer`'s
//!   identifiability rule (the worst-determined combination's standard
//!   error against the parameters' physical ranges).
//!
//! docs/photographs.md ("Drops on a membrane") describes it.

use std::collections::BTreeMap;
use std::time::Instant;

use elastocap_fe::curve_sensitivity::curve_derivatives;
use elastocap_fe::{Settings, Solution, Solver};
use elastocap_image::{Branch, Outline, Point};
use elastocap_infer::covariance::{covariance, Covariance};
use elastocap_infer::free::{Constraint, Setup};
use elastocap_infer::identifiability;
use elastocap_infer::measured::Measured;
use elastocap_infer::step::solve_step;
use elastocap_model::units::Units;
use elastocap_model::{Parameter, Quantity, Scene};
use nalgebra::DMatrix;

use crate::error::PhotoError;
use crate::membrane_view::{residuals, Part, Placement, View, IMAGE_NAMES, IMAGE_UNKNOWNS};
use crate::result::{Estimate, FrameResult, FreeEstimate, SiEstimate};
use crate::shape_fit::{density, inflation, OUTLIER_FLOOR_PX, OUTLIER_SD};

/// Largest |tilt| fitted, rad (20 deg).
pub const MAX_TILT: f64 = 0.35;
/// Largest apparent film half-thickness, px.
pub const MAX_HALF_PX: f64 = 25.0;
/// A fit whose residual RMS exceeds this, px, misses the edges: failed.
pub const MAX_RMS_PX: f64 = 1.0;
/// Fewest edge points on each edge of the band for its thickness to be fitted.
pub const MIN_EDGE_POINTS: usize = 30;
/// A step smaller than this many standard errors in every unknown ends the fit.
pub const STEP_TOLERANCE: f64 = 1e-4;
/// The image unknowns' physical ranges (the identifiability rule and the
/// trust region): px, px, rad, px.
pub const IMAGE_RANGES: [f64; IMAGE_UNKNOWNS] = [50.0, 50.0, 0.05, 5.0];
/// The polish's grid: scene values to this relative step; the image
/// unknowns to 1e-5 px, 1e-8 rad, 1e-5 px.
pub const GRID_RELATIVE: f64 = 1e-9;
/// The image unknowns' polish grid.
pub const GRID_IMAGE: [f64; IMAGE_UNKNOWNS] = [1e-5, 1e-5, 1e-8, 1e-5];

/// A membrane scene and its `[free]` unknowns, ready to fit frames.
#[derive(Clone, Debug)]
pub struct MembraneSetup {
    /// The unknowns (infer's), the scene they act on, the constraints.
    pub setup: Setup,
    /// The scene's SI scales.
    pub units: Units,
    /// The frame's scale, px/mm.
    pub px_per_mm: f64,
    /// LM iterations at most.
    pub max_iterations: usize,
}

impl MembraneSetup {
    /// The set-up from the files the membrane form names: `scene` (a
    /// membrane scene with `[units]`, read once: its scene and its SI
    /// scales) and `measured` (its `[free]`; [`Measured::for_image`]), at
    /// `px_per_mm`. The CLI's `--scene`, `--measured`, `--px-per-mm` and
    /// Python's `fit_image(scene=, measured=, px_per_mm=)`.
    pub fn from_files(
        scene: &std::path::Path,
        measured: &std::path::Path,
        px_per_mm: Option<f64>,
    ) -> Result<MembraneSetup, PhotoError> {
        let input =
            |flag: &'static str, path: &std::path::Path, message: String| PhotoError::Input {
                flag,
                path: path.display().to_string(),
                message,
            };
        // read once (at most a scene file's size), the `[units]` beside the scene
        let file = elastocap_model::SceneFile::read(scene).map_err(|e| match e {
            elastocap_model::SceneError::Io { message, .. } => {
                input("--scene", scene, format!("cannot read it ({message})"))
            }
            e => input("--scene", scene, e.to_string()),
        })?;
        let (sc, units) = (file.scene, file.units.map(|c| c.units));
        let m = Measured::for_image(measured, units.as_ref())
            .map_err(|e| input("--measured", measured, e.to_string()))?;
        MembraneSetup::new(&sc, units.as_ref(), &m, px_per_mm)
    }

    /// The set-up of `scene` (with its `[units]`: the scale needs r0 in
    /// metres) and `measured` (its `[free]`; see
    /// [`Measured::for_image`]), at `px_per_mm`.
    pub fn new(
        scene: &Scene,
        units: Option<&Units>,
        measured: &Measured,
        px_per_mm: Option<f64>,
    ) -> Result<MembraneSetup, PhotoError> {
        let bad = |field: &'static str, value: String, allowed: &'static str| PhotoError::Setting {
            field,
            value,
            allowed,
        };
        if scene.membrane().is_none() {
            return Err(bad(
                "--scene",
                "a rigid [substrate]".into(),
                "a membrane scene (a drop on a rigid plane or a needle is fitted without --scene)",
            ));
        }
        if let Some(f) = scene.fe_unsupported() {
            return Err(bad(
                "--scene",
                f.to_string(),
                "a free contact line (the FE solver does not fit a pinned line yet)",
            ));
        }
        let units = units.copied().ok_or_else(|| {
            bad(
                "--scene",
                "no [units] table".into(),
                "a scene with [units] (r0_m, gamma_n_m, rho_kg_m3): the frame's scale \
                 (--px-per-mm) places its lengths by the clamp radius r0",
            )
        })?;
        let s = px_per_mm.ok_or_else(|| {
            bad(
                "--px-per-mm",
                "none".into(),
                "the frame's scale in px/mm (required with --scene)",
            )
        })?;
        if !(s > 0.0 && s < 1e7) {
            return Err(bad(
                "--px-per-mm",
                s.to_string(),
                "a scale in px/mm, 0 < s < 1e7",
            ));
        }
        let setup = Setup::new(scene, measured).map_err(|e| PhotoError::Setting {
            field: "--measured",
            value: e.to_string(),
            allowed:
                "a [free] table and scene overrides that fit the scene (see `elastocap infer`)",
        })?;
        if setup.unknowns.is_empty() {
            return Err(bad(
                "--measured",
                "an empty [free] table".into(),
                "at least one free parameter, e.g. \"membrane.pretension_n_m\" = []",
            ));
        }
        Ok(MembraneSetup {
            setup,
            units,
            px_per_mm: s,
            max_iterations: 60,
        })
    }

    /// px per scene length unit (r0).
    pub fn scale(&self) -> f64 {
        self.px_per_mm * self.units.r0_m * 1e3
    }

    fn scene_unknowns(&self) -> usize {
        self.setup.unknowns.len()
    }

    /// The names of all unknowns, the scene's first.
    pub fn names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.setup.unknowns.iter().map(|u| u.name.clone()).collect();
        v.extend(IMAGE_NAMES.iter().map(|s| s.to_string()));
        v
    }
}

/// The forward model on one frame's edge points.
struct Model<'a> {
    ms: &'a MembraneSetup,
    points: Vec<(Point, Part)>,
    solver: Solver,
    last: Option<(Vec<f64>, Solution)>,
    solves: usize,
}

/// The model at one vector of unknowns.
#[derive(Clone)]
struct Eval {
    x: Vec<f64>,
    sol: Solution,
    r: Vec<f64>,
}

impl Eval {
    fn cost(&self) -> f64 {
        0.5 * self.r.iter().map(|v| v * v).sum::<f64>()
    }
}

fn fe_settings() -> Settings {
    elastocap_infer::residuals::settings()
}

/// The drop and the membrane (centre -> clamp) of a solution.
fn curves(sol: &Solution) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let c = sol.mesh().curves(sol.u());
    let mut m = c.wet.clone();
    m.extend_from_slice(&c.dry[1..]);
    (c.drop, m)
}

impl Model<'_> {
    fn placement(&self, x: &[f64]) -> Placement {
        Placement::new(self.ms.scale(), &x[self.ms.scene_unknowns()..])
    }

    fn solve(&mut self, xs: &[f64]) -> Result<Solution, String> {
        if let Some((x, s)) = &self.last {
            if x.as_slice() == xs {
                return Ok(s.clone());
            }
        }
        let scene = self
            .ms
            .setup
            .scene_at(xs, 0)
            .map_err(|e| format!("the parameters leave the scene's valid range: {e}"))?;
        self.solves += 1;
        let sol = self
            .solver
            .update_scene(&scene)
            .map_err(|e| e.to_string())?;
        if !sol.converged() {
            return Err(match &sol.outcome().reason() {
                Some(r) => format!("no equilibrium: {r}"),
                None => format!("the forward solve ended {}", sol.status()),
            });
        }
        let (_, m) = curves(&sol);
        if m.windows(2).any(|w| w[1][0] <= w[0][0]) {
            return Err(
                "the membrane folds back over itself (not a graph over r): its side \
                        view is not built for it"
                    .into(),
            );
        }
        self.last = Some((xs.to_vec(), sol.clone()));
        Ok(sol)
    }

    fn view(&self, sol: &Solution, place: &Placement) -> View {
        let (d, m) = curves(sol);
        View::new(&d, &m, place.half_px / place.scale)
    }

    fn evaluate(&mut self, x: &[f64]) -> Result<Eval, String> {
        let n = self.ms.scene_unknowns();
        let sol = self.solve(&x[..n])?;
        let place = self.placement(x);
        let r = residuals(&self.view(&sol, &place), &place, &self.points);
        if r.iter().any(|v| !v.is_finite()) {
            return Err("a residual is not finite".into());
        }
        Ok(Eval {
            x: x.to_vec(),
            sol,
            r,
        })
    }

    /// The Jacobian's columns `cols` at `e`.
    fn jacobian(&mut self, e: &Eval, cols: &[usize]) -> Result<DMatrix<f64>, String> {
        let n = self.ms.scene_unknowns();
        let mut j = DMatrix::zeros(self.points.len(), cols.len());
        let place = self.placement(&e.x);
        let (d0, m0) = curves(&e.sol);
        for (c, &k) in cols.iter().enumerate() {
            let col: Vec<f64> = if k < n {
                let u = &self.ms.setup.unknowns[k];
                let sens = self
                    .solver
                    .sensitivity(&e.sol, u.parameter)
                    .map_err(|err| format!("the sensitivity to {}: {err}", u.name))?;
                let d = curve_derivatives(&e.sol, &sens);
                let mut dm = d.wet.clone();
                dm.extend_from_slice(&d.dry[1..]);
                let size = d
                    .drop
                    .iter()
                    .chain(&dm)
                    .fold(0.0f64, |a, p| a.max(p[0].abs()).max(p[1].abs()));
                let h = if size > 0.0 { 1e-6 / size } else { 1.0 };
                let moved = |sign: f64| -> Vec<f64> {
                    let shift = |c: &[[f64; 2]], dc: &[[f64; 2]]| -> Vec<[f64; 2]> {
                        c.iter()
                            .zip(dc)
                            .map(|(p, q)| [p[0] + sign * h * q[0], p[1] + sign * h * q[1]])
                            .collect()
                    };
                    let v = View::new(
                        &shift(&d0, &d.drop),
                        &shift(&m0, &dm),
                        place.half_px / place.scale,
                    );
                    residuals(&v, &place, &self.points)
                };
                let (p, m) = (moved(1.0), moved(-1.0));
                p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect()
            } else {
                let i = k - n;
                let h = [1e-4, 1e-4, 1e-7, 1e-4][i];
                let view = self.view(&e.sol, &place);
                let at = |sign: f64| {
                    let mut q = e.x[n..].to_vec();
                    q[i] += sign * h;
                    let pl = Placement::new(place.scale, &q);
                    // the film's thickness moves the envelopes
                    let v = if i == 3 {
                        self.view(&e.sol, &pl)
                    } else {
                        view.clone()
                    };
                    residuals(&v, &pl, &self.points)
                };
                let (p, m) = (at(1.0), at(-1.0));
                p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect()
            };
            if col.iter().any(|v| !v.is_finite()) {
                return Err(format!(
                    "the Jacobian column of {} is not finite",
                    self.ms.names()[k]
                ));
            }
            for (i, v) in col.into_iter().enumerate() {
                j[(i, c)] = v;
            }
        }
        Ok(j)
    }

    /// The constraints on a step of the unknowns `cols` at `x`.
    fn constraints(&self, x: &[f64], cols: &[usize]) -> Vec<Constraint> {
        let n = self.ms.scene_unknowns();
        let mut out: Vec<Constraint> = if cols.first().is_some_and(|&k| k < n) {
            self.ms.setup.constraints(&x[..n])
        } else {
            Vec::new()
        };
        let mut bound = |k: usize, lo: f64, hi: f64| {
            if let Some(c) = cols.iter().position(|&q| q == k) {
                out.push(Constraint {
                    label: format!("{} >= {lo}", self.ms.names()[k]),
                    value: x[k] - lo,
                    coeffs: vec![(c, 1.0)],
                    at: Some(lo),
                });
                out.push(Constraint {
                    label: format!("{} <= {hi}", self.ms.names()[k]),
                    value: hi - x[k],
                    coeffs: vec![(c, -1.0)],
                    at: Some(hi),
                });
            }
        };
        bound(n + 2, -MAX_TILT, MAX_TILT);
        bound(n + 3, 0.0, MAX_HALF_PX);
        out
    }

    fn ranges(&self, x: &[f64], cols: &[usize]) -> Vec<f64> {
        let n = self.ms.scene_unknowns();
        let scene = self.ms.setup.ranges(&x[..n]);
        cols.iter()
            .map(|&k| if k < n { scene[k] } else { IMAGE_RANGES[k - n] })
            .collect()
    }
}

/// How the loop ended.
struct Loop {
    e: Eval,
    iterations: usize,
}

fn std_errors(
    j: &DMatrix<f64>,
    r: &[f64],
    active: &[Vec<(usize, f64)>],
) -> Option<Vec<Option<f64>>> {
    let dof = r.len().saturating_sub(j.ncols()).max(1);
    let s2 = r.iter().map(|v| v * v).sum::<f64>() / dof as f64;
    let s = s2.sqrt().max(1e-12);
    covariance(&(j / s), active).map(|c| c.std_error)
}

/// Bounded LM over the unknowns `cols` from `e` (the others held).
fn lm(
    model: &mut Model,
    mut e: Eval,
    cols: &[usize],
    max_iterations: usize,
) -> Result<Loop, String> {
    let k = cols.len();
    let mut j = model.jacobian(&e, cols)?;
    let mut scale: Vec<f64> = (0..k).map(|c| j.column(c).norm().max(1e-12)).collect();
    let mut radius = (0.5 * (2.0 * e.cost()).sqrt()).max(1.0);
    let mut mu = 1e-6;
    let mut frac = 0.1;
    let mut iterations = 0;
    loop {
        let cons = model.constraints(&e.x, cols);
        let ranges = model.ranges(&e.x, cols);
        let radii: Vec<f64> = (0..k)
            .map(|c| radius.min(frac * ranges[c] * scale[c]))
            .collect();
        let step = match solve_step(&j, &e.r, &cons, &scale, &radii, mu) {
            Ok(s) => s,
            // clarabel can stall on a badly scaled box: a smaller one, more damping
            Err(err) if radius > 1e-8 => {
                log::debug!("membrane fit: step QP failed ({err}); shrinking the trust region");
                radius *= 0.25;
                frac = (0.25 * frac).max(1e-6);
                mu *= 4.0;
                continue;
            }
            Err(err) => return Err(err.to_string()),
        };
        let active: Vec<Vec<(usize, f64)>> = step
            .active
            .iter()
            .map(|&(i, _)| cons[i].coeffs.clone())
            .collect();
        let sigma = std_errors(&j, &e.r, &active);
        let negligible = (0..k).all(|c| {
            let d = step.d[c].abs();
            match sigma.as_ref().and_then(|s| s[c]) {
                Some(s) => d <= STEP_TOLERANCE * s,
                None => d <= 1e-12 * (1.0 + e.x[cols[c]].abs()),
            }
        });
        let cost = e.cost();
        if (negligible && !step.box_active) || step.predicted <= 1e-13 * (1.0 + cost) {
            return Ok(Loop { e, iterations });
        }
        if iterations >= max_iterations {
            return Err(format!(
                "the fit reached its iteration limit ({max_iterations}) before converging"
            ));
        }
        iterations += 1;
        let mut xn = e.x.clone();
        for c in 0..k {
            xn[cols[c]] += step.d[c];
        }
        for &(i, _) in &step.active {
            if let [(c, _)] = cons[i].coeffs.as_slice() {
                if let Some(at) = cons[i].at {
                    xn[cols[*c]] = at;
                }
            }
        }
        let dmax = (0..k).fold(0.0f64, |m, c| m.max((step.d[c] * scale[c]).abs()));
        let trial = model.evaluate(&xn);
        let rho = match &trial {
            Ok(t) => (cost - t.cost()) / step.predicted,
            Err(_) => f64::NEG_INFINITY,
        };
        if rho > 1e-4 {
            let t = trial.expect("accepted");
            j = model.jacobian(&t, cols)?;
            e = t;
            for (c, s) in scale.iter_mut().enumerate() {
                *s = s.max(j.column(c).norm());
            }
            if rho > 0.75 {
                mu = (mu / 3.0).max(1e-12);
                if step.box_active {
                    radius *= 2.0;
                    frac = (2.0 * frac).min(0.5);
                }
            } else if rho < 0.25 {
                radius = 0.25 * dmax;
                frac = (0.5 * frac).max(1e-6);
                mu *= 2.0;
            }
        } else {
            if let Err(why) = &trial {
                if radius < 1e-10 {
                    return Err(format!("the forward solve failed near the fit: {why}"));
                }
            }
            radius = 0.25 * dmax;
            frac = (0.25 * frac).max(1e-6);
            mu *= 4.0;
        }
        if radius < 1e-12 {
            return Ok(Loop { e, iterations });
        }
    }
}

/// `x` on the polish grid.
fn rounded(x: &[f64], n: usize) -> Vec<f64> {
    x.iter()
        .enumerate()
        .map(|(k, &v)| {
            let g = if k < n {
                let e = v.abs().max(1e-300).log10().floor();
                GRID_RELATIVE * 10f64.powf(e)
            } else {
                GRID_IMAGE[k - n]
            };
            (v / g).round() * g
        })
        .collect()
}

/// A membrane frame's fit.
#[derive(Clone, Debug)]
pub struct MembraneFit {
    /// The reported row.
    pub result: FrameResult,
    /// All unknowns (the scene's, then the image's: x0, y0 px, tilt rad,
    /// half-thickness px): the next frame's start.
    pub x: Vec<f64>,
    /// The fitted curves in frame px: the drop, the band's top and bottom.
    pub curves_px: Vec<Vec<Point>>,
}

/// The edge points of `outline` the model matches: the drop's, and the
/// membrane's by the band's edge their outward normal faces (up: the top).
fn edge_points(outline: &Outline) -> Vec<(Point, Part)> {
    let down = outline.axis.down;
    outline
        .points
        .iter()
        .filter_map(|p| match p.branch {
            Branch::DropLeft | Branch::DropRight => Some((p.point(), Part::Drop)),
            Branch::Membrane if p.nx * down.x + p.ny * down.y < 0.0 => Some((p.point(), Part::Top)),
            Branch::Membrane => Some((p.point(), Part::Bottom)),
            _ => None,
        })
        .collect()
}

/// Fit the membrane scene of `ms` to `outline` (found with
/// `Expect::Membrane`). `guess`: a previous frame's unknowns (the result
/// does not depend on it: the polish).
pub fn fit_membrane(
    outline: &Outline,
    ms: &MembraneSetup,
    guess: Option<&[f64]>,
) -> Result<MembraneFit, PhotoError> {
    let t0 = Instant::now();
    let image = outline.image.clone();
    let failed = |reason: String| PhotoError::FitFailed {
        image: image.clone(),
        reason,
    };
    let n = ms.scene_unknowns();
    let points = edge_points(outline);
    check_size(outline, &points)?;
    let mut model = Model {
        ms,
        points,
        solver: Solver::new(fe_settings()).expect("valid settings"),
        last: None,
        solves: 0,
    };
    let x0 = start(&mut model, outline, guess).map_err(|e| failed(format!("at the start: {e}")))?;
    let fitted = fit_unknowns(&mut model, x0).map_err(failed)?;
    let cols = &fitted.cols;
    let polished = polish(&mut model, &fitted.x, cols).map_err(failed)?;
    let e = &polished.e;
    // the covariance: c s^2 (J^T J)^-1 on the free subspace
    let np = e.r.len();
    if np <= cols.len() + 5 {
        return Err(failed(format!("only {np} edge points fit the model")));
    }
    let ss: f64 = e.r.iter().map(|v| v * v).sum();
    let rms = (ss / np as f64).sqrt();
    if rms > MAX_RMS_PX {
        return Err(failed(format!(
            "the fitted drop and membrane miss the edge points by {rms:.2} px rms (more than \
             {MAX_RMS_PX} px): a local minimum or a scene that does not describe the frame; \
             start closer (the measured file's [[experiment]] values) or check the scene \
             (kind, volume, units) and --px-per-mm"
        )));
    }
    let s2 = ss / (np - cols.len()) as f64;
    let pts: Vec<Point> = model.points.iter().map(|p| p.0).collect();
    let max_lag = (4.0 * outline.stats.correlation_length_px * density(&pts))
        .ceil()
        .max(1.0) as usize;
    let c = inflation(&pts, &e.r, max_lag);
    let noise = (c * s2).sqrt().max(1e-12);
    let jn = &polished.j / noise;
    check_identifiable(&model, &polished, cols, &jn, &image)?;
    let cov = covariance(&jn, &polished.active).ok_or_else(|| {
        failed("the unknowns are not determined by the edge points (singular Jacobian)".into())
    })?;
    let (theta_d_se, contact_radius_se) =
        derived_std_errors(&mut model, e, cols, &cov).map_err(failed)?;
    let rep = elastocap_fe::report::report(&e.sol);
    let u = &ms.units;
    let (parameters, volume_ul) = parameter_estimates(ms, &e.x, &cov);
    let tilt_k = cols
        .iter()
        .position(|&k| k == n + 2)
        .expect("tilt is fitted");
    let place = model.placement(&e.x);
    let view = model.view(&e.sol, &place);
    let result = FrameResult {
        image: outline.image.clone(),
        status: "converged".into(),
        message: Some(summary(&model, outline, &e.x, cols, &cov, fitted.fit_half)),
        kind: Some("membrane".into()),
        volume_ul,
        contact_angle_deg: Some(Estimate::new(rep.theta_d_deg, theta_d_se)),
        contact_radius_mm: Some(Estimate::new(
            u.length_mm(rep.contact_radius),
            u.length_mm(contact_radius_se),
        )),
        tilt_deg: Some(Estimate::new(
            e.x[n + 2].to_degrees(),
            cov.std_error[tilt_k].unwrap_or(0.0).to_degrees(),
        )),
        px_per_mm: Some(Estimate::new(ms.px_per_mm, 0.0)),
        residual_rms_px: Some(rms),
        points: Some(np),
        outliers: Some(fitted.outliers),
        correlation_inflation: Some(c),
        iterations: Some(fitted.iterations),
        parameters: Some(parameters),
        fit_ms: t0.elapsed().as_secs_f64() * 1e3,
        ..Default::default()
    };
    Ok(MembraneFit {
        result,
        curves_px: view.frame_polylines(&place),
        x: polished.e.x,
    })
}

/// At least 40 points on the drop, and the drop at least 100 px wide.
fn check_size(outline: &Outline, points: &[(Point, Part)]) -> Result<(), PhotoError> {
    let drop_n = points.iter().filter(|p| p.1 == Part::Drop).count();
    let size_px = outline
        .drop_points()
        .map(|p| p.x)
        .fold(f64::NEG_INFINITY, f64::max)
        - outline
            .drop_points()
            .map(|p| p.x)
            .fold(f64::INFINITY, f64::min);
    if drop_n < 40 || !(size_px >= 100.0) {
        return Err(PhotoError::TooSmall {
            image: outline.image.clone(),
            size_px: size_px.max(0.0),
            min_px: 100.0,
        });
    }
    Ok(())
}

/// The start: the scene's values (or the last frame's `guess`), the
/// image's from the outline.
fn start(model: &mut Model, outline: &Outline, guess: Option<&[f64]>) -> Result<Vec<f64>, String> {
    let ms = model.ms;
    let n = ms.scene_unknowns();
    Ok(match guess {
        Some(g) if g.len() == n + IMAGE_UNKNOWNS => g.to_vec(),
        _ => {
            let xs = ms.setup.start();
            let sol = model.solve(&xs)?;
            let (d, _) = curves(&sol);
            let tilt = outline.tilt_deg.to_radians();
            let down = Point::new(tilt.sin(), tilt.cos());
            let o = outline.apex + down.scale(ms.scale() * d[0][1]);
            let mut x = xs;
            x.extend([o.x, o.y, tilt, 1.0]);
            x
        }
    })
}

/// The unknowns after the bounded LM, before the polish.
struct Fitted {
    x: Vec<f64>,
    /// The fitted unknowns (the film's half-thickness only with both edges).
    cols: Vec<usize>,
    fit_half: bool,
    iterations: usize,
    outliers: usize,
}

/// The image unknowns alone first (no forward solves), then all; then,
/// with the outliers left out of `model.points`, all again.
fn fit_unknowns(model: &mut Model, x0: Vec<f64>) -> Result<Fitted, String> {
    let ms = model.ms;
    let n = ms.scene_unknowns();
    let e = model
        .evaluate(&x0)
        .map_err(|e| format!("at the start: {e}"))?;
    let image_cols: Vec<usize> = (n..n + IMAGE_UNKNOWNS).collect();
    let pre = lm(model, e, &image_cols, 100)?;
    // the film's thickness needs both edges of the band
    let count = |part: Part| model.points.iter().filter(|p| p.1 == part).count();
    let (top, bottom) = (count(Part::Top), count(Part::Bottom));
    let fit_half = top >= MIN_EDGE_POINTS && bottom >= MIN_EDGE_POINTS;
    let mut x = pre.e.x.clone();
    if !fit_half {
        x[n + 3] = 0.0;
    }
    let cols: Vec<usize> = (0..n + if fit_half { 4 } else { 3 }).collect();
    let e = model.evaluate(&x)?;
    let first = lm(model, e, &cols, ms.max_iterations)?;
    let mut iterations = pre.iterations + first.iterations;
    // outliers
    let mut abs: Vec<f64> = first.e.r.iter().map(|v| v.abs()).collect();
    abs.sort_by(f64::total_cmp);
    let robust = 1.4826 * abs[abs.len() / 2];
    let limit = (OUTLIER_SD * robust).max(OUTLIER_FLOOR_PX);
    let all = model.points.len();
    let keep: Vec<(Point, Part)> = model
        .points
        .iter()
        .zip(&first.e.r)
        .filter(|(_, r)| r.abs() <= limit)
        .map(|(p, _)| *p)
        .collect();
    let outliers = all - keep.len();
    let mut x = first.e.x.clone();
    if outliers > 0 {
        model.points = keep;
        let e = model.evaluate(&x)?;
        let second = lm(model, e, &cols, ms.max_iterations)?;
        iterations += second.iterations;
        x = second.e.x.clone();
    }
    Ok(Fitted {
        x,
        cols,
        fit_half,
        iterations,
        outliers,
    })
}

/// The polished fit: its evaluation, Jacobian, active constraint rows and
/// the columns a bound holds.
struct Polished {
    e: Eval,
    j: DMatrix<f64>,
    active: Vec<Vec<(usize, f64)>>,
    held: Vec<usize>,
}

/// The polish: a cold solve on the grid, then Gauss–Newton steps.
fn polish(model: &mut Model, x: &[f64], cols: &[usize]) -> Result<Polished, String> {
    let x = rounded(x, model.ms.scene_unknowns());
    model.solver = Solver::new(fe_settings()).expect("valid settings");
    model.last = None;
    let mut e = model.evaluate(&x)?;
    let mut j = model.jacobian(&e, cols)?;
    let mut active = Vec::new();
    let mut held = Vec::new();
    for _ in 0..crate::lm::POLISH_STEPS {
        let cons = model.constraints(&e.x, cols);
        let scale: Vec<f64> = (0..cols.len())
            .map(|c| j.column(c).norm().max(1e-12))
            .collect();
        // a box of one physical range: never active this close to the fit
        let ranges = model.ranges(&e.x, cols);
        let radii: Vec<f64> = (0..cols.len()).map(|c| ranges[c] * scale[c]).collect();
        let step = solve_step(&j, &e.r, &cons, &scale, &radii, 1e-12)
            .map_err(|s| format!("the polish: {s}"))?;
        active = step
            .active
            .iter()
            .map(|&(i, _)| cons[i].coeffs.clone())
            .collect();
        held = step
            .active
            .iter()
            .filter_map(|&(i, _)| match cons[i].coeffs.as_slice() {
                [(c, _)] => Some(*c),
                _ => None,
            })
            .collect();
        let mut xn = e.x.clone();
        for c in 0..cols.len() {
            xn[cols[c]] += step.d[c];
        }
        for &(i, _) in &step.active {
            if let ([(c, _)], Some(at)) = (cons[i].coeffs.as_slice(), cons[i].at) {
                xn[cols[*c]] = at;
            }
        }
        let en = model.evaluate(&xn)?;
        if en.cost() > e.cost() * (1.0 + 1e-9) {
            break;
        }
        j = model.jacobian(&en, cols)?;
        e = en;
    }
    Ok(Polished { e, j, active, held })
}

/// Can the image determine the unknowns? (`jn`: the noise-scaled Jacobian.)
fn check_identifiable(
    model: &Model,
    p: &Polished,
    cols: &[usize],
    jn: &DMatrix<f64>,
    image: &str,
) -> Result<(), PhotoError> {
    let names: Vec<String> = cols.iter().map(|&k| model.ms.names()[k].clone()).collect();
    let free: Vec<usize> = (0..cols.len()).filter(|k| !p.held.contains(k)).collect();
    let ranges = model.ranges(&p.e.x, cols);
    if let Err(u) = identifiability::check(jn, &free, &names, &ranges) {
        return Err(PhotoError::Unidentifiable {
            image: image.to_string(),
            message: u
                .with_advice(
                    "the photograph cannot separate these parameters: fix one of them \
                     (remove it from [free]), or fit the image's measurements with other \
                     drops or pre-tensions by `elastocap infer`"
                        .into(),
                )
                .message(),
        });
    }
    Ok(())
}

/// The standard errors of the report's derived quantities (the contact
/// angle, the contact radius) from the solver's sensitivities.
fn derived_std_errors(
    model: &mut Model,
    e: &Eval,
    cols: &[usize],
    cov: &Covariance,
) -> Result<(f64, f64), String> {
    let ms = model.ms;
    let mut grads: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
    for q in [Quantity::ThetaD, Quantity::ContactRadius].map(Quantity::name) {
        grads.insert(q, vec![0.0; cols.len()]);
    }
    for k in 0..ms.scene_unknowns() {
        let sens = model
            .solver
            .sensitivity(&e.sol, ms.setup.unknowns[k].parameter)
            .map_err(|err| err.to_string())?;
        for (q, g) in grads.iter_mut() {
            g[k] = sens.of(q);
        }
    }
    let se_of = |g: &[f64]| -> f64 {
        let mut v = 0.0;
        for a in 0..cols.len() {
            for b in 0..cols.len() {
                v += g[a] * cov.matrix[(a, b)] * g[b];
            }
        }
        v.max(0.0).sqrt()
    };
    Ok((
        se_of(&grads[Quantity::ThetaD.name()]),
        se_of(&grads[Quantity::ContactRadius.name()]),
    ))
}

/// The scene's fitted parameters (with their SI values) and the volume, µl.
fn parameter_estimates(
    ms: &MembraneSetup,
    x: &[f64],
    cov: &Covariance,
) -> (BTreeMap<String, FreeEstimate>, Option<Estimate>) {
    let u = &ms.units;
    let mut parameters = BTreeMap::new();
    let mut volume_ul = None;
    for (k, unk) in ms.setup.unknowns.iter().enumerate() {
        let (v, se) = (x[k], cov.std_error[k]);
        let si = elastocap_infer::si::field(unk.parameter).map(|(_, unit)| SiEstimate {
            name: elastocap_infer::si::name(&unk.name, unk.parameter),
            value: elastocap_infer::si::to_si(u, unk.parameter, v),
            std_error: se.map(|s| elastocap_infer::si::to_si(u, unk.parameter, s)),
            unit: unit.to_string(),
        });
        if unk.parameter == Parameter::Volume {
            volume_ul = Some(Estimate::new(
                u.volume_ul(v),
                se.map_or(0.0, |s| u.volume_ul(s)),
            ));
        }
        parameters.insert(
            unk.name.clone(),
            FreeEstimate {
                value: v,
                std_error: se,
                at_bound: se.is_none(),
                start: unk.start,
                si,
            },
        );
    }
    (parameters, volume_ul)
}

/// The result's message: the forward solves, the image unknowns.
fn summary(
    model: &Model,
    outline: &Outline,
    x: &[f64],
    cols: &[usize],
    cov: &Covariance,
    fit_half: bool,
) -> String {
    let n = model.ms.scene_unknowns();
    let img_se = |k: usize| {
        cols.iter()
            .position(|&q| q == k)
            .and_then(|c| cov.std_error[c])
    };
    let mut message = vec![format!(
        "membrane scene: {} forward solves; image unknowns axis_x_px {:.3} +- {:.3}, \
         clamp_y_px {:.3} +- {:.3}, film_half_thickness_px {:.3}{}",
        model.solves,
        x[n],
        img_se(n).unwrap_or(f64::NAN),
        x[n + 1],
        img_se(n + 1).unwrap_or(f64::NAN),
        x[n + 3],
        if fit_half {
            format!(" +- {:.3}", img_se(n + 3).unwrap_or(f64::NAN))
        } else {
            " (held: the band's two edges are not both seen)".into()
        }
    )];
    if outline.roi.is_none() && outline.frame_size[0] as f64 > 2.0 * model.ms.scale() {
        message.push("the frame is wider than the clamp: points beyond it are not modelled".into());
    }
    message.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = r#"kind = "sessile"
[units]
r0_m = 0.005
gamma_n_m = 0.072
rho_kg_m3 = 997
volume_ul = 5
pretension_n_m = 0.15
gamma_sv_n_m = 0.020
gamma_sl_n_m = 0.0446
[membrane]
material = "i2"
[mesh]
elements = 200
"#;

    fn setup(free: &str) -> MembraneSetup {
        let scene = Scene::from_toml_str(SCENE).unwrap();
        let units = elastocap_model::units::Conversion::from_toml_str(SCENE)
            .unwrap()
            .map(|c| c.units);
        let m = Measured::for_image_str(
            &format!("[free]\n{free}"),
            std::path::Path::new("."),
            units.as_ref(),
        )
        .unwrap();
        MembraneSetup::new(&scene, units.as_ref(), &m, Some(100.0)).unwrap()
    }

    #[test]
    fn the_jacobian_matches_central_differences_of_full_solves() {
        let ms =
            setup("\"drop.volume\" = []\n\"membrane.pretension\" = []\n\"surface.gamma_sl\" = []");
        let n = ms.scene_unknowns();
        let mut x = ms.setup.start();
        x.extend([400.3, 250.7, 0.012, 2.0]);
        let mut model = Model {
            ms: &ms,
            points: Vec::new(),
            solver: Solver::new(fe_settings()).unwrap(),
            last: None,
            solves: 0,
        };
        // points near the drop and both edges of the band, a little off them
        let sol = model.solve(&x[..n]).unwrap();
        let place = model.placement(&x);
        let view = model.view(&sol, &place);
        let mut points = Vec::new();
        for (c, part, off) in [
            (&view.drop, Part::Drop, 0.3),
            (&view.top, Part::Top, -0.2),
            (&view.bottom, Part::Bottom, 0.25),
        ] {
            for w in c.windows(2).step_by(3) {
                let (a, z) = (0.5 * (w[0][0] + w[1][0]), 0.5 * (w[0][1] + w[1][1]));
                for side in [-1.0, 1.0] {
                    let p = place.to_frame(side * a, z);
                    points.push((Point::new(p.x, p.y + off), part));
                }
            }
        }
        model.points = points;
        let e = model.evaluate(&x).unwrap();
        let cols: Vec<usize> = (0..n + IMAGE_UNKNOWNS).collect();
        let j = model.jacobian(&e, &cols).unwrap();
        for k in 0..cols.len() {
            let h = if k < n {
                1e-5 * x[k].abs()
            } else {
                [1e-3, 1e-3, 1e-6, 1e-3][k - n]
            };
            let at = |m: &mut Model, sign: f64| {
                let mut q = x.clone();
                q[k] += sign * h;
                m.solver = Solver::new(fe_settings()).unwrap();
                m.last = None;
                m.evaluate(&q).unwrap().r
            };
            let (p, mm) = (at(&mut model, 1.0), at(&mut model, -1.0));
            let fd: Vec<f64> = p
                .iter()
                .zip(&mm)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect();
            let norm = fd.iter().map(|v| v * v).sum::<f64>().sqrt();
            let diff = fd
                .iter()
                .enumerate()
                .map(|(i, v)| (v - j[(i, k)]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(norm > 0.0, "{}: zero column", ms.names()[k]);
            assert!(
                diff < 2e-3 * norm,
                "{}: |J - FD| = {diff:.3e} of {norm:.3e}",
                ms.names()[k]
            );
        }
    }

    #[test]
    fn the_polish_grid_rounds_relative_and_absolute() {
        let x = [
            0.0123456789012,
            1.5,
            400.123456789,
            200.0,
            0.0123456789,
            2.0,
        ];
        let r = rounded(&x, 2);
        assert!((r[0] - 0.0123456789).abs() < 1e-15, "{}", r[0]);
        assert_eq!(r[1], 1.5);
        assert!((r[2] - 400.12346).abs() < 1e-9);
        assert!((r[4] - 0.01234568).abs() < 1e-15);
    }
}
