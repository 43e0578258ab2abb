//! Closed polygons in the plane: signed area (shoelace), perimeter, circularity, and the
//! checks that make a polygon admissible as the initial curve of a flow (simple, non-degenerate).
//!
//! Orientation tests use Shewchuk's adaptive exact predicates (`robust` crate), so the
//! self-intersection check gives the exact answer for the floating-point input.

use crate::math::Vec2;
use thiserror::Error;

/// Why a polygon is not admissible.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PolygonError {
    /// Fewer than three vertices.
    #[error("invalid polygon: {n} vertices given, at least 3 are needed")]
    TooFewVertices {
        /// Number of vertices given.
        n: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("invalid polygon: vertex {index} has a non-finite coordinate ({x}, {y})")]
    NonFinite {
        /// Zero-based vertex index.
        index: usize,
        /// x coordinate.
        x: f64,
        /// y coordinate.
        y: f64,
    },
    /// Two consecutive vertices coincide.
    #[error(
        "invalid polygon: vertices {i} and {j} coincide at ({x}, {y}); remove the repeated vertex"
    )]
    RepeatedVertex {
        /// First vertex index.
        i: usize,
        /// Second vertex index.
        j: usize,
        /// x coordinate.
        x: f64,
        /// y coordinate.
        y: f64,
    },
    /// Two non-adjacent edges intersect.
    #[error("invalid polygon: edge {e1} (vertices {e1}-{e1n}) intersects edge {e2} (vertices {e2}-{e2n}); the curve must be simple")]
    SelfIntersecting {
        /// First edge (starting vertex index).
        e1: usize,
        /// Its end vertex.
        e1n: usize,
        /// Second edge.
        e2: usize,
        /// Its end vertex.
        e2n: usize,
    },
    /// The coordinates are so large that the area (a product of two coordinates) or the
    /// perimeter squared overflows `f64`.
    #[error("invalid polygon: too large to be represented: with coordinates up to |{max_abs:e}| the area (a product of two coordinates) or the perimeter squared overflows f64 (largest {:.1e}); rescale the vertices (divide them by a common factor)", f64::MAX)]
    Overflow {
        /// The largest absolute coordinate.
        max_abs: f64,
    },
    /// The polygon is so small that its area (of the order of its extent squared) underflows
    /// the normal range of `f64`.
    #[error("invalid polygon: too small to be represented: its extent {extent:e} squared (the scale of its area) is below the smallest normal f64 ({:.1e}); rescale the vertices (multiply them by a common factor)", f64::MIN_POSITIVE)]
    TooSmall {
        /// The larger side of the bounding box.
        extent: f64,
    },
    /// Every vertex lies on one straight line.
    #[error("invalid polygon: all {n} vertices lie on one straight line (collinear), so the curve encloses zero area (area 0); give vertices that enclose a region")]
    Collinear {
        /// Number of vertices.
        n: usize,
    },
    /// The enclosed area is zero (or negligible against the perimeter squared).
    #[error("invalid polygon: area {area:e} is negligible (at most 1e-12 × perimeter² = {:e}, perimeter {perimeter:e}); the curve must enclose a region", 1e-12 * .perimeter * .perimeter)]
    ZeroArea {
        /// Signed area.
        area: f64,
        /// Perimeter.
        perimeter: f64,
    },
}

/// Signed area by the shoelace formula: positive for counter-clockwise vertex order.
pub fn polygon_area(pts: &[Vec2]) -> f64 {
    let n = pts.len();
    if n < 3 {
        return 0.0;
    }
    let mut s = 0.0;
    for i in 0..n {
        let p = pts[i];
        let q = pts[(i + 1) % n];
        s += p.x * q.y - q.x * p.y;
    }
    0.5 * s
}

/// Perimeter of the closed polygon.
pub fn polygon_perimeter(pts: &[Vec2]) -> f64 {
    let n = pts.len();
    if n < 2 {
        return 0.0;
    }
    (0..n).map(|i| (pts[(i + 1) % n] - pts[i]).norm()).sum()
}

/// Circularity `R = 4πA/P²` (1 for a circle, π/4 for a square).
pub fn circularity(area: f64, perimeter: f64) -> f64 {
    4.0 * std::f64::consts::PI * area.abs() / (perimeter * perimeter)
}

/// Exact orientation of `c` relative to the directed line `a → b`:
/// positive if counter-clockwise, negative if clockwise, zero if collinear.
pub fn orient2d(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    robust::orient2d(
        robust::Coord { x: a.x, y: a.y },
        robust::Coord { x: b.x, y: b.y },
        robust::Coord { x: c.x, y: c.y },
    )
}

fn on_segment(a: Vec2, b: Vec2, p: Vec2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether the closed segments `p1p2` and `q1q2` share a point (exact).
pub fn segments_intersect(p1: Vec2, p2: Vec2, q1: Vec2, q2: Vec2) -> bool {
    let d1 = orient2d(q1, q2, p1);
    let d2 = orient2d(q1, q2, p2);
    let d3 = orient2d(p1, p2, q1);
    let d4 = orient2d(p1, p2, q2);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment(q1, q2, p1))
        || (d2 == 0.0 && on_segment(q1, q2, p2))
        || (d3 == 0.0 && on_segment(p1, p2, q1))
        || (d4 == 0.0 && on_segment(p1, p2, q2))
}

/// The first pair of edges that make the closed polygon non-simple, if any (edges named by
/// their start vertex): two non-adjacent edges that touch, or two adjacent edges that fold
/// back onto each other.
pub fn first_self_intersection(pts: &[Vec2]) -> Option<(usize, usize)> {
    first_crossing(pts).or_else(|| first_spike(pts))
}

/// Non-adjacent edges that share a point. A sweep over x-sorted edge boxes,
/// `O(n log n + k)` for `k` box overlaps.
fn first_crossing(pts: &[Vec2]) -> Option<(usize, usize)> {
    let n = pts.len();
    if n < 4 {
        return None;
    }
    let mut order: Vec<usize> = (0..n).collect();
    let xmin = |i: usize| pts[i].x.min(pts[(i + 1) % n].x);
    let xmax = |i: usize| pts[i].x.max(pts[(i + 1) % n].x);
    order.sort_by(|&i, &j| xmin(i).total_cmp(&xmin(j)));
    let mut active: Vec<usize> = Vec::new();
    for &e in &order {
        let x0 = xmin(e);
        active.retain(|&f| xmax(f) >= x0);
        for &f in &active {
            let adjacent = (e + 1) % n == f || (f + 1) % n == e;
            if adjacent {
                continue;
            }
            if segments_intersect(pts[e], pts[(e + 1) % n], pts[f], pts[(f + 1) % n]) {
                return Some((e.min(f), e.max(f)));
            }
        }
        active.push(e);
    }
    None
}

/// Adjacent edges that fold back onto each other (a spike).
fn first_spike(pts: &[Vec2]) -> Option<(usize, usize)> {
    let n = pts.len();
    for i in 0..n {
        let a = pts[i];
        let b = pts[(i + 1) % n];
        let c = pts[(i + 2) % n];
        if orient2d(a, b, c) == 0.0 && (c - b).dot(&(a - b)) > 0.0 {
            return Some((i, (i + 1) % n));
        }
    }
    None
}

/// Refuses a polygon whose area or perimeter squared overflows `f64`, or whose extent squared
/// (the scale of its area) underflows its normal range: both would be misreported as a zero
/// area otherwise.
fn check_scale(pts: &[Vec2]) -> Result<(), PolygonError> {
    let area = polygon_area(pts);
    let perimeter = polygon_perimeter(pts);
    if !(area.is_finite() && (perimeter * perimeter).is_finite()) {
        let max_abs = pts
            .iter()
            .map(|p| p.x.abs().max(p.y.abs()))
            .fold(0.0, f64::max);
        return Err(PolygonError::Overflow { max_abs });
    }
    let (lo, hi) = pts.iter().fold(
        (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    );
    let extent = (hi.x - lo.x).max(hi.y - lo.y);
    if extent * extent < f64::MIN_POSITIVE {
        return Err(PolygonError::TooSmall { extent });
    }
    Ok(())
}

/// Whether every vertex lies on the line through the first two (exact; they differ).
fn all_collinear(pts: &[Vec2]) -> bool {
    pts[2..].iter().all(|&p| orient2d(pts[0], pts[1], p) == 0.0)
}

/// Checks that `pts` is an admissible simple closed polygon and returns it counter-clockwise.
///
/// Refused, in this order: fewer than 3 vertices, a non-finite coordinate, two consecutive
/// equal vertices, a size whose area overflows or underflows `f64` (rescale the vertices),
/// all vertices on one line (zero area), two edges that cross or touch, an area below
/// `1e-12 P²`, and an edge folding back onto its neighbour.
pub fn validate_simple_polygon(pts: &[Vec2]) -> Result<Vec<Vec2>, PolygonError> {
    let n = pts.len();
    if n < 3 {
        return Err(PolygonError::TooFewVertices { n });
    }
    for (index, p) in pts.iter().enumerate() {
        if !p.x.is_finite() || !p.y.is_finite() {
            return Err(PolygonError::NonFinite {
                index,
                x: p.x,
                y: p.y,
            });
        }
    }
    for i in 0..n {
        let j = (i + 1) % n;
        if pts[i] == pts[j] {
            return Err(PolygonError::RepeatedVertex {
                i,
                j,
                x: pts[i].x,
                y: pts[i].y,
            });
        }
    }
    check_scale(pts)?;
    if all_collinear(pts) {
        return Err(PolygonError::Collinear { n });
    }
    let crossing = |(e1, e2): (usize, usize)| PolygonError::SelfIntersecting {
        e1,
        e1n: (e1 + 1) % n,
        e2,
        e2n: (e2 + 1) % n,
    };
    if let Some(pair) = first_crossing(pts) {
        return Err(crossing(pair));
    }
    let area = polygon_area(pts);
    let perimeter = polygon_perimeter(pts);
    if area.abs() <= 1e-12 * perimeter * perimeter {
        return Err(PolygonError::ZeroArea { area, perimeter });
    }
    if let Some(pair) = first_spike(pts) {
        return Err(crossing(pair));
    }
    let mut out = pts.to_vec();
    if area < 0.0 {
        out.reverse();
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn rect(a: f64, b: f64) -> Vec<Vec2> {
        vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(a, 0.0),
            Vec2::new(a, b),
            Vec2::new(0.0, b),
        ]
    }

    #[test]
    fn square_circularity_is_pi_over_4() {
        let s = rect(1.0, 1.0);
        let r = circularity(polygon_area(&s), polygon_perimeter(&s));
        assert!((r - PI / 4.0).abs() < 1e-15);
    }

    #[test]
    fn rectangle_area_perimeter_and_circularity() {
        let s = rect(1.4, 1.2);
        assert!((polygon_area(&s) - 1.68).abs() < 1e-14);
        assert!((polygon_perimeter(&s) - 5.2).abs() < 1e-14);
        let r = circularity(1.68, 5.2);
        assert!((r - 4.0 * PI * 1.68 / 27.04).abs() < 1e-15);
    }

    #[test]
    fn regular_ngon_circularity_tends_to_one() {
        let mut last = 0.0;
        for n in [3usize, 4, 6, 12, 48, 400] {
            let pts: Vec<Vec2> = (0..n)
                .map(|k| {
                    let t = 2.0 * PI * k as f64 / n as f64;
                    Vec2::new(t.cos(), t.sin())
                })
                .collect();
            let r = circularity(polygon_area(&pts), polygon_perimeter(&pts));
            // Exact: R_n = π / (n tan(π/n)).
            let exact = PI / (n as f64 * (PI / n as f64).tan());
            assert!((r - exact).abs() < 1e-12, "n={n}: {r} vs {exact}");
            assert!(r > last);
            last = r;
        }
        assert!(1.0 - last < 3e-5);
    }

    #[test]
    fn clockwise_input_is_reoriented() {
        let mut s = rect(2.0, 1.0);
        s.reverse();
        assert!(polygon_area(&s) < 0.0);
        let v = validate_simple_polygon(&s).unwrap();
        assert!(polygon_area(&v) > 0.0);
    }

    #[test]
    fn bow_tie_is_rejected() {
        let s = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 1.0),
        ];
        assert!(matches!(
            validate_simple_polygon(&s),
            Err(PolygonError::SelfIntersecting { .. })
        ));
    }

    #[test]
    fn degenerate_inputs_are_rejected() {
        let two = vec![Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)];
        assert!(matches!(
            validate_simple_polygon(&two),
            Err(PolygonError::TooFewVertices { n: 2 })
        ));
        let line = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(2.0, 0.0),
        ];
        assert!(matches!(
            validate_simple_polygon(&line),
            Err(PolygonError::Collinear { n: 3 })
        ));
        // A sliver: not collinear, but its area is negligible against P².
        let sliver = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(2.0, 1e-13),
        ];
        assert!(matches!(
            validate_simple_polygon(&sliver),
            Err(PolygonError::ZeroArea { .. })
        ));
        let rep = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 1.0),
        ];
        assert!(matches!(
            validate_simple_polygon(&rep),
            Err(PolygonError::RepeatedVertex { i: 1, j: 2, .. })
        ));
        let nan = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(f64::NAN, 0.0),
            Vec2::new(0.0, 1.0),
        ];
        assert!(matches!(
            validate_simple_polygon(&nan),
            Err(PolygonError::NonFinite { index: 1, .. })
        ));
    }

    #[test]
    fn unrepresentable_sizes_and_collinear_points_are_named() {
        let square = |s: f64| {
            vec![
                Vec2::new(0.0, 0.0),
                Vec2::new(s, 0.0),
                Vec2::new(s, s),
                Vec2::new(0.0, s),
            ]
        };
        let e = validate_simple_polygon(&square(1e300)).unwrap_err();
        assert_eq!(e, PolygonError::Overflow { max_abs: 1e300 });
        assert!(e.to_string().contains("too large") && e.to_string().contains("rescale"));
        let e = validate_simple_polygon(&square(1e-300)).unwrap_err();
        assert_eq!(e, PolygonError::TooSmall { extent: 1e-300 });
        assert!(e.to_string().contains("too small") && e.to_string().contains("rescale"));
        // Both ends of the representable range still work.
        assert!(validate_simple_polygon(&square(1e150)).is_ok());
        assert!(validate_simple_polygon(&square(1e-150)).is_ok());
        // Four collinear points used to be reported as a self-intersection.
        let line: Vec<Vec2> = (0..4)
            .map(|k| Vec2::new(k as f64, 2.0 * k as f64))
            .collect();
        let e = validate_simple_polygon(&line).unwrap_err();
        assert_eq!(e, PolygonError::Collinear { n: 4 });
        assert!(e.to_string().contains("zero area"));
    }

    #[test]
    fn non_convex_simple_polygon_is_accepted() {
        // An L shape.
        let s = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 2.0),
            Vec2::new(0.0, 2.0),
        ];
        let v = validate_simple_polygon(&s).unwrap();
        assert!((polygon_area(&v) - 3.0).abs() < 1e-14);
    }
}
