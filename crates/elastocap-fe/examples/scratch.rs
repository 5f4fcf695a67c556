use elastocap_model::Scene;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scene = Scene::from_file(std::path::Path::new(&args[1])).unwrap();
    let mut s = elastocap_fe::Solver::new(elastocap_fe::Settings::default().with_verbose(true)).unwrap();
    let sol = s.solve(&scene).unwrap();
    println!("{} {:?}", sol.status, sol.reason);
}
