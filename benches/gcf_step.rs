//! One step of the polytope scheme at N = 2000 normals (issue 3 item 7), and its parts: the
//! hull of the dual points rebuilt from scratch against the flip repair of the previous
//! hull, the geometry, and the whole implicit trial step (repair + geometry + sparse
//! Cholesky). The state is the default cuboid advanced to μ = 0.2 (the flat faces still there).

use attrition::flow::gcf::hull::Hull3;
use attrition::flow::gcf::polytope::{dual_points, Geometry};
use attrition::flow::gcf::PolytopeParams;
use attrition::flow::gcf::{run, GcfParams, Integrator};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let p = GcfParams {
        mu_max: 0.2,
        polytope: PolytopeParams {
            cap_density: 1.0,
            normals: 2000,
            ..Default::default()
        },
        ..Default::default()
    };
    let flow = *run(&p).unwrap().final_flow.unwrap();
    let dt = 0.002 * flow.volume() / (4.0 * std::f64::consts::PI);
    let mut probe = flow.clone();
    let trial = probe.trial(dt, Integrator::Implicit, 1.0).unwrap();
    let moved = dual_points(&flow.normals.n, &trial.h);
    let mut g = c.benchmark_group("gcf_polytope_n2000");
    g.sample_size(20);
    g.bench_function("implicit_trial_step", |b| {
        b.iter(|| {
            let mut f = flow.clone();
            black_box(f.trial(dt, Integrator::Implicit, 1.0).unwrap().err)
        })
    });
    g.bench_function("hull_rebuild", |b| {
        b.iter(|| black_box(Hull3::build(&moved).unwrap().tris.len()))
    });
    g.bench_function("hull_repair", |b| {
        b.iter(|| {
            let mut h = flow.hull.clone();
            black_box(h.repair(&moved).unwrap())
        })
    });
    g.bench_function("geometry", |b| {
        b.iter(|| {
            black_box(
                Geometry::new(&flow.normals.n, &trial.h, &trial.hull)
                    .edges
                    .len(),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
