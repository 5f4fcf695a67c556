use elastocap_model::Scene;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&args[1]).unwrap();
    let scene = Scene::from_toml_str(&text).unwrap();
    let mut settings = elastocap_fe::Settings::from_scene(&scene);
    if let Some(a) = args.get(2) {
        settings.initial_angle_deg = Some(a.parse().unwrap());
    }
    if let Ok(v) = std::env::var("SPREAD") {
        settings.spacing_tolerance = v.parse().unwrap();
        settings.max_reguides = 0;
    }
    if std::env::var("PLAIN").is_ok() {
        settings.inertia_correction = false;
    }
    if let Ok(n) = std::env::var("NEL") {
        settings.elements = n.parse().unwrap();
    }
    let mut solver = elastocap_fe::Solver::new(settings);
    let t = std::time::Instant::now();
    let sol = solver.solve(&scene, None).unwrap();
    for h in &sol.history {
        println!(
            "res {:.3e} E {:.12} delta {:.2e} step {:.3} reguided {} spread {:.3}",
            h.kkt_residual, h.energy, h.delta, h.step, h.reguided, h.spacing_spread
        );
    }
    dump(&sol);
    if let Some(c) = &sol.continuation {
        println!("{}", c.describe());
    }
    apex(&sol);
    let rep = elastocap_fe::report::report(&sol);
    println!("{}", rep.to_table());
    println!("time {:?}", t.elapsed());
    if let Ok(z) = elastocap_model::zero_gravity::solve(&scene) {
        println!("{z:?}");
    }
}
#[allow(dead_code)]
fn dump(sol: &elastocap_fe::Solution) {
    std::fs::write("/tmp/sc/profile.csv", elastocap_fe::profile::csv(sol)).unwrap();
}
#[allow(dead_code)]
pub fn apex(sol: &elastocap_fe::Solution) {
    let g = &sol.mesh.guide;
    for i in 0..4 {
        println!(
            "i={i} P={:?} n={:?} w={:.4e} h={:.4e}",
            g.p[i],
            g.normal[i],
            g.w[i],
            if i > 0 { sol.u[i] } else { sol.u[0] }
        );
    }
    let n = sol.mesh.layout.n_drop;
    for i in n - 3..=n {
        println!("i={i} P={:?} n={:?} w={:.4e}", g.p[i], g.normal[i], g.w[i]);
    }
    println!(
        "rT {} zT {}",
        sol.u[sol.mesh.layout.r_t()],
        sol.u[sol.mesh.layout.z_t()]
    );
}
