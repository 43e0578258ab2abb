//! Body-frame extents sorted `a ≥ b ≥ c` (docs/shape.md).
//!
//! The extents are measured along the fixed body axes (x, y, z), not along principal axes: the
//! body frame moves with the body, so for a polytope or a DEM residue in its reference
//! configuration the axes are always defined. For a cloud of spheres the extent is that of the
//! union of spheres (centre extent plus the radii of the extreme spheres).

use crate::math::{Vec2, Vec3};

/// Extents of a planar body along x and y, sorted `a ≥ b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extents2 {
    /// Largest extent.
    pub a: f64,
    /// Smallest extent.
    pub b: f64,
}

impl Extents2 {
    /// Extents of a point set (a polygon's vertices).
    pub fn of_points(pts: &[Vec2]) -> Self {
        let (mut lo, mut hi) = (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY));
        for p in pts {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let d = hi - lo;
        Self {
            a: d.x.max(d.y),
            b: d.x.min(d.y),
        }
    }

    /// `b/a`.
    pub fn b_over_a(&self) -> f64 {
        self.b / self.a
    }
}

/// Extents of a solid along the body axes, sorted `a ≥ b ≥ c`, with the axis each came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extents3 {
    /// Largest extent.
    pub a: f64,
    /// Middle extent.
    pub b: f64,
    /// Smallest extent.
    pub c: f64,
    /// Body axes (0 = x, 1 = y, 2 = z) of `a`, `b`, `c` in that order.
    pub axes: [usize; 3],
}

impl Extents3 {
    /// Extents along x, y, z (unsorted) → sorted descriptor.
    pub fn from_xyz(d: Vec3) -> Self {
        let mut axes = [0usize, 1, 2];
        axes.sort_by(|&i, &j| d[j].total_cmp(&d[i]));
        Self {
            a: d[axes[0]],
            b: d[axes[1]],
            c: d[axes[2]],
            axes,
        }
    }

    /// Extents of a point set (polytope vertices).
    pub fn of_points(pts: &[Vec3]) -> Self {
        let (lo, hi) = bounds(pts.iter().map(|p| (*p, 0.0)));
        Self::from_xyz(hi - lo)
    }

    /// Extents of the union of spheres with `centres` and `radii`.
    pub fn of_spheres(centres: &[Vec3], radii: &[f64]) -> Self {
        debug_assert_eq!(centres.len(), radii.len());
        let (lo, hi) = bounds(centres.iter().copied().zip(radii.iter().copied()));
        Self::from_xyz(hi - lo)
    }

    /// `c/a`.
    pub fn c_over_a(&self) -> f64 {
        self.c / self.a
    }

    /// `b/a`.
    pub fn b_over_a(&self) -> f64 {
        self.b / self.a
    }

    /// The body axis of the smallest extent (the projection direction for `R`).
    pub fn smallest_axis(&self) -> usize {
        self.axes[2]
    }
}

fn bounds(items: impl Iterator<Item = (Vec3, f64)>) -> (Vec3, Vec3) {
    let (mut lo, mut hi) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
    for (p, r) in items {
        lo = lo.inf(&(p - Vec3::repeat(r)));
        hi = hi.sup(&(p + Vec3::repeat(r)));
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuboid_corners_give_sorted_extents() {
        let mut pts = Vec::new();
        for &x in &[0.0, 1.0] {
            for &y in &[0.0, 1.4] {
                for &z in &[0.0, 1.2] {
                    pts.push(Vec3::new(x, y, z));
                }
            }
        }
        let e = Extents3::of_points(&pts);
        assert_eq!((e.a, e.b, e.c), (1.4, 1.2, 1.0));
        assert_eq!(e.axes, [1, 2, 0]);
        assert_eq!(e.smallest_axis(), 0);
        assert!((e.c_over_a() - 1.0 / 1.4).abs() < 1e-15);
    }

    #[test]
    fn spheres_add_their_radii() {
        let c = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0)];
        let e = Extents3::of_spheres(&c, &[0.5, 0.25]);
        assert!((e.a - 1.75).abs() < 1e-15);
        assert!((e.b - 1.0).abs() < 1e-15);
    }

    #[test]
    fn rectangle_extents() {
        let r = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.4, 0.0),
            Vec2::new(1.4, 1.2),
            Vec2::new(0.0, 1.2),
        ];
        let e = Extents2::of_points(&r);
        assert!((e.b_over_a() - 1.2 / 1.4).abs() < 1e-15);
    }
}
