//! Curve-shortening flow `V = κ` on polygons (docs/csf.md).
//!
//! A simple closed curve moves inward with normal speed equal to its curvature. Exact laws
//! (used by the tests): `dA/dt = −2π` for every simple closed curve (the turning number is 1);
//! a circle obeys `r² = r0² − 2t`; `P²/A` is non-increasing for convex curves (Gage 1983);
//! embedded curves stay embedded and become round (Gage–Hamilton 1986, Grayson 1987).
//!
//! In 2D a flat side bends at once (the flow is uniformly parabolic): the flat fraction —
//! the part of the initial sides still within `δ` of their line — depends on `δ` and tends
//! to zero with it. That is the contrast to Hamilton's flat sides of the 3D Gauss curvature flow.
//!
//! Three schemes, each a small type with its citation:
//! * [`bgn::Bgn`] — Barrett–Garcke–Nürnberg semi-implicit parametric FEM (default; BDF2 in
//!   time by default, `bgn_order = 1` for the original backward-Euler-type step);
//! * [`explicit::Explicit`] — forward-Euler vertex scheme `X_t = X_ss`, stable for `dt ≤ h²/2`;
//! * [`crystalline::Crystalline`] — fixed-normal scheme `dh_i/dt = −Δθ_i/L_i` (convex input).
//!
//! [`run::run`] takes a shape and [`params::CsfParams`] and returns the series of
//! [`row::CsfRow`] rows plus a [`run::CsfSummary`]; the model never writes files.

pub mod bgn;
pub mod crystalline;
pub mod curve;
pub mod explicit;
pub mod params;
pub mod row;
pub mod run;
pub mod sparse;
pub mod time_grid;

pub use params::{CsfParams, InitialShape, Scheme};
pub use row::CsfRow;
pub use run::{lifetime, run, CsfRun, CsfSummary, RunOptions, AREA_RATE_MIN_MU};

use crate::error::InputError;
use crate::math::Vec2;
use crate::shape::PolygonError;
use thiserror::Error;

/// What can go wrong in a curve-shortening-flow run.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CsfError {
    /// A parameter is out of range.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The initial polygon is not admissible.
    #[error(transparent)]
    Polygon(#[from] PolygonError),
    /// The crystalline scheme was given a non-convex polygon.
    #[error("invalid scheme = crystalline for a non-convex polygon: the crystalline (fixed-normal) scheme needs a convex curve; use --scheme bgn or explicit")]
    NotConvex,
    /// An explicit step above the stability bound was requested.
    #[error("explicit scheme unstable: dt = {dt:.6e} exceeds the stability bound h²/2 = {bound:.6e} (h = {h:.6e}, the minimum edge length, at t = {t:.6e}); lower --dt or --explicit-cfl (≤ 1), or use --scheme bgn")]
    StabilityBound {
        /// The requested step.
        dt: f64,
        /// `h²/2`.
        bound: f64,
        /// Minimum edge length.
        h: f64,
        /// Time of the step.
        t: f64,
    },
    /// The run blew up (detected instability); nothing is written.
    #[error("instability detected at t = {t:.6e} (step {step}): {reason}")]
    Unstable {
        /// Time.
        t: f64,
        /// Step number.
        step: usize,
        /// What was seen.
        reason: String,
    },
    /// The curve lost embeddedness (a numerical failure: the exact flow keeps it embedded).
    #[error(
        "the curve self-intersects at t = {t:.6e} (edges {e1} and {e2}); the discretisation failed"
    )]
    LostEmbedding {
        /// Time.
        t: f64,
        /// First edge.
        e1: usize,
        /// Second edge.
        e2: usize,
    },
    /// A degenerate discrete curve (zero-length edge and the like).
    #[error("degenerate curve: {reason}")]
    Degenerate {
        /// What happened.
        reason: String,
    },
    /// The linear solver failed.
    #[error("linear solver: {message}")]
    Solver {
        /// The cause.
        message: String,
    },
}

/// A time-stepping scheme for `V = κ` on a closed polygon.
pub trait CsfScheme {
    /// Short name (`bgn`, `explicit`, `crystalline`).
    fn name(&self) -> &'static str;
    /// Literature reference.
    fn citation(&self) -> &'static str;
    /// The current curve (closed, counter-clockwise).
    fn curve(&self) -> &[Vec2];
    /// Advances by `dt`.
    fn step(&mut self, dt: f64) -> Result<(), CsfError>;
    /// The largest stable step for an explicit scheme (`None`: unconditionally stable).
    fn stable_dt(&self) -> Option<f64> {
        None
    }
    /// Number of fixed normals (crystalline only).
    fn normals(&self) -> Option<usize> {
        None
    }
    /// Order of the time discretisation, where the scheme offers a choice (BGN).
    fn time_order(&self) -> Option<u8> {
        None
    }
    /// The instantaneous area rate `dA/dt` where it is not the constant `−2π` of `V = κ`
    /// (the crystalline scheme with a power `P ≠ 1`); `None`: `−2π`.
    fn area_rate(&self) -> Option<f64> {
        None
    }
}
