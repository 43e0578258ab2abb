//! The shape descriptors of docs/shape.md for a DEM residue (the largest fragment of a body hit
//! again and again, docs/dem.md §7), evaluated in its **reference configuration**: the residue is
//! a subset of the initial sample's particles at their initial positions, so its frame is the
//! initial cuboid's (`a0 ≥ b0 ≥ c0` along x, y, z) and always defined.
//!
//! * `m_r = M_residue / M_0`, `μ = 1 − m_r`.
//! * `a ≥ b ≥ c`: the extents of the **bounding box of the union of spheres along the body
//!   axes** x, y, z, sorted (the paper: "computed from the bounding box"; docs/shape.md). The
//!   other reading, the extents of the union of spheres along its **principal axes** (the
//!   eigenvectors of the centres' second-moment tensor), is recorded beside it
//!   (`c_over_a_pca`, `b_over_a_pca`) so the two can be compared on every row; they agree on
//!   the initial cuboid (its principal axes are the box axes) and part as the residue rounds
//!   off and turns (measured in `validation/dem/sequences/RESULTS.md`).
//! * `R = 4πA/P²` of the convex hull of the particle **centres** projected along the body
//!   axis of the smallest extent (the paper's definition, `paper.toml [shape] circularity`).
//! * `S/S0`: particles of the initial outer layer (`Sample::outer`, centre within one mean
//!   diameter of a face) still in the residue over their initial number (the `detached`
//!   reading: a particle is intact until it leaves). Two other readings ([`IntactReadings`],
//!   issue 23) are recorded beside it: `undamaged` (an outer-layer particle counts while every
//!   one of its initial beams is intact) and `first_layer` (S0 = the particles whose sphere
//!   touches a face plane of the initial box, gap ≤ [`FIRST_LAYER_TOL`] mean diameters; one
//!   counts while it is in the residue).

use crate::dem::solid::sample::Sample;
use crate::math::Vec3;
use crate::shape::{Descriptors, Extents3};
use serde::{Deserialize, Serialize};

/// The initial body a residue is measured against: its mass and outer-layer count.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// Mass of the initial body `M_0` \[kg\].
    pub mass: f64,
    /// Particles of the initial outer layer (`S0`).
    pub outer: usize,
}

impl Reference {
    /// The reference of an initial (unhit) sample.
    pub fn of(sample: &Sample) -> Self {
        Self {
            mass: sample.total_mass(),
            outer: sample.outer.iter().filter(|&&o| o).count(),
        }
    }
}

/// The descriptors of one residue (docs/shape.md, DEM).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResidueShape {
    /// Residual mass fraction `M_residue / M_0`.
    pub m_r: f64,
    /// Relative abraded mass `1 − m_r`.
    pub mu: f64,
    /// Bounding-box extents of the union of spheres along the body axes, sorted `a ≥ b ≥ c` \[m\].
    pub a: f64,
    /// See `a` \[m\].
    pub b: f64,
    /// See `a` \[m\].
    pub c: f64,
    /// The descriptors: `c/a`, `b/a` of the body-axis bounding box, the circularity of the
    /// hull of the centres projected along the axis of smallest extent, the outer layer's
    /// `S/S0` (the `detached` reading).
    pub shape: Descriptors,
    /// `c/a` of the extents along the principal axes of the centres (the other reading).
    pub c_over_a_pca: f64,
    /// `b/a` of the extents along the principal axes of the centres.
    pub b_over_a_pca: f64,
}

/// The descriptors of `residue` (in its reference configuration) against the initial body.
pub fn describe(residue: &Sample, reference: &Reference) -> ResidueShape {
    let centres: Vec<Vec3> = (0..residue.len()).map(|i| residue.position(i)).collect();
    let ext = Extents3::of_spheres(&centres, &residue.radii);
    let m_r = residue.total_mass() / reference.mass;
    let outer = residue.outer.iter().filter(|&&o| o).count();
    let s_over_s0 = if reference.outer > 0 {
        outer as f64 / reference.outer as f64
    } else {
        0.0
    };
    let pca = principal_extents(&centres, &residue.radii);
    ResidueShape {
        m_r,
        mu: 1.0 - m_r,
        a: ext.a,
        b: ext.b,
        c: ext.c,
        shape: Descriptors::of_solid(&centres, &ext, s_over_s0),
        c_over_a_pca: pca.c_over_a(),
        b_over_a_pca: pca.b_over_a(),
    }
}

/// The gap below which a sphere touches a face plane of the initial box, in mean diameters:
/// the `first_layer` reading of `S0`. On the 2,000-particle packings the gaps of the wall
/// particles bunch at ≤ 0 (pressed against the wall: 675 of 2,000 on pack 2), and 0.05 adds
/// the 15 within a twentieth of a diameter (690; 747 in the one-diameter outer layer).
pub const FIRST_LAYER_TOL: f64 = 0.05;

/// The initial body's data for the other readings of `S/S0`, per particle of the initial
/// sample: its number of beams, and whether its sphere touches a face plane.
#[derive(Debug, Clone, PartialEq)]
pub struct IntactReadings {
    /// Intact beams of each initial particle.
    pub beams0: Vec<u32>,
    /// Whether each initial particle is in the first layer ([`FIRST_LAYER_TOL`]).
    pub first_layer: Vec<bool>,
    /// `S0` of the `undamaged` reading: the outer-layer particles.
    pub outer0: usize,
    /// `S0` of the `first_layer` reading.
    pub first0: usize,
}

/// Intact beams of every particle of `s`.
fn intact_beam_counts(s: &Sample) -> Vec<u32> {
    let mut n = vec![0u32; s.len()];
    let mut broken = s.broken.iter().peekable();
    for (b, &[i, j]) in s.beams.iter().enumerate() {
        if broken.peek().is_some_and(|&&k| k as usize == b) {
            broken.next();
            continue;
        }
        n[i as usize] += 1;
        n[j as usize] += 1;
    }
    n
}

impl IntactReadings {
    /// The readings' data of the initial (unhit) sample: the box `[0, box_sides]`.
    pub fn of(sample: &Sample) -> Self {
        let d = 2.0 * sample.radii.iter().sum::<f64>() / sample.len().max(1) as f64;
        let first_layer: Vec<bool> = (0..sample.len())
            .map(|i| {
                let (p, r) = (sample.positions[i], sample.radii[i]);
                (0..3).any(|k| {
                    let gap = (p[k] - r).min(sample.box_sides[k] - p[k] - r);
                    gap <= FIRST_LAYER_TOL * d
                })
            })
            .collect();
        Self {
            beams0: intact_beam_counts(sample),
            first0: first_layer.iter().filter(|&&f| f).count(),
            first_layer,
            outer0: sample.outer.iter().filter(|&&o| o).count(),
        }
    }

    /// `(undamaged, first_layer)` `S/S0` of `residue`, whose particle `k` is particle
    /// `orig[k]` of the initial sample (0 where `S0` is empty).
    pub fn of_residue(&self, residue: &Sample, orig: &[u32]) -> (f64, f64) {
        let beams = intact_beam_counts(residue);
        let mut undamaged = 0usize;
        let mut first = 0usize;
        for (k, &o) in orig.iter().enumerate() {
            let o = o as usize;
            if residue.outer[k] && beams[k] == self.beams0[o] {
                undamaged += 1;
            }
            if self.first_layer[o] {
                first += 1;
            }
        }
        let ratio = |n: usize, n0: usize| if n0 > 0 { n as f64 / n0 as f64 } else { 0.0 };
        (ratio(undamaged, self.outer0), ratio(first, self.first0))
    }
}

/// Extents of the union of spheres along the principal axes of their centres (eigenvectors
/// of the second-moment tensor about the centroid), sorted.
fn principal_extents(centres: &[Vec3], radii: &[f64]) -> Extents3 {
    let n = centres.len() as f64;
    let mean = centres.iter().fold(Vec3::zeros(), |s, p| s + p) / n;
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    for p in centres {
        let d = p - mean;
        m += d * d.transpose();
    }
    let eig = nalgebra::SymmetricEigen::new(m / n);
    let mut lo = Vec3::repeat(f64::INFINITY);
    let mut hi = Vec3::repeat(f64::NEG_INFINITY);
    for (p, r) in centres.iter().zip(radii) {
        let q = eig.eigenvectors.transpose() * (p - mean);
        lo = lo.inf(&q.add_scalar(-r));
        hi = hi.sup(&q.add_scalar(*r));
    }
    Extents3::from_xyz(hi - lo)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lattice(nx: usize, ny: usize, nz: usize) -> Sample {
        crate::dem::solid::lattice::lattice_sample(&crate::dem::solid::lattice::LatticeParams::new(
            nx, ny, nz, 1,
        ))
    }

    #[test]
    fn a_whole_cuboid_has_its_box_ratios_and_all_of_its_surface() {
        let s = lattice(14, 12, 10);
        let d = describe(&s, &Reference::of(&s));
        assert_eq!(d.m_r, 1.0);
        assert_eq!(d.mu, 0.0);
        assert_eq!(d.shape.s_over_s0, 1.0);
        // Jittered lattice: extents within a radius of the box.
        assert!(
            (d.shape.solid_c_over_a() - 10.0 / 14.0).abs() < 0.03,
            "{}",
            d.shape.solid_c_over_a()
        );
        assert!(
            (d.shape.b_over_a - 12.0 / 14.0).abs() < 0.03,
            "{}",
            d.shape.b_over_a
        );
        assert!((d.c_over_a_pca - d.shape.solid_c_over_a()).abs() < 0.03);
        assert!((d.b_over_a_pca - d.shape.b_over_a).abs() < 0.03);
        // Hull of the centres of a 14 x 12 face: a rectangle of sides 13 : 11 spacings.
        let r_rect = 4.0 * std::f64::consts::PI * 13.0 * 11.0 / (2.0 * 24.0f64).powi(2);
        assert!(
            (d.shape.r - r_rect).abs() < 0.02,
            "{} vs {r_rect}",
            d.shape.r
        );
    }

    #[test]
    fn a_residue_counts_its_mass_and_the_outer_particles_it_kept() {
        let s = lattice(6, 6, 6);
        let r0 = Reference::of(&s);
        let keep: Vec<u32> = (0..s.len() as u32).filter(|&i| i % 2 == 0).collect();
        let broken = vec![false; s.beams.len()];
        let res = s.residue(&keep, &broken);
        let d = describe(&res, &r0);
        let outer_kept = keep.iter().filter(|&&i| s.outer[i as usize]).count();
        assert!((d.shape.s_over_s0 - outer_kept as f64 / r0.outer as f64).abs() < 1e-15);
        assert!((d.m_r - res.total_mass() / s.total_mass()).abs() < 1e-15);
        assert_eq!(d.mu, 1.0 - d.m_r);
    }

    #[test]
    fn the_other_readings_count_damage_and_the_first_layer() {
        let s = lattice(6, 6, 6);
        let ir = IntactReadings::of(&s);
        let all: Vec<u32> = (0..s.len() as u32).collect();
        // The whole body: both readings 1.
        assert_eq!(ir.of_residue(&s, &all), (1.0, 1.0));
        // The first layer is within the outer layer (a sphere touching a face has its centre
        // within one diameter of it) and not empty.
        assert!(ir.first0 > 0 && ir.first0 <= ir.outer0);
        for i in 0..s.len() {
            assert!(!ir.first_layer[i] || s.outer[i]);
        }
        // Break one beam of an outer particle: it is damaged, the detached count keeps it.
        let b = (0..s.beams.len())
            .find(|&b| s.outer[s.beams[b][0] as usize])
            .unwrap();
        let [i, j] = s.beams[b];
        let mut broken = vec![false; s.beams.len()];
        broken[b] = true;
        let res = s.residue(&all, &broken);
        let damaged = [i, j].iter().filter(|&&k| s.outer[k as usize]).count();
        let (u, f) = ir.of_residue(&res, &all);
        assert!((u - (ir.outer0 - damaged) as f64 / ir.outer0 as f64).abs() < 1e-15);
        assert_eq!(f, 1.0);
        assert_eq!(describe(&res, &Reference::of(&s)).shape.s_over_s0, 1.0);
    }
}
