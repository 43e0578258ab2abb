//! The record of `attrition analyze` (docs/analysis.md §2–3, [`crate::analysis::scaling`]):
//! the scaling laws of a sweep of impact sequences, [`AnalyzeRun`] and
//! [`AnalyzeParams`] → [`run`] → [`ScalingRecord`] (`scaling.json`, `mass_curves.csv` and
//! the figures beside it, [`ScalingPngs`]; [`draw_recorded`] redraws them from the record
//! alone). Simulates nothing: it reads `SWEEP_DIR/sequences.csv` (or, with `partial`, the
//! finished sequences in `SWEEP_DIR/tasks/`) and writes into `out` (default `SWEEP_DIR`):
//!
//! * `scaling.json` — `v_c`, `vc_over_vf`, `alpha`, `beta`, `gamma`, `saturated_c_over_a`,
//!   `saturated_b_over_a` (each `{value, err}`, or `{value: null, err: null, reason}` where
//!   the data do not determine it: [`crate::analysis::determined`], the rules `compare
//!   --fit` and `run`'s summary.md use too; older records' `null` still reads),
//!   `v_c_plateau`, `vc_plateau_over_vf` and `plateau` (`v_c` where the residue stops
//!   levelling off: `late_loss` per speed, the bracket, the threshold),
//!   `m_r_asymptotic` per speed (`v0`, `value` (the fit's, drawn), `err` (`null` with a
//!   `reason` where `m_r^a` is not determined), `n_c`, `reached`), `speeds_left_out` (of a
//!   `--partial` analysis: fewer than two finished sequences), `alpha_lifetime`
//!   (`N_c ∝ v0^−α`), `gamma_pca`, the collapse dispersions, the abrasion-phase speeds, the
//!   paper's values beside them; `v_c_amplitude`, the `A` of the power law, so that
//!   `--replot` redraws the figures from this record alone;
//! * `mass_curves.csv` — `v0,impact,m_r_mean,m_r_err,sequences`;
//! * `scaling_mass.png` (`m_r` against `N`, raw and collapsed), `scaling_asymptote.png`
//!   (`m_r^a` against `v0` with the power law), `scaling_shape.png` (`c/a`, `b/a` against `N`,
//!   raw and collapsed), `scaling_shape_mu.png`.
//!
//! May import `dem`, `analysis`, `io`, `paper`; never `cli`.

use crate::analysis::phase_diagram::{mean_with_error, Estimate};
use crate::analysis::scaling::{group, AnalyzeParams, SpeedGroup};
use crate::dem::sequence::{SequenceResult, SequenceRow};
use crate::error::InputError;
use crate::io::{read_csv, write_csv, write_json, OutLock, OutputError};
use thiserror::Error;

mod figures;
mod record;

use figures::Drawn;
pub use figures::{draw_recorded, ScalingPngs};
use record::summarise;
pub use record::ScalingRecord;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Why an analysis (or a redraw of its figures) failed; the messages name the flags of
/// `attrition analyze`.
#[derive(Debug, Error)]
pub enum AnalyzeError {
    /// A flag or parameter out of its range, or records that do not determine the laws.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A file that could not be read or written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The worker threads.
    #[error(transparent)]
    Threads(#[from] super::threads::ThreadsError),
    /// A record that is not what it should be, and why.
    #[error("{0}")]
    Invalid(String),
    /// A step that failed (`what`), and its cause.
    #[error("{what}")]
    Because {
        /// What failed.
        what: String,
        /// Why.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// `Result` of the analysis.
pub type Result<T, E = AnalyzeError> = std::result::Result<T, E>;

/// Says what failed in front of an error (the cause stays its source).
trait Because<T> {
    fn because(self, what: impl FnOnce() -> String) -> Result<T>;
}

impl<T, E: std::error::Error + Send + Sync + 'static> Because<T> for std::result::Result<T, E> {
    fn because(self, what: impl FnOnce() -> String) -> Result<T> {
        self.map_err(|e| AnalyzeError::Because {
            what: what(),
            source: Box::new(e),
        })
    }
}

/// What `analyze` reads and where it writes (what it computes is [`AnalyzeParams`]): the
/// sweep, the phase diagram, whether to read the tasks of a running sweep, threads, the
/// output directory (default the sweep's).
#[derive(Debug, Clone, Default)]
pub struct AnalyzeRun {
    /// The `dem sweep` directory.
    pub sweep: PathBuf,
    /// Its sample's `phases_summary.json`.
    pub phases: Option<PathBuf>,
    /// Read the finished sequences from `sweep/tasks`.
    pub partial: bool,
    /// Worker threads (0 = one per core).
    pub threads: usize,
    /// Output directory (default: `sweep`).
    pub out: Option<PathBuf>,
}

impl AnalyzeRun {
    /// The sweep `sweep`, written into itself, with the phase diagram `phases`.
    pub fn of(sweep: PathBuf, phases: Option<PathBuf>) -> Self {
        Self {
            sweep,
            phases,
            ..Self::default()
        }
    }
}

#[derive(Debug, Serialize, Deserialize)]
struct MassRow {
    v0: f64,
    impact: u32,
    m_r_mean: f64,
    m_r_err: f64,
    sequences: usize,
}

/// The rows of the finished sweep `sweep` (its `sequences.csv`, `csv`), checked as read
/// ([`crate::dem::sequence::check_rows`]).
pub(super) fn read_checked(sweep: &Path, csv: &Path) -> Result<Vec<SequenceRow>> {
    let rows: Vec<SequenceRow> = read_csv(csv)?;
    let impacts = crate::dem::sequence::recorded_impacts(&sweep.join("params.toml"));
    crate::dem::sequence::check_rows(&rows, impacts).map_err(|why| {
        AnalyzeError::Invalid(format!(
            "invalid {}: {why} (the file is damaged: rerun the `dem sweep` that wrote it, with \
             the same flags and --out, to merge its finished tasks into it again)",
            csv.display()
        ))
    })?;
    Ok(rows)
}

fn read_rows(a: &AnalyzeRun) -> Result<Vec<SequenceRow>> {
    let csv = a.sweep.join("sequences.csv");
    if !a.partial {
        if !csv.exists() {
            return Err(AnalyzeError::Invalid(format!(
                "invalid SWEEP_DIR = {}: no sequences.csv (the sweep is unfinished or this is not \
                 a `dem sweep` directory); finish it, or pass --partial to read DIR/tasks",
                a.sweep.display()
            )));
        }
        return read_checked(&a.sweep, &csv);
    }
    read_task_rows(&a.sweep, "SWEEP_DIR")
}

/// The rows of every sequence finished so far in the sweep `sweep` (its `tasks/*.json`, a
/// sweep still running: `--partial`), in the order of their file names; `flag` names the
/// sweep directory in an error (`SWEEP_DIR`, `--dem`).
pub(crate) fn read_task_rows(sweep: &Path, flag: &str) -> Result<Vec<SequenceRow>> {
    let dir = sweep.join("tasks");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .because(|| format!("invalid {flag} = {}: no tasks/ directory", sweep.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    let mut rows = Vec::new();
    for f in files {
        let text =
            std::fs::read_to_string(&f).because(|| format!("cannot read {}", f.display()))?;
        let r: SequenceResult =
            serde_json::from_str(&text).because(|| format!("{} is not a sequence", f.display()))?;
        rows.extend(r.rows);
    }
    Ok(rows)
}

fn read_vf(path: &Path) -> Result<Estimate> {
    #[derive(Deserialize)]
    struct S {
        v_f: Estimate,
    }
    let text = std::fs::read_to_string(path)
        .because(|| format!("cannot read --phases {}", path.display()))?;
    let s: S = serde_json::from_str(&text).because(|| {
        format!(
            "invalid --phases = {}: not a phases_summary.json (no v_f)",
            path.display()
        )
    })?;
    Ok(s.v_f)
}

/// A TOML record (`params.toml`), if there and readable.
fn read_record(path: &Path) -> Option<toml::Value> {
    toml::from_str(&std::fs::read_to_string(path).ok()?).ok()
}

/// Refuses a phase diagram (`--phases`) of another sample than the sweep's (issue 24 defect
/// 10): its body size (`particles` of `phases_summary.json` against the sweep's
/// `params.toml`), and where both records hold them, the sample's fingerprint and the DEM
/// parameters (`[dem]`) of its `params.toml` beside it. The error names what differs.
fn check_phases_match(phases: &Path, sweep: &Path) -> Result<()> {
    let Some(sw) = read_record(&sweep.join("params.toml")) else {
        return Ok(());
    };
    let text = std::fs::read_to_string(phases)
        .because(|| format!("cannot read --phases {}", phases.display()))?;
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
    let mut diffs = Vec::new();
    if let (Some(p), Some(s)) = (
        summary.get("particles").and_then(serde_json::Value::as_u64),
        sw.get("particles").and_then(toml::Value::as_integer),
    ) {
        if p != s as u64 {
            diffs.push(format!("particles: {p} there, {s} in the sweep"));
        }
    }
    let beside = phases.parent().map(|d| d.join("params.toml"));
    if let Some(ph) = beside.as_deref().and_then(read_record) {
        let fp = |v: &toml::Value| {
            v.get("sample_fingerprint")
                .and_then(toml::Value::as_str)
                .map(str::to_string)
        };
        if let (Some(p), Some(s)) = (fp(&ph), fp(&sw)) {
            if p != s {
                diffs.push(format!("sample_fingerprint: {p} there, {s} in the sweep"));
            }
        }
        if let (Some(p), Some(s)) = (ph.get("dem"), sw.get("dem")) {
            // Single impacts do not use `[dem.sequence]` (the residue between impacts); the
            // phase diagram, possibly the older record, lacks the fields added since
            // wherever it implies their value (`sweep::IMPLIED_BY_OLDER_RECORDS`).
            diffs.extend(
                crate::sweep::impact_dem_diff(p, s)
                    .into_iter()
                    .map(|d| format!("dem.{d} (was: --phases, now: the sweep)")),
            );
        }
    }
    if diffs.is_empty() {
        return Ok(());
    }
    Err(InputError::new(
        "--phases",
        phases.display(),
        format!(
            "is the phase diagram of another sample or parameter set than the sweep {} ({}): \
             give the phases_summary.json of a `dem phases` run on the sweep's sample",
            sweep.display(),
            diffs.join("; ")
        ),
    )
    .into())
}

/// The analysis `p` of the sweep `a.sweep` (reading and writing as `a` says): writes its
/// record, `mass_curves.csv` and the figures, and returns the record (its
/// [`ScalingRecord::report`] is what `analyze` prints). `warn` hears what a `partial`
/// analysis leaves out.
pub fn run(a: &AnalyzeRun, p: &AnalyzeParams, warn: &mut dyn FnMut(&str)) -> Result<ScalingRecord> {
    p.validate()?;
    let v_f = a.phases.as_deref().map(read_vf).transpose()?;
    if let Some(p) = &a.phases {
        check_phases_match(p, &a.sweep)?;
    }
    super::threads::configure_threads(a.threads)?;
    let rows = read_rows(a)?;
    if rows.is_empty() {
        return Err(AnalyzeError::Invalid(format!(
            "invalid SWEEP_DIR = {}: it holds no sequence yet",
            a.sweep.display()
        )));
    }
    let out = a.out.clone().unwrap_or_else(|| a.sweep.clone());
    let _lock = OutLock::acquire(&out).map_err(|e| {
        if a.partial && a.out.is_none() {
            // A running sweep holds its directory, where the analysis writes by default.
            AnalyzeError::Because {
                what: "analyze --partial writes into SWEEP_DIR unless --out is given, and the \
                       sweep still running there holds it: give --out DIR for the partial \
                       analysis"
                    .into(),
                source: Box::new(e),
            }
        } else {
            e.into()
        }
    })?;
    let mut groups = group(&rows);
    // A running sweep (--partial) may have finished one sequence of a speed: that speed has
    // no bootstrap error, so it is left out, and said (issue 34 defect 5).
    let mut speeds_left_out = Vec::new();
    if a.partial && groups.iter().any(|g| g.sequences.len() >= 2) {
        groups.retain(|g| {
            let keep = g.sequences.len() >= 2;
            if !keep {
                speeds_left_out.push([g.v0, g.sequences.len() as f64]);
            }
            keep
        });
        if !speeds_left_out.is_empty() {
            warn(&format!(
                "note: --partial leaves out {} (fewer than two finished sequences: no bootstrap \
                 error)",
                speeds_left_out
                    .iter()
                    .map(|p| format!("v0 = {} m/s ({} sequence)", p[0], p[1]))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
    }
    // What the data cannot determine is refused, not reported with a vanishing error
    // (issue 24: one sequence per speed gave "m_r^a = 0.9692 ± 0.0000"): the errors are a
    // bootstrap over the sequences of a speed, and the asymptotic mass needs a mass curve.
    if groups.iter().all(|g| g.sequences.len() < 2) {
        return Err(InputError::new(
            "SWEEP_DIR",
            a.sweep.display(),
            "has one sequence per speed: the errors (a bootstrap over each speed's sequences) \
             cannot be estimated; run the sweep with --sequences >= 2",
        )
        .into());
    }
    let longest = groups
        .iter()
        .flat_map(|g| g.sequences.iter().map(|s| s.len()))
        .max()
        .unwrap_or(0);
    let all_destroyed = groups
        .iter()
        .flat_map(|g| g.sequences.iter())
        .all(|s| s.last().is_some_and(|r| r.particles <= 1));
    if longest < 4 && all_destroyed {
        return Err(InputError::new(
            "SWEEP_DIR",
            a.sweep.display(),
            format!(
                "every sequence was destroyed (one particle left) by impact {}: there is no \
                 residue whose mass curve m_r(N) could be fitted; run the sweep at slower \
                 speeds (--v0)",
                longest.saturating_sub(1)
            ),
        )
        .into());
    }
    if longest < 4 {
        return Err(InputError::new(
            "SWEEP_DIR",
            a.sweep.display(),
            format!(
                "its longest sequence has {} impacts: the mass curve m_r(N) cannot be fitted; \
                 run the sweep with --impacts >= 3",
                longest.saturating_sub(1)
            ),
        )
        .into());
    }
    let (laws, reps) = p.laws(&groups);
    let json = summarise(&laws, &reps, &groups, v_f, a, p, speeds_left_out);
    write_json(&out.join("scaling.json"), &json)?;
    write_csv(
        &out.join("mass_curves.csv"),
        &mass_rows(&groups, laws.n_max),
    )?;
    // The figures draw what the record says (what it leaves undetermined is not drawn), the
    // same as `--replot` from the file.
    Drawn::of(&json, &out.join("scaling.json"))?.plots(&groups, &ScalingPngs::in_dir(&out))?;
    Ok(json)
}

fn mass_rows(groups: &[SpeedGroup], n_max: usize) -> Vec<MassRow> {
    let mut out = Vec::new();
    for g in groups {
        for n in 0..=n_max {
            let v: Vec<f64> = g
                .sequences
                .iter()
                .filter_map(|s| s.get(n).or(s.last()).map(|r| r.m_r))
                .collect();
            let Some(m) = mean_with_error(&v) else {
                continue;
            };
            out.push(MassRow {
                v0: g.v0,
                impact: n as u32,
                m_r_mean: m.value,
                m_r_err: m.err,
                sequences: v.len(),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn validation(d: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("validation")
            .join(d)
    }

    /// The analysis of a committed sweep reads back as the record it returned.
    #[test]
    fn the_record_reads_back_as_written() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let a = AnalyzeRun {
            // The global pool, shared with the other tests of this process (a count builds it).
            threads: 0,
            out: Some(dir.path().to_path_buf()),
            ..AnalyzeRun::of(validation("compare/readings_n1000/sweep"), None)
        };
        let p = AnalyzeParams {
            bootstrap: 20,
            ..AnalyzeParams::default()
        };
        let ran = run(&a, &p, &mut |_| {}).expect("the committed sweep analyses");
        let read = ScalingRecord::read(dir.path()).expect("its record reads back");
        assert_eq!(read, ran);
    }

    /// The committed `scaling.json` records read, but the two of `work_precision`, written
    /// before `m_r_last` and `fit_m_a` (issue 32 item 3), `v_c_amplitude` and the plateau
    /// reading were recorded.
    #[test]
    fn the_committed_records_read() {
        for d in [
            "dem/sequences/n2000_offset_healed/run",
            "dem/sequences/n2000/run",
            "dem/sequences/n12000/run",
            "dem/sequences/n12000_literal/run",
            "dem/sequences/n12000_offset_healed/run",
        ] {
            let r = ScalingRecord::read(&validation(d)).expect("a committed record reads");
            assert!(r.sequences > 0 && !r.m_r_asymptotic.is_empty(), "{d}");
        }
        for d in [
            "dem/work_precision/n300/run",
            "dem/work_precision/n1000/run",
        ] {
            let e = ScalingRecord::read(&validation(d)).expect_err("an older record");
            assert!(e.to_string().contains("missing field"), "{d}: {e}");
        }
    }
}
