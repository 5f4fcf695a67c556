//! `elastocap family`: the force-only family of §4 — the FE with the
//! contact line's reference radius A frozen at N values, each member beside
//! the shooting family member with the same A (Appendix B with (3.7),
//! (3.10), (3.15)). The energy is lowest where the stretch jump vanishes:
//! the natural boundary condition (5.12).

use elastocap_fe::{Request, Settings, Solution, Solver};
use elastocap_model::{Scene, Status};
use elastocap_shoot::{shoot_family_member, FamilyMember, ShootSettings};
use serde::Serialize;

use crate::output::{self, AppError, Exit, Output};

/// Largest number of family members one command computes.
pub const MAX_MEMBERS: usize = 1000;
/// Range of a frozen A.
pub const A_RANGE: (f64, f64) = (1e-3, 0.999);

/// Parse "A0:A1:N".
pub fn parse_range(text: &str) -> Result<(f64, f64, usize), AppError> {
    let bad = || AppError::Invalid {
        field: "--contact-reference".into(),
        value: format!("{text:?}"),
        allowed: format!(
            "A0:A1:N with {} <= A0 < A1 <= {} and 2 <= N <= {MAX_MEMBERS}",
            A_RANGE.0, A_RANGE.1
        ),
    };
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() != 3 {
        return Err(bad());
    }
    let a0: f64 = parts[0].trim().parse().map_err(|_| bad())?;
    let a1: f64 = parts[1].trim().parse().map_err(|_| bad())?;
    let n: usize = parts[2].trim().parse().map_err(|_| bad())?;
    if !(a0 >= A_RANGE.0 && a0 < a1 && a1 <= A_RANGE.1 && (2..=MAX_MEMBERS).contains(&n)) {
        return Err(bad());
    }
    Ok((a0, a1, n))
}

/// One member of the force-only family; the numbers are `None` when the
/// member did not converge (its `status` says how it ended).
#[derive(Debug, Serialize)]
pub struct Member {
    /// the frozen reference radius A of the contact line
    pub contact_reference: f64,
    /// how the member's solve ended
    pub status: Status,
    /// the drop volume V
    pub volume: f64,
    /// the drop angle theta_d (deg)
    pub theta_d_deg: Option<f64>,
    /// the stretch jump |lambda_s,wet - lambda_s,dry| at the triple point
    pub stretch_jump: Option<f64>,
    /// (lambda_s,wet - lambda_s,dry) / lambda_s,dry, signed
    pub stretch_jump_signed: Option<f64>,
    /// the free energy H_T (5.1)
    pub energy: Option<f64>,
    /// the residual of Neumann's triangle (2.27)
    pub force_balance_residual: Option<f64>,
    /// the shooting family member with the same A
    pub shooting_contact_reference: Option<f64>,
    /// the shooting member's theta_d (deg)
    pub shooting_theta_d_deg: Option<f64>,
    /// the shooting member's H_T
    pub shooting_energy: Option<f64>,
    /// the shooting member's stretch jump
    pub shooting_stretch_jump: Option<f64>,
}

/// The shooting member whose A is `a` (secant iterations on its drop
/// angle from `theta0`).
pub fn shooting_member_at(scene: &Scene, a: f64, theta0: f64) -> Option<FamilyMember> {
    let st = ShootSettings::default();
    let at = |th: f64| shoot_family_member(scene, th, &st).ok();
    let (mut t0, mut m0) = (theta0, at(theta0)?);
    let mut t1 = theta0 + 1e-3;
    let mut m1 = at(t1)?;
    for _ in 0..12 {
        let (f0, f1) = (m0.contact_reference - a, m1.contact_reference - a);
        if f1.abs() < 1e-11 {
            return Some(m1);
        }
        if f1 == f0 {
            break;
        }
        let t2 = t1 - f1 * (t1 - t0) / (f1 - f0);
        (t0, m0) = (t1, m1);
        t1 = t2;
        m1 = at(t1)?;
    }
    ((m1.contact_reference - a).abs() < 1e-8).then_some(m1)
}

/// The FE family with frozen A (warm-started member to member, one symbolic factorization).
pub fn members(scene: &Scene, (a0, a1, n): (f64, f64, usize)) -> Vec<Member> {
    let mut solver = Solver::new(Settings::default()).expect("default settings are valid");
    let mut prev: Option<Solution> = None;
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let a = a0 + (a1 - a0) * k as f64 / (n - 1) as f64;
        let mut req = Request::new(scene).with_frozen_contact_reference(a);
        if let Some(p) = prev.as_ref().filter(|p| p.equilibrium()) {
            req = req.with_start(p.state());
        }
        let sol = solver.solve_request(&req);
        let mut m = Member {
            contact_reference: a,
            status: Status::ContinuationStalled,
            volume: scene.volume(),
            theta_d_deg: None,
            stretch_jump: None,
            stretch_jump_signed: None,
            energy: None,
            force_balance_residual: None,
            shooting_contact_reference: None,
            shooting_theta_d_deg: None,
            shooting_energy: None,
            shooting_stretch_jump: None,
        };
        if let Ok(sol) = sol {
            m.status = sol.status();
            if sol.equilibrium() {
                let rep = elastocap_fe::report::report(&sol);
                m.theta_d_deg = Some(rep.theta_d_deg);
                m.stretch_jump = Some(rep.stretch_jump);
                m.stretch_jump_signed =
                    Some((rep.stretch_s_wet - rep.stretch_s_dry) / rep.stretch_s_dry);
                m.energy = Some(rep.energy);
                m.force_balance_residual = Some(rep.force_balance_residual);
                if let Some(sh) = shooting_member_at(scene, a, rep.theta_d_deg.to_radians()) {
                    m.shooting_contact_reference = Some(sh.contact_reference);
                    m.shooting_theta_d_deg = Some(sh.theta_d.to_degrees());
                    m.shooting_energy = Some(sh.energy);
                    m.shooting_stretch_jump = Some(sh.stretch_jump);
                }
                prev = Some(sol);
            }
        }
        out.push(m);
    }
    out
}

/// `elastocap family`.
pub fn run(scene: &Scene, range: (f64, f64, usize), json: bool) -> Output {
    let members = members(scene, range);
    let ok = members.iter().all(|m| m.status.converged());
    let mut o = Output::new();
    if json {
        o.push(&output::json(&members));
    } else {
        o.line(&format!(
            "{:>10} {:>26} {:>14} {:>12} {:>18} {:>10} | {:>12} {:>18}",
            "A",
            "status",
            "theta_d [deg]",
            "stretch jump",
            "energy H_T",
            "(2.27)",
            "shooting A",
            "shooting H_T"
        ));
        let f = |x: Option<f64>, p: usize, e: bool| {
            x.map_or("-".to_string(), |v| {
                if e {
                    format!("{v:.p$e}")
                } else {
                    format!("{v:.p$}")
                }
            })
        };
        for m in &members {
            o.line(&format!(
                "{:>10.6} {:>26} {:>14} {:>12} {:>18} {:>10} | {:>12} {:>18}",
                m.contact_reference,
                m.status.as_str(),
                f(m.theta_d_deg, 6, false),
                f(m.stretch_jump, 3, true),
                f(m.energy, 12, false),
                f(m.force_balance_residual, 1, true),
                f(m.shooting_contact_reference, 6, false),
                f(m.shooting_energy, 12, false),
            ));
        }
    }
    if ok {
        o
    } else {
        o.ended(
            Exit::NoEquilibrium,
            "some family members did not converge (see their status)",
        )
    }
}
