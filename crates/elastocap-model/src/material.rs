//! Membrane constitutive laws: the strain energy W(lambda_s, lambda_phi)
//! per pre-stretched area and the mechanical tensions it implies (2.6).
//!
//! Stretches are measured from the pre-stretched (intermediate) state, the
//! reference of the FE mesh; energies are nondimensional (by gamma r0^2).
//! With W per pre-stretched area, T_s^m = (1/lambda_phi) dW/dlambda_s and
//! T_phi^m = (1/lambda_s) dW/dlambda_phi hold as in (2.6) (the factor
//! lambda_0 of the unstretched reference cancels).

use nalgebra::SVector;
use num_dual::{DualNum, DualSVec64};
use serde::Serialize;

use crate::error::SceneError;
use crate::field::{checked, unknown_value, MAX_MAGNITUDE};

/// What `membrane.material` may be.
pub const ALLOWED_MATERIAL: &str = "\"i2\" (the paper's I2 membrane, the default)";

/// The membrane material a scene names, with its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "material", rename_all = "kebab-case")]
pub enum Material {
    /// W = W(I2) with I2 ~ (lambda_s lambda_phi)^2 (3.2): equibiaxial
    /// tension (2.11). `alpha0 = mu t0 / gamma` is optional: it only
    /// fixes the pre-stretch lambda_0 (3.14), which the shape does not need.
    I2 { alpha0: Option<f64> },
}

impl Material {
    /// The name in the scene file.
    pub fn name(&self) -> &'static str {
        match self {
            Material::I2 { .. } => "i2",
        }
    }

    /// alpha0 = mu t0 / gamma, when given.
    pub fn alpha0(&self) -> Option<f64> {
        match *self {
            Material::I2 { alpha0 } => alpha0,
        }
    }

    /// The material of a scene file's `[membrane]` table.
    pub(crate) fn from_file(name: &str, alpha0: Option<f64>) -> Result<Material, SceneError> {
        let alpha0 = match alpha0 {
            None => None,
            Some(a) => Some(checked(
                "membrane.alpha0",
                a,
                "a scaled shear modulus 0 < alpha0 = mu t0 / gamma <= 1e6",
                |a| a > 0.0 && a <= MAX_MAGNITUDE,
            )?),
        };
        match name {
            "i2" => Ok(Material::I2 { alpha0 }),
            other => Err(unknown_value("membrane.material", other, ALLOWED_MATERIAL)),
        }
    }

    /// The constitutive law at mechanical pre-tension `t0m` = T0 - 2 gamma_sv.
    pub fn law(&self, t0m: f64) -> Law {
        match self {
            Material::I2 { .. } => Law::I2(I2Law { t0m }),
        }
    }

    /// The pre-stretch lambda_0 from the unstretched state, when alpha0 is
    /// known: I2 (3.14), T0 - 2 gamma_sv = alpha0 lambda_0^2.
    pub fn pre_stretch(&self, t0m: f64) -> Option<f64> {
        match *self {
            Material::I2 { alpha0 } => alpha0.map(|a| (t0m / a).sqrt()),
        }
    }
}

impl Default for Material {
    fn default() -> Material {
        Material::I2 { alpha0: None }
    }
}

/// A hyperelastic membrane: W(lambda_s, lambda_phi) per pre-stretched
/// area, written once generically over the number type so that solvers get
/// its exact derivatives by dual numbers.
pub trait MembraneLaw {
    /// Strain energy per pre-stretched area (up to a constant).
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
    /// continuous across the contact line.
    fn contact_invariant(&self, lambda_s: f64, lambda_phi: f64) -> f64 {
        let (ts, _) = self.tensions(lambda_s, lambda_phi);
        self.energy(lambda_s, lambda_phi) / lambda_phi - ts * lambda_s
    }

    /// True when T_s^m = T_phi^m for every stretch (the I2 class, (2.11)).
    fn equibiaxial(&self) -> bool;
}

/// The I2 membrane (3.2) with ERRATA item 4: W = (T0^m / 2)(lambda_s lambda_phi)^2
/// per pre-stretched area, T0^m = mu t0 lambda_0^2 = T0 - 2 gamma_sv (ERRATA item 6);
/// T_s^m = T_phi^m = T0^m lambda_s lambda_phi (2.11).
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

/// Every law the solvers know, as one type (enum dispatch).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    I2(I2Law),
}

impl MembraneLaw for Law {
    fn energy<D: DualNum<Primitive = f64> + Copy>(&self, lambda_s: D, lambda_phi: D) -> D {
        match self {
            Law::I2(l) => l.energy(lambda_s, lambda_phi),
        }
    }
    fn tensions(&self, lambda_s: f64, lambda_phi: f64) -> (f64, f64) {
        match self {
            Law::I2(l) => l.tensions(lambda_s, lambda_phi),
        }
    }
    fn equibiaxial(&self) -> bool {
        match self {
            Law::I2(l) => l.equibiaxial(),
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
}
