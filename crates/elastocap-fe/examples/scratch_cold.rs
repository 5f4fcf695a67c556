use elastocap_fe::path::PathRequest;
use elastocap_fe::{Settings, Solver};
use elastocap_model::{Parameter, Scene};
fn main() {
    let scene = Scene::default_scene();
    let n = 50;
    let values: Vec<f64> = (0..n).map(|k| 0.01 + (0.12 - 0.01) * k as f64 / (n - 1) as f64).collect();
    let mut solver = Solver::new(Settings::default()).unwrap();
    let t = std::time::Instant::now();
    let path = solver.follow(&scene, &PathRequest { parameter: Parameter::Volume, values: values.clone(), log: false, through_folds: false }).unwrap();
    println!("time {:?}, analyses {}", t.elapsed(), solver.symbolic_analyses());
    let mut worst = 0.0f64;
    let t = std::time::Instant::now();
    for q in &path.points {
        let s = q.solution.as_ref().unwrap();
        let r = elastocap_fe::report::report(s);
        let (_, c) = elastocap_fe::solve(&scene.with_volume(q.value).unwrap()).unwrap();
        let d = (r.theta_d_deg - c.theta_d_deg).abs().to_radians().max((r.theta_wm_deg - c.theta_wm_deg).abs().to_radians()).max((r.theta_dm_deg - c.theta_dm_deg).abs().to_radians());
        worst = worst.max(d);
        if d > 1e-9 { println!("V {:.4} diff {:.2e}", q.value, d); }
    }
    println!("cold time {:?} worst {:.2e}", t.elapsed(), worst);
}
