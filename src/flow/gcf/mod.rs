//! Gauss curvature flow `V = K` of a cuboid (docs/gcf.md): the normal speed of the surface is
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
pub mod params;
pub mod polytope;
pub mod polytope_scheme;
pub mod row;
pub mod run;
pub mod scheme;
pub mod stepper;
pub mod summary;

pub use mesh::MeshScheme;
pub use normals::{FaceShare, NormalSet};
pub use params::{
    GcfParams, MeshParams, PolytopeParams, Scheme, MAX_NORMALS, MAX_POWER, MIN_NORMALS, MIN_POWER,
};
pub use polytope_scheme::PolytopeScheme;
pub use run::{initial_flow, run, run_flow};
pub use scheme::{drive, Extinction, GcfRun, GcfScheme};
pub use stepper::{Integrator, PolytopeFlow};
pub use summary::{summarize, GcfSummary};

use crate::error::InputError;
use crate::series::{ShapeRow, ShapeSeries};
use crate::shape::descriptors::SOLID;
use crate::shape::Descriptors;
use serde::{Deserialize, Serialize};
use thiserror::Error;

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

impl From<&GcfRow> for ShapeRow {
    fn from(s: &GcfRow) -> Self {
        Self {
            mu: s.mu,
            shape: s.shape,
            s_pairs: Some([s.s_a, s.s_b, s.s_c]),
        }
    }
}

impl ShapeSeries {
    /// The series of the rows of a Gauss-curvature-flow run (model `gcf`).
    pub fn from_gcf(variant: impl Into<String>, rows: &[GcfRow]) -> Self {
        Self {
            model: "gcf".into(),
            variant: variant.into(),
            rows: rows.iter().map(ShapeRow::from).collect(),
        }
    }
}
