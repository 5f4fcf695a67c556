//! The "1e-6 rad route" on the built-in scene: the cheapest FE solve whose
//! estimated theta_d error is below 1e-6 rad, by `--tolerance 1e-6`
//! (refinement on the raw estimate) and by the Richardson values
//! (`errors.extrapolated`) of the smallest mesh whose extrapolated estimate
//! (work_precision.rs) is below 1e-6; both against a shooting solve at
//! rtol 1e-15. `cargo bench -p elastocap --bench routes`.

#[path = "../../elastocap-fe/benches/common/mod.rs"]
mod common;

use std::time::Duration;

use criterion::Criterion;
use elastocap_app::work_precision::extrapolation;
use elastocap_fe::{Settings, Solver};
use elastocap_model::Scene;
use elastocap_shoot::ShootSettings;

const TARGET: f64 = 1e-6;

struct Route {
    name: String,
    scene: Scene,
    extrapolated: bool,
}

/// (theta_d in rad, its estimate in rad, elements) of one solve of a route.
fn evaluate(r: &Route) -> (f64, f64, usize) {
    let mut s = Solver::new(Settings::default()).unwrap();
    let sol = s.solve(&r.scene).unwrap();
    assert!(sol.converged());
    let rep = elastocap_fe::report::report(&sol);
    if r.extrapolated {
        let (v, e) = extrapolation(&sol, &rep);
        (v[0], e[0], sol.elements())
    } else {
        (
            rep.theta_d_deg.to_radians(),
            rep.error_of(elastocap_model::Quantity::ThetaD).to_radians(),
            sol.elements(),
        )
    }
}

fn routes() -> Vec<Route> {
    let base = Scene::default_scene();
    let n = (40..=800)
        .step_by(8)
        .find(|&n| {
            let r = Route {
                name: String::new(),
                scene: base.with_elements(n).unwrap(),
                extrapolated: true,
            };
            evaluate(&r).1 <= TARGET
        })
        .expect("an extrapolated route below 800 elements");
    vec![
        Route {
            name: "tolerance_1e-6".into(),
            scene: base.with_tolerance(Some(TARGET)).unwrap(),
            extrapolated: false,
        },
        Route {
            name: format!("extrapolated_{n}"),
            scene: base.with_elements(n).unwrap(),
            extrapolated: true,
        },
    ]
}

fn main() {
    let routes = routes();
    let mut c = Criterion::default().configure_from_args();
    let mut g = c.benchmark_group("route_1e-6");
    g.sample_size(40).measurement_time(Duration::from_secs(4));
    for r in &routes {
        let id = format!("route_1e-6/{}", r.name);
        g.bench_function(&r.name, |b| {
            b.iter_custom(|iters| {
                common::timed(&id, iters, || {
                    let mut s = Solver::new(Settings::default()).unwrap();
                    let sol = s.solve(&r.scene).unwrap();
                    if r.extrapolated {
                        // the route's answer includes its estimate
                        let rep = elastocap_fe::report::report(&sol);
                        std::hint::black_box(extrapolation(&sol, &rep));
                    }
                    sol
                })
            })
        });
    }
    g.finish();
    c.final_summary();

    let st = ShootSettings {
        rtol: 1e-15,
        atol: 1e-15,
        ..ShootSettings::default()
    };
    let reference = elastocap_shoot::shoot(&Scene::default_scene(), &st)
        .unwrap()
        .theta_d_deg
        .to_radians();
    let mut body = String::from(
        "| route | elements | median thread CPU time (wall) | θ_d error [rad] (vs shooting, rtol 1e-15) | its estimate | estimate / error |\n| --- | --- | --- | --- | --- | --- |\n",
    );
    let mut best: Option<(f64, String, bool)> = None;
    for r in &routes {
        let Some(t) = common::median(&format!("route_1e-6/{}", r.name)) else {
            continue;
        };
        let (v, est, n) = evaluate(r);
        let err = (v - reference).abs();
        let ratio = est / err;
        body.push_str(&format!(
            "| `route_1e-6/{}` | {n} | {} | {err:.2e} | {est:.2e} | {ratio:.2} |\n",
            r.name,
            common::both(&format!("route_1e-6/{}", r.name)).unwrap_or_default()
        ));
        let honest = err <= TARGET && (1.0 / 3.0..=3.0).contains(&ratio);
        if best.as_ref().is_none_or(|b| t < b.0) {
            best = Some((t, format!("`{}`", r.name), honest));
        }
    }
    common::region("routes", &body);
    if let Some((t, name, honest)) = best {
        common::region(
            "targets-routes",
            &format!(
                "| 1e-6 rad in θ_d, cheapest route, estimate within 3x of the true error | <= 1.5 ms | {} ({name}; estimate within 3x: {honest}) | {} |\n",
                common::time(t),
                common::status(t <= 1.5e-3 && honest)
            ),
        );
    }
}
