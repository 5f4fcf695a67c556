//! Issue 10: no heap allocation inside the Newton loop after the first
//! iteration. A counting allocator measures warm re-solves that take
//! different numbers of Newton iterations on the same mesh: their
//! allocation counts are the same, so the iterations allocate nothing.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

use elastocap_fe::{Request, Settings, Solver};
use elastocap_model::Scene;

#[test]
fn newton_iterations_do_not_allocate() {
    let scene = Scene::default_scene();
    // no error estimate and no re-guiding: one Newton run per re-solve
    let settings = Settings::default()
        .with_error_estimate(false)
        .with_max_reguides(0);
    let mut solver = Solver::new(settings).unwrap();
    let base = solver.solve(&scene).unwrap();
    // one re-solve first: one-time lazy set-ups (the first use of a
    // code path, a thread-local) are not the Newton loop's
    let s = scene.with_volume(0.05 * (1.0 + 1e-4)).unwrap();
    let warm = solver.solve_request(&Request::new(&s).with_start(base.state()));
    assert!(warm.unwrap().converged());
    let mut counts = Vec::new();
    for dv in [1e-6, 1e-3, 2e-2] {
        let s = scene.with_volume(0.05 * (1.0 + dv)).unwrap();
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        let sol = solver
            .solve_request(&Request::new(&s).with_start(base.state()))
            .unwrap();
        let n = ALLOCATIONS.load(Ordering::Relaxed) - before;
        assert!(sol.converged() && sol.info().reguides() == 0);
        println!(
            "{} Newton iterations: {n} allocations",
            sol.info().iterations()
        );
        counts.push((sol.info().iterations(), n));
    }
    assert!(
        counts[0].0 < counts[2].0,
        "the re-solves differ in iterations: {counts:?}"
    );
    assert!(
        counts.iter().all(|c| c.1 == counts[0].1),
        "allocations grow with the iterations: {counts:?}"
    );
}
