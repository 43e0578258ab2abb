//! A robust 3D convex hull of points in convex position, with local repair by edge flips.
//!
//! * [`Hull3::build`]: incremental Quickhull (Barber, Dobkin, Huhdanpaa 1996) with *exact*
//!   visibility tests (`robust::orient3d`, Shewchuk 1997), so the combinatorics never depend on
//!   rounding. A point exactly on the hull of the others is not a hull vertex.
//! * [`Hull3::repair`]: after the points have moved a little, the old triangulation is made
//!   convex again by flipping reflex edges (Lawson-type flips on a star-shaped surface). Each flip
//!   adds the tetrahedron of its quadrilateral to the enclosed volume, so the process terminates.
//!   A closed, star-shaped (about the origin), locally convex triangulated surface is the hull
//!   (Tietze's theorem); a point that has fallen inside the hull of the others leaves a reflex
//!   edge that no flip can remove, reported as [`HullError::Stuck`] — the caller then rebuilds.
//!
//! Orientation: triangles are counter-clockwise seen from outside; `adj[t][k]` is the triangle
//! across the edge `tris[t][k] → tris[t][(k + 1) % 3]`.

use crate::math::Vec3;
use std::collections::HashMap;
use thiserror::Error;

/// What can go wrong building or repairing a hull.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum HullError {
    /// All points are coplanar (or fewer than four).
    #[error("convex hull: the {n} points are coplanar or too few")]
    Degenerate {
        /// Number of points.
        n: usize,
    },
    /// Repair by flips cannot make the surface convex (a point left the hull).
    #[error("convex hull repair stuck after {flips} flips ({reflex} reflex edges left)")]
    Stuck {
        /// Flips done.
        flips: usize,
        /// Reflex edges that could not be flipped.
        reflex: usize,
    },
}

/// A triangulated convex hull.
#[derive(Debug, Clone, PartialEq)]
pub struct Hull3 {
    /// Triangles, counter-clockwise from outside.
    pub tris: Vec<[u32; 3]>,
    /// `adj[t][k]`: triangle across edge `k` (from vertex `k` to vertex `k + 1`).
    pub adj: Vec<[u32; 3]>,
}

#[inline]
fn c3(p: &Vec3) -> robust::Coord3D<f64> {
    robust::Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

/// Exact orientation: positive if `d` lies below the plane of the counter-clockwise `a, b, c`
/// (i.e. inside, for an outward triangle), negative above, zero if coplanar.
#[inline]
pub fn orient3d(a: &Vec3, b: &Vec3, c: &Vec3, d: &Vec3) -> f64 {
    robust::orient3d(c3(a), c3(b), c3(c), c3(d))
}

struct Face {
    v: [u32; 3],
    adj: [u32; 3],
    alive: bool,
    outside: Vec<u32>,
    mark: u32,
}

impl Face {
    fn new(v: [u32; 3], adj: [u32; 3]) -> Self {
        Face {
            v,
            adj,
            alive: true,
            outside: Vec::new(),
            mark: 0,
        }
    }
}

/// The initial simplex of [`Hull3::build`], oriented so that its faces are counter-clockwise
/// from outside: extreme in x, farthest from it, farthest from the line, farthest from the
/// plane (exact test for non-coplanarity).
fn initial_simplex(pts: &[Vec3]) -> Result<[u32; 4], HullError> {
    let n = pts.len();
    let deg = HullError::Degenerate { n };
    if n < 4 {
        return Err(deg);
    }
    let i0 = (0..n)
        .min_by(|&a, &b| pts[a].x.total_cmp(&pts[b].x))
        .unwrap();
    let i1 = (0..n)
        .max_by(|&a, &b| {
            (pts[a] - pts[i0])
                .norm_squared()
                .total_cmp(&(pts[b] - pts[i0]).norm_squared())
        })
        .unwrap();
    let d01 = pts[i1] - pts[i0];
    let i2 = (0..n)
        .max_by(|&a, &b| {
            d01.cross(&(pts[a] - pts[i0]))
                .norm_squared()
                .total_cmp(&d01.cross(&(pts[b] - pts[i0])).norm_squared())
        })
        .unwrap();
    let i3 = (0..n)
        .max_by(|&a, &b| {
            orient3d(&pts[i0], &pts[i1], &pts[i2], &pts[a])
                .abs()
                .total_cmp(&orient3d(&pts[i0], &pts[i1], &pts[i2], &pts[b]).abs())
        })
        .unwrap();
    let o = orient3d(&pts[i0], &pts[i1], &pts[i2], &pts[i3]);
    if o == 0.0 {
        return Err(deg);
    }
    let (a, b, c, d) = if o > 0.0 {
        (i0, i1, i2, i3)
    } else {
        (i0, i2, i1, i3)
    };
    Ok([a as u32, b as u32, c as u32, d as u32])
}

/// The farthest outside point of `f` (floating distance only chooses; exact tests decide).
fn farthest_outside(f: &Face, pts: &[Vec3]) -> u32 {
    let nrm = face_normal(f, pts);
    let base = pts[f.v[0] as usize];
    *f.outside
        .iter()
        .max_by(|&&x, &&y| {
            nrm.dot(&(pts[x as usize] - base))
                .total_cmp(&nrm.dot(&(pts[y as usize] - base)))
        })
        .unwrap()
}

/// The buffers of one Quickhull step, reused across steps.
#[derive(Default)]
struct Workspace {
    /// Marks faces visited in the current step.
    epoch: u32,
    /// The faces that see the new point.
    visible: Vec<u32>,
    /// The horizon edges `(u, v, outer face)`.
    horizon: Vec<(u32, u32, u32)>,
    bfs: Vec<u32>,
    /// The outside points of the visible faces, to be reassigned.
    orphans: Vec<u32>,
}

impl Workspace {
    /// The faces that see `p`, by breadth-first search from `f0`, and the horizon around them.
    fn visible_region(&mut self, faces: &mut [Face], f0: usize, pts: &[Vec3], p: u32) {
        self.epoch += 1;
        let epoch = self.epoch;
        self.visible.clear();
        self.horizon.clear();
        self.bfs.clear();
        self.bfs.push(f0 as u32);
        faces[f0].mark = epoch;
        while let Some(g) = self.bfs.pop() {
            self.visible.push(g);
            for k in 0..3 {
                let h = faces[g as usize].adj[k];
                if faces[h as usize].mark == epoch {
                    continue;
                }
                if sees(&faces[h as usize], pts, p) {
                    faces[h as usize].mark = epoch;
                    self.bfs.push(h);
                }
            }
        }
        for &g in &self.visible {
            for k in 0..3 {
                let h = faces[g as usize].adj[k];
                if faces[h as usize].mark != epoch {
                    let v = faces[g as usize].v;
                    self.horizon.push((v[k], v[(k + 1) % 3], h));
                }
            }
        }
    }
}

/// Adds the cone of new faces from the `horizon` edges to `p`, linked to the outer faces and
/// to each other; returns the index of the first new face.
fn add_cone(faces: &mut Vec<Face>, horizon: &[(u32, u32, u32)], p: u32) -> usize {
    let first_new = faces.len();
    let mut by_start: HashMap<u32, u32> = HashMap::with_capacity(horizon.len());
    for &(u, v, outer) in horizon {
        let id = faces.len() as u32;
        by_start.insert(u, id);
        faces.push(Face::new([u, v, p], [outer, u32::MAX, u32::MAX]));
        let of = &mut faces[outer as usize];
        let k = (0..3)
            .find(|&k| of.v[k] == v && of.v[(k + 1) % 3] == u)
            .expect("horizon edge must exist in the outer face");
        of.adj[k] = id;
    }
    #[allow(clippy::needless_range_loop)]
    for id in first_new..faces.len() {
        let [u, v, _] = faces[id].v;
        let next = by_start[&v]; // face (v, w, p): its edge 2 is p → v
        faces[id].adj[1] = next;
        faces[next as usize].adj[2] = id as u32;
        debug_assert!(by_start.contains_key(&u));
    }
    first_new
}

/// The hull of the live faces, renumbered.
fn compact(faces: &[Face]) -> Hull3 {
    let mut map = vec![u32::MAX; faces.len()];
    let mut k = 0u32;
    for (i, f) in faces.iter().enumerate() {
        if f.alive {
            map[i] = k;
            k += 1;
        }
    }
    let mut tris = Vec::with_capacity(k as usize);
    let mut adj = Vec::with_capacity(k as usize);
    for f in faces.iter().filter(|f| f.alive) {
        tris.push(f.v);
        adj.push([
            map[f.adj[0] as usize],
            map[f.adj[1] as usize],
            map[f.adj[2] as usize],
        ]);
    }
    Hull3 { tris, adj }
}

impl Hull3 {
    /// Builds the hull of `pts`. Points strictly inside, or exactly on the boundary of the hull
    /// of the others, are not vertices (see [`Hull3::vertex_mask`]).
    pub fn build(pts: &[Vec3]) -> Result<Hull3, HullError> {
        let n = pts.len();
        let [a, b, c, d] = initial_simplex(pts)?;
        let mut faces: Vec<Face> = Vec::with_capacity(4 * n);
        let init = [[a, b, c], [a, d, b], [b, d, c], [c, d, a]];
        for v in init {
            faces.push(Face::new(v, [u32::MAX; 3]));
        }
        link_by_edges(&mut faces, &[0, 1, 2, 3]);
        // Assign every other point to one face that sees it.
        for q in 0..n as u32 {
            if [a, b, c, d].contains(&q) {
                continue;
            }
            if let Some(f) = (0..4).find(|&f| sees(&faces[f], pts, q)) {
                faces[f].outside.push(q);
            }
        }
        let mut stack: Vec<u32> = (0..4).collect();
        let mut w = Workspace::default();
        while let Some(f0) = stack.pop() {
            let f0 = f0 as usize;
            if !faces[f0].alive || faces[f0].outside.is_empty() {
                continue;
            }
            let p = farthest_outside(&faces[f0], pts);
            w.visible_region(&mut faces, f0, pts, p);
            // The horizon is one cycle; replace the visible faces by the cone to p.
            w.orphans.clear();
            for &g in &w.visible {
                let fg = &mut faces[g as usize];
                fg.alive = false;
                w.orphans.append(&mut fg.outside);
            }
            let first_new = add_cone(&mut faces, &w.horizon, p);
            for &q in &w.orphans {
                if q == p {
                    continue;
                }
                if let Some(f) = (first_new..faces.len()).find(|&f| sees(&faces[f], pts, q)) {
                    faces[f].outside.push(q);
                }
            }
            for (id, f) in faces.iter().enumerate().skip(first_new) {
                if !f.outside.is_empty() {
                    stack.push(id as u32);
                }
            }
        }
        Ok(compact(&faces))
    }

    /// Which of `n` points are hull vertices.
    pub fn vertex_mask(&self, n: usize) -> Vec<bool> {
        let mut m = vec![false; n];
        for t in &self.tris {
            for &v in t {
                m[v as usize] = true;
            }
        }
        m
    }

    /// One triangle incident to each vertex (`u32::MAX` for non-vertices).
    pub fn vertex_triangle(&self, n: usize) -> Vec<u32> {
        let mut m = vec![u32::MAX; n];
        for (t, tri) in self.tris.iter().enumerate() {
            for &v in tri {
                m[v as usize] = t as u32;
            }
        }
        m
    }

    /// The triangles around vertex `v` in counter-clockwise order (seen from outside), starting
    /// at `t0`, each with the position of `v` in it.
    pub fn star(&self, v: u32, t0: u32, out: &mut Vec<(u32, usize)>) {
        out.clear();
        let mut t = t0;
        loop {
            let k = self.tris[t as usize].iter().position(|&x| x == v).unwrap();
            out.push((t, k));
            t = self.adj[t as usize][(k + 2) % 3];
            if t == t0 || out.len() > self.tris.len() {
                break;
            }
        }
    }

    /// Number of reflex edges (each counted once): zero for a convex hull.
    pub fn reflex_edges(&self, pts: &[Vec3]) -> usize {
        let mut count = 0;
        for t in 0..self.tris.len() {
            for k in 0..3 {
                let s = self.adj[t][k] as usize;
                if s > t && self.is_reflex(pts, t, k) {
                    count += 1;
                }
            }
        }
        count
    }

    /// Whether edge `k` of triangle `t` is reflex: the far vertex of the neighbour lies strictly
    /// above the plane of `t`.
    fn is_reflex(&self, pts: &[Vec3], t: usize, k: usize) -> bool {
        let s = self.adj[t][k] as usize;
        let [a, b, c] = self.tris[t];
        let d = self.far_vertex(s, t);
        orient3d(
            &pts[a as usize],
            &pts[b as usize],
            &pts[c as usize],
            &pts[d as usize],
        ) < 0.0
    }

    /// The vertex of triangle `s` not on its edge shared with `t`.
    fn far_vertex(&self, s: usize, t: usize) -> u32 {
        let j = self.adj[s].iter().position(|&x| x as usize == t).unwrap();
        self.tris[s][(j + 2) % 3]
    }

    /// Makes the triangulation convex again for the moved points `pts` by flipping reflex
    /// edges. `pts` must be star-shaped about the origin (the origin strictly inside).
    /// Returns the number of flips.
    pub fn repair(&mut self, pts: &[Vec3]) -> Result<usize, HullError> {
        let origin = Vec3::zeros();
        let nt = self.tris.len();
        let mut stack: Vec<(u32, u8)> = Vec::with_capacity(3 * nt);
        for t in 0..nt {
            for k in 0..3 {
                if (self.adj[t][k] as usize) > t {
                    stack.push((t as u32, k as u8));
                }
            }
        }
        let mut flips = 0usize;
        let max_flips = 50 * nt + 1000;
        loop {
            while let Some((t, k)) = stack.pop() {
                let (t, k) = (t as usize, k as usize);
                if flips < max_flips
                    && self.is_reflex(pts, t, k)
                    && self.try_flip(pts, &origin, t, k, &mut stack)
                {
                    flips += 1;
                }
            }
            // Edges that were not flippable may have become so after their neighbours changed:
            // rescan, and give up only when a whole round makes no progress.
            let mut reflex = 0;
            let mut progressed = false;
            for t in 0..nt {
                for k in 0..3 {
                    if (self.adj[t][k] as usize) > t && self.is_reflex(pts, t, k) {
                        reflex += 1;
                        if flips < max_flips && self.try_flip(pts, &origin, t, k, &mut stack) {
                            flips += 1;
                            progressed = true;
                        }
                    }
                }
            }
            if reflex == 0 {
                return Ok(flips);
            }
            if !progressed {
                return Err(HullError::Stuck { flips, reflex });
            }
        }
    }

    /// Flips edge `k` of `t` if the result is a valid star-shaped surface; pushes the four
    /// outer edges.
    fn try_flip(
        &mut self,
        pts: &[Vec3],
        origin: &Vec3,
        t: usize,
        k: usize,
        stack: &mut Vec<(u32, u8)>,
    ) -> bool {
        let s = self.adj[t][k] as usize;
        let ta = self.tris[t];
        // Rotate t so that the shared edge is (a → b): t = (a, b, c).
        let (a, b, c) = (ta[k], ta[(k + 1) % 3], ta[(k + 2) % 3]);
        let j = self.adj[s].iter().position(|&x| x as usize == t).unwrap();
        // s = (b, a, d) with the shared edge at position j: s.v[j] = b, s.v[j+1] = a.
        let d = self.tris[s][(j + 2) % 3];
        if c == d {
            return false;
        }
        // The new edge c–d must not exist already (a degree-3 vertex).
        let mut tmp = Vec::new();
        self.star(c, t as u32, &mut tmp);
        for &(u, kk) in &tmp {
            let tri = self.tris[u as usize];
            if tri[(kk + 1) % 3] == d || tri[(kk + 2) % 3] == d {
                return false;
            }
        }
        // New triangles (c, a, d) and (d, b, c) must face away from the origin.
        let (pa, pb, pc, pd) = (
            &pts[a as usize],
            &pts[b as usize],
            &pts[c as usize],
            &pts[d as usize],
        );
        if orient3d(pc, pa, pd, origin) <= 0.0 || orient3d(pd, pb, pc, origin) <= 0.0 {
            return false;
        }
        // Outer neighbours: of t, across b→c and c→a; of s, across a→d and d→b.
        let n_bc = self.adj[t][(k + 1) % 3];
        let n_ca = self.adj[t][(k + 2) % 3];
        let n_ad = self.adj[s][(j + 1) % 3];
        let n_db = self.adj[s][(j + 2) % 3];
        // t becomes (c, a, d): edges c→a (n_ca), a→d (n_ad), d→c (s).
        // s becomes (d, b, c): edges d→b (n_db), b→c (n_bc), c→d (t).
        self.tris[t] = [c, a, d];
        self.adj[t] = [n_ca, n_ad, s as u32];
        self.tris[s] = [d, b, c];
        self.adj[s] = [n_db, n_bc, t as u32];
        self.relink(n_ad, s as u32, t as u32);
        self.relink(n_bc, t as u32, s as u32);
        stack.push((t as u32, 0));
        stack.push((t as u32, 1));
        stack.push((s as u32, 0));
        stack.push((s as u32, 1));
        true
    }

    fn relink(&mut self, face: u32, old: u32, new: u32) {
        for x in self.adj[face as usize].iter_mut() {
            if *x == old {
                *x = new;
                return;
            }
        }
    }
}

fn sees(f: &Face, pts: &[Vec3], q: u32) -> bool {
    orient3d(
        &pts[f.v[0] as usize],
        &pts[f.v[1] as usize],
        &pts[f.v[2] as usize],
        &pts[q as usize],
    ) < 0.0
}

fn face_normal(f: &Face, pts: &[Vec3]) -> Vec3 {
    let (a, b, c) = (
        pts[f.v[0] as usize],
        pts[f.v[1] as usize],
        pts[f.v[2] as usize],
    );
    (b - a).cross(&(c - a))
}

fn link_by_edges(faces: &mut [Face], ids: &[usize]) {
    let mut m: HashMap<(u32, u32), (usize, usize)> = HashMap::new();
    for &f in ids {
        for k in 0..3 {
            let v = faces[f].v;
            m.insert((v[k], v[(k + 1) % 3]), (f, k));
        }
    }
    for &f in ids {
        for k in 0..3 {
            let v = faces[f].v;
            let (g, _) = m[&(v[(k + 1) % 3], v[k])];
            faces[f].adj[k] = g as u32;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn sphere_points(n: usize, seed: u64) -> Vec<Vec3> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| loop {
                let v = Vec3::new(
                    rng.random::<f64>() * 2.0 - 1.0,
                    rng.random::<f64>() * 2.0 - 1.0,
                    rng.random::<f64>() * 2.0 - 1.0,
                );
                let r = v.norm();
                if r > 0.1 && r <= 1.0 {
                    break v / r;
                }
            })
            .collect()
    }

    fn check_valid(h: &Hull3, pts: &[Vec3]) {
        // Euler: a triangulated sphere with V vertices has 2V − 4 triangles.
        let nv = h.vertex_mask(pts.len()).iter().filter(|&&b| b).count();
        assert_eq!(h.tris.len(), 2 * nv - 4);
        for t in 0..h.tris.len() {
            for k in 0..3 {
                let s = h.adj[t][k] as usize;
                assert!(h.adj[s].contains(&(t as u32)));
            }
        }
        assert_eq!(h.reflex_edges(pts), 0);
        // Every point is inside or on every face plane.
        for tri in &h.tris {
            for p in pts {
                let o = orient3d(
                    &pts[tri[0] as usize],
                    &pts[tri[1] as usize],
                    &pts[tri[2] as usize],
                    p,
                );
                assert!(o >= 0.0);
            }
        }
    }

    #[test]
    fn hull_of_sphere_points_uses_all_of_them() {
        let pts = sphere_points(500, 3);
        let h = Hull3::build(&pts).unwrap();
        check_valid(&h, &pts);
        assert!(h.vertex_mask(pts.len()).iter().all(|&b| b));
    }

    #[test]
    fn interior_points_are_dropped() {
        let mut pts = sphere_points(200, 4);
        pts.push(Vec3::new(0.1, 0.0, 0.0));
        pts.push(Vec3::zeros());
        let h = Hull3::build(&pts).unwrap();
        check_valid(&h, &pts);
        let m = h.vertex_mask(pts.len());
        assert!(!m[200] && !m[201]);
    }

    #[test]
    fn repair_after_radial_perturbation() {
        let pts = crate::flow::gcf::normals::fibonacci_sphere(400);
        let mut h = Hull3::build(&pts).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let moved: Vec<Vec3> = pts
            .iter()
            .map(|p| p * (1.0 + 0.003 * rng.random::<f64>()))
            .collect();
        // Noise (0.3 %) below the sagitta of the point spacing (~1.6 %): all points stay extreme.
        let fresh = Hull3::build(&moved).unwrap();
        assert!(fresh.vertex_mask(moved.len()).iter().all(|&b| b));
        let flips = h.repair(&moved).unwrap();
        assert!(flips > 0);
        check_valid(&h, &moved);
        // Same combinatorics as a fresh build (points in general position).
        let canon = |h: &Hull3| {
            let mut v: Vec<[u32; 3]> = h
                .tris
                .iter()
                .map(|t| {
                    let m = (0..3).min_by_key(|&k| t[k]).unwrap();
                    [t[m], t[(m + 1) % 3], t[(m + 2) % 3]]
                })
                .collect();
            v.sort();
            v
        };
        assert_eq!(canon(&h), canon(&fresh));
    }

    #[test]
    fn repair_reports_a_point_that_fell_inside() {
        let pts = sphere_points(300, 6);
        let mut h = Hull3::build(&pts).unwrap();
        let mut moved = pts.clone();
        moved[17] *= 0.5;
        assert!(matches!(h.repair(&moved), Err(HullError::Stuck { .. })));
    }

    #[test]
    fn coplanar_input_is_refused() {
        let pts: Vec<Vec3> = (0..10)
            .map(|i| Vec3::new(i as f64, (i * i) as f64, 0.0))
            .collect();
        assert!(matches!(
            Hull3::build(&pts),
            Err(HullError::Degenerate { .. })
        ));
    }
}
