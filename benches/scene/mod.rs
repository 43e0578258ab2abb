//! Scenes of the DEM step benchmarks (shared by `benches/dem_step.rs` and
//! `examples/dem_speed.rs` through `#[path]`): the jittered lattice and a real packed sample
//! (`dem::pack::pack_sample`, random packing with Delaunay beams, ≈ 6.8 beams per particle,
//! the peers' scene of /work/shared/reference/peers.md). Packing 12,000 spheres takes seconds,
//! so the packed sample is cached as a sample file under `target/`.
#![allow(dead_code)]

use attrition::dem::dynamics::world::DemWorld;
use attrition::dem::solid::lattice::{lattice_sample, LatticeParams};
use attrition::dem::solid::pack::{pack_sample, PackParams};
use attrition::dem::solid::sample::Sample;
use attrition::math::Vec3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;

/// Jittered simple-cubic lattice of `nx × ny × nz` particles (≈ 8.3 beams per particle).
pub fn lattice(counts: [usize; 3]) -> Sample {
    lattice_sample(&LatticeParams::new(counts[0], counts[1], counts[2], 1))
}

/// The packed sample of `n` spheres (seed 1, defaults otherwise), read from
/// `target/bench_samples/packed_n{n}_seed1.json` or packed and written there.
pub fn packed(n: usize) -> Sample {
    let dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/target")))
        .join("bench_samples");
    let path = dir.join(format!("packed_n{n}_seed1.json"));
    if let Ok(s) = Sample::read(&path) {
        return s;
    }
    let (s, _) = pack_sample(&PackParams {
        particles: n,
        seed: 1,
        ..PackParams::default()
    })
    .expect("packing the benchmark sample");
    if let Ok(bytes) = s.to_json() {
        // A cache only: failing to write it costs a repack next time.
        let _ = attrition::io::write_atomic(&path, &bytes);
    }
    s
}

/// A world of `s` above the wall (enabled; lowest sphere 5 µm above it) with small random
/// velocities in `[-0.01, 0.01]³` m/s (seed 2), so that positions change from step to step
/// without breaking anything.
pub fn world(s: &Sample) -> DemWorld {
    world_with(s, attrition::dem::params::Precision::F64)
}

/// [`world`] with the beam law's arithmetic `precision` (`[time] precision`).
pub fn world_with(s: &Sample, precision: attrition::dem::params::Precision) -> DemWorld {
    let mut s = s.clone();
    let lowest = (0..s.len())
        .map(|i| s.positions[i][2] - s.radii[i])
        .fold(f64::INFINITY, f64::min);
    for p in s.positions.iter_mut() {
        p[2] += 5e-6 - lowest;
    }
    // The parameters the bench has always run with (table1 beams, the literal rule, the
    // defaults before issue 10), so that its throughput compares across versions; the
    // default `paper` beams cost the same per step (same beam count, same law).
    let mut p = attrition::dem::params::Preset::Table1Beams.params();
    p.beam.compression_breaks = true;
    // The literal rule needs the rule before issue 22 (the default is now "offset").
    p.beam.compressed_bending = attrition::dem::params::CompressedBending::Breaks;
    p.wall.enabled = true;
    p.time.precision = precision;
    let mut w = DemWorld::from_sample(&s, &p).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for v in w.particles.velocity.iter_mut() {
        *v = Vec3::new(
            rng.random_range(-0.01..0.01),
            rng.random_range(-0.01..0.01),
            rng.random_range(-0.01..0.01),
        );
    }
    w
}
