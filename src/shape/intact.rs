//! Intact-surface bookkeeping (docs/shape.md).
//!
//! * 3D meshes and polytopes: the area still carried by the six initial face normals, per face
//!   pair ([`IntactSurface`]); the pairs are named by the body axis they are normal to, sorted by
//!   the initial extents, so the `a` faces are the two smallest ends (`b0 × c0`).
//! * 2D curves: the length of the initial sides still within `δ` of their original line over the
//!   initial perimeter ([`flat_fraction`]).
//! * DEM: the particles of the initial outer layer (centre within one mean diameter of a face)
//!   still in the residue over their initial number ([`outer_layer`]).

use crate::math::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

/// A pair of opposite faces of the initial cuboid, named by the sorted extent they are normal to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FacePair {
    /// The two `b0 × c0` ends, normal to the longest axis (smallest faces).
    A,
    /// The two `a0 × c0` faces, normal to the middle axis.
    B,
    /// The two `a0 × b0` faces, normal to the shortest axis (largest faces).
    C,
}

impl FacePair {
    /// All three pairs in the order `a, b, c`.
    pub const ALL: [FacePair; 3] = [FacePair::A, FacePair::B, FacePair::C];

    /// The pair normal to body axis `axis`, given the initial body-axis order `axes_abc`
    /// (the body axes of `a0`, `b0`, `c0`, as in [`crate::shape::Extents3::axes`]).
    pub fn normal_to_axis(axis: usize, axes_abc: [usize; 3]) -> FacePair {
        if axis == axes_abc[0] {
            FacePair::A
        } else if axis == axes_abc[1] {
            FacePair::B
        } else {
            FacePair::C
        }
    }

    /// Lower-case name (`"a"`, `"b"`, `"c"`), as used in CSV columns and JSON keys.
    pub fn name(self) -> &'static str {
        match self {
            FacePair::A => "a",
            FacePair::B => "b",
            FacePair::C => "c",
        }
    }
}

/// Intact surface of a body: what is left on each initial face pair, and the reference `S0`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct IntactSurface {
    /// Intact measure left on the `a` faces (area, or particle count for the DEM).
    pub s_a: f64,
    /// Intact measure left on the `b` faces.
    pub s_b: f64,
    /// Intact measure left on the `c` faces.
    pub s_c: f64,
    /// The initial total (`S0`).
    pub s0: f64,
}

impl IntactSurface {
    /// Adds `amount` to face pair `pair`.
    pub fn add(&mut self, pair: FacePair, amount: f64) {
        match pair {
            FacePair::A => self.s_a += amount,
            FacePair::B => self.s_b += amount,
            FacePair::C => self.s_c += amount,
        }
    }

    /// The measure on one pair.
    pub fn get(&self, pair: FacePair) -> f64 {
        match pair {
            FacePair::A => self.s_a,
            FacePair::B => self.s_b,
            FacePair::C => self.s_c,
        }
    }

    /// `S = S_a + S_b + S_c`.
    pub fn total(&self) -> f64 {
        self.s_a + self.s_b + self.s_c
    }

    /// `S/S0` (0 if `S0` is zero).
    pub fn ratio(&self) -> f64 {
        if self.s0 > 0.0 {
            self.total() / self.s0
        } else {
            0.0
        }
    }

    /// Per-pair ratios `S_a/S0, S_b/S0, S_c/S0`.
    pub fn pair_ratios(&self) -> [f64; 3] {
        if self.s0 > 0.0 {
            [self.s_a / self.s0, self.s_b / self.s0, self.s_c / self.s0]
        } else {
            [0.0; 3]
        }
    }
}

/// A side of the initial polygon: a segment whose line it should stay near to count as intact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    /// Start point.
    pub p: Vec2,
    /// End point.
    pub q: Vec2,
}

/// Length of `curve` (closed polygon) lying within distance `delta` of one of the initial
/// `sides` (and within the side's own extent), divided by `p0` — the 2D flat fraction.
///
/// Each edge of the curve counts once even where the `δ`-bands of two sides overlap at a
/// corner (the covered parameter intervals are merged).
pub fn flat_fraction(curve: &[Vec2], sides: &[Side], delta: f64, p0: f64) -> f64 {
    let n = curve.len();
    let mut covered = 0.0;
    let mut intervals: Vec<(f64, f64)> = Vec::with_capacity(sides.len());
    for k in 0..n {
        let u = curve[k];
        let v = curve[(k + 1) % n];
        let len = (v - u).norm();
        if len == 0.0 {
            continue;
        }
        intervals.clear();
        for s in sides {
            let d = s.q - s.p;
            let l = d.norm();
            if l == 0.0 {
                continue;
            }
            let t = d / l;
            let nrm = Vec2::new(-t.y, t.x);
            // Signed distance and along-side coordinate at both ends of the edge.
            let (du, dv) = ((u - s.p).dot(&nrm), (v - s.p).dot(&nrm));
            let (tu, tv) = ((u - s.p).dot(&t), (v - s.p).dot(&t));
            let (mut lo, mut hi) = (0.0f64, 1.0f64);
            for (a, b, min, max) in [(du, dv, -delta, delta), (tu, tv, 0.0, l)] {
                // a + s (b − a) ∈ [min, max]
                let slope = b - a;
                if slope.abs() < 1e-300 {
                    if a < min || a > max {
                        hi = lo - 1.0;
                    }
                } else {
                    let (s1, s2) = ((min - a) / slope, (max - a) / slope);
                    lo = lo.max(s1.min(s2));
                    hi = hi.min(s1.max(s2));
                }
            }
            if hi > lo {
                intervals.push((lo, hi));
            }
        }
        intervals.sort_by(|x, y| x.0.total_cmp(&y.0));
        let (mut cur_lo, mut cur_hi, mut sum) = (f64::NAN, f64::NAN, 0.0);
        for &(lo, hi) in intervals.iter() {
            if cur_hi.is_nan() || lo > cur_hi {
                if !cur_hi.is_nan() {
                    sum += cur_hi - cur_lo;
                }
                cur_lo = lo;
                cur_hi = hi;
            } else {
                cur_hi = cur_hi.max(hi);
            }
        }
        if !cur_hi.is_nan() {
            sum += cur_hi - cur_lo;
        }
        covered += sum * len;
    }
    covered / p0
}

/// The initial outer layer of a DEM sample: particles whose centre lies within `thickness`
/// (one mean diameter) of a face of the box `[lo, hi]`.
pub fn outer_layer(centres: &[Vec3], lo: Vec3, hi: Vec3, thickness: f64) -> Vec<bool> {
    centres
        .iter()
        .map(|c| (0..3).any(|k| c[k] - lo[k] < thickness || hi[k] - c[k] < thickness))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect_sides(a: f64, b: f64) -> (Vec<Vec2>, Vec<Side>) {
        let v = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(a, 0.0),
            Vec2::new(a, b),
            Vec2::new(0.0, b),
        ];
        let s = (0..4)
            .map(|i| Side {
                p: v[i],
                q: v[(i + 1) % 4],
            })
            .collect();
        (v, s)
    }

    #[test]
    fn initial_rectangle_is_fully_flat() {
        let (v, s) = rect_sides(1.4, 1.2);
        let f = flat_fraction(&v, &s, 1e-6, 5.2);
        assert!((f - 1.0).abs() < 1e-14, "{f}");
    }

    #[test]
    fn shrunk_square_is_flat_only_within_delta() {
        let (_, s) = rect_sides(1.0, 1.0);
        // A square shrunk by 0.01 on every side: flat only if δ ≥ 0.01.
        let inner = vec![
            Vec2::new(0.01, 0.01),
            Vec2::new(0.99, 0.01),
            Vec2::new(0.99, 0.99),
            Vec2::new(0.01, 0.99),
        ];
        assert_eq!(flat_fraction(&inner, &s, 0.005, 4.0), 0.0);
        let f = flat_fraction(&inner, &s, 0.02, 4.0);
        assert!((f - 0.98 * 4.0 / 4.0).abs() < 1e-12, "{f}");
    }

    #[test]
    fn face_pairs_follow_sorted_axes() {
        // a0 along y, b0 along z, c0 along x.
        let axes = [1, 2, 0];
        assert_eq!(FacePair::normal_to_axis(1, axes), FacePair::A);
        assert_eq!(FacePair::normal_to_axis(2, axes), FacePair::B);
        assert_eq!(FacePair::normal_to_axis(0, axes), FacePair::C);
        let mut s = IntactSurface {
            s0: 4.0,
            ..Default::default()
        };
        s.add(FacePair::B, 1.0);
        s.add(FacePair::C, 1.0);
        assert_eq!(s.ratio(), 0.5);
        assert_eq!(s.pair_ratios(), [0.0, 0.25, 0.25]);
    }

    #[test]
    fn outer_layer_marks_particles_near_faces() {
        let c = [
            Vec3::new(0.5, 0.5, 0.5),
            Vec3::new(0.05, 0.5, 0.5),
            Vec3::new(0.5, 0.5, 0.95),
        ];
        let o = outer_layer(&c, Vec3::zeros(), Vec3::repeat(1.0), 0.1);
        assert_eq!(o, vec![false, true, true]);
    }
}
