//! Beams along the Delaunay edges of the centres (docs/dem.md §2).
//!
//! Every edge `(i, j)` of the Delaunay tetrahedralisation becomes a beam unless it is longer
//! than `λ (r_i + r_j)` (`λ` = `beam_cutoff`, default 2): such edges belong to slivers — long,
//! nearly flat tetrahedra — that glue particles which do not face each other. In a packing
//! against flat walls they sit mostly in the first, nearly planar layer of spheres under each
//! wall, not on the hull itself (N = 12,000: 3,017 edges dropped, 304 of them hull edges); deep
//! inside, Delaunay edges are shorter than `2 (r_i + r_j)`. The report counts both.
//!
//! Beams per particle `= beams / N = ⟨k⟩ / 2` with `⟨k⟩` the mean Delaunay degree. For a
//! Poisson point process in 3D, `⟨k⟩ = 2 + 48π²/35 ≈ 15.54` (Miles 1970; Okabe et al., *Spatial
//! Tessellations*, 2nd ed., Table 5.11.1), i.e. 7.77 edges per point; denser, more regular sets
//! have fewer (an fcc crystal has 12 neighbours, 6 per point), and the surface lowers it further.

use crate::dem::solid::delaunay::Delaunay;
use crate::math::Vec3;
use serde::{Deserialize, Serialize};

/// Bonding statistics.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BeamStats {
    /// The cutoff `λ` in units of `r_i + r_j`.
    pub cutoff: f64,
    /// Finite Delaunay tetrahedra.
    pub tetrahedra: usize,
    /// Delaunay edges.
    pub delaunay_edges: usize,
    /// Edges on the convex hull.
    pub hull_edges: usize,
    /// Edges dropped by the cutoff.
    pub dropped: usize,
    /// Of the dropped edges, those on the convex hull.
    pub dropped_on_hull: usize,
    /// Beams kept.
    pub beams: usize,
    /// `beams / N`.
    pub beams_per_particle: f64,
    /// Delaunay edges per particle before the cutoff.
    pub delaunay_edges_per_particle: f64,
    /// Half the mean beam count of the particles at least two mean diameters from every wall.
    pub interior_beams_per_particle: f64,
    /// Particles counted in `interior_beams_per_particle`.
    pub interior_particles: usize,
    /// Mean of `l / (r_i + r_j)` over the beams.
    pub length_ratio_mean: f64,
    /// Largest `l / (r_i + r_j)` of a beam.
    pub length_ratio_max: f64,
    /// Beams added between pairs that are not Delaunay edges ([`add_near_pairs`]).
    pub extra_beams: usize,
}

/// Beams of `del` over `points` with `radii` (same order), dropping edges longer than
/// `cutoff · (r_i + r_j)`. `interior` selects the particles of the interior statistic.
pub fn select_beams(
    del: &Delaunay,
    points: &[Vec3],
    radii: &[f64],
    cutoff: f64,
    interior: &[bool],
) -> (Vec<[u32; 2]>, BeamStats) {
    let edges = del.edges();
    let hull = del.hull_edges();
    let n = points.len();
    let mut beams = Vec::with_capacity(edges.len());
    let (mut dropped, mut dropped_on_hull) = (0, 0);
    let (mut sum_ratio, mut max_ratio) = (0.0, 0.0f64);
    let mut degree = vec![0u32; n];
    for e in &edges {
        let (i, j) = (e[0] as usize, e[1] as usize);
        let ratio = (points[i] - points[j]).norm() / (radii[i] + radii[j]);
        if ratio > cutoff {
            dropped += 1;
            if hull.binary_search(e).is_ok() {
                dropped_on_hull += 1;
            }
        } else {
            beams.push(*e);
            sum_ratio += ratio;
            max_ratio = max_ratio.max(ratio);
            degree[i] += 1;
            degree[j] += 1;
        }
    }
    let (mut deg_in, mut n_in) = (0u64, 0usize);
    for i in 0..n {
        if interior[i] {
            deg_in += degree[i] as u64;
            n_in += 1;
        }
    }
    let stats = BeamStats {
        cutoff,
        tetrahedra: del.tetrahedra().len(),
        delaunay_edges: edges.len(),
        hull_edges: hull.len(),
        dropped,
        dropped_on_hull,
        beams: beams.len(),
        beams_per_particle: beams.len() as f64 / n as f64,
        delaunay_edges_per_particle: edges.len() as f64 / n as f64,
        interior_beams_per_particle: if n_in > 0 {
            0.5 * deg_in as f64 / n_in as f64
        } else {
            0.0
        },
        interior_particles: n_in,
        length_ratio_mean: if beams.is_empty() {
            0.0
        } else {
            sum_ratio / beams.len() as f64
        },
        length_ratio_max: max_ratio,
        extra_beams: 0,
    };
    (beams, stats)
}

/// Adds a beam between every pair `i < j` that has none yet and whose centres lie within
/// `reach · (r_i + r_j)` (second neighbours of the Delaunay graph: a denser beam network,
/// issue 22), keeping `beams` sorted, and updates `stats` (counts, lengths, the interior
/// statistic). `box_sides` bounds the centres (for the cell list).
pub fn add_near_pairs(
    beams: Vec<[u32; 2]>,
    stats: &mut BeamStats,
    points: &[Vec3],
    radii: &[f64],
    box_sides: [f64; 3],
    reach: f64,
    interior: &[bool],
) -> Vec<[u32; 2]> {
    let n = points.len();
    let rmax = radii.iter().cloned().fold(0.0, f64::max);
    let near =
        super::cells::PackNeighbours::build(points, radii, box_sides, (reach - 1.0) * 2.0 * rmax);
    let mut all = beams;
    let had: std::collections::HashSet<[u32; 2]> = all.iter().copied().collect();
    let mut added = 0;
    for i in 0..n {
        for &j in near.row(i) {
            let (a, b) = (i as u32, j);
            if a < b && !had.contains(&[a, b]) {
                let ratio =
                    (points[i] - points[j as usize]).norm() / (radii[i] + radii[j as usize]);
                if ratio <= reach {
                    all.push([a, b]);
                    added += 1;
                }
            }
        }
    }
    all.sort_unstable();
    let mut degree = vec![0u32; n];
    let (mut sum_ratio, mut max_ratio) = (0.0, 0.0f64);
    for &[i, j] in &all {
        let (i, j) = (i as usize, j as usize);
        let ratio = (points[i] - points[j]).norm() / (radii[i] + radii[j]);
        sum_ratio += ratio;
        max_ratio = max_ratio.max(ratio);
        degree[i] += 1;
        degree[j] += 1;
    }
    let (mut deg_in, mut n_in) = (0u64, 0usize);
    for i in 0..n {
        if interior[i] {
            deg_in += degree[i] as u64;
            n_in += 1;
        }
    }
    stats.extra_beams = added;
    stats.beams = all.len();
    stats.beams_per_particle = all.len() as f64 / n as f64;
    stats.interior_beams_per_particle = if n_in > 0 {
        0.5 * deg_in as f64 / n_in as f64
    } else {
        0.0
    };
    if !all.is_empty() {
        stats.length_ratio_mean = sum_ratio / all.len() as f64;
    }
    stats.length_ratio_max = max_ratio;
    all
}
