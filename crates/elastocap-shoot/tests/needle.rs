//! Needle drops (pendant-drop tensiometry) by shooting, against closed
//! forms and an independent integration written here (fixed-step RK4 in
//! arc length, the crossing of the rim by secant, the volume by secant in
//! the apex curvature).

use std::f64::consts::PI;

use elastocap_model::{ContactState, NoEquilibrium, Scene};
use elastocap_shoot::{
    needle_branch, needle_drop, needle_max_volume, BranchEnd, ShootError, ShootSettings, Touch,
};

fn needle(v: f64, w2: Option<f64>, extra: &str) -> Scene {
    let g = w2.map_or(String::new(), |w| format!("[gravity]\nomega2 = {w}\n"));
    Scene::from_toml_str(&format!(
        "kind = \"pendent\"\n[drop]\nvolume = {v}\n[substrate]\nneedle = true\n{g}{extra}"
    ))
    .unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Without gravity the drop is a spherical cap through the rim:
/// V = pi f(alpha), beta = sin alpha, depth (1 - cos alpha) / sin alpha.
#[test]
fn without_gravity_the_drop_is_the_cap_through_the_rim() {
    let st = ShootSettings::default();
    for v in [0.3, 2.0, 6.0] {
        let r = needle_drop(&needle(v, None, ""), &st).unwrap();
        let a = r.theta_d_deg.to_radians();
        let f = (2.0 - 3.0 * a.cos() + a.cos().powi(3)) / (3.0 * a.sin().powi(3));
        assert!(rel(PI * f, v) < 1e-11, "V {v}: {}", PI * f);
        assert!(
            rel(r.apex_curvature, a.sin()) < 1e-11,
            "{}",
            r.apex_curvature
        );
        assert!(rel(r.apex_height, -(1.0 - a.cos()) / a.sin()) < 1e-11);
        let c = r.contact.unwrap();
        assert!(rel(c.drop_area, 2.0 * PI * (1.0 - a.cos()) / a.sin().powi(2)) < 1e-11);
        assert_eq!(c.contact_state, ContactState::Pinned);
        assert!(c.max_volume.is_nan() && c.pinning_force.is_nan());
        assert_eq!(c.worthington, 0.0);
        assert!(r.contact_radius == 1.0 || rel(r.contact_radius, 1.0) < 1e-12);
        assert!(r.errors.as_ref().unwrap().of("apex_curvature") < 1e-9);
    }
}

/// The independent check: y = (r, z, psi, V, area / 2 pi) from the apex.
struct Rk4 {
    w2: f64,
}

impl Rk4 {
    fn f(&self, beta: f64, y: [f64; 5]) -> [f64; 5] {
        let (r, z, p) = (y[0], y[1], y[2]);
        [
            p.cos(),
            p.sin(),
            2.0 * beta - self.w2 * z - p.sin() / r,
            PI * r * r * p.sin(),
            r,
        ]
    }
    fn step(&self, beta: f64, y: [f64; 5], h: f64) -> [f64; 5] {
        let add = |a: [f64; 5], b: [f64; 5], c: f64| {
            let mut o = a;
            for i in 0..5 {
                o[i] += c * b[i];
            }
            o
        };
        let k1 = self.f(beta, y);
        let k2 = self.f(beta, add(y, k1, h / 2.0));
        let k3 = self.f(beta, add(y, k2, h / 2.0));
        let k4 = self.f(beta, add(y, k3, h));
        let mut o = y;
        for i in 0..5 {
            o[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        o
    }
    /// The state where the meridian crosses r = 1 with the tangent angle
    /// nearest `psi_near` (the branch's crossing).
    fn rim(&self, beta: f64, psi_near: f64) -> [f64; 5] {
        let h = 1e-3;
        let s0 = 1e-5;
        let mut y = [s0, 0.5 * beta * s0 * s0, beta * s0, 0.0, 0.5 * s0 * s0];
        let mut best: Option<[f64; 5]> = None;
        for _ in 0..200_000 {
            let n = self.step(beta, y, h);
            if (y[0] - 1.0) * (n[0] - 1.0) <= 0.0 {
                // the crossing inside this step: secant on the step length
                let (mut a, mut b) = (0.0, h);
                let (mut fa, mut fb) = (y[0] - 1.0, n[0] - 1.0);
                for _ in 0..60 {
                    let c = b - fb * (b - a) / (fb - fa);
                    let fc = self.step(beta, y, c)[0] - 1.0;
                    a = b;
                    fa = fb;
                    b = c;
                    fb = fc;
                    if fc.abs() < 1e-15 {
                        break;
                    }
                }
                let at = self.step(beta, y, b);
                if best.is_none_or(|q| (at[2] - psi_near).abs() < (q[2] - psi_near).abs()) {
                    best = Some(at);
                }
            }
            y = n;
            if y[0] <= 0.0 || y[2].abs() > 2.0 * PI || y[1] > 200.0 {
                break;
            }
        }
        best.expect("a crossing of the rim")
    }
    /// beta with the volume `v`, by secant from `beta0`; the rim state.
    fn solve(&self, v: f64, beta0: f64, psi: f64) -> (f64, [f64; 5]) {
        let vol = |b: f64| self.rim(b, psi)[3] - v;
        let (mut a, mut b) = (beta0 * (1.0 + 1e-6), beta0);
        let (mut fa, mut fb) = (vol(a), vol(b));
        for _ in 0..40 {
            if fb == 0.0 || (b - a).abs() < 1e-15 * b.abs() {
                break;
            }
            let c = b - fb * (b - a) / (fb - fa);
            a = b;
            fa = fb;
            b = c;
            fb = vol(b);
        }
        (b, self.rim(b, psi))
    }
}

/// Before and after the equator (rim angle below and above 90 deg),
/// tensiometry-sized drops (omega2 ~ 0.02, Wo 0.3 - 0.8) included: the
/// apex curvature, the apex depth, the angle at the rim and the area
/// against the independent integration to 1e-9.
#[test]
fn needle_drops_match_an_independent_integration() {
    let st = ShootSettings::default();
    let cases = [
        (0.0175, 0.8),   // a cap, rim angle ~ 60 deg
        (0.0175, 8.0),   // past the equator
        (0.0175, 180.0), // Wo = 0.50, the scene
        (0.02, 2.0 * PI * 0.3 / 0.02),
        (0.02, 2.0 * PI * 0.6 / 0.02),
        (0.02, 2.0 * PI * 0.8 / 0.02),
        (1.0, 3.0),
    ];
    for (w2, v) in cases {
        let r = needle_drop(&needle(v, Some(w2), ""), &st).unwrap();
        let c = r.contact.unwrap();
        assert!(rel(c.worthington, v * w2 / (2.0 * PI)) < 1e-15);
        let rk = Rk4 { w2 };
        let (beta, y) = rk.solve(v, r.apex_curvature, r.theta_d_deg.to_radians());
        let e = r.errors.as_ref().unwrap();
        eprintln!(
            "w2 {w2} V {v:.3}: beta {:.3e} depth {:.3e} angle {:.3e} area {:.3e} (estimates {:.1e} {:.1e}); rim {:.2} deg",
            rel(r.apex_curvature, beta),
            rel(r.apex_height, -y[1]),
            (r.theta_d_deg - y[2].to_degrees()).abs(),
            rel(c.drop_area, 2.0 * PI * y[4]),
            e.of("apex_curvature"),
            e.of("apex_height"),
            r.theta_d_deg
        );
        assert!(
            rel(r.apex_curvature, beta) < 1e-9,
            "beta {} {beta}",
            r.apex_curvature
        );
        assert!(
            rel(r.apex_height, -y[1]) < 1e-9,
            "depth {} {}",
            r.apex_height,
            y[1]
        );
        assert!((r.theta_d_deg - y[2].to_degrees()).abs() < 1e-8);
        assert!(rel(c.drop_area, 2.0 * PI * y[4]) < 1e-9);
        assert!(r.apex_height < 0.0 && r.stable);
        // the estimates are honest and small
        assert!(
            e.of("apex_curvature") < 1e-8
                && e.of("apex_height") < 1e-8 * r.apex_height.abs().max(1.0)
        );
    }
}

/// The largest drop: the fold of V, against the independent integration's
/// maximum of V over beta; below it the drop hangs, above it detaches.
#[test]
fn the_largest_volume_is_the_fold() {
    let st = ShootSettings::default();
    let w2 = 0.0175;
    let m = needle_max_volume(&needle(1.0, Some(w2), ""), &st).unwrap();
    assert!(m.error > 0.0 && m.error < 1e-7 * m.volume, "{}", m.error);
    // golden section of the independent V(beta) near the fold's beta
    let rk = Rk4 { w2 };
    let psi = m.report.theta_d_deg.to_radians();
    let vol = |b: f64| rk.rim(b, psi)[3];
    let b0 = m.report.apex_curvature;
    let (mut lo, mut hi) = (b0 * 0.99, b0 * 1.01);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let (c, d) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if vol(c) > vol(d) {
            hi = d
        } else {
            lo = c
        }
    }
    let vmax = vol(0.5 * (lo + hi));
    eprintln!(
        "V_max {} (independent {vmax}), +- {:.1e}",
        m.volume, m.error
    );
    assert!(rel(m.volume, vmax) < 1e-9, "{} {vmax}", m.volume);
    let wo = m.volume * w2 / (2.0 * PI);
    assert!(wo > 0.8 && wo < 0.85, "Wo at the fold {wo}");
    let below = needle_drop(&needle(0.999 * m.volume, Some(w2), ""), &st).unwrap();
    assert!(rel(below.contact.unwrap().max_volume, m.volume) < 1e-12);
    assert!(
        rel(
            below.error_of(elastocap_model::Quantity::MaxVolume),
            m.error
        ) < 1e-12
    );
    match needle_drop(&needle(1.001 * m.volume, Some(w2), ""), &st) {
        Err(ShootError::NoEquilibrium {
            reason: NoEquilibrium::Fold { limit, .. },
            ..
        }) => assert!(rel(limit, m.volume) < 1e-8, "{limit}"),
        other => panic!("{other:?}"),
    }
}

/// Past the largest volume the branch goes on, unstable: for a thin
/// needle the neck narrows (to 1.2 % of the needle's radius at the far
/// branch's smallest drop, the second fold) without pinching, through
/// folds that never end, so the walk stops after the folds asked for; a
/// thick needle's far branch ends at the rim (the surface turns into the
/// tip); a still thicker one holds no small drop at all.
#[test]
fn the_far_branch_ends_typed() {
    let st = ShootSettings::default();
    let thin = needle_branch(&needle(1.0, Some(0.0175), ""), &st, 2).unwrap();
    let BranchEnd::Folds { folds: 2, volume } = thin.end else {
        panic!("{:?}", thin.end)
    };
    assert!(
        thin.folds[0] > 295.0 && thin.folds[0] < 296.0,
        "{:?}",
        thin.folds
    );
    assert!(volume > 5.0 && volume < 7.0, "{volume}");
    let fold = thin.points.iter().position(|p| !p.stable).unwrap();
    assert!(thin.points[fold..].iter().all(|p| !p.stable));
    assert!(thin.points[..fold]
        .windows(2)
        .all(|w| w[1].volume > w[0].volume));
    let last = thin.points.last().unwrap();
    assert!(
        last.neck_radius > 0.0 && last.neck_radius < 0.05,
        "{last:?}"
    );
    let thick = needle_branch(&needle(1.0, Some(10.0), ""), &st, 4).unwrap();
    let BranchEnd::LeavesRim { angle_deg, .. } = thick.end else {
        panic!("{:?}", thick.end)
    };
    assert!(angle_deg < 0.0 && angle_deg > -1.0, "{angle_deg}");
    assert_eq!(thick.folds.len(), 1);
    // the drop sags around a raised centre inside the tip (at omega2 = 20
    // with a negative angle at the rim already)
    for (v, w2, angle) in [
        (0.002, 40.0, false),
        (0.05, 40.0, false),
        (0.05, 20.0, true),
    ] {
        match needle_drop(&needle(v, Some(w2), ""), &st) {
            Err(ShootError::NoEquilibrium {
                reason: NoEquilibrium::Touches { needle: true },
                ..
            }) if !angle => {}
            Err(ShootError::NoEquilibrium {
                reason: NoEquilibrium::LeavesPin { angle_deg, .. },
                ..
            }) if angle => assert!(angle_deg < 0.0),
            other => panic!("V {v}: {other:?}"),
        }
    }
    let _ = Touch::Itself;
}

/// Gibbs' criterion at the rim of a needle with a Young angle of 30 deg:
/// the line stays on the rim for angles in [30, 120] deg; a large drop
/// would climb the wall, a small one recede onto the tip: typed refusals.
#[test]
fn gibbs_criterion_at_the_rim() {
    let st = ShootSettings::default();
    let wet = "[surface]\ngamma_sv = 1\nyoung_angle_deg = 30\n";
    let ok = needle_drop(&needle(1.5, Some(0.0175), wet), &st).unwrap();
    assert!(ok.theta_d_deg > 30.0 && ok.theta_d_deg < 120.0);
    for (v, above) in [(180.0, true), (0.2, false)] {
        match needle_drop(&needle(v, Some(0.0175), wet), &st) {
            Err(ShootError::NoEquilibrium {
                reason:
                    NoEquilibrium::LeavesPin {
                        angle_deg,
                        min_deg,
                        max_deg,
                        needle: true,
                    },
                ..
            }) => {
                assert!((min_deg - 30.0).abs() < 1e-9 && (max_deg - 120.0).abs() < 1e-9);
                assert_eq!(angle_deg > max_deg, above, "{angle_deg}");
                let e = needle_drop(&needle(v, Some(0.0175), wet), &st)
                    .unwrap_err()
                    .to_string();
                assert!(e.contains(if above { "climb" } else { "recede" }), "{e}");
            }
            other => panic!("V {v}: {other:?}"),
        }
    }
    // without a Young angle any wettability: only the geometric [0, 270]
    assert!(needle_drop(&needle(180.0, Some(0.0175), ""), &st).is_ok());
}
