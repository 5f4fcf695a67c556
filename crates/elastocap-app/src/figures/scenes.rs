//! The paper's scenes, read from `data/scenes/paper/` (one file per setting
//! of the paper's figures), each at the command's element count.

use std::path::{Path, PathBuf};

use elastocap_model::Scene;

use super::error::FigureError;

/// The scenes the figures start from.
#[derive(Debug, Clone)]
pub struct PaperScenes {
    /// Figs 5a, 6a, 7a
    pub sessile: Scene,
    /// Figs 5b, 6b, 7b
    pub pendent: Scene,
    /// Fig 8
    pub stretches: Scene,
    /// Fig 9
    pub pretension: Scene,
    /// Fig 10
    pub surface_energies: Scene,
    /// Fig 3 as drawn (V = 0.9)
    pub family: Scene,
    /// Fig 3 as stated (V = 2: no equilibrium)
    pub family_stated: Scene,
}

/// The files of [`PaperScenes`], in field order.
pub const FILES: [&str; 7] = [
    "sessile.toml",
    "pendent.toml",
    "stretches.toml",
    "pretension.toml",
    "surface-energies.toml",
    "force-only-family.toml",
    "force-only-family-stated.toml",
];

impl PaperScenes {
    /// Read the scene files in `dir`, each with `elements` elements.
    pub fn load(dir: &Path, elements: usize) -> Result<PaperScenes, FigureError> {
        let read = |name: &str| -> Result<Scene, FigureError> {
            let path = dir.join(name);
            let bad = |source| FigureError::Scene {
                path: path.clone(),
                source,
            };
            Scene::from_file(&path)
                .map_err(bad)?
                .with_elements(elements)
                .map_err(bad)
        };
        Ok(PaperScenes {
            sessile: read(FILES[0])?,
            pendent: read(FILES[1])?,
            stretches: read(FILES[2])?,
            pretension: read(FILES[3])?,
            surface_energies: read(FILES[4])?,
            family: read(FILES[5])?,
            family_stated: read(FILES[6])?,
        })
    }
}

/// `data/scenes/paper` under the working directory, or in the source tree
/// when the working directory has none.
pub fn default_dir() -> PathBuf {
    let here = PathBuf::from("data/scenes/paper");
    if here.is_dir() {
        here
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes/paper")
    }
}
