//! Projection of a 3D body along the axis of its smallest extent and the circularity
//! `R = 4πA/P²` of the convex hull of the projected points (docs/shape.md; for the DEM the
//! paper uses the particle centres).

use super::extents::Extents3;
use super::hull::convex_hull_2d;
use super::polygon::{circularity, polygon_area, polygon_perimeter};
use crate::math::{Vec2, Vec3};

/// Projects `pts` along body axis `axis` (0 = x, 1 = y, 2 = z) onto the plane of the other two.
pub fn project_along_axis(pts: &[Vec3], axis: usize) -> Vec<Vec2> {
    let (i, j) = match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    pts.iter().map(|p| Vec2::new(p[i], p[j])).collect()
}

/// Circularity of the convex hull of `pts` projected along the axis of smallest extent
/// (extent taken from `pts` themselves). Returns 0 for a degenerate projection.
pub fn projected_circularity(pts: &[Vec3]) -> f64 {
    let axis = Extents3::of_points(pts).smallest_axis();
    hull_circularity(&project_along_axis(pts, axis))
}

/// Circularity of the convex hull of planar points (0 if the hull is degenerate).
pub fn hull_circularity(pts: &[Vec2]) -> f64 {
    let h = convex_hull_2d(pts);
    if h.len() < 3 {
        return 0.0;
    }
    circularity(polygon_area(&h), polygon_perimeter(&h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuboid_projects_onto_its_largest_face() {
        let mut pts = Vec::new();
        for &x in &[0.0, 1.4] {
            for &y in &[0.0, 1.2] {
                for &z in &[0.0, 1.0] {
                    pts.push(Vec3::new(x, y, z));
                }
            }
        }
        let r = projected_circularity(&pts);
        let exact = 4.0 * std::f64::consts::PI * 1.68 / (5.2 * 5.2);
        assert!((r - exact).abs() < 1e-14);
    }
}
