//! Membrane constitutive laws: the strain energy W(lambda_s, lambda_phi)
//! per pre-stretched area and the mechanical tensions it implies (2.6).
//!
//! Stretches are measured from the pre-stretched (intermediate) state, the
//! reference of the FE mesh; energies are nondimensional (by gamma r0^2).
//! With W per pre-stretched area, T_s^m = (1/lambda_phi) dW/dlambda_s and
//! T_phi^m = (1/lambda_s) dW/dlambda_phi hold as in (2.6) (the factor
//! lambda_0 of the unstretched reference cancels).
//!
//! Laws: the paper's I2 membrane (3.2) with I2 ~ (lambda_s lambda_phi)^2,
//! and the Mooney–Rivlin membrane (3.1) with the full invariants (2.8)
//! (neo-Hookean: c1 = 1). The pre-stretch lambda_0 follows from T0 by the
//! exact equibiaxial relation [`equibiaxial_tension`].

use nalgebra::SVector;
use num_dual::{DualNum, DualSVec64};
use serde::Serialize;

use crate::error::SceneError;
use crate::field::{checked, unknown_value, MAX_MAGNITUDE};

/// What `membrane.material` may be.
pub const ALLOWED_MATERIAL: &str = "\"i2\" (the paper's I2 membrane, the default), \
     \"mooney-rivlin\" (with c1 and alpha0) or \"neo-hookean\" (with alpha0)";

const ALLOWED_ALPHA0: &str = "a scaled shear modulus 0 < alpha0 = mu t0 / gamma <= 1e6";
const ALLOWED_C1: &str = "a Mooney-Rivlin constant 0 <= c1 <= 1 (3.1)";

/// The membrane material a scene names, with its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "material", rename_all = "kebab-case")]
pub enum Material {
    /// W = W(I2) with I2 ~ (lambda_s lambda_phi)^2 (3.2): equibiaxial
    /// tension (2.11). `alpha0 = mu t0 / gamma` is optional: it only
    /// fixes the pre-stretch lambda_0 (3.14), which the shape does not need.
    I2 {
        /// alpha0 = mu t0 / gamma, if known (3.5b)
        alpha0: Option<f64>,
    },
    /// W = (alpha0 / 2)[c1 (I1 - 3) + (1 - c1)(I2 - 3)] (3.1) with the full
    /// invariants (2.8) of the total stretches: T_s != T_phi.
    MooneyRivlin {
        /// the Mooney–Rivlin constant c1 (3.1), 0 <= c1 <= 1
        c1: f64,
        /// alpha0 = mu t0 / gamma (3.5b)
        alpha0: f64,
    },
    /// Mooney–Rivlin with c1 = 1: W = (alpha0 / 2)(I1 - 3).
    NeoHookean {
        /// alpha0 = mu t0 / gamma (3.5b)
        alpha0: f64,
    },
}

impl Material {
    /// The name in the scene file.
    pub fn name(&self) -> &'static str {
        match self {
            Material::I2 { .. } => "i2",
            Material::MooneyRivlin { .. } => "mooney-rivlin",
            Material::NeoHookean { .. } => "neo-hookean",
        }
    }

    /// alpha0 = mu t0 / gamma, when given.
    pub fn alpha0(&self) -> Option<f64> {
        match *self {
            Material::I2 { alpha0 } => alpha0,
            Material::MooneyRivlin { alpha0, .. } | Material::NeoHookean { alpha0 } => Some(alpha0),
        }
    }

    /// The Mooney–Rivlin constant c1 of (3.1) (`None` for the I2 membrane,
    /// which is not c1 = 0 with the full I2).
    pub fn c1(&self) -> Option<f64> {
        match *self {
            Material::I2 { .. } => None,
            Material::MooneyRivlin { c1, .. } => Some(c1),
            Material::NeoHookean { .. } => Some(1.0),
        }
    }

    /// The c1 as the scene file gives it (only for "mooney-rivlin").
    pub(crate) fn c1_in_file(&self) -> Option<f64> {
        match *self {
            Material::MooneyRivlin { c1, .. } => Some(c1),
            _ => None,
        }
    }

    /// The material of a scene file's `[membrane]` table.
    pub(crate) fn from_file(
        name: &str,
        alpha0: Option<f64>,
        c1: Option<f64>,
    ) -> Result<Material, SceneError> {
        let alpha0 = match alpha0 {
            None => None,
            Some(a) => Some(checked("membrane.alpha0", a, ALLOWED_ALPHA0, |a| {
                a > 0.0 && a <= MAX_MAGNITUDE
            })?),
        };
        let no_c1 = |material: &'static str| match c1 {
            Some(value) => Err(SceneError::NotForMaterial {
                field: "membrane.c1",
                value,
                material,
                allowed: "c1 only with material = \"mooney-rivlin\" (\"neo-hookean\" is c1 = 1)",
            }),
            None => Ok(()),
        };
        let required = |a: Option<f64>, material: &'static str| {
            a.ok_or(SceneError::Missing {
                field: "membrane.alpha0",
                hint: match material {
                    "mooney-rivlin" => {
                        "allowed: material = \"mooney-rivlin\" needs alpha0 = mu t0 / gamma > 0 \
                         (it fixes the pre-stretch and the stiffness)"
                    }
                    _ => {
                        "allowed: material = \"neo-hookean\" needs alpha0 = mu t0 / gamma > 0 \
                         (it fixes the pre-stretch and the stiffness)"
                    }
                },
            })
        };
        match name {
            "i2" => {
                no_c1("i2")?;
                Ok(Material::I2 { alpha0 })
            }
            "mooney-rivlin" => {
                let c1 = c1.ok_or(SceneError::Missing {
                    field: "membrane.c1",
                    hint: "allowed: material = \"mooney-rivlin\" needs 0 <= c1 <= 1 (3.1)",
                })?;
                let c1 = checked("membrane.c1", c1, ALLOWED_C1, |c| (0.0..=1.0).contains(&c))?;
                let alpha0 = required(alpha0, "mooney-rivlin")?;
                Ok(Material::MooneyRivlin { c1, alpha0 })
            }
            "neo-hookean" => {
                no_c1("neo-hookean")?;
                Ok(Material::NeoHookean {
                    alpha0: required(alpha0, "neo-hookean")?,
                })
            }
            other => Err(unknown_value("membrane.material", other, ALLOWED_MATERIAL)),
        }
    }

    /// The pre-stretch lambda_0 from the unstretched state at mechanical
    /// pre-tension `t0m` = T0 - 2 gamma_sv: I2 (3.14, ERRATA item 6),
    /// T0^m = alpha0 lambda_0^2 (when alpha0 is given); Mooney–Rivlin the
    /// exact equibiaxial relation ([`pre_stretch`]). `None` when alpha0 is
    /// not known or no lambda_0 gives `t0m`.
    pub fn pre_stretch(&self, t0m: f64) -> Option<f64> {
        match *self {
            Material::I2 { alpha0 } => alpha0.map(|a| (t0m / a).sqrt()),
            _ => pre_stretch(t0m, self.alpha0()?, self.c1()?).ok(),
        }
    }

    /// The constitutive law at mechanical pre-tension `t0m` = T0 - 2
    /// gamma_sv. `None` when no pre-stretch gives `t0m` (a validated scene
    /// never has such a material).
    pub fn law(&self, t0m: f64) -> Option<Law> {
        match *self {
            Material::I2 { .. } => Some(Law::I2(I2Law { t0m })),
            Material::MooneyRivlin { alpha0, c1 } => Some(Law::MooneyRivlin(MooneyRivlinLaw {
                alpha0,
                c1,
                lambda0: pre_stretch(t0m, alpha0, c1).ok()?,
            })),
            Material::NeoHookean { alpha0 } => Some(Law::MooneyRivlin(MooneyRivlinLaw {
                alpha0,
                c1: 1.0,
                lambda0: pre_stretch(t0m, alpha0, 1.0).ok()?,
            })),
        }
    }
}

impl Default for Material {
    fn default() -> Material {
        Material::I2 { alpha0: None }
    }
}

/// T0^m / alpha0 of the flat membrane at equibiaxial total stretch l:
/// with I1 = 2 l^2 + l^-4 and I2 = 2 l^-2 + l^4, (2.6) gives
/// T^m = (1/l) dW/dl_s = alpha0 (1 - l^-6)(c1 + (1 - c1) l^2).
pub fn equibiaxial_tension(c1: f64, l: f64) -> f64 {
    let x = l * l;
    (1.0 - x.powi(-3)) * (c1 + (1.0 - c1) * x)
}

/// The pre-stretch lambda_0 >= 1 with T0^m = alpha0 (1 - lambda_0^-6)(c1 +
/// (1 - c1) lambda_0^2). The right side increases from 0 (lambda_0 = 1)
/// without bound for c1 < 1, towards alpha0 for c1 = 1 (neo-Hookean);
/// `Err(largest)` with the supremum alpha0 when `t0m` >= it. Solved in
/// y = lambda_0^2 - 1 by bisection to adjacent floats (the relative error of
/// the tension it gives is a few ulps).
pub fn pre_stretch(t0m: f64, alpha0: f64, c1: f64) -> Result<f64, f64> {
    let tau = t0m / alpha0;
    if c1 >= 1.0 && tau >= 1.0 {
        return Err(alpha0);
    }
    if tau.is_nan() || tau <= 0.0 {
        return Ok(1.0);
    }
    // f(y) = (1 - (1 + y)^-3)(c1 + (1 - c1)(1 + y)), without cancellation at small y
    let f = |y: f64| -(-3.0 * y.ln_1p()).exp_m1() * (c1 + (1.0 - c1) * (1.0 + y));
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while f(hi) < tau {
        lo = hi;
        hi *= 2.0;
        if !hi.is_finite() {
            return Err(alpha0);
        }
    }
    for _ in 0..2000 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) < tau {
            lo = mid
        } else {
            hi = mid
        }
    }
    let y = if (f(hi) - tau).abs() <= (tau - f(lo)).abs() {
        hi
    } else {
        lo
    };
    Ok((1.0 + y).sqrt())
}

/// A hyperelastic membrane: W(lambda_s, lambda_phi) per pre-stretched
/// area, written once generically over the number type so that solvers get
/// its exact derivatives by dual numbers.
pub trait MembraneLaw {
    /// Strain energy per pre-stretched area (the zero of W matters where
    /// two laws meet, (5.9)).
    fn energy<D: DualNum<Primitive = f64> + Copy>(&self, lambda_s: D, lambda_phi: D) -> D;

    /// Mechanical tensions (T_s^m, T_phi^m) of (2.6).
    fn tensions(&self, lambda_s: f64, lambda_phi: f64) -> (f64, f64) {
        let (_, g) = num_dual::gradient(
            |x: SVector<DualSVec64<2>, 2>| self.energy(x[0], x[1]),
            &SVector::from([lambda_s, lambda_phi]),
        );
        (g[0] / lambda_phi, g[1] / lambda_s)
    }

    /// W / lambda_phi - T_s^m lambda_s, the quantity (5.9) requires to be
    /// continuous across the contact line (per pre-stretched area: (5.9)
    /// times 1/lambda_0 on both sides).
    fn contact_invariant(&self, lambda_s: f64, lambda_phi: f64) -> f64 {
        let (ts, _) = self.tensions(lambda_s, lambda_phi);
        self.energy(lambda_s, lambda_phi) / lambda_phi - ts * lambda_s
    }

    /// True when T_s^m = T_phi^m for every stretch (the I2 class, (2.11)).
    fn equibiaxial(&self) -> bool;
}

/// The I2 membrane (3.2) with ERRATA item 4: W = (T0^m / 2)(lambda_s lambda_phi)^2
/// per pre-stretched area, T0^m = mu t0 lambda_0^2 = T0 - 2 gamma_sv (ERRATA item 6);
/// T_s^m = T_phi^m = T0^m lambda_s lambda_phi (2.11). The constant
/// -(3/2) alpha0 / lambda_0^2 of (5.10a) is dropped: it vanishes relative
/// to T0^m in the limit lambda_0 >> 1 the I2 model stands for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct I2Law {
    /// T0^m = T0 - 2 gamma_sv
    pub t0m: f64,
}

impl MembraneLaw for I2Law {
    fn energy<D: DualNum<Primitive = f64> + Copy>(&self, lambda_s: D, lambda_phi: D) -> D {
        let j = lambda_s * lambda_phi;
        j * j * (0.5 * self.t0m)
    }
    fn tensions(&self, lambda_s: f64, lambda_phi: f64) -> (f64, f64) {
        let t = self.t0m * lambda_s * lambda_phi;
        (t, t)
    }
    fn equibiaxial(&self) -> bool {
        true
    }
}

/// The Mooney–Rivlin membrane (3.1) per pre-stretched area:
/// W_I(l_s, l_phi) = W(lambda_0 l_s, lambda_0 l_phi) / lambda_0^2 with
/// W = (alpha0 / 2)[c1 (I1 - 3) + (1 - c1)(I2 - 3)] and the full invariants
/// (2.8) of the incompressible membrane, I1 = L_s^2 + L_phi^2 + (L_s L_phi)^-2,
/// I2 = L_s^-2 + L_phi^-2 + (L_s L_phi)^2, L = lambda_0 l. W = 0 unstretched.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MooneyRivlinLaw {
    /// alpha0 = mu t0 / gamma
    pub alpha0: f64,
    /// 0 <= c1 <= 1 (1: neo-Hookean)
    pub c1: f64,
    /// the pre-stretch from the unstretched state
    pub lambda0: f64,
}

impl MembraneLaw for MooneyRivlinLaw {
    fn energy<D: DualNum<Primitive = f64> + Copy>(&self, lambda_s: D, lambda_phi: D) -> D {
        let l0 = self.lambda0;
        let (s2, p2) = ((lambda_s * l0).powi(2), (lambda_phi * l0).powi(2));
        let j2 = s2 * p2;
        let i1 = s2 + p2 + j2.recip();
        let i2 = s2.recip() + p2.recip() + j2;
        let c1 = self.c1;
        ((i1 - 3.0) * c1 + (i2 - 3.0) * (1.0 - c1)) * (0.5 * self.alpha0 / (l0 * l0))
    }
    fn equibiaxial(&self) -> bool {
        false
    }
}

/// Every law the solvers know, as one type (enum dispatch).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    /// The paper's I2 membrane (3.1): uniform equibiaxial tension.
    I2(I2Law),
    /// A Mooney–Rivlin membrane (neo-Hookean at c1 = 1).
    MooneyRivlin(MooneyRivlinLaw),
}

impl Law {
    /// The law of the same material with its shear modulus times `ratio`
    /// at the same pre-stretch (a swollen wet membrane): W times `ratio`.
    pub fn scaled(&self, ratio: f64) -> Law {
        match *self {
            Law::I2(l) => Law::I2(I2Law { t0m: l.t0m * ratio }),
            Law::MooneyRivlin(l) => Law::MooneyRivlin(MooneyRivlinLaw {
                alpha0: l.alpha0 * ratio,
                ..l
            }),
        }
    }

    /// The meridional stretch on this law's side of the contact line that
    /// makes (5.9) hold against `invariant` (the other side's W/lambda_phi -
    /// T_s^m lambda_s) at hoop stretch `lambda_phi`: the invariant decreases
    /// in lambda_s (its derivative is -lambda_s W_ss / lambda_phi), so it
    /// is found by bisection. `None` if no stretch in (1e-3, 1e3) gives it.
    pub fn matching_stretch(&self, invariant: f64, lambda_phi: f64) -> Option<f64> {
        let g = |s: f64| self.contact_invariant(s, lambda_phi) - invariant;
        let (mut lo, mut hi) = (1e-3, 1e3);
        if !(g(lo) >= 0.0 && g(hi) <= 0.0) {
            return None;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g(mid) > 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        Some(0.5 * (lo + hi))
    }
}

impl MembraneLaw for Law {
    fn energy<D: DualNum<Primitive = f64> + Copy>(&self, lambda_s: D, lambda_phi: D) -> D {
        match self {
            Law::I2(l) => l.energy(lambda_s, lambda_phi),
            Law::MooneyRivlin(l) => l.energy(lambda_s, lambda_phi),
        }
    }
    fn tensions(&self, lambda_s: f64, lambda_phi: f64) -> (f64, f64) {
        match self {
            Law::I2(l) => l.tensions(lambda_s, lambda_phi),
            Law::MooneyRivlin(l) => l.tensions(lambda_s, lambda_phi),
        }
    }
    fn equibiaxial(&self) -> bool {
        match self {
            Law::I2(l) => l.equibiaxial(),
            Law::MooneyRivlin(l) => l.equibiaxial(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default (dual-number) tensions equal the closed form of I2.
    #[test]
    fn i2_tensions_from_the_energy() {
        struct Generic(I2Law);
        impl MembraneLaw for Generic {
            fn energy<D: DualNum<Primitive = f64> + Copy>(&self, s: D, p: D) -> D {
                self.0.energy(s, p)
            }
            fn equibiaxial(&self) -> bool {
                true
            }
        }
        let law = I2Law { t0m: 1.3 };
        for (s, p) in [(1.0, 1.0), (1.07, 0.98), (0.9, 1.2)] {
            let (a, b) = Generic(law).tensions(s, p);
            let (c, d) = law.tensions(s, p);
            assert!((a - c).abs() < 1e-14 && (b - d).abs() < 1e-14);
        }
        // (5.9) for I2 reduces to continuity of lambda_s at equal lambda_phi (5.12)
        let q = |s: f64| law.contact_invariant(s, 1.1);
        assert!((q(1.05) - q(1.05)).abs() == 0.0 && (q(1.05) - q(1.06)).abs() > 1e-3);
    }

    /// The hand derivation of (2.6) for (3.1) with the full invariants: with
    /// L = lambda_0 l, dI1/dL_s = 2 L_s - 2 L_s^-3 L_phi^-2 and dI2/dL_s =
    /// -2 L_s^-3 + 2 L_s L_phi^2, so T_s^m = (1/L_phi) dW/dL_s =
    /// alpha0 [c1 (L_s/L_phi - (L_s L_phi)^-3) + (1 - c1)(L_s L_phi - L_s^-3 L_phi^-1)],
    /// T_phi^m the same with s and phi swapped.
    fn hand_tensions(law: &MooneyRivlinLaw, s: f64, p: f64) -> (f64, f64) {
        let (ls, lp) = (law.lambda0 * s, law.lambda0 * p);
        let t = |a: f64, b: f64| {
            law.alpha0
                * (law.c1 * (a / b - (a * b).powi(-3)) + (1.0 - law.c1) * (a * b - a.powi(-3) / b))
        };
        (t(ls, lp), t(lp, ls))
    }

    #[test]
    fn mooney_rivlin_tensions_match_the_hand_derivation() {
        for &(c1, alpha0, lambda0) in &[(0.0, 0.3, 2.0), (0.5, 1.7, 1.2), (1.0, 0.05, 3.5)] {
            let law = MooneyRivlinLaw {
                alpha0,
                c1,
                lambda0,
            };
            for (s, p) in [(1.0, 1.0), (1.07, 0.98), (0.9, 1.2), (1.5, 0.7)] {
                let (a, b) = law.tensions(s, p);
                let (c, d) = hand_tensions(&law, s, p);
                let scale = c.abs().max(d.abs());
                assert!(
                    (a - c).abs() <= 1e-13 * scale && (b - d).abs() <= 1e-13 * scale,
                    "c1 {c1}: ({a}, {b}) vs ({c}, {d})"
                );
            }
            assert!(!law.equibiaxial());
            // unstretched (l = 1 / lambda0): no energy
            let w: f64 = law.energy(1.0 / lambda0, 1.0 / lambda0);
            assert!(w.abs() < 1e-14, "{w}");
        }
    }

    /// Check (b): the flat pre-stretched membrane (l_s = l_phi = 1) carries
    /// T0 - 2 gamma_sv in both directions, for every law and a range of pre-stretches.
    #[test]
    fn the_flat_membrane_carries_the_pretension() {
        for material in [
            Material::MooneyRivlin {
                c1: 0.0,
                alpha0: 0.02,
            },
            Material::MooneyRivlin {
                c1: 0.4,
                alpha0: 0.7,
            },
            Material::NeoHookean { alpha0: 3.0 },
            Material::I2 { alpha0: Some(0.1) },
        ] {
            for t0m in [0.3, 1.0, 2.5, 1e3] {
                let Some(law) = material.law(t0m) else {
                    // neo-Hookean beyond its largest pre-tension alpha0
                    assert!(matches!(material, Material::NeoHookean { .. }) && t0m >= 3.0);
                    continue;
                };
                let (ts, tp) = law.tensions(1.0, 1.0);
                assert!(
                    (ts - t0m).abs() <= 2e-13 * t0m && (tp - t0m).abs() <= 2e-13 * t0m,
                    "{material:?} T0m {t0m}: ({ts}, {tp})"
                );
                let l0 = material.pre_stretch(t0m).unwrap();
                if let Some(c1) = material.c1() {
                    let a = material.alpha0().unwrap();
                    let rel = (a * equibiaxial_tension(c1, l0) - t0m).abs() / t0m;
                    assert!(rel < 1e-14 && l0 > 1.0, "{rel}");
                }
            }
        }
    }

    #[test]
    fn neo_hookean_has_a_largest_pretension() {
        assert_eq!(pre_stretch(2.0, 2.0, 1.0), Err(2.0));
        assert_eq!(pre_stretch(2.5, 2.0, 1.0), Err(2.0));
        // just below: a large but finite pre-stretch, (1 - tau)^(-1/6)
        let l0 = pre_stretch(2.0 * (1.0 - 1e-6), 2.0, 1.0).unwrap();
        assert!((l0 - 1e-6f64.powf(-1.0 / 6.0)).abs() < 1e-8 * l0, "{l0}");
        // c1 < 1: every pre-tension is reachable
        assert!(pre_stretch(1e6, 1e-3, 0.999).is_ok());
    }

    /// (5.9) between two laws: the matching stretch makes the invariants equal;
    /// for I2 with a wet modulus ratio q it is lambda_s,dry / sqrt(q).
    #[test]
    fn matching_stretch_solves_the_contact_condition() {
        let dry = Law::I2(I2Law { t0m: 1.2 });
        let wet = dry.scaled(0.5);
        let (ls, lp) = (1.03, 0.98);
        let s = wet
            .matching_stretch(dry.contact_invariant(ls, lp), lp)
            .unwrap();
        assert!((s - ls / 0.5f64.sqrt()).abs() < 1e-12, "{s}");
        let mr = Material::MooneyRivlin {
            c1: 0.3,
            alpha0: 0.8,
        }
        .law(1.0)
        .unwrap();
        let s = mr
            .scaled(0.5)
            .matching_stretch(mr.contact_invariant(ls, lp), lp)
            .unwrap();
        let r = mr.scaled(0.5).contact_invariant(s, lp) - mr.contact_invariant(ls, lp);
        assert!(r.abs() < 1e-12 && s > ls, "{s} {r}");
    }
}
