//! Every energy term's gradient and Hessian against central finite
//! differences, by the closed forms (the default path) and by num-dual
//! (`AutoDiff`), on a perturbed coarse state, a state near uniform stretch
//! and a fine mesh (thin elements).

use elastocap_fe::internals::assembly::{Assembly, HessianPattern, Order};
use elastocap_fe::internals::energy::{
    AutoDiff, DropSurface, EnergyTerm, FlatPlane, Gravity, HyperelasticStrain, I2Strain,
    MembraneSurface, MidpointGravity, MidpointVolume, SubstrateSurface, Volume,
};
use elastocap_fe::internals::initial_guess::cap_state;
use elastocap_fe::internals::mesh::{Layout, Mesh};
use elastocap_model::{Law, Material, Scene};

/// Which state to differentiate at.
#[derive(Clone, Copy, Debug)]
enum State {
    /// 30 elements, every unknown perturbed by ~2e-3
    Perturbed,
    /// 30 elements, the membrane at uniform stretch r = 1.05 R but for
    /// 1e-9 perturbations (alpha = r_a - beta R_a ~ 0 on every membrane element)
    NearUniformStretch,
    /// 3000 elements, perturbed by ~1e-5 (thin elements)
    Fine,
}

/// `kind`: "sessile", "pendent", or "rigid-sessile", "rigid-pendent" (the
/// drop on a rigid [substrate], its layout on the plane).
fn state(kind: &str, which: State) -> (Mesh, Vec<f64>) {
    let (kind, support) = match kind.strip_prefix("rigid-") {
        Some(k) => (k, "[substrate]\nrigid = true\n"),
        None => (kind, "[membrane]\npretension = 1.5\n"),
    };
    let scene = Scene::from_toml_str(&format!(
        "kind = \"{kind}\"\n[drop]\nvolume = 0.05\n{support}[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[gravity]\nomega2 = 10\n"
    ))
    .unwrap();
    let total = if matches!(which, State::Fine) {
        3000
    } else {
        30
    };
    let layout = Layout::from_total(total).on_rigid(scene.is_rigid());
    let (mesh, mut u, _) = cap_state(&scene, layout);
    let l = mesh.layout;
    let amplitude = match which {
        State::Perturbed => 2e-3,
        State::NearUniformStretch => 1e-9,
        State::Fine => 1e-5,
    };
    if matches!(which, State::NearUniformStretch) {
        // the flat guess has r = R; stretch it uniformly (the labels R and
        // A together)
        for i in 1..l.n_wet {
            u[l.wet_ref(i)] /= 1.05;
        }
        for j in 1..l.n_dry {
            u[l.dry_ref(j)] /= 1.05;
        }
        u[l.contact_reference()] /= 1.05;
    }
    // deterministic, smooth-ish perturbation of every unknown
    for (k, x) in u.iter_mut().enumerate() {
        *x += amplitude * ((k as f64 * 1.7).sin() + 0.3 * (k as f64 * 0.31).cos());
    }
    (mesh, u)
}

fn check(term: &dyn EnergyTerm, kind: &str) {
    for which in [State::Perturbed, State::NearUniformStretch, State::Fine] {
        check_at(term, kind, which);
    }
}

fn check_at(term: &dyn EnergyTerm, kind: &str, which: State) {
    check_at_step(term, kind, which, None)
}

/// [`check_at`] with the finite-difference step of the fine state given
/// (a strongly nonlinear law needs a smaller one: truncation ~ (h/L)^2).
fn check_at_step(term: &dyn EnergyTerm, kind: &str, which: State, fine_step: Option<f64>) {
    let (mesh, u) = state(kind, which);
    let pat = HessianPattern::new(&mesh);
    let n = u.len();
    // every unknown on coarse meshes, a spread of them (with the triple
    // point and A) on the fine one
    let l = mesh.layout;
    let unknowns: Vec<usize> = if n < 200 {
        (0..n).collect()
    } else {
        let mut k: Vec<usize> = (0..n).step_by(97).collect();
        k.extend([l.r_t(), l.z_t(), l.z_centre(), l.contact_reference()]);
        k
    };
    let mut full = Assembly::new(&pat, Order::Full);
    term.add_to(&mesh, &u, &pat, &mut full);
    let value = |x: &[f64]| {
        let mut a = Assembly::new(&pat, Order::Value);
        term.add_to(&mesh, x, &pat, &mut a);
        a.value
    };
    let grad = |x: &[f64]| {
        let mut a = Assembly::new(&pat, Order::Gradient);
        term.add_to(&mesh, x, &pat, &mut a);
        a.grad
    };
    let g_max = full.grad.iter().fold(0.0f64, |m, g| m.max(g.abs()));
    let gap = grad(&u)
        .iter()
        .zip(&full.grad)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / g_max;
    assert!(gap <= 1e-13, "Gradient order differs from Full by {gap:e}");
    assert!((value(&u) - full.value).abs() <= 1e-14 * full.value.abs().max(1.0));
    // step below the thin elements' lengths (truncation ~ (h/L)^2)
    let h = if matches!(which, State::Fine) {
        fine_step.unwrap_or(1e-7)
    } else {
        1e-6
    };
    let gscale = full.grad.iter().fold(1e-300f64, |m, g| m.max(g.abs()));
    let mut hscale = 1e-300f64;
    for v in &full.hess {
        hscale = hscale.max(v.abs());
    }
    let mut worst_g = 0.0f64;
    let mut worst_h = 0.0f64;
    for &k in &unknowns {
        let mut up = u.clone();
        let mut dn = u.clone();
        up[k] += h;
        dn[k] -= h;
        let fd = (value(&up) - value(&dn)) / (2.0 * h);
        worst_g = worst_g.max((fd - full.grad[k]).abs() / gscale);
        let (gu, gd) = (grad(&up), grad(&dn));
        // column k of the Hessian from the symmetric upper storage
        let mut col = vec![0.0; n];
        for c in 0..n {
            for idx in pat.col(c) {
                let r = pat.row_idx[idx] as usize;
                if c == k {
                    col[r] = full.hess[idx];
                }
                if r == k {
                    col[c] = full.hess[idx];
                }
            }
        }
        for i in 0..n {
            let fdh = (gu[i] - gd[i]) / (2.0 * h);
            worst_h = worst_h.max((fdh - col[i]).abs() / hscale);
        }
    }
    println!("{} ({kind}, {which:?}): worst gradient error {worst_g:.2e}, worst Hessian error {worst_h:.2e} (relative to max entry)", term.name());
    assert!(
        worst_g < 1e-7,
        "{}: gradient mismatch {worst_g:e}",
        term.name()
    );
    assert!(
        worst_h < 1e-6,
        "{}: Hessian mismatch {worst_h:e}",
        term.name()
    );
}

#[test]
fn drop_surface_derivatives() {
    check(&DropSurface, "sessile");
    check(&AutoDiff(DropSurface), "sessile");
}

#[test]
fn volume_derivatives() {
    check(&Volume { j: 1.0 }, "sessile");
    check(&Volume { j: -1.0 }, "pendent");
    check(&AutoDiff(Volume { j: 1.0 }), "sessile");
}

#[test]
fn gravity_derivatives() {
    check(
        &Gravity {
            omega2: 10.0,
            j: 1.0,
        },
        "sessile",
    );
    check(
        &Gravity {
            omega2: 10.0,
            j: -1.0,
        },
        "pendent",
    );
    check(
        &AutoDiff(Gravity {
            omega2: 10.0,
            j: 1.0,
        }),
        "sessile",
    );
}

#[test]
fn membrane_strain_derivatives() {
    check(&I2Strain { t0m: 0.5 }, "sessile");
    check(&AutoDiff(I2Strain { t0m: 0.5 }), "sessile");
}

#[test]
fn membrane_surface_derivatives() {
    check(
        &MembraneSurface {
            gamma_wet: 0.74,
            gamma_dry: 1.0,
        },
        "sessile",
    );
    check(
        &AutoDiff(MembraneSurface {
            gamma_wet: 0.74,
            gamma_dry: 1.0,
        }),
        "sessile",
    );
}

/// The general-membrane strain term (Gauss–Legendre in R, num-dual in the
/// geometric variables) for Mooney–Rivlin and neo-Hookean laws, and with
/// a swollen (softer) wet part; its num-dual path in the local unknowns too.
#[test]
fn hyperelastic_strain_derivatives() {
    let law = |m: Material, t0m: f64| m.law(t0m).expect("reachable pre-tension");
    let mr = law(
        Material::MooneyRivlin {
            c1: 0.3,
            alpha0: 0.5,
        },
        0.5,
    );
    let nh = law(Material::NeoHookean { alpha0: 2.0 }, 0.5);
    for (dry, wet) in [(mr, mr), (nh, nh), (mr, mr.scaled(0.5))] {
        let term = HyperelasticStrain {
            wet,
            dry,
            name: "membrane_strain_test",
        };
        for which in [State::Perturbed, State::NearUniformStretch, State::Fine] {
            // (h/L)^2 with the third derivatives of the lambda^-2 terms of I1, I2
            check_at_step(&term, "sessile", which, Some(3e-8));
            check_at_step(&AutoDiff(term), "sessile", which, Some(3e-8));
        }
    }
    // the I2 law through the same quadrature
    let i2 = HyperelasticStrain {
        wet: Law::I2(elastocap_model::material::I2Law { t0m: 0.5 }),
        dry: Law::I2(elastocap_model::material::I2Law { t0m: 0.5 }),
        name: "membrane_strain_i2_quadrature",
    };
    check(&i2, "pendent");
}

/// The rigid substrate's terms (the wetted disc's energy, the plane's node
/// holder) and the drop's terms on the rigid layout (the triple point on
/// z = 0), against central differences.
#[test]
fn rigid_substrate_derivatives() {
    for kind in ["rigid-sessile", "rigid-pendent"] {
        check(&SubstrateSurface { gamma_diff: 0.3 }, kind);
        check(&FlatPlane, kind);
        check(&DropSurface, kind);
        let j = if kind == "rigid-sessile" { 1.0 } else { -1.0 };
        check(&Gravity { omega2: 10.0, j }, kind);
        check(&Volume { j }, kind);
        // the midpoint-rule liquid terms of a rigid substrate: closed forms
        // and num-dual
        check(&MidpointVolume { j }, kind);
        check(&AutoDiff(MidpointVolume { j }), kind);
        check(&MidpointGravity { omega2: 10.0, j }, kind);
        check(&AutoDiff(MidpointGravity { omega2: 10.0, j }), kind);
    }
}
