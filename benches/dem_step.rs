//! One DEM step (neighbour check, beams, contacts, wall, two Verlet halves, breaking) on two
//! scenes, on 1 and 2 threads; throughput in particle-steps per second (criterion
//! "elements"):
//! * `packed_*`: a real packed sample (random packing, Delaunay beams, ≈ 6.8 beams per
//!   particle: the peers' scene, /work/shared/reference/peers.md), 2,000 and 12,000 particles
//!   (cached under `target/bench_samples/`, packed on the first run);
//! * `lattice_*`: the jittered simple-cubic lattice (edges and face diagonals, ≈ 8.3 beams per
//!   particle), 2,000 and 12,000 particles.
//!
//! `precision/*`: the packed scenes with the beam law in f64 and in mixed precision
//! (`[time] precision`, issue 25), the two alternating in one run.
//!
//! The sample is given small random velocities (no breaking) so that the positions change
//! from step to step, as in a real run.

mod scene;

use attrition::dem::solid::sample::Sample;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("dem_step");
    g.sample_size(20)
        .measurement_time(Duration::from_secs(6))
        .warm_up_time(Duration::from_secs(1));
    let scenes: Vec<(String, Sample)> = vec![
        ("packed_2000".into(), scene::packed(2000)),
        ("packed_12000".into(), scene::packed(12000)),
        ("lattice_2000".into(), scene::lattice([10, 10, 20])),
        ("lattice_12000".into(), scene::lattice([20, 20, 30])),
    ];
    for (name, s) in &scenes {
        g.throughput(Throughput::Elements(s.len() as u64));
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut w = scene::world(s);
            g.bench_function(format!("{name}/{threads}_threads"), |b| {
                pool.install(|| b.iter(|| w.step()))
            });
        }
    }
    g.finish();
    let mut g = c.benchmark_group("dem_step_precision");
    g.sample_size(20)
        .measurement_time(Duration::from_secs(6))
        .warm_up_time(Duration::from_secs(1));
    use attrition::dem::params::Precision;
    for (name, s) in scenes.iter().filter(|(n, _)| n.starts_with("packed")) {
        g.throughput(Throughput::Elements(s.len() as u64));
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            for (label, prec) in [("f64", Precision::F64), ("mixed", Precision::Mixed)] {
                let mut w = scene::world_with(s, prec);
                g.bench_function(format!("{name}/{threads}_threads/{label}"), |b| {
                    pool.install(|| b.iter(|| w.step()))
                });
            }
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
