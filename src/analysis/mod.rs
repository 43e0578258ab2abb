//! Analysis of recorded series, above the models: the fitting helpers of [`crate::fitting`]
//! re-exported (the bilinear break `μ*` of `b/a(μ)`, [`bilinear`]; the power-law extinction fit
//! of a vanishing face, [`extinction`]), the single-impact phase diagram of the DEM (`v_f`, `v_a`: [`phase_diagram`]) and the scaling laws
//! of its impact sequences (`m_r^a`, `v_c`, `α`, `β`, `γ`: [`scaling`]); what the data do not
//! determine, and why, is one representation for all of them ([`determined`]).

pub mod determined;
pub mod onset;
pub mod phase_diagram;
pub mod scaling;

// The fitting helpers live below the models ([`crate::fitting`]); their old paths
// (`analysis::bilinear`, `analysis::golden`, …) stay valid for the analyses.
pub use crate::fitting::{bilinear, extinction, golden};
pub use crate::fitting::{fit_bilinear, resolved_break, BilinearFit, NoBreak};
