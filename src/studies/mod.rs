//! The studies as library records, above the models and their analyses: each study's record
//! (what it writes, read back by the commands that compose studies) and its figures drawn
//! beside it, the way [`crate::compare`] is. `cli` maps flags to them; `run` and `figures` read
//! them from here, never from another CLI file.
//!
//! * [`phases`] — `dem phases`: `phases_summary.json`, `fragment_histogram.csv`, `phases.png`,
//!   `fragments.png`;
//! * [`onset`] — `dem onset`: the onset of damage across body sizes, `onset_summary.json`;
//! * [`pool`] — `dem pool`: the phase diagrams of independent packings pooled,
//!   `phases_pooled.json`.
//!
//! May import `dem`, `analysis`, `io`, `sweep`, `paper`; never `cli`.

pub mod onset;
pub mod phases;
pub mod pool;
