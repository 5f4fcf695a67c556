//! The equilibrium on the branch from small drops, for any [`Shooting`]
//! system (the membrane and the rigid plane).
//!
//! Path: the zero-gravity start at V_s = min(V, start_volume) is polished
//! by Newton; gravity omega2 is switched on at V_s; then ln V grows to the
//! scene's volume. Both stages are pseudo-arclength continuation by the
//! workspace's one path follower (`elastocap_path`), so a fold ends the
//! stage, located, and is reported with its physical reason
//! (`classify.rs`). Fallbacks when switching gravity on at V_s finds no
//! equilibrium: switch it on at the full volume, or at V_s / 30, V_s / 900
//! (the largest drop of a branch can be smaller than V_s).

use elastocap_model::scene::MIN_VOLUME;
use elastocap_model::{Material, Scene};
use elastocap_path::{follow_arclength, Branch, Options};

use crate::branch::ShootBranch;
use crate::classify;
use crate::newton::NewtonParams;
use crate::rk::Tolerance;
use crate::stage::{Shooting, Stage};
use crate::work::Work;
use crate::{ShootError, ShootSettings};

/// Newton iterations of one continuation corrector: from a good predictor
/// Newton converges in a few; more means the step is too long.
pub const CORRECTOR_ITERATIONS: usize = 12;

/// Refuse a material the shooting equations do not describe.
pub fn supported(scene: &Scene) -> Result<(), ShootError> {
    let Some(m) = scene.membrane() else {
        return Err(ShootError::InvalidScene {
            field: "substrate.rigid",
            value: 1.0,
            allowed: "a [membrane] scene here (a rigid substrate is solved by rigid_plane)",
        });
    };
    if m.swollen() {
        // (5.9) then asks for a stretch jump; the shooting imposes (5.12)
        return Err(ShootError::InvalidScene {
            field: "membrane.wet_alpha0_ratio",
            value: m.wet_alpha0_ratio(),
            allowed: "1 (the shooting assumes stretch continuity (5.12)); use the FE solver",
        });
    }
    match m.material() {
        // uniform equibiaxial tension (2.11): the shooting equations hold
        Material::I2 { .. } => Ok(()),
        other @ (Material::MooneyRivlin { .. } | Material::NeoHookean { .. }) => {
            Err(ShootError::UnsupportedMaterial {
                material: other.name().to_string(),
            })
        }
    }
}

pub fn tolerance(st: &ShootSettings) -> Tolerance {
    Tolerance {
        rtol: st.rtol,
        atol: st.atol,
    }
}

/// Newton parameters with at most `cap` iterations per solve.
pub fn newton_params(st: &ShootSettings, cap: usize) -> NewtonParams {
    NewtonParams {
        tol: st.newton_tol,
        max_iter: cap,
        fd_step: st.fd_step,
        floor: 0.1,
    }
}

/// Step control of the path follower (steps in scaled coordinates).
pub fn options(st: &ShootSettings, first_step: f64) -> Options {
    Options {
        first_step,
        min_step: 1e-7,
        max_step: 0.15,
        grow: 1.5,
        cheap_iterations: 3,
        max_steps: st.max_continuation_steps,
        through_folds: false,
        window: None,
    }
}

/// A branch for `sys` with continuation correctors.
pub fn corrector<'w, S: Shooting<N>, const N: usize>(
    sys: S,
    work: &'w mut Work,
    st: &ShootSettings,
) -> ShootBranch<'w, S, N> {
    ShootBranch::new(
        sys,
        work,
        newton_params(st, st.max_newton.min(CORRECTOR_ITERATIONS)),
    )
}

/// Newton without gravity at volume `v` from a start guess (max_newton
/// iterations).
fn polish<S: Shooting<N>, const N: usize>(
    sys: &S,
    work: &mut Work,
    st: &ShootSettings,
    v: f64,
    x0: [f64; N],
) -> Result<[f64; N], ShootError> {
    let g = sys.at(Stage::Gravity { volume: v });
    let mut b = ShootBranch::new(g, work, newton_params(st, st.max_newton));
    match b.solve_at(0.0, &x0) {
        Ok(x) => Ok(x),
        Err(f) => Err(classify::failed_start(sys, b.work, (0.0, v), x0, f)),
    }
}

/// One stage from (lambda0, x0) to `target`, typed.
pub fn follow<S: Shooting<N>, const N: usize>(
    sys: S,
    work: &mut Work,
    st: &ShootSettings,
    x0: [f64; N],
    lambda0: f64,
    target: f64,
    first_step: f64,
) -> Result<[f64; N], ShootError> {
    let mut b = corrector(sys, work, st);
    let path = follow_arclength(
        &mut b,
        x0,
        lambda0,
        &[target],
        &options(st, first_step),
        true,
    );
    classify::finish(&b, &path, (lambda0, x0), target)
}

/// The equilibrium at volume `v` with gravity `w2`, from the zero-gravity
/// start by continuation in omega2.
fn gravity_on<S: Shooting<N>, const N: usize>(
    sys: &S,
    work: &mut Work,
    st: &ShootSettings,
    v: f64,
    w2: f64,
) -> Result<[f64; N], ShootError> {
    let x0 = sys.zero_gravity(v)?;
    let x = polish(sys, work, st, v, x0)?;
    follow(
        sys.at(Stage::Gravity { volume: v }),
        work,
        st,
        x,
        0.0,
        w2,
        0.1,
    )
}

/// Grow the volume from `vs` (state `x`, at gravity `w2`) to `v`.
fn grow_volume<S: Shooting<N>, const N: usize>(
    sys: &S,
    work: &mut Work,
    st: &ShootSettings,
    x: [f64; N],
    (vs, v): (f64, f64),
    w2: f64,
) -> Result<[f64; N], ShootError> {
    if vs == v {
        return Ok(x);
    }
    let s = sys.at(Stage::Volume { omega2: w2 });
    follow(s, work, st, x, vs.ln(), v.ln(), 0.05)
}

/// The equilibrium of `sys` at (omega2 = w2, V = v) on the branch from
/// small drops.
pub fn equilibrium<S: Shooting<N>, const N: usize>(
    sys: &S,
    work: &mut Work,
    st: &ShootSettings,
    v: f64,
    w2: f64,
) -> Result<[f64; N], ShootError> {
    if w2 == 0.0 {
        let x0 = sys.zero_gravity(v)?;
        return polish(sys, work, st, v, x0);
    }
    // another path may still succeed (never after the budget is spent)
    let retry = |e: &ShootError| {
        matches!(
            e,
            ShootError::NoEquilibrium { .. } | ShootError::Stalled { .. }
        )
    };
    let vs = v.min(st.start_volume);
    let first = match gravity_on(sys, work, st, vs, w2) {
        Ok(x) => return grow_volume(sys, work, st, x, (vs, v), w2),
        Err(e) if retry(&e) => e,
        Err(e) => return Err(e),
    };
    if vs < v {
        // near the closing edge of Neumann's triangle small drops can be
        // engulfed where larger ones are not
        match gravity_on(sys, work, st, v, w2) {
            Ok(x) => return Ok(x),
            Err(e) if retry(&e) => {}
            Err(e) => return Err(e),
        }
    }
    for k in 1..=2 {
        let vk = vs / 30f64.powi(k);
        if vk < MIN_VOLUME {
            break;
        }
        match gravity_on(sys, work, st, vk, w2) {
            Ok(x) => return grow_volume(sys, work, st, x, (vk, v), w2),
            Err(e) if retry(&e) => {}
            Err(e) => return Err(e),
        }
    }
    Err(first)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::membrane::Membrane;
    use crate::shape::{Closure, Problem, M};
    use elastocap_model::{Budget, Kind};

    pub fn solve_uniform(scene: &Scene, st: &ShootSettings) -> Result<[f64; M], ShootError> {
        let sys = Membrane::new(scene, tolerance(st), Stage::Volume { omega2: 0.0 });
        let mut work = Work::new(scene.budget());
        equilibrium(&sys, &mut work, st, scene.volume(), scene.gravity())
    }

    pub fn problem(scene: &Scene, st: &ShootSettings, w2: f64, v: f64) -> Problem {
        Problem::new(scene, tolerance(st), w2, v, Closure::Uniform)
    }

    /// The converged shape satisfies every shooting equation, in particular
    /// (B4) and (3.15), to 1e-10, for both kinds with gravity.
    #[test]
    fn volume_pretension_and_triple_point_are_satisfied() {
        let st = ShootSettings::default();
        for (kind, v) in [(Kind::Sessile, 0.05), (Kind::Pendent, 0.0548)] {
            let scene = Scene::default_scene()
                .with_kind(kind)
                .with_volume(v)
                .unwrap();
            let x = solve_uniform(&scene, &st).unwrap();
            let pb = problem(&scene, &st, 10.0, v);
            let s = pb.shape(&x).unwrap();
            assert!((s.volume - v).abs() < 1e-10 * v, "volume {}", s.volume);
            assert!((s.t0 - 1.5).abs() < 1e-10 * 1.5, "T0 {}", s.t0);
            assert!((s.z_wm - s.z_t).abs() < 1e-10, "triple point heights");
            assert!(s.z_clamp.abs() < 1e-10, "clamp");
            assert!((s.theta_wm - s.theta_wm_closure).abs() < 1e-10);
            // the pressure at the apex is the Laplace pressure 2 beta
            assert!((s.p - s.beta * 2.0 - 10.0 * s.z_apex).abs() < 1e-12);
        }
    }

    /// A pendent drop on a nearly rigid hydrophobic membrane has a largest
    /// volume: along the drop's arc length the volume passes a maximum near
    /// 0.0324, and `shoot` beyond it reports NoEquilibrium.
    #[test]
    fn pendent_branch_ends_at_a_largest_volume() {
        let text = elastocap_model::scene::DEFAULT_SCENE_TOML
            .replace("kind = \"sessile\"", "kind = \"pendent\"")
            .replace("pretension = 1.5", "pretension = 20.0")
            .replace("young_angle_deg = 75", "young_angle_deg = 120")
            .replace("volume = 0.05", "volume = 0.03");
        let scene = Scene::from_toml_str(&text).unwrap();
        let st = ShootSettings::default();
        let x0 = solve_uniform(&scene, &st).unwrap();
        let pb = problem(&scene, &st, 10.0, 0.03);
        let (mut x, s0) = (x0, x0[1]);
        let mut vols = vec![];
        for k in 0..12 {
            // prescribe the drop's arc length instead of the volume
            let target = s0 * (1.0 + 0.01 * k as f64);
            let f = |y: &[f64]| {
                let mut r = pb.residual(&y.try_into().unwrap())?.to_vec();
                r[3] = y[1] - target;
                Ok(r)
            };
            let s = crate::newton::solve(f, &x, &newton_params(&st, st.max_newton)).unwrap();
            x.copy_from_slice(&s.x);
            vols.push(pb.shape(&x).unwrap().volume);
        }
        let vmax = vols.iter().cloned().fold(0.0, f64::max);
        assert!(vmax > 0.032 && vmax < 0.0325, "largest volume {vmax}");
        assert!(
            vols.last().unwrap() < &vmax && vols[0] < vmax,
            "a maximum inside"
        );
        let big = scene.with_volume(0.05).unwrap();
        let e = crate::shoot(&big, &st).unwrap_err();
        assert!(matches!(e, ShootError::NoEquilibrium { .. }), "{e}");
        assert!(e.to_string().contains("fold"), "{e}");
    }

    /// The Fig 3 setting (T0 = 2, gamma_sv = gamma_sl = 0.5, omega2 = 10):
    /// past its fold near V = 0.99 the branch returns to smaller volumes as
    /// ever deeper pouches with a shrinking contact circle, and the wet
    /// membrane turns past 90 deg (not a graph over r); the arc-length
    /// formulation follows it, and no point of it reaches V = 2.
    #[test]
    fn fig3_branch_turns_back_into_a_closing_pouch() {
        let text = "kind = \"sessile\"\n[drop]\nvolume = 2.0\n[membrane]\npretension = 2.0\n\
                    [surface]\ngamma_sv = 0.5\ngamma_sl = 0.5\n[gravity]\nomega2 = 10.0\n";
        let scene = Scene::from_toml_str(text).unwrap();
        let st = ShootSettings::default();
        let start = scene.with_volume(0.9).unwrap();
        let x = solve_uniform(&start, &st).unwrap();
        let sys = Membrane::new(&scene, tolerance(&st), Stage::Volume { omega2: 10.0 });
        let at_v = |l: f64| sys.problem(l);
        let (mut vmax, mut turned, mut last_a) = (0.0_f64, false, 1.0_f64);
        let mut shrinking = true;
        let mut wm_max = 0.0_f64;
        let mut n = 0;
        let mut trace = |lam: f64, x: &[f64; M]| {
            n += 1;
            let pb = at_v(lam);
            let s = pb.shape(x).unwrap();
            let r = pb.residual_of(&s);
            assert!(r.iter().all(|v| v.abs() < 1e-8), "{r:?}");
            let v = lam.exp();
            assert!(v < 1.0, "the branch reaches V = {v}");
            if v < vmax {
                turned = true;
            }
            vmax = vmax.max(v);
            if turned && vmax - v > 0.1 {
                shrinking &= s.a < last_a;
                last_a = s.a;
                wm_max = wm_max.max(s.theta_wm);
            }
            n < 600 && s.theta_wm < 95f64.to_radians()
        };
        // through the fold, every step kept; the trace ends the walk
        let mut work = Work::new(Budget::default());
        let mut b = corrector(sys.clone(), &mut work, &st);
        let opts = Options {
            through_folds: true,
            window: Some((1e-6f64.ln(), 2f64.ln())),
            max_steps: 600,
            ..options(&st, 0.05)
        };
        let path = follow_arclength(&mut b, x, 0.9f64.ln(), &[2f64.ln()], &opts, true);
        for p in &path.points {
            if !trace(p.lambda, &p.state) {
                break;
            }
        }
        assert!(turned && vmax > 0.985 && vmax < 0.995, "V_max {vmax}");
        assert!(shrinking, "the contact circle closes on the way back");
        assert!(
            wm_max > 90f64.to_radians(),
            "theta_wm {}",
            wm_max.to_degrees()
        );
    }
}
