use elastocap_fe::path::PathRequest;
use elastocap_fe::{Settings, Solver};
use elastocap_model::{Parameter, Scene};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind = args.get(1).map(|s| s.as_str()).unwrap_or("pendent");
    let through = args.get(2).map(|s| s == "through").unwrap_or(true);
    let scene = Scene::default_scene().with_kind(if kind == "pendent" { elastocap_model::Kind::Pendent } else { elastocap_model::Kind::Sessile });
    let n = 40;
    let values: Vec<f64> = (0..n).map(|k| 0.01 + (0.2 - 0.01) * k as f64 / (n - 1) as f64).collect();
    let mut solver = Solver::new(Settings::default()).unwrap();
    let t = std::time::Instant::now();
    let path = solver.follow(&scene, &PathRequest { parameter: Parameter::Volume, values: values.clone(), log: false, through_folds: through }).unwrap();
    println!("time {:?}, analyses {}", t.elapsed(), solver.symbolic_analyses());
    for f in &path.folds { println!("fold {:?}", f); }
    for q in &path.points {
        match &q.solution {
            Some(s) => { let r = elastocap_fe::report::report(s); println!("V {:.5} {} stable {:?} past {} theta_d {:.6} neg {:?} err {:.1e}", q.value, q.status, q.stable, q.past_fold, r.theta_d_deg, r.kkt_negative_eigenvalues, r.error_of("theta_d_deg")); }
            None => println!("V {:.5} {} {:?}", q.value, q.status, q.reason.as_ref().map(|r| r.to_string())),
        }
    }
}
