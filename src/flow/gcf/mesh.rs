//! Vertex-mesh scheme for `V = K`: a triangulated cuboid whose vertices move along their
//! normals with the angle-defect Gauss curvature, explicit Euler.
//!
//! Per vertex `v`: the angle defect `δ_v = 2π − Σ_t θ_t(v)` (discrete Gauss curvature measure;
//! Descartes / discrete Gauss–Bonnet `Σ_v δ_v = 4π` on a closed genus-0 mesh), the volume
//! gradient `N_v = ∂V/∂x_v = (1/6) Σ_{t∋v} (x_b − x_a) × (x_c − x_a)` (`|N_v|` is a third of the
//! incident area for a flat star and the natural "third of the incident area" in general),
//! `K_v = δ_v / |N_v|` and the velocity `ẋ_v = −K_v N_v/|N_v|`. Then
//! `dV/dt = Σ_v N_v·ẋ_v = −Σ_v δ_v = −4π` exactly, as in the smooth flow
//! (Meyer, Desbrun, Schröder, Barr 2003 for the angle-defect curvature).
//!
//! Step: `Δt = cfl · min_v ℓ_v / |K_v|` (`ℓ_v` the shortest incident edge): no vertex moves
//! more than `cfl · ℓ_v` per step. The vertices move only normally, so the mesh is not
//! redistributed: near the corners vertices converge and triangles degenerate or fold. Both
//! are detected after every step and reported as [`GcfError::MeshFailure`] (nothing is
//! written): a fold (two adjacent triangles with opposite normals, `n_s·n_t < 0`) is
//! *tangling*; a triangle below `1e-6` of the initial mean area is *vertex depletion*.
//!
//! Intact surface: the area of triangles whose three vertices still lie on one of the six
//! initial face planes (within `1e-9` of the size) — flat faces have `δ = 0` and do not move.

use super::row::{initial_axes, Body};
use super::scheme::{drive, GcfRun, GcfScheme};
use super::stepper::StepStats;
use super::{GcfError, GcfParams};
use crate::math::Vec3;
use std::collections::HashMap;
use std::f64::consts::PI;

/// A closed triangle mesh.
#[derive(Debug, Clone)]
pub struct TriMesh {
    /// Vertex positions.
    pub x: Vec<Vec3>,
    /// Triangles, counter-clockwise from outside.
    pub tris: Vec<[u32; 3]>,
    /// Interior edges as pairs of adjacent triangles.
    pub edge_tris: Vec<(u32, u32)>,
}

/// Per-vertex curvature data.
#[derive(Debug, Clone)]
pub struct VertexCurvature {
    /// Angle defects `δ_v`.
    pub defect: Vec<f64>,
    /// Volume gradients `N_v`.
    pub grad: Vec<Vec3>,
    /// Shortest incident edge `ℓ_v`.
    pub shortest: Vec<f64>,
}

impl TriMesh {
    /// The cuboid `[−L/2, L/2]` with `m` segments along its smallest side and proportionally
    /// many (rounded, at least 1) along the others, each face a grid split into triangles.
    pub fn cuboid(sides: [f64; 3], m: usize) -> TriMesh {
        let lmin = sides.iter().copied().fold(f64::INFINITY, f64::min);
        let n: [usize; 3] =
            std::array::from_fn(|k| ((sides[k] / lmin) * m as f64).round().max(1.0) as usize);
        let mut id: HashMap<[usize; 3], u32> = HashMap::new();
        let mut x = Vec::new();
        let mut tris = Vec::new();
        let mut vert = |g: [usize; 3], x: &mut Vec<Vec3>| -> u32 {
            *id.entry(g).or_insert_with(|| {
                x.push(Vec3::from_fn(|k, _| {
                    -0.5 * sides[k] + sides[k] * g[k] as f64 / n[k] as f64
                }));
                (x.len() - 1) as u32
            })
        };
        for k in 0..3 {
            let (u, v) = ((k + 1) % 3, (k + 2) % 3);
            for side in [0usize, 1] {
                for i in 0..n[u] {
                    for j in 0..n[v] {
                        let g = |di: usize, dj: usize| {
                            let mut c = [0usize; 3];
                            c[k] = side * n[k];
                            c[u] = i + di;
                            c[v] = j + dj;
                            c
                        };
                        let p00 = vert(g(0, 0), &mut x);
                        let p10 = vert(g(1, 0), &mut x);
                        let p11 = vert(g(1, 1), &mut x);
                        let p01 = vert(g(0, 1), &mut x);
                        if side == 1 {
                            tris.push([p00, p10, p11]);
                            tris.push([p00, p11, p01]);
                        } else {
                            tris.push([p00, p11, p10]);
                            tris.push([p00, p01, p11]);
                        }
                    }
                }
            }
        }
        let mut edge: HashMap<(u32, u32), u32> = HashMap::new();
        let mut edge_tris = Vec::new();
        for (t, tri) in tris.iter().enumerate() {
            for e in 0..3 {
                let (a, b) = (tri[e], tri[(e + 1) % 3]);
                if let Some(s) = edge.remove(&(b, a)) {
                    edge_tris.push((s, t as u32));
                } else {
                    edge.insert((a, b), t as u32);
                }
            }
        }
        debug_assert!(edge.is_empty(), "the cuboid mesh must be closed");
        TriMesh { x, tris, edge_tris }
    }

    /// Area vector `(x_b − x_a) × (x_c − x_a) / 2` of triangle `t`.
    pub fn area_vector(&self, t: usize) -> Vec3 {
        let [a, b, c] = self.tris[t];
        let (pa, pb, pc) = (self.x[a as usize], self.x[b as usize], self.x[c as usize]);
        0.5 * (pb - pa).cross(&(pc - pa))
    }

    /// Enclosed volume (signed tetrahedra from the origin).
    pub fn volume(&self) -> f64 {
        self.tris
            .iter()
            .map(|&[a, b, c]| {
                self.x[a as usize].dot(&self.x[b as usize].cross(&self.x[c as usize])) / 6.0
            })
            .sum()
    }

    /// Surface area.
    pub fn area(&self) -> f64 {
        (0..self.tris.len())
            .map(|t| self.area_vector(t).norm())
            .sum()
    }

    /// Angle defects, volume gradients and shortest incident edges.
    pub fn curvature(&self) -> VertexCurvature {
        let nv = self.x.len();
        let mut defect = vec![2.0 * PI; nv];
        let mut grad = vec![Vec3::zeros(); nv];
        let mut shortest = vec![f64::INFINITY; nv];
        for (t, tri) in self.tris.iter().enumerate() {
            let av = self.area_vector(t);
            for k in 0..3 {
                let (a, b, c) = (
                    tri[k] as usize,
                    tri[(k + 1) % 3] as usize,
                    tri[(k + 2) % 3] as usize,
                );
                let (e1, e2) = (self.x[b] - self.x[a], self.x[c] - self.x[a]);
                defect[a] -= e1.cross(&e2).norm().atan2(e1.dot(&e2));
                grad[a] += av / 3.0;
                shortest[a] = shortest[a].min(e1.norm());
                shortest[b] = shortest[b].min(e1.norm());
            }
        }
        VertexCurvature {
            defect,
            grad,
            shortest,
        }
    }

    /// Detects tangling (adjacent triangles folded over) and vertex depletion (a degenerate
    /// triangle below `min_area`).
    pub fn check(&self, min_area: f64) -> Result<(), String> {
        let av: Vec<Vec3> = (0..self.tris.len()).map(|t| self.area_vector(t)).collect();
        for (t, a) in av.iter().enumerate() {
            let n = a.norm();
            if !n.is_finite() {
                return Err(format!("triangle {t} has non-finite vertices"));
            }
            if n < min_area {
                return Err(format!(
                    "vertex depletion: triangle {t} has area {n:e} (< {min_area:e})"
                ));
            }
        }
        for &(s, t) in &self.edge_tris {
            if av[s as usize].dot(&av[t as usize]) < 0.0 {
                return Err(format!(
                    "tangled: adjacent triangles {s} and {t} fold over each other"
                ));
            }
        }
        Ok(())
    }
}

/// Runs the vertex-mesh scheme on the cuboid of `p`; a mesh failure is an error.
pub fn run_mesh(p: &GcfParams) -> Result<GcfRun, GcfError> {
    let (run, failure) = run_mesh_partial(p)?;
    match failure {
        Some(e) => Err(e),
        None => Ok(run),
    }
}

/// Runs the vertex-mesh scheme and returns the series up to the last valid step together with
/// the failure that stopped it, if any (for comparisons and stability charts; the CLI never
/// writes a failed run).
pub fn run_mesh_partial(p: &GcfParams) -> Result<(GcfRun, Option<GcfError>), GcfError> {
    p.validate()?;
    let mut scheme = MeshScheme::new(p);
    Ok(drive(&mut scheme, p.mu_max, initial_axes(p.cuboid)))
}

/// Most steps of one mesh run before it is declared a failure.
pub const MAX_STEPS: usize = 2_000_000;

/// The vertex-mesh scheme behind [`GcfScheme`]: the mesh, its time and the curvature of the
/// current state (which sets the next step).
#[derive(Debug, Clone)]
pub struct MeshScheme {
    /// The mesh.
    pub mesh: TriMesh,
    /// Curvature of the current state.
    curvature: VertexCurvature,
    /// Time.
    pub t: f64,
    stats: StepStats,
    cuboid: [f64; 3],
    cfl: f64,
    fixed_dt: Option<f64>,
    v0: f64,
    plane_tol: f64,
    min_area: f64,
}

impl MeshScheme {
    /// The citation of the scheme.
    pub const CITATION: &'static str = "vertex mesh, angle-defect Gauss curvature: Meyer, \
         Desbrun, Schroeder & Barr (2003); explicit Euler";

    /// The triangulated cuboid of `p` (`mesh_subdivisions`) with the step of `mesh_cfl` (or
    /// `fixed_dt`).
    pub fn new(p: &GcfParams) -> Self {
        let mesh = TriMesh::cuboid(p.cuboid, p.mesh.subdivisions);
        let lmax = p.cuboid.iter().copied().fold(0.0, f64::max);
        let (v0, s0) = (mesh.volume(), mesh.area());
        let min_area = 1e-6 * s0 / mesh.tris.len() as f64;
        Self {
            curvature: mesh.curvature(),
            mesh,
            t: 0.0,
            stats: StepStats::default(),
            cuboid: p.cuboid,
            cfl: p.mesh.cfl,
            fixed_dt: p.fixed_dt,
            v0,
            plane_tol: 1e-9 * lmax,
            min_area,
        }
    }

    /// Area of the triangles whose three vertices still lie on each initial face plane.
    fn face_areas(&self) -> [f64; 6] {
        let mesh = &self.mesh;
        let mut fa = [0.0; 6];
        for (ti, tri) in mesh.tris.iter().enumerate() {
            for (i, f) in fa.iter_mut().enumerate() {
                let (k, sign) = (i / 2, if i % 2 == 0 { 1.0 } else { -1.0 });
                let h = 0.5 * self.cuboid[k];
                if tri
                    .iter()
                    .all(|&v| (sign * mesh.x[v as usize][k] - h).abs() <= self.plane_tol)
                {
                    *f += mesh.area_vector(ti).norm();
                }
            }
        }
        fa
    }

    /// `Δt = cfl · min_v ℓ_v / |K_v|` (or the fixed step).
    fn next_dt(&self) -> f64 {
        if let Some(fixed) = self.fixed_dt {
            return fixed;
        }
        let c = &self.curvature;
        let mut dt = f64::INFINITY;
        for v in 0..self.mesh.x.len() {
            let k = c.defect[v] / c.grad[v].norm();
            if k.abs() > 1e-12 {
                dt = dt.min(self.cfl * c.shortest[v] / k.abs());
            }
        }
        dt
    }
}

impl GcfScheme for MeshScheme {
    fn name(&self) -> &'static str {
        "mesh"
    }

    fn citation(&self) -> &'static str {
        Self::CITATION
    }

    fn body(&self) -> Body<'_> {
        Body {
            t: self.t,
            vertices: &self.mesh.x,
            volume: self.mesh.volume(),
            area: self.mesh.area(),
            face_areas: self.face_areas(),
        }
    }

    /// `dV/dt = −Σ_v δ_v` (discrete Gauss–Bonnet).
    fn volume_rate(&self) -> f64 {
        -self.curvature.defect.iter().sum::<f64>()
    }

    fn resolution(&self) -> usize {
        self.mesh.x.len()
    }

    fn stats(&self) -> StepStats {
        self.stats
    }

    /// One explicit Euler step; the mesh checks (tangling, depletion, volume) are failures.
    fn step(&mut self, _mu_max: f64) -> Result<Vec<usize>, GcfError> {
        let mu = 1.0 - self.mesh.volume() / self.v0;
        if self.stats.accepted > MAX_STEPS {
            return Err(GcfError::MeshFailure {
                t: self.t,
                mu,
                reason: format!("more than {MAX_STEPS} steps"),
            });
        }
        let dt = self.next_dt();
        let c = &self.curvature;
        for v in 0..self.mesh.x.len() {
            let g2 = c.grad[v].norm_squared();
            if g2 > 0.0 {
                self.mesh.x[v] -= dt * c.defect[v] / g2 * c.grad[v];
            }
        }
        self.t += dt;
        self.stats.accepted += 1;
        let t = self.t;
        if let Err(reason) = self.mesh.check(self.min_area) {
            return Err(GcfError::MeshFailure { t, mu, reason });
        }
        let volume = self.mesh.volume();
        if volume <= 0.0 || !volume.is_finite() {
            return Err(GcfError::MeshFailure {
                t,
                mu,
                reason: format!("volume became {volume}"),
            });
        }
        self.curvature = self.mesh.curvature();
        Ok(Vec::new())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuboid_mesh_is_closed_with_exact_volume_and_gauss_bonnet() {
        let m = TriMesh::cuboid([1.4, 1.2, 1.0], 5);
        assert!((m.volume() - 1.68).abs() < 1e-13);
        assert!((m.area() - 2.0 * (1.68 + 1.4 + 1.2)).abs() < 1e-12);
        let c = m.curvature();
        let total: f64 = c.defect.iter().sum();
        assert!((total - 4.0 * PI).abs() < 1e-12, "{total}");
        // Only the eight corners carry curvature, π/2 each.
        let corners = c.defect.iter().filter(|d| d.abs() > 1e-12).count();
        assert_eq!(corners, 8);
        assert!(m.check(1e-12).is_ok());
        // Euler characteristic 2.
        let e = m.edge_tris.len();
        assert_eq!(m.x.len() + m.tris.len() - e, 2);
    }
}
