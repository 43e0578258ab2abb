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
use attrition::analysis::determined::{self, Determined};
use attrition::analysis::phase_diagram::{mean_with_error, Estimate};
use attrition::analysis::scaling::{group, mean_curve, AnalyzeParams, Laws, SpeedGroup};
use attrition::dem::sequence::{SequenceResult, SequenceRow};
use attrition::io::plot::{Figure, Mark, Panel, Series};
use attrition::io::{read_csv, write_csv, write_json, OutLock};
use attrition::paper::{
    ALPHA, ALPHA_ERR, BETA, BETA_ERR, GAMMA, GAMMA_ERR, SATURATED_B_OVER_A, SATURATED_C_OVER_A,
    VC_OVER_VF, VC_OVER_VF_ERR,
};
use clap::Args;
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

#[derive(Debug, Serialize)]
struct SpeedOut {
    v0: f64,
    /// `m_r^a` from the reached plateau (`analysis::scaling::Levels::m_plateau`: the mean
    /// residue after the last impact, where it lost less than 1 % of itself over the last
    /// quarter); `null` where the residue did not level off (`reason`).
    value: Option<f64>,
    /// Its bootstrap error; `null` where the data do not determine `m_r^a` (`reason`).
    err: Option<f64>,
    /// Why `m_r^a` is not determined (`analysis::determined`); absent where it is.
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<String>,
    /// The mean residue after the last impact.
    m_r_last: f64,
    /// `(m(3N/4) − m(N)) / m(3N/4)` of the mean residue.
    late_loss: Option<f64>,
    /// The asymptote `m_a` of the exponential fit m_a + (1 − m_a) e^(−N/N_c): an
    /// extrapolation, kept for comparison (`m_r^a` is `value`).
    fit_m_a: f64,
    n_c: Determined,
    /// Whether the fit's plateau is reached (N_max >= 3 N_c, on a curve that left its
    /// initial value).
    reached: bool,
    /// Whether c/a or b/a rose by `SHAPE_RISE` (0.02) or more.
    shape_rises: bool,
    /// Whether c/a and b/a changed by less than `SHAPE_LEVEL` (0.01) since 3N/4.
    shape_levelled: bool,
    /// Mass and shape both levelled off after a rise: the late ratios are saturation values.
    saturated: bool,
    /// Root-mean-square residual of the fit m_a + (1 − m_a) e^(−N/N_c) to <m_r>(N): how well
    /// the paper's f ≈ exp(−x) describes this speed.
    fit_rms: f64,
    sequences: usize,
    destroyed: usize,
    /// `⟨c/a⟩`, `⟨b/a⟩` over the last tenth of the sequences (those still alive there).
    late_c_over_a: Option<f64>,
    late_b_over_a: Option<f64>,
    /// Standard errors of `late_c_over_a`, `late_b_over_a` over the sequences; `null` where
    /// every sequence gives the same value (an error that vanishes is none).
    late_c_over_a_err: Option<f64>,
    late_b_over_a_err: Option<f64>,
}

#[derive(Debug, Serialize)]
struct Dispersions {
    alpha: Option<[f64; 2]>,
    gamma: Option<[f64; 2]>,
    gamma_pca: Option<[f64; 2]>,
}

/// `scaling.json`. Every law is a [`Determined`]: `{value, err}`, or `{value: null, err: null,
/// reason}` where the data do not determine it (`analysis::determined`).
#[derive(Debug, Serialize)]
struct ScalingJson {
    v_c: Determined,
    /// Whether the fitted v_c lies at an end of its search bracket (then it is only a bound,
    /// and beta with it is not determined by the data).
    v_c_at_bound: Option<bool>,
    /// The bracket v_c was searched in \[m/s\]: above the fastest speed that kept a residue,
    /// at or below the first faster one that destroyed it.
    v_c_bracket: Option<[f64; 2]>,
    /// The amplitude `A` of the fit `m_r^a = A (v_c − v0)^β` (its point estimate), so the
    /// figure's power law can be redrawn from this record.
    v_c_amplitude: Option<f64>,
    v_f: Determined,
    vc_over_vf: Determined,
    /// `v_c` by the plateau of the residue (`analysis::scaling::plateau_reading`): between
    /// the fastest speed below which every residue levelled off and the next one; the error
    /// is half the bracket.
    v_c_plateau: Determined,
    vc_plateau_over_vf: Determined,
    /// Its data: every speed's relative loss over the last quarter of the sequences, the
    /// bracket, the threshold.
    plateau: Option<PlateauOut>,
    alpha: Determined,
    alpha_lifetime: Determined,
    beta: Determined,
    gamma: Determined,
    gamma_pca: Determined,
    /// The shape collapse with γ := α (μ-universality): D of c/a, b/a at γ = α beside D at
    /// the best γ, and their ratio with its bootstrap error.
    gamma_at_alpha: Option<attrition::analysis::scaling::GammaAtAlpha>,
    gamma_at_alpha_ratio: Determined,
    m_r_asymptotic: Vec<SpeedOut>,
    /// The speeds γ is measured on: abrasion-phase speeds whose shape rises.
    gamma_speeds: Vec<f64>,
    /// The speeds whose late ratios are the saturation values.
    saturated_speeds: Vec<f64>,
    /// Speeds of a `--partial` analysis left out: fewer than two finished sequences (no
    /// bootstrap error), `[v0, sequences]`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    speeds_left_out: Vec<[f64; 2]>,
    saturated_c_over_a: Determined,
    saturated_b_over_a: Determined,
    /// `[D at the exponent, D unscaled]` of every collapse.
    collapse_dispersion: Dispersions,
    abrasion_speeds: Vec<f64>,
    n_max: usize,
    sequences: usize,
    bootstrap: usize,
    partial: bool,
    paper: Paper,
}

#[derive(Debug, Serialize)]
struct PlateauOut {
    /// `[v0, (m(3N/4) − m(N)) / m(3N/4)]` per speed.
    late_loss: Vec<[f64; 2]>,
    levelled_up_to: Option<f64>,
    first_not_levelled: Option<f64>,
    threshold: f64,
}

#[derive(Debug, Serialize)]
struct Paper {
    vc_over_vf: [f64; 2],
    alpha: [f64; 2],
    beta: [f64; 2],
    gamma: [f64; 2],
    saturated_c_over_a: f64,
    saturated_b_over_a: f64,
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
fn read_checked(sweep: &Path, csv: &Path) -> Result<Vec<SequenceRow>> {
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

/// Whether the mean curves of `get` of every speed in `gs` never leave their initial values
/// (`analysis::determined::never_leaves_initial`); `true` for no speed.
fn curves_flat(gs: &[&SpeedGroup], n_max: usize, get: fn(&SequenceRow) -> f64) -> bool {
    gs.iter().all(|g| {
        let s: Vec<&[SequenceRow]> = g.sequences.iter().map(|x| x.as_slice()).collect();
        let c = mean_curve(&s, n_max, get, false);
        determined::never_leaves_initial(&c.iter().map(|p| p.1).collect::<Vec<_>>())
    })
}

/// The record of the laws `laws` of `groups` with their bootstrap `reps`: every law
/// [`Determined`] by the rules of `analysis::determined` (a fit at its bound, a vanishing or
/// non-finite error, a curve that never leaves its initial value: undetermined, with why).
fn summarise(
    laws: &Laws,
    reps: &[Laws],
    groups: &[SpeedGroup],
    v_f: Option<Estimate>,
    a: &AnalyzeRun,
    p: &AnalyzeParams,
    speeds_left_out: Vec<[f64; 2]>,
) -> ScalingJson {
    let rep =
        |f: &dyn Fn(&Laws) -> Option<f64>| -> Vec<f64> { reps.iter().filter_map(f).collect() };
    // The point estimate with its bootstrap error, or why the data do not determine it.
    let det = |f: &dyn Fn(&Laws) -> Option<f64>, none: &str| match f(laws) {
        Some(v) => Determined::from_bootstrap(v, &rep(f)),
        None => Determined::undetermined(none),
    };
    let all: Vec<&SpeedGroup> = groups.iter().collect();
    let ab: Vec<&SpeedGroup> = groups
        .iter()
        .filter(|g| laws.abrasion.contains(&g.v0))
        .collect();
    let n_max = laws.n_max;
    let mass_flat = curves_flat(&all, n_max, |r| r.m_r);
    let c_flat = curves_flat(&ab, n_max, |r| r.c_over_a());
    let b_flat = curves_flat(&ab, n_max, |r| r.b_over_a());
    let c_pca_flat = curves_flat(&ab, n_max, |r| r.c_over_a_pca);
    let b_pca_flat = curves_flat(&ab, n_max, |r| r.b_over_a_pca);
    let no_abrasion = ab.is_empty();
    let flat = |cond: bool, what: &str| {
        if no_abrasion {
            "no abrasion-phase speed".to_string()
        } else if cond {
            format!("{}: {what}", determined::NEVER_LEAVES_INITIAL)
        } else {
            String::new()
        }
    };
    // A shape law: undetermined without abrasion-phase speeds or on curves that never move.
    let shape_law = |d: Determined, cond: bool, what: &str| {
        let why = flat(cond, what);
        d.unless(!why.is_empty(), why)
    };
    let bracket = laws.critical.map_or(String::new(), |c| {
        format!(
            "v_c = {:.2} m/s at an end of its bracket [{:.2}, {:.2}] m/s: only a bound",
            c.v_c, c.bracket[0], c.bracket[1]
        )
    });
    let at_bound = laws.critical.is_some_and(|c| c.at_bound);
    let no_critical = format!(
        "{}: {} speed(s) whose residue levelled off with m_r^a > {}, for the three parameters \
         of m_r^a = A (v_c - v0)^beta; at least {} needed",
        determined::NO_DEGREES_OF_FREEDOM,
        laws.critical_points,
        attrition::analysis::scaling::M_FLOOR,
        attrition::analysis::scaling::CRITICAL_MIN_POINTS
    );
    let no_critical = no_critical.as_str();
    let v_c = det(&|l| l.critical.map(|c| c.v_c), no_critical).at_bound(at_bound, &bracket);
    let beta = det(&|l| l.critical.map(|c| c.beta), no_critical).at_bound(at_bound, &bracket);
    // A standard error over sequences that vanishes (every sequence the same) is none.
    let late_err = |e: Estimate| Determined::of(e.value, e.err).estimate().map(|e| e.err);
    let m_r_asymptotic = laws
        .asymptotes
        .iter()
        .enumerate()
        .map(|(k, (v0, asy))| {
            let g = &groups[k];
            let never = format!("{}: m_r stays 1", determined::NEVER_LEAVES_INITIAL);
            let lv = laws.levels[k];
            let m_a = match lv.m_plateau {
                Some(m) => Determined::from_bootstrap(
                    m,
                    &rep(&|l| l.levels.get(k).and_then(|p| p.m_plateau)),
                ),
                None => Determined::undetermined(format!(
                    "{}: the mean residue lost {} of itself over the last quarter (levelled \
                     below {})",
                    determined::NOT_LEVELLED,
                    lv.late_loss.map_or("-".into(), |l| format!("{l:.4}")),
                    attrition::analysis::scaling::PLATEAU_LOSS
                )),
            }
            .unless(asy.flat, never.clone());
            let n_c = Determined::from_bootstrap(
                asy.n_c,
                &rep(&|l| l.asymptotes.get(k).map(|p| p.1.n_c)),
            )
            .at_bound(
                asy.at_bound,
                &format!(
                    "N_c = {:.3} at an end of its bracket [{}, {}] impacts",
                    asy.n_c,
                    attrition::analysis::scaling::N_C_BRACKET.0,
                    attrition::analysis::scaling::N_C_BRACKET.1
                ),
            )
            .unless(asy.flat, never);
            SpeedOut {
                v0: *v0,
                value: m_a.value(),
                err: m_a.estimate().map(|e| e.err),
                reason: m_a.reason().map(str::to_string),
                m_r_last: lv.m_last,
                late_loss: lv.late_loss,
                fit_m_a: asy.m_a,
                n_c,
                reached: asy.reached,
                shape_rises: lv.shape_rises,
                shape_levelled: lv.shape_levelled,
                saturated: lv.saturated(),
                fit_rms: asy.rms,
                sequences: g.sequences.len(),
                destroyed: g
                    .sequences
                    .iter()
                    .filter(|s| s.last().is_some_and(|r| r.particles <= 1))
                    .count(),
                late_c_over_a: laws.late_ratios.get(k).and_then(|p| p.1).map(|e| e.value),
                late_b_over_a: laws.late_ratios.get(k).and_then(|p| p.2).map(|e| e.value),
                late_c_over_a_err: laws.late_ratios.get(k).and_then(|p| p.1).and_then(late_err),
                late_b_over_a_err: laws.late_ratios.get(k).and_then(|p| p.2).and_then(late_err),
            }
        })
        .collect();
    let pair = |c: Option<attrition::analysis::scaling::Collapse>| {
        c.map(|c| [c.dispersion, c.dispersion_unscaled])
    };
    let v_f = v_f.map_or_else(
        || Determined::undetermined("no --phases given"),
        Determined::from,
    );
    let plateau_v_c = match &laws.plateau {
        None => Determined::undetermined("the sequences are shorter than 4 impacts"),
        Some(p) => match (p.v_c, p.levelled_up_to) {
            (Some(e), _) => Determined::of(e.value, e.err),
            (None, None) => Determined::undetermined(
                "not located: the slowest speed's residue did not level off",
            ),
            (None, Some(_)) => Determined::undetermined(format!(
                "{}: every speed's residue levelled off (v_c is above the fastest)",
                determined::AT_BOUND
            )),
        },
    };
    let no_collapse = "no collapse: fewer than two speeds, or a dispersion that varies by less \
                       than 5 % over [0, 8] or is least at its end";
    let alpha = det(&|l| l.alpha.map(|c| c.exponent), no_collapse).unless(
        mass_flat,
        format!(
            "{}: m_r stays 1 at every speed",
            determined::NEVER_LEAVES_INITIAL
        ),
    );
    let alpha_lifetime = det(
        &|l| l.alpha_lifetime,
        "fewer than two speeds whose mean residual mass fell to 0.9 or below",
    );
    // γ only from abrasion-phase speeds whose shape rises (issue 32 item 3): flat ratios
    // collapse at any γ.
    let rising = format!(
        "{}: {} abrasion-phase speed(s) whose c/a or b/a rose by {} or more; a collapse needs 2",
        determined::DOES_NOT_RISE,
        laws.gamma_speeds.len(),
        attrition::analysis::scaling::SHAPE_RISE
    );
    let few_rising = laws.gamma_speeds.len() < 2;
    let gamma = shape_law(
        det(&|l| l.gamma.map(|c| c.exponent), no_collapse),
        c_flat && b_flat,
        "c/a and b/a of every abrasion-phase speed",
    )
    .unless(few_rising, rising.clone());
    let gamma_pca = shape_law(
        det(&|l| l.gamma_pca.map(|c| c.exponent), no_collapse),
        c_pca_flat && b_pca_flat,
        "the principal-axis c/a and b/a of every abrasion-phase speed",
    )
    .unless(few_rising, rising.clone());
    let gamma_at_alpha_ratio = shape_law(
        det(
            &|l| l.gamma_at_alpha.map(|g| g.ratio),
            "needs alpha, gamma and a best gamma that leaves a dispersion",
        ),
        c_flat && b_flat,
        "c/a and b/a of every abrasion-phase speed",
    );
    // The ratio to the best γ's dispersion says nothing where that γ is not determined.
    let gamma_at_alpha_ratio = match (gamma.reason(), alpha.reason()) {
        (Some(r), _) => Determined::undetermined(format!("gamma is not determined: {r}")),
        (None, Some(r)) => Determined::undetermined(format!("alpha is not determined: {r}")),
        _ => gamma_at_alpha_ratio,
    };
    // Saturation values only where mass and shape both levelled off after a rise.
    let per_speed: Vec<String> = laws
        .levels
        .iter()
        .map(|l| {
            format!(
                "{:.2} m/s: mass {}, shape {}",
                l.v0,
                if l.mass_levelled {
                    "levelled"
                } else {
                    "falling"
                },
                match (l.shape_rises, l.shape_levelled) {
                    (false, _) => "did not rise",
                    (true, true) => "rose and levelled",
                    (true, false) => "still rising",
                }
            )
        })
        .collect();
    let saturated = format!(
        "{}: no speed whose mass and shape both levelled off after c/a or b/a rose ({})",
        determined::NOT_LEVELLED,
        per_speed.join("; ")
    );
    let saturated_c_over_a = det(&|l| l.saturated_c_over_a, &saturated);
    let saturated_b_over_a = det(&|l| l.saturated_b_over_a, &saturated);
    ScalingJson {
        vc_over_vf: v_c.ratio(&v_f),
        v_c,
        v_c_at_bound: laws.critical.map(|c| c.at_bound),
        v_c_bracket: laws.critical.map(|c| c.bracket),
        v_c_amplitude: laws.critical.map(|c| c.a),
        vc_plateau_over_vf: plateau_v_c.ratio(&v_f),
        v_f,
        v_c_plateau: plateau_v_c,
        plateau: laws.plateau.as_ref().map(|p| PlateauOut {
            late_loss: p.late_loss.iter().map(|&(v, l)| [v, l]).collect(),
            levelled_up_to: p.levelled_up_to,
            first_not_levelled: p.first_not_levelled,
            threshold: attrition::analysis::scaling::PLATEAU_LOSS,
        }),
        alpha,
        alpha_lifetime,
        beta,
        gamma,
        gamma_pca,
        gamma_at_alpha: laws.gamma_at_alpha,
        gamma_at_alpha_ratio,
        m_r_asymptotic,
        gamma_speeds: laws.gamma_speeds.clone(),
        saturated_speeds: laws.saturated_speeds.clone(),
        speeds_left_out,
        saturated_c_over_a,
        saturated_b_over_a,
        collapse_dispersion: Dispersions {
            alpha: pair(laws.alpha),
            gamma: pair(laws.gamma),
            gamma_pca: pair(laws.gamma_pca),
        },
        abrasion_speeds: laws.abrasion.clone(),
        n_max: laws.n_max,
        sequences: groups.iter().map(|g| g.sequences.len()).sum(),
        bootstrap: p.bootstrap,
        partial: a.partial,
        paper: Paper {
            vc_over_vf: [VC_OVER_VF, VC_OVER_VF_ERR],
            alpha: [ALPHA, ALPHA_ERR],
            beta: [BETA, BETA_ERR],
            gamma: [GAMMA, GAMMA_ERR],
            saturated_c_over_a: SATURATED_C_OVER_A,
            saturated_b_over_a: SATURATED_B_OVER_A,
        },
    }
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

fn fmt(e: &Determined) -> String {
    e.display(3)
}

/// [`fmt`] with the unit after a value (none after a reason).
fn with_unit(e: &Determined, unit: &str) -> String {
    if e.is_determined() {
        format!("{} {unit}", e.display(3))
    } else {
        e.display(3)
    }
}

fn print(j: &ScalingJson, out: &Path) {
    for s in &j.m_r_asymptotic {
        let m_a = match (s.value, s.err, &s.reason) {
            (Some(v), Some(e), _) => format!("{v:.4} ± {e:.4}"),
            (_, _, r) => format!(
                "not determined ({}; after the last impact {:.4}, the fit's asymptote {:.4})",
                r.as_deref().unwrap_or(""),
                s.m_r_last,
                s.fit_m_a
            ),
        };
        let n_c = match s.n_c.estimate() {
            Some(e) => format!("{:.1} ± {:.1}", e.value, e.err),
            None => s.n_c.display(1),
        };
        println!(
            "v0 = {:>7.2} m/s: m_r^a = {m_a}, N_c = {n_c}{} ({} sequences, {} destroyed); late c/a = {}, b/a = {}",
            s.v0,
            if s.reached { "" } else { " (the fit's plateau not reached)" },
            s.sequences,
            s.destroyed,
            s.late_c_over_a.map_or("-".into(), |v| format!("{v:.3}")),
            s.late_b_over_a.map_or("-".into(), |v| format!("{v:.3}"))
        );
    }
    println!("abrasion-phase speeds: {:?} m/s", j.abrasion_speeds);
    println!(
        "speeds whose shape rises (gamma): {:?} m/s; whose mass and shape levelled (saturation): {:?} m/s",
        j.gamma_speeds, j.saturated_speeds
    );
    println!(
        "v_c = {}, v_c/v_f = {} (paper {VC_OVER_VF} ± {VC_OVER_VF_ERR})",
        with_unit(&j.v_c, "m/s"),
        fmt(&j.vc_over_vf)
    );
    if let Some(p) = &j.plateau {
        let bracket = match (p.levelled_up_to, p.first_not_levelled) {
            (Some(lo), Some(hi)) => format!(
                "{}, v_c/v_f = {} (between {lo:.2} m/s, the fastest below which every residue levelled off, and {hi:.2} m/s, which did not)",
                with_unit(&j.v_c_plateau, "m/s"),
                fmt(&j.vc_plateau_over_vf)
            ),
            (None, _) => "not located: the slowest speed's residue did not level off".into(),
            (Some(_), None) => {
                "not located: every speed's residue levelled off (a bound: above the fastest)"
                    .into()
            }
        };
        println!(
            "v_c by the plateau (loss < {} of the residue over the last quarter) = {bracket}",
            p.threshold
        );
    }
    println!("beta = {} (paper {BETA} ± {BETA_ERR})", fmt(&j.beta));
    println!(
        "alpha = {} by collapse, {} by lifetimes (paper {ALPHA} ± {ALPHA_ERR})",
        fmt(&j.alpha),
        fmt(&j.alpha_lifetime)
    );
    println!(
        "gamma = {} (bounding box), {} (principal axes) (paper {GAMMA:.1} ± {GAMMA_ERR})",
        fmt(&j.gamma),
        fmt(&j.gamma_pca)
    );
    if let Some(g) = j.gamma_at_alpha {
        println!(
            "c/a, b/a collapse with gamma := alpha = {:.2}: dispersion {:.3e}, {} x the best gamma's {:.3e} (unscaled {:.3e}; 1 = alpha collapses the shapes as well)",
            g.alpha,
            g.dispersion_at_alpha,
            fmt(&j.gamma_at_alpha_ratio),
            g.dispersion_at_gamma,
            g.dispersion_unscaled
        );
    }
    println!(
        "saturated c/a = {}, b/a = {} (paper {SATURATED_C_OVER_A}, {SATURATED_B_OVER_A}); wrote {}",
        fmt(&j.saturated_c_over_a),
        fmt(&j.saturated_b_over_a),
        out.display()
    );
}

/// The three figures of `analyze` and where they go.
pub struct ScalingPngs {
    /// `m_r` against `N`, raw and collapsed.
    pub mass: PathBuf,
    /// `c/a`, `b/a` against `N`, raw and collapsed.
    pub shape: PathBuf,
    /// `m_r^a` against `v0` with the power law, and its log–log inset.
    pub asymptote: PathBuf,
    /// `c/a`, `b/a`, `R`, `S/S0` against `N` and against `μ`, every speed.
    pub shape_mu: PathBuf,
}

impl ScalingPngs {
    /// `scaling_mass.png`, `scaling_shape.png`, `scaling_asymptote.png`,
    /// `scaling_shape_mu.png` in `dir`.
    pub fn in_dir(dir: &Path) -> Self {
        Self {
            mass: dir.join("scaling_mass.png"),
            shape: dir.join("scaling_shape.png"),
            asymptote: dir.join("scaling_asymptote.png"),
            shape_mu: dir.join("scaling_shape_mu.png"),
        }
    }
}

/// What the figures draw beside the rows: the laws' point estimates, from the analysis just
/// made ([`Drawn::of`]) or from its record `scaling.json` ([`Drawn::read`]), the same
/// numbers either way (JSON keeps every bit of an f64).
struct Drawn {
    n_max: usize,
    /// Sequences analysed.
    sequences: usize,
    /// Per speed ascending: `v0`, `m_r^a` from the reached plateau (`None` where the residue
    /// did not level off), the level its mass curve is normalised by in the collapse (that
    /// plateau, else the fit's asymptote but never above the data), the fit's asymptote.
    asymptotes: Vec<DrawnSpeed>,
    alpha: Option<f64>,
    gamma: Option<f64>,
    abrasion: Vec<f64>,
    /// `(v_c, β, A)`.
    critical: Option<(f64, f64, f64)>,
}

/// The part of `scaling.json` the figures read.
#[derive(Deserialize)]
struct Recorded {
    n_max: usize,
    sequences: usize,
    m_r_asymptotic: Vec<RecordedSpeed>,
    alpha: Determined,
    gamma: Determined,
    abrasion_speeds: Vec<f64>,
    v_c: Determined,
    beta: Determined,
    #[serde(default)]
    v_c_amplitude: Option<f64>,
}

#[derive(Deserialize)]
struct RecordedSpeed {
    v0: f64,
    /// `m_r^a`: the plateau's (null where not levelled); in records written before issue 32
    /// item 3, the fit's asymptote.
    value: Option<f64>,
    /// The fit's asymptote (records before issue 32 item 3: absent, `value` is it).
    #[serde(default)]
    fit_m_a: Option<f64>,
    #[serde(default)]
    m_r_last: Option<f64>,
}

/// One speed of [`Drawn`].
#[derive(Debug, Clone, Copy)]
struct DrawnSpeed {
    v0: f64,
    plateau: Option<f64>,
    norm: f64,
    /// The mean residue after the last impact (an upper bound of `m_r^a` where the residue
    /// is still falling).
    last: f64,
}

impl RecordedSpeed {
    fn drawn(&self) -> DrawnSpeed {
        match self.fit_m_a {
            Some(fit) => DrawnSpeed {
                v0: self.v0,
                plateau: self.value,
                norm: self.value.unwrap_or(fit.min(self.m_r_last.unwrap_or(fit))),
                last: self.m_r_last.unwrap_or(fit),
            },
            // An older record: its value is the fit's asymptote, drawn as before.
            None => {
                let v = self.value.unwrap_or(0.0);
                DrawnSpeed {
                    v0: self.v0,
                    plateau: Some(v),
                    norm: v,
                    last: v,
                }
            }
        }
    }
}

impl Drawn {
    /// What the record `json` (to be written at `path`) draws: the same as [`Self::read`]
    /// of the file.
    fn of(json: &ScalingJson, path: &Path) -> Result<Self> {
        let r: Recorded = serde_json::to_value(json)
            .and_then(serde_json::from_value)
            .context("cannot read back the analysis record")?;
        Self::recorded(r, path)
    }

    fn read(path: &Path) -> Result<Self> {
        let text = attrition::io::read_text(path)?;
        let r: Recorded = serde_json::from_str(&text).with_context(|| {
            format!(
                "{} is not a scaling.json of `attrition analyze`",
                path.display()
            )
        })?;
        Self::recorded(r, path)
    }

    fn recorded(r: Recorded, path: &Path) -> Result<Self> {
        let critical = match (r.v_c.value(), r.beta.value(), r.v_c_amplitude) {
            (Some(c), Some(b), Some(a)) => Some((c, b, a)),
            (Some(_), _, None) => bail!(
                "{} has v_c but no v_c_amplitude (written before 2026-12-24): run `attrition \
                 analyze` on its sweep again to record it",
                path.display()
            ),
            _ => None,
        };
        Ok(Self {
            n_max: r.n_max,
            sequences: r.sequences,
            asymptotes: r.m_r_asymptotic.iter().map(RecordedSpeed::drawn).collect(),
            alpha: r.alpha.value(),
            gamma: r.gamma.value(),
            abrasion: r.abrasion_speeds,
            critical,
        })
    }

    fn plots(&self, groups: &[SpeedGroup], png: &ScalingPngs) -> Result<()> {
        let laws = self;
        let n_max = laws.n_max;
        let v_ref = (groups.iter().map(|g| g.v0.ln()).sum::<f64>() / groups.len() as f64).exp();
        let seqs = |g: &SpeedGroup| -> Vec<Vec<SequenceRow>> { g.sequences.clone() };
        let curve = |g: &SpeedGroup, get: fn(&SequenceRow) -> f64, carry: bool| {
            let s = seqs(g);
            let refs: Vec<&[SequenceRow]> = s.iter().map(|x| x.as_slice()).collect();
            mean_curve(&refs, n_max, get, carry)
        };
        let series = |gs: &[&SpeedGroup],
                      get: fn(&SequenceRow) -> f64,
                      carry: bool,
                      expo: Option<f64>,
                      norm: bool| {
            gs.iter()
                .enumerate()
                .map(|(k, g)| {
                    let m_a = laws
                        .asymptotes
                        .iter()
                        .find(|p| p.v0 == g.v0)
                        .map_or(0.0, |p| p.norm);
                    let pts = curve(g, get, carry)
                        .into_iter()
                        .filter(|p| expo.is_none() || p.0 >= 1.0)
                        .map(|(n, y)| {
                            let x = expo.map_or(n, |e| n * (g.v0 / v_ref).powf(e));
                            let y = if norm {
                                (y - m_a) / (1.0 - m_a).max(1e-12)
                            } else {
                                y
                            };
                            (x, y)
                        })
                        .collect();
                    Series::line(format!("v0 = {:.1} m/s", g.v0), pts, k).with_mark(Mark::Line)
                })
                .collect::<Vec<_>>()
        };
        let all: Vec<&SpeedGroup> = groups.iter().collect();
        let alpha = laws.alpha;
        let mut panels = vec![Panel {
            title: "mean residual mass against impacts".into(),
            x_label: "impact number N".into(),
            y_label: "<m_r>".into(),
            series: series(&all, |r| r.m_r, true, None, false),
            y_range: Some((0.0, 1.05)),
            ..Panel::default()
        }];
        if let Some(e) = alpha {
            panels.push(Panel {
                title: format!("collapsed: alpha = {e:.2}"),
                x_label: format!("N (v0/{v_ref:.1} m/s)^alpha"),
                y_label: "(<m_r> - m_r^a)/(1 - m_r^a)".into(),
                series: series(&all, |r| r.m_r, true, Some(e), true),
                log_x: true,
                y_range: Some((-0.05, 1.05)),
                ..Panel::default()
            });
        }
        Figure::new(panels, 2).write_png(&png.mass)?;
        laws.plot_asymptote(&png.asymptote)?;
        let ab: Vec<&SpeedGroup> = groups
            .iter()
            .filter(|g| laws.abrasion.contains(&g.v0))
            .collect();
        let gamma = laws.gamma;
        let mut panels = Vec::new();
        for (name, get) in [
            (
                "c/a",
                (|r: &SequenceRow| r.c_over_a()) as fn(&SequenceRow) -> f64,
            ),
            ("b/a", |r| r.b_over_a()),
        ] {
            panels.push(Panel {
                title: format!("{name} against impacts (abrasion phase)"),
                x_label: "impact number N".into(),
                y_label: name.into(),
                series: series(&ab, get, false, None, false),
                y_range: Some((0.6, 1.0)),
                ..Panel::default()
            });
            panels.push(Panel {
                title: gamma.map_or(format!("{name}: gamma not determined"), |e| {
                    format!("{name} collapsed: gamma = {e:.2}")
                }),
                x_label: format!("N (v0/{v_ref:.1} m/s)^gamma"),
                y_label: name.into(),
                series: series(&ab, get, false, Some(gamma.unwrap_or(0.0)), false),
                log_x: true,
                y_range: Some((0.6, 1.0)),
                ..Panel::default()
            });
        }
        Figure::new(panels, 2).write_png(&png.shape)?;
        plot_shape_mu(groups, n_max, &png.shape_mu)
    }

    /// `m_r^a` against `v0` with the power law, and the paper's inset: `m_r^a` against
    /// `v_c − v0` on log–log axes, where the law is a line of slope `β`.
    fn plot_asymptote(&self, path: &Path) -> Result<()> {
        let laws = self;
        let plateau: Vec<(f64, f64)> = laws
            .asymptotes
            .iter()
            .filter_map(|s| s.plateau.map(|m| (s.v0, m)))
            .collect();
        let falling: Vec<(f64, f64)> = laws
            .asymptotes
            .iter()
            .filter(|s| s.plateau.is_none())
            .map(|s| (s.v0, s.last))
            .collect();
        let mut series = Vec::new();
        if !falling.is_empty() {
            series.push(Series::points(
                "not levelled: m_r after the last impact (an upper bound)",
                falling,
                2,
            ));
        }
        series.push(Series::points(
            "m_r^a (reached plateau)",
            plateau.clone(),
            0,
        ));
        let mut vlines = Vec::new();
        let mut panels = Vec::new();
        if let Some((v_c, beta, a)) = laws.critical {
            let lo = laws.asymptotes.first().map_or(0.0, |p| p.v0);
            let line: Vec<(f64, f64)> = (0..=100)
                .map(|k| lo + (v_c - lo) * k as f64 / 100.0)
                .map(|v| (v, a * (v_c - v).max(0.0).powf(beta)))
                .collect();
            series.push(Series::line(
                format!("A (v_c - v0)^beta, beta = {beta:.2}"),
                line,
                1,
            ));
            vlines.push((v_c, format!("v_c = {v_c:.1}")));
            let below: Vec<(f64, f64)> = plateau
                .iter()
                .filter(|p| p.0 < v_c && p.1 > attrition::analysis::scaling::M_FLOOR)
                .map(|p| (v_c - p.0, p.1))
                .collect();
            let (x_lo, x_hi) = below.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
                (a.min(p.0), b.max(p.0))
            });
            let law: Vec<(f64, f64)> = (0..=50)
                .map(|k| x_lo * (x_hi / x_lo).powf(k as f64 / 50.0))
                .map(|x| (x, a * x.powf(beta)))
                .collect();
            panels.push(Panel {
                title: "inset: log-log, slope beta".into(),
                x_label: "v_c - v0 [m/s]".into(),
                y_label: "m_r^a".into(),
                series: vec![
                    Series::points("m_r^a (reached plateau)", below, 0),
                    Series::line(format!("beta = {beta:.2}"), law, 1),
                ],
                log_x: true,
                log_y: true,
                ..Panel::default()
            });
        }
        let (v_lo, v_hi) = laws
            .asymptotes
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), p| {
                (a.min(p.v0), b.max(p.v0))
            });
        let v_hi = laws.critical.map_or(v_hi, |c| v_hi.max(c.0));
        panels.insert(
            0,
            Panel {
                title: "asymptotic residual mass".into(),
                x_label: "impact speed v0 [m/s]".into(),
                y_label: "m_r^a".into(),
                series,
                vlines,
                x_range: (v_lo < v_hi).then_some((0.0, 1.05 * v_hi)),
                y_range: Some((-0.02, 1.05)),
                legend: attrition::io::plot::LegendAt::LowerLeft,
                ..Panel::default()
            },
        );
        let columns = panels.len();
        Figure::new(panels, columns).write_png(path)?;
        Ok(())
    }
}

/// The four descriptors of every speed against `N` (left) and against `μ = 1 − m_r` (right):
/// means over the sequences alive at each impact (a destroyed body has no shape).
fn plot_shape_mu(groups: &[SpeedGroup], n_max: usize, path: &Path) -> Result<()> {
    type Descriptor = (&'static str, fn(&SequenceRow) -> f64, (f64, f64));
    let descriptors: [Descriptor; 4] = [
        ("c/a", |r| r.c_over_a(), (0.5, 1.0)),
        ("b/a", |r| r.b_over_a(), (0.6, 1.0)),
        ("R = 4 pi A / P^2", |r| r.shape.r, (0.6, 1.0)),
        ("S/S0", |r| r.shape.s_over_s0, (0.0, 1.05)),
    ];
    let mut panels = Vec::new();
    for (name, get, y_range) in descriptors {
        let mut by_n = Vec::new();
        let mut by_mu = Vec::new();
        for (k, g) in groups.iter().enumerate() {
            let refs: Vec<&[SequenceRow]> = g.sequences.iter().map(|x| x.as_slice()).collect();
            let y = mean_curve(&refs, n_max, get, false);
            let mu = mean_curve(&refs, n_max, |r| r.mu, false);
            let label = format!("v0 = {:.1} m/s", g.v0);
            by_mu.push(
                Series::line(
                    label.clone(),
                    mu.iter().zip(&y).map(|(m, y)| (m.1, y.1)).collect(),
                    k,
                )
                .with_mark(Mark::Line),
            );
            by_n.push(Series::line(label, y, k).with_mark(Mark::Line));
        }
        panels.push(Panel {
            title: format!("{name} against impacts"),
            x_label: "impact number N".into(),
            y_label: name.into(),
            series: by_n,
            y_range: Some(y_range),
            ..Panel::default()
        });
        panels.push(Panel {
            title: format!("{name} against abraded mass"),
            x_label: "mu = 1 - m_r".into(),
            y_label: name.into(),
            series: by_mu,
            x_range: Some((0.0, 1.0)),
            y_range: Some(y_range),
            vlines: vec![(attrition::paper::MU_STAR, "paper's mu*".into())],
            ..Panel::default()
        });
    }
    Figure::new(panels, 2).write_png(path)?;
    Ok(())
}

/// Draws the figures of the analysed sweep `sweep` from its records (its `sequences.csv` and
/// the `scaling.json` that `attrition analyze` wrote), without analysing it again.
pub fn draw_recorded(sweep: &Path, scaling: &Path, png: &ScalingPngs) -> Result<()> {
    let csv = sweep.join("sequences.csv");
    if !csv.exists() {
        bail!(attrition::error::InputError::new(
            "SWEEP_DIR",
            sweep.display(),
            "has no sequences.csv: --replot draws a finished, analysed sweep"
        ));
    }
    let rows = read_checked(sweep, &csv)?;
    let drawn = Drawn::read(scaling)?;
    let groups = group(&rows);
    // The record must be the analysis of these rows: the same speeds and sequences (rows
    // merged again after the analysis would be drawn against stale laws).
    let speeds: Vec<f64> = groups.iter().map(|g| g.v0).collect();
    let recorded: Vec<f64> = drawn.asymptotes.iter().map(|p| p.v0).collect();
    let sequences: usize = groups.iter().map(|g| g.sequences.len()).sum();
    if speeds != recorded || sequences != drawn.sequences {
        bail!(attrition::error::InputError::new(
            "--replot",
            scaling.display(),
            format!(
                "is not the analysis of {}: it records the speeds {recorded:?} and {} \
                 sequences, the file has {speeds:?} and {sequences}; run `attrition analyze` \
                 again",
                csv.display(),
                drawn.sequences
            )
        ));
    }
    drawn.plots(&groups, png)
}
