//! The dry membrane in closed form: a catenoid (2.25)–(2.26), (B3).
//!
//! Zero mean curvature gives r sin(psi) = c = a sin(theta_dm) along it, so
//! dz/dr = c / sqrt(r^2 - c^2) and, from the triple point (a, z_t) to r,
//! z(r) = z_t + c ln[(r + sqrt(r^2 - c^2)) / (a + sqrt(a^2 - c^2))],
//! which is (B3) written without arccosh: smooth through c = 0 (flat,
//! theta_dm = 0) and valid for either sign of theta_dm.
//!
//! With |theta_dm| > 90 deg the membrane first runs inward from the triple
//! point, through a neck at r = |c|, and then outward to the clamp (a deep
//! pouch, not a graph over r). Writing sqrt(a^2 - c^2) as the signed
//! a cos(theta_dm) makes the same formulas cover that case too, smoothly
//! through theta_dm = 90 deg: z(1) = z_t + c ln[(1 + sqrt(1 - c^2)) / (a (1 + cos theta_dm))].

/// The catenoid leaving the triple point (a, z_t) at angle theta_dm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Catenoid {
    pub a: f64,
    pub z_t: f64,
    /// c = a sin(theta_dm)
    pub c: f64,
    /// a cos(theta_dm): sqrt(a^2 - c^2) with the sign of the outward direction
    pub q: f64,
}

impl Catenoid {
    /// Largest |theta_dm|: beyond it the membrane would fold flat onto itself.
    pub const MAX_ANGLE: f64 = 175.0 * std::f64::consts::PI / 180.0;

    /// `None` unless 0 < a < 1 and |theta_dm| < 175 deg.
    pub fn new(a: f64, z_t: f64, theta_dm: f64) -> Option<Catenoid> {
        let ok = a > 0.0 && a < 1.0 && theta_dm.abs() < Self::MAX_ANGLE;
        ok.then(|| Catenoid {
            a,
            z_t,
            c: a * theta_dm.sin(),
            q: a * theta_dm.cos(),
        })
    }

    fn root(&self, r: f64) -> f64 {
        (r * r - self.c * self.c).max(0.0).sqrt()
    }

    /// Height at radius r in [a, 1] on the outgoing part (B3).
    pub fn z(&self, r: f64) -> f64 {
        self.z_t + self.c * ((r + self.root(r)) / (self.a + self.q)).ln()
    }

    /// Height at the clamp; the clamp condition is z(1) = 0.
    pub fn z_clamp(&self) -> f64 {
        self.z(1.0)
    }

    /// Omega_dm of (3.13b): integral of r ds from a to 1, i.e.
    /// integral of r^2 / sqrt(r^2 - c^2) dr.
    pub fn area(&self) -> f64 {
        let prim = |r: f64| {
            let q = self.root(r);
            0.5 * (r * q + self.c * self.c * (r + q).ln())
        };
        let at_a = 0.5 * (self.a * self.q + self.c * self.c * (self.a + self.q).ln());
        prim(1.0) - at_a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_and_sagging_catenoids() {
        let flat = Catenoid::new(0.4, -0.01, 0.0).unwrap();
        assert_eq!(flat.z_clamp(), -0.01);
        assert!((flat.area() - 0.5 * (1.0 - 0.16)).abs() < 1e-15);
        // theta_dm > 0 rises outward, theta_dm < 0 falls, symmetric
        let up = Catenoid::new(0.4, 0.0, 0.2).unwrap();
        let dn = Catenoid::new(0.4, 0.0, -0.2).unwrap();
        assert!(up.z_clamp() > 0.0);
        assert!((up.z_clamp() + dn.z_clamp()).abs() < 1e-15);
        // slope at the triple point = tan(theta_dm)
        let h = 1e-6;
        let slope = (up.z(0.4 + h) - up.z(0.4 - 0.0)) / h;
        assert!((slope - 0.2f64.tan()).abs() < 1e-5);
        // the closed-form area agrees with a midpoint sum of r sqrt(1 + z'^2)
        let n = 200_000;
        let mut sum = 0.0;
        for i in 0..n {
            let r = 0.4 + (i as f64 + 0.5) * 0.6 / n as f64;
            sum += r * r / (r * r - up.c * up.c).sqrt() * 0.6 / n as f64;
        }
        assert!((sum - up.area()).abs() < 1e-9);
        assert!(Catenoid::new(0.4, 0.0, 3.1).is_none());
        // through 90 deg the clamp height and the area are smooth
        let f = |t: f64| {
            let c = Catenoid::new(0.4, 0.0, t).unwrap();
            (c.z_clamp(), c.area())
        };
        let e = 1e-4;
        let h = std::f64::consts::FRAC_PI_2;
        for k in [0usize, 1] {
            let g = |t: f64| if k == 0 { f(t).0 } else { f(t).1 };
            let second = (g(h + e) - 2.0 * g(h) + g(h - e)) / (e * e);
            assert!(second.abs() < 10.0, "kink at 90 deg: {second}");
        }
        // with a neck: the inward arc from a to |c| plus the outward one to 1
        let nk = Catenoid::new(0.4, 0.0, 2.2).unwrap();
        assert!(nk.q < 0.0, "leaves inward");
        let c = nk.c;
        let u_a = (0.4 / c).acosh();
        let u_1 = (1.0 / c).acosh();
        assert!((nk.z_clamp() - c * (u_1 + u_a)).abs() < 1e-14);
        // area = integral of r ds over both arcs, r = c cosh u, ds = c cosh u du
        let area =
            0.5 * c * c * ((u_1 + 0.5 * (2.0 * u_1).sinh()) + (u_a + 0.5 * (2.0 * u_a).sinh()));
        assert!((nk.area() - area).abs() < 1e-13, "{} {area}", nk.area());
        assert!(Catenoid::new(1.2, 0.0, 0.1).is_none());
    }
}
