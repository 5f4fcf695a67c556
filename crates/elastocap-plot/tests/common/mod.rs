//! Synthetic data for the rendering tests: shapes built from circular arcs
//! (spherical-cap drops, cap-shaped wet membranes, logarithmic dry
//! membranes) and smooth stand-ins for the paper's angle/tension curves.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use elastocap_plot::Shape;

/// Where the tests write their figures: `$ELASTOCAP_PLOT_PREVIEW_DIR` if
/// set (kept, for looking at), otherwise a temporary directory.
pub struct OutDir {
    path: PathBuf,
    _tmp: Option<tempfile::TempDir>,
}

impl OutDir {
    pub fn new(test: &str) -> OutDir {
        match std::env::var_os("ELASTOCAP_PLOT_PREVIEW_DIR") {
            Some(dir) => {
                let path = PathBuf::from(dir);
                std::fs::create_dir_all(&path).unwrap();
                // Previews are never meant to be committed.
                std::fs::write(path.join(".gitignore"), "*\n").unwrap();
                OutDir { path, _tmp: None }
            }
            None => {
                let tmp = tempfile::Builder::new()
                    .prefix(&format!("elastocap-plot-{test}-"))
                    .tempdir()
                    .unwrap();
                OutDir {
                    path: tmp.path().to_path_buf(),
                    _tmp: Some(tmp),
                }
            }
        }
    }

    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

fn linspace(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| a + (b - a) * i as f64 / (n - 1) as f64)
}

/// A sessile spherical-cap drop of contact radius `a` and drop angle
/// `theta_d` on a membrane whose wet part is a spherical cap sagging with
/// angle `theta_wm` and whose dry part climbs logarithmically to the clamp.
/// The triple point is at `(a, z_tp)`, `z_tp < 0`.
pub fn sessile_cap(a: f64, z_tp: f64, theta_d_deg: f64, theta_wm_deg: f64, label: &str) -> Shape {
    let (td, tw) = (theta_d_deg.to_radians(), theta_wm_deg.to_radians());
    // Drop: a circular arc through (a, z_tp) meeting the horizontal at td
    // (parametrized by the tangent angle from the apex, so obtuse drops
    // bulge beyond their contact line).
    let rd = a / td.sin();
    let zc = z_tp - rd * td.cos();
    let drop: Vec<[f64; 2]> = linspace(0.0, td, 120)
        .map(|psi| [rd * psi.sin(), zc + rd * psi.cos()])
        .collect();
    // Wet membrane: lower arc with slope +tan(tw) at the triple point.
    let rw = a / tw.sin();
    let zw = z_tp + rw * tw.cos();
    let wet: Vec<[f64; 2]> = linspace(0.0, a, 80)
        .map(|r| [r, zw - (rw * rw - r * r).max(0.0).sqrt()])
        .collect();
    // Dry membrane: z = z_tp (1 - ln(r/a)/ln(1/a)), reaching 0 at r = 1.
    let dry: Vec<[f64; 2]> = linspace(a, 1.0, 80)
        .map(|r| [r, z_tp * (1.0 - (r / a).ln() / (1.0 / a).ln())])
        .collect();
    let theta_dm = (-z_tp / (a * (1.0 / a).ln())).atan().to_degrees();
    Shape {
        j: 1.0,
        drop,
        wet,
        dry,
        theta_d_deg,
        theta_wm_deg,
        theta_dm_deg: theta_dm,
        label: label.to_string(),
        rigid: false,
        needle: false,
    }
}

/// A pendent drop hanging under a membrane that bulges up in its wet part:
/// the triple point at `(a, z_tp)`, the wet membrane rising to the centre,
/// the drop a lower spherical cap.
pub fn pendent_cap(a: f64, z_tp: f64, theta_d_deg: f64, bulge_deg: f64, label: &str) -> Shape {
    let mut s = sessile_cap(a, z_tp, theta_d_deg, bulge_deg, label);
    // Reflect drop and wet membrane about the triple point's level.
    let flip = |v: &mut Vec<[f64; 2]>| {
        for p in v.iter_mut() {
            p[1] = 2.0 * z_tp - p[1];
        }
    };
    flip(&mut s.drop);
    flip(&mut s.wet);
    s.j = -1.0;
    s.theta_wm_deg = -bulge_deg;
    s
}

/// A smooth made-up curve standing in for an angle or tension sweep.
pub fn sweep(n: usize, x0: f64, x1: f64, f: impl Fn(f64) -> f64) -> Vec<[f64; 2]> {
    linspace(x0, x1, n).map(|x| [x, f(x)]).collect()
}
