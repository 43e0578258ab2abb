//! Cost of one parallel loop started from inside and from outside the rayon pool
//! (validation/perf/RESULTS.md §6c). Not part of the build: copy it to `examples/` and run
//! `cargo run --release --example pool_probe` with `T=1` and `T=2` in the environment.
use rayon::prelude::*;
use std::time::Instant;

/// One loop over 2,000 values in one piece per thread (as `verlet::piece` splits).
fn region(v: &mut [f64]) {
    let n = v.len();
    v.par_chunks_mut(n.div_ceil(rayon::current_num_threads()).max(256))
        .for_each(|c| {
            for x in c.iter_mut() {
                *x = *x * 0.999 + 0.001;
            }
        });
}

/// Mean time of one loop [µs].
fn time(v: &mut [f64]) -> f64 {
    let reps = 20000;
    let t = Instant::now();
    for _ in 0..reps {
        region(v);
    }
    t.elapsed().as_secs_f64() / reps as f64 * 1e6
}

fn main() {
    let t: usize = std::env::var("T").map_or(2, |s| s.parse().expect("T: a thread count"));
    let mut v = vec![1.0f64; 2000];
    let pool = rayon::ThreadPoolBuilder::new().num_threads(t).build().unwrap();
    rayon::ThreadPoolBuilder::new()
        .num_threads(t)
        .build_global()
        .unwrap();
    for _ in 0..3 {
        let inside = pool.install(|| time(&mut v));
        let outside = time(&mut v);
        println!("T = {t}: one loop from a worker {inside:.2} us, from outside the pool {outside:.2} us");
    }
}
