//! The unknowns of a fit: the `[free]` parameters by dotted name, shared by
//! all experiments or one experiment's own, their starting values (the
//! scene's, or an experiment's override), the scene of each experiment at a
//! parameter vector, and the linear(ized) constraints on a step: the user's
//! bounds and the physical ones, which hold always —
//!
//! * surface energies >= 0 (for the Young form: gamma_sl = gamma_sv -
//!   cos theta_Y >= 0, linearized, (6.1));
//! * T0 - 2 gamma_sv > 0 (no compression, (3.14)): linear in (T0, gamma_sv);
//! * |gamma_sv - gamma_sl| < 1 (partial wetting): two linear inequalities
//!   (0 < theta_Y < 180 in the Young form);
//! * volume > 0, omega2 >= 0;
//! * alpha0 > 0, and for a neo-Hookean membrane (c1 = 1) T0 - 2 gamma_sv <
//!   alpha0: the exact equibiaxial relation T0 - 2 gamma_sv = alpha0 (1 -
//!   lambda0^-6)(c1 + (1 - c1) lambda0^2) of (3.1) reaches every pre-tension
//!   for c1 < 1 but stays below alpha0 for c1 = 1 (linear in (alpha0, T0,
//!   gamma_sv)).
//!
//! Strict inequalities are kept with a margin of [`MARGIN`].

use elastocap_model::scene::{cos_deg, MIN_VOLUME};
use elastocap_model::{Material, Parameter, Scene, SceneError};

use crate::measured::{Measured, Override};
use crate::InferError;

/// Margin of the strict physical inequalities (nondimensional; degrees for
/// the Young angle).
pub const MARGIN: f64 = 1e-6;

/// One unknown of the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Unknown {
    /// "surface.gamma_sv", or `"drop.volume[2]"` for experiment 2's own
    pub name: String,
    /// the scene field it sets
    pub parameter: Parameter,
    /// `Some(e)`: experiment e's own (0-based); `None`: shared
    pub experiment: Option<usize>,
    /// lower bound (nondimensional), `None`: the physical bounds only
    pub lower: Option<f64>,
    /// upper bound (nondimensional), `None`: the physical bounds only
    pub upper: Option<f64>,
    /// the start value (the scene's)
    pub start: f64,
    /// its bounds were given in SI (reported in SI)
    pub si: bool,
}

impl Unknown {
    /// Does this unknown set a value of experiment `e`'s scene?
    pub fn affects(&self, e: usize) -> bool {
        self.experiment.is_none_or(|k| k == e)
    }
}

/// How the surface energies are parametrized in every experiment's scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SurfaceForm {
    /// gamma_sv and gamma_sl
    Energies,
    /// gamma_sv and the Young angle (gamma_sl = gamma_sv - cos theta_Y)
    Young,
    /// no `[surface]`
    None,
}

/// The unknowns and the experiments' scenes at the start.
#[derive(Debug, Clone)]
pub struct Setup {
    /// each experiment's scene, in file order
    pub scenes: Vec<Scene>,
    /// the unknowns, in the order of the parameter vector
    pub unknowns: Vec<Unknown>,
    /// how the scenes give their surface energies
    pub form: SurfaceForm,
}

/// `scene` with several parameters set at once, validated once (so that a
/// joint change such as T0 and gamma_sv together is judged as a whole).
pub fn with_values(scene: &Scene, values: &[(Parameter, f64)]) -> Result<Scene, SceneError> {
    if values.is_empty() {
        return Ok(scene.clone());
    }
    let mut t: toml::Table = scene
        .to_toml_string()
        .parse()
        .expect("a scene's own TOML parses");
    for &(p, v) in values {
        let (table, key) = p.field().split_once('.').expect("dotted field");
        let sub = t
            .entry(table.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        let toml::Value::Table(sub) = sub else {
            unreachable!("a scene's tables are tables")
        };
        if table == "surface" && !sub.contains_key("gamma_sv") {
            sub.insert("gamma_sv".into(), toml::Value::Float(0.0));
            sub.insert("gamma_sl".into(), toml::Value::Float(0.0));
        }
        match p {
            Parameter::GammaSl => {
                sub.remove("young_angle_deg");
            }
            Parameter::YoungAngleDeg => {
                sub.remove("gamma_sl");
            }
            _ => {}
        }
        sub.insert(key.to_string(), toml::Value::Float(v));
    }
    Scene::from_toml_str(&toml::to_string(&t).expect("serializes"))
}

/// alpha0 as an unknown of experiment `e`'s scene: only a non-I2 membrane's
/// shape depends on it (for I2 it fixes the pre-stretch alone, (3.14)).
fn alpha0_identifiable(scene: &Scene, e: usize) -> Result<(), InferError> {
    let field = format!("free.\"{}\"", Parameter::Alpha0.field());
    match scene.membrane().map(|m| *m.material()) {
        None => Err(InferError::Setup {
            field,
            message: format!(
                "membrane.alpha0 is free but experiment {}'s drop sits on a rigid [substrate]: \
                 there is no membrane, so no data depend on it; remove it from [free]",
                e + 1
            ),
        }),
        Some(Material::I2 { .. }) => Err(InferError::Setup {
            field,
            message: format!(
                "membrane.alpha0 cannot be identified on experiment {}'s I2 membrane: its \
                 energy (3.2) depends on the stretches only through T0 - 2 gamma_sv, so \
                 alpha0 = mu t0 / gamma changes the reported pre-stretch lambda0 (3.14) but not \
                 the shape, and no measurement of the drop can determine it; remove it from \
                 [free], or use material = \"mooney-rivlin\" or \"neo-hookean\", whose shape \
                 depends on alpha0",
                e + 1
            ),
        }),
        Some(_) => Ok(()),
    }
}

/// The surface form of a scene.
fn form_of(s: &Scene) -> SurfaceForm {
    match s.surface() {
        None => SurfaceForm::None,
        Some(x) if x.young_angle_deg.is_some() => SurfaceForm::Young,
        Some(_) => SurfaceForm::Energies,
    }
}

/// The experiments' scenes: SCENE with each experiment's overrides, on one
/// fixed mesh.
fn experiment_scenes(scene: &Scene, measured: &Measured) -> Result<Vec<Scene>, InferError> {
    let mut scenes = Vec::new();
    for e in &measured.experiments {
        let mut s = scene.clone();
        let mut values = Vec::new();
        for o in &e.overrides {
            match *o {
                Override::Kind(k) => s = s.with_kind(k),
                Override::Elements(n) => s = s.with_elements(n)?,
                Override::Parameter(p, v) => values.push((p, v)),
            }
        }
        let s = with_values(&s, &values).map_err(|err| InferError::Experiment {
            experiment: e.number,
            source: err,
        })?;
        // a fit needs one fixed mesh: a mesh refined to a tolerance would
        // change between iterates (the objective would jump) and on the
        // coarse levels of the discretization estimate
        if let Some(t) = s.mesh().tolerance {
            return Err(InferError::Setup {
                field: "mesh.tolerance".into(),
                message: format!(
                    "mesh.tolerance = {t} refines the mesh per solve, but a fit solves every \
                     iterate on one fixed mesh (and estimates its estimates' discretization \
                     error from N/2 and N/4 elements); give mesh.elements instead"
                ),
            });
        }
        scenes.push(s);
    }
    Ok(scenes)
}

/// One parametrization of the surface energies for all experiments (the
/// free one's, else the first scene's); the scenes moved to it.
fn one_surface_form(scenes: &mut [Scene], measured: &Measured) -> Result<SurfaceForm, InferError> {
    let has = |p: Parameter| measured.free.iter().any(|f| f.parameter == p);
    // one parametrization of the surface energies for all experiments
    let form = if has(Parameter::GammaSl) {
        SurfaceForm::Energies
    } else if has(Parameter::YoungAngleDeg) {
        SurfaceForm::Young
    } else {
        form_of(&scenes[0])
    };
    for (i, s) in scenes.iter_mut().enumerate() {
        if s.surface().is_none() {
            continue;
        }
        let v = match form {
            SurfaceForm::Energies => (Parameter::GammaSl, s.gamma_sl()),
            SurfaceForm::Young => (
                Parameter::YoungAngleDeg,
                s.parameter(Parameter::YoungAngleDeg).expect("surface"),
            ),
            SurfaceForm::None => continue,
        };
        if form_of(s) != form {
            *s = with_values(s, &[v]).map_err(|err| InferError::Experiment {
                experiment: i + 1,
                source: err,
            })?;
        }
    }
    Ok(form)
}

/// The unknowns of `[free]`, each checked against the scenes it sets.
fn unknowns_of(scenes: &[Scene], measured: &Measured) -> Result<Vec<Unknown>, InferError> {
    let mut unknowns = Vec::new();
    for f in &measured.free {
        let p = f.parameter;
        let targets: Vec<usize> = match f.experiment {
            Some(k) => vec![k - 1],
            None => (0..scenes.len()).collect(),
        };
        for &e in &targets {
            if p == Parameter::Alpha0 {
                alpha0_identifiable(&scenes[e], e)?;
            }
            if scenes[e].parameter(p).is_none() {
                let (table, hint) = match p {
                    Parameter::Omega2 => (
                        "[gravity]",
                        "add [gravity] with a starting omega2 (or [units] with rho_kg_m3)",
                    ),
                    Parameter::Pretension | Parameter::Alpha0 => (
                        "[membrane]",
                        "a drop on a rigid [substrate] has no membrane to fit",
                    ),
                    _ => (
                        "[surface]",
                        "add [surface] with starting values, e.g. gamma_sv = 0.5 and \
                         gamma_sl = 0.3",
                    ),
                };
                return Err(InferError::Setup {
                    field: format!("free.\"{}\"", p.field()),
                    message: format!(
                        "{p} is free but experiment {}'s scene has no {table} table: the \
                         effect does not exist there, so the data cannot depend on it; {hint}",
                        e + 1
                    ),
                });
            }
        }
        // one unknown per drop for the volume; shared otherwise
        let per_experiment = f.experiment.is_some() || p == Parameter::Volume;
        if per_experiment {
            for &e in &targets {
                unknowns.push(Unknown {
                    name: if scenes.len() == 1 && f.experiment.is_none() {
                        p.field().to_string()
                    } else {
                        format!("{}[{}]", p.field(), e + 1)
                    },
                    parameter: p,
                    experiment: Some(e),
                    lower: f.lower,
                    upper: f.upper,
                    start: scenes[e].parameter(p).expect("checked"),
                    si: f.si,
                });
            }
        } else {
            let starts: Vec<f64> = targets
                .iter()
                .map(|&e| scenes[e].parameter(p).expect("checked"))
                .collect();
            if let Some(k) = starts.iter().position(|&v| v != starts[0]) {
                return Err(InferError::Setup {
                    field: format!("free.\"{}\"", p.field()),
                    message: format!(
                        "{p} is free and shared by all experiments, but experiments 1 and {} \
                         start from different values ({} and {}); free \"{p}[k]\" per \
                         experiment, or give the experiments one value",
                        k + 1,
                        starts[0],
                        starts[k]
                    ),
                });
            }
            unknowns.push(Unknown {
                name: p.field().to_string(),
                parameter: p,
                experiment: None,
                lower: f.lower,
                upper: f.upper,
                start: starts[0],
                si: f.si,
            });
        }
    }
    Ok(unknowns)
}

/// Every start within its bounds.
fn check_starts(unknowns: &[Unknown]) -> Result<(), InferError> {
    for u in unknowns {
        let out_lo = u.lower.is_some_and(|l| u.start < l);
        let out_hi = u.upper.is_some_and(|h| u.start > h);
        if out_lo || out_hi {
            return Err(InferError::Setup {
                field: format!("free.\"{}\"", u.name),
                message: format!(
                    "the starting value {} lies outside the bounds [{}, {}]{}; change the \
                     scene's (or the experiment's) value or the bounds",
                    u.start,
                    u.lower.unwrap_or(f64::NEG_INFINITY),
                    u.upper.unwrap_or(f64::INFINITY),
                    if u.si {
                        " (nondimensional here: the SI bounds divided by the scene's scales)"
                    } else {
                        ""
                    }
                ),
            });
        }
    }
    Ok(())
}

impl Setup {
    /// The experiments' scenes (SCENE with each experiment's overrides) and
    /// the unknowns of `[free]`, checked against them.
    pub fn new(scene: &Scene, measured: &Measured) -> Result<Setup, InferError> {
        let mut scenes = experiment_scenes(scene, measured)?;
        let form = one_surface_form(&mut scenes, measured)?;
        let unknowns = unknowns_of(&scenes, measured)?;
        check_starts(&unknowns)?;
        Ok(Setup {
            scenes,
            unknowns,
            form,
        })
    }

    /// The starting parameter vector.
    pub fn start(&self) -> Vec<f64> {
        self.unknowns.iter().map(|u| u.start).collect()
    }

    /// The index of the unknown that sets `p` in experiment `e`.
    pub fn index(&self, p: Parameter, e: usize) -> Option<usize> {
        self.unknowns
            .iter()
            .position(|u| u.parameter == p && u.affects(e))
    }

    /// Experiment `e`'s scene at `x`.
    pub fn scene_at(&self, x: &[f64], e: usize) -> Result<Scene, SceneError> {
        let values: Vec<(Parameter, f64)> = self
            .unknowns
            .iter()
            .zip(x)
            .filter(|(u, _)| u.affects(e))
            .map(|(u, &v)| (u.parameter, v))
            .collect();
        with_values(&self.scenes[e], &values)
    }

    /// A physical range of each unknown at `x`: the scale on which the
    /// identifiability rule and the trust region judge it (surface energies
    /// by the liquid's tension 1, the Young angle by 180 deg, the volume by
    /// itself, the pre-tension and omega2 by max(value, 1)).
    pub fn ranges(&self, x: &[f64]) -> Vec<f64> {
        self.unknowns
            .iter()
            .zip(x)
            .map(|(u, &v)| match u.parameter {
                Parameter::GammaSv | Parameter::GammaSl => 1.0,
                Parameter::YoungAngleDeg => 180.0,
                Parameter::Volume => v.abs().max(MIN_VOLUME),
                // a modulus: judged relative to itself (a small alpha0 is
                // the near-I2 limit, where it matters least)
                Parameter::Alpha0 => v.abs().max(MARGIN),
                Parameter::Pretension | Parameter::Omega2 => v.abs().max(1.0),
            })
            .collect()
    }

    /// The constraints on a step d at `x`, each `value + coeffs . d >= 0`
    /// (exact for the linear ones, linearized for gamma_sl >= 0 in the Young
    /// form).
    pub fn constraints(&self, x: &[f64]) -> Vec<Constraint> {
        let mut out = Constraints(Vec::new());
        for (k, u) in self.unknowns.iter().enumerate() {
            if let Some(l) = u.lower {
                out.add(Constraint::bound(
                    format!("{} >= {l}", u.name),
                    x[k] - l,
                    k,
                    1.0,
                    l,
                ));
            }
            if let Some(h) = u.upper {
                out.add(Constraint::bound(
                    format!("{} <= {h}", u.name),
                    h - x[k],
                    k,
                    -1.0,
                    h,
                ));
            }
        }
        for e in 0..self.scenes.len() {
            let at = At { setup: self, e, x };
            at.physical(&mut out);
            if self.form != SurfaceForm::None {
                at.surface(&mut out);
            }
        }
        out.0
    }
}

/// Constraints collected once each (by label), none without coefficients.
struct Constraints(Vec<Constraint>);

impl Constraints {
    fn add(&mut self, c: Constraint) {
        if !c.coeffs.is_empty() && !self.0.iter().any(|o| o.label == c.label) {
            self.0.push(c);
        }
    }
}

/// Experiment `e`'s parameters at `x`: an unknown's value, else its scene's.
struct At<'a> {
    setup: &'a Setup,
    e: usize,
    x: &'a [f64],
}

impl At<'_> {
    fn idx(&self, p: Parameter) -> Option<usize> {
        self.setup.index(p, self.e)
    }

    fn val(&self, p: Parameter) -> f64 {
        match self.idx(p) {
            Some(k) => self.x[k],
            None => self.setup.scenes[self.e].parameter(p).unwrap_or(0.0),
        }
    }

    fn name(&self, p: Parameter) -> String {
        match self.idx(p) {
            Some(k) => self.setup.unknowns[k].name.clone(),
            None => format!("{}", self.val(p)),
        }
    }

    fn terms(&self, list: &[(Parameter, f64)]) -> Vec<(usize, f64)> {
        list.iter()
            .filter_map(|&(p, c)| self.idx(p).map(|k| (k, c)))
            .collect()
    }

    /// The volume, omega2, alpha0 and the membrane's reach; the pre-tension
    /// without a surface.
    fn physical(&self, out: &mut Constraints) {
        use Parameter::*;
        let s = &self.setup.scenes[self.e];
        out.add(Constraint::new(
            format!("{} > 0", self.name(Volume)),
            self.val(Volume) - MIN_VOLUME,
            self.terms(&[(Volume, 1.0)]),
        ));
        out.add(Constraint::new(
            format!("{} >= 0", self.name(Omega2)),
            self.val(Omega2),
            self.terms(&[(Omega2, 1.0)]),
        ));
        out.add(Constraint::new(
            format!("{} > 0", self.name(Alpha0)),
            self.val(Alpha0) - MARGIN,
            self.terms(&[(Alpha0, 1.0)]),
        ));
        // (3.1) with c1 = 1: T0 - 2 gamma_sv = alpha0 (1 - lambda0^-6) < alpha0
        if s.membrane()
            .and_then(|m| m.material().c1())
            .is_some_and(|c1| c1 >= 1.0)
        {
            out.add(Constraint::new(
                format!(
                    "{} > {} - 2 {} (neo-Hookean reach)",
                    self.name(Alpha0),
                    self.name(Pretension),
                    self.name(GammaSv)
                ),
                self.val(Alpha0) - self.val(Pretension) + 2.0 * self.val(GammaSv) - MARGIN,
                self.terms(&[(Alpha0, 1.0), (Pretension, -1.0), (GammaSv, 2.0)]),
            ));
        }
        if self.setup.form == SurfaceForm::None {
            out.add(Constraint::new(
                format!("{} > 0", self.name(Pretension)),
                self.val(Pretension) - MARGIN,
                self.terms(&[(Pretension, 1.0)]),
            ));
        }
    }

    /// The surface energies (or the Young angle) and no compression.
    fn surface(&self, out: &mut Constraints) {
        use Parameter::*;
        let s = &self.setup.scenes[self.e];
        let name = |p| self.name(p);
        let (gsv, t0) = (self.val(GammaSv), self.val(Pretension));
        out.add(Constraint::new(
            format!("{} >= 0", name(GammaSv)),
            gsv,
            self.terms(&[(GammaSv, 1.0)]),
        ));
        // no compression (3.14); a rigid substrate has no membrane
        if s.membrane().is_some() {
            out.add(Constraint::new(
                format!("{} > 2 {}", name(Pretension), name(GammaSv)),
                t0 - 2.0 * gsv - MARGIN,
                self.terms(&[(Pretension, 1.0), (GammaSv, -2.0)]),
            ));
        }
        match self.setup.form {
            SurfaceForm::Energies => {
                let gsl = self.val(GammaSl);
                out.add(Constraint::new(
                    format!("{} >= 0", name(GammaSl)),
                    gsl,
                    self.terms(&[(GammaSl, 1.0)]),
                ));
                out.add(Constraint::new(
                    format!("{} - {} < 1", name(GammaSv), name(GammaSl)),
                    1.0 - MARGIN - (gsv - gsl),
                    self.terms(&[(GammaSv, -1.0), (GammaSl, 1.0)]),
                ));
                out.add(Constraint::new(
                    format!("{} - {} < 1", name(GammaSl), name(GammaSv)),
                    1.0 - MARGIN - (gsl - gsv),
                    self.terms(&[(GammaSv, 1.0), (GammaSl, -1.0)]),
                ));
            }
            SurfaceForm::Young => {
                let th = self.val(YoungAngleDeg);
                let rad = std::f64::consts::PI / 180.0;
                out.add(Constraint::new(
                    format!(
                        "{} - cos({}) >= 0 (gamma_sl)",
                        name(GammaSv),
                        name(YoungAngleDeg)
                    ),
                    gsv - cos_deg(th),
                    self.terms(&[(GammaSv, 1.0), (YoungAngleDeg, th.to_radians().sin() * rad)]),
                ));
                out.add(Constraint::new(
                    format!("{} > 0", name(YoungAngleDeg)),
                    th - MARGIN,
                    self.terms(&[(YoungAngleDeg, 1.0)]),
                ));
                out.add(Constraint::new(
                    format!("{} < 180", name(YoungAngleDeg)),
                    180.0 - MARGIN - th,
                    self.terms(&[(YoungAngleDeg, -1.0)]),
                ));
            }
            SurfaceForm::None => {}
        }
    }
}

/// A constraint on a step d: `value + coeffs . d >= 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// what it bounds, e.g. "surface.gamma_sv >= 0"
    pub label: String,
    /// the constraint's value at the current point (>= 0 when feasible)
    pub value: f64,
    /// (unknown index, coefficient)
    pub coeffs: Vec<(usize, f64)>,
    /// for a bound on one unknown: its value on the boundary (met exactly
    /// when the bound is active)
    pub at: Option<f64>,
}

impl Constraint {
    fn new(label: String, value: f64, coeffs: Vec<(usize, f64)>) -> Constraint {
        Constraint {
            label,
            value,
            coeffs,
            at: None,
        }
    }
    fn bound(label: String, value: f64, k: usize, c: f64, at: f64) -> Constraint {
        Constraint {
            label,
            value,
            coeffs: vec![(k, c)],
            at: Some(at),
        }
    }
    /// For a bound on one unknown alone: the unknown and its value on the
    /// boundary (an active bound is met there exactly).
    pub fn boundary(&self, x: &[f64]) -> Option<(usize, f64)> {
        match self.coeffs.as_slice() {
            [(k, c)] => Some((*k, self.at.unwrap_or(x[*k] - self.value / c))),
            _ => None,
        }
    }
}
