//! Issue 23: a Newton tolerance below the scaled residual's rounding floor
//! (which grows as eps N: 1.2e-13 at 400 elements, 3e-10 at 1e6, where the
//! default 1e-10 could not be met and the finest level iterated until the
//! wall-clock limit) is met at the floor: the solve converges in a few
//! steps, with the residual where rounding leaves it and the same state.

use elastocap_fe::{Settings, Solver, Status};
use elastocap_model::Scene;

#[test]
fn a_tolerance_below_the_rounding_floor_converges_at_the_floor() {
    let scene = Scene::default_scene().with_elements(400).unwrap();
    let mut plain = Solver::new(Settings::default()).unwrap();
    let reference = plain.solve(&scene).unwrap();
    assert_eq!(reference.status(), Status::Converged);
    // 1e-15 is a valid setting, and two orders below the floor at 400
    // elements: before the floor it ran to the iteration limit
    let mut tight = Solver::new(Settings::default().with_tolerance(1e-15)).unwrap();
    let sol = tight.solve(&scene).unwrap();
    assert_eq!(sol.status(), Status::Converged, "{:?}", sol.status());
    assert!(
        sol.info().kkt_residual() > 1e-15 && sol.info().kkt_residual() < 1e-12,
        "residual {:e}",
        sol.info().kkt_residual()
    );
    // a few steps more than at the default tolerance, not the limit
    assert!(
        sol.info().iterations() <= reference.info().iterations() + 12,
        "{} iterations against {}",
        sol.info().iterations(),
        reference.info().iterations()
    );
    let d = (sol.info().energy() - reference.info().energy()).abs();
    assert!(
        d <= 1e-9 * reference.info().energy().abs(),
        "energy moved by {d:e}"
    );
}
