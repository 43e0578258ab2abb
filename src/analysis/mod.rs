//! Analysis of recorded series, shared by every model: the bilinear break `μ*` of `b/a(μ)`
//! ([`bilinear`]), the power-law extinction fit of a vanishing face ([`extinction`]), and the
//! single-impact phase diagram of the DEM (`v_f`, `v_a`: [`phase_diagram`]) and the scaling laws
//! of its impact sequences (`m_r^a`, `v_c`, `α`, `β`, `γ`: [`scaling`]); what the data do not
//! determine, and why, is one representation for all of them ([`determined`]).

pub mod bilinear;
pub mod determined;
pub mod extinction;
pub mod golden;
pub mod onset;
pub mod phase_diagram;
pub mod scaling;

pub use bilinear::{fit_bilinear, resolved_break, BilinearFit, NoBreak};
