//! Gauss curvature flow `V = K` of a cuboid (DESIGN.md §3): the normal speed of the surface is
//! its Gauss curvature. Gauss–Bonnet gives `dV/dt = −∫K dA = −4π` for every convex body, so the
//! lifetime is `V0/(4π)` and a sphere obeys `r³ = r0³ − 3t`. Flat faces have `K = 0` and stay in
//! their planes for a finite time (Hamilton, "Worn stones with flat sides", 1994); convex bodies
//! shrink to round points (Andrews, "Gauss curvature flow: the fate of the rolling stones",
//! Invent. Math. 138, 1999).
//!
//! Schemes:
//! * [`Scheme::Polytope`] (primary): the fixed-normal ("crystalline") polytope
//!   `P(h) = {x : n_i·x ≤ h_i}` with `dh_i/dt = −ω_i/A_i` — [`normals`] (the normal set and the
//!   Gauss-image shares `ω_i`), [`hull`] (exact 3D hull + flip repair), [`polytope`] (geometry
//!   and the exact area Jacobian from the dual hull), [`stepper`] (linearly implicit Euler),
//!   [`polytope_scheme`] (adaptive step control and extinction events).
//!   `dV/dt = Σ A_i dh_i/dt = −Σ ω_i = −4π` holds by construction.
//! * [`Scheme::Mesh`]: a triangulated cuboid whose vertices move along their normals by the
//!   angle-defect Gauss curvature ([`mesh`]).
//!
//! Both are a [`GcfScheme`] ([`scheme`]: `name`, `citation`, `step`, and what a row is
//! measured from); [`scheme::drive`] steps either to `μ = mu_max`, [`run()`] picks the one of
//! the parameters and returns the series of [`GcfRow`]s ([`row`] measures one).

pub mod hull;
pub mod mesh;
pub mod normals;
pub mod polytope;
pub mod polytope_scheme;
pub mod row;
pub mod run;
pub mod scheme;
pub mod stepper;
pub mod summary;

pub use mesh::MeshScheme;
pub use normals::{FaceShare, NormalSet};
pub use polytope_scheme::PolytopeScheme;
pub use run::{initial_flow, run, run_flow};
pub use scheme::{drive, Extinction, GcfRun, GcfScheme};
pub use stepper::{Integrator, PolytopeFlow};
pub use summary::{summarize, GcfSummary};

use crate::error::{require_open_interval, require_positive, InputError};
use crate::shape::descriptors::SOLID;
use crate::shape::Descriptors;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Which discretisation of `V = K`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Scheme {
    /// Fixed-normal polytope, linearly implicit (the default).
    #[default]
    Polytope,
    /// Vertex mesh with the angle-defect curvature, explicit.
    Mesh,
}

impl Scheme {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Polytope => "polytope",
            Scheme::Mesh => "mesh",
        }
    }
}

/// Parameters of a Gauss-curvature-flow run. Lengths are dimensionless (units of the body),
/// time in the matching unit (`V = K` with unit constant).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GcfParams {
    /// Sides of the initial cuboid along x, y, z. Default `[1.4, 1.2, 1.0]`; each `> 0`.
    pub cuboid: [f64; 3],
    /// Polytope scheme only: start from the convex polytope with these vertices instead of
    /// the cuboid (rounded by `rounding` times its smallest extent: `P + rB`, so its extents
    /// grow by `2r`). Every vertex must be a vertex of the convex hull. Default none.
    pub polytope: Option<Vec<[f64; 3]>>,
    /// Discretisation. Default `polytope`.
    pub scheme: Scheme,
    /// Polytope: number of Fibonacci normals added to the six axis normals (a few near the
    /// axis normals are dropped); the base set outside the refined caps. Default 500; in
    /// `[26, 1_000_000]`.
    pub normals: usize,
    /// Polytope: the Gauss-image share of the six face normals. Default `zero`.
    pub face_share: FaceShare,
    /// Polytope: normal density within `cap_deg` of the six axis normals, relative to the
    /// rest (1 = uniform). Default 64 (with the defaults: 3717 normals, face extinction μ
    /// within 0.002 of the N → ∞ value, validation/gcf/RESULTS.md); in `[1, 64]`.
    pub cap_density: f64,
    /// Polytope: angular radius of the refined caps, in degrees. Default 15; in `(0, 45]`.
    pub cap_deg: f64,
    /// Polytope: edge-rounding radius of the initial cuboid, as a fraction of its smallest side,
    /// so every normal starts as a facet. Default `1e-3`; in `(0, 0.1)`.
    pub rounding: f64,
    /// Stop at this relative abraded mass `μ = 1 − V/V0`. Default 0.95; in `(0, 1)`.
    pub mu_max: f64,
    /// Local error tolerance of the adaptive step, relative to `V^{1/3}`. Default `1e-4`; `> 0`.
    pub tol: f64,
    /// Largest step, as the abraded-mass increment `4π Δt / V0`. Default 0.002; `> 0`.
    pub dmu_max: f64,
    /// Fixed step size (no adaptivity; any rejection is an error). Default none. For
    /// stability studies.
    pub fixed_dt: Option<f64>,
    /// Polytope: integrate explicitly (only with `fixed_dt`; for stability studies).
    /// Default false.
    pub explicit: bool,
    /// The power `P` of the flow `V = K^P` (1: the Gauss curvature flow). Polytope scheme
    /// only: facet speeds `(ω_i/A_i)^P`. A sphere obeys `r^(2P+1) = r0^(2P+1) − (2P+1) t`.
    /// Default 1; in `[MIN_POWER, MAX_POWER]` = `[0.1, 5]`.
    pub power: f64,
    /// Mesh: subdivisions of the smallest side (the others in proportion). Default 12; ≥ 2.
    pub mesh_subdivisions: usize,
    /// Mesh: the step `Δt = mesh_cfl · min_v ℓ_v / |K_v|`, i.e. the largest vertex move per
    /// step in units of its shortest incident edge (see [`mesh`]). Default 0.02 (0.2 tangles
    /// the default 12-subdivision mesh at μ = 0.046; 0.02 runs to μ = 0.146,
    /// validation/gcf/stability.csv); in `(0, 10)`.
    pub mesh_cfl: f64,
}

impl Default for GcfParams {
    fn default() -> Self {
        Self {
            cuboid: [1.4, 1.2, 1.0],
            polytope: None,
            scheme: Scheme::Polytope,
            normals: 500,
            face_share: FaceShare::Zero,
            cap_density: 64.0,
            cap_deg: 15.0,
            rounding: 1e-3,
            mu_max: 0.95,
            tol: 1e-4,
            dmu_max: 0.002,
            fixed_dt: None,
            explicit: false,
            power: 1.0,
            mesh_subdivisions: 12,
            mesh_cfl: 0.02,
        }
    }
}

impl GcfParams {
    /// Initial extents along x, y, z: the cuboid's sides or the polytope's extents.
    pub fn initial_sides(&self) -> [f64; 3] {
        match &self.polytope {
            Some(v) => {
                let mut lo = [f64::INFINITY; 3];
                let mut hi = [f64::NEG_INFINITY; 3];
                for p in v {
                    for k in 0..3 {
                        lo[k] = lo[k].min(p[k]);
                        hi[k] = hi[k].max(p[k]);
                    }
                }
                std::array::from_fn(|k| hi[k] - lo[k])
            }
            None => self.cuboid,
        }
    }
}

/// Smallest accepted power `P` of `V = K^P`.
pub const MIN_POWER: f64 = 0.1;
/// Largest accepted power `P` of `V = K^P` (the facet speeds of the rounded edges grow like
/// `rounding^(−2P)`: beyond 5 the first steps underflow the step floor).
pub const MAX_POWER: f64 = 5.0;

/// Smallest accepted number of Fibonacci normals.
pub const MIN_NORMALS: usize = 26;
/// Largest accepted number of Fibonacci normals (with the densest caps ~7.5× as many normals
/// in all; a uniform N = 8000 run takes ~12 CPU s, so this bound is far beyond practical runs
/// and keeps every allocation finite).
pub const MAX_NORMALS: usize = 1_000_000;

impl GcfParams {
    /// Checks every field; the error names the field, its value and what is allowed.
    pub fn validate(&self) -> Result<(), InputError> {
        for (k, name) in ["cuboid[0] (A)", "cuboid[1] (B)", "cuboid[2] (C)"]
            .iter()
            .enumerate()
        {
            require_positive(name, self.cuboid[k])?;
        }
        if let Some(v) = &self.polytope {
            polytope::validate_convex(v)?;
            if self.scheme == Scheme::Mesh {
                return Err(InputError::new(
                    "polytope",
                    "given",
                    "the mesh scheme starts from the cuboid only; use the polytope scheme",
                ));
            }
        }
        if !(self.power >= MIN_POWER && self.power <= MAX_POWER) {
            return Err(InputError::new(
                "power",
                self.power,
                format!("must be a number in [{MIN_POWER}, {MAX_POWER}] (V = K^P; 1 is the Gauss curvature flow)"),
            ));
        }
        if self.power != 1.0 && self.scheme == Scheme::Mesh {
            return Err(InputError::new(
                "power",
                self.power,
                "the mesh scheme runs V = K only (power 1); use the polytope scheme for V = K^P",
            ));
        }
        if !(MIN_NORMALS..=MAX_NORMALS).contains(&self.normals) {
            return Err(InputError::new(
                "normals",
                self.normals,
                format!("must be at least {MIN_NORMALS} and at most {MAX_NORMALS}"),
            ));
        }
        if !(self.cap_density >= 1.0 && self.cap_density <= 64.0) {
            return Err(InputError::new(
                "cap_density",
                self.cap_density,
                "must lie in [1, 64]",
            ));
        }
        if !(self.cap_deg > 0.0 && self.cap_deg <= 45.0) {
            return Err(InputError::new(
                "cap_deg",
                self.cap_deg,
                "must lie in (0, 45] degrees",
            ));
        }
        require_open_interval("rounding", self.rounding, 0.0, 0.1)?;
        require_open_interval("mu_max", self.mu_max, 0.0, 1.0)?;
        require_positive("tol", self.tol)?;
        require_positive("dmu_max", self.dmu_max)?;
        if let Some(dt) = self.fixed_dt {
            require_positive("fixed_dt", dt)?;
        } else if self.explicit {
            return Err(InputError::new(
                "explicit",
                true,
                "explicit stepping needs fixed_dt",
            ));
        }
        if self.mesh_subdivisions < 2 {
            return Err(InputError::new(
                "mesh_subdivisions",
                self.mesh_subdivisions,
                "must be at least 2",
            ));
        }
        require_open_interval("mesh_cfl", self.mesh_cfl, 0.0, 10.0)?;
        Ok(())
    }
}

/// One recorded state (the CSV row of `gcf.csv`: `t,mu,volume,area,a,b,c`, the descriptors in
/// the [`SOLID`] columns, then `S_a,S_b,S_c`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct GcfRow {
    /// Time.
    pub t: f64,
    /// Relative abraded mass `1 − V/V0`.
    pub mu: f64,
    /// Volume.
    pub volume: f64,
    /// Surface area.
    pub area: f64,
    /// Largest body-frame extent.
    pub a: f64,
    /// Middle extent.
    pub b: f64,
    /// Smallest extent.
    pub c: f64,
    /// The descriptors: `c/a`, `b/a`, the projected circularity `4πA/P²` along the axis of
    /// smallest extent, and the intact surface over the initial surface area.
    #[serde(flatten, deserialize_with = "crate::shape::descriptors::solid")]
    pub shape: Descriptors,
    /// Intact area of the `a` faces over `S0`.
    #[serde(rename = "S_a")]
    pub s_a: f64,
    /// Intact area of the `b` faces over `S0`.
    #[serde(rename = "S_b")]
    pub s_b: f64,
    /// Intact area of the `c` faces over `S0`.
    #[serde(rename = "S_c")]
    pub s_c: f64,
}

impl Serialize for GcfRow {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut row = s.serialize_struct("GcfRow", 10 + SOLID.len())?;
        row.serialize_field("t", &self.t)?;
        row.serialize_field("mu", &self.mu)?;
        row.serialize_field("volume", &self.volume)?;
        row.serialize_field("area", &self.area)?;
        row.serialize_field("a", &self.a)?;
        row.serialize_field("b", &self.b)?;
        row.serialize_field("c", &self.c)?;
        self.shape.serialize_columns(&mut row, SOLID)?;
        row.serialize_field("S_a", &self.s_a)?;
        row.serialize_field("S_b", &self.s_b)?;
        row.serialize_field("S_c", &self.s_c)?;
        row.end()
    }
}

/// What can go wrong in a run.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum GcfError {
    /// A parameter is out of range.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The normal set or the initial polytope is degenerate.
    #[error("initial polytope: {0}")]
    Init(String),
    /// The step size fell below the floor (the scheme cannot continue).
    #[error("step size collapsed to {dt:e} at t = {t} (mu = {mu}): {reason}")]
    StepCollapse {
        /// Time.
        t: f64,
        /// Relative abraded mass.
        mu: f64,
        /// Last step size tried.
        dt: f64,
        /// Last rejection.
        reason: String,
    },
    /// A fixed-step run hit a step it cannot take (instability).
    #[error("unstable at t = {t} (mu = {mu}) with fixed dt = {dt:e}: {reason}")]
    Unstable {
        /// Time.
        t: f64,
        /// Relative abraded mass.
        mu: f64,
        /// The step.
        dt: f64,
        /// Why.
        reason: String,
    },
    /// The vertex mesh tangled or lost its vertices.
    #[error("vertex mesh failed at t = {t} (mu = {mu}): {reason}")]
    MeshFailure {
        /// Time.
        t: f64,
        /// Relative abraded mass.
        mu: f64,
        /// What happened.
        reason: String,
    },
}
