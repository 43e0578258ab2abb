//! The comparator (docs/shape.md, docs/analysis.md §4, docs/contracts.md): every model's recorded series on one axis, the
//! relative abraded mass `μ`, and the transition `μ*` of each by both definitions of §5.
//!
//! * [`align`] — the common grid, a series read on it, ensembles of DEM sequences, and the
//!   readings of `μ*`: (A) where `S/S0` vanishes or falls to a level, (B) the bilinear break of
//!   `b/a` or its onset;
//! * [`params`] — [`CompareParams`] (the flags' defaults and checks) and [`CompareError`];
//! * [`study`] — the whole comparison: [`CompareParams`] in, a [`Comparison`] out (the rows
//!   of `compare.csv`, the summary `compare_summary.json`, `params.toml`);
//! * [`fit`](mod@fit) — the fit of a flow family's power to the DEM descriptors (χ² over the grid);
//! * [`flow_fit`] — the comparison's fit of `V = K^P` to the DEM: its flow runs and `fit.json`;
//! * [`figure`] — `compare.png` and `compare_fit.png`, drawn from the rows and the summary.
//!
//! May import `series`, `analysis`, `flow` (the fit's runs), `io`; never `cli`.

pub mod align;
pub mod figure;
pub mod fit;
pub mod flow_fit;
pub mod params;
pub mod study;

pub use align::*;
pub use flow_fit::{fit, FitOutcome};
pub use params::{list_text, parse_levels, parse_powers, CompareError, CompareParams, WINDOW_MOVE};
pub use study::{compare, BothWays, Comparison, Resolved, Summary};

/// The paper's transition between the two geometric phases, `μ* ≈ 0.34` (Pál, Domokos, Kun,
/// *Sci. Rep.* 11, 2021): the reference every model's `μ*` is set against.
pub const PAPER_MU_STAR: f64 = crate::paper::MU_STAR;
