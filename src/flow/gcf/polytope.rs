//! Geometry of the fixed-normal polytope `P(h) = {x : n_i·x ≤ h_i}` from the convex hull of its
//! dual points `p_i = n_i / h_i` (origin strictly inside, so `h_i > 0`).
//!
//! Polarity: a facet `i` is active iff `p_i` is a hull vertex; a hull triangle `(i, j, k)` is a
//! polytope vertex `x` with `n_i·x = h_i, n_j·x = h_j, n_k·x = h_k` (Cramer:
//! `x = [h_i (n_j×n_k) + h_j (n_k×n_i) + h_k (n_i×n_j)] / n_i·(n_j×n_k)`); a hull edge `(i, j)` is
//! the polytope edge between the two triangles on either side.
//!
//! Facet areas `A_i` (shoelace in the facet plane) and the exact sparse Jacobian of the
//! areas. Moving plane `j` by `δ` moves the edge line `ij` inside facet `i` by `δ / sin θ_ij`
//! (`θ_ij` the angle between the normals), so for neighbours
//!
//! `∂A_i/∂h_j = L_ij / sin θ_ij`  (`L_ij` the shared edge length; `> 0`, symmetric: `∂²V/∂h_i∂h_j`),
//!
//! and moving plane `i` itself moves its edge line `ij` by `−cot θ_ij · δ`, so
//!
//! `∂A_i/∂h_i = −Σ_j L_ij cot θ_ij`.
//!
//! Both follow from `A_i = ½ Σ_j L_ij d_ij` with `d_ij = (h_j − cos θ_ij h_i)/sin θ_ij` the
//! in-plane distance of the edge line from the foot `h_i n_i`; hence Euler's identity for the
//! degree-2 homogeneous `A_i(h)`: `Σ_j (∂A_i/∂h_j) h_j = 2A_i`, and `∂V/∂h_i = A_i`,
//! `V = (1/3) Σ h_i A_i` (Minkowski; see Schneider, *Convex Bodies*, 2nd ed., §5.1).

use super::hull::{Hull3, HullError};
use crate::math::Vec3;

/// One polytope edge: between facets `i < j`, of length `len`, normals at angle `θ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// First facet (normal index).
    pub i: u32,
    /// Second facet.
    pub j: u32,
    /// Edge length `L_ij`.
    pub len: f64,
    /// `sin θ_ij`.
    pub sin: f64,
    /// `cos θ_ij`.
    pub cos: f64,
}

/// The geometry of `P(h)`.
#[derive(Debug, Clone)]
pub struct Geometry {
    /// Polytope vertices, one per hull triangle (a vertex where more than three facets meet
    /// appears several times).
    pub vertices: Vec<Vec3>,
    /// Facet areas `A_i` per normal (0 for an inactive normal).
    pub area: Vec<f64>,
    /// Edges (one per hull edge).
    pub edges: Vec<Edge>,
    /// Whether each normal's facet is active (its dual point is a hull vertex).
    pub active: Vec<bool>,
}

/// Dual points `n_i / h_i`.
pub fn dual_points(n: &[Vec3], h: &[f64]) -> Vec<Vec3> {
    n.iter().zip(h).map(|(n, &h)| n / h).collect()
}

/// The vertex where planes `i, j, k` meet.
#[inline]
pub fn plane_vertex(n: &[Vec3], h: &[f64], i: usize, j: usize, k: usize) -> Vec3 {
    let (ni, nj, nk) = (&n[i], &n[j], &n[k]);
    let (cjk, cki, cij) = (nj.cross(nk), nk.cross(ni), ni.cross(nj));
    (cjk * h[i] + cki * h[j] + cij * h[k]) / ni.dot(&cjk)
}

impl Geometry {
    /// Geometry from the normals, the support numbers and the hull of the dual points.
    pub fn new(n: &[Vec3], h: &[f64], hull: &Hull3) -> Geometry {
        let vertices: Vec<Vec3> = hull
            .tris
            .iter()
            .map(|t| plane_vertex(n, h, t[0] as usize, t[1] as usize, t[2] as usize))
            .collect();
        let mut area = vec![0.0; n.len()];
        let active = hull.vertex_mask(n.len());
        let mut edges = Vec::with_capacity(3 * hull.tris.len() / 2);
        for (t, tri) in hull.tris.iter().enumerate() {
            for k in 0..3 {
                let s = hull.adj[t][k] as usize;
                let (u, w) = (tri[k] as usize, tri[(k + 1) % 3] as usize);
                let (xt, xs) = (&vertices[t], &vertices[s]);
                // Facet w: its boundary runs x_t → x_s (counter-clockwise about n_w).
                let c = n[w] * h[w];
                area[w] += 0.5 * n[w].dot(&(xt - c).cross(&(xs - c)));
                if s > t {
                    let (i, j) = (u.min(w), u.max(w));
                    let cr = n[i].cross(&n[j]);
                    edges.push(Edge {
                        i: i as u32,
                        j: j as u32,
                        len: (xt - xs).norm(),
                        sin: cr.norm(),
                        cos: n[i].dot(&n[j]),
                    });
                }
            }
        }
        Geometry {
            vertices,
            area,
            edges,
            active,
        }
    }

    /// Builds the hull of the dual points and the geometry.
    pub fn from_scratch(n: &[Vec3], h: &[f64]) -> Result<(Hull3, Geometry), HullError> {
        let hull = Hull3::build(&dual_points(n, h))?;
        let g = Geometry::new(n, h, &hull);
        Ok((hull, g))
    }

    /// `V = (1/3) Σ h_i A_i`.
    pub fn volume(&self, h: &[f64]) -> f64 {
        self.area.iter().zip(h).map(|(a, h)| a * h).sum::<f64>() / 3.0
    }

    /// Total surface area `Σ A_i`.
    pub fn surface_area(&self) -> f64 {
        self.area.iter().sum()
    }

    /// Number of active facets.
    pub fn active_count(&self) -> usize {
        self.active.iter().filter(|&&a| a).count()
    }

    /// The Jacobian `∂A_i/∂h_j` as (row, column, value) triplets: both off-diagonal entries of
    /// every edge and one diagonal entry per active facet.
    pub fn jacobian(&self) -> (Vec<f64>, Vec<(u32, u32, f64)>) {
        let mut diag = vec![0.0; self.area.len()];
        let mut off = Vec::with_capacity(2 * self.edges.len());
        for e in &self.edges {
            if e.sin <= 0.0 {
                continue;
            }
            let v = e.len / e.sin;
            off.push((e.i, e.j, v));
            let cot = e.len * e.cos / e.sin;
            diag[e.i as usize] -= cot;
            diag[e.j as usize] -= cot;
        }
        (diag, off)
    }

    /// `Σ_j (∂A_i/∂h_j) h_j` for every facet (Euler's identity says `2A_i`).
    pub fn euler_sums(&self, h: &[f64]) -> Vec<f64> {
        let (diag, off) = self.jacobian();
        let mut s: Vec<f64> = diag.iter().zip(h).map(|(d, h)| d * h).collect();
        for &(i, j, v) in &off {
            s[i as usize] += v * h[j as usize];
            s[j as usize] += v * h[i as usize];
        }
        s
    }
}

/// Volume of the convex hull of `pts` by tetrahedra from their centroid (an independent check
/// of `V = (1/3) Σ h_i A_i`).
pub fn hull_volume(pts: &[Vec3]) -> Result<f64, HullError> {
    let hull = Hull3::build(pts)?;
    let c = pts.iter().sum::<Vec3>() / pts.len() as f64;
    Ok(hull
        .tris
        .iter()
        .map(|t| {
            let (a, b, d) = (
                pts[t[0] as usize] - c,
                pts[t[1] as usize] - c,
                pts[t[2] as usize] - c,
            );
            a.dot(&b.cross(&d)) / 6.0
        })
        .sum())
}

/// Largest accepted `|coordinate|` of a `--polytope` vertex.
pub const MAX_COORDINATE: f64 = 1e50;

/// Smallest accepted extent (largest side of the bounding box) of a `--polytope`: the exact
/// orientation tests multiply three lengths, which underflow `f64` for tiny bodies (a
/// `1e-300` tetrahedron was reported as "coplanar"); `1e-50` mirrors [`MAX_COORDINATE`] (the
/// dual points `n/h` of a body of size `L` have size `1/L`).
pub const MIN_EXTENT: f64 = 1e-50;

/// The first vertex that repeats an earlier one, as `(earlier, later)`.
fn first_repeat(vertices: &[[f64; 3]]) -> Option<(usize, usize)> {
    let mut order: Vec<usize> = (0..vertices.len()).collect();
    // `+ 0.0` turns −0 into +0, so that equal points sort next to each other.
    let key = |i: &usize| vertices[*i].map(|x| x + 0.0);
    order.sort_by(|a, b| {
        let (p, q) = (key(a), key(b));
        (0..3)
            .map(|k| p[k].total_cmp(&q[k]))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.cmp(b))
    });
    order
        .windows(2)
        .filter(|w| vertices[w[0]] == vertices[w[1]])
        .map(|w| (w[0].min(w[1]), w[0].max(w[1])))
        .min_by_key(|&(i, j)| (j, i))
}

/// Checks that `vertices` are the vertices of a convex polytope with interior: at least four,
/// finite, `|coordinate| ≤ MAX_COORDINATE`, no vertex given twice, extent `≥ MIN_EXTENT`,
/// not coplanar, and each a vertex of their convex hull (exact predicates). The error names
/// what is wrong (and the vertex).
pub fn validate_convex(vertices: &[[f64; 3]]) -> Result<(), crate::error::InputError> {
    use crate::error::InputError;
    if vertices.len() < 4 {
        return Err(InputError::new(
            "polytope",
            format!("{} vertices", vertices.len()),
            "needs at least 4 vertices",
        ));
    }
    let pts: Vec<Vec3> = vertices
        .iter()
        .map(|v| Vec3::new(v[0], v[1], v[2]))
        .collect();
    if let Some(k) = pts.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
        return Err(InputError::new(
            "polytope",
            format!("vertex {k} = {:?}", vertices[k]),
            "every coordinate must be finite",
        ));
    }
    // The exact predicates multiply coordinates to the third power (orient3d): beyond 1e50 the
    // products overflow f64 and every test would fail as "not convex".
    if let Some(k) = pts
        .iter()
        .position(|p| p.iter().any(|x| x.abs() > MAX_COORDINATE))
    {
        return Err(InputError::new(
            "polytope",
            format!("vertex {k} = {:?}", vertices[k]),
            format!(
                "every |coordinate| must be at most {MAX_COORDINATE:e} (lengths are in units of \
                 the body: rescale the vertices)"
            ),
        ));
    }
    if let Some((i, j)) = first_repeat(vertices) {
        return Err(InputError::new(
            "polytope",
            format!("vertex {j} = {:?}", vertices[j]),
            format!("repeats vertex {i}: every vertex must be given once; remove the repeat"),
        ));
    }
    let extent = (0..3)
        .map(|k| {
            let (lo, hi) = pts
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p[k]), hi.max(p[k]))
                });
            hi - lo
        })
        .fold(0.0, f64::max);
    if extent < MIN_EXTENT {
        return Err(InputError::new(
            "polytope",
            format!("{} vertices of extent {extent:e}", pts.len()),
            format!(
                "too small to be represented: below an extent of {MIN_EXTENT:e} the orientation \
                 tests (products of three lengths) underflow f64; rescale the vertices (lengths \
                 are in units of the body)"
            ),
        ));
    }
    let hull = Hull3::build(&pts).map_err(|_| {
        InputError::new(
            "polytope",
            format!("{} vertices", pts.len()),
            "the vertices are coplanar: the polytope must have an interior",
        )
    })?;
    let mask = hull.vertex_mask(pts.len());
    if let Some(k) = mask.iter().position(|&m| !m) {
        return Err(InputError::new(
            "polytope",
            format!("vertex {k} = {:?}", vertices[k]),
            "lies inside (or on a face of) the convex hull of the others: the polytope is not convex",
        ));
    }
    Ok(())
}

/// Support numbers of `P + rB` (the polytope with vertices `v`, centred at its vertex
/// centroid, plus a ball of radius `r`): `h(n) = max_k n·(v_k − c) + r`.
pub fn rounded_polytope_support(n: &[Vec3], v: &[[f64; 3]], r: f64) -> Vec<f64> {
    let pts: Vec<Vec3> = v.iter().map(|p| Vec3::new(p[0], p[1], p[2])).collect();
    let c = pts.iter().sum::<Vec3>() / pts.len() as f64;
    n.iter()
        .map(|m| {
            pts.iter()
                .map(|p| m.dot(&(p - c)))
                .fold(f64::NEG_INFINITY, f64::max)
                + r
        })
        .collect()
}

/// Support numbers of the cuboid `[−L/2, L/2]³` with its edges and corners rounded by radius
/// `r` (the cuboid shrunk by `r`, plus a ball of radius `r`): `h(n) = Σ_k (L_k/2 − r)|n_k| + r`.
/// The axis facets stay exactly at `±L_k/2`.
pub fn rounded_cuboid_support(n: &[Vec3], sides: [f64; 3], r: f64) -> Vec<f64> {
    n.iter()
        .map(|v| {
            (0..3)
                .map(|k| (0.5 * sides[k] - r) * v[k].abs())
                .sum::<f64>()
                + r
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flow::gcf::normals::{FaceShare, NormalSet};

    #[test]
    fn cube_from_axis_normals() {
        let s = NormalSet::from_normals(
            crate::flow::gcf::normals::axis_normals().to_vec(),
            FaceShare::Voronoi,
        )
        .unwrap();
        let h = vec![0.7, 0.7, 0.6, 0.6, 0.5, 0.5];
        let (_, g) = Geometry::from_scratch(&s.n, &h).unwrap();
        assert!((g.area[0] - 1.2).abs() < 1e-14);
        assert!((g.area[4] - 1.68).abs() < 1e-14);
        assert!((g.volume(&h) - 1.68).abs() < 1e-14);
        for (s, a) in g.euler_sums(&h).iter().zip(&g.area) {
            assert!((s - 2.0 * a).abs() < 1e-13);
        }
    }
}
