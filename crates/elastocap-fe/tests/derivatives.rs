//! Every energy term's gradient and Hessian against central finite differences.

use elastocap_fe::internals::assembly::{Assembly, HessianPattern, Order};
use elastocap_fe::internals::energy::{
    DropSurface, EnergyTerm, Gravity, I2Strain, MembraneSurface, Volume,
};
use elastocap_fe::internals::initial_guess::spherical_cap;
use elastocap_fe::internals::mesh::{Layout, Mesh, MeshFamily};
use elastocap_fe::Problem;
use elastocap_model::Scene;

fn perturbed_state(kind: &str) -> (Mesh, Vec<f64>) {
    let scene = Scene::from_toml_str(&format!(
        "kind = \"{kind}\"\n[drop]\nvolume = 0.05\n[membrane]\npretension = 1.5\n[surface]\ngamma_sv = 0.5\nyoung_angle_deg = 75\n[gravity]\nomega2 = 10\n"
    ))
    .unwrap();
    let layout = Layout::from_total(30);
    let problem = Problem::new(&scene);
    let (mesh, mut u, _) =
        spherical_cap(&problem, layout, MeshFamily::new(layout, 0.25), None).unwrap();
    // deterministic, smooth-ish perturbation of every unknown
    for (k, x) in u.iter_mut().enumerate() {
        *x += 2e-3 * ((k as f64 * 1.7).sin() + 0.3 * (k as f64 * 0.31).cos());
    }
    (mesh, u)
}

fn check(term: &dyn EnergyTerm, kind: &str) {
    let (mesh, u) = perturbed_state(kind);
    let pat = HessianPattern::new(&mesh);
    let n = u.len();
    let mut full = Assembly::new(&pat, Order::Full);
    term.add_to(&mesh, &u, &pat, &mut full);
    let value = |x: &[f64]| {
        let mut a = Assembly::new(&pat, Order::Value);
        term.add_to(&mesh, x, &pat, &mut a);
        a.value
    };
    let grad = |x: &[f64]| {
        let mut a = Assembly::new(&pat, Order::Full);
        term.add_to(&mesh, x, &pat, &mut a);
        a.grad
    };
    assert!((value(&u) - full.value).abs() <= 1e-14 * full.value.abs().max(1.0));
    let h = 1e-6;
    let gscale = full.grad.iter().fold(1e-300f64, |m, g| m.max(g.abs()));
    let mut hscale = 1e-300f64;
    for v in &full.hess {
        hscale = hscale.max(v.abs());
    }
    let mut worst_g = 0.0f64;
    let mut worst_h = 0.0f64;
    for k in 0..n {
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
            for idx in pat.col_ptr[c]..pat.col_ptr[c + 1] {
                let r = pat.row_idx[idx];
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
    println!("{} ({kind}): worst gradient error {worst_g:.2e}, worst Hessian error {worst_h:.2e} (relative to max entry)", term.name());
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
}

#[test]
fn volume_derivatives() {
    check(&Volume { j: 1.0 }, "sessile");
    check(&Volume { j: -1.0 }, "pendent");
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
}

#[test]
fn membrane_strain_derivatives() {
    check(&I2Strain { t0m: 0.5 }, "sessile");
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
}
