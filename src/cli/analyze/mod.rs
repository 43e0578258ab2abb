//! `attrition analyze SWEEP_DIR`: the scaling laws of a sweep of impact sequences (docs/analysis.md
//! §2–3, [`attrition::analysis::scaling`]) — the asymptotic residual mass `m_r^a(v0)`, `v_c` and
//! `β`, the collapse exponents `α` (mass) and `γ` (shape), the saturated axis ratios — with
//! bootstrap errors over sequences. Simulates nothing: it reads `SWEEP_DIR/sequences.csv`
//! (or, with `--partial`, the finished sequences in `SWEEP_DIR/tasks/`) and writes into
//! `--out` (default `SWEEP_DIR`):
//!
//! * `scaling.json` — `v_c`, `vc_over_vf`, `alpha`, `beta`, `gamma`, `saturated_c_over_a`,
//!   `saturated_b_over_a` (each `{value, err}`, or `{value: null, err: null, reason}` where
//!   the data do not determine it: `attrition::analysis::determined`, the rules `compare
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
//!   raw and collapsed). `--replot` redraws them from `sequences.csv` and the `scaling.json`
//!   in `--out`, without analysing again (`attrition figures` does the same).

use anyhow::{bail, Context, Result};
use attrition::analysis::phase_diagram::{mean_with_error, Estimate};
use attrition::analysis::scaling::{group, AnalyzeParams, SpeedGroup};
use attrition::dem::sequence::{SequenceResult, SequenceRow};
use attrition::io::{read_csv, write_csv, write_json, OutLock};
use clap::Args;

mod figures;
mod record;

use figures::Drawn;
pub use figures::{draw_recorded, ScalingPngs};
use record::{print, summarise};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Options of `attrition analyze` (the defaults of what it computes are
/// [`AnalyzeParams::default`]'s).
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// A directory written by `attrition dem sweep`.
    pub sweep: PathBuf,
    /// The phase diagram of the same sample (`phases_summary.json` of `dem phases`), for v_f
    /// and v_c/v_f.
    #[arg(long)]
    pub phases: Option<PathBuf>,
    /// Bootstrap resamplings of the sequences (for the errors), 2 to 100,000.
    #[arg(long, allow_hyphen_values = true, default_value_t = AnalyzeParams::default().bootstrap)]
    pub bootstrap: usize,
    /// Seed of the bootstrap.
    #[arg(long, allow_hyphen_values = true, default_value_t = AnalyzeParams::default().seed, value_parser = super::parse_seed)]
    pub seed: u64,
    /// Read the sequences finished so far from SWEEP_DIR/tasks (a sweep still running).
    #[arg(long)]
    pub partial: bool,
    /// Worker threads (0 = one per core). Results do not depend on it.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0)]
    pub threads: usize,
    /// Output directory (default: SWEEP_DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Redraw the three figures from the records alone, without analysing again: the
    /// sweep's sequences.csv and the scaling.json an earlier `analyze` wrote in the output
    /// directory (the same PNGs, byte for byte).
    #[arg(long, conflicts_with_all = ["phases", "partial", "bootstrap", "seed", "threads"])]
    pub replot: bool,
}

/// What `analyze` reads and where it writes (what it computes is [`AnalyzeParams`]): the
/// sweep, the phase diagram, whether to read the tasks of a running sweep, threads, the
/// output directory (default the sweep's) and whether to print.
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
    /// Print nothing (the files only): for callers that redraw the figures.
    pub quiet: bool,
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
/// ([`attrition::dem::sequence::check_rows`]).
pub(super) fn read_checked(sweep: &Path, csv: &Path) -> Result<Vec<SequenceRow>> {
    let rows: Vec<SequenceRow> = read_csv(csv)?;
    let impacts = attrition::dem::sequence::recorded_impacts(&sweep.join("params.toml"));
    attrition::dem::sequence::check_rows(&rows, impacts).map_err(|why| {
        anyhow::anyhow!(
            "invalid {}: {why} (the file is damaged: rerun the `dem sweep` that wrote it, with \
             the same flags and --out, to merge its finished tasks into it again)",
            csv.display()
        )
    })?;
    Ok(rows)
}

fn read_rows(a: &AnalyzeRun) -> Result<Vec<SequenceRow>> {
    let csv = a.sweep.join("sequences.csv");
    if !a.partial {
        if !csv.exists() {
            bail!(
                "invalid SWEEP_DIR = {}: no sequences.csv (the sweep is unfinished or this is not \
                 a `dem sweep` directory); finish it, or pass --partial to read DIR/tasks",
                a.sweep.display()
            );
        }
        return read_checked(&a.sweep, &csv);
    }
    let dir = a.sweep.join("tasks");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .with_context(|| {
            format!(
                "invalid SWEEP_DIR = {}: no tasks/ directory",
                a.sweep.display()
            )
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    let mut rows = Vec::new();
    for f in files {
        let text =
            std::fs::read_to_string(&f).with_context(|| format!("cannot read {}", f.display()))?;
        let r: SequenceResult = serde_json::from_str(&text)
            .with_context(|| format!("{} is not a sequence", f.display()))?;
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
        .with_context(|| format!("cannot read --phases {}", path.display()))?;
    let s: S = serde_json::from_str(&text).with_context(|| {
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
        .with_context(|| format!("cannot read --phases {}", phases.display()))?;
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
                attrition::sweep::impact_dem_diff(p, s)
                    .into_iter()
                    .map(|d| format!("dem.{d} (was: --phases, now: the sweep)")),
            );
        }
    }
    if diffs.is_empty() {
        return Ok(());
    }
    bail!(attrition::error::InputError::new(
        "--phases",
        phases.display(),
        format!(
            "is the phase diagram of another sample or parameter set than the sweep {} ({}): \
             give the phases_summary.json of a `dem phases` run on the sweep's sample",
            sweep.display(),
            diffs.join("; ")
        )
    ));
}

/// Runs `attrition analyze`.
pub fn run(a: &AnalyzeArgs) -> Result<()> {
    if a.replot {
        let out = a.out.clone().unwrap_or_else(|| a.sweep.clone());
        let png = ScalingPngs::in_dir(&out);
        let _lock = OutLock::acquire(&out)?;
        draw_recorded(&a.sweep, &out.join("scaling.json"), &png)?;
        println!(
            "redrew {} from {}",
            out.display(),
            out.join("scaling.json").display()
        );
        return Ok(());
    }
    let r = AnalyzeRun {
        sweep: a.sweep.clone(),
        phases: a.phases.clone(),
        partial: a.partial,
        threads: a.threads,
        out: a.out.clone(),
        quiet: false,
    };
    run_params(
        &r,
        &AnalyzeParams {
            bootstrap: a.bootstrap,
            seed: a.seed,
        },
    )
}

/// The analysis `p` of the sweep `a.sweep` (reading and writing as `a` says).
pub fn run_params(a: &AnalyzeRun, p: &AnalyzeParams) -> Result<()> {
    p.validate()?;
    let v_f = a.phases.as_deref().map(read_vf).transpose()?;
    if let Some(p) = &a.phases {
        check_phases_match(p, &a.sweep)?;
    }
    super::configure_threads(a.threads)?;
    let rows = read_rows(a)?;
    if rows.is_empty() {
        bail!(
            "invalid SWEEP_DIR = {}: it holds no sequence yet",
            a.sweep.display()
        );
    }
    let out = a.out.clone().unwrap_or_else(|| a.sweep.clone());
    let _lock = OutLock::acquire(&out).map_err(|e| {
        let e = anyhow::Error::from(e);
        if a.partial && a.out.is_none() {
            // A running sweep holds its directory, where the analysis writes by default.
            e.context(
                "analyze --partial writes into SWEEP_DIR unless --out is given, and the sweep \
                 still running there holds it: give --out DIR for the partial analysis",
            )
        } else {
            e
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
        if !speeds_left_out.is_empty() && !a.quiet {
            eprintln!(
                "note: --partial leaves out {} (fewer than two finished sequences: no bootstrap \
                 error)",
                speeds_left_out
                    .iter()
                    .map(|p| format!("v0 = {} m/s ({} sequence)", p[0], p[1]))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
    }
    // What the data cannot determine is refused, not reported with a vanishing error
    // (issue 24: one sequence per speed gave "m_r^a = 0.9692 ± 0.0000"): the errors are a
    // bootstrap over the sequences of a speed, and the asymptotic mass needs a mass curve.
    if groups.iter().all(|g| g.sequences.len() < 2) {
        bail!(attrition::error::InputError::new(
            "SWEEP_DIR",
            a.sweep.display(),
            "has one sequence per speed: the errors (a bootstrap over each speed's sequences) \
             cannot be estimated; run the sweep with --sequences >= 2"
        ));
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
        bail!(attrition::error::InputError::new(
            "SWEEP_DIR",
            a.sweep.display(),
            format!(
                "every sequence was destroyed (one particle left) by impact {}: there is no \
                 residue whose mass curve m_r(N) could be fitted; run the sweep at slower \
                 speeds (--v0)",
                longest.saturating_sub(1)
            )
        ));
    }
    if longest < 4 {
        bail!(attrition::error::InputError::new(
            "SWEEP_DIR",
            a.sweep.display(),
            format!(
                "its longest sequence has {} impacts: the mass curve m_r(N) cannot be fitted; \
                 run the sweep with --impacts >= 3",
                longest.saturating_sub(1)
            )
        ));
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
    if !a.quiet {
        print(&json, &out);
    }
    Ok(())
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
