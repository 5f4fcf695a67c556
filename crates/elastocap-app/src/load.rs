//! The scene a command works on: the file (or the built-in default) with
//! the command line's overrides, validated like the file itself.

use std::path::PathBuf;
use std::process::ExitCode;

use elastocap_model::Scene;

use crate::output::{fail, BAD_INPUT};

/// Mesh overrides from the command line.
#[derive(Debug, Clone, Copy, Default)]
pub struct Overrides {
    pub elements: Option<usize>,
    pub tolerance: Option<f64>,
}

/// The scene file (or the built-in default) with `overrides`; a bad scene
/// is reported here (one line, exit 2).
pub fn scene(path: &Option<PathBuf>, overrides: Overrides) -> Result<Scene, ExitCode> {
    let bad = |e: elastocap_model::SceneError| fail(BAD_INPUT, e);
    let mut s = match path {
        None => Scene::default_scene(),
        Some(p) => Scene::from_file(p).map_err(bad)?,
    };
    if let Some(n) = overrides.elements {
        s = s.with_elements(n).map_err(|_| {
            fail(
                BAD_INPUT,
                format!(
                    "--elements = {n} is out of range; allowed: a whole number of elements from {} to {}",
                    elastocap_model::scene::MIN_ELEMENTS,
                    elastocap_model::scene::MAX_ELEMENTS
                ),
            )
        })?;
    }
    if let Some(t) = overrides.tolerance {
        s = s.with_tolerance(Some(t)).map_err(|_| {
            fail(
                BAD_INPUT,
                format!(
                    "--tolerance = {t} is out of range; allowed: {} <= tolerance <= {} (radians, the estimated angle error)",
                    elastocap_model::scene::MIN_TOLERANCE,
                    elastocap_model::scene::MAX_TOLERANCE
                ),
            )
        })?;
    }
    Ok(s)
}

/// The `[units]` conversion of the scene file (`None`: no file, or no
/// `[units]`); the file was validated by [`scene`] already.
pub fn units(
    path: &Option<PathBuf>,
) -> Result<Option<elastocap_model::units::Conversion>, ExitCode> {
    let Some(p) = path else { return Ok(None) };
    let text = std::fs::read_to_string(p).map_err(|e| {
        fail(
            BAD_INPUT,
            format!("cannot read scene file {}: {e}", p.display()),
        )
    })?;
    elastocap_model::units::Conversion::from_toml_str(&text).map_err(|e| fail(BAD_INPUT, e))
}

/// Refuse a scene the FE minimizer does not solve yet (a needle's rim, a
/// pinned contact line): one line, exit 2, naming the command that does.
pub fn fe_supported(scene: &Scene, command: &str) -> Result<(), ExitCode> {
    match scene.fe_unsupported() {
        None => Ok(()),
        Some(field) => Err(fail(BAD_INPUT, fe_refusal(field, command))),
    }
}

/// The one-line refusal of [`fe_supported`].
pub fn fe_refusal(field: &str, command: &str) -> String {
    format!(
        "{command}: {field}: the finite-element solver does not solve a needle's rim or a \
         pinned contact line yet; allowed: `elastocap shoot SCENE` (the shooting solves it)"
    )
}
