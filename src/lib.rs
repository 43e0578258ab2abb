//! # attrition
//!
//! Two ways of modelling how rock fragments wear down under repeated impacts, side by side:
//!
//! * **mean field** ([`flow`]): curvature-driven flows — the curve-shortening flow `V = κ` on
//!   polygons (2D) and the Gauss curvature flow `V = K` on convex polytopes (3D);
//! * **microscopic** ([`dem`]): a bonded-particle discrete element model, single impacts and
//!   impact sequences;
//! * shared **shape descriptors** ([`shape`]) so that both are measured the same way on the
//!   relative abraded mass `μ = 1 − m_r`, one recorded-series type ([`series`]) and the
//!   **comparator** ([`compare`]) that aligns every model on `μ` and finds `μ*` both ways.
//!
//! Data flows one way: scene → model → time series → analysis → CSV/PNG ([`io`]).
//! Models never write files; they return series.
//!
//! Reference: Pál, Domokos, Kun, "Curvature flows, scaling laws and the geometry of attrition
//! under impacts", *Sci. Rep.* 11 (2021), doi:10.1038/s41598-021-00030-1.

/// The commit this build was made from (`git rev-parse --short=12 HEAD` at build time, by
/// `build.rs`; `unknown` outside a git checkout): what a record says made it.
pub const BUILD_COMMIT: &str = env!("ATTRITION_COMMIT");

pub mod analysis;
pub mod clock;
pub mod compare;
pub mod dem;
pub mod error;
pub mod figures;
pub mod fitting;
pub mod flow;
pub mod io;
pub mod math;
pub mod paper;
pub mod series;
pub mod shape;
pub mod studies;
pub mod sweep;
pub mod tasks;

/// The master seed every seeded command and parameter set starts from unless told otherwise
/// (`--seed`; packings, orientations, sequences, bootstraps).
pub const DEFAULT_SEED: u64 = 1;
