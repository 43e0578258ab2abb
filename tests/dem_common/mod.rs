//! Shared helpers of the DEM mechanics tests: packed and lattice samples, random kicks, thread pools.
//! Include with `mod dem_common;`.
#![allow(dead_code)]

use attrition::dem::dynamics::world::DemWorld;
use attrition::dem::params::DemParams;
use attrition::dem::solid::lattice::{lattice_sample, LatticeParams};
use attrition::dem::solid::pack::{pack_sample, PackParams};
use attrition::dem::solid::sample::Sample;
use attrition::math::{Quat, Vec3};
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

/// Radius of the two spheres of [`held_pair_breaks`] \[m\].
pub const PAIR_R: f64 = 2.5e-4;

/// Two held (driven, at rest) spheres of radius [`PAIR_R`] bonded at rest length `2R`, sphere
/// 1 moved to strain `eps` and turned by `theta` about z (so `Θ_j = theta`, `Θ_i = 0`), one
/// step of `1e-9` s under `params`: whether the beam broke (checked against the world's own
/// record, and the held sphere checked unmoved, so the configuration is exact).
pub fn held_pair_breaks(eps: f64, theta: f64, mut params: DemParams) -> bool {
    let r = PAIR_R;
    let mut s = spheres(&[[0.0, 0.0, 1e-3], [2.0 * r, 0.0, 1e-3]], &[r, r]);
    s.beams = vec![[0, 1]];
    params.time.dt = Some(1e-9);
    let mut w = DemWorld::from_sample(&s, &params).unwrap();
    w.particles.driven = vec![true, true];
    w.particles.position[1] = Vec3::new(2.0 * r * (1.0 + eps), 0.0, 1e-3);
    w.particles.orientation[1] = Quat::from_scaled_axis(Vec3::z() * theta);
    w.refresh();
    let info = w.step();
    assert_eq!(w.particles.position[1].x, 2.0 * r * (1.0 + eps));
    let broke = info.newly_broken.len() == 1;
    assert_eq!(broke, w.bonds.broken[0]);
    broke
}

/// The determinism scene: the 14 × 12 × 12 block of seed 4, 5 µm above the wall, falling at
/// 160 m/s with a random kick (0.5 m/s, seed 9), after 300 steps under `params`.
pub fn falling_block(params: &DemParams) -> DemWorld {
    let mut s = block(14, 12, 12, 4);
    for p in s.positions.iter_mut() {
        p[2] += 5e-6;
    }
    let mut w = DemWorld::from_sample(&s, params).unwrap();
    for v in w.particles.velocity.iter_mut() {
        *v = Vec3::new(0.0, 0.0, -160.0);
    }
    kick(&mut w, 0.5, 0.0, 9);
    w.run(300);
    w
}

/// The bits of every particle's position, velocity, spin and orientation.
pub fn state_bits(w: &DemWorld) -> Vec<u64> {
    let p = &w.particles;
    let mut bits = Vec::new();
    for i in 0..p.len() {
        for v in [p.position[i], p.velocity[i], p.omega[i]] {
            bits.extend(v.iter().map(|x| x.to_bits()));
        }
        bits.extend(p.orientation[i].coords.iter().map(|x| x.to_bits()));
    }
    bits
}
