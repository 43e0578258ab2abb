//! The beam law over the whole network in SIMD chunks: the static chunk layout (8 beams
//! per chunk, sorted by the Morton ranks of their ends, broken beams as masked lanes), the
//! per-step gather of the particles' frames into lanes, the chunk law compiled for AVX2 /
//! AVX-512 where the CPU has them (portable otherwise, the same bytes), and the breaking of
//! the beams whose load ratio reached 1 (validation/dem/RESULTS.md §4).
//!
//! Every `unsafe` of the DEM lives here and in [`crate::dem::solid::beam_law_mixed::law_avx2`]
//! (the mixed law in AVX2 intrinsics): the `#[target_feature]` functions, called only after
//! [`simd_available`] said the CPU has the feature, and the aligned loads of
//! [`load_ends_avx2`], whose indices are ranks below the frame count by construction.

use super::*;
use crate::dem::params::Precision;
#[cfg(target_arch = "x86_64")]
use crate::dem::solid::beam_law_mixed::law_avx2;
use crate::dem::solid::beam_law_mixed::{law, narrow, ratios, MixedOut};
use crate::dem::solid::csr::Csr;

/// Beams and particles of one chunk's lanes.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct ChunkMap {
    /// Beam ids.
    pub(super) beam: [u32; LANES],
    /// Morton ranks of particles `i` and `j` (indices into the rank-ordered frames).
    pub(super) pi: [u32; LANES],
    pub(super) pj: [u32; LANES],
}

/// Chunks of the beam law per parallel task.
pub(super) const GROUP: usize = 8;

/// Whether the SIMD beam chunks can use AVX2, and AVX-512F, on this CPU (checked once).
pub(super) fn simd_available() -> (bool, bool) {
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
pub(super) unsafe fn load_ends_avx2(frames: &[Frame], idx: &[u32; LANES], e: &mut EndLanes) {
    use std::arch::x86_64::*;
    debug_assert!(idx.iter().all(|&i| (i as usize) < frames.len()));
    // SAFETY: `Frame` is 64-byte aligned and holds 8 f64 (`x y z w`, `q_x q_y q_z 0`), so
    // `base + 8 i + h` for h in {0, 4} is a 32-byte aligned 256-bit row of frame `i`, which
    // exists since every index is < frames.len() (the caller's contract); the stores go to
    // the 32-byte aligned lanes of `e`.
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
pub(super) fn load_ends(frames: &[Frame], idx: &[u32; LANES]) -> EndLanes {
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

/// One beam's load record `(F_j, T_i, T_j)`: f64, or f32 under `[time] precision = "mixed"`
/// (half the bytes written by the beam pass and read by the per-particle sums; the sums
/// themselves are f64).
pub(super) trait LoadRecord: Copy + Send + Sync {
    /// The record of `v`.
    fn of(v: [f64; 9]) -> Self;
    /// Component `k`.
    fn at(&self, k: usize) -> f64;
}

impl LoadRecord for [f64; 9] {
    #[inline(always)]
    fn of(v: [f64; 9]) -> Self {
        v
    }
    #[inline(always)]
    fn at(&self, k: usize) -> f64 {
        self[k]
    }
}

impl LoadRecord for [f32; 9] {
    #[inline(always)]
    fn of(v: [f64; 9]) -> Self {
        v.map(|x| x as f32)
    }
    #[inline(always)]
    fn at(&self, k: usize) -> f64 {
        self[k] as f64
    }
}

/// The load records of every beam lane, in the precision of the law.
#[derive(Debug, Clone, Default)]
pub(super) enum Records {
    /// `[time] precision = "f64"`.
    #[default]
    Empty,
    /// f64 records.
    F64(Vec<[f64; 9]>),
    /// f32 records (`"mixed"`).
    F32(Vec<[f32; 9]>),
}

impl Records {
    /// `lanes` zero records in the precision `precision`.
    pub(super) fn zeros(lanes: usize, precision: Precision) -> Self {
        match precision {
            Precision::F64 => Self::F64(vec![[0.0; 9]; lanes]),
            Precision::Mixed => Self::F32(vec![[0.0; 9]; lanes]),
        }
    }

    /// Zeroes lane `q`'s record.
    pub(super) fn clear(&mut self, q: usize) {
        match self {
            Self::Empty => {}
            Self::F64(r) => r[q] = [0.0; 9],
            Self::F32(r) => r[q] = [0.0; 9],
        }
    }
}

/// The beam network laid out for the chunk law, one job of [`DemWorld`]: the static chunks in
/// Morton order, their lane maps and masks, the per-lane ratios and load records, the
/// particles' rank order and frames, and the per-particle sums of the records. Built by
/// [`DemWorld::build_chunks`]; written by the beam pass, read by the sums
/// (`contacts.rs`).
#[derive(Debug, Clone, Default)]
pub(super) struct BeamChunks {
    /// The beams in chunks of [`LANES`], in Morton order of their ends (static data).
    pub(super) chunks: Vec<BeamChunk>,
    /// Which beams and particles (ranks) each chunk's lanes are.
    pub(super) chunk_map: Vec<ChunkMap>,
    /// Load ratios at the last evaluation, per chunk lane.
    pub(super) ratios: Vec<Lanes>,
    /// Chunk lane (`chunk · LANES + lane`) of each beam.
    pub(super) beam_lane: Vec<u32>,
    /// Loads `(F_j, T_i, T_j)` of every beam, per chunk lane (written contiguously).
    pub(super) records: Records,
    /// Morton rank of each particle, and the particles in rank order.
    pub(super) rank: Vec<u32>,
    pub(super) by_rank: Vec<u32>,
    /// The particles' frames in rank order (what the beam chunks read).
    pub(super) rank_frames: Vec<Frame>,
    /// Beam force and torque on each particle, in rank order.
    pub(super) beam_sum: Vec<[f64; 6]>,
    /// Per rank (CSR: offsets, entries): the records of the particle's beams in the order of
    /// [`BondSet::links`], as `record · 2 + (1 if the particle is the beam's j end)`.
    pub(super) sums: Csr<u32>,
    /// Whether every beam has `rel0 = 1` and `d_i = d_j` (what the chunk law assumes).
    pub(super) uniform_rest: bool,
    /// Broken beams counted when the chunk masks were last synchronised with `bonds`.
    pub(super) masked_broken: usize,
}

/// The scalar law's loads `o` of one beam into its record (rounded to `R`); returns its ratio.
/// The fallback of both precisions' chunk writers for live lanes without the series.
#[inline(always)]
fn scalar_record<R: LoadRecord>(o: BeamLoad, rec: &mut R) -> f64 {
    let (f, ti, tj) = (o.force_j, o.torque_i, o.torque_j);
    *rec = R::of([f.x, f.y, f.z, ti.x, ti.y, ti.z, tj.x, tj.y, tj.z]);
    o.ratio
}

/// Writes one chunk's results: load records and ratios; live lanes without the series
/// (`ok` false) by the scalar law. Returns the largest ratio.
#[inline(always)]
pub(super) fn finish<R: LoadRecord>(
    out: &ChunkLoads,
    m: &ChunkMap,
    ratio: &mut Lanes,
    rec: &mut [R],
    scalar: &impl Fn(usize) -> BeamLoad,
) -> f64 {
    let mut r_max = 0.0f64;
    for (k, rec) in rec.iter_mut().enumerate() {
        let r = if out.ok[k] {
            let v = |x: &[Lanes; 3]| [x[0][k], x[1][k], x[2][k]];
            let (f, ti, tj) = (v(&out.force_j), v(&out.torque_i), v(&out.torque_j));
            *rec = R::of([f[0], f[1], f[2], ti[0], ti[1], ti[2], tj[0], tj[1], tj[2]]);
            out.ratio[k]
        } else {
            scalar_record(scalar(m.beam[k] as usize), rec)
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
pub(super) unsafe fn chunk_avx2(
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
pub(super) unsafe fn chunk_avx512(
    c: &BeamChunk,
    ei: &EndLanes,
    ej: &EndLanes,
    mat: &BeamMaterial,
) -> ChunkLoads {
    beam_forces_chunk(c, ei, ej, mat)
}

/// One chunk's results under `precision = "mixed"`: the f32 loads of [`MixedOut`] straight
/// into the f32 records, the ratios; live lanes without the series by the scalar (f64) law,
/// its loads rounded to f32. Returns the largest ratio.
#[inline(always)]
pub(super) fn finish_mixed(
    out: &MixedOut,
    lanes_ratio: &Lanes,
    c: &BeamChunk,
    m: &ChunkMap,
    ratio: &mut Lanes,
    rec: &mut [[f32; 9]],
    scalar: &impl Fn(usize) -> BeamLoad,
) -> f64 {
    let mut r_max = 0.0f64;
    for (k, rec) in rec.iter_mut().enumerate() {
        let r = if c.live[k] == 0 {
            *rec = [0.0; 9];
            0.0
        } else if out.series[k] {
            let (f, ti, tj) = (&out.force_j, &out.torque_i, &out.torque_j);
            *rec = [
                f[0][k], f[1][k], f[2][k], ti[0][k], ti[1][k], ti[2][k], tj[0][k], tj[1][k],
                tj[2][k],
            ];
            lanes_ratio[k]
        } else {
            scalar_record(scalar(m.beam[k] as usize), rec)
        };
        ratio[k] = r;
        r_max = r_max.max(r);
    }
    r_max
}

/// One group of chunks with the mixed law ([`law_avx2`]) for AVX2.
///
/// # Safety
/// AVX2 available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(super) unsafe fn beams_avx2_mixed(
    c: &[BeamChunk],
    m: &[ChunkMap],
    r: &mut [Lanes],
    frames: &[Frame],
    mat: &BeamMaterial,
    rec: &mut [[f32; 9]],
    scalar: &impl Fn(usize) -> BeamLoad,
) -> f64 {
    let mut r_max = 0.0f64;
    let (mut ei, mut ej) = (EndLanes::default(), EndLanes::default());
    for (((c, m), r), rec) in c.iter().zip(m).zip(r.iter_mut()).zip(rec.chunks_mut(LANES)) {
        // SAFETY: AVX2 is available (this function's contract); the chunk map holds ranks,
        // each < frames.len() (built by `build_chunks` from the same particle count).
        load_ends_avx2(frames, &m.pi, &mut ei);
        load_ends_avx2(frames, &m.pj, &mut ej);
        let (inp, dl) = narrow(c, &ei, &ej);
        // SAFETY: AVX2 is available (this function's contract).
        let out = law_avx2(&inp);
        let lr = ratios(&out, &dl, c, mat);
        r_max = r_max.max(finish_mixed(&out, &lr, c, m, r, rec, scalar));
    }
    r_max
}

/// [`beams_avx2_mixed`] without AVX2 (the portable [`law`]; the same bits).
pub(super) fn beams_portable_mixed(
    c: &[BeamChunk],
    m: &[ChunkMap],
    r: &mut [Lanes],
    frames: &[Frame],
    mat: &BeamMaterial,
    rec: &mut [[f32; 9]],
    scalar: &impl Fn(usize) -> BeamLoad,
) -> f64 {
    let mut r_max = 0.0f64;
    for (((c, m), r), rec) in c.iter().zip(m).zip(r.iter_mut()).zip(rec.chunks_mut(LANES)) {
        let (inp, dl) = narrow(c, &load_ends(frames, &m.pi), &load_ends(frames, &m.pj));
        let out = law(&inp);
        let lr = ratios(&out, &dl, c, mat);
        r_max = r_max.max(finish_mixed(&out, &lr, c, m, r, rec, scalar));
    }
    r_max
}

/// One group of chunks with the SIMD law compiled for AVX2 (no FMA: no `mul_add` is written,
/// and Rust does not contract, so lanes round like the portable code).
///
/// # Safety
/// AVX2 (and AVX-512F if `avx512`) available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
pub(super) unsafe fn beams_avx2<R: LoadRecord>(
    c: &[BeamChunk],
    m: &[ChunkMap],
    r: &mut [Lanes],
    frames: &[Frame],
    mat: &BeamMaterial,
    rec: &mut [R],
    scalar: &impl Fn(usize) -> BeamLoad,
    avx512: bool,
) -> f64 {
    let mut r_max = 0.0f64;
    let (mut ei, mut ej) = (EndLanes::default(), EndLanes::default());
    for (((c, m), r), rec) in c.iter().zip(m).zip(r.iter_mut()).zip(rec.chunks_mut(LANES)) {
        // SAFETY: AVX2 is available (this function's contract); the chunk map holds ranks,
        // each < frames.len() (built by `build_chunks` from the same particle count).
        load_ends_avx2(frames, &m.pi, &mut ei);
        load_ends_avx2(frames, &m.pj, &mut ej);
        // SAFETY: AVX2, and AVX-512F when `avx512`, are available (this function's contract).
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
pub(super) fn beams_portable<R: LoadRecord>(
    c: &[BeamChunk],
    m: &[ChunkMap],
    r: &mut [Lanes],
    frames: &[Frame],
    mat: &BeamMaterial,
    rec: &mut [R],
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

/// One beam pass over every chunk, whatever the records' precision.
struct Pass<'a, S: Fn(usize) -> BeamLoad + Sync> {
    chunks: &'a [BeamChunk],
    chunk_map: &'a [ChunkMap],
    frames: &'a [Frame],
    mat: &'a BeamMaterial,
    scalar: &'a S,
    /// Chunks per parallel piece.
    group: usize,
    avx2: bool,
    avx512: bool,
    simd: bool,
}

impl<S: Fn(usize) -> BeamLoad + Sync> Pass<'_, S> {
    /// One contiguous run of `group` chunks per parallel piece: `piece(chunks, maps, ratios,
    /// records)` computes it and returns its largest ratio; the largest over all pieces.
    fn each_group<R: Send>(
        &self,
        ratios: &mut [Lanes],
        records: &mut [R],
        piece: impl Fn(&[BeamChunk], &[ChunkMap], &mut [Lanes], &mut [R]) -> f64 + Sync,
    ) -> f64 {
        ratios
            .par_chunks_mut(self.group)
            .zip(records.par_chunks_mut(self.group * LANES))
            .zip(self.chunks.par_chunks(self.group))
            .zip(self.chunk_map.par_chunks(self.group))
            .map(|(((r, rec), c), m)| piece(c, m, r, rec))
            .reduce(|| 0.0, f64::max)
    }

    /// The loads into the f64 `records` and the ratios into `ratios`; the largest ratio.
    fn run(&self, ratios: &mut [Lanes], records: &mut [[f64; 9]]) -> f64 {
        let (frames, mat, scalar) = (self.frames, self.mat, self.scalar);
        self.each_group(ratios, records, |c, m, r, rec| {
            if self.avx2 {
                #[cfg(target_arch = "x86_64")]
                {
                    // SAFETY: AVX2 (and AVX-512F if `avx512`) was detected on this CPU
                    // (`simd_available`); every rank in `m` is < frames.len().
                    return unsafe { beams_avx2(c, m, r, frames, mat, rec, scalar, self.avx512) };
                }
            }
            beams_portable(c, m, r, frames, mat, rec, scalar, self.simd)
        })
    }

    /// [`Pass::run`] with the mixed law into f32 `records`.
    fn run_mixed(&self, ratios: &mut [Lanes], records: &mut [[f32; 9]]) -> f64 {
        let (frames, mat, scalar) = (self.frames, self.mat, self.scalar);
        self.each_group(ratios, records, |c, m, r, rec| {
            if self.avx2 {
                #[cfg(target_arch = "x86_64")]
                {
                    // SAFETY: AVX2 was detected on this CPU (`simd_available`); every
                    // rank in `m` is < frames.len().
                    return unsafe { beams_avx2_mixed(c, m, r, frames, mat, rec, scalar) };
                }
            }
            if self.simd {
                beams_portable_mixed(c, m, r, frames, mat, rec, scalar)
            } else {
                beams_portable(c, m, r, frames, mat, rec, scalar, false)
            }
        })
    }
}

impl DemWorld {
    /// Builds the static chunks of the beam law: Morton order of the particles (so that the
    /// beams of one chunk and of neighbouring chunks share particles and cache lines), beams
    /// sorted by the Morton ranks of their ends, the record lists of the sums in rank order.
    /// Only the order of evaluation and storage depends on this; every
    /// sum runs in a fixed order ([`BondSet::links`]), whatever the thread count.
    #[allow(clippy::needless_range_loop)]
    pub(super) fn build_chunks(&mut self) {
        let p = &self.particles;
        let bonds = &self.bonds;
        let n = p.len();
        let nb = bonds.len();
        let rank = crate::dem::solid::morton::ranks_in_box(&p.position, 21);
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
        self.chunked.uniform_rest =
            (0..nb).all(|b| identity(&bonds.rel0[b]) && bonds.dir_i[b] == bonds.dir_j[b]);
        debug_assert!(
            self.chunked.uniform_rest,
            "a world's beams start at identity orientations"
        );
        self.chunked.masked_broken = bonds.broken_count();
        self.chunked.ratios = vec![[0.0; LANES]; nc];
        self.chunked.chunks = chunks;
        self.chunked.chunk_map = map;
        self.chunked.beam_lane = beam_lane;
        self.chunked.records = Records::zeros(nc * LANES, self.params.time.precision);
        self.chunked.rank_frames = by_rank.iter().map(|&i| p.frame[i as usize]).collect();
        self.chunked.beam_sum = vec![[0.0; 6]; n];
        let lane = &self.chunked.beam_lane;
        let sums = Csr::from_rows(by_rank.iter().map(|&i| {
            bonds
                .links(i as usize)
                .iter()
                .map(move |l| lane[l.bond as usize] * 2 + (l.other < i) as u32)
        }));
        self.chunked.sums = sums;
        self.chunked.rank = rank;
        self.chunked.by_rank = by_rank;
    }

    /// Brings the chunk masks in line with `bonds.broken` after beams were broken by hand.
    pub(super) fn sync_masks(&mut self) {
        if self.bonds.broken_count() == self.chunked.masked_broken {
            return;
        }
        for (b, &q) in self.chunked.beam_lane.iter().enumerate() {
            let (c, k) = (q as usize / LANES, q as usize % LANES);
            if self.bonds.broken[b] {
                self.chunked.chunks[c].live[k] = 0;
            }
        }
        self.chunked.masked_broken = self.bonds.broken_count();
    }

    /// Every beam: its load record and its load ratio; returns the
    /// largest ratio of an intact beam (max is exact and associative: deterministic).
    pub(super) fn beam_forces(&mut self) -> f64 {
        let Self {
            particles: p,
            bonds,
            beam_mat,
            beam_k,
            chunked:
                BeamChunks {
                    chunks,
                    chunk_map,
                    ratios,
                    records,
                    rank_frames,
                    by_rank,
                    uniform_rest,
                    ..
                },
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
        let piece = verlet::piece(by_rank.len());
        rank_frames
            .par_chunks_mut(piece)
            .zip(by_rank.par_chunks(piece))
            .for_each(|(fs, is)| {
                for (f, &i) in fs.iter_mut().zip(is) {
                    *f = p.frame[i as usize];
                }
            });
        let frames: &[Frame] = rank_frames;
        let (chunks, chunk_map): (&[BeamChunk], &[ChunkMap]) = (chunks, chunk_map);
        // One contiguous run of chunks per thread (the same every step: see `verlet::piece`).
        let group = chunks
            .len()
            .div_ceil(rayon::current_num_threads())
            .max(GROUP);
        let pass = Pass {
            chunks,
            chunk_map,
            frames,
            mat: &mat,
            scalar: &scalar,
            group,
            avx2,
            avx512,
            simd,
        };
        match records {
            Records::F64(rec) => pass.run(ratios, rec),
            Records::F32(rec) => pass.run_mixed(ratios, rec),
            Records::Empty => 0.0,
        }
    }

    /// Marks every intact beam with ratio ≥ 1 broken at step `label` (in index order), zeroes
    /// its contributions and masks its lane; returns them.
    #[allow(clippy::needless_range_loop)]
    pub(super) fn break_beams(&mut self, label: u64) -> Vec<BondId> {
        let mut newly: Vec<u32> = Vec::new();
        for (c, r) in self.chunked.ratios.iter().enumerate() {
            for k in 0..LANES {
                if self.chunked.chunks[c].live[k] != 0 && r[k] >= 1.0 {
                    newly.push(self.chunked.chunk_map[c].beam[k]);
                }
            }
        }
        newly.sort_unstable();
        for &b in &newly {
            let q = self.chunked.beam_lane[b as usize] as usize;
            let (c, k) = (q / LANES, q % LANES);
            self.bonds.break_bond(BondId(b), label);
            self.chunked.chunks[c].live[k] = 0;
            self.chunked.ratios[c][k] = 0.0;
            self.chunked.records.clear(q);
        }
        self.chunked.masked_broken = self.bonds.broken_count();
        newly.into_iter().map(BondId).collect()
    }
}
