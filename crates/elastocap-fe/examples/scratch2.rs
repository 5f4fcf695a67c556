use elastocap_fe::path::PathRequest;
use elastocap_fe::{Settings, Solver};
use elastocap_model::{Parameter, Scene};
fn main() {
    let scene = Scene::from_file(std::path::Path::new("/tmp/s4.toml")).unwrap().with_elements(100).unwrap();
    let mut s = Solver::new(Settings::default().with_error_estimate(false)).unwrap();
    let values: Vec<f64> = (0..13).map(|k| 2.0e-4 + 0.05e-4 * k as f64).collect();
    let p = s.follow(&scene, &PathRequest { parameter: Parameter::Volume, values, log: false, through_folds: true }).unwrap();
    for f in &p.folds { println!("fold {:?}", f); }
    for q in &p.points { println!("V {:.4e} {} stable {:?} past {}", q.value, q.status, q.stable, q.past_fold); }
}
