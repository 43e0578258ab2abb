//! The studies as library records, above the models and their analyses: each study's record
//! (what it writes, read back by the commands that compose studies) and its figures drawn
//! beside it, the way [`crate::compare`] is. `cli` maps flags to them; `run` and `figures` read
//! them from here, never from another CLI file. Every record reads back what its `write` wrote
//! (`read(dir)`; a record of an older format is refused, naming the field it lacks).
//!
//! * [`phases`] — `dem phases`: its runner ([`phases::run`]: the grid and onset tasks,
//!   resumable and shardable), `phases_summary.json`, `fragment_histogram.csv`, `phases.png`,
//!   `fragments.png`;
//! * [`pool`] — `dem pool`: the phase diagrams of independent packings pooled,
//!   `phases_pooled.json`;
//! * [`onset`] — `dem onset`: the onset of damage across body sizes, `onset_summary.json`;
//! * [`sequence`] — `dem sequence`: its runner ([`sequence::run`]), `sequence_summary.json`,
//!   and the figure `sequence.png` of the rows of a sequence or a sweep;
//! * [`sweep`] — `dem sweep`: its runner ([`sweep::run`]: the task loop, checkpoints, merge),
//!   `sequences.csv`, `timing.csv`, `sweep_summary.json`;
//! * [`analyze`] — `analyze`: the scaling laws of a sweep, `scaling.json`, `mass_curves.csv`,
//!   `scaling_*.png` (redrawn from the record alone by [`analyze::draw_recorded`]);
//! * [`csf`] — `csf`: one curve-shortening flow ([`csf::run`]: the flow of
//!   [`crate::flow::csf`]), `csf.csv`, `csf_summary.json`, `csf.png`;
//! * [`gcf`] — `gcf`: one Gauss curvature flow ([`gcf::run`]), `gcf.csv`,
//!   `gcf_summary.json`, `gcf.png`;
//! * [`compare`] — the runner of `compare` ([`compare::run`]): the flows not given run on
//!   their default scenes, then the comparison and its fit, whose records and figures are
//!   [`crate::compare`]'s;
//! * [`impact`] — `dem impact`: one impact ([`impact::run`]), `impact.json` (read back by
//!   [`impact::ImpactRecord::read`]), with `vtk` its ParaView frames;
//! * [`pack`] — `dem pack`: one sample ([`pack::run`]), `sample.json`,
//!   `sample_summary.json`;
//! * [`compress`] — `dem compress`: one compression test ([`compress::run`]), `compress.csv`,
//!   `compress_summary.json`, `compress.png` ([`compress::draw_compress`], which
//!   `figures::dem_material` redraws from a directory).
//! * [`run`] — `attrition run`: the flows, a DEM sweep inside the body's abrasion phase, its
//!   analysis and comparison ([`run::run`]), `summary.md` ([`run::RunRecord`]).
//!
//! Beside them what every runner shares: [`source`] (where the body comes from, what the shared
//! flags map to), [`threads`] (the rule of every `--threads`), [`out`] (the output directories:
//! one study per directory, resumed only with its own parameters) and [`error`]. The runners
//! print their progress (bars on a terminal, lines in a batch log) on standard error; what a
//! command prints on standard output is each record's `report`.
//!
//! Still in `cli/`: the flags, their mapping to these parameters and the printing; no runner.
//!
//! May import `dem`, `flow`, `analysis`, `compare` (`μ*` of a sequence; the comparison),
//! `series`, `shape`, `io`, `sweep`, `paper`, `clock`, `error`; never `cli`.

pub mod analyze;
pub mod compare;
pub mod compress;
pub mod csf;
pub mod error;
pub mod gcf;
pub mod impact;
pub mod onset;
pub mod out;
pub mod pack;
pub mod phases;
pub mod pool;
pub mod run;
pub mod sequence;
pub mod source;
pub mod sweep;
pub mod threads;
