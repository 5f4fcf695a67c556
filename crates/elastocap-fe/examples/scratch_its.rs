use elastocap_fe::{Request, Settings, Solver};
use elastocap_model::Scene;
fn main() {
    let scene = Scene::default_scene();
    for a in [0.2, 0.25, 0.3] {
        let mut s = Solver::new(Settings::default()).unwrap();
        let sol = s.solve_request(&Request::new(&scene).with_frozen_contact_reference(a)).unwrap();
        println!("A {a}: {} {:?} its {}", sol.status, sol.checks_failed, sol.iterations);
    }
}
