//! The record of `attrition dem phases` (docs/dem.md §8, docs/analysis.md §1): the summary
//! `phases_summary.json` ([`PhasesSummary`]), its onset readings ([`va_readings`]), the rows of
//! `fragment_histogram.csv` ([`HistogramRow`]), read back by `dem pool`, `dem onset`, `run` and
//! `figures`; its figures `phases.png` and `fragments.png` are drawn beside it ([`draw`]).

use crate::analysis::phase_diagram::{
    fragmentation_velocity, log_histogram, loss_onset, mean_with_error, ratio_with_error, Estimate,
};
use crate::dem::dynamics::step::{StepLimit, TimeStep};
use crate::dem::dynamics::world::DemError;
use crate::dem::impact::phase_sweep::{GridImpact, OnsetRow, PhasesParams};
use crate::dem::impact::row::ImpactRow;
use crate::dem::impact::specimen::Specimen;
use crate::io::{write_csv, write_json, OutputError};
use crate::paper::{VA_OVER_VF, VA_OVER_VF_ERR};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use thiserror::Error;

mod plot;
mod run;
pub use plot::{draw, plot, DrawError};
pub use run::{run, PhasesOutcome, PhasesRun};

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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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

/// The loss per impact that defines the second onset, `v(1 %)`.
const ONSET_LOSS: f64 = 0.01;

/// What the summary of a finished phase diagram is made from.
pub struct Finished<'a> {
    /// Every grid impact, in task order (speeds, then orientations).
    pub grid_impacts: &'a [GridImpact],
    /// The onset of every orientation whose grid brackets it.
    pub onset: Vec<OnsetRow>,
    /// The orientations whose grid does not bracket the onset.
    pub unbracketed: Vec<u32>,
    /// The grid.
    pub grid: &'a PhasesParams,
    /// The master seed (the bootstrap of `v_f` too).
    pub seed: u64,
    /// The body, its parameters and its step.
    pub spec: &'a Specimen<'a>,
    /// Wall time of this invocation's impacts \[s\].
    pub wall_seconds: f64,
    /// CPU time of this invocation \[s\].
    pub cpu_seconds: Option<f64>,
    /// Impacts this invocation ran (grid and bisections).
    pub impacts_run: usize,
    /// Worker threads.
    pub threads: usize,
    /// Where the body came from.
    pub sample: String,
}

/// Why a finished phase diagram has no summary.
#[derive(Debug, Error)]
pub enum SummaryError {
    /// No grid rows: no `v_f`.
    #[error("no v_f: the grid has no rows")]
    NoVf,
    /// The step of a grid speed could not be estimated.
    #[error(transparent)]
    Step(#[from] DemError),
}

impl PhasesSummary {
    /// The summary of the finished phase diagram `f`: `v_f` (bootstrapped), `v_a` and the
    /// other onset readings, the steps, the costs; `warn` hears when `v_f` is only a bound (its
    /// maximum at an end of the grid).
    pub fn of(f: Finished<'_>, warn: &mut dyn FnMut(&str)) -> Result<Self, SummaryError> {
        let rows: Vec<ImpactRow> = f.grid_impacts.iter().map(|g| g.row).collect();
        let costs: Vec<Option<f64>> = f
            .grid_impacts
            .iter()
            .map(|g| g.wall_s)
            .chain(f.onset.iter().map(|o| o.wall_s))
            .collect();
        let onset_impacts: usize = f.onset.iter().map(|o| o.impacts as usize).sum();
        let grid = f.grid.grid();
        let v_f = fragmentation_velocity(&rows, 200, f.seed).ok_or(SummaryError::NoVf)?;
        let v_f_at_grid_edge = v_f.value <= grid[0] || v_f.value >= grid[grid.len() - 1];
        if v_f_at_grid_edge {
            warn(&format!(
                "warning: the maximum of <m_2nd> is at an end of the grid (v0 = {} m/s): v_f is only a bound; widen --v0-min/--v0-max",
                v_f.value
            ));
        }
        let v_a = mean_with_error(&f.onset.iter().map(OnsetRow::v_a).collect::<Vec<_>>());
        let va_over_vf = v_a.map(|va| ratio_with_error(va, v_f));
        let (v_1pct, v_1pct_unbracketed) = loss_onset(&rows, ONSET_LOSS);
        let step = f.spec.step;
        let dt_by_speed = grid
            .iter()
            .map(|&v0| f.spec.impact_step(v0))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(PhasesSummary {
            v_a,
            v_f,
            v_f_at_grid_edge,
            va_over_vf,
            v_1pct,
            v1pct_over_vf: v_1pct.map(|v| ratio_with_error(v, v_f)),
            v_1pct_unbracketed,
            va_readings: va_readings(&rows, &f.onset, v_a, v_f),
            paper_va_over_vf: crate::paper::VA_OVER_VF,
            paper_va_over_vf_err: crate::paper::VA_OVER_VF_ERR,
            onset: f.onset,
            onset_unbracketed: f.unbracketed,
            impacts: rows.len(),
            onset_impacts,
            n_orientations: f.grid.samples,
            n_packings: 1,
            particles: f.spec.sample.len(),
            beams: f.spec.sample.beams.len(),
            dt: step.dt,
            dt_critical: step.dt_critical,
            dt_by_speed,
            mean_steps: rows.iter().map(|r| r.steps as f64).sum::<f64>() / rows.len() as f64,
            wall_seconds: f.wall_seconds,
            cpu_seconds: f.cpu_seconds,
            // `+ 0.0`: an empty f64 sum is −0.0, which would print as "-0.0 s".
            impact_seconds_total: costs.iter().flatten().sum::<f64>() + 0.0,
            tasks_untimed: costs.iter().filter(|c| c.is_none()).count(),
            impacts_run: f.impacts_run,
            impacts_per_hour: (f.impacts_run > 0 && f.wall_seconds > 0.0)
                .then(|| f.impacts_run as f64 * 3600.0 / f.wall_seconds),
            threads: f.threads,
            sample: f.sample,
        })
    }

    /// The summary line on standard output (`step`: the beam network's, `out`: where it is).
    pub fn report(&self, step: &TimeStep, out: &Path) -> String {
        let summary = self;
        let (v_f, v_a, va_over_vf, v_1pct) =
            (summary.v_f, summary.v_a, summary.va_over_vf, summary.v_1pct);
        let (rows_len, onset_impacts, wall_seconds) =
            (summary.impacts, summary.onset_impacts, summary.wall_seconds);
        let samples = summary.n_orientations;
        let fmt = |e: Option<Estimate>| {
            e.map(|e| format!("{:.4} ± {:.4}", e.value, e.err))
                .unwrap_or_else(|| "n/a (no bracket)".into())
        };
        format!(
            "v_f = {:.3} ± {:.3} m/s, v_a = {} m/s, v_a/v_f = {} (paper {VA_OVER_VF} ± {VA_OVER_VF_ERR}), v(1 %) = {} \
             m/s, v(1 %)/v_f = {}; {} orientations; dt = {:.3e} s ({:.2} of the critical {:.3e} s{}); \
             {} impacts + {} in bisections; {:.1} s wall now, {:.1} s of impacts in all{} -> {}",
            v_f.value,
            v_f.err,
            fmt(v_a),
            fmt(va_over_vf),
            fmt(v_1pct),
            fmt(v_1pct.map(|v| ratio_with_error(v, v_f))),
            samples,
            step.dt,
            step.fraction_of_critical.unwrap_or(f64::NAN),
            step.dt_critical.unwrap_or(f64::NAN),
            contact_note(&summary.dt_by_speed),
            rows_len,
            onset_impacts,
            wall_seconds,
            summary.impact_seconds_total,
            if summary.tasks_untimed > 0 {
                format!(
                    " ({} task files without a recorded time)",
                    summary.tasks_untimed
                )
            } else {
                String::new()
            },
            out.display()
        )
    }
}

/// What the contacts did to the step of the grid speeds `steps` (slowest first): `""` when
/// the beams' step ran at every speed, else from which speed the contacts shortened it and
/// to what at the fastest.
fn contact_note(steps: &[TimeStep]) -> String {
    let mut short = steps.iter().filter(|s| s.limited_by == StepLimit::Contacts);
    match (short.next(), steps.last()) {
        (Some(first), Some(last)) => format!(
            "; shortened by the contacts from v0 = {:.2} m/s, to {:.3e} s at {:.2} m/s",
            first.v0.unwrap_or(f64::NAN),
            last.dt,
            last.v0.unwrap_or(f64::NAN)
        ),
        _ => String::new(),
    }
}

/// Writes `fragment_histogram.csv` (log bins, 4 per decade from below one particle's mass,
/// per speed above `v_f`; every fragment of every impact stays in its task file).
pub fn write_fragments(
    dir: &Path,
    grid: &[GridImpact],
    v_f: f64,
    particles: usize,
) -> Result<(), OutputError> {
    let lo = 10f64.powf((0.5 / particles.max(1) as f64).log10().floor());
    let mut speeds: Vec<f64> = grid.iter().map(|g| g.row.v0).filter(|&v| v > v_f).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let mut hist = Vec::new();
    for v0 in speeds {
        let at: Vec<&GridImpact> = grid.iter().filter(|g| g.row.v0 == v0).collect();
        let masses: Vec<f64> = at
            .iter()
            .flat_map(|g| g.fragments.iter().copied())
            .collect();
        let h = log_histogram(&masses, lo, 1.0, 4);
        for (k, &count) in h.counts.iter().enumerate() {
            let (m_lo, m_hi) = (h.edges[k], h.edges[k + 1]);
            hist.push(HistogramRow {
                v0,
                m_lo,
                m_hi,
                count,
                impacts: at.len(),
                density: count as f64 / (at.len() as f64 * (m_hi - m_lo)),
            });
        }
    }
    write_csv(&dir.join("fragment_histogram.csv"), &hist)
}
