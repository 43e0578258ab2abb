//! Random dense packing of spheres in a cuboid, bonded along Delaunay edges (docs/dem.md §1–2).
//!
//! **Why not random sequential addition.** Adding non-overlapping spheres one by one jams near
//! `φ ≈ 0.38` (the RSA limit), far below the target 0.65, which lies above random close
//! packing of monodisperse spheres (`φ_rcp ≈ 0.64`) — and the flat walls thin the packing next
//! to them, so the core must be denser still (measured: 0.671 at N = 12,000). A random packing
//! at 0.65 therefore keeps small overlaps; the protocol makes them small and even:
//!
//! 1. draw `N` diameters uniform in `⟨d⟩(1 ± spread/2)` (ChaCha8 from the seed);
//! 2. choose the box `s·(A, B, C)` so that `Σ V_i / (a0 b0 c0) = φ` exactly;
//! 3. place centres uniformly at random with every sphere inside the box;
//! 4. quench: minimise the harmonic overlap energy against the six walls by FIRE ([`fire`]) —
//!    the soft-sphere "point J" protocol (O'Hern, Silbert, Liu, Nagel, *Phys. Rev. E* 68,
//!    011306 (2003)), a soft counterpart of Lubachevsky–Stillinger growth (*J. Stat. Phys.* 60,
//!    561 (1990));
//! 5. refine: minimise again with the steeper energy `δ0² (δ/δ0)^α/α` (`α` =
//!    `overlap_exponent`, default 4), which penalises the largest overlaps and roughly halves
//!    the maximum overlap for a slightly larger mean (a step towards minimising the largest
//!    overlap, the `α → ∞` limit).
//!
//! The remaining overlaps are measured ([`measure`]) and reported as fractions of `⟨d⟩`.
//! (Slow growth stages from `φ = 0.6` were tried and gave the same overlaps at three times the
//! cost: the protocol jams at the same density.) The particles are finally renumbered along a
//! Morton (Z-order) curve of their cells, which keeps neighbours close in memory for the
//! mechanics and gives the Delaunay insertion a local order.
//!
//! Everything runs in units of `⟨d⟩` and is scaled to metres at the end. The result is
//! bitwise the same at any thread count (see [`fire`]).

pub mod beams;
pub mod cells;
pub mod fire;

use crate::dem::solid::delaunay::{Delaunay, DelaunayError};
use crate::dem::solid::measure::{packing_stats, PackingStats};
use crate::dem::solid::morton;
use crate::dem::solid::sample::{Sample, SAMPLE_FORMAT_VERSION};
use crate::error::{require_positive, InputError};
use crate::math::Vec3;
use crate::paper::table1;
use crate::shape::intact::outer_layer;
use fire::{relax, FireParams};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Largest solid fraction accepted: the densest packing of equal spheres, `π/√18 ≈ 0.7405`,
/// rounded down.
pub const MAX_SOLID_FRACTION: f64 = 0.74;

/// Parameters of a packed and bonded sample (the `dem pack` flags).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PackParams {
    /// Number of spheres `N`. Default 12,000 (the paper's mean sample); 4 ≤ N ≤ 10,000,000.
    pub particles: usize,
    /// Seed of the ChaCha8 stream that draws the diameters and the initial positions. Default 1.
    pub seed: u64,
    /// Relative box sides `A, B, C` along x, y, z, `A ≥ B ≥ C > 0`; the box is scaled to the
    /// solid fraction. Default `[1.4, 1.2, 1.0]` (paper, Table 1).
    pub sides: [f64; 3],
    /// Target solid fraction `φ = Σ V_i / V_box`, `0 < φ ≤ 0.74`. Default 0.65 (paper).
    pub solid_fraction: f64,
    /// Mean diameter `⟨d⟩` \[m\], > 0. Default 0.5e-3 (paper).
    pub mean_diameter: f64,
    /// Relative width of the uniform diameter distribution: `d ∈ ⟨d⟩(1 ± spread/2)`,
    /// `0 ≤ spread < 1`. Default 0.05 (paper).
    pub spread: f64,
    /// Particle density \[kg/m³\], > 0. Default 3000 (paper).
    pub density: f64,
    /// Delaunay edges longer than `beam_cutoff · (r_i + r_j)` are not bonded (slivers along the surface),
    /// `≥ 1`. Default 2 (as the peers, reference/peers.md).
    pub beam_cutoff: f64,
    /// Also bond every pair that is not a Delaunay edge but whose centres lie within
    /// `extra_beam_reach · (r_i + r_j)`: a denser beam network (the paper has 8.75 beams per
    /// particle, the Delaunay graph of our packings ≈ 6.9 at most). Default 0: none (the
    /// Delaunay beams only); else `1 ≤ extra_beam_reach ≤ beam_cutoff`.
    pub extra_beam_reach: f64,
    /// Exponent `α` of the overlap energy of the refinement stage, `2 ≤ α ≤ 6`
    /// (see [`fire`]); 2 keeps the harmonic quench. Default 4: it halves the largest overlap
    /// for a slightly larger mean overlap (validation/dem/sample/RESULTS.md).
    pub overlap_exponent: f64,
}

impl Default for PackParams {
    fn default() -> Self {
        Self {
            particles: 12_000,
            seed: crate::DEFAULT_SEED,
            sides: [1.4, 1.2, 1.0],
            solid_fraction: table1::SOLID_FRACTION,
            mean_diameter: table1::MEAN_DIAMETER,
            spread: table1::DIAMETER_SPREAD,
            density: table1::DENSITY,
            beam_cutoff: 2.0,
            extra_beam_reach: 0.0,
            overlap_exponent: 4.0,
        }
    }
}

/// The body sizes every command accepts, in spheres (`--particles`, [`PackParams::particles`]).
pub const PARTICLES: std::ops::RangeInclusive<i64> = 4..=10_000_000;

/// The one check of a body size `n` (spheres) given as `--particles`: `n` as a count, or the
/// error that names the flag, the value and [`PARTICLES`].
pub fn check_particles(n: i64) -> Result<usize, InputError> {
    if PARTICLES.contains(&n) {
        Ok(n as usize)
    } else {
        Err(particles_error(n))
    }
}

fn particles_error(n: impl std::fmt::Display) -> InputError {
    InputError::new(
        "--particles",
        n,
        format!(
            "must be an integer from {} to {}",
            PARTICLES.start(),
            PARTICLES.end()
        ),
    )
}

impl PackParams {
    /// Checks every field; the error names the flag, the value and what is allowed.
    pub fn validate(&self) -> Result<(), InputError> {
        if !i64::try_from(self.particles).is_ok_and(|n| PARTICLES.contains(&n)) {
            return Err(particles_error(self.particles));
        }
        let s = self.sides;
        let text = format!("{},{},{}", s[0], s[1], s[2]);
        if s.iter().any(|v| !v.is_finite() || *v <= 0.0) {
            return Err(InputError::new(
                "--sides",
                text,
                "every side must be a finite number > 0",
            ));
        }
        if !(s[0] >= s[1] && s[1] >= s[2]) {
            return Err(InputError::new(
                "--sides",
                text,
                "must be sorted a0 >= b0 >= c0 (x is the longest axis, z the shortest)",
            ));
        }
        let phi = self.solid_fraction;
        if !(phi.is_finite() && phi > 0.0 && phi <= MAX_SOLID_FRACTION) {
            return Err(InputError::new(
                "--solid-fraction",
                phi,
                format!(
                    "must lie in (0, {MAX_SOLID_FRACTION}] (densest sphere packing π/√18 ≈ 0.7405)"
                ),
            ));
        }
        require_positive("--mean-diameter", self.mean_diameter)?;
        if !(self.spread.is_finite() && (0.0..1.0).contains(&self.spread)) {
            return Err(InputError::new(
                "--spread",
                self.spread,
                "must lie in [0, 1) (diameters uniform in <d>(1 ± spread/2))",
            ));
        }
        require_positive("--density", self.density)?;
        if !(self.beam_cutoff.is_finite() && self.beam_cutoff >= 1.0) {
            return Err(InputError::new(
                "--beam-cutoff",
                self.beam_cutoff,
                "must be a finite number >= 1 (in units of r_i + r_j)",
            ));
        }
        let x = self.extra_beam_reach;
        if !(x == 0.0 || (x.is_finite() && x >= 1.0 && x <= self.beam_cutoff)) {
            return Err(InputError::new(
                "--extra-beam-reach",
                x,
                format!(
                    "must be 0 (Delaunay beams only) or lie in [1, --beam-cutoff = {}] (in units of r_i + r_j)",
                    self.beam_cutoff
                ),
            ));
        }
        let e = self.overlap_exponent;
        if !(e.is_finite() && (2.0..=6.0).contains(&e)) {
            return Err(InputError::new(
                "--overlap-exponent",
                e,
                "must lie in [2, 6] (2 = harmonic)",
            ));
        }
        Ok(())
    }
}

/// Why a sample could not be made.
#[derive(Debug, Error)]
pub enum PackError {
    /// A parameter is out of range.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The tetrahedralisation failed (degenerate centres).
    #[error(transparent)]
    Delaunay(#[from] DelaunayError),
}

/// Diagnostics of a packing run.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PackInfo {
    /// FIRE steps over all stages.
    pub fire_steps: usize,
    /// Largest net force left by the final minimisation (units of stiffness × ⟨d⟩).
    pub final_max_force: f64,
    /// Whether every stage reached its force tolerance.
    pub converged: bool,
    /// Contact and volume statistics of the final packing.
    pub stats: PackingStats,
}

/// Packed spheres, in metres, before bonding.
#[derive(Debug, Clone, PartialEq)]
pub struct Packing {
    /// Box sides `[a0, b0, c0]` \[m\].
    pub box_sides: [f64; 3],
    /// Centres \[m\], in Morton order.
    pub positions: Vec<[f64; 3]>,
    /// Radii \[m\].
    pub radii: Vec<f64>,
    /// How it went.
    pub info: PackInfo,
}

/// Box sides (units of the lengths in `diameters`) holding `diameters` at solid fraction `phi`.
pub fn box_for(diameters: &[f64], sides: [f64; 3], phi: f64) -> [f64; 3] {
    let vs: f64 = diameters
        .iter()
        .map(|d| std::f64::consts::PI / 6.0 * d * d * d)
        .sum();
    let s = (vs / phi / (sides[0] * sides[1] * sides[2])).cbrt();
    [s * sides[0], s * sides[1], s * sides[2]]
}

/// The Morton order of the cells (of one mean diameter) holding `x`: indices sorted by the key
/// of their cell, 10 bits per axis, ties by index.
fn morton_order(x: &[Vec3], box_sides: [f64; 3]) -> Vec<usize> {
    let cells = crate::dem::solid::cells::CellList::build(x, box_sides, 1.0);
    let keys: Vec<u64> = x
        .iter()
        .map(|p| morton::interleave(cells.coords(p).map(|c| c as u64), 10))
        .collect();
    morton::order(&keys)
}

/// Packs `params.particles` spheres (see the module docs).
pub fn pack(params: &PackParams) -> Result<Packing, PackError> {
    params.validate()?;
    let n = params.particles;
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let diam: Vec<f64> = (0..n)
        .map(|_| 1.0 + params.spread * (rng.random::<f64>() - 0.5))
        .collect();
    let mut radii: Vec<f64> = diam.iter().map(|d| 0.5 * d).collect();
    let box_sides = box_for(&diam, params.sides, params.solid_fraction);
    let mut x: Vec<Vec3> = radii
        .iter()
        .map(|&r| {
            let mut p = Vec3::zeros();
            for k in 0..3 {
                let room = (box_sides[k] - 2.0 * r).max(0.0);
                p[k] = r + room * rng.random::<f64>();
            }
            p
        })
        .collect();
    // Spatial (Morton) order before relaxing: neighbours close in memory, far fewer cache
    // misses in the force loop. Only the numbering changes.
    {
        let order = morton_order(&x, box_sides);
        x = order.iter().map(|&i| x[i]).collect();
        radii = order.iter().map(|&i| radii[i]).collect();
    }

    let mut info = PackInfo {
        converged: true,
        ..Default::default()
    };
    // 1. Harmonic quench from the random start.
    // Step caps measured at N = 5,000 (RESULTS.md): 0.4 for the quench and 0.8 for the
    // refinement (whose stiffness at the mean overlap is below 1) need half the steps of 0.2
    // and leave the same overlaps; FIRE backs off by itself where a step is too long.
    let quench = FireParams {
        dt_max: 0.4,
        force_tol: 1e-3,
        max_steps: 40_000,
        ..FireParams::default()
    };
    let fi = relax(&mut x, &radii, box_sides, &quench);
    info.fire_steps += fi.steps;
    info.converged &= fi.converged;
    // 2. Even the overlaps out with the steeper law. δ0 is the larger of the mean overlap and
    //    the largest wall penetration after the quench; the tolerance 3e-3 δ0 was chosen at
    //    N = 12,000: 415 steps and a max overlap of 2.38 % of <d>, where 1e-3 δ0 took 4,203
    //    steps for 2.26 % (RESULTS.md).
    let st = packing_stats(&x, &radii, box_sides, 1.0);
    let delta0 = st.overlap_mean.max(st.wall_penetration_max).max(1e-6);
    let even = FireParams {
        dt_max: 0.8,
        exponent: params.overlap_exponent,
        overlap_scale: delta0,
        force_tol: 3e-3 * delta0,
        max_steps: 40_000,
        ..FireParams::default()
    };
    let fi = relax(&mut x, &radii, box_sides, &even);
    info.fire_steps += fi.steps;
    info.final_max_force = fi.max_force;
    info.converged &= fi.converged;

    // Morton order of the final cells (cells of one mean diameter).
    let order = morton_order(&x, box_sides);

    let d = params.mean_diameter;
    let positions: Vec<[f64; 3]> = order
        .iter()
        .map(|&i| [x[i][0] * d, x[i][1] * d, x[i][2] * d])
        .collect();
    let radii_m: Vec<f64> = order.iter().map(|&i| radii[i] * d).collect();
    let box_m = [box_sides[0] * d, box_sides[1] * d, box_sides[2] * d];
    let xs: Vec<Vec3> = positions.iter().map(|p| Vec3::from(*p)).collect();
    info.stats = packing_stats(&xs, &radii_m, box_m, d);
    Ok(Packing {
        box_sides: box_m,
        positions,
        radii: radii_m,
        info,
    })
}

/// Report of a finished sample (the content of `sample_summary.json` beside the sample).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampleReport {
    /// Packing diagnostics.
    pub pack: PackInfo,
    /// Bonding statistics.
    pub beams: beams::BeamStats,
    /// Wall time of the packing \[s\].
    pub pack_seconds: f64,
    /// Wall time of the Delaunay tetrahedralisation and beam selection \[s\].
    pub delaunay_seconds: f64,
}

/// Packs, tetrahedralises and bonds: the complete [`Sample`] and its report.
pub fn pack_sample(params: &PackParams) -> Result<(Sample, SampleReport), PackError> {
    let t0 = std::time::Instant::now();
    let packing = pack(params)?;
    let pack_seconds = t0.elapsed().as_secs_f64();
    let t1 = std::time::Instant::now();
    let pts: Vec<Vec3> = packing.positions.iter().map(|p| Vec3::from(*p)).collect();
    let del = Delaunay::new(&pts)?;
    let b = packing.box_sides;
    let hi = Vec3::new(b[0], b[1], b[2]);
    let interior = outer_layer(&pts, Vec3::zeros(), hi, 2.0 * params.mean_diameter)
        .into_iter()
        .map(|o| !o)
        .collect::<Vec<_>>();
    let (mut beam_list, mut stats) =
        beams::select_beams(&del, &pts, &packing.radii, params.beam_cutoff, &interior);
    if params.extra_beam_reach > 0.0 {
        beam_list = beams::add_near_pairs(
            beam_list,
            &mut stats,
            &pts,
            &packing.radii,
            packing.box_sides,
            params.extra_beam_reach,
            &interior,
        );
    }
    let delaunay_seconds = t1.elapsed().as_secs_f64();
    let outer = outer_layer(&pts, Vec3::zeros(), hi, params.mean_diameter);
    let sample = Sample {
        format_version: SAMPLE_FORMAT_VERSION,
        seed: params.seed,
        box_sides: packing.box_sides,
        density: params.density,
        positions: packing.positions,
        radii: packing.radii,
        beams: beam_list,
        outer,
        broken: Vec::new(),
    };
    Ok((
        sample,
        SampleReport {
            pack: packing.info,
            beams: stats,
            pack_seconds,
            delaunay_seconds,
        },
    ))
}
