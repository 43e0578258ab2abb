//! A small deterministic stand-in for the packed sample: a jittered simple-cubic lattice with
//! beams to the nearest and next-nearest neighbours (cube edges and face diagonals, 18 per
//! interior particle, `N_b/N` → 9 in the bulk, ≈ 7.8 for a 10 × 10 × 20 block).
//!
//! Spacing `2⟨r⟩` (neighbours touch), radii uniform in `⟨r⟩(1 ± spread/2)`, each centre moved
//! by a uniform jitter of `± jitter · spacing` per axis; beams join pairs closer than
//! `1.5 × spacing`. Solid fraction `π/6 ≈ 0.52` (the paper's random packing: 0.65). Used by
//! tests, benches and the compression test until the random packing
//! ([`crate::dem::solid::sample`]'s producer) is available; its elastic constants are those of a cubic
//! lattice, not of an isotropic random solid.

use crate::dem::solid::sample::{Sample, SAMPLE_FORMAT_VERSION};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Geometry of a lattice sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatticeParams {
    /// Particles along x, y, z.
    pub counts: [usize; 3],
    /// Mean radius `⟨r⟩` \[m\]. Default 2.5e-4.
    pub radius: f64,
    /// Relative width of the radius distribution (`Δd/⟨d⟩`). Default 0.05.
    pub spread: f64,
    /// Jitter of the centres as a fraction of the spacing. Default 0.02.
    pub jitter: f64,
    /// Density \[kg/m³\]. Default 3000.
    pub density: f64,
    /// Seed of radii and jitter.
    pub seed: u64,
}

impl LatticeParams {
    /// A block of `nx × ny × nz` particles with the paper's particle size and density.
    pub fn new(nx: usize, ny: usize, nz: usize, seed: u64) -> Self {
        Self {
            counts: [nx, ny, nz],
            radius: crate::paper::table1::MEAN_DIAMETER / 2.0,
            spread: crate::paper::table1::DIAMETER_SPREAD,
            jitter: 0.02,
            density: crate::paper::table1::DENSITY,
            seed,
        }
    }
}

/// Builds the lattice sample (deterministic from `p.seed`).
pub fn lattice_sample(p: &LatticeParams) -> Sample {
    let [nx, ny, nz] = p.counts;
    let s = 2.0 * p.radius;
    let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
    let n = nx * ny * nz;
    let mut positions = Vec::with_capacity(n);
    let mut radii = Vec::with_capacity(n);
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let mut c = [
                    p.radius + s * i as f64,
                    p.radius + s * j as f64,
                    p.radius + s * k as f64,
                ];
                for v in c.iter_mut() {
                    *v += p.jitter * s * (2.0 * rng.random::<f64>() - 1.0);
                }
                positions.push(c);
                radii.push(p.radius * (1.0 + p.spread * (rng.random::<f64>() - 0.5)));
            }
        }
    }
    let idx = |i: usize, j: usize, k: usize| ((k * ny + j) * nx + i) as u32;
    let mut beams = Vec::new();
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let a = idx(i, j, k);
                for dk in -1i64..=1 {
                    for dj in -1i64..=1 {
                        for di in -1i64..=1 {
                            let m = di.abs() + dj.abs() + dk.abs();
                            if m == 0 || m == 3 {
                                continue;
                            }
                            let (ii, jj, kk) = (i as i64 + di, j as i64 + dj, k as i64 + dk);
                            if ii < 0
                                || jj < 0
                                || kk < 0
                                || ii >= nx as i64
                                || jj >= ny as i64
                                || kk >= nz as i64
                            {
                                continue;
                            }
                            let b = idx(ii as usize, jj as usize, kk as usize);
                            if a < b {
                                beams.push([a, b]);
                            }
                        }
                    }
                }
            }
        }
    }
    beams.sort_unstable();
    let sides = [nx as f64 * s, ny as f64 * s, nz as f64 * s];
    let d = 2.0 * p.radius;
    let outer = positions
        .iter()
        .map(|c| (0..3).any(|a| c[a] < d || c[a] > sides[a] - d))
        .collect();
    Sample {
        format_version: SAMPLE_FORMAT_VERSION,
        seed: p.seed,
        box_sides: sides,
        density: p.density,
        positions,
        radii,
        beams,
        outer,
        broken: Vec::new(),
    }
}
