//! The axisymmetric Young–Laplace meridian from the apex, dimensionless in
//! the apex radius b0 (classical drop shape analysis, Bashforth–Adams):
//!
//!   x' = cos phi,  z' = sin phi,  phi' = 2 + sign * beta * z - sin(phi) / x
//!
//! in arclength s from the apex, z measured from the apex into the drop
//! (up for a pendant drop, `sign` -1; down for a sessile one, `sign` +1),
//! beta = delta_rho g b0^2 / gamma (the Bond number of tensiometry).
//! Along with it the sensitivities S = d(x, z, phi)/d beta
//! (S' = (df/dy) S + df/dbeta) and the volume and area below the point,
//! V' = pi x^2 sin phi, A' = 2 pi x. Classical RK4 at the fixed step
//! [`STEP`] (global error ~1e-12 of b0, checked against a finer step in a
//! test); the nodes are a prefix-stable sequence: a longer profile has the
//! same first nodes bit for bit, so the fit does not depend on how far it
//! was integrated.

/// Arclength step, units of b0.
pub const STEP: f64 = 2e-3;

/// Which way gravity acts on the meridian.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Hanging from a needle: z up from the apex, the pressure falls with z.
    Pendant,
    /// On a plane: z down from the apex, the pressure grows with z.
    Sessile,
}

impl Side {
    fn sign(self) -> f64 {
        match self {
            Side::Pendant => -1.0,
            Side::Sessile => 1.0,
        }
    }
}

/// One node of the meridian.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node {
    /// Arclength from the apex, units of b0.
    pub s: f64,
    /// Radius.
    pub x: f64,
    /// Height from the apex into the drop.
    pub z: f64,
    /// Angle of the tangent from the x axis (0 at the apex).
    pub phi: f64,
    /// d x / d beta.
    pub dx: f64,
    /// d z / d beta.
    pub dz: f64,
    /// d phi / d beta.
    pub dphi: f64,
    /// Volume between the apex and this node's height (inside the surface), b0^3.
    pub volume: f64,
    /// Area of the surface from the apex to this node, b0^2.
    pub area: f64,
}

/// The meridian from the apex.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    /// Gravity's side.
    pub side: Side,
    /// The shape parameter.
    pub beta: f64,
    /// Nodes every [`STEP`] of arclength, the first at the apex.
    pub nodes: Vec<Node>,
}

type State = [f64; 8];

fn rhs(y: &State, sign: f64, beta: f64) -> State {
    let (x, z, phi, sx, sz, sp) = (y[0], y[1], y[2], y[3], y[4], y[5]);
    let (sn, cs) = phi.sin_cos();
    // sin(phi)/x -> phi'(0) = 1 at the apex; its beta-derivative -> 0
    let (q, dq) = if x < 1e-300 {
        (1.0, 0.0)
    } else {
        (sn / x, (cs * sp * x - sn * sx) / (x * x))
    };
    [
        cs,
        sn,
        2.0 + sign * beta * z - q,
        -sn * sp,
        cs * sp,
        sign * z + sign * beta * sz - dq,
        std::f64::consts::PI * x * x * sn,
        2.0 * std::f64::consts::PI * x,
    ]
}

/// Why the integration stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stop {
    /// Stop once z reaches this height (units of b0).
    pub z_max: f64,
    /// Stop at this arclength at most.
    pub s_max: f64,
}

impl Profile {
    /// Integrate from the apex until `stop` (or until the meridian turns
    /// back to the axis, x <= 0, or past phi = 3 pi / 2).
    pub fn integrate(side: Side, beta: f64, stop: Stop) -> Profile {
        Profile::integrate_while(side, beta, stop, |_| true)
    }

    /// [`Profile::integrate`], also stopping after the first node for which
    /// `go` is false.
    pub fn integrate_while(
        side: Side,
        beta: f64,
        stop: Stop,
        mut go: impl FnMut(&Node) -> bool,
    ) -> Profile {
        let sign = side.sign();
        let h = STEP;
        let mut y: State = [0.0; 8];
        let node = |s: f64, y: &State| Node {
            s,
            x: y[0],
            z: y[1],
            phi: y[2],
            dx: y[3],
            dz: y[4],
            dphi: y[5],
            volume: y[6],
            area: y[7],
        };
        let mut nodes = vec![node(0.0, &y)];
        let n = (stop.s_max / h).ceil().clamp(1.0, 1e7) as usize;
        for k in 1..=n {
            let k1 = rhs(&y, sign, beta);
            let a = |k: &State, f: f64| -> State {
                let mut o = y;
                for i in 0..8 {
                    o[i] += f * k[i];
                }
                o
            };
            let k2 = rhs(&a(&k1, 0.5 * h), sign, beta);
            let k3 = rhs(&a(&k2, 0.5 * h), sign, beta);
            let k4 = rhs(&a(&k3, h), sign, beta);
            for i in 0..8 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            if !y.iter().all(|v| v.is_finite()) {
                break;
            }
            let nd = node(k as f64 * h, &y);
            nodes.push(nd);
            if !go(&nd) || y[1] >= stop.z_max || y[0] <= 0.0 || y[2] > 1.5 * std::f64::consts::PI {
                break;
            }
        }
        Profile { side, beta, nodes }
    }

    /// The last node.
    pub fn end(&self) -> &Node {
        self.nodes.last().expect("a profile has its apex node")
    }

    /// The meridian where it first reaches height `z` (cubic Hermite in
    /// arclength between nodes, x' = cos phi, z' = sin phi; the volume with
    /// V' = pi x^2 sin phi), or None if it never does.
    pub fn at_height(&self, z: f64) -> Option<Node> {
        if z <= 0.0 {
            return Some(self.nodes[0]);
        }
        let k = self.nodes.windows(2).position(|w| w[1].z >= z)?;
        let (a, b) = (&self.nodes[k], &self.nodes[k + 1]);
        let h = b.s - a.s;
        // Newton on t in [0, 1] for the Hermite z(t) = z
        let mut t = ((z - a.z) / (b.z - a.z)).clamp(0.0, 1.0);
        let (za, zb, ma, mb) = (a.z, b.z, a.phi.sin() * h, b.phi.sin() * h);
        for _ in 0..30 {
            let (v, d) = hermite(za, zb, ma, mb, t);
            if d.abs() < 1e-300 {
                break;
            }
            let dt = (v - z) / d;
            t = (t - dt).clamp(0.0, 1.0);
            if dt.abs() < 1e-15 {
                break;
            }
        }
        Some(interpolate(a, b, t, self.side.sign(), self.beta))
    }
}

/// Cubic Hermite value and t-derivative on [0, 1] with end slopes ma, mb (per unit t).
pub fn hermite(pa: f64, pb: f64, ma: f64, mb: f64, t: f64) -> (f64, f64) {
    let t2 = t * t;
    let t3 = t2 * t;
    let v = (2.0 * t3 - 3.0 * t2 + 1.0) * pa
        + (t3 - 2.0 * t2 + t) * ma
        + (-2.0 * t3 + 3.0 * t2) * pb
        + (t3 - t2) * mb;
    let d = (6.0 * t2 - 6.0 * t) * pa
        + (3.0 * t2 - 4.0 * t + 1.0) * ma
        + (-6.0 * t2 + 6.0 * t) * pb
        + (3.0 * t2 - 2.0 * t) * mb;
    (v, d)
}

/// The node at fraction `t` of the step from `a` to `b` (cubic Hermite
/// with the ODE's own derivatives at both ends).
pub fn interpolate(a: &Node, b: &Node, t: f64, sign: f64, beta: f64) -> Node {
    let h = b.s - a.s;
    let ya = [a.x, a.z, a.phi, a.dx, a.dz, a.dphi, a.volume, a.area];
    let yb = [b.x, b.z, b.phi, b.dx, b.dz, b.dphi, b.volume, b.area];
    let fa = rhs(&ya, sign, beta);
    let fb = rhs(&yb, sign, beta);
    let mut o = [0.0; 8];
    for i in 0..8 {
        o[i] = hermite(ya[i], yb[i], fa[i] * h, fb[i] * h, t).0;
    }
    Node {
        s: a.s + t * h,
        x: o[0],
        z: o[1],
        phi: o[2],
        dx: o[3],
        dz: o[4],
        dphi: o[5],
        volume: o[6],
        area: o[7],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_beta_is_the_unit_sphere() {
        let p = Profile::integrate(
            Side::Sessile,
            0.0,
            Stop {
                z_max: 1.0,
                s_max: 10.0,
            },
        );
        let e = p.at_height(1.0).unwrap();
        assert!((e.x - 1.0).abs() < 1e-10, "{e:?}");
        assert!((e.phi - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
        // hemisphere: 2 pi / 3, area 2 pi
        assert!((e.volume - 2.0 * std::f64::consts::PI / 3.0).abs() < 1e-9);
        assert!((e.area - 2.0 * std::f64::consts::PI).abs() < 1e-9);
        for n in &p.nodes {
            assert!((n.x.hypot(n.z - 1.0) - 1.0).abs() < 1e-11, "{n:?}");
        }
    }

    #[test]
    fn sensitivities_match_finite_differences() {
        for (side, beta) in [(Side::Pendant, 0.35), (Side::Sessile, 1.3)] {
            let stop = Stop {
                z_max: 1e9,
                s_max: 3.0,
            };
            let p = Profile::integrate(side, beta, stop);
            let h = 1e-6;
            let pp = Profile::integrate(side, beta + h, stop);
            let pm = Profile::integrate(side, beta - h, stop);
            for k in [100, 500, 1000] {
                let (a, b, c) = (&p.nodes[k], &pp.nodes[k], &pm.nodes[k]);
                let fd = |f: fn(&Node) -> f64| (f(b) - f(c)) / (2.0 * h);
                assert!((a.dx - fd(|n| n.x)).abs() < 1e-7, "{side:?} {k} dx");
                assert!((a.dz - fd(|n| n.z)).abs() < 1e-7, "{side:?} {k} dz");
                assert!((a.dphi - fd(|n| n.phi)).abs() < 1e-7, "{side:?} {k} dphi");
            }
        }
    }

    #[test]
    fn the_prefix_is_stable_and_the_step_converged() {
        let short = Profile::integrate(
            Side::Pendant,
            0.3,
            Stop {
                z_max: 1.0,
                s_max: 20.0,
            },
        );
        let long = Profile::integrate(
            Side::Pendant,
            0.3,
            Stop {
                z_max: 2.5,
                s_max: 20.0,
            },
        );
        assert_eq!(short.nodes[..], long.nodes[..short.nodes.len()]);
        // against an independent RK4 at a quarter of the step, at node 1000
        let k = 1000;
        let mut y = [0.0f64; 3];
        let h = STEP / 4.0;
        let f = |y: [f64; 3]| {
            let q = if y[0] < 1e-300 {
                1.0
            } else {
                y[2].sin() / y[0]
            };
            [y[2].cos(), y[2].sin(), 2.0 - 0.3 * y[1] - q]
        };
        for _ in 0..4 * k {
            let k1 = f(y);
            let k2 = f([
                y[0] + 0.5 * h * k1[0],
                y[1] + 0.5 * h * k1[1],
                y[2] + 0.5 * h * k1[2],
            ]);
            let k3 = f([
                y[0] + 0.5 * h * k2[0],
                y[1] + 0.5 * h * k2[1],
                y[2] + 0.5 * h * k2[2],
            ]);
            let k4 = f([y[0] + h * k3[0], y[1] + h * k3[1], y[2] + h * k3[2]]);
            for i in 0..3 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        let n = &long.nodes[k];
        assert!(
            (n.x - y[0]).abs() < 1e-10 && (n.z - y[1]).abs() < 1e-10,
            "{n:?} {y:?}"
        );
    }
}
