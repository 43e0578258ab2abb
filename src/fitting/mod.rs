//! The fitting helpers the models and the analyses share, below both: the bilinear break `μ*`
//! of `b/a(μ)` ([`bilinear`]), the power-law extinction fit of a vanishing face
//! ([`extinction`]) and the golden-section search both use ([`golden`]). Imports nothing of the
//! crate: the flows read their own series with it, and [`crate::analysis`] (the DEM's analyses,
//! above `dem`) re-exports it.

pub mod bilinear;
pub mod extinction;
pub mod golden;

pub use bilinear::{fit_bilinear, resolved_break, BilinearFit, NoBreak};
