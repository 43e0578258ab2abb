//! The record of `attrition dem phases` (docs/dem.md §8, docs/analysis.md §1): the summary
//! `phases_summary.json` ([`PhasesSummary`]), its onset readings ([`va_readings`]), the rows of
//! `fragment_histogram.csv` ([`HistogramRow`]), read back by `dem pool`, `dem onset`, `run` and
//! `figures`; its figures `phases.png` and `fragments.png` are drawn beside it ([`draw`]).

use crate::analysis::phase_diagram::{ratio_with_error, Estimate};
use crate::dem::dynamics::step::TimeStep;
use crate::dem::impact::phase_sweep::OnsetRow;
use crate::dem::impact::row::ImpactRow;
use crate::io::{write_json, OutputError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use thiserror::Error;

mod plot;
pub use plot::{draw, plot, DrawError};

/// `phases_summary.json`.
#[derive(Debug, Serialize, Deserialize)]
pub struct PhasesSummary {
    pub v_a: Option<Estimate>,
    pub v_f: Estimate,
    /// Whether the maximum of <m_2nd> lies at an end of the grid (then v_f is only a bound:
    /// widen the range).
    #[serde(default)]
    pub v_f_at_grid_edge: bool,
    pub va_over_vf: Option<Estimate>,
    /// `v(1 %)`: the speed at which one impact abrades 1 % of the mass (`1 − m_1st = 0.01`),
    /// interpolated in ln v0 on the grid per orientation; mean ± standard error.
    #[serde(default)]
    pub v_1pct: Option<Estimate>,
    /// `v(1 %) / v_f`.
    #[serde(default)]
    pub v1pct_over_vf: Option<Estimate>,
    /// Orientations whose grid does not bracket 1 % loss.
    #[serde(default)]
    pub v_1pct_unbracketed: Vec<u32>,
    /// Every reading of the onset (`attrition::analysis::onset`): `first_beam` (= `v_a`),
    /// `first_particle`, `loss_0.1pct`, `loss_0.3pct`, `loss_1pct`, each `{v, over_vf}`
    /// (mean ± standard error over orientations; absent where no orientation brackets it).
    #[serde(default)]
    pub va_readings: std::collections::BTreeMap<String, VaReading>,
    pub paper_va_over_vf: f64,
    pub paper_va_over_vf_err: f64,
    /// Orientations whose onset was bracketed and bisected.
    pub onset: Vec<OnsetRow>,
    /// Orientations whose grid did not bracket the onset (all broken or none broken).
    pub onset_unbracketed: Vec<u32>,
    pub impacts: usize,
    pub onset_impacts: usize,
    /// Orientations per speed.
    #[serde(default)]
    pub n_orientations: usize,
    /// Independent packings (one sample file per sweep).
    #[serde(default)]
    pub n_packings: usize,
    pub particles: usize,
    pub beams: usize,
    /// The step of the sample's beam network \[s\] (`[step] dt` of `params.toml`): what an
    /// impact runs with unless its contacts need a shorter one (`dt_by_speed`).
    pub dt: f64,
    /// The critical step of the sample \[s\] (absent without an intact beam).
    #[serde(default)]
    pub dt_critical: Option<f64>,
    /// The step the impacts of every grid speed ran with, slowest first (the record of
    /// `impact.json`: the beams' and the contacts' critical steps and which one set it); a
    /// bisection impact runs by the same rule at its own speed. Absent in summaries written
    /// before it was recorded.
    #[serde(default)]
    pub dt_by_speed: Vec<TimeStep>,
    pub mean_steps: f64,
    /// Wall time of the impacts run by this invocation (resumed ones excluded) \[s\].
    pub wall_seconds: f64,
    /// CPU time (all threads) of this invocation \[s\].
    pub cpu_seconds: Option<f64>,
    /// Sum of the wall times recorded in the task files (grid impacts and bisections),
    /// whichever invocation ran them \[s\]: the study's cost when it was resumed. Tasks run
    /// in parallel, one per thread, so this is close to the CPU time of the whole study.
    #[serde(default)]
    pub impact_seconds_total: f64,
    /// Task files without a recorded wall time (written before it was recorded): their cost is
    /// missing from `impact_seconds_total`.
    #[serde(default)]
    pub tasks_untimed: usize,
    pub impacts_run: usize,
    pub impacts_per_hour: Option<f64>,
    pub threads: usize,
    pub sample: String,
}

/// Why the summary of a phase diagram given to `--runs` could not be read.
#[derive(Debug, Error)]
pub enum ReadError {
    /// The file is missing or unreadable.
    #[error("invalid --runs {}: cannot read {} (run `dem phases` into it to completion first)", dir.display(), path.display())]
    Unreadable {
        /// The phase-diagram directory.
        dir: PathBuf,
        /// Its `phases_summary.json`.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not a summary.
    #[error("invalid --runs {}: {} is corrupt", dir.display(), path.display())]
    Corrupt {
        /// The phase-diagram directory.
        dir: PathBuf,
        /// Its `phases_summary.json`.
        path: PathBuf,
        /// The cause.
        source: serde_json::Error,
    },
}

impl PhasesSummary {
    /// The `phases_summary.json` of a finished `dem phases` directory `dir` (given to `--runs`).
    pub fn read(dir: &Path) -> Result<Self, ReadError> {
        let path = dir.join("phases_summary.json");
        let text = std::fs::read_to_string(&path).map_err(|source| ReadError::Unreadable {
            dir: dir.to_path_buf(),
            path: path.clone(),
            source,
        })?;
        serde_json::from_str(&text).map_err(|source| ReadError::Corrupt {
            dir: dir.to_path_buf(),
            path,
            source,
        })
    }

    /// Writes `DIR/phases_summary.json`.
    pub fn write(&self, dir: &Path) -> Result<(), OutputError> {
        write_json(&dir.join("phases_summary.json"), self)
    }
}

/// One reading of the onset in `phases_summary.json`: the speed and its ratio to `v_f`.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct VaReading {
    pub v: Estimate,
    pub over_vf: Estimate,
}

/// The readings of the onset of `rows` ([`crate::analysis::onset::readings`]).
pub fn va_readings(
    rows: &[ImpactRow],
    onset: &[OnsetRow],
    v_a: Option<Estimate>,
    v_f: Estimate,
) -> std::collections::BTreeMap<String, VaReading> {
    crate::analysis::onset::readings(rows, onset, v_a)
        .into_iter()
        .filter_map(|(name, v)| {
            v.map(|v| {
                (
                    name.to_string(),
                    VaReading {
                        v,
                        over_vf: ratio_with_error(v, v_f),
                    },
                )
            })
        })
        .collect()
}

/// A row of `fragment_histogram.csv`.
#[derive(Debug, Serialize, Deserialize)]
pub struct HistogramRow {
    /// The impact speed [m/s].
    pub v0: f64,
    /// Lower edge of the mass bin (fraction of the body).
    pub m_lo: f64,
    /// Upper edge of the mass bin.
    pub m_hi: f64,
    /// Fragments in the bin.
    pub count: usize,
    /// Impacts at the speed.
    pub impacts: usize,
    /// Fragments per impact per unit mass fraction.
    pub density: f64,
}
