//! The shooting solver on the built-in scene at rtol = atol = 1e-6 and
//! 1e-10 (each solve includes its error estimate's two loosened re-solves).
//! `cargo bench -p elastocap-shoot --bench shoot`.

#[path = "../../elastocap-fe/benches/common/mod.rs"]
mod common;

use std::time::Duration;

use criterion::Criterion;
use elastocap_model::Scene;
use elastocap_shoot::{shoot, ShootSettings};

const RTOLS: [(f64, &str); 2] = [(1e-6, "1e-6"), (1e-10, "1e-10")];

fn bench(c: &mut Criterion) {
    let scene = Scene::default_scene();
    let mut g = c.benchmark_group("shoot");
    g.sample_size(40).measurement_time(Duration::from_secs(4));
    for (rtol, name) in RTOLS {
        let st = ShootSettings {
            rtol,
            atol: rtol,
            ..ShootSettings::default()
        };
        let id = format!("shoot/rtol_{name}");
        g.bench_function(format!("rtol_{name}"), |b| {
            b.iter_custom(|iters| common::timed(&id, iters, || shoot(&scene, &st).unwrap()))
        });
    }
    g.finish();
}

fn summary() {
    let mut body = String::from("| benchmark | median thread CPU time (wall) |\n| --- | --- |\n");
    for (_, name) in RTOLS {
        let id = format!("shoot/rtol_{name}");
        if let Some(t) = common::both(&id) {
            body.push_str(&format!("| `{id}` | {t} |\n"));
        }
    }
    common::region("shoot", &body);
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c);
    c.final_summary();
    summary();
}
