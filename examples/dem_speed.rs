//! Times DEM steps (used by validation/dem/RESULTS.md §4):
//! * `cargo run --release --example dem_speed -- NX NY NZ STEPS THREADS`: jittered lattice;
//! * `cargo run --release --example dem_speed -- packed N STEPS THREADS`: real packed sample
//!   (cached under `target/bench_samples/`; the peers' scene);
//! * `cargo run --release --example dem_speed -- impact N V0 THREADS`: one whole impact of the
//!   packed sample at `V0` m/s (seed 1, contacts and breaking included).
//!
//! Prints wall-clock and CPU-time throughput (particle-steps per CPU-second, the load-
//! independent figure on a shared machine) and the timing sections of the step.
#[path = "../benches/scene/mod.rs"]
mod scene;

use std::time::Instant;

/// CPU time of the whole process (all threads) \[s\]; 0 where it cannot be read.
fn cpu_time() -> f64 {
    attrition::clock::cpu_seconds().unwrap_or(0.0)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let num = |k: usize| -> usize { args[k].parse().expect("a number") };
    if args[0] == "impact" {
        let s = scene::packed(num(1));
        let v0: f64 = args[2].parse().expect("a speed");
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(num(3))
            .build()
            .unwrap();
        let ip = attrition::dem::impact::ImpactParams {
            v0,
            ..Default::default()
        };
        let dem = attrition::dem::params::DemParams::default();
        let t = Instant::now();
        let c0 = cpu_time();
        let r = pool
            .install(|| attrition::dem::impact::impact(&s, &dem, &ip, 1))
            .unwrap();
        let (el, cpu) = (t.elapsed().as_secs_f64(), cpu_time() - c0);
        let ps = (r.particles as u64 * r.steps) as f64;
        println!(
            "impact N = {}, v0 = {v0}: {} steps, {} of {} beams broken, m_1st = {:.3}, {el:.2} s wall, cpu {cpu:.2} s: {:.3e} particle-steps per CPU-second (incl. set-up)",
            r.particles, r.steps, r.broken_beams, r.beams, r.m_1st, ps / cpu
        );
        return;
    }
    let (sample, steps, threads) = if args[0] == "packed" {
        (scene::packed(num(1)), num(2), num(3))
    } else {
        (scene::lattice([num(0), num(1), num(2)]), num(3), num(4))
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let t0 = Instant::now();
    let mut w = pool.install(|| scene::world(&sample));
    println!(
        "setup (incl. critical dt, {:?}) {:.3} s",
        w.critical(),
        t0.elapsed().as_secs_f64()
    );
    let t = Instant::now();
    let c0 = cpu_time();
    let broken = pool.install(|| w.run(steps as u64));
    let el = t.elapsed().as_secs_f64();
    let cpu = cpu_time() - c0;
    let n = w.particles.len();
    println!(
        "N = {n}, beams = {} ({:.2}/particle), pairs = {}, threads = {threads}: {steps} steps in {el:.3} s = {:.3e} particle-steps/s, rebuilds {}, broken {broken}",
        w.bonds.len(),
        w.bonds.per_particle(n),
        w.neighbors.pairs.len(),
        (n * steps) as f64 / el,
        w.neighbors.builds()
    );
    println!(
        "cpu {cpu:.2} s: {:.3e} particle-steps per CPU-second",
        (n * steps) as f64 / cpu
    );
    let t = w.timings;
    println!("{t:?}");
    let tot = t.integrate + t.neighbors + t.beams + t.pairs + t.gather + t.breaking;
    println!(
        "share: beams {:.1} %, pairs {:.1} %, gather+wall {:.1} %, integrate {:.1} %, neighbours {:.1} %, breaking {:.1} %",
        100.0 * t.beams / tot, 100.0 * t.pairs / tot, 100.0 * t.gather / tot,
        100.0 * t.integrate / tot, 100.0 * t.neighbors / tot, 100.0 * t.breaking / tot
    );
}
