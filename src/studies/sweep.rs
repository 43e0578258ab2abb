//! The study `attrition dem sweep`: impact sequences over a list of speeds × `K` sequences per
//! speed (docs/dem.md §7–8), the data of the scaling laws ([`super::analyze`]):
//! [`SweepStudy`] → [`run`] → [`SweepOutcome`] (the merged [`SweepSummary`]: `write`, `read`,
//! `report`; or this shard's part).
//!
//! A resumable, shardable sweep ([`crate::sweep`]): sequence `s` at speed `v0` is one task
//! (`DIR/tasks/v0_<v0>_s<s>.json`, written atomically when it ends), its seed derived from the
//! master seed (`--seed`) and the task's index, so every sequence is the same whatever the thread
//! count, the shard split or the order tasks run in. A running sequence writes its state
//! (`DIR/tasks/<key>.checkpoint`: the residue and the rows so far) at most once a minute, so a
//! killed sweep loses at most a minute of each sequence in flight; rerunning the same command
//! resumes every sequence where its checkpoint left it (the same bytes as an uninterrupted
//! run: tests/dem_sequence.rs) and removes the checkpoints of finished ones, rerunning without `--shard` into the
//! directory of finished shards merges (`--shard merge` merges without running anything, and
//! fails naming the missing sequences and the shard indices that own them, from the records
//! in `DIR/shards/`). A directory made with other parameters or another sample, or holding a
//! shard record of them, is refused, naming what differs. When every task is there it writes
//!
//! * `DIR/sequences.csv` — every row of every sequence (the columns of `sequence.csv`), by
//!   speed, then sequence, then impact;
//! * `DIR/timing.csv` — `v0,sample,impact,particles,steps,dt,particle_steps,fast_forward_time,wall_s`
//!   (`dt`: the step the impact ran with, empty for a task written before it was recorded);
//! * `DIR/sweep_summary.json` — per speed: sequences, how many were destroyed, mean final
//!   `m_r`, `c/a`, `b/a`, mean steps and wall time per impact, the shortest and longest step
//!   an impact ran with (`dt_min`, `dt_max`); in all: impacts, the beam network's step `dt`,
//!   wall time, impacts per hour;
//! * `DIR/sequences.png` — every sequence, one colour per speed;
//! * `DIR/params.toml` — the resolved parameters, the speeds and, in `[step]`, the beam
//!   network's step (every impact's unless its contacts at its speed need a shorter one:
//!   `timing.csv` holds the one it ran with).

use super::error::{Because, Result, StudyError};
use super::sequence::{impact_bar, plot_sequences, Resolved};
use super::source::SampleSpec;
use crate::clock::cpu_seconds;
use crate::dem::impact::specimen::Specimen;
use crate::dem::impact::ImpactParams;
use crate::dem::sequence::sweep::SweepParams;
use crate::dem::sequence::{
    dt_range, run_sequence_from, SequenceEnd, SequenceResult, SequenceRow, SequenceState,
};
use crate::io::{read_json, write_csv, write_json, write_toml, OutLock, OutputError};
use crate::sweep::{self, Shard, ShardArg, Task};
use indicatif::ProgressBar;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A sweep: the body, the speeds and sequences, and where and how it runs.
#[derive(Debug, Clone)]
pub struct SweepStudy {
    /// The body and its DEM parameters.
    pub source: SampleSpec,
    /// The speeds, sequences per speed, impacts, master seed, step cap, end rule.
    pub params: SweepParams,
    /// Worker threads (0 = one per core); sequences run in parallel.
    pub threads: usize,
    /// The tasks to run: `i/n` (this shard), or `merge` (none: merge the finished shards).
    pub shard: String,
    /// Output directory; rerunning into it resumes.
    pub out: PathBuf,
}

/// What a sweep's invocation ended with.
#[derive(Debug)]
pub enum SweepOutcome {
    /// Every task is there: the merged files are written.
    Merged(SweepSummary),
    /// Some tasks belong to other shards or are missing: the line that says so.
    Partial(String),
}

impl SweepOutcome {
    /// The lines `dem sweep` prints (the last without its newline) of a sweep into `out`.
    pub fn report(&self, out: &Path) -> String {
        match self {
            Self::Partial(line) => line.clone(),
            Self::Merged(s) => s.report(out),
        }
    }
}

/// The parameter record of a sweep: a sequence's, plus the speeds and sequences per speed.
#[derive(Debug, Serialize, Deserialize, PartialEq)]
struct SweepResolved {
    speeds: Vec<f64>,
    samples: usize,
    #[serde(flatten)]
    base: Resolved,
}

struct SeqTask {
    v0: f64,
    s: u32,
}

impl Task for SeqTask {
    fn key(&self) -> String {
        crate::sweep::speed_task_key(self.v0, self.s as usize)
    }
    /// Sequence-major: every speed's sequence 0, then every speed's sequence 1, … so that a
    /// study stopped part-way holds all its speeds.
    fn start_rank(&self) -> u64 {
        u64::from(self.s)
    }
}

/// Seconds between two heartbeat lines of a sweep without a terminal.
const HEARTBEAT_SECONDS: u64 = 60;

/// Per-speed lines of `sweep_summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct SpeedSummary {
    v0: f64,
    sequences: usize,
    destroyed: usize,
    mean_impacts: f64,
    mean_final_m_r: f64,
    mean_final_c_over_a: f64,
    mean_final_b_over_a: f64,
    mean_steps_per_impact: f64,
    mean_wall_per_impact_s: f64,
    /// The shortest and the longest step an impact at this speed ran with \[s\] (below the
    /// beam network's `dt` where the contacts are stiffer; absent when no task recorded it).
    dt_min: Option<f64>,
    /// See `dt_min` \[s\].
    dt_max: Option<f64>,
}

/// The record of a merged sweep, `sweep_summary.json` ([`SweepSummary::write`],
/// [`SweepSummary::read`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSummary {
    speeds: Vec<SpeedSummary>,
    sequences: usize,
    impacts: usize,
    particles: usize,
    /// The beam network's step \[s\] (`[step] dt` of `params.toml`; per impact: `timing.csv`).
    dt: f64,
    /// Wall time of the sequences run by this invocation (resumed ones excluded) \[s\].
    wall_seconds: f64,
    /// Sum of the wall times of every impact of every sequence, whichever invocation ran it
    /// (one core each: the cost of the sweep on one core) \[s\].
    impact_seconds_total: f64,
    cpu_seconds: Option<f64>,
    impacts_run: u64,
    impacts_per_hour: Option<f64>,
    threads: usize,
    sample: String,
}

/// One row of `timing.csv`.
#[derive(Debug, Serialize)]
struct TimingRow {
    v0: f64,
    sample: u32,
    impact: u32,
    particles: u32,
    steps: u64,
    /// The step the impact ran with \[s\] (empty for a task written before it was recorded).
    dt: Option<f64>,
    particle_steps: u64,
    fast_forward_time: f64,
    wall_s: f64,
    /// The last step a beam broke at (0: none; empty for a task written before it was
    /// recorded).
    last_break_step: Option<u64>,
}

/// The sweep `s` (the module's doc): runs the tasks of its shard, resuming from the task
/// files there, and merges them once every one is there.
pub fn run(s: &SweepStudy) -> Result<SweepOutcome> {
    let (source, p, threads, shard, out) = (&s.source, &s.params, s.threads, &s.shard, &*s.out);
    let speeds = p.validate()?;
    let samples = p.sequences;
    let sp = p.sequence()?;
    let (shard, merge) = match shard.parse()? {
        ShardArg::Run(s) => (s, false),
        ShardArg::Merge => (Shard::default(), true),
    };
    let ip = p.impact();
    let dem = source.dem_params()?;
    source.check()?;
    super::threads::configure_threads(threads)?;
    super::out::refuse_other_study(out, "dem sweep")?;
    let _lock = OutLock::acquire_shard(out, shard.part, shard.count)?;
    let (sample, desc) = source.load()?;
    let spec = Specimen::new(&sample, &dem)?;
    let resolved = SweepResolved {
        speeds: speeds.clone(),
        samples,
        base: Resolved::new(p.seed, &desc, &spec, &sp, &ip),
    };
    super::out::check_resume(out, "sweep", &resolved)?;
    sweep::check_shard_params(out, &resolved)
        .map_err(|e| StudyError::Invalid(format!("invalid --out {e}")))?;

    let tasks: Vec<SeqTask> = speeds
        .iter()
        .flat_map(|&v0| (0..samples as u32).map(move |s| SeqTask { v0, s }))
        .collect();
    if !out.join("params.toml").exists() {
        // No record of the parameters: the task files' own seeds say which seed made them
        // (issue 24 defect 8).
        sweep::check_task_seeds(out, &tasks, p.seed, "--seed")?;
    }
    let (n_missing, report) = sweep::missing_report(out, &tasks, "sequences");
    if merge && n_missing > 0 {
        return Err(StudyError::Invalid(format!(
            "cannot merge {}: {report}; run the missing shards (or rerun without --shard to run \
             the missing sequences here), then merge again",
            out.display()
        )));
    }
    if shard.count == 1 && n_missing > 0 && !sweep::shard_records(out)?.is_empty() {
        eprintln!("note: {report}; running them here");
    }
    write_toml(&out.join("params.toml"), &resolved)?;
    let owned = (0..tasks.len()).filter(|&i| shard.owns(i)).count();
    let record = |state: &str| sweep::ShardRecord::new(shard, state, "sequences", owned, &resolved);
    record("running")?.write(out)?;
    let todo = sweep::pending(out, &tasks, shard);
    let progress = Progress::new(impact_bar(
        (todo as u64).saturating_mul(sp.impacts as u64),
        "sequences",
    ));
    let c0 = cpu_seconds();
    let info = sweep::run(
        out,
        &tasks,
        p.seed,
        shard,
        |_, t, seed| {
            let ip = ImpactParams {
                v0: t.v0,
                ..ip.clone()
            };
            let ck = checkpoint_path(out, &t.key());
            let state = read_checkpoint(&ck);
            let mut last_save = std::time::Instant::now();
            let r = run_sequence_from(
                &spec,
                &ip,
                &sp,
                t.s,
                seed,
                state,
                |row, _| progress.impact(t, row),
                |view| {
                    if last_save.elapsed().as_secs_f64() >= CHECKPOINT_SECONDS {
                        if let Err(e) = write_json(&ck, &view) {
                            eprintln!("warning: cannot write the checkpoint {}: {e}", ck.display());
                        }
                        last_save = std::time::Instant::now();
                    }
                },
            )?;
            progress.sequence(t, &r, sp.impacts);
            Ok::<_, crate::dem::sequence::SequenceError>(r)
        },
        |_| {},
    );
    record(if info.is_ok() { "finished" } else { "failed" })?.write(out)?;
    let info = info.because(|| {
        "the sweep stopped; finished sequences are kept in DIR/tasks and a rerun resumes".into()
    })?;
    progress.bar.finish_and_clear();
    let all: Vec<Option<SequenceResult>> = sweep::collect(out, &tasks)?;
    // A finished sequence's checkpoint is spent.
    for (t, r) in tasks.iter().zip(&all) {
        let ck = checkpoint_path(out, &t.key());
        if r.is_some() && ck.exists() {
            std::fs::remove_file(&ck).because(|| format!("cannot remove {}", ck.display()))?;
        }
    }
    let missing = all.iter().filter(|r| r.is_none()).count();
    if missing > 0 {
        return Ok(SweepOutcome::Partial(format!(
            "shard {}/{}: {} sequences run, {} resumed; {missing} of {} sequences belong to other \
             shards or are missing: when every shard is done, rerun without --shard (or with --shard \
             merge to run nothing) into {} to merge",
            shard.part,
            shard.count,
            info.ran,
            info.resumed,
            tasks.len(),
            out.display()
        )));
    }
    let results: Vec<SequenceResult> = all.into_iter().flatten().collect();
    let wall = progress.t0.elapsed().as_secs_f64();
    let n_run = progress.impacts_run.load(Ordering::Relaxed);
    let timing = timing_rows(&results);
    let summary = SweepSummary {
        speeds: speeds
            .iter()
            .map(|&v0| speed_summary(v0, &results))
            .collect(),
        sequences: results.len(),
        impacts: timing.len(),
        particles: sample.len(),
        dt: spec.step.dt,
        wall_seconds: wall,
        impact_seconds_total: timing.iter().map(|t| t.wall_s).sum(),
        cpu_seconds: cpu_seconds().zip(c0).map(|(b, a)| b - a),
        impacts_run: n_run,
        impacts_per_hour: (n_run > 0).then(|| n_run as f64 * 3600.0 / wall.max(1e-9)),
        threads: rayon::current_num_threads(),
        sample: desc,
    };
    write_merged(out, &results, &timing, &summary)?;
    Ok(SweepOutcome::Merged(summary))
}

/// The progress of a sweep: the bar, and without a terminal (a batch job's log) a heartbeat
/// line at most every [`HEARTBEAT_SECONDS`] and a line per finished sequence.
struct Progress {
    bar: ProgressBar,
    impacts_run: AtomicU64,
    last_beat: AtomicU64,
    t0: std::time::Instant,
}

impl Progress {
    fn new(bar: ProgressBar) -> Self {
        Self {
            bar,
            impacts_run: AtomicU64::new(0),
            last_beat: AtomicU64::new(0),
            t0: std::time::Instant::now(),
        }
    }

    fn impact(&self, t: &SeqTask, row: &SequenceRow) {
        if row.impact == 0 {
            return;
        }
        self.bar.inc(1);
        self.impacts_run.fetch_add(1, Ordering::Relaxed);
        let now = self.t0.elapsed().as_secs();
        if self.bar.is_hidden() && now >= self.last_beat.load(Ordering::Relaxed) + HEARTBEAT_SECONDS
        {
            self.last_beat.store(now, Ordering::Relaxed);
            eprintln!(
                "{} of {} impacts done, {now} s elapsed (v0 = {:.2} m/s, s = {}: impact {}, m_r = {:.4})",
                self.bar.position(),
                self.bar.length().unwrap_or(0),
                t.v0,
                t.s,
                row.impact,
                row.m_r
            );
        }
    }

    fn sequence(&self, t: &SeqTask, r: &SequenceResult, planned: usize) {
        // A destroyed sequence plans no more impacts.
        self.bar.inc((planned - r.costs.len()) as u64);
        if self.bar.is_hidden() {
            let last = r.rows.last().expect("impact 0");
            eprintln!(
                "sequence v0 = {:.2} m/s, s = {}: {:?} after {} impacts, m_r = {:.4}; {} of {} impacts done, {:.0} s elapsed",
                t.v0,
                t.s,
                r.end,
                r.costs.len(),
                last.m_r,
                self.bar.position(),
                self.bar.length().unwrap_or(0),
                self.t0.elapsed().as_secs_f64()
            );
        }
    }
}

fn timing_rows(results: &[SequenceResult]) -> Vec<TimingRow> {
    results
        .iter()
        .flat_map(|r| {
            r.costs.iter().map(move |c| TimingRow {
                v0: r.v0,
                sample: r.sample,
                impact: c.impact,
                particles: c.particles,
                steps: c.steps,
                dt: c.dt,
                particle_steps: c.particle_steps,
                fast_forward_time: c.fast_forward_time,
                wall_s: c.wall_s,
                last_break_step: c.last_break_step,
            })
        })
        .collect()
}

/// The merged files of a complete sweep.
fn write_merged(
    out: &Path,
    results: &[SequenceResult],
    timing: &[TimingRow],
    summary: &SweepSummary,
) -> Result<()> {
    let rows: Vec<SequenceRow> = results
        .iter()
        .flat_map(|r| r.rows.iter().copied())
        .collect();
    write_csv(&out.join("sequences.csv"), &rows)?;
    write_csv(&out.join("timing.csv"), timing)?;
    summary.write(out)?;
    plot_sequences(
        &rows,
        &format!("N = {}", summary.particles),
        &out.join("sequences.png"),
    )?;
    Ok(())
}

fn speed_summary(v0: f64, results: &[SequenceResult]) -> SpeedSummary {
    let rs: Vec<&SequenceResult> = results.iter().filter(|r| r.v0 == v0).collect();
    let n = rs.len().max(1) as f64;
    let last = |f: fn(&SequenceRow) -> f64| {
        rs.iter()
            .map(|r| f(r.rows.last().expect("impact 0")))
            .sum::<f64>()
            / n
    };
    let impacts: usize = rs.iter().map(|r| r.costs.len()).sum();
    let steps: u64 = rs
        .iter()
        .flat_map(|r| r.costs.iter().map(|c| c.steps))
        .sum();
    let wall: f64 = rs
        .iter()
        .flat_map(|r| r.costs.iter().map(|c| c.wall_s))
        .sum();
    SpeedSummary {
        v0,
        sequences: rs.len(),
        destroyed: rs
            .iter()
            .filter(|r| r.end == SequenceEnd::Destroyed)
            .count(),
        mean_impacts: impacts as f64 / n,
        mean_final_m_r: last(|r| r.m_r),
        mean_final_c_over_a: last(|r| r.c_over_a()),
        mean_final_b_over_a: last(|r| r.b_over_a()),
        mean_steps_per_impact: steps as f64 / impacts.max(1) as f64,
        mean_wall_per_impact_s: wall / impacts.max(1) as f64,
        dt_min: dt_range(rs.iter().flat_map(|r| &r.costs)).map(|r| r.0),
        dt_max: dt_range(rs.iter().flat_map(|r| &r.costs)).map(|r| r.1),
    }
}

/// How often a running sequence writes its checkpoint \[s of wall time\]: a killed sweep
/// loses at most this much of each running sequence (a 400-impact sequence of 12,000
/// particles runs for hours; of 2,000, minutes).
const CHECKPOINT_SECONDS: f64 = 60.0;

/// The checkpoint of the sequence task `key`: `DIR/tasks/<key>.checkpoint` (JSON of a
/// [`SequenceState`]), removed once the sequence's task file is there.
fn checkpoint_path(out: &Path, key: &str) -> PathBuf {
    out.join("tasks").join(format!("{key}.checkpoint"))
}

/// The checkpoint at `path`, if there is a readable one (a damaged one is reported and the
/// sequence starts again from the initial body).
fn read_checkpoint(path: &Path) -> Option<SequenceState> {
    if !path.exists() {
        return None;
    }
    match crate::io::read_json::<SequenceState>(path) {
        Ok(s) => Some(s),
        Err(e) => {
            eprintln!(
                "warning: ignoring the damaged checkpoint {} ({e}); the sequence starts again",
                path.display()
            );
            None
        }
    }
}

impl SweepSummary {
    /// Writes `dir/sweep_summary.json`.
    pub fn write(&self, dir: &Path) -> Result<(), OutputError> {
        write_json(&dir.join("sweep_summary.json"), self)
    }

    /// Reads the record [`Self::write`] wrote into `dir`.
    pub fn read(dir: &Path) -> Result<Self, OutputError> {
        read_json(&dir.join("sweep_summary.json"))
    }

    /// The lines `dem sweep` prints of this merged sweep written into `out` (a line per
    /// speed, then the totals; the last without its newline).
    pub fn report(&self, out: &Path) -> String {
        let mut r = String::new();
        for s in &self.speeds {
            r += &format!(
                "v0 = {:>7.2} m/s: {} sequences ({} destroyed), mean {:.0} impacts, final m_r = \
                 {:.4}, c/a = {:.3}, b/a = {:.3}, {:.2} s/impact\n",
                s.v0,
                s.sequences,
                s.destroyed,
                s.mean_impacts,
                s.mean_final_m_r,
                s.mean_final_c_over_a,
                s.mean_final_b_over_a,
                s.mean_wall_per_impact_s
            );
        }
        r += &format!(
            "{} sequences, {} impacts ({} run now in {:.0} s); wrote {}",
            self.sequences,
            self.impacts,
            self.impacts_run,
            self.wall_seconds,
            out.display()
        );
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::sequence::sweep::SweepSpeeds;

    /// What a merged sweep writes reads back as the record it returned.
    #[test]
    fn the_record_reads_back_as_written() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let outcome = run(&SweepStudy {
            source: SampleSpec {
                particles: Some(150),
                ..SampleSpec::default()
            },
            params: SweepParams {
                speeds: SweepSpeeds::List(vec![30.0, 90.0]),
                sequences: 2,
                impacts: 2,
                seed: 4,
                ..SweepParams::default()
            },
            // The global pool, shared with the other tests of this process (a count builds it).
            threads: 0,
            shard: "0/1".into(),
            out: dir.path().to_path_buf(),
        })
        .expect("a small sweep");
        let SweepOutcome::Merged(ran) = outcome else {
            panic!("one shard merges: {outcome:?}");
        };
        let read = SweepSummary::read(dir.path()).expect("its record reads back");
        assert_eq!(read, ran);
        assert_eq!(read.sequences, 4);
    }

    /// The committed `sweep_summary.json` records read (those without `dt_min`, `dt_max`
    /// too); `n12000/run`'s is older (no `impact_seconds_total`) and does not.
    #[test]
    fn the_committed_records_read() {
        let v = Path::new(env!("CARGO_MANIFEST_DIR")).join("validation");
        for d in [
            "dem/sequences/n2000_offset_healed/run",
            "dem/sequences/n2000/run",
            "dem/sequences/n12000_literal/run",
            "dem/sequences/n12000_offset_healed/run",
            "dem/onset/never/sequences",
            "dem/onset/offset/sequences",
            "dem/onset/offset_healed/sequences",
            "dem/onset/spring/sequences",
            "dem/onset/spring_never/sequences",
            "dem/onset/spring_offset/sequences",
            "dem/onset/stock/sequences",
            "dem/work_precision/n300/run",
            "dem/work_precision/n1000/run",
            "compare/readings_n1000/sweep",
            "perf/mixed/sequences_n2000",
        ] {
            let r = SweepSummary::read(&v.join(d)).expect("a committed record reads");
            assert!(r.sequences > 0 && !r.speeds.is_empty(), "{d}");
        }
        let e = SweepSummary::read(&v.join("dem/sequences/n12000/run")).expect_err("older");
        assert!(e.to_string().contains("impact_seconds_total"), "{e}");
    }
}
