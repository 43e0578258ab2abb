//! Shared helpers of the DEM mechanics tests: packed and lattice samples, random kicks, thread pools.
//! Include with `mod dem_common;`.
#![allow(dead_code)]

use attrition::dem::dynamics::world::DemWorld;
use attrition::dem::params::DemParams;
use attrition::dem::solid::lattice::{lattice_sample, LatticeParams};
use attrition::dem::solid::pack::{pack_sample, PackParams};
use attrition::dem::solid::sample::Sample;
use attrition::math::Vec3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A random packing of `particles` spheres (`dem pack` defaults) from `seed`.
pub fn packed(particles: usize, seed: u64) -> Sample {
    pack_sample(&PackParams {
        particles,
        seed,
        ..PackParams::default()
    })
    .unwrap()
    .0
}

/// A jittered simple-cubic block of `nx × ny × nz` particles of radius 0.25 mm.
pub fn block(nx: usize, ny: usize, nz: usize, seed: u64) -> Sample {
    lattice_sample(&LatticeParams::new(nx, ny, nz, seed))
}

/// The model before issue 22 (`validation/dem/variants/stock.toml`): compressed beams break
/// by bending, the residue keeps its broken beams. The scenes of the numerics tests (energy
/// balance, retirement, subsets, sequences on a 300-particle body at 40–60 m/s) were
/// measured with it; under the default `offset` rule the same body breaks nothing below
/// ≈ 70 m/s (its first-crack speed), and the default rule's balance is checked in
/// `dem_contact_variants` at 80 m/s.
pub fn stock() -> DemParams {
    let mut p = DemParams::default();
    p.beam.compressed_bending = attrition::dem::params::CompressedBending::Breaks;
    p.sequence.residue = attrition::dem::params::ResidueBeams::Damaged;
    p
}

/// Parameters without any damping (beams, contacts).
pub fn undamped() -> DemParams {
    let mut p = DemParams::default();
    p.contact.damping_normal = 0.0;
    p.contact.damping_tangential = 0.0;
    p.beam.damping_ratio = 0.0;
    p
}

/// Beams that never break (thresholds far out of reach).
pub fn unbreakable(mut p: DemParams) -> DemParams {
    p.beam.strain_threshold = 1e9;
    p.beam.bending_threshold_deg = 1e12;
    p
}

/// Adds uniform random velocities in `[-v, v]³` and angular velocities in `[-w, w]³`.
pub fn kick(world: &mut DemWorld, v: f64, w: f64, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for i in 0..world.particles.len() {
        world.particles.velocity[i] += Vec3::new(
            rng.random_range(-v..=v),
            rng.random_range(-v..=v),
            rng.random_range(-v..=v),
        );
        world.particles.omega[i] += Vec3::new(
            rng.random_range(-w..=w),
            rng.random_range(-w..=w),
            rng.random_range(-w..=w),
        );
    }
}

/// Runs `f` on a pool of `n` threads.
pub fn with_threads<T: Send>(n: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .unwrap()
        .install(f)
}

/// A sample of loose spheres (no beams) of density 3000 kg/m³.
pub fn spheres(positions: &[[f64; 3]], radii: &[f64]) -> Sample {
    Sample {
        format_version: attrition::dem::solid::sample::SAMPLE_FORMAT_VERSION,
        seed: 0,
        box_sides: [1e-3; 3],
        density: 3000.0,
        positions: positions.to_vec(),
        radii: radii.to_vec(),
        beams: Vec::new(),
        outer: vec![false; positions.len()],
        broken: Vec::new(),
    }
}
