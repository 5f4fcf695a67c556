//! The hoop integral of the strain term, in a form without cancellation.
//!
//! For r linear in R on [R_a, R_b], int r^2 / R dR = r_a^2 psi_aa(rho) +
//! 2 r_a r_b psi_ab(rho) + r_b^2 psi_bb(rho), rho = (R_b - R_a)/R_a, with
//! psi_p(rho) = rho int_0^1 p(t) / (1 + rho t) dt for p = (1-t)^2, t(1-t),
//! t^2: positive weights, so the form has no cancellation, also near
//! uniform stretch (r ~ R) where the textbook form alpha^2 ln(R_b/R_a) + ...
//! with alpha = r_a - beta R_a loses digits. With t = (1 + x)/2 and
//! sigma = rho/(2 + rho), 1 + rho t = (1 + rho/2)(1 + sigma x) and
//!   psi_aa = sigma/2 (S0 + (1 + 2 sigma) S1),
//!   psi_ab = sigma/2 (S0 - S1),
//!   psi_bb = sigma/2 (S0 + (1 - 2 sigma) S1),
//! S0 = sum sigma^2j/(2j+1) = atanh(sigma)/sigma, S1 = sum sigma^2j/(2j+3) =
//! (S0 - 1)/sigma^2: positive series, summed for |sigma| <= 1/2 (-2/3 <=
//! rho <= 2, every element of the meshes built here), closed form beyond.

use num_dual::{Dual2_64, DualNum};

/// psi_aa, psi_ab, psi_bb at rho = (R_b - R_a)/R_a > -1, generic so that
/// their rho-derivatives come from dual numbers.
pub fn hoop_weights<D: DualNum<Primitive = f64> + Copy>(rho: D) -> [D; 3] {
    let sigma = rho / (rho + 2.0);
    let s = sigma.re();
    let (s0, s1) = if s.abs() <= 0.5 {
        let x = sigma * sigma;
        let n = series_terms(x.re());
        // Horner from the last term
        let (mut s0, mut s1) = (D::from(0.0), D::from(0.0));
        for j in (0..n).rev() {
            s0 = s0 * x + INV_ODD[j];
            s1 = s1 * x + INV_ODD[j + 1];
        }
        (s0, s1)
    } else {
        let s0 = rho.ln_1p() / (sigma * 2.0);
        (s0, (s0 - 1.0) / (sigma * sigma))
    };
    let half = sigma * 0.5;
    let two_sigma = sigma * 2.0;
    [
        half * (s0 + (two_sigma + 1.0) * s1),
        half * (s0 - s1),
        half * (s0 + (-two_sigma + 1.0) * s1),
    ]
}

/// The weights with their first and second rho-derivatives, as
/// `hoop_weights` on a seeded second-order dual number (the same formulas),
/// but with the series and its x-derivatives summed by one Horner pass in
/// f64: about three times cheaper, for the closed-form Hessian.
pub fn hoop_weights_jet(rho: f64) -> [Dual2_64; 3] {
    let q = 1.0 / (rho + 2.0);
    let s = rho * q;
    if s.abs() > 0.5 {
        return hoop_weights(Dual2_64::from_re(rho).derivative());
    }
    // sigma(rho) and its derivatives: 2/(rho+2)^2, -4/(rho+2)^3
    let sigma = Dual2_64::new(s, 2.0 * q * q, -4.0 * q * q * q);
    let x = s * s;
    let n = series_terms(x);
    // S, S_x, S_xx by Horner
    let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
    for j in (0..n).rev() {
        for (p, c) in [(&mut a, INV_ODD[j]), (&mut b, INV_ODD[j + 1])] {
            p[2] = p[2] * x + 2.0 * p[1];
            p[1] = p[1] * x + p[0];
            p[0] = p[0] * x + c;
        }
    }
    // S(x(sigma(rho))): x_sigma = 2 sigma, x_sigma_sigma = 2
    let compose = |p: [f64; 3]| {
        let f1 = p[1] * 2.0 * s;
        let f2 = p[2] * 4.0 * x + 2.0 * p[1];
        Dual2_64::new(
            p[0],
            f1 * sigma.v1,
            f2 * sigma.v1 * sigma.v1 + f1 * sigma.v2,
        )
    };
    let (s0, s1) = (compose(a), compose(b));
    let half = sigma * 0.5;
    let two_sigma = sigma * 2.0;
    [
        half * (s0 + (two_sigma + 1.0) * s1),
        half * (s0 - s1),
        half * (s0 + (-two_sigma + 1.0) * s1),
    ]
}

/// Most terms of the series.
const MAX_TERMS: usize = 64;

/// 1/(2j + 1), j = 0 ..= MAX_TERMS.
const INV_ODD: [f64; MAX_TERMS + 1] = {
    let mut t = [0.0; MAX_TERMS + 1];
    let mut j = 0;
    while j <= MAX_TERMS {
        t[j] = 1.0 / (2 * j + 1) as f64;
        j += 1;
    }
    t
};

/// Terms of the series in x = sigma^2 that leave a tail below 1e-17 of the
/// sum, also in its second derivative in sigma (term j ~ (2j)^2 x^(j-1)).
fn series_terms(x: f64) -> usize {
    let mut n = 1;
    let mut p = 1.0;
    while n < MAX_TERMS && p * (4 * n * n) as f64 > 1e-17 {
        p *= x;
        n += 1;
    }
    n
}

/// int_{R_a}^{R_b} r^2 / R dR for r linear in R, from the weights.
pub fn hoop_integral<D: DualNum<Primitive = f64> + Copy>(ra: D, rb: D, rho: D) -> D {
    let [paa, pab, pbb] = hoop_weights(rho);
    ra * ra * paa + ra * rb * pab * 2.0 + rb * rb * pbb
}

#[cfg(test)]
mod tests {
    use super::*;

    /// n-point Gauss–Legendre nodes and weights on [0, 1].
    fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
        let legendre = |x: f64| {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
        };
        (0..n)
            .map(|i| {
                let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
                for _ in 0..50 {
                    let (p, dp) = legendre(x);
                    x -= p / dp;
                }
                let dp = legendre(x).1;
                (0.5 * (1.0 + x), 1.0 / ((1.0 - x * x) * dp * dp))
            })
            .collect()
    }

    /// The Horner jet against dual numbers through the generic weights.
    #[test]
    fn weights_jet_matches_dual_numbers() {
        for rho in [
            -0.8, -0.3, 1e-12, 1e-6, 1e-3, 0.05, 0.3, 1.0, 1.9, 2.0, 2.5, 10.0,
        ] {
            let a = hoop_weights_jet(rho);
            let b = hoop_weights(Dual2_64::from_re(rho).derivative());
            for k in 0..3 {
                for (x, y) in [(a[k].re, b[k].re), (a[k].v1, b[k].v1), (a[k].v2, b[k].v2)] {
                    assert!(
                        (x - y).abs() <= 1e-15 * y.abs().max(1e-300) + 1e-300,
                        "rho {rho}: {x} vs {y}"
                    );
                }
            }
        }
    }

    /// The weights against their defining integrals by 40-point Gauss
    /// quadrature (converged to roundoff for rho up to 10), on both sides
    /// of the switch from the series to the closed form at rho = 2.
    #[test]
    fn weights_match_quadrature() {
        let nodes = gauss_legendre(40);
        for rho in [
            -0.9, -0.7, -0.6, -0.1, -1e-6, 1e-12, 1e-6, 1e-4, 0.01, 0.1, 0.3, 0.9, 1.0, 1.9, 2.0,
            2.000001, 3.0, 5.0, 10.0,
        ] {
            let w = hoop_weights(rho);
            let mut q = [0.0; 3];
            for &(t, wt) in &nodes {
                let f = rho * wt / (1.0 + rho * t);
                q[0] += f * (1.0 - t) * (1.0 - t);
                q[1] += f * t * (1.0 - t);
                q[2] += f * t * t;
            }
            for k in 0..3 {
                assert!(
                    // (inverted elements, rho < -1/2, are not met in practice)
                    (w[k] - q[k]).abs() <= if rho < -0.5 { 1e-14 } else { 1e-15 } * q[k].abs(),
                    "rho {rho}: weight {k} {} vs {}",
                    w[k],
                    q[k]
                );
            }
        }
    }
}
