//! The scene a command works on: the file (or the built-in default) with
//! the command line's overrides, validated like the file itself.

use std::path::PathBuf;

use elastocap_model::Scene;

use crate::output::AppError;

/// Mesh overrides from the command line.
#[derive(Debug, Clone, Copy, Default)]
pub struct Overrides {
    /// `--elements`
    pub elements: Option<usize>,
    /// `--tolerance`
    pub tolerance: Option<f64>,
}

/// The scene file (or the built-in default) with `overrides`.
pub fn scene(path: &Option<PathBuf>, overrides: Overrides) -> Result<Scene, AppError> {
    let mut s = match path {
        None => Scene::default_scene(),
        Some(p) => Scene::from_file(p)?,
    };
    if let Some(n) = overrides.elements {
        s = s.with_elements(n).map_err(|_| AppError::OutOfRange {
            field: "--elements".into(),
            value: n.to_string(),
            allowed: format!(
                "a whole number of elements from {} to {}",
                elastocap_model::scene::MIN_ELEMENTS,
                elastocap_model::scene::MAX_ELEMENTS
            ),
        })?;
    }
    if let Some(t) = overrides.tolerance {
        s = s
            .with_tolerance(Some(t))
            .map_err(|_| AppError::OutOfRange {
                field: "--tolerance".into(),
                value: t.to_string(),
                allowed: format!(
                    "{} <= tolerance <= {} (radians, the estimated angle error)",
                    elastocap_model::scene::MIN_TOLERANCE,
                    elastocap_model::scene::MAX_TOLERANCE
                ),
            })?;
    }
    Ok(s)
}

/// The `[units]` conversion of the scene file (`None`: no file, or no
/// `[units]`); the file was validated by [`scene`] already.
pub fn units(
    path: &Option<PathBuf>,
) -> Result<Option<elastocap_model::units::Conversion>, AppError> {
    let Some(p) = path else { return Ok(None) };
    let text = std::fs::read_to_string(p)
        .map_err(|e| AppError::BadInput(format!("cannot read scene file {}: {e}", p.display())))?;
    Ok(elastocap_model::units::Conversion::from_toml_str(&text)?)
}

/// Refuse a scene the FE minimizer does not solve yet (a needle's rim, a
/// pinned contact line), naming the command that does.
pub fn fe_supported(scene: &Scene, command: &str) -> Result<(), AppError> {
    match scene.fe_unsupported() {
        None => Ok(()),
        Some(field) => Err(AppError::BadInput(fe_refusal(field, command))),
    }
}

/// The one-line refusal of [`fe_supported`].
pub fn fe_refusal(field: &str, command: &str) -> String {
    format!(
        "{command}: {field}: the finite-element solver does not solve a needle's rim or a \
         pinned contact line yet; allowed: `elastocap shoot SCENE` (the shooting solves it)"
    )
}
