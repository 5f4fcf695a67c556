use elastocap_fe::{Settings, Solver};
use elastocap_model::Scene;

fn data(path: &str) -> Scene {
    let p = format!("{}/../../data/scenes/pinned/{path}", env!("CARGO_MANIFEST_DIR"));
    Scene::from_toml_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn probe() {
    for name in ["membrane.toml", "plane.toml"] {
        let scene = data(name);
        let mut solver = Solver::new(Settings::default()).unwrap();
        let t = std::time::Instant::now();
        let sol = solver.solve(&scene).unwrap();
        let rep = elastocap_fe::report::report(&sol);
        println!("{name}: {} {:?} elements {} in {:?}", sol.status, sol.not_resolved, sol.elements(), t.elapsed());
        println!("{}", serde_json::to_string_pretty(&rep).unwrap());
        let sh = match scene.pin() {
            Some(elastocap_model::Pin::Reference(_)) => elastocap_shoot::pinned_at(&scene, 0.3, &Default::default()).map(|x| x.0),
            _ => elastocap_shoot::pinned_state(&scene, &Default::default()),
        };
        let sh = sh.unwrap();
        for q in ["theta_d_deg", "contact_radius", "contact_reference", "apex_height", "pinning_force", "stretch_jump_signed", "drop_area", "energy", "pressure"] {
            println!("{q:>20} fe {:.10} +- {:.2e}  sh {:.10}  diff {:.2e}", rep.quantity(q).unwrap_or(f64::NAN), rep.error_of(q), sh.quantity(q).unwrap_or(f64::NAN), (rep.quantity(q).unwrap_or(f64::NAN)-sh.quantity(q).unwrap_or(f64::NAN)).abs());
        }
    }
}
