//! The closed-form element derivatives (`Density::geometric`, pulled back to
//! the local unknowns) against the num-dual path (`AutoDiff`), element by
//! element on random geometries and maps, and assembled on meshes.

use elastocap_fe::internals::assembly::{Assembly, HessianPattern, Order};
use elastocap_fe::internals::energy::{
    AutoDiff, DropSurface, EnergyTerm, Gravity, HyperelasticStrain, I2Strain, LocalJet,
    MembraneSurface, Volume,
};
use elastocap_fe::internals::initial_guess::cap_state;
use elastocap_fe::internals::mesh::{Element, Layout, Part, LOCAL, NONE};
use elastocap_model::Scene;
use num_dual::DualNum;

/// Deterministic uniform numbers in [0, 1) (64-bit LCG).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn sym(&mut self) -> f64 {
        2.0 * self.next() - 1.0
    }
}

/// Target geometry (r_a, z_a, r_b, z_b, R_a, R_b) of one test element.
#[derive(Debug, Clone, Copy)]
struct Target {
    x: [f64; 6],
    on_axis: bool,
    label: &'static str,
}

/// An element of `part` whose geometry at the local unknowns `l` is `t`,
/// with a random affine map: dense (every slot moves every coordinate, as
/// the guides do) or a membrane-like map (own coordinates; the reference
/// radii R_a, R_b, the nodes' labels, in slots 4 and 5).
fn element(part: Part, t: &Target, dense: bool, rng: &mut Rng) -> (Element, [f64; LOCAL]) {
    let mut e = Element::cartesian(part, 1, (0.0, 0.0), t.on_axis).map();
    let mut l = [0.0; LOCAL];
    for v in l.iter_mut() {
        *v = rng.sym();
    }
    if dense {
        for s in 0..LOCAL {
            e.xa[s] = [0.5 * rng.sym(), 0.5 * rng.sym()];
            e.xb[s] = [0.5 * rng.sym(), 0.5 * rng.sym()];
        }
    }
    // reference radii move with slots 4 and 5: R = R0 + c u
    let (ca, cb) = (0.2 + 0.8 * rng.next(), 0.2 + 0.8 * rng.next());
    e.ra[4] = ca;
    e.rb[5] = cb;
    if t.on_axis {
        // r_a = 0 and R_a = 0 identically
        for s in 0..LOCAL {
            e.xa[s][0] = 0.0;
        }
        e.ra[4] = 0.0;
    }
    let dot = |c: &[[f64; 2]; LOCAL], k: usize| (0..LOCAL).map(|s| c[s][k] * l[s]).sum::<f64>();
    e.xa0 = [t.x[0] - dot(&e.xa, 0), t.x[1] - dot(&e.xa, 1)];
    e.xb0 = [t.x[2] - dot(&e.xb, 0), t.x[3] - dot(&e.xb, 1)];
    e.ra0 = t.x[4] - e.ra[4] * l[4];
    e.rb0 = t.x[5] - e.rb[5] * l[5];
    if t.on_axis {
        e.xa0[0] = 0.0;
        e.ra0 = 0.0;
    }
    let dofs = [10, 11, 12, 13, 14, 15];
    (Element::with_map(part, 1, dofs, &e, t.on_axis, false), l)
}

fn targets(rng: &mut Rng) -> Vec<Target> {
    let mut out = vec![];
    for _ in 0..40 {
        let ra_ref = 0.05 + 0.9 * rng.next();
        let rb_ref = ra_ref * (1.0 + 0.5 * rng.next());
        let ra = ra_ref * (0.8 + 0.6 * rng.next());
        let rb = rb_ref * (0.8 + 0.6 * rng.next());
        out.push(Target {
            x: [ra, 0.3 * rng.sym(), rb, 0.3 * rng.sym(), ra_ref, rb_ref],
            on_axis: false,
            label: "random",
        });
    }
    for k in [0.7, 1.0, 1.3] {
        for (ra_ref, drr) in [(0.3, 0.01), (0.9, 1e-4), (0.01, 0.01), (0.5, 1e-7)] {
            for eps in [0.0, 1e-12, 1e-8, 1e-5] {
                let rb_ref = ra_ref + drr;
                out.push(Target {
                    x: [
                        k * ra_ref * (1.0 + eps * rng.sym()),
                        1e-3 * rng.sym(),
                        k * rb_ref * (1.0 + eps * rng.sym()),
                        1e-3 * rng.sym(),
                        ra_ref,
                        rb_ref,
                    ],
                    on_axis: false,
                    label: "near uniform stretch",
                });
            }
        }
    }
    for _ in 0..10 {
        let ra_ref = 0.1 + 0.8 * rng.next();
        let h = 1e-7 * (0.5 + rng.next());
        out.push(Target {
            x: [
                ra_ref,
                0.1,
                ra_ref + h * (1.0 + 0.2 * rng.sym()),
                0.1 + 0.3 * h * rng.sym(),
                ra_ref,
                ra_ref + h,
            ],
            on_axis: false,
            label: "tiny",
        });
        out.push(Target {
            x: [
                0.01 + 0.02 * rng.next(),
                0.2 * rng.sym(),
                0.6 + 0.4 * rng.next(),
                0.2 * rng.sym(),
                0.005 + 0.02 * rng.next(),
                0.5 + 0.5 * rng.next(),
            ],
            on_axis: false,
            label: "large (rho >> 1)",
        });
        let rb_ref = 0.001 + 0.1 * rng.next();
        out.push(Target {
            x: [
                0.0,
                0.1 * rng.sym(),
                rb_ref * (0.8 + 0.6 * rng.next()),
                0.1 * rng.sym(),
                0.0,
                rb_ref,
            ],
            on_axis: true,
            label: "on axis",
        });
    }
    out
}

/// Worst errors relative to the largest entry: (value, gradient, Hessian).
fn errors(a: &LocalJet, b: &LocalJet) -> (f64, f64, f64) {
    let rel = |x: &[f64], y: &[f64]| {
        let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let err = x
            .iter()
            .zip(y)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        if scale == 0.0 {
            err
        } else {
            err / scale
        }
    };
    let flat = |j: &LocalJet| j.hess.iter().flatten().copied().collect::<Vec<f64>>();
    (
        rel(&[a.value], &[b.value]),
        rel(&a.grad, &b.grad),
        rel(&flat(a), &flat(b)),
    )
}

fn compare<T: EnergyTerm>(fast: &T, reference: &dyn EnergyTerm, parts: &[Part]) -> f64 {
    let mut rng = Rng(0x5eed);
    let mut worst = 0.0f64;
    for t in targets(&mut rng) {
        for &part in parts {
            if t.on_axis && part != Part::Wet {
                continue;
            }
            for dense in [false, true] {
                let (e, l) = element(part, &t, dense, &mut rng);
                let a = fast.element_jet(&e, &l, Order::Full);
                let b = reference.element_jet(&e, &l, Order::Full);
                let g = fast.element_jet(&e, &l, Order::Gradient);
                let v = fast.element_jet(&e, &l, Order::Value);
                assert_eq!(
                    g.grad,
                    a.grad,
                    "{}: Gradient order differs from Full",
                    fast.name()
                );
                assert_eq!(g.value, a.value);
                // the value order evaluates Density::element in f64
                assert!((v.value - a.value).abs() <= 1e-15 * a.value.abs());
                let (ev, eg, eh) = errors(&a, &b);
                let w = ev.max(eg).max(eh);
                assert!(
                    w <= 1e-12,
                    "{} on {part:?} ({}, dense map {dense}): value {ev:.1e}, gradient {eg:.1e}, Hessian {eh:.1e}\n{t:?}",
                    fast.name(),
                    t.label
                );
                worst = worst.max(w);
            }
        }
    }
    println!(
        "{}: worst relative difference to num-dual {worst:.2e}",
        fast.name()
    );
    worst
}

#[test]
fn drop_surface_matches_num_dual() {
    compare(&DropSurface, &AutoDiff(DropSurface), &[Part::Drop]);
}

#[test]
fn volume_matches_num_dual() {
    for j in [1.0, -1.0] {
        let v = Volume { j };
        compare(&v, &AutoDiff(v), &[Part::Drop, Part::Wet]);
    }
}

#[test]
fn gravity_matches_num_dual() {
    for j in [1.0, -1.0] {
        let g = Gravity { omega2: 10.0, j };
        compare(&g, &AutoDiff(g), &[Part::Drop, Part::Wet]);
    }
}

#[test]
fn membrane_surface_matches_num_dual() {
    let m = MembraneSurface {
        gamma_wet: 0.74,
        gamma_dry: 1.0,
    };
    compare(&m, &AutoDiff(m), &[Part::Wet, Part::Dry]);
}

/// The general strain term's derivatives by num-dual in the geometric
/// variables (pulled back) against num-dual in the local unknowns, and its
/// quadrature of the I2 law against the exact hoop integral.
#[test]
fn hyperelastic_strain_matches_num_dual_and_the_exact_i2_integral() {
    use elastocap_model::{Law, Material};
    let mr = Material::MooneyRivlin {
        c1: 0.3,
        alpha0: 0.5,
    }
    .law(0.5)
    .unwrap();
    let t = HyperelasticStrain {
        wet: mr.scaled(0.5),
        dry: mr,
        name: "membrane_strain_mooney_rivlin",
    };
    let reference = AutoDiff(t);
    let mut rng = Rng(0x5eed);
    let mut worst = 0.0f64;
    for target in targets(&mut rng) {
        for part in [Part::Wet, Part::Dry] {
            if target.on_axis && part != Part::Wet {
                continue;
            }
            for dense in [false, true] {
                let (e, l) = element(part, &target, dense, &mut rng);
                let a = t.element_jet(&e, &l, Order::Full);
                let g = t.element_jet(&e, &l, Order::Gradient);
                // num-dual in local unknowns loses (R_a / dR) digits on thin
                // elements (the differences are formed from the nodes)
                let rho = (target.x[5] - target.x[4]) / target.x[4];
                let tol = if rho > 1e-3 || target.on_axis {
                    1e-12
                } else {
                    1e-15 / rho
                };
                let (_, eg, eh) = errors(&a, &reference.element_jet(&e, &l, Order::Full));
                let (_, e2, _) = errors(&g, &a);
                assert!(
                    eg.max(eh).max(e2) <= tol,
                    "{part:?} ({}, dense {dense}): gradient {eg:.1e}, Hessian {eh:.1e}, orders {e2:.1e}",
                    target.label
                );
                worst = worst.max(eg.max(eh) * (tol / 1e-12).recip());
            }
        }
    }
    println!(
        "hyperelastic strain: worst scaled difference to num-dual in local unknowns {worst:.2e}"
    );
    // I2 through the quadrature: 3 Gauss points integrate r^2/R on
    // [R_a, R_b] to O(rho^6) with rho = dR / R_a
    let i2 = elastocap_model::material::I2Law { t0m: 0.5 };
    let q = HyperelasticStrain {
        wet: Law::I2(i2),
        dry: Law::I2(i2),
        name: "membrane_strain_i2_quadrature",
    };
    let exact = I2Strain { t0m: 0.5 };
    let mut rng = Rng(7);
    for t in targets(&mut rng) {
        let (e, l) = element(Part::Wet, &t, false, &mut rng);
        let (a, b) = (
            q.element_jet(&e, &l, Order::Value).value,
            exact.element_jet(&e, &l, Order::Value).value,
        );
        let rho = (t.x[5] - t.x[4]) / t.x[4];
        let bound = if t.on_axis {
            1e-14
        } else {
            5e-14 + rho.powi(6)
        };
        assert!(
            (a - b).abs() <= bound * b.abs(),
            "{}: {a} vs {b} (rho {rho:.2e})",
            t.label
        );
    }
}

#[test]
fn strain_matches_num_dual() {
    let s = I2Strain { t0m: 0.5 };
    compare(&s, &AutoDiff(s), &[Part::Wet, Part::Dry]);
}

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

/// The strain with the hoop integral dR int_0^1 r(t)^2 / R(t) dt by 40-point
/// Gauss quadrature (converged to roundoff for dR/R_a <= 10): a reference
/// independent of the series of `hoop.rs`, differentiated by num-dual.
struct QuadratureStrain(f64, Vec<(f64, f64)>);

impl elastocap_fe::internals::energy::Density for QuadratureStrain {
    const NAME: &'static str = "quadrature_strain";
    fn applies(&self, part: Part) -> bool {
        part != Part::Drop
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(
        &self,
        _e: &Element,
        g: &elastocap_fe::internals::mesh::Geometry<D>,
    ) -> D {
        let (dr, dz, d_ref) = (g.xb[0] - g.xa[0], g.xb[1] - g.xa[1], g.rb - g.ra);
        let mut hoop = D::from(0.0);
        for &(t, w) in &self.1 {
            let r = g.xa[0] + dr * t;
            hoop += r * r / (g.ra + d_ref * t) * w;
        }
        (dr * dr + dz * dz) / d_ref * hoop * (std::f64::consts::PI * self.0)
    }
}

/// The cancellation-free strain against the quadrature reference on every
/// test element off the axis with dR/R_a <= 10.
#[test]
fn strain_matches_quadrature_reference() {
    let s = I2Strain { t0m: 0.5 };
    let reference = AutoDiff(QuadratureStrain(0.5, gauss_legendre(40)));
    let mut rng = Rng(11);
    let mut worst = [0.0f64; 3];
    let mut textbook = std::collections::BTreeMap::new();
    let mut count = 0;
    for t in targets(&mut rng) {
        if t.on_axis || t.x[5] > 11.0 * t.x[4] {
            continue;
        }
        let thin = ((t.x[5] - t.x[4]) / t.x[4]).log10().floor() as i32;
        for part in [Part::Wet, Part::Dry] {
            for dense in [false, true] {
                let (e, l) = element(part, &t, dense, &mut rng);
                let (ev, eg, eh) = errors(
                    &s.element_jet(&e, &l, Order::Full),
                    &reference.element_jet(&e, &l, Order::Full),
                );
                assert!(
                    ev.max(eg).max(eh) <= 1e-12,
                    "{} ({}): {ev:.1e} {eg:.1e} {eh:.1e}",
                    t.label,
                    dense
                );
                worst = [worst[0].max(ev), worst[1].max(eg), worst[2].max(eh)];
                count += 1;
                let (_, _, th) = errors(
                    &AutoDiff(TextbookStrain(0.5)).element_jet(&e, &l, Order::Full),
                    &reference.element_jet(&e, &l, Order::Full),
                );
                let w: &mut f64 = textbook.entry(thin).or_default();
                *w = w.max(th);
            }
        }
    }
    for (thin, w) in &textbook {
        println!("textbook form, dR/R_a ~ 1e{thin}: Hessian error {w:.1e}");
    }
    println!(
        "strain vs quadrature reference ({count} elements): value {:.2e}, gradient {:.2e}, Hessian {:.2e}",
        worst[0], worst[1], worst[2]
    );
}

/// The textbook hoop integral, alpha^2 ln(R_b/R_a) + 2 alpha beta dR +
/// beta^2 (R_b^2 - R_a^2)/2 with r = alpha + beta R (the form used before
/// the cancellation-free one), differentiated by num-dual.
#[derive(Clone, Copy)]
struct TextbookStrain(f64);

impl elastocap_fe::internals::energy::Density for TextbookStrain {
    const NAME: &'static str = "textbook_strain";
    fn applies(&self, part: Part) -> bool {
        part != Part::Drop
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(
        &self,
        e: &Element,
        g: &elastocap_fe::internals::mesh::Geometry<D>,
    ) -> D {
        let (ra, rb) = (g.xa[0], g.xb[0]);
        let (dr, dz) = (rb - ra, g.xb[1] - g.xa[1]);
        let lambda_s = (dr * dr + dz * dz).sqrt() / (g.rb - g.ra);
        lambda_s
            * lambda_s
            * textbook_hoop(e.on_axis, ra, rb, g.ra, g.rb)
            * (std::f64::consts::PI * self.0)
    }
}

fn textbook_hoop<D: DualNum<Primitive = f64> + Copy>(
    on_axis: bool,
    ra: D,
    rb: D,
    big_ra: D,
    big_rb: D,
) -> D {
    if on_axis {
        return rb * rb * 0.5;
    }
    let dr_ref = big_rb - big_ra;
    let beta = (rb - ra) / dr_ref;
    let alpha = ra - beta * big_ra;
    alpha * alpha * (big_rb / big_ra).ln()
        + alpha * beta * dr_ref * 2.0
        + beta * beta * (big_rb * big_rb - big_ra * big_ra) * 0.5
}

/// The cancellation-free strain agrees with the textbook form where the
/// latter is well conditioned: elements not thin (dR/R_a >= 0.01) whose
/// three terms do not cancel (sum of magnitudes <= 3 x the sum). On thin
/// elements the textbook form's derivatives lose digits (printed by
/// `strain_matches_quadrature_reference`).
#[test]
fn strain_matches_textbook_form_where_it_is_well_conditioned() {
    let s = I2Strain { t0m: 0.5 };
    let mut rng = Rng(7);
    let mut worst = [0.0f64; 3];
    let mut count = 0;
    for t in targets(&mut rng) {
        let [ra, _, rb, _, big_ra, big_rb] = t.x;
        if !t.on_axis {
            if big_rb - big_ra < 0.01 * big_ra {
                continue;
            }
            let beta = (rb - ra) / (big_rb - big_ra);
            let alpha = ra - beta * big_ra;
            let terms = [
                alpha * alpha * (big_rb / big_ra).ln(),
                2.0 * alpha * beta * (big_rb - big_ra),
                0.5 * beta * beta * (big_rb * big_rb - big_ra * big_ra),
            ];
            let sum: f64 = terms.iter().sum();
            if terms.iter().map(|x| x.abs()).sum::<f64>() > 3.0 * sum.abs() {
                continue;
            }
        }
        for part in [Part::Wet, Part::Dry] {
            let (e, l) = element(part, &t, false, &mut rng);
            let a = s.element_jet(&e, &l, Order::Full);
            let b = AutoDiff(TextbookStrain(0.5)).element_jet(&e, &l, Order::Full);
            let (ev, eg, eh) = errors(&a, &b);
            worst = [worst[0].max(ev), worst[1].max(eg), worst[2].max(eh)];
            count += 1;
        }
    }
    println!(
        "textbook vs cancellation-free strain ({count} elements): value {:.2e}, gradient {:.2e}, Hessian {:.2e}",
        worst[0], worst[1], worst[2]
    );
    assert!(worst.iter().all(|&w| w < 1e-12), "{worst:?}");
}

fn scene(kind: &str) -> Scene {
    Scene::from_toml_str(&format!(
        "kind = \"{kind}\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[gravity]\nomega2 = 10\n"
    ))
    .unwrap()
}

/// Assembled on a perturbed mesh state (all element kinds: apex, drop with
/// the guide's dense maps, axis, wet, triple point, dry, clamp), in every
/// order, against the num-dual assembly.
#[test]
fn assembled_terms_match_num_dual() {
    let (mesh, mut u, _) = cap_state(&scene("sessile"), Layout::from_total(60));
    for (k, x) in u.iter_mut().enumerate() {
        *x += 2e-3 * ((k as f64 * 1.7).sin() + 0.3 * (k as f64 * 0.31).cos());
    }
    let pat = HessianPattern::new(&mesh);
    let terms: Vec<(Box<dyn EnergyTerm>, Box<dyn EnergyTerm>)> = vec![
        (Box::new(DropSurface), Box::new(AutoDiff(DropSurface))),
        (
            Box::new(Volume { j: 1.0 }),
            Box::new(AutoDiff(Volume { j: 1.0 })),
        ),
        (
            Box::new(Gravity {
                omega2: 10.0,
                j: 1.0,
            }),
            Box::new(AutoDiff(Gravity {
                omega2: 10.0,
                j: 1.0,
            })),
        ),
        (
            Box::new(MembraneSurface {
                gamma_wet: 0.74,
                gamma_dry: 1.0,
            }),
            Box::new(AutoDiff(MembraneSurface {
                gamma_wet: 0.74,
                gamma_dry: 1.0,
            })),
        ),
        (
            Box::new(I2Strain { t0m: 0.5 }),
            Box::new(AutoDiff(I2Strain { t0m: 0.5 })),
        ),
    ];
    let mut fast = Assembly::new(&pat, Order::Full);
    for (f, r) in &terms {
        let mut reference = Assembly::new(&pat, Order::Full);
        r.add_to(&mesh, &u, &pat, &mut reference);
        for order in [Order::Full, Order::Gradient, Order::Value] {
            fast.reset(&pat, order);
            f.add_to(&mesh, &u, &pat, &mut fast);
            let rel = |x: &[f64], y: &[f64]| {
                let s = y.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
                x.iter()
                    .zip(y)
                    .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()))
                    / s
            };
            assert!(
                rel(&[fast.value], &[reference.value]) <= 1e-14,
                "{}",
                f.name()
            );
            if order != Order::Value {
                assert!(rel(&fast.grad, &reference.grad) <= 1e-13, "{}", f.name());
                assert!(rel(&fast.gross, &reference.gross) <= 1e-13, "{}", f.name());
            } else {
                assert!(fast.grad.is_empty() && fast.hess.is_empty());
            }
            if order == Order::Full {
                assert!(rel(&fast.hess, &reference.hess) <= 1e-13, "{}", f.name());
            } else {
                assert!(fast.hess.is_empty());
            }
        }
        let values = f.element_values(&mesh, &u);
        let ref_values = r.element_values(&mesh, &u);
        for (a, b) in values.iter().zip(&ref_values) {
            assert!((a - b).abs() <= 1e-14 * b.abs().max(1e-300), "{}", f.name());
        }
    }
    // unused slots stay untouched
    let e = &mesh.elements[mesh.elements.len() - 1];
    let j = I2Strain { t0m: 0.5 }.element_jet(e, &e.gather(&u), Order::Full);
    for s in 0..LOCAL {
        if e.dofs()[s] == NONE {
            assert_eq!(j.grad[s], 0.0);
            assert!(j.hess[s].iter().all(|&h| h == 0.0));
        }
    }
}

/// All terms element by element with one shared Hessian pull-back
/// (`add_terms`) against adding them one by one, also with num-dual terms
/// mixed in (their own scatter), in every order.
#[test]
fn fused_assembly_matches_term_by_term() {
    let sc = scene("pendent");
    let (mesh, mut u, _) = cap_state(&sc, Layout::from_total(80));
    for (k, x) in u.iter_mut().enumerate() {
        *x += 1e-3 * (k as f64 * 0.9).cos();
    }
    let pat = HessianPattern::new(&mesh);
    let mixed: Vec<Box<dyn EnergyTerm>> = vec![
        Box::new(DropSurface),
        Box::new(I2Strain { t0m: 0.7 }),
        Box::new(AutoDiff(MembraneSurface {
            gamma_wet: 0.74,
            gamma_dry: 1.0,
        })),
        Box::new(Gravity {
            omega2: 10.0,
            j: -1.0,
        }),
    ];
    let problem = elastocap_fe::Problem::new(&sc);
    for terms in [problem.terms(), &mixed[..]] {
        for order in [Order::Full, Order::Gradient, Order::Value] {
            let mut one_by_one = Assembly::new(&pat, order);
            for t in terms.iter() {
                t.add_to(&mesh, &u, &pat, &mut one_by_one);
            }
            let mut fused = Assembly::new(&pat, order);
            elastocap_fe::internals::energy::add_terms(terms, &mesh, &u, &pat, &mut fused);
            let rel = |x: &[f64], y: &[f64]| {
                let s = y.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
                x.iter()
                    .zip(y)
                    .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()))
                    / s
            };
            assert!(rel(&[fused.value], &[one_by_one.value]) <= 1e-14);
            assert!(rel(&fused.grad, &one_by_one.grad) <= 1e-14);
            assert!(rel(&fused.gross, &one_by_one.gross) <= 1e-14);
            assert!(rel(&fused.hess, &one_by_one.hess) <= 1e-14);
            assert_eq!(fused.hess.len(), one_by_one.hess.len());
        }
    }
}

/// The branch-free geometry of the closed-form path is `Element::geometry`
/// bit for bit on every element but the apex one.
#[test]
fn affine_geometry_is_element_geometry() {
    for kind in ["sessile", "pendent"] {
        let (mesh, mut u, _) = cap_state(&scene(kind), Layout::from_total(90));
        for (k, x) in u.iter_mut().enumerate() {
            *x += 1e-3 * (k as f64 * 1.3).sin();
        }
        for e in mesh.elements.iter().filter(|e| !e.apex) {
            let l = e.gather(&u);
            let (a, b) = (
                elastocap_fe::internals::energy::jet::affine_geometry(e, &l),
                e.geometry(&l),
            );
            assert_eq!((a.xa, a.xb, a.ra, a.rb), (b.xa, b.xb, b.ra, b.rb));
        }
    }
}
