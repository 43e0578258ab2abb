//! The studies as library records, above the models and their analyses: each study's record
//! (what it writes, read back by the commands that compose studies) and its figures drawn
//! beside it, the way [`crate::compare`] is. `cli` maps flags to them; `run` and `figures` read
//! them from here, never from another CLI file.
//!
//! * [`phases`] — `dem phases`: `phases_summary.json`, `fragment_histogram.csv`, `phases.png`,
//!   `fragments.png`;
//! * [`pool`] — `dem pool`: the phase diagrams of independent packings pooled,
//!   `phases_pooled.json`;
//! * [`onset`] — `dem onset`: the onset of damage across body sizes, `onset_summary.json`;
//! * [`sequence`] — `dem sequence`, `dem sweep`: the figure `sequence.png` of their rows;
//! * [`analyze`] — `analyze`: the scaling laws of a sweep, `scaling.json`, `mass_curves.csv`,
//!   `scaling_*.png` (redrawn from the record alone by [`analyze::draw_recorded`]);
//! * [`threads`] — the rule of every `--threads` (one global pool, at most 4 × the cores).
//!
//! Still in `cli/` (issue 33 item 1, not yet moved): the runners of `dem phases`, `dem sweep`,
//! `dem sequence` (task loops with progress bars).
//!
//! May import `dem`, `analysis`, `io`, `sweep`, `paper`; never `cli`.

pub mod analyze;
pub mod onset;
pub mod phases;
pub mod pool;
pub mod sequence;
pub mod threads;
