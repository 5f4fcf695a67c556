//! The dry membrane in closed form: a catenoid (2.25)–(2.26), (B3).
//!
//! Zero mean curvature gives r sin(psi) = c = a sin(theta_dm) along it, so
//! dz/dr = c / sqrt(r^2 - c^2) and, from the triple point (a, z_t) to r,
//! z(r) = z_t + c ln[(r + sqrt(r^2 - c^2)) / (a + sqrt(a^2 - c^2))],
//! which is (B3) written without arccosh: smooth through c = 0 (flat,
//! theta_dm = 0) and valid for either sign of theta_dm (|theta_dm| < 90 deg).

/// The catenoid leaving the triple point (a, z_t) at angle theta_dm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Catenoid {
    pub a: f64,
    pub z_t: f64,
    /// c = a sin(theta_dm)
    pub c: f64,
}

impl Catenoid {
    /// `None` unless 0 < a < 1 and |theta_dm| < 90 deg (the membrane must run outward).
    pub fn new(a: f64, z_t: f64, theta_dm: f64) -> Option<Catenoid> {
        let ok = a > 0.0 && a < 1.0 && theta_dm.abs() < std::f64::consts::FRAC_PI_2;
        ok.then(|| Catenoid {
            a,
            z_t,
            c: a * theta_dm.sin(),
        })
    }

    fn root(&self, r: f64) -> f64 {
        (r * r - self.c * self.c).max(0.0).sqrt()
    }

    /// Height at radius r in [a, 1] (B3).
    pub fn z(&self, r: f64) -> f64 {
        self.z_t + self.c * ((r + self.root(r)) / (self.a + self.root(self.a))).ln()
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
        prim(1.0) - prim(self.a)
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
        assert!(Catenoid::new(0.4, 0.0, 1.6).is_none());
        assert!(Catenoid::new(1.2, 0.0, 0.1).is_none());
    }
}
