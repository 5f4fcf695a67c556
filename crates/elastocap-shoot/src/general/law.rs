//! A membrane law W(lambda_s, lambda_phi) (per pre-stretched area) as the
//! general shooting equations need it: W and its first and second
//! derivatives, exact by hyper-dual numbers, and the blend that moves an I2
//! law into the general one (the continuation parameter t).

use elastocap_model::material::I2Law;
use elastocap_model::MembraneLaw;
use num_dual::{DualNum, HyperDual64};

/// W and its derivatives at (lambda_s, lambda_phi); 1 = lambda_s, 2 = lambda_phi.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derivs {
    pub w: f64,
    pub w1: f64,
    pub w2: f64,
    pub w11: f64,
    pub w12: f64,
}

impl Derivs {
    /// W at (ls, lp) with W_1, W_2, W_12 (one hyper-dual evaluation) and
    /// W_11 (a second one).
    pub fn of<L: MembraneLaw>(law: &L, ls: f64, lp: f64) -> Derivs {
        let h = law.energy(
            HyperDual64::new(ls, 1.0, 0.0, 0.0),
            HyperDual64::new(lp, 0.0, 1.0, 0.0),
        );
        let s = law.energy(
            HyperDual64::new(ls, 1.0, 1.0, 0.0),
            HyperDual64::from_re(lp),
        );
        Derivs {
            w: h.re,
            w1: h.eps1,
            w2: h.eps2,
            w11: s.eps1eps2,
            w12: h.eps1eps2,
        }
    }

    /// T_s^m = W_1 / lambda_phi (2.6a).
    pub fn t_s(&self, lp: f64) -> f64 {
        self.w1 / lp
    }

    /// T_phi^m = W_2 / lambda_s (2.6b).
    pub fn t_phi(&self, ls: f64) -> f64 {
        self.w2 / ls
    }
}

/// W_22 at (ls, lp) (only the centre series needs it).
pub fn w22<L: MembraneLaw>(law: &L, ls: f64, lp: f64) -> f64 {
    law.energy(
        HyperDual64::from_re(ls),
        HyperDual64::new(lp, 1.0, 1.0, 0.0),
    )
    .eps1eps2
}

/// W_t = (1 - t) W_I2 + t W_law: t = 0 is the I2 membrane of the closed
/// form, t = 1 the law itself (exactly: 0 W_I2 + 1 W).
#[derive(Debug, Clone, Copy)]
pub struct Blend<'a, L> {
    pub law: &'a L,
    pub i2: I2Law,
    pub t: f64,
}

impl<L: MembraneLaw> MembraneLaw for Blend<'_, L> {
    fn energy<D: DualNum<Primitive = f64> + Copy>(&self, ls: D, lp: D) -> D {
        self.i2.energy(ls, lp) * (1.0 - self.t) + self.law.energy(ls, lp) * self.t
    }
    fn equibiaxial(&self) -> bool {
        self.t == 0.0 || self.law.equibiaxial()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_the_i2_law() {
        let law = I2Law { t0m: 1.3 };
        let (ls, lp) = (1.07, 0.93);
        let d = Derivs::of(&law, ls, lp);
        let k = ls * lp;
        assert!((d.w - 0.65 * k * k).abs() < 1e-15);
        assert!((d.w1 - 1.3 * k * lp).abs() < 1e-14);
        assert!((d.w2 - 1.3 * k * ls).abs() < 1e-14);
        assert!((d.w11 - 1.3 * lp * lp).abs() < 1e-14);
        assert!((d.w12 - 2.6 * k).abs() < 1e-14);
        assert!((w22(&law, ls, lp) - 1.3 * ls * ls).abs() < 1e-14);
        let (ts, tp) = law.tensions(ls, lp);
        assert!((d.t_s(lp) - ts).abs() < 1e-14 && (d.t_phi(ls) - tp).abs() < 1e-14);
    }
}
