//! Axisymmetric Young–Laplace profiles in arclength, in units of the apex
//! radius b: x' = cos phi, z' = sin phi, phi' = 2 + sign * bond * z - sin(phi) / x,
//! z measured from the apex into the drop (up for a pendant drop, sign -1;
//! down for a sessile one, sign +1), bond = delta_rho g b^2 / gamma.
//! Classical RK4 at a fixed small step (self-convergence checked in a test).

/// A dense profile from the apex: (x, z) in units of b, every `h` in arclength.
#[derive(Clone, Debug)]
pub struct Profile {
    /// Points (x, z), the first at the apex (0, 0).
    pub pts: Vec<(f64, f64)>,
    /// The angle phi at each point.
    pub phi: Vec<f64>,
    /// Arclength step.
    pub h: f64,
}

fn rhs(y: [f64; 3], sign: f64, bond: f64) -> [f64; 3] {
    let (x, z, phi) = (y[0], y[1], y[2]);
    let sx = if x < 1e-14 { 1.0 } else { phi.sin() / x };
    [phi.cos(), phi.sin(), 2.0 + sign * bond * z - sx]
}

/// Integrate from the apex while `go(x, z, phi)` holds (at most `s_max`).
pub fn integrate(
    sign: f64,
    bond: f64,
    h: f64,
    s_max: f64,
    mut go: impl FnMut(f64, f64, f64) -> bool,
) -> Profile {
    let mut y = [0.0, 0.0, 0.0];
    let mut pts = vec![(0.0, 0.0)];
    let mut phi = vec![0.0];
    let n = (s_max / h).ceil() as usize;
    for _ in 0..n {
        let k1 = rhs(y, sign, bond);
        let a = |k: [f64; 3], f: f64| [y[0] + f * k[0], y[1] + f * k[1], y[2] + f * k[2]];
        let k2 = rhs(a(k1, 0.5 * h), sign, bond);
        let k3 = rhs(a(k2, 0.5 * h), sign, bond);
        let k4 = rhs(a(k3, h), sign, bond);
        for i in 0..3 {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        pts.push((y[0], y[1]));
        phi.push(y[2]);
        if !go(y[0], y[1], y[2]) {
            break;
        }
    }
    Profile { pts, phi, h }
}

/// A pendant drop hanging from a needle of radius `rn` (units of b): the
/// profile from the apex to where x comes back down to `rn` past the equator.
pub fn pendant(bond: f64, rn: f64, h: f64) -> Profile {
    let mut past_equator = false;
    let mut p = integrate(-1.0, bond, h, 20.0, |x, _z, phi| {
        if phi > std::f64::consts::FRAC_PI_2 {
            past_equator = true;
        }
        !(past_equator && x <= rn) && phi < 3.0
    });
    // cut exactly at x = rn by linear interpolation of the last step
    let n = p.pts.len();
    let (a, b) = (p.pts[n - 2], p.pts[n - 1]);
    assert!(
        b.0 <= rn && a.0 > rn,
        "the profile did not come back to the needle radius"
    );
    let t = (a.0 - rn) / (a.0 - b.0);
    p.pts[n - 1] = (rn, a.1 + t * (b.1 - a.1));
    p
}

/// A sessile drop with contact angle `theta` (rad): apex to where phi = theta.
pub fn sessile(bond: f64, theta: f64, h: f64) -> Profile {
    let mut p = integrate(1.0, bond, h, 20.0, |_x, _z, phi| phi < theta);
    let n = p.pts.len();
    let (a, b) = (p.pts[n - 2], p.pts[n - 1]);
    let (pa, pb) = (p.phi[n - 2], p.phi[n - 1]);
    let t = (theta - pa) / (pb - pa);
    p.pts[n - 1] = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
    p.phi[n - 1] = theta;
    p
}
