//! The scene a command works on: the file (or the built-in default) with
//! the command line's overrides, validated like the file itself.

use std::path::PathBuf;

use elastocap_model::units::Conversion;
use elastocap_model::{Scene, SceneFile};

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
    scene_file(path, overrides).map(|(scene, _)| scene)
}

/// The scene file (or the built-in default) with `overrides`, and the
/// conversion of its `[units]` table (`None`: no file, or no `[units]`):
/// the file read once.
pub fn scene_file(
    path: &Option<PathBuf>,
    overrides: Overrides,
) -> Result<(Scene, Option<Conversion>), AppError> {
    let (s, units) = match path {
        None => (Scene::default_scene(), None),
        Some(p) => {
            let f = SceneFile::read(p)?;
            (f.scene, f.units)
        }
    };
    Ok((with_overrides(s, overrides)?, units))
}

/// `s` with the command line's mesh overrides, validated.
fn with_overrides(mut s: Scene, overrides: Overrides) -> Result<Scene, AppError> {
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

/// Refuse a pinned scene (a needle's rim, a pinned contact line) in a
/// command that does not take one yet, naming the commands that do.
pub fn fe_supported(scene: &Scene, command: &str) -> Result<(), AppError> {
    match scene.fe_unsupported() {
        None => Ok(()),
        Some(field) => Err(AppError::BadInput(fe_refusal(field, command))),
    }
}

/// The one-line refusal of [`fe_supported`].
pub fn fe_refusal(field: &str, command: &str) -> String {
    format!(
        "{command}: {field}: {command} does not take a needle's rim or a pinned contact line \
         yet; allowed: `elastocap solve SCENE` (the pinned state by the FE), `elastocap sweep \
         SCENE --hysteresis --vary drop.volume=...` (a volume path on a plane or a membrane), \
         `elastocap shoot SCENE` (the shooting)"
    )
}
