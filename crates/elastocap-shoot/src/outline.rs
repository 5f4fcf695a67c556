//! The shooting solution's three curves, densely sampled: the drop (apex ->
//! triple point, (2.19)), the wet membrane (centre -> triple point,
//! (2.23)) and the dry membrane (triple point -> clamp, the catenoid (B3)).
//! An outline independent of the FE minimizer: the photographs' synthetic
//! frames are rendered from it.

use elastocap_model::{Report, Scene};

use crate::dry_membrane::Catenoid;
use crate::membrane::Membrane;
use crate::meridian::{R, Z};
use crate::shape::{S_D, S_W};
use crate::solve::{equilibrium, supported, tolerance};
use crate::stage::{Shooting, Stage};
use crate::work::Work;
use crate::{drop, report, wet_membrane, ShootError, ShootSettings};

/// The curves of a shooting solution, (r, z) by r0, z up from the clamp
/// plane, `n + 1` points each.
#[derive(Debug, Clone, PartialEq)]
pub struct ShootOutline {
    /// apex -> triple point, at equal arclength
    pub drop: Vec<[f64; 2]>,
    /// centre -> triple point, at equal arclength
    pub wet: Vec<[f64; 2]>,
    /// triple point -> clamp, at equal steps in r
    pub dry: Vec<[f64; 2]>,
    /// the solution's report (without error estimates)
    pub report: Report,
}

/// The free-line membrane scene's equilibrium (as [`crate::shoot`] finds
/// it) and its curves at `n` intervals each (`n >= 2`). A pinned line, a
/// rigid plane or a needle is refused, and so is a dry membrane that runs
/// inward from the triple point (|theta_dm| > 90 deg: not a graph over r).
pub fn membrane_outline(
    scene: &Scene,
    settings: &ShootSettings,
    n: usize,
) -> Result<ShootOutline, ShootError> {
    settings.validate()?;
    supported(scene)?;
    if scene.pin().is_some() || scene.is_needle() {
        return Err(ShootError::InvalidScene {
            field: "contact",
            value: 1.0,
            allowed:
                "a free contact line on a membrane (the outline of a pinned line is not built)",
        });
    }
    let n = n.max(2);
    let mut work = Work::new(scene.budget());
    let (v, w2) = (scene.volume(), scene.gravity());
    let sys = Membrane::new(scene, tolerance(settings), Stage::Volume { omega2: w2 });
    let x = equilibrium(&sys, &mut work, settings, v, w2)?;
    let rep = report::membrane(&sys, (w2, v), &x, settings, work.used)?;
    let pb = sys.at(Stage::Gravity { volume: v }).problem(w2);
    let sh = pb.shape(&x).map_err(|e| ShootError::InvalidScene {
        field: "shape",
        value: 0.0,
        allowed: if e.reaches_clamp() {
            "a drop inside the clamp"
        } else {
            "a shape the shooting can integrate"
        },
    })?;
    if sh.theta_dm.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(ShootError::InvalidScene {
            field: "theta_dm",
            value: sh.theta_dm.to_degrees(),
            allowed: "|theta_dm| < 90 deg (a dry membrane that is a graph over r)",
        });
    }
    let tol = pb.tol;
    let fail = |_| ShootError::InvalidScene {
        field: "shape",
        value: 0.0,
        allowed: "a shape the shooting can re-integrate",
    };
    let mut drop_pts = vec![[0.0, sh.z_apex]];
    for k in 1..=n {
        let s = x[S_D] * k as f64 / n as f64;
        let o = drop::shoot(pb.j, sh.beta, sh.z_apex, w2, s, &tol).map_err(fail)?;
        drop_pts.push([o.y[R], o.y[Z]]);
    }
    let mut wet = vec![[0.0, sh.z_c]];
    for k in 1..=n {
        let s = x[S_W] * k as f64 / n as f64;
        let o = wet_membrane::shoot(pb.j, sh.p, w2, sh.t_wm, sh.z_c, s, &tol).map_err(fail)?;
        wet.push([o.y[R], o.y[Z]]);
    }
    let cat = Catenoid::new(sh.a, sh.z_t, sh.theta_dm).ok_or(ShootError::InvalidScene {
        field: "theta_dm",
        value: sh.theta_dm.to_degrees(),
        allowed: "|theta_dm| < 175 deg",
    })?;
    let dry = (0..=n)
        .map(|k| {
            let r = sh.a + (1.0 - sh.a) * k as f64 / n as f64;
            [r, cat.z(r)]
        })
        .collect();
    Ok(ShootOutline {
        drop: drop_pts,
        wet,
        dry,
        report: rep,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_outline_closes_at_the_triple_point_and_the_clamp() {
        let scene = Scene::default_scene();
        let o = membrane_outline(&scene, &ShootSettings::default(), 200).unwrap();
        let (d, w, y) = (o.drop.last().unwrap(), o.wet.last().unwrap(), o.dry[0]);
        assert!(
            (d[0] - w[0]).abs() < 1e-8 && (d[1] - w[1]).abs() < 1e-8,
            "{d:?} {w:?}"
        );
        assert!((d[0] - y[0]).abs() < 1e-12 && (d[1] - y[1]).abs() < 1e-8);
        let c = o.dry.last().unwrap();
        assert!((c[0] - 1.0).abs() < 1e-15 && c[1].abs() < 1e-8, "{c:?}");
        assert!((d[0] - o.report.contact_radius).abs() < 1e-8);
        assert!((o.drop[0][1] - o.report.apex_height).abs() < 1e-8);
    }
}
