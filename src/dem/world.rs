//! The DEM world: particles, beams, contacts and the wall, advanced by one velocity-Verlet
//! step at a time (DESIGN.md §4.3–4.5).
//!
//! One [`DemWorld::step`]:
//! 1. [`verlet::half_kick_drift`] (kick, drift, rotate);
//! 2. rebuild the neighbour list if some particle moved more than half the skin;
//! 3. forces: every beam ([`super::beam_law::beam_forces_chunk`], 8 beams per SIMD chunk,
//!    which also returns the load ratios; broken beams are masked lanes), every candidate
//!    pair without an intact beam ([`super::hertz::hertz_sphere_sphere`], overlap from
//!    `min(r_i + r_j, l0)` for a formerly bonded pair), the wall `z = 0`
//!    ([`super::hertz::hertz_sphere_wall`]);
//! 4. [`verlet::half_kick`];
//! 5. breaking at `t_n`: every intact beam whose ratio at step 3 reached 1 is marked broken
//!    ([`BondSet::break_bond`]) and the forces are summed again without it. Its force acted in
//!    the half-kick that ends at `t_n` and not in the one that starts there, so the energy
//!    account `kinetic + elastic + energy held by the beams when they broke` closes to
//!    Verlet's O(dt²) bound (tests/dem_breaking_energy.rs), not to O(dt) as when a broken
//!    beam still pulls for one more half-kick (or is dropped one half-kick early).
//!
//! Data layout (validation/dem/RESULTS.md §4): particles get a Morton (Z-order) rank at
//! build; the beams' static data (body-frame direction, `l0`, stiffnesses) is kept in chunks
//! of 8 lanes sorted by the ranks of their ends, built once; each particle's position and
//! quaternion are one 64-byte [`Frame`], copied into rank order before the beam law reads
//! them; the law writes one record `(F_j, T_i, T_j)` per beam, contiguously; the beam sum of
//! each particle is formed in rank order (its records lie close together) and read once by
//! the per-particle loop.
//!
//! Determinism: each beam and each pair has its own record / slot; each particle sums its own
//! ones in a fixed order (its beams sorted by the other particle, its pairs in list order,
//! then the wall). No atomics and no thread-dependent reduction: the same input gives the
//! same bytes on any number of threads.

use super::beam_law::{
    beam_energy, beam_forces_chunk, beam_forces_with, beam_strain, BeamChunk, BeamEnd, BeamLoad,
    BeamMaterial, BeamRest, BeamStiffness, BeamStrain, ChunkLoads, EndLanes, Lanes, LANES,
};
use super::bond::{BondId, BondSet};
use super::hertz::{
    hertz_energy, hertz_sphere_sphere, hertz_sphere_wall, Body, ContactForce, ContactMaterial,
};
use super::neighbor::{NeighborList, NO_BOND};
use super::params::DemParams;
use super::particle::{Frame, ParticleSet};
use super::sample::Sample;
use super::timestep::{critical_dt, CriticalDtError, CriticalDtInfo, CriticalDtParams};
use super::verlet;
use crate::error::InputError;
use crate::math::{Quat, Vec3};
use rayon::prelude::*;
use std::time::Instant;
use thiserror::Error;

/// Why a world could not be built.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DemError {
    /// A parameter or the sample is out of range.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The requested step is above the critical step of the sample.
    #[error(
        "invalid time.dt = {requested:e} s: above the critical step {critical:e} s of this \
         sample (2/sqrt(lambda_max) of M^-1 K of its beam network); use time.dt <= {critical:e} s, \
         or leave it out to get time.dt_fraction x the critical step"
    )]
    TimeStepAboveCritical {
        /// The requested step \[s\].
        requested: f64,
        /// The estimated critical step \[s\].
        critical: f64,
    },
    /// No estimate of the critical step.
    #[error(transparent)]
    CriticalDt(#[from] CriticalDtError),
}

/// Diagnostics of one step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepInfo {
    /// Steps done so far.
    pub step: u64,
    /// Simulated time \[s\].
    pub time: f64,
    /// Beams that broke in this step.
    pub newly_broken: Vec<BondId>,
    /// Broken beams in total.
    pub broken_total: usize,
    /// Active particle–particle Hertz contacts.
    pub contacts: usize,
    /// Particles touching the wall.
    pub wall_contacts: usize,
    /// Whether the neighbour list was rebuilt.
    pub rebuilt: bool,
    /// Largest load ratio of an intact beam (before breaking).
    pub max_load_ratio: f64,
}

/// Energies of the current state \[J\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Energies {
    /// `Σ ½ m v²`.
    pub kinetic_translational: f64,
    /// `Σ ½ I ω²`.
    pub kinetic_rotational: f64,
    /// Elastic energy of the intact beams.
    pub beam: f64,
    /// Hertz energy of particle–particle contacts.
    pub contact: f64,
    /// Hertz energy of wall contacts.
    pub wall: f64,
}

impl Energies {
    /// Sum of all terms.
    pub fn total(&self) -> f64 {
        self.kinetic_translational + self.kinetic_rotational + self.beam + self.contact + self.wall
    }
}

/// Wall-clock time spent in each part of [`DemWorld::step`] since the world was made
/// (timing sections, for "where the time goes") \[s\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepTimings {
    /// Both Verlet halves.
    pub integrate: f64,
    /// Neighbour-list check and rebuilds.
    pub neighbors: f64,
    /// Beam law over all beams.
    pub beams: f64,
    /// Hertz pairs.
    pub pairs: f64,
    /// Per-particle gather of beam and pair forces, plus the wall.
    pub gather: f64,
    /// Breaking bookkeeping.
    pub breaking: f64,
}

/// Energy removed by the dissipative forces, split by mechanism \[J\]
/// ([`DemWorld::dissipated`]).
///
/// Measured, not a residual: the work the dissipative forces do on the discrete trajectory.
/// Those forces are the normal damping `(f_n − f_e) n` and the friction `f_t` (with its
/// torques) of every particle–particle and wall contact ([`super::hertz`]), and the axial beam
/// damping `−c (n · Δv) n` if `beam.damping_ratio > 0`. The forces of step `n+1` are evaluated
/// after the drift, at `x_{n+1}` with the half-step velocities `v_{n+1/2}` of velocity Verlet,
/// and act in two half-kicks, `v_{n+1/2} → v_{n+1}` (this step) and `v_{n+1} → v_{n+3/2}`
/// (the next). Within a kick the force is constant and its power `P(v) = F_d · v` (torques:
/// `T_d · ω`) is linear in the velocity, so the work of a kick is exactly `h P(v̄)` with the
/// mean velocity `v̄ = v_{after} ∓ (h/2) a` (`h = dt/2`, `a = F/m`, `α = T/I` the kick's total
/// acceleration). [`DemWorld::step`] adds the second half-kick of the previous forces before
/// its first half-kick and the first half-kick of the new forces after its second one: at
/// every full step `dissipated()` is the exact kinetic-energy change the dissipative forces
/// caused, so the energy balance `E_0 − E − W` is the Verlet error of the conservative forces
/// alone (O(dt²), measured in `tests/dem_impact_balance.rs`).
///
/// The simpler quadrature "instantaneous rate `D(x_{n+1}, v_{n+1/2})` × dt per force
/// evaluation" (the rates of [`super::hertz::ContactForce`]) samples the rate half a step off
/// and is only first order: on 300-sphere impacts at 5 m/s it left a balance error of
/// 2.9e-5 / 1.5e-5 / 7.4e-6 of `E_0` at dt = 0.5 / 0.25 / 0.125 `dt_crit` (0.03 % of the
/// dissipated energy at the default step).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Dissipation {
    /// Normal damping of Hertz contacts (particle–particle and wall).
    pub normal: f64,
    /// Friction (tangential force) of Hertz contacts (particle–particle and wall).
    pub friction: f64,
    /// Axial damping of the intact beams (0 unless `beam.damping_ratio > 0`).
    pub beam_damping: f64,
}

impl Dissipation {
    /// Sum of the three terms.
    pub fn total(&self) -> f64 {
        self.normal + self.friction + self.beam_damping
    }
}

impl std::ops::AddAssign for Dissipation {
    fn add_assign(&mut self, o: Self) {
        self.normal += o.normal;
        self.friction += o.friction;
        self.beam_damping += o.beam_damping;
    }
}

/// Terms of a fixed-size chunk are summed in index order, chunk sums in chunk order: the same
/// bytes on any number of threads.
const SUM_CHUNK: usize = 4096;

#[derive(Debug, Clone, Copy, Default)]
struct PairOut {
    force: Vec3,
    torque_i: Vec3,
    torque_j: Vec3,
    /// Dissipative parts of `force`: normal damping and friction (torques: all friction).
    damping: Vec3,
    friction: Vec3,
}

/// Dissipative force of one wall contact (see [`PairOut`]).
#[derive(Debug, Clone, Copy)]
struct WallOut {
    particle: u32,
    damping: Vec3,
    friction: Vec3,
    torque: Vec3,
}

/// Everything the mechanics owns (rapier's `PhysicsWorld`: pub sets plus `step()`).
#[derive(Debug, Clone)]
pub struct DemWorld {
    /// Resolved parameters.
    pub params: DemParams,
    /// The spheres.
    pub particles: ParticleSet,
    /// The beams.
    pub bonds: BondSet,
    /// Candidate contact pairs.
    pub neighbors: NeighborList,
    /// Steps done.
    pub step: u64,
    /// Simulated time \[s\].
    pub time: f64,
    dt: f64,
    critical: Option<CriticalDtInfo>,
    beam_mat: BeamMaterial,
    pp: ContactMaterial,
    pw: ContactMaterial,
    beam_k: Vec<BeamStiffness>,
    /// The beams in chunks of [`LANES`], in Morton order of their ends (static data).
    chunks: Vec<BeamChunk>,
    /// Which beams and particles (ranks) each chunk's lanes are.
    chunk_map: Vec<ChunkMap>,
    /// Load ratios at the last evaluation, per chunk lane.
    ratios: Vec<Lanes>,
    /// Chunk lane (`chunk · LANES + lane`) of each beam.
    beam_lane: Vec<u32>,
    /// Loads `(F_j, T_i, T_j)` of every beam, per chunk lane (written contiguously).
    records: Vec<[f64; 9]>,
    /// Morton rank of each particle, and the particles in rank order.
    rank: Vec<u32>,
    by_rank: Vec<u32>,
    /// The particles' frames in rank order (what the beam chunks read).
    rank_frames: Vec<Frame>,
    /// Beam force and torque on each particle, in rank order.
    beam_sum: Vec<[f64; 6]>,
    /// Per rank (CSR: offsets, entries): the records of the particle's beams in the order of
    /// [`BondSet::links`], as `record · 2 + (1 if the particle is the beam's j end)`.
    sum_offsets: Vec<u32>,
    sum_links: Vec<u32>,
    /// Whether every beam has `rel0 = 1` and `d_i = d_j` (what the chunk law assumes).
    uniform_rest: bool,
    /// Broken beams counted when the chunk masks were last synchronised with `bonds`.
    masked_broken: usize,
    /// Candidate pairs that can interact by Hertz (no intact beam), as pair ids.
    active: Vec<u32>,
    /// Their forces, one slot per entry of `active`.
    active_out: Vec<PairOut>,
    /// Per-particle CSR over `active` slots: offsets and (slot, particle is j).
    active_offsets: Vec<u32>,
    active_links: Vec<(u32, bool)>,
    /// (neighbour builds, broken beams) when `active` was made.
    active_key: (u64, usize),
    contacts: usize,
    wall_contacts: usize,
    max_ratio: f64,
    /// Dissipative forces of the wall contacts at the last force evaluation.
    wall_out: Vec<WallOut>,
    /// Axial damping force on `j` of every beam at the last force evaluation (if damped).
    beam_damp: Vec<Vec3>,
    /// Energy dissipated by the steps so far \[J\].
    dissipated: Dissipation,
    /// Time spent per part of the step.
    pub timings: StepTimings,
}

const MIN_LEN: usize = 1024;

/// Chunks of the beam law per parallel task.
const GROUP: usize = 8;

/// Beams and particles of one chunk's lanes.
#[derive(Debug, Clone, Copy, Default)]
struct ChunkMap {
    /// Beam ids.
    beam: [u32; LANES],
    /// Morton ranks of particles `i` and `j` (indices into the rank-ordered frames).
    pi: [u32; LANES],
    pj: [u32; LANES],
}

/// Rank of every point along a Morton (Z-order) curve through their bounding box, 21 bits per
/// axis (ties by index).
fn morton_ranks(x: &[Vec3]) -> Vec<u32> {
    let (mut lo, mut hi) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
    for p in x {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let scale = (hi - lo).map(|e| if e > 0.0 { 2_097_151.0 / e } else { 0.0 });
    let spread = |v: u64| {
        let mut v = v & 0x1f_ffff;
        v = (v | v << 32) & 0x1f00000000ffff;
        v = (v | v << 16) & 0x1f0000ff0000ff;
        v = (v | v << 8) & 0x100f00f00f00f00f;
        v = (v | v << 4) & 0x10c30c30c30c30c3;
        (v | v << 2) & 0x1249249249249249
    };
    let code: Vec<u64> = x
        .iter()
        .map(|p| {
            let q = (p - lo).component_mul(&scale);
            spread(q.x as u64) | spread(q.y as u64) << 1 | spread(q.z as u64) << 2
        })
        .collect();
    let mut order: Vec<u32> = (0..x.len() as u32).collect();
    order.sort_unstable_by_key(|&i| (code[i as usize], i));
    let mut rank = vec![0u32; x.len()];
    for (r, &i) in order.iter().enumerate() {
        rank[i as usize] = r as u32;
    }
    rank
}

/// Whether the SIMD beam chunks can use AVX2, and AVX-512F, on this CPU (checked once).
fn simd_available() -> (bool, bool) {
    #[cfg(target_arch = "x86_64")]
    {
        static FEATURES: std::sync::OnceLock<(bool, bool)> = std::sync::OnceLock::new();
        *FEATURES.get_or_init(|| {
            let avx2 = std::arch::is_x86_feature_detected!("avx2");
            let avx512 = avx2 && std::arch::is_x86_feature_detected!("avx512f");
            (avx2, avx512)
        })
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        (false, false)
    }
}

/// The frames of [`LANES`] particles, transposed into lanes by 4 × 4 transposes of 256-bit
/// rows (`x y z w` and `q_x q_y q_z 0`), stored as whole 256-bit vectors.
///
/// # Safety
/// AVX2 available; every index < `frames.len()`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn load_ends_avx2(frames: &[Frame], idx: &[u32; LANES], e: &mut EndLanes) {
    use std::arch::x86_64::*;
    debug_assert!(idx.iter().all(|&i| (i as usize) < frames.len()));
    let base = frames.as_ptr() as *const f64;
    for g in 0..LANES / 4 {
        let row = |k: usize, h: usize| _mm256_load_pd(base.add(idx[4 * g + k] as usize * 8 + h));
        for h in [0, 4] {
            let (r0, r1, r2, r3) = (row(0, h), row(1, h), row(2, h), row(3, h));
            let a = _mm256_unpacklo_pd(r0, r1);
            let b = _mm256_unpackhi_pd(r0, r1);
            let c = _mm256_unpacklo_pd(r2, r3);
            let d = _mm256_unpackhi_pd(r2, r3);
            let cols = [
                _mm256_permute2f128_pd(a, c, 0x20),
                _mm256_permute2f128_pd(b, d, 0x20),
                _mm256_permute2f128_pd(a, c, 0x31),
            ];
            let last = _mm256_permute2f128_pd(b, d, 0x31);
            let dst: [*mut f64; 4] = if h == 0 {
                [
                    e.x[0].as_mut_ptr(),
                    e.x[1].as_mut_ptr(),
                    e.x[2].as_mut_ptr(),
                    e.q[0].as_mut_ptr(),
                ]
            } else {
                [
                    e.q[1].as_mut_ptr(),
                    e.q[2].as_mut_ptr(),
                    e.q[3].as_mut_ptr(),
                    std::ptr::null_mut(),
                ]
            };
            for (v, p) in cols.iter().zip(dst) {
                _mm256_store_pd(p.add(4 * g), *v);
            }
            if h == 0 {
                _mm256_store_pd(dst[3].add(4 * g), last);
            }
        }
    }
}

/// Portable version of [`load_ends_avx2`].
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn load_ends(frames: &[Frame], idx: &[u32; LANES]) -> EndLanes {
    let mut e = EndLanes::default();
    for (k, &i) in idx.iter().enumerate() {
        let f = &frames[i as usize].0;
        for a in 0..3 {
            e.x[a][k] = f[a];
        }
        for a in 0..4 {
            e.q[a][k] = f[3 + a];
        }
    }
    e
}

/// Writes one chunk's results: load records and ratios; live lanes without the series
/// (`ok` false) by the scalar law. Returns the largest ratio.
#[inline(always)]
fn finish(
    out: &ChunkLoads,
    m: &ChunkMap,
    ratio: &mut Lanes,
    rec: &mut [[f64; 9]],
    scalar: &impl Fn(usize) -> BeamLoad,
) -> f64 {
    let mut r_max = 0.0f64;
    for (k, rec) in rec.iter_mut().enumerate() {
        let r = if out.ok[k] {
            let v = |x: &[Lanes; 3]| [x[0][k], x[1][k], x[2][k]];
            let (f, ti, tj) = (v(&out.force_j), v(&out.torque_i), v(&out.torque_j));
            *rec = [f[0], f[1], f[2], ti[0], ti[1], ti[2], tj[0], tj[1], tj[2]];
            out.ratio[k]
        } else {
            let o = scalar(m.beam[k] as usize);
            let (f, ti, tj) = (o.force_j, o.torque_i, o.torque_j);
            *rec = [f.x, f.y, f.z, ti.x, ti.y, ti.z, tj.x, tj.y, tj.z];
            o.ratio
        };
        ratio[k] = r;
        r_max = r_max.max(r);
    }
    r_max
}

/// The chunk law compiled for AVX2, kept out of line: its inputs and outputs pass through
/// memory as whole 256-bit lanes, which lets LLVM's SLP vectoriser see them as vectors.
///
/// # Safety
/// AVX2 available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
unsafe fn chunk_avx2(
    c: &BeamChunk,
    ei: &EndLanes,
    ej: &EndLanes,
    mat: &BeamMaterial,
) -> ChunkLoads {
    beam_forces_chunk(c, ei, ej, mat)
}

/// [`chunk_avx2`] compiled for AVX-512 (one register per quantity).
///
/// # Safety
/// AVX-512F available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline(never)]
unsafe fn chunk_avx512(
    c: &BeamChunk,
    ei: &EndLanes,
    ej: &EndLanes,
    mat: &BeamMaterial,
) -> ChunkLoads {
    beam_forces_chunk(c, ei, ej, mat)
}

/// One group of chunks with the SIMD law compiled for AVX2 (no FMA: no `mul_add` is written,
/// and Rust does not contract, so lanes round like the portable code).
///
/// # Safety
/// AVX2 (and AVX-512F if `avx512`) available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn beams_avx2(
    c: &[BeamChunk],
    m: &[ChunkMap],
    r: &mut [Lanes],
    frames: &[Frame],
    mat: &BeamMaterial,
    rec: &mut [[f64; 9]],
    scalar: &impl Fn(usize) -> BeamLoad,
    avx512: bool,
) -> f64 {
    let mut r_max = 0.0f64;
    let (mut ei, mut ej) = (EndLanes::default(), EndLanes::default());
    for (((c, m), r), rec) in c.iter().zip(m).zip(r.iter_mut()).zip(rec.chunks_mut(LANES)) {
        load_ends_avx2(frames, &m.pi, &mut ei);
        load_ends_avx2(frames, &m.pj, &mut ej);
        let out = if avx512 {
            chunk_avx512(c, &ei, &ej, mat)
        } else {
            chunk_avx2(c, &ei, &ej, mat)
        };
        r_max = r_max.max(finish(&out, m, r, rec, scalar));
    }
    r_max
}

/// One group of chunks without AVX2: the same chunk law (`simd`), or the scalar law for every
/// live lane (beam damping, or a rest state the chunk law does not cover).
#[allow(clippy::too_many_arguments)]
fn beams_portable(
    c: &[BeamChunk],
    m: &[ChunkMap],
    r: &mut [Lanes],
    frames: &[Frame],
    mat: &BeamMaterial,
    rec: &mut [[f64; 9]],
    scalar: &impl Fn(usize) -> BeamLoad,
    simd: bool,
) -> f64 {
    let mut r_max = 0.0f64;
    for (((c, m), r), rec) in c.iter().zip(m).zip(r.iter_mut()).zip(rec.chunks_mut(LANES)) {
        let out = if simd {
            beam_forces_chunk(c, &load_ends(frames, &m.pi), &load_ends(frames, &m.pj), mat)
        } else {
            ChunkLoads {
                ok: c.live.map(|l| l == 0),
                ..ChunkLoads::default()
            }
        };
        r_max = r_max.max(finish(&out, m, r, rec, scalar));
    }
    r_max
}

fn check_sample(s: &Sample) -> Result<(), InputError> {
    let n = s.len();
    if s.radii.len() != n || s.outer.len() != n {
        return Err(InputError::new(
            "sample.radii",
            format!("{} radii, {} outer flags", s.radii.len(), s.outer.len()),
            format!("one per particle ({n})"),
        ));
    }
    crate::error::require_positive("sample.density", s.density)?;
    for (i, (p, r)) in s.positions.iter().zip(&s.radii).enumerate() {
        if !p.iter().all(|v| v.is_finite()) {
            return Err(InputError::new(
                format!("sample.positions[{i}]"),
                format!("{p:?}"),
                "finite coordinates",
            ));
        }
        crate::error::require_positive(&format!("sample.radii[{i}]"), *r)?;
    }
    let mut prev: Option<[u32; 2]> = None;
    for (k, &[i, j]) in s.beams.iter().enumerate() {
        if i >= j || j as usize >= n || prev.is_some_and(|p| p >= [i, j]) {
            return Err(InputError::new(
                format!("sample.beams[{k}]"),
                format!("[{i}, {j}]"),
                format!("pairs i < j < {n}, sorted, without repeats"),
            ));
        }
        let d = (s.position(j as usize) - s.position(i as usize)).norm();
        if d.is_nan() || d <= 0.0 {
            return Err(InputError::new(
                format!("sample.beams[{k}]"),
                format!("[{i}, {j}] of length {d}"),
                "a beam between distinct centres",
            ));
        }
        prev = Some([i, j]);
    }
    Ok(())
}

impl DemWorld {
    /// A world at rest in the sample's configuration (which is the beams' rest state), with
    /// identity orientations. Validates the parameters and the sample, estimates the critical
    /// step and refuses `time.dt` above it.
    pub fn from_sample(sample: &Sample, params: &DemParams) -> Result<Self, DemError> {
        Self::build(sample, params, None)
    }

    /// Like [`DemWorld::from_sample`], but takes the critical-step estimate of a sample this
    /// one was cut from (e.g. the residue of an impact, made of the same particles with a
    /// subset of the beams) instead of estimating it again. Removing beams subtracts a
    /// positive semi-definite term from `K`, so `λ_max` cannot grow (Weyl): the parent's
    /// `dt_crit` is a safe bound for the residue, for the same parameters.
    pub fn from_sample_with_critical(
        sample: &Sample,
        params: &DemParams,
        critical: CriticalDtInfo,
    ) -> Result<Self, DemError> {
        Self::build(sample, params, Some(critical))
    }

    fn build(
        sample: &Sample,
        params: &DemParams,
        known: Option<CriticalDtInfo>,
    ) -> Result<Self, DemError> {
        params.validate()?;
        check_sample(sample)?;
        let pos: Vec<Vec3> = (0..sample.len()).map(|i| sample.position(i)).collect();
        let particles = ParticleSet::new(&pos, &sample.radii, sample.density);
        let bonds = BondSet::new(&sample.beams, &particles, &params.beam);
        let beam_mat = BeamMaterial::new(&params.beam);
        let critical = if known.is_some() {
            known
        } else if bonds.intact_count() > 0 {
            Some(critical_dt(
                &particles,
                &bonds,
                beam_mat,
                &CriticalDtParams::default(),
            )?)
        } else {
            None
        };
        let dt = match (params.time.dt, critical) {
            (Some(dt), Some(c)) if dt > c.dt_critical => {
                return Err(DemError::TimeStepAboveCritical {
                    requested: dt,
                    critical: c.dt_critical,
                })
            }
            (Some(dt), _) => dt,
            (None, Some(c)) => params.time.dt_fraction * c.dt_critical,
            (None, None) => return Err(CriticalDtError::NoBeams.into()),
        };
        let mut w = Self::assemble(params, particles, bonds, dt, critical);
        w.compute_forces();
        Ok(w)
    }

    /// The world of `particles` and `bonds` (their state as given) with step `dt`: builds the
    /// neighbour list, the beam stiffnesses and chunks, but evaluates no force.
    fn assemble(
        params: &DemParams,
        particles: ParticleSet,
        bonds: BondSet,
        dt: f64,
        critical: Option<CriticalDtInfo>,
    ) -> Self {
        let beam_mat = BeamMaterial::new(&params.beam);
        let mean_r = particles.radius.iter().sum::<f64>() / particles.len().max(1) as f64;
        let neighbors = NeighborList::build(
            &particles.position,
            &particles.radius,
            params.time.skin_factor * mean_r,
            &bonds,
        );
        let c = &params.contact;
        let pp = ContactMaterial {
            e_star: params.particle_effective_modulus(),
            friction: c.friction,
            damping_normal: c.damping_normal,
            damping_tangential: c.damping_tangential,
        };
        let pw = ContactMaterial {
            e_star: params.wall_effective_modulus(),
            ..pp
        };
        let nb = bonds.len();
        let mut w = Self {
            params: params.clone(),
            particles,
            bonds,
            neighbors,
            step: 0,
            time: 0.0,
            dt,
            critical,
            beam_mat,
            pp,
            pw,
            beam_k: Vec::new(),
            chunks: Vec::new(),
            chunk_map: Vec::new(),
            ratios: Vec::new(),
            beam_lane: Vec::new(),
            records: Vec::new(),
            rank: Vec::new(),
            by_rank: Vec::new(),
            rank_frames: Vec::new(),
            beam_sum: Vec::new(),
            sum_offsets: Vec::new(),
            sum_links: Vec::new(),
            uniform_rest: false,
            masked_broken: 0,
            active: Vec::new(),
            active_out: Vec::new(),
            active_offsets: Vec::new(),
            active_links: Vec::new(),
            active_key: (u64::MAX, usize::MAX),
            contacts: 0,
            wall_contacts: 0,
            max_ratio: 0.0,
            wall_out: Vec::new(),
            beam_damp: Vec::new(),
            dissipated: Dissipation::default(),
            timings: StepTimings::default(),
        };
        w.beam_k = (0..nb)
            .map(|b| BeamStiffness::new(&Self::rest(&w.bonds, b), &w.beam_mat))
            .collect();
        w.build_chunks();
        w
    }

    /// The world restricted to the particles with `keep[i]` (in their order) and the beams
    /// between them, at the same step, time and time step: every particle keeps its state,
    /// every beam its rest state and breaking record. Returns the world and the old index of
    /// every kept particle and beam.
    ///
    /// Meant for dropping fragments that no longer interact with the rest (an impact
    /// retires the fragments that have flown off, see [`super::impact`]): the kept
    /// particles' forces are evaluated again at the half-step velocities
    /// `v − (dt/2) F/m` they were evaluated at in [`DemWorld::step`], so they and their
    /// dissipative parts are this world's to rounding if no dropped particle touches a kept
    /// one. The new world's `dissipated()` starts at zero; the next step adds the second
    /// half-kick of these forces, so the two worlds' dissipations add up.
    pub fn subset(&self, keep: &[bool]) -> (Self, Vec<u32>, Vec<u32>) {
        let old: Vec<u32> = (0..self.particles.len() as u32)
            .filter(|&i| keep[i as usize])
            .collect();
        let mut new_index = vec![u32::MAX; self.particles.len()];
        for (k, &i) in old.iter().enumerate() {
            new_index[i as usize] = k as u32;
        }
        let particles = self.particles.subset(&old);
        let (bonds, old_beams) = self.bonds.subset(&new_index, old.len());
        let mut w = Self::assemble(&self.params, particles, bonds, self.dt, self.critical);
        w.step = self.step;
        w.time = self.time;
        let half = 0.5 * self.dt;
        let p = &mut w.particles;
        let saved = (p.velocity.clone(), p.omega.clone());
        for i in 0..p.len() {
            if !p.driven[i] {
                let inertia = p.inertia(i);
                p.velocity[i] -= p.force[i] * (half / p.mass[i]);
                p.omega[i] -= p.torque[i] * (half / inertia);
            }
        }
        w.compute_forces();
        (w.particles.velocity, w.particles.omega) = saved;
        (w, old, old_beams)
    }

    /// The time step \[s\].
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The critical-step estimate of the initial beam network (`None` without beams).
    pub fn critical(&self) -> Option<CriticalDtInfo> {
        self.critical
    }

    /// Sets the step without checking it against the critical step (for stability studies).
    pub fn set_dt_unchecked(&mut self, dt: f64) {
        self.dt = dt;
    }

    /// Rebuilds the neighbour list and recomputes the forces after an outside change of the
    /// state (e.g. a rigid rotation of the body before an impact).
    pub fn refresh(&mut self) {
        self.particles.refresh_rotations();
        self.neighbors.rebuild(
            &self.particles.position,
            &self.particles.radius,
            &self.bonds,
        );
        self.compute_forces();
    }

    /// Advances by one step.
    pub fn step(&mut self) -> StepInfo {
        let dt = self.dt;
        let t0 = Instant::now();
        // Second half-kick of the last forces: mean velocity v + (h/2) a.
        let w = self.kick_work(0.5 * dt, 1.0);
        self.dissipated += w;
        verlet::half_kick_drift(&mut self.particles, dt);
        let t1 = Instant::now();
        let rebuilt = self.neighbors.needs_rebuild(&self.particles.position);
        if rebuilt {
            self.neighbors.rebuild(
                &self.particles.position,
                &self.particles.radius,
                &self.bonds,
            );
        }
        let t2 = Instant::now();
        self.compute_forces();
        let t3 = Instant::now();
        verlet::half_kick(&mut self.particles, dt);
        // First half-kick of the new forces: mean velocity v_{n+1} − (h/2) a.
        let w = self.kick_work(0.5 * dt, -1.0);
        self.dissipated += w;
        let t4 = Instant::now();
        self.step += 1;
        self.time += dt;
        let max_ratio = self.max_ratio;
        // Breaking at t_n: the beam acted in the half-kick that ends at t_n (its force at
        // x_n is the end of a smooth pull) and is gone from the one that starts there, so
        // the forces are summed again without it (and with the Hertz contact it may leave).
        let newly_broken = if max_ratio >= 1.0 {
            let t5 = Instant::now();
            let newly = self.break_beams(self.step);
            self.timings.breaking += t5.elapsed().as_secs_f64();
            if !newly.is_empty() {
                self.contacts_and_sums();
            }
            newly
        } else {
            Vec::new()
        };
        let tm = &mut self.timings;
        tm.integrate += (t1 - t0).as_secs_f64() + (t4 - t3).as_secs_f64();
        tm.neighbors += (t2 - t1).as_secs_f64();
        StepInfo {
            step: self.step,
            time: self.time,
            newly_broken,
            broken_total: self.bonds.broken_count(),
            contacts: self.contacts,
            wall_contacts: self.wall_contacts,
            rebuilt,
            max_load_ratio: max_ratio,
        }
    }

    /// Runs `n` steps; returns the number of beams broken meanwhile.
    pub fn run(&mut self, n: u64) -> usize {
        let before = self.bonds.broken_count();
        for _ in 0..n {
            self.step();
        }
        self.bonds.broken_count() - before
    }

    #[inline(always)]
    fn rest(bonds: &BondSet, b: usize) -> BeamRest {
        BeamRest {
            length: bonds.rest_length[b],
            radius: bonds.radius[b],
            dir_i: bonds.dir_i[b],
            dir_j: bonds.dir_j[b],
            rel0: bonds.rel0[b],
        }
    }

    #[inline(always)]
    fn end(p: &ParticleSet, i: usize) -> BeamEnd<'_> {
        BeamEnd {
            position: p.position[i],
            velocity: p.velocity[i],
            orientation: &p.orientation[i],
            rotation: &p.rotation[i],
            mass: p.mass[i],
        }
    }

    #[inline(always)]
    fn body(p: &ParticleSet, i: usize) -> Body {
        Body {
            position: p.position[i],
            velocity: p.velocity[i],
            omega: p.omega[i],
            radius: p.radius[i],
            mass: p.mass[i],
        }
    }

    /// Reach `r_i + r_j`, or `min(r_i + r_j, l0)` for a formerly bonded pair; `None` while an
    /// intact beam joins the pair.
    #[inline(always)]
    fn reach(bonds: &BondSet, p: &ParticleSet, i: usize, j: usize, bond: u32) -> Option<f64> {
        let rs = p.radius[i] + p.radius[j];
        if bond == NO_BOND {
            Some(rs)
        } else if bonds.broken[bond as usize] {
            Some(rs.min(bonds.rest_length[bond as usize]))
        } else {
            None
        }
    }

    /// Refreshes the list of candidate pairs without an intact beam (after a neighbour
    /// rebuild or a break); pairs held by an intact beam are skipped by the Hertz loop.
    fn refresh_active(&mut self) {
        let key = (self.neighbors.builds(), self.bonds.broken_count());
        if key == self.active_key {
            return;
        }
        self.active_key = key;
        let nl = &self.neighbors;
        let bonds = &self.bonds;
        self.active.clear();
        for (k, &b) in nl.bond.iter().enumerate() {
            if b == NO_BOND || bonds.broken[b as usize] {
                self.active.push(k as u32);
            }
        }
        let n = self.particles.len();
        let mut count = vec![0u32; n + 1];
        for &k in &self.active {
            let [i, j] = nl.pairs[k as usize];
            count[i as usize + 1] += 1;
            count[j as usize + 1] += 1;
        }
        for q in 0..n {
            count[q + 1] += count[q];
        }
        let mut fill = count.clone();
        let mut links = vec![(0u32, false); 2 * self.active.len()];
        for (slot, &k) in self.active.iter().enumerate() {
            let [i, j] = nl.pairs[k as usize];
            links[fill[i as usize] as usize] = (slot as u32, false);
            fill[i as usize] += 1;
            links[fill[j as usize] as usize] = (slot as u32, true);
            fill[j as usize] += 1;
        }
        self.active_offsets = count;
        self.active_links = links;
        self.active_out
            .resize(self.active.len(), PairOut::default());
    }

    /// Builds the static chunks of the beam law: Morton order of the particles (so that the
    /// beams of one chunk and of neighbouring chunks share particles and cache lines), beams
    /// sorted by the Morton ranks of their ends, the record lists of the sums in rank order.
    /// Only the order of evaluation and storage depends on this; every
    /// sum runs in a fixed order ([`BondSet::links`]), whatever the thread count.
    #[allow(clippy::needless_range_loop)]
    fn build_chunks(&mut self) {
        let p = &self.particles;
        let bonds = &self.bonds;
        let n = p.len();
        let nb = bonds.len();
        let rank = morton_ranks(&p.position);
        let mut by_rank: Vec<u32> = (0..n as u32).collect();
        by_rank.sort_unstable_by_key(|&i| rank[i as usize]);
        let mut order: Vec<u32> = (0..nb as u32).collect();
        order.sort_unstable_by_key(|&b| {
            let [i, j] = bonds.pairs[b as usize];
            let (ri, rj) = (rank[i as usize], rank[j as usize]);
            (ri.min(rj), ri.max(rj), b)
        });
        let nc = nb.div_ceil(LANES);
        let mut chunks = vec![BeamChunk::default(); nc];
        let mut map = vec![ChunkMap::default(); nc];
        let mut beam_lane = vec![0u32; nb];
        let inv_eps = self.beam_mat.inv_strain_threshold;
        for (q, &b) in order.iter().enumerate() {
            let (c, k, bu) = (q / LANES, q % LANES, b as usize);
            let [i, j] = bonds.pairs[bu];
            let (ch, m) = (&mut chunks[c], &mut map[c]);
            for a in 0..3 {
                ch.d[a][k] = bonds.dir_i[bu][a];
            }
            let l0 = bonds.rest_length[bu];
            ch.l0[k] = l0;
            ch.inv_l0_strain[k] = inv_eps / l0;
            ch.k_ax[k] = self.beam_k[bu].axial;
            ch.k_b[k] = self.beam_k[bu].bending;
            ch.k_t[k] = self.beam_k[bu].torsion;
            ch.live[k] = if bonds.broken[bu] { 0 } else { u64::MAX };
            *m = ChunkMap {
                beam: {
                    let mut v = m.beam;
                    v[k] = b;
                    v
                },
                pi: {
                    let mut v = m.pi;
                    v[k] = rank[i as usize];
                    v
                },
                pj: {
                    let mut v = m.pj;
                    v[k] = rank[j as usize];
                    v
                },
            };
            beam_lane[bu] = q as u32;
        }
        // Padding lanes of the last chunk: dead, reading rank 0.
        for q in nb..nc * LANES {
            chunks[q / LANES].l0[q % LANES] = 1.0;
        }
        let identity = |r: &Quat| r.w == 1.0 && r.i == 0.0 && r.j == 0.0 && r.k == 0.0;
        self.uniform_rest =
            (0..nb).all(|b| identity(&bonds.rel0[b]) && bonds.dir_i[b] == bonds.dir_j[b]);
        debug_assert!(
            self.uniform_rest,
            "a world's beams start at identity orientations"
        );
        self.masked_broken = bonds.broken_count();
        self.ratios = vec![[0.0; LANES]; nc];
        self.chunks = chunks;
        self.chunk_map = map;
        self.beam_lane = beam_lane;
        self.records = vec![[0.0; 9]; nc * LANES];
        self.rank_frames = by_rank.iter().map(|&i| p.frame[i as usize]).collect();
        self.beam_sum = vec![[0.0; 6]; n];
        let mut sum_offsets = Vec::with_capacity(n + 1);
        let mut sum_links = Vec::with_capacity(2 * nb);
        sum_offsets.push(0u32);
        for &i in &by_rank {
            for l in bonds.links(i as usize) {
                let is_j = (l.other < i) as u32;
                sum_links.push(self.beam_lane[l.bond as usize] * 2 + is_j);
            }
            sum_offsets.push(sum_links.len() as u32);
        }
        self.sum_offsets = sum_offsets;
        self.sum_links = sum_links;
        self.rank = rank;
        self.by_rank = by_rank;
    }

    /// Brings the chunk masks in line with `bonds.broken` after beams were broken by hand.
    fn sync_masks(&mut self) {
        if self.bonds.broken_count() == self.masked_broken {
            return;
        }
        for (b, &q) in self.beam_lane.iter().enumerate() {
            let (c, k) = (q as usize / LANES, q as usize % LANES);
            if self.bonds.broken[b] {
                self.chunks[c].live[k] = 0;
            }
        }
        self.masked_broken = self.bonds.broken_count();
    }

    /// Computes all forces and torques into the particle set (beams are broken only by
    /// [`DemWorld::step`]).
    pub fn compute_forces(&mut self) {
        self.sync_masks();
        let ta = Instant::now();
        self.max_ratio = self.beam_forces();
        let tb = Instant::now();
        self.timings.beams += (tb - ta).as_secs_f64();
        self.contacts_and_sums();
    }

    /// Hertz pairs, wall, and the per-particle sums of beam records and pair forces.
    fn contacts_and_sums(&mut self) {
        self.refresh_active();
        let tb2 = Instant::now();
        let Self {
            particles: p,
            bonds,
            neighbors,
            pp,
            pw,
            active,
            active_out,
            active_offsets,
            active_links,
            params,
            records,
            beam_sum,
            sum_offsets,
            sum_links,
            rank,
            ..
        } = self;
        let p_ro: &ParticleSet = p;
        let bonds_ro: &BondSet = bonds;
        let pp = *pp;
        let nl: &NeighborList = neighbors;
        let active: &[u32] = active;
        let contacts: usize = active_out
            .par_iter_mut()
            .enumerate()
            .with_min_len(MIN_LEN)
            .map(|(slot, out)| {
                let k = active[slot] as usize;
                let [i, j] = nl.pairs[k];
                let (i, j) = (i as usize, j as usize);
                let c = Self::reach(bonds_ro, p_ro, i, j, nl.bond[k]).and_then(|reach| {
                    hertz_sphere_sphere(&Self::body(p_ro, i), &Self::body(p_ro, j), reach, &pp)
                });
                match c {
                    Some(ContactForce {
                        force,
                        torque_i,
                        torque_j,
                        damping_force,
                        friction_force,
                        ..
                    }) => {
                        *out = PairOut {
                            force,
                            torque_i,
                            torque_j,
                            damping: damping_force,
                            friction: friction_force,
                        };
                        1
                    }
                    None => {
                        *out = PairOut::default();
                        0
                    }
                }
            })
            .sum();
        let tc = Instant::now();
        let wall = params.wall.enabled;
        let pw = *pw;
        // Beam sums in rank order: the records a particle reads are near each other.
        let records: &[[f64; 9]] = records;
        let (sum_offsets, sum_links): (&[u32], &[u32]) = (sum_offsets, sum_links);
        beam_sum
            .par_iter_mut()
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(r, out)| {
                let mut sf = Vec3::zeros();
                let mut st = Vec3::zeros();
                let links = &sum_links[sum_offsets[r] as usize..sum_offsets[r + 1] as usize];
                for &e in links {
                    let o = &records[(e >> 1) as usize];
                    if e & 1 == 0 {
                        sf -= Vec3::new(o[0], o[1], o[2]);
                        st += Vec3::new(o[3], o[4], o[5]);
                    } else {
                        sf += Vec3::new(o[0], o[1], o[2]);
                        st += Vec3::new(o[6], o[7], o[8]);
                    }
                }
                *out = [sf.x, sf.y, sf.z, st.x, st.y, st.z];
            });
        let beam_sum: &[[f64; 6]] = beam_sum;
        let rank: &[u32] = rank;
        let active_out: &[PairOut] = active_out;
        let active_offsets: &[u32] = active_offsets;
        let active_links: &[(u32, bool)] = active_links;
        let ParticleSet {
            position,
            velocity,
            omega,
            radius,
            mass,
            force,
            torque,
            ..
        } = p;
        let wall_contacts: usize = force
            .par_iter_mut()
            .zip(torque.par_iter_mut())
            .enumerate()
            .with_min_len(MIN_LEN)
            .map(|(i, (f, t))| {
                let s = &beam_sum[rank[i] as usize];
                let mut sf = Vec3::new(s[0], s[1], s[2]);
                let mut st = Vec3::new(s[3], s[4], s[5]);
                let links =
                    &active_links[active_offsets[i] as usize..active_offsets[i + 1] as usize];
                for &(slot, is_j) in links {
                    let o = &active_out[slot as usize];
                    if is_j {
                        sf += o.force;
                        st += o.torque_j;
                    } else {
                        sf -= o.force;
                        st += o.torque_i;
                    }
                }
                let mut touching = 0;
                if wall && position[i].z < radius[i] {
                    let b = Body {
                        position: position[i],
                        velocity: velocity[i],
                        omega: omega[i],
                        radius: radius[i],
                        mass: mass[i],
                    };
                    if let Some(c) = hertz_sphere_wall(&b, &pw) {
                        sf += c.force;
                        st += c.torque_i;
                        touching = 1;
                    }
                }
                *f = sf;
                *t = st;
                touching
            })
            .sum();
        let td = Instant::now();
        self.store_dissipative(wall_contacts > 0);
        self.contacts = contacts;
        self.wall_contacts = wall_contacts;
        self.timings.pairs += (tc - tb2).as_secs_f64();
        self.timings.gather += (td - tc).as_secs_f64();
    }

    /// Energy dissipated by damping and friction since the world was made (the work of the
    /// dissipative forces on the discrete trajectory, exact at every full step; see
    /// [`Dissipation`]) \[J\].
    pub fn dissipated(&self) -> Dissipation {
        self.dissipated
    }

    /// Keeps the dissipative forces of the wall contacts and (if damped) of the beams of the
    /// current force evaluation; the pair loop keeps those of the pairs.
    fn store_dissipative(&mut self, wall: bool) {
        let p = &self.particles;
        self.wall_out.clear();
        if wall {
            for i in 0..p.len() {
                if p.position[i].z < p.radius[i] {
                    if let Some(c) = hertz_sphere_wall(&Self::body(p, i), &self.pw) {
                        self.wall_out.push(WallOut {
                            particle: i as u32,
                            damping: c.damping_force,
                            friction: c.friction_force,
                            torque: c.torque_i,
                        });
                    }
                }
            }
        }
        let zeta = self.beam_mat.damping_ratio;
        if zeta > 0.0 {
            let bonds = &self.bonds;
            let k = &self.beam_k;
            self.beam_damp.resize(bonds.len(), Vec3::zeros());
            self.beam_damp
                .par_iter_mut()
                .enumerate()
                .with_min_len(MIN_LEN)
                .for_each(|(b, out)| {
                    *out = if bonds.broken[b] {
                        Vec3::zeros()
                    } else {
                        // The axial damping of the beam law: force −c (n · Δv) n on j.
                        let [i, j] = bonds.pairs[b];
                        let (i, j) = (i as usize, j as usize);
                        let n = (p.position[j] - p.position[i]).normalize();
                        let m_star = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
                        let c = 2.0 * zeta * (m_star * k[b].axial).sqrt();
                        n * (-c * n.dot(&(p.velocity[j] - p.velocity[i])))
                    };
                });
        }
    }

    /// Energy the stored dissipative forces remove in a half-kick of length `h` that has just
    /// been done (`sign = −1`) or is about to be done (`sign = +1`): `−h P(v + sign (h/2) a)`
    /// with the current velocities and accelerations (see [`Dissipation`]). Summed in a fixed
    /// order (pair slots in chunks, then the wall contacts, then the beams in chunks).
    fn kick_work(&self, h: f64, sign: f64) -> Dissipation {
        let p = &self.particles;
        let s = sign * 0.5 * h;
        // Mean velocity and angular velocity of particle i over the kick.
        let mean = |i: usize| -> (Vec3, Vec3) {
            if p.driven[i] {
                (p.velocity[i], p.omega[i])
            } else {
                (
                    p.velocity[i] + p.force[i] * (s / p.mass[i]),
                    p.omega[i] + p.torque[i] * (s / p.inertia(i)),
                )
            }
        };
        let mut d = Dissipation::default();
        if self.contacts > 0 {
            let nl = &self.neighbors;
            let active = &self.active;
            let sums: Vec<[f64; 2]> = self
                .active_out
                .par_chunks(SUM_CHUNK)
                .enumerate()
                .map(|(ch, outs)| {
                    let mut a = [0.0, 0.0];
                    for (k, o) in outs.iter().enumerate() {
                        if o.damping == Vec3::zeros() && o.friction == Vec3::zeros() {
                            continue;
                        }
                        let [i, j] = nl.pairs[active[ch * SUM_CHUNK + k] as usize];
                        let ((vi, wi), (vj, wj)) = (mean(i as usize), mean(j as usize));
                        let rel = vj - vi;
                        a[0] += o.damping.dot(&rel);
                        a[1] += o.friction.dot(&rel) + o.torque_i.dot(&wi) + o.torque_j.dot(&wj);
                    }
                    a
                })
                .collect();
            for a in sums {
                d.normal -= h * a[0];
                d.friction -= h * a[1];
            }
        }
        for o in &self.wall_out {
            let (v, w) = mean(o.particle as usize);
            d.normal -= h * o.damping.dot(&v);
            d.friction -= h * (o.friction.dot(&v) + o.torque.dot(&w));
        }
        if self.beam_mat.damping_ratio > 0.0 && !self.beam_damp.is_empty() {
            let bonds = &self.bonds;
            let sums: Vec<f64> = self
                .beam_damp
                .par_chunks(SUM_CHUNK)
                .enumerate()
                .map(|(ch, fs)| {
                    let mut a = 0.0;
                    for (k, f) in fs.iter().enumerate() {
                        let b = ch * SUM_CHUNK + k;
                        if bonds.broken[b] {
                            continue;
                        }
                        let [i, j] = bonds.pairs[b];
                        a += f.dot(&(mean(j as usize).0 - mean(i as usize).0));
                    }
                    a
                })
                .collect();
            for a in sums {
                d.beam_damping -= h * a;
            }
        }
        d
    }

    /// Every beam: its load record and its load ratio; returns the
    /// largest ratio of an intact beam (max is exact and associative: deterministic).
    fn beam_forces(&mut self) -> f64 {
        let Self {
            particles: p,
            bonds,
            beam_mat,
            beam_k,
            chunks,
            chunk_map,
            ratios,
            records,
            rank_frames,
            by_rank,
            uniform_rest,
            ..
        } = self;
        let mat = *beam_mat;
        let (p, bonds, beam_k): (&ParticleSet, &BondSet, &[BeamStiffness]) = (p, bonds, beam_k);
        let scalar = |b: usize| -> BeamLoad {
            let [i, j] = bonds.pairs[b];
            beam_forces_with(
                &Self::rest(bonds, b),
                &beam_k[b],
                &Self::end(p, i as usize),
                &Self::end(p, j as usize),
                &mat,
            )
        };
        let simd = *uniform_rest && mat.damping_ratio == 0.0;
        let (avx2, avx512) = simd_available();
        let avx2 = simd && avx2;
        let by_rank: &[u32] = by_rank;
        rank_frames
            .par_iter_mut()
            .zip(by_rank.par_iter())
            .with_min_len(MIN_LEN)
            .for_each(|(f, &i)| *f = p.frame[i as usize]);
        let frames: &[Frame] = rank_frames;
        let (chunks, chunk_map): (&[BeamChunk], &[ChunkMap]) = (chunks, chunk_map);
        ratios
            .par_chunks_mut(GROUP)
            .zip(records.par_chunks_mut(GROUP * LANES))
            .zip(chunks.par_chunks(GROUP))
            .zip(chunk_map.par_chunks(GROUP))
            .with_min_len(MIN_LEN / (GROUP * LANES))
            .map(|(((r, rec), c), m)| {
                if avx2 {
                    #[cfg(target_arch = "x86_64")]
                    {
                        // SAFETY: AVX2 (and AVX-512F if `avx512`) was detected on this CPU
                        // (`simd_available`); every rank in `m` is < frames.len().
                        return unsafe { beams_avx2(c, m, r, frames, &mat, rec, &scalar, avx512) };
                    }
                }
                beams_portable(c, m, r, frames, &mat, rec, &scalar, simd)
            })
            .reduce(|| 0.0, f64::max)
    }

    /// Marks every intact beam with ratio ≥ 1 broken at step `label` (in index order), zeroes
    /// its contributions and masks its lane; returns them.
    #[allow(clippy::needless_range_loop)]
    fn break_beams(&mut self, label: u64) -> Vec<BondId> {
        let mut newly: Vec<u32> = Vec::new();
        for (c, r) in self.ratios.iter().enumerate() {
            for k in 0..LANES {
                if self.chunks[c].live[k] != 0 && r[k] >= 1.0 {
                    newly.push(self.chunk_map[c].beam[k]);
                }
            }
        }
        newly.sort_unstable();
        for &b in &newly {
            let q = self.beam_lane[b as usize] as usize;
            let (c, k) = (q / LANES, q % LANES);
            self.bonds.break_bond(BondId(b), label);
            self.chunks[c].live[k] = 0;
            self.ratios[c][k] = 0.0;
            self.records[q] = [0.0; 9];
        }
        self.masked_broken = self.bonds.broken_count();
        newly.into_iter().map(BondId).collect()
    }

    /// Deformation of beam `b` between its two particles in the current state (also for a
    /// broken beam: what it would feel if it were intact).
    pub fn beam_strain(&self, b: usize) -> BeamStrain {
        let [i, j] = self.bonds.pairs[b];
        let p = &self.particles;
        beam_strain(
            &Self::rest(&self.bonds, b),
            &Self::end(p, i as usize),
            &Self::end(p, j as usize),
        )
    }

    /// Elastic energy beam `b` holds in the current state (for a broken beam: would hold)
    /// \[J\].
    pub fn beam_energy(&self, b: usize) -> f64 {
        let [i, j] = self.bonds.pairs[b];
        let p = &self.particles;
        beam_energy(
            &Self::rest(&self.bonds, b),
            &Self::end(p, i as usize),
            &Self::end(p, j as usize),
            &self.beam_mat,
        )
    }

    /// Energies of the current state (summed in index order).
    pub fn energies(&self) -> Energies {
        let p = &self.particles;
        let (kt, kr) = p.kinetic_energy();
        let mut beam = 0.0;
        for b in 0..self.bonds.len() {
            if self.bonds.broken[b] {
                continue;
            }
            beam += self.beam_energy(b);
        }
        let mut contact = 0.0;
        for (k, &[i, j]) in self.neighbors.pairs.iter().enumerate() {
            let (i, j) = (i as usize, j as usize);
            if let Some(reach) = Self::reach(&self.bonds, p, i, j, self.neighbors.bond[k]) {
                let d = (p.position[j] - p.position[i]).norm();
                if d < reach {
                    let r_star = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
                    contact += hertz_energy(self.pp.e_star, r_star, reach - d);
                }
            }
        }
        let mut wall = 0.0;
        if self.params.wall.enabled {
            for i in 0..p.len() {
                let delta = p.radius[i] - p.position[i].z;
                if delta > 0.0 {
                    wall += hertz_energy(self.pw.e_star, p.radius[i], delta);
                }
            }
        }
        Energies {
            kinetic_translational: kt,
            kinetic_rotational: kr,
            beam,
            contact,
            wall,
        }
    }

    /// Load ratio of every beam at the last force evaluation (0 for broken beams, also for
    /// those that broke in it).
    pub fn load_ratios(&self) -> Vec<f64> {
        self.beam_lane
            .iter()
            .map(|&q| self.ratios[q as usize / LANES][q as usize % LANES])
            .collect()
    }
}
