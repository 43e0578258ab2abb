//! What a packing is: solid fraction, contact overlaps, wall penetration.
//!
//! **Solid fraction.** The box `[0, a0] × [0, b0] × [0, c0]` is the body; its walls confine
//! whole spheres (a sphere touches a wall when its *surface* reaches it, not its centre), so no
//! sphere sticks out beyond the residual wall penetration. The nominal solid fraction is
//! `φ = Σ V_i / (a0 b0 c0)`, `V_i = (4/3)π r_i³`, which the packer fixes exactly by choosing the
//! box from the drawn radii. The *net* solid fraction subtracts what is counted twice or lies
//! outside: the lens of every overlapping pair (radii `r1, r2`, centre distance `d`,
//! `h = r1 + r2 − d`)
//!
//! ```text
//! V_lens = π h² (d² + 2 d (r1 + r2) − 3 (r1 − r2)²) / (12 d)
//! ```
//!
//! and the cap `π h² (3r − h)/3` of a sphere penetrating a wall by `h` (triple overlaps are
//! neglected: they are of order `h³` per triple). It is the volume of the union of the spheres
//! inside the box over the box volume, to that order. [`solid_fraction_grid`] estimates the
//! same union volume by counting grid points, as an independent check and to measure the
//! *core* solid fraction away from the walls, where a wall cannot thin the packing.

use crate::dem::solid::cells::CellList;
use crate::math::Vec3;
use serde::Serialize;
use std::f64::consts::PI;

/// Contact and volume statistics of a packing.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, serde::Deserialize)]
pub struct PackingStats {
    /// Overlapping pairs.
    pub contacts: usize,
    /// Contacts per particle, `2 · contacts / N`.
    pub coordination: f64,
    /// Mean overlap `r_i + r_j − |x_i − x_j|` over overlapping pairs, as a fraction of ⟨d⟩.
    pub overlap_mean: f64,
    /// Largest overlap, as a fraction of ⟨d⟩.
    pub overlap_max: f64,
    /// Largest penetration of a sphere into a wall, as a fraction of ⟨d⟩.
    pub wall_penetration_max: f64,
    /// Nominal solid fraction `Σ V_i / V_box`.
    pub solid_fraction: f64,
    /// Net solid fraction: nominal minus pair lenses and wall caps, over `V_box`.
    pub solid_fraction_net: f64,
}

/// Volume of the lens common to spheres of radii `r1`, `r2` with centres `d` apart.
pub fn lens_volume(r1: f64, r2: f64, d: f64) -> f64 {
    let h = r1 + r2 - d;
    if h <= 0.0 {
        return 0.0;
    }
    if d <= (r1 - r2).abs() {
        let r = r1.min(r2);
        return 4.0 / 3.0 * PI * r * r * r;
    }
    PI * h * h * (d * d + 2.0 * d * (r1 + r2) - 3.0 * (r1 - r2) * (r1 - r2)) / (12.0 * d)
}

/// Volume of the cap of height `h` cut from a sphere of radius `r`.
pub fn cap_volume(r: f64, h: f64) -> f64 {
    let h = h.clamp(0.0, 2.0 * r);
    PI * h * h * (3.0 * r - h) / 3.0
}

/// Statistics of spheres `radii` at `x` in the box `[0, box_sides]`; `mean_diameter` is the
/// length unit of the overlap fractions.
pub fn packing_stats(
    x: &[Vec3],
    radii: &[f64],
    box_sides: [f64; 3],
    mean_diameter: f64,
) -> PackingStats {
    let n = x.len();
    let rmax = radii.iter().cloned().fold(0.0, f64::max);
    let cells = CellList::build(x, box_sides, 2.0 * rmax);
    let (mut contacts, mut sum, mut max, mut lens) = (0usize, 0.0, 0.0f64, 0.0);
    let (mut pen_max, mut caps, mut vol) = (0.0f64, 0.0, 0.0);
    for i in 0..n {
        let (p, ri) = (x[i], radii[i]);
        vol += 4.0 / 3.0 * PI * ri * ri * ri;
        cells.for_each_near(&p, |j| {
            if j > i {
                let d = (x[j] - p).norm();
                let h = ri + radii[j] - d;
                if h > 0.0 {
                    contacts += 1;
                    sum += h;
                    max = max.max(h);
                    lens += lens_volume(ri, radii[j], d);
                }
            }
        });
        for k in 0..3 {
            for h in [ri - p[k], p[k] + ri - box_sides[k]] {
                if h > 0.0 {
                    pen_max = pen_max.max(h);
                    caps += cap_volume(ri, h);
                }
            }
        }
    }
    let vbox = box_sides[0] * box_sides[1] * box_sides[2];
    PackingStats {
        contacts,
        coordination: if n > 0 {
            2.0 * contacts as f64 / n as f64
        } else {
            0.0
        },
        overlap_mean: if contacts > 0 {
            sum / contacts as f64 / mean_diameter
        } else {
            0.0
        },
        overlap_max: max / mean_diameter,
        wall_penetration_max: pen_max / mean_diameter,
        solid_fraction: vol / vbox,
        solid_fraction_net: (vol - lens - caps) / vbox,
    }
}

/// Fraction of the region `[lo, hi]` covered by the union of the spheres, estimated on a
/// cell-centred grid of spacing `h` (error of order `h/⟨d⟩` times the surface-to-volume ratio
/// of the spheres, with cancellations; about 1e-3 at `h = ⟨d⟩/20`).
pub fn solid_fraction_grid(
    x: &[Vec3],
    radii: &[f64],
    box_sides: [f64; 3],
    lo: Vec3,
    hi: Vec3,
    h: f64,
) -> f64 {
    let rmax = radii.iter().cloned().fold(0.0, f64::max);
    let cells = CellList::build(x, box_sides, 2.0 * rmax);
    let m: Vec<usize> = (0..3)
        .map(|k| (((hi[k] - lo[k]) / h).round() as usize).max(1))
        .collect();
    let step: Vec<f64> = (0..3).map(|k| (hi[k] - lo[k]) / m[k] as f64).collect();
    use rayon::prelude::*;
    let inside: usize = (0..m[2])
        .into_par_iter()
        .map(|iz| {
            let mut count = 0usize;
            for iy in 0..m[1] {
                for ix in 0..m[0] {
                    let q = Vec3::new(
                        lo[0] + (ix as f64 + 0.5) * step[0],
                        lo[1] + (iy as f64 + 0.5) * step[1],
                        lo[2] + (iz as f64 + 0.5) * step[2],
                    );
                    let mut hit = false;
                    cells.for_each_near(&q, |j| {
                        if !hit && (x[j] - q).norm_squared() < radii[j] * radii[j] {
                            hit = true;
                        }
                    });
                    count += hit as usize;
                }
            }
            count
        })
        .sum();
    inside as f64 / (m[0] * m[1] * m[2]) as f64
}

/// Solid fraction against the distance `s` to the nearest wall: the box is sampled on a
/// cell-centred grid of spacing `h`, every grid point is binned by `s` (bins of width `bin`
/// up to `s_max`), and each bin reports the fraction of its points inside a sphere.
/// Returns `(s at the bin centre, solid fraction, grid points in the bin)`.
pub fn solid_fraction_profile(
    x: &[Vec3],
    radii: &[f64],
    box_sides: [f64; 3],
    h: f64,
    bin: f64,
    s_max: f64,
) -> Vec<(f64, f64, usize)> {
    use rayon::prelude::*;
    let rmax = radii.iter().cloned().fold(0.0, f64::max);
    let cells = CellList::build(x, box_sides, 2.0 * rmax);
    let nbins = ((s_max / bin).ceil() as usize).max(1);
    let m: Vec<usize> = (0..3)
        .map(|k| ((box_sides[k] / h).round() as usize).max(1))
        .collect();
    let step: Vec<f64> = (0..3).map(|k| box_sides[k] / m[k] as f64).collect();
    let counts: Vec<(Vec<usize>, Vec<usize>)> = (0..m[2])
        .into_par_iter()
        .map(|iz| {
            let (mut hit, mut all) = (vec![0usize; nbins], vec![0usize; nbins]);
            for iy in 0..m[1] {
                for ix in 0..m[0] {
                    let q = Vec3::new(
                        (ix as f64 + 0.5) * step[0],
                        (iy as f64 + 0.5) * step[1],
                        (iz as f64 + 0.5) * step[2],
                    );
                    let s = (0..3)
                        .map(|k| q[k].min(box_sides[k] - q[k]))
                        .fold(f64::INFINITY, f64::min);
                    let b = (s / bin) as usize;
                    if b >= nbins {
                        continue;
                    }
                    all[b] += 1;
                    let mut inside = false;
                    cells.for_each_near(&q, |j| {
                        if !inside && (x[j] - q).norm_squared() < radii[j] * radii[j] {
                            inside = true;
                        }
                    });
                    hit[b] += inside as usize;
                }
            }
            (hit, all)
        })
        .collect();
    let (mut hit, mut all) = (vec![0usize; nbins], vec![0usize; nbins]);
    for (h1, a1) in counts {
        for b in 0..nbins {
            hit[b] += h1[b];
            all[b] += a1[b];
        }
    }
    (0..nbins)
        .filter(|&b| all[b] > 0)
        .map(|b| {
            (
                (b as f64 + 0.5) * bin,
                hit[b] as f64 / all[b] as f64,
                all[b],
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lens_of_equal_spheres_matches_two_caps() {
        // Two unit spheres at distance d: the lens is two caps of height h/2.
        let d = 1.6;
        let cap = cap_volume(1.0, (2.0 - d) / 2.0);
        assert!((lens_volume(1.0, 1.0, d) - 2.0 * cap).abs() < 1e-14);
        assert_eq!(lens_volume(1.0, 1.0, 2.5), 0.0);
    }

    #[test]
    fn grid_estimate_of_one_sphere() {
        let x = [Vec3::new(1.0, 1.0, 1.0)];
        let f = solid_fraction_grid(&x, &[0.8], [2.0; 3], Vec3::zeros(), Vec3::repeat(2.0), 0.02);
        let exact = 4.0 / 3.0 * PI * 0.512 / 8.0;
        assert!((f - exact).abs() < 2e-3 * exact, "{f} vs {exact}");
    }
}
