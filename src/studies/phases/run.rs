//! The runner of `attrition dem phases`: single impacts over a log-spaced `v0` grid × `K`
//! orientations and the energy phase diagram (docs/dem.md §8, docs/analysis.md §1):
//! [`PhasesRun`] → [`run`] → [`PhasesOutcome`] (the [`PhasesSummary`] once every task is
//! there).
//!
//! A resumable, shardable sweep ([`crate::sweep`]): every impact writes
//! `DIR/tasks/<key>.json` atomically; a rerun with the same flags skips finished impacts. Once
//! the grid of orientation `s` is complete, a bisection in `v0` between its last unbroken and
//! first broken grid speed gives its onset of damage (`DIR/tasks/onset_sNNN.json`). Sharded
//! (`--shard i/n`), the bisections wait for the whole grid: run the shards twice (the second
//! pass resumes the grid and bisects), then `--shard merge`, which runs nothing and names the
//! shard indices that own missing tasks. When every task is there, it writes
//!
//! * `DIR/phases.csv` — one row per grid impact: `v0,sample,m_1st,m_2nd,n_fragments,broken_beams,steps`;
//! * `DIR/phases_summary.json` — `v_a`, `v_f`, `va_over_vf` (each `{value, err}`), the paper's
//!   ratio, per-orientation onsets, `v_1pct` (the speed of 1 % mass loss per impact, a second
//!   onset definition), `n_orientations`, `n_packings`, the beam network's step (`dt`,
//!   `dt_critical`) and, in `dt_by_speed`, the step the impacts of every grid speed ran with
//!   (shorter than `dt` where the Hertz contacts at that speed are stiffer than the beams:
//!   `limited_by = "contacts"`), wall and CPU time, impacts per hour;
//! * `DIR/fragment_histogram.csv` — the fragment mass distribution above `v_f`, per speed, in
//!   log bins: `v0,m_lo,m_hi,count,impacts,density` (`density` = count / (impacts · (m_hi −
//!   m_lo)), fragments per impact per unit mass fraction), and `DIR/fragments.png`;
//! * `DIR/phases.png` — `⟨m_1st⟩`, `⟨m_2nd⟩` against `v0/v_f` on a log axis, drawn from the
//!   CSV and the summary alone ([`super::plot`] redraws it without simulating, `--replot`);
//! * `DIR/params.toml` — the resolved parameters and, in `[step]`, the step of the sample's
//!   beam network and its critical step (estimated once for the sweep; an impact runs at it
//!   unless its contacts need a shorter one, see `dt_by_speed`); a rerun into a directory
//!   holding another sweep's parameters is refused.

use super::{write_fragments, Finished, PhasesSummary};
use crate::clock::cpu_seconds;
use crate::dem::dynamics::step::TimeStep;
use crate::dem::impact::phase_sweep::{
    grid_bracket, impact_row, onset_bisection, GridImpact, OnsetRow, PhasesParams, PhasesStudy,
};
use crate::dem::impact::row::ImpactRow;
use crate::dem::impact::specimen::Specimen;
use crate::dem::impact::ImpactParams;
use crate::dem::params::DemParams;
use crate::io::{write_csv, write_toml};
use crate::studies::error::{Because, Result, StudyError};
use crate::studies::source::SampleSpec;
use crate::sweep::{self, Shard, ShardArg, Task};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A phase diagram: the body, the study, and where and how it runs.
#[derive(Debug, Clone)]
pub struct PhasesRun {
    /// The body and its DEM parameters.
    pub source: SampleSpec,
    /// The grid, the master seed, the step cap, the end rule.
    pub study: PhasesStudy,
    /// Worker threads (0 = one per core).
    pub threads: usize,
    /// The tasks to run: `i/n` (this shard), or `merge` (none: merge the finished shards).
    pub shard: String,
    /// Output directory; rerunning into it resumes.
    pub out: PathBuf,
}

/// What a phase diagram's invocation ended with.
#[derive(Debug)]
pub enum PhasesOutcome {
    /// Every task is there: the summary and the figures are written.
    Done {
        /// `phases_summary.json`.
        summary: Box<PhasesSummary>,
        /// The step of the sample's beam network.
        step: TimeStep,
    },
    /// Some tasks belong to other shards or are missing (said on standard error).
    Waiting,
}

impl PhasesOutcome {
    /// The line `dem phases` prints of a finished diagram written into `out`.
    pub fn report(&self, out: &Path) -> Option<String> {
        match self {
            Self::Done { summary, step } => Some(summary.report(step, out)),
            Self::Waiting => None,
        }
    }
}

/// The resolved parameters (params.toml); a resumed sweep must match them.
#[derive(Debug, Serialize, Deserialize, PartialEq)]
struct Resolved {
    seed: u64,
    sample: String,
    /// The sample's fingerprint (absent in records written before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sample_fingerprint: Option<String>,
    phases: PhasesParams,
    impact: ImpactParams,
    dem: DemParams,
    /// The step of the sample's beam network (estimated once for the sweep): every impact's
    /// unless its contacts need a shorter one (`dt_by_speed` of `phases_summary.json`).
    step: TimeStep,
}

struct GridTask {
    v0: f64,
    s: usize,
}

impl Task for GridTask {
    fn key(&self) -> String {
        crate::sweep::speed_task_key(self.v0, self.s)
    }
}

struct OnsetTask {
    s: usize,
    bracket: (f64, f64),
}

impl Task for OnsetTask {
    fn key(&self) -> String {
        format!("onset_s{:03}", self.s)
    }
}

fn progress(n: usize, what: &str) -> ProgressBar {
    let pb = ProgressBar::new(n as u64);
    pb.set_style(
        ProgressStyle::with_template(&format!(
            "{what} [{{bar:30}}] {{pos}}/{{len}} elapsed {{elapsed}} ETA {{eta}}"
        ))
        .expect("a valid template")
        .progress_chars("=> "),
    );
    pb
}

/// Where and how a phase diagram runs, for the stages of [`run`].
struct Job<'a> {
    source: &'a SampleSpec,
    seed: u64,
    threads: usize,
    out: &'a Path,
}

/// The phase diagram `r` (the module's doc); resumes from the task files there.
pub fn run(r: &PhasesRun) -> Result<PhasesOutcome> {
    let (source, study, threads, shard, out) = (&r.source, &r.study, r.threads, &r.shard, &*r.out);
    study.grid.validate()?;
    let pp = study.grid.clone();
    // Every refusal before anything is written (issue 34 defect 8: a refused grid left a
    // params.toml that then blocked every later phase diagram in that directory).
    crate::sweep::check_distinct_speeds("--v0-min/--v0-max/--velocities", &pp.grid())?;
    let shard_arg: ShardArg = shard.parse()?;
    let (shard, merge) = match shard_arg {
        ShardArg::Run(s) => (s, false),
        ShardArg::Merge => (Shard::default(), true),
    };
    let ip = study.impact()?;
    let a = &Job {
        source,
        seed: study.seed,
        threads,
        out,
    };
    let dem = a.source.dem_params()?;
    a.source.check()?;
    let sample_desc = a.source.describe();
    crate::studies::threads::configure_threads(a.threads)?;
    crate::studies::out::refuse_other_study(a.out, "dem phases")?;
    let _lock = crate::io::OutLock::acquire_shard(a.out, shard.part, shard.count)?;
    let (sample, _) = a.source.load()?;
    // The critical step once for the whole sweep (rotations do not change it).
    let spec = Specimen::new(&sample, &dem)?;
    let resolved = Resolved {
        seed: a.seed,
        sample: sample_desc.clone(),
        sample_fingerprint: Some(sample.fingerprint()),
        phases: pp.clone(),
        impact: ip.clone(),
        dem: dem.clone(),
        step: spec.step,
    };
    let ppath = a.out.join("params.toml");
    check_resume(a.out, &ppath, &resolved)?;
    sweep::check_shard_params(a.out, &resolved)
        .map_err(|e| StudyError::Invalid(format!("invalid --out {e}")))?;
    let (n_missing, report) = sweep::missing_report(a.out, &grid_tasks(&pp), "grid impacts");
    if merge && n_missing > 0 {
        return Err(StudyError::Invalid(format!(
            "cannot merge {}: {report}; run the missing shards (or rerun without --shard to run \
             the missing impacts here), then merge again",
            a.out.display()
        )));
    }
    if shard.count == 1 && n_missing > 0 && !sweep::shard_records(a.out)?.is_empty() {
        eprintln!("note: {report}; running them here");
    }
    if !merge {
        write_toml(&ppath, &resolved)?;
    }

    let t0 = std::time::Instant::now();
    let c0 = cpu_seconds();
    let Some((grid_impacts, ran)) = run_grid(a, &spec, &ip, &pp, shard, &resolved)? else {
        return Ok(PhasesOutcome::Waiting);
    };
    let rows: Vec<ImpactRow> = grid_impacts.iter().map(|g| g.row).collect();

    let Some(Onsets {
        onset,
        unbracketed,
        bisected,
    }) = run_onsets(a, &spec, &ip, &pp, shard_arg, &rows, &resolved)?
    else {
        return Ok(PhasesOutcome::Waiting);
    };
    let wall_seconds = t0.elapsed().as_secs_f64();
    let cpu = cpu_seconds().zip(c0).map(|(b, a)| b - a);
    let summary = PhasesSummary::of(
        Finished {
            grid_impacts: &grid_impacts,
            onset,
            unbracketed,
            grid: &pp,
            seed: a.seed,
            spec: &spec,
            wall_seconds,
            cpu_seconds: cpu,
            impacts_run: ran + bisected,
            threads: rayon::current_num_threads(),
            sample: sample_desc,
        },
        &mut |w| eprintln!("{w}"),
    )?;
    let step = spec.step;
    write_csv(&a.out.join("phases.csv"), &rows)?;
    write_fragments(a.out, &grid_impacts, summary.v_f.value, sample.len())?;
    summary.write(a.out)?;
    super::plot(a.out)?;
    Ok(PhasesOutcome::Done {
        summary: Box::new(summary),
        step,
    })
}

/// The grid impacts (velocities × orientations) this shard owns; `None` while some are
/// missing (other shards). Returns every grid impact and the number this invocation ran.
fn run_grid(
    a: &Job<'_>,
    spec: &Specimen,
    ip: &ImpactParams,
    pp: &PhasesParams,
    shard: Shard,
    resolved: &Resolved,
) -> Result<Option<(Vec<GridImpact>, usize)>> {
    let tasks = grid_tasks(pp);
    let owned = (0..tasks.len()).filter(|&i| shard.owns(i)).count();
    record(a, shard, "running", "grid", owned, resolved)?;
    let todo = sweep::pending(a.out, &tasks, shard);
    let t0 = std::time::Instant::now();
    let pb = progress(todo, "impacts");
    let info = sweep::run(
        a.out,
        &tasks,
        a.seed,
        shard,
        |_, t, _| {
            let p = ImpactParams {
                v0: t.v0,
                ..ip.clone()
            };
            impact_row(spec, &p, a.seed, t.s)
        },
        |_| pb.inc(1),
    );
    if info.is_err() {
        record(a, shard, "failed", "grid", owned, resolved)?;
    }
    let info = info?;
    pb.finish_and_clear();
    let grid_wall = t0.elapsed().as_secs_f64();
    let rows: Vec<Option<GridImpact>> = sweep::collect(a.out, &tasks)?;
    let missing = rows.iter().filter(|r| r.is_none()).count();
    eprintln!(
        "grid: {} impacts in this shard ({} resumed, {} run in {:.1} s); {} of {} missing overall",
        info.owned,
        info.resumed,
        info.ran,
        grid_wall,
        missing,
        tasks.len()
    );
    if missing > 0 {
        record(a, shard, "finished", "grid", owned, resolved)?;
        eprintln!(
            "the grid is incomplete (other shards?): the onset bisection and the summary wait \
             for it; once every shard has run, run them again (the same array) to bisect, then \
             merge (--shard merge)"
        );
        return Ok(None);
    }
    let grid_impacts: Vec<GridImpact> = rows.into_iter().flatten().collect();
    Ok(Some((grid_impacts, info.ran)))
}

/// The grid impacts of a sweep, in task order: speeds, then orientations.
fn grid_tasks(pp: &PhasesParams) -> Vec<GridTask> {
    pp.grid()
        .iter()
        .flat_map(|&v0| (0..pp.samples).map(move |s| GridTask { v0, s }))
        .collect()
}

/// Records the state of this shard's run in `DIR/shards/` (nothing for an unsharded run).
fn record(
    a: &Job<'_>,
    shard: Shard,
    state: &str,
    stage: &str,
    owned: usize,
    resolved: &Resolved,
) -> Result<()> {
    sweep::ShardRecord::new(shard, state, stage, owned, resolved)?.write(a.out)?;
    Ok(())
}

/// Refuses to resume into `out` when its `params.toml` holds another sweep's parameters,
/// naming every key that differs. A record written before the sample's fingerprint was
/// recorded is compared without it.
fn check_resume(out: &Path, ppath: &Path, resolved: &Resolved) -> Result<()> {
    let legacy = std::fs::read_to_string(ppath)
        .ok()
        .and_then(|t| toml::from_str::<toml::Value>(&t).ok())
        .is_some_and(|v| v.get("sample_fingerprint").is_none());
    let mut new =
        toml::Value::try_from(resolved).because(|| "cannot record the parameters".into())?;
    if legacy {
        if let Some(t) = new.as_table_mut() {
            t.remove("sample_fingerprint");
        }
    }
    crate::studies::out::check_resume(out, "phase diagram", &new)
}

/// The `v_a` bisections of every orientation whose grid brackets the onset. `None` while
/// some are missing (other shards): then the summary waits. Returns the onsets, the
/// orientations without a bracket and the impacts the bisections of this invocation ran.
fn run_onsets(
    a: &Job<'_>,
    spec: &Specimen,
    ip: &ImpactParams,
    pp: &PhasesParams,
    run: ShardArg,
    rows: &[ImpactRow],
    resolved: &Resolved,
) -> Result<Option<Onsets>> {
    let (shard, merge) = match run {
        ShardArg::Run(s) => (s, false),
        ShardArg::Merge => (Shard::default(), true),
    };
    let mut onset_tasks = Vec::new();
    let mut unbracketed = Vec::new();
    for s in 0..pp.samples {
        match grid_bracket(rows, s as u32) {
            Some(bracket) => onset_tasks.push(OnsetTask { s, bracket }),
            None => unbracketed.push(s as u32),
        }
    }
    if merge {
        let (n, report) = sweep::missing_report(a.out, &onset_tasks, "onset bisections");
        if n > 0 {
            return Err(StudyError::Invalid(format!(
                "cannot merge {}: the grid is complete, but {report}; run the missing shards \
                 again (or rerun without --shard to bisect here), then merge again",
                a.out.display()
            )));
        }
    }
    let owned = (0..onset_tasks.len()).filter(|&i| shard.owns(i)).count();
    record(a, shard, "running", "onsets", owned, resolved)?;
    let todo = sweep::pending(a.out, &onset_tasks, shard);
    let pb = progress(todo, "v_a bisections");
    let bisection_impacts = AtomicUsize::new(0);
    let done = sweep::run(
        a.out,
        &onset_tasks,
        a.seed,
        shard,
        |_, t, _| {
            let r = onset_bisection(spec, ip, a.seed, t.s, t.bracket, pp.va_tolerance)?;
            bisection_impacts.fetch_add(r.impacts as usize, Ordering::Relaxed);
            Ok::<_, crate::dem::impact::ImpactError>(r)
        },
        |_| pb.inc(1),
    );
    let state = if done.is_ok() { "finished" } else { "failed" };
    record(a, shard, state, "onsets", owned, resolved)?;
    done?;
    pb.finish_and_clear();
    let onsets: Vec<Option<OnsetRow>> = sweep::collect(a.out, &onset_tasks)?;
    if onsets.iter().any(|o| o.is_none()) {
        eprintln!("onset bisections incomplete (other shards?): the summary waits for them");
        return Ok(None);
    }
    let onset: Vec<OnsetRow> = onsets.into_iter().flatten().collect();
    Ok(Some(Onsets {
        onset,
        unbracketed,
        bisected: bisection_impacts.load(Ordering::Relaxed),
    }))
}

/// The onsets of a complete sweep ([`run_onsets`]).
struct Onsets {
    /// One per bracketed orientation.
    onset: Vec<OnsetRow>,
    /// Orientations whose grid did not bracket the onset.
    unbracketed: Vec<u32>,
    /// Impacts the bisections of this invocation ran.
    bisected: usize,
}
