//! Resumable, shardable parameter sweeps (docs/dem.md §8).
//!
//! A sweep is a list of tasks, each with a stable `key` (its file name) and a seed derived from
//! one master seed and the task's index ([`task_seed`]), so a task's result never depends on the
//! thread count, the shard split or the order tasks run in. Each finished task writes one JSON
//! file atomically into the sweep's `tasks/` directory; a rerun skips the tasks whose file is
//! already there (resume after a kill loses at most the tasks in flight). `--shard i/n` runs the
//! tasks whose index is `i` modulo `n`, for a cluster job array; [`collect`] merges afterwards.
//! Each shard run records itself in `DIR/shards/PART_of_COUNT.toml` ([`ShardRecord`]): a merge
//! refuses shards of other parameters ([`check_shard_params`]) and names the shards that own
//! missing tasks ([`missing_report`]).

use crate::error::InputError;
use crate::io::{write_json, OutputError};
use rayon::prelude::*;
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

pub use crate::tasks::{
    check_distinct_speeds, check_task_count, log_speeds, speed_key, speed_task_key, splitmix64,
    task_seed, MAX_TASKS,
};

/// One shard of a sweep: tasks with `index % count == part`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, `0 ≤ part < count`.
    pub part: usize,
    /// Number of shards.
    pub count: usize,
}

impl Default for Shard {
    fn default() -> Self {
        Self { part: 0, count: 1 }
    }
}

impl std::str::FromStr for Shard {
    type Err = InputError;
    /// Parses `i/n` with `0 ≤ i < n`.
    fn from_str(s: &str) -> Result<Self, InputError> {
        let bad = || InputError::new("--shard", s, "must be i/n with 0 <= i < n, e.g. 0/4");
        let (a, b) = s.split_once('/').ok_or_else(bad)?;
        let part: usize = a.trim().parse().map_err(|_| bad())?;
        let count: usize = b.trim().parse().map_err(|_| bad())?;
        if count == 0 || part >= count {
            return Err(bad());
        }
        Ok(Self { part, count })
    }
}

/// The value of `--shard`: `i/n` runs one shard; `merge` runs no task and merges the
/// finished shards (refusing, by shard index, if any task is missing).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardArg {
    /// Run the tasks of this shard.
    Run(Shard),
    /// Run nothing; merge.
    Merge,
}

impl std::str::FromStr for ShardArg {
    type Err = InputError;
    fn from_str(s: &str) -> Result<Self, InputError> {
        if s.trim() == "merge" {
            return Ok(Self::Merge);
        }
        s.parse().map(Self::Run).map_err(|_| {
            InputError::new(
                "--shard",
                s,
                "must be i/n with 0 <= i < n (e.g. 0/4), or merge",
            )
        })
    }
}

impl Shard {
    /// Whether task `index` belongs to this shard.
    pub fn owns(&self, index: usize) -> bool {
        index % self.count == self.part
    }
}

/// A task of a sweep.
pub trait Task: Sync {
    /// Stable file stem of the task's result (e.g. `v0_12.5_s003`); unique within a sweep.
    fn key(&self) -> String;
    /// Rank in the order tasks are started (smaller first, ties by index; default 0, i.e. index
    /// order). Only the order changes: a task's key, seed and result do not depend on it.
    fn start_rank(&self) -> u64 {
        0
    }
}

/// The order [`run`] starts the unfinished tasks `todo` of `tasks` in: the ones with a
/// checkpoint (`DIR/tasks/KEY.checkpoint`) first, so that an interrupted run finishes what it
/// began before it starts anything new; then by [`Task::start_rank`], then by index.
pub fn start_order<T: Task>(dir: &Path, tasks: &[T], todo: &mut [usize]) {
    let begun = |i: usize| {
        dir.join("tasks")
            .join(format!("{}.checkpoint", tasks[i].key()))
            .exists()
    };
    todo.sort_by_key(|&i| (!begun(i), tasks[i].start_rank(), i));
}

/// What a sweep run did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepInfo {
    /// Tasks of this shard.
    pub owned: usize,
    /// Tasks skipped because their result was already on disk.
    pub resumed: usize,
    /// Tasks run now.
    pub ran: usize,
}

/// Why a sweep stopped.
#[derive(Debug, thiserror::Error)]
pub enum SweepError<E: std::error::Error + 'static> {
    /// A task failed; the results of the other tasks are kept on disk.
    #[error("task {key} failed: {source}")]
    Task {
        /// The failing task.
        key: String,
        /// Its error.
        source: E,
    },
    /// A result could not be written or read back.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// The file of task `key` in sweep directory `dir`.
pub fn task_path(dir: &Path, key: &str) -> PathBuf {
    dir.join("tasks").join(format!("{key}.json"))
}

/// How many tasks of `shard` have no result file in `dir` yet (what [`run`] will run).
pub fn pending<T: Task>(dir: &Path, tasks: &[T], shard: Shard) -> usize {
    (0..tasks.len())
        .filter(|&i| shard.owns(i) && !task_path(dir, &tasks[i].key()).exists())
        .count()
}

/// Runs the tasks of `shard` in parallel, skipping finished ones, writing each result as it
/// completes. `f(index, task, seed)` computes one result; `progress` is called after each
/// finished task with the number done so far in this run.
pub fn run<T, R, E>(
    dir: &Path,
    tasks: &[T],
    master_seed: u64,
    shard: Shard,
    f: impl Fn(usize, &T, u64) -> Result<R, E> + Sync,
    progress: impl Fn(usize) + Sync,
) -> Result<SweepInfo, SweepError<E>>
where
    T: Task,
    R: Serialize + Send,
    E: std::error::Error + Send + 'static,
{
    let owned: Vec<usize> = (0..tasks.len()).filter(|&i| shard.owns(i)).collect();
    let mut todo: Vec<usize> = owned
        .iter()
        .copied()
        .filter(|&i| !task_path(dir, &tasks[i].key()).exists())
        .collect();
    start_order(dir, tasks, &mut todo);
    let done = AtomicUsize::new(0);
    // One worker per thread takes the next task in `start_order` (a parallel iterator would
    // split the list in halves and start the second half at once).
    let next = AtomicUsize::new(0);
    let failed = std::sync::atomic::AtomicBool::new(false);
    let workers = rayon::current_num_threads().min(todo.len()).max(1);
    (0..workers).into_par_iter().try_for_each(|_| {
        while !failed.load(Ordering::Relaxed) {
            let Some(&i) = todo.get(next.fetch_add(1, Ordering::Relaxed)) else {
                break;
            };
            let t = &tasks[i];
            let run_one = || -> Result<(), SweepError<E>> {
                let r = f(i, t, task_seed(master_seed, i as u64)).map_err(|source| {
                    SweepError::Task {
                        key: t.key(),
                        source,
                    }
                })?;
                write_json(&task_path(dir, &t.key()), &r)?;
                Ok(())
            };
            if let Err(e) = run_one() {
                failed.store(true, Ordering::Relaxed);
                return Err(e);
            }
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
        }
        Ok::<(), SweepError<E>>(())
    })?;
    Ok(SweepInfo {
        owned: owned.len(),
        resumed: owned.len() - todo.len(),
        ran: todo.len(),
    })
}

/// Reads back the results of all `tasks` in task order; `None` for tasks not finished yet
/// (e.g. another shard's).
pub fn collect<T: Task, R: DeserializeOwned>(
    dir: &Path,
    tasks: &[T],
) -> Result<Vec<Option<R>>, OutputError> {
    tasks
        .iter()
        .map(|t| {
            let p = task_path(dir, &t.key());
            if !p.exists() {
                return Ok(None);
            }
            let text = std::fs::read_to_string(&p).map_err(|source| OutputError::Io {
                path: p.clone(),
                source,
            })?;
            serde_json::from_str(&text)
                .map(Some)
                .map_err(|e| OutputError::Read {
                    path: p.clone(),
                    message: format!(
                        "a damaged task file ({e}): delete it and rerun, and the task runs again"
                    ),
                })
        })
        .collect()
}

/// Refuses the finished tasks of `dir` that another master seed made: each task file's
/// recorded `seed` must be [`task_seed`]`(master, i)` of its task index `i`. For a directory
/// whose `params.toml` is lost, where nothing else tells which seed made the tasks (files
/// without a `seed` key, or unreadable, are left to [`collect`]). The error names `field`, the
/// seed given and the first task file of another seed.
pub fn check_task_seeds<T: Task>(
    dir: &Path,
    tasks: &[T],
    master: u64,
    field: &str,
) -> Result<(), InputError> {
    for (i, t) in tasks.iter().enumerate() {
        let p = task_path(dir, &t.key());
        let Ok(text) = std::fs::read_to_string(&p) else {
            continue;
        };
        let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) else {
            continue;
        };
        let Some(seed) = v.get("seed").and_then(serde_json::Value::as_u64) else {
            continue;
        };
        if seed != task_seed(master, i as u64) {
            return Err(InputError::new(
                field,
                master,
                format!(
                    "{} was made with another master seed (its seed {seed} is not the one {field} \
                     = {master} gives task {i}), and {} has no params.toml to tell which: give \
                     the seed that made the tasks, or use another --out",
                    p.display(),
                    dir.display()
                ),
            ));
        }
    }
    Ok(())
}

/// Where shard `part` of `count` records its runs: `DIR/shards/PART_of_COUNT.toml`.
pub fn shard_record_path(dir: &Path, shard: Shard) -> PathBuf {
    dir.join("shards")
        .join(format!("{}_of_{}.toml", shard.part, shard.count))
}

/// What a shard's run left in `DIR/shards/PART_of_COUNT.toml`: which shard, how far it got,
/// where and under which job it ran, and the parameters it ran with (so a merge can refuse
/// shards of another sweep copied into one directory, and name a shard that never finished).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardRecord {
    /// `part/count`, as given to `--shard`.
    pub shard: String,
    /// This shard, `0 ≤ part < count`.
    pub part: usize,
    /// Number of shards.
    pub count: usize,
    /// `running` (a run started and has not ended: still running, or killed), `finished`
    /// (its tasks of `stage` are all on disk) or `failed` (a task failed).
    pub state: String,
    /// The stage the run reached (`sequences`; `grid` or `onsets` for a phase diagram).
    pub stage: String,
    /// Tasks of this shard in that stage.
    pub owned: usize,
    /// Host of the run.
    pub host: String,
    /// The scheduler's job (`SLURM_ARRAY_JOB_ID_SLURM_ARRAY_TASK_ID`, else `SLURM_JOB_ID`),
    /// empty outside a scheduler.
    pub job: String,
    /// When the state was written, seconds since 1970 (UTC).
    pub updated_unix: u64,
    /// The resolved parameters of the run (as in `DIR/params.toml`).
    pub params: toml::Value,
}

impl ShardRecord {
    /// The record of `shard` now, in `state` at `stage` with `owned` tasks and `params`.
    pub fn new<P: Serialize>(
        shard: Shard,
        state: &str,
        stage: &str,
        owned: usize,
        params: &P,
    ) -> Result<Self, OutputError> {
        let env = |k: &str| std::env::var(k).ok().filter(|v| !v.is_empty());
        let job = match (env("SLURM_ARRAY_JOB_ID"), env("SLURM_ARRAY_TASK_ID")) {
            (Some(a), Some(t)) => format!("{a}_{t}"),
            _ => env("SLURM_JOB_ID").unwrap_or_default(),
        };
        Ok(Self {
            shard: format!("{}/{}", shard.part, shard.count),
            part: shard.part,
            count: shard.count,
            state: state.into(),
            stage: stage.into(),
            owned,
            host: crate::io::lock::host_name(),
            job,
            updated_unix: std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_secs())
                .unwrap_or(0),
            params: toml::Value::try_from(params).map_err(|e| OutputError::Serialize {
                path: PathBuf::from("params"),
                message: e.to_string(),
            })?,
        })
    }

    /// Writes it atomically to [`shard_record_path`]. Nothing is recorded for an unsharded
    /// run (`count == 1`).
    pub fn write(&self, dir: &Path) -> Result<(), OutputError> {
        if self.count <= 1 {
            return Ok(());
        }
        let shard = Shard {
            part: self.part,
            count: self.count,
        };
        crate::io::write_toml(&shard_record_path(dir, shard), self)
    }

    fn describe(&self) -> String {
        let job = if self.job.is_empty() {
            String::new()
        } else {
            format!(", job {}", self.job)
        };
        let what = match self.state.as_str() {
            "running" => format!(
                "started its {} tasks and did not finish (killed, or still running)",
                self.stage
            ),
            "finished" if self.stage == "grid" => {
                "finished its grid tasks while the grid was incomplete, so its onset \
                 bisections did not run yet"
                    .into()
            }
            s => format!("{s} at stage {}", self.stage),
        };
        format!("shard {} {what} (host {}{job})", self.shard, self.host)
    }
}

/// The shard records of `dir` (`DIR/shards/*.toml`), by shard count then index.
pub fn shard_records(dir: &Path) -> Result<Vec<(PathBuf, ShardRecord)>, OutputError> {
    let sd = dir.join("shards");
    let Ok(rd) = std::fs::read_dir(&sd) else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for e in rd.filter_map(|e| e.ok()) {
        let p = e.path();
        if p.extension().and_then(|x| x.to_str()) != Some("toml") {
            continue;
        }
        let text = crate::io::read_text(&p)?;
        let r: ShardRecord = toml::from_str(&text).map_err(|e| OutputError::Read {
            path: p.clone(),
            message: format!("not a shard record: {e}"),
        })?;
        out.push((p, r));
    }
    out.sort_by_key(|(_, r)| (r.count, r.part));
    Ok(out)
}

/// Refuses (the error text) if a shard record of `dir` was made with parameters other than
/// `params`, naming each such shard, its file and every differing key (`seed`,
/// `sample_fingerprint`, `impact.max_steps`, …).
pub fn check_shard_params<P: Serialize>(dir: &Path, params: &P) -> Result<(), String> {
    let new = toml::Value::try_from(params).map_err(|e| e.to_string())?;
    let recs = shard_records(dir).map_err(|e| e.to_string())?;
    let bad: Vec<String> = recs
        .iter()
        .filter_map(|(p, r)| {
            let d = param_diff(&r.params, &new);
            (!d.is_empty()).then(|| {
                format!(
                    "shard {} ({}) was made with other parameters: {}",
                    r.shard,
                    p.display(),
                    d.join("; ")
                )
            })
        })
        .collect();
    if bad.is_empty() {
        return Ok(());
    }
    Err(format!(
        "{}: {}; these flags and that shard's results do not belong to one sweep: merge only \
         shards of the same flags, sample and --seed (or delete that shard's tasks and record \
         to rerun it)",
        dir.display(),
        bad.join("; ")
    ))
}

/// Fields added to the parameter records after records existed, with the value every older
/// record implies (the default when the field was added: older runs all ran that way).
/// A record that lacks one of these keys (matched as the end of the dotted key) matches a
/// new record that holds exactly this value, so a study written before the field existed
/// still resumes and merges when nothing physical changed, and is refused when it did.
pub const IMPLIED_BY_OLDER_RECORDS: &[(&str, &str)] = &[
    ("beam.compressed_bending", "\"breaks\""),
    ("beam.compressed_threshold_factor", "3.0"),
    ("contact.tangential", "\"viscous\""),
    ("contact.damping", "\"ratio\""),
    ("contact.bonded_hertz", "false"),
    ("wall.hertz_modulus", "\"combined\""),
    ("sequence.residue", "\"damaged\""),
    ("extra_beam_reach", "0.0"),
    // Every record before issue 25 ran the beam law in f64.
    ("time.precision", "\"f64\""),
    // The `[step]` of a sweep has always been its beam network's step (an impact's contact
    // limit is recorded per impact), set by the beams or by a given `time.dt` (which
    // `step.given` and `dem.time.dt` record).
    ("step.limited_by", "\"beams\""),
    ("step.limited_by", "\"given\""),
];

/// Whether an older record that lacks `key` implies the value `new`
/// ([`IMPLIED_BY_OLDER_RECORDS`]; a table is implied when every leaf of it is).
fn implied_by_older(key: &str, new: &toml::Value) -> bool {
    if let toml::Value::Table(t) = new {
        return t
            .iter()
            .all(|(k, v)| implied_by_older(&format!("{key}.{k}"), v));
    }
    IMPLIED_BY_OLDER_RECORDS.iter().any(|(path, value)| {
        (key == *path || key.ends_with(&format!(".{path}"))) && new.to_string() == *value
    })
}

/// [`param_diff`] of two recorded `[dem]` tables as single impacts see them: without
/// `[dem.sequence]` (the residue between impacts, which a single impact does not use).
pub fn impact_dem_diff(old: &toml::Value, new: &toml::Value) -> Vec<String> {
    let strip = |v: &toml::Value| {
        let mut v = v.clone();
        if let Some(t) = v.as_table_mut() {
            t.remove("sequence");
        }
        v
    };
    param_diff(&strip(old), &strip(new))
}

/// The dotted keys where `old` and `new` differ, as `key: was A, now B` (a key absent from
/// `old` is no difference when older records imply its new value:
/// [`IMPLIED_BY_OLDER_RECORDS`]).
pub fn param_diff(old: &toml::Value, new: &toml::Value) -> Vec<String> {
    let mut out = Vec::new();
    diff_into("", old, new, &mut out);
    out
}

fn diff_into(key: &str, old: &toml::Value, new: &toml::Value, out: &mut Vec<String>) {
    use toml::Value;
    let join = |k: &str| {
        if key.is_empty() {
            k.to_string()
        } else {
            format!("{key}.{k}")
        }
    };
    match (old, new) {
        (Value::Table(a), Value::Table(b)) => {
            let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                match (a.get(k), b.get(k)) {
                    (Some(x), Some(y)) => diff_into(&join(k), x, y, out),
                    (Some(x), None) => out.push(format!("{}: was {x}, now absent", join(k))),
                    (None, Some(y)) if implied_by_older(&join(k), y) => {}
                    (None, Some(y)) => out.push(format!("{}: was absent, now {y}", join(k))),
                    (None, None) => {}
                }
            }
        }
        // A raised step cap is no difference: every finished task met the stop criterion
        // below the old cap, and would be the same under a larger one (a lowered cap could
        // leave finished tasks that the new one would have refused).
        (Value::Integer(a), Value::Integer(b)) if key.ends_with("impact.max_steps") && b >= a => {}
        (a, b) if a != b => out.push(format!(
            "{}: was {a}, now {b}",
            if key.is_empty() { "(all)" } else { key }
        )),
        _ => {}
    }
}

/// How many of `tasks` have no result in `dir`, and, if any, a report of them: how many, the
/// shards that own them (by index, for every shard count recorded in `DIR/shards/`), what
/// each of those shards' records says (never ran, did not finish, …) and the first missing
/// keys. `what` names the tasks (`sequences`, `grid impacts`, …).
pub fn missing_report<T: Task>(dir: &Path, tasks: &[T], what: &str) -> (usize, String) {
    let missing: Vec<usize> = (0..tasks.len())
        .filter(|&i| !task_path(dir, &tasks[i].key()).exists())
        .collect();
    if missing.is_empty() {
        return (0, String::new());
    }
    let recs: Vec<ShardRecord> = shard_records(dir)
        .unwrap_or_default()
        .into_iter()
        .map(|(_, r)| r)
        .collect();
    let mut counts: Vec<usize> = recs.iter().map(|r| r.count).collect();
    counts.dedup();
    let mut text = format!("missing {} of {} {what}", missing.len(), tasks.len());
    if counts.is_empty() {
        text += " (no shard has recorded a run in DIR/shards: none ran here with --shard)";
    }
    for &n in &counts {
        let mut owners: Vec<usize> = missing.iter().map(|&i| i % n).collect();
        owners.sort();
        owners.dedup();
        let list: Vec<String> = owners.iter().map(|k| format!("{k}/{n}")).collect();
        let states: Vec<String> = owners
            .iter()
            .map(
                |&k| match recs.iter().find(|r| r.count == n && r.part == k) {
                    Some(r) => r.describe(),
                    None => format!("shard {k}/{n} never ran here"),
                },
            )
            .collect();
        text += &format!(
            ", owned by shards {} (of --shard i/{n}): {}; resubmit those indices (sbatch \
             --array={})",
            list.join(", "),
            states.join("; "),
            owners
                .iter()
                .map(|k| k.to_string())
                .collect::<Vec<_>>()
                .join(",")
        );
    }
    const SHOWN: usize = 10;
    let keys: Vec<String> = missing
        .iter()
        .take(SHOWN)
        .map(|&i| tasks[i].key())
        .collect();
    text += &format!(
        "; missing tasks: {}{}",
        keys.join(", "),
        if missing.len() > SHOWN {
            format!(" and {} more", missing.len() - SHOWN)
        } else {
            String::new()
        }
    );
    (missing.len(), text)
}

/// The parameter record (`params.toml`) of the study in `dir`, if there and readable.
pub fn study_record(dir: &Path) -> Option<toml::Value> {
    toml::from_str(&std::fs::read_to_string(dir.join("params.toml")).ok()?).ok()
}

/// Where two recorded tables (e.g. two studies' `[dem]`) differ, as
/// [`param_diff`] says from `a` to `b`: the keys it finds both ways (a key
/// one record lacks because it is older, with the value older records imply, is found one
/// way only and is no difference).
pub fn record_diff(a: &toml::Value, b: &toml::Value) -> Vec<String> {
    let key = |d: &String| d.split(':').next().unwrap_or("").to_string();
    let back: Vec<String> = param_diff(b, a).iter().map(key).collect();
    param_diff(a, b)
        .into_iter()
        .filter(|d| back.contains(&key(d)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Speeds equal to 7 digits are refused by name; distinct ones pass.
    #[test]
    fn speeds_sharing_a_task_file_are_refused() {
        let e = check_distinct_speeds("--v0", &[30.0, 40.0, 30.0000001]).unwrap_err();
        // One grid: ends exact, log-equal steps between.
        let g = log_speeds(17.37, 104.2, 8);
        assert_eq!((g[0], g[7], g.len()), (17.37, 104.2, 8));
        assert_eq!(g[1], 22.43635875231176);
        assert!(g
            .windows(3)
            .all(|w| (w[2] / w[1] - w[1] / w[0]).abs() < 1e-12));
        assert_eq!(log_speeds(5.0, 5.0, 1), vec![5.0]);
        assert_eq!(e.field, "--v0");
        assert!(e.to_string().contains("30 and 30.0000001"), "{e}");
        assert!(check_distinct_speeds("--v0", &[30.0, 30.0001]).is_ok());
    }

    /// A record written before a field existed matches a new record holding the value older
    /// runs implied, and differs from one holding another value; whole tables too.
    #[test]
    fn fields_added_later_match_the_value_older_records_imply() {
        let old: toml::Value = toml::from_str("[dem.beam]\nmodulus = 1.0\n").unwrap();
        let new = |rule: &str, residue: &str| -> toml::Value {
            toml::from_str(&format!(
                "[dem.beam]\nmodulus = 1.0\ncompressed_bending = \"{rule}\"\n\
                 [dem.sequence]\nresidue = \"{residue}\"\n"
            ))
            .unwrap()
        };
        assert!(param_diff(&old, &new("breaks", "damaged")).is_empty());
        let d = param_diff(&old, &new("offset", "damaged"));
        assert_eq!(d.len(), 1, "{d:?}");
        assert!(
            d[0].contains("dem.beam.compressed_bending: was absent"),
            "{d:?}"
        );
        let d = param_diff(&old, &new("breaks", "healed"));
        assert!(d[0].contains("dem.sequence"), "{d:?}");
        // Present in both: compared as always.
        assert_eq!(
            param_diff(&new("offset", "healed"), &new("breaks", "healed")).len(),
            1
        );
        // A sweep's `[step]` from before `limited_by` was recorded was its beam network's
        // step (or the given one), never a contact limit.
        let old: toml::Value = toml::from_str("[step]\ndt = 1e-7\ngiven = false\n").unwrap();
        let step = |limit: &str| -> toml::Value {
            toml::from_str(&format!(
                "[step]\ndt = 1e-7\ngiven = false\nlimited_by = \"{limit}\"\n"
            ))
            .unwrap()
        };
        assert!(param_diff(&old, &step("beams")).is_empty());
        let d = param_diff(&old, &step("contacts"));
        assert!(d.len() == 1 && d[0].contains("step.limited_by"), "{d:?}");
    }

    /// A study stopped by its step cap resumes with a larger cap (`--max-steps`), not with a
    /// smaller one.
    #[test]
    fn a_raised_step_cap_resumes_a_lowered_one_does_not() {
        let cap = |n: u64| -> toml::Value {
            toml::from_str(&format!("[impact]\nmax_steps = {n}\ngap = 0.5\n")).unwrap()
        };
        assert!(param_diff(&cap(500_000), &cap(2_000_000)).is_empty());
        assert!(param_diff(&cap(500_000), &cap(500_000)).is_empty());
        let d = param_diff(&cap(500_000), &cap(100_000));
        assert!(d.len() == 1 && d[0].contains("impact.max_steps"), "{d:?}");
    }

    use std::sync::atomic::AtomicUsize;

    struct T(u32);
    impl Task for T {
        fn key(&self) -> String {
            format!("t{:03}", self.0)
        }
    }

    #[derive(Debug, thiserror::Error)]
    #[error("boom at {0}")]
    struct Boom(usize);

    /// Sequence-major tasks: `(s, v)` with rank `s`, listed speed-major like `dem sweep`'s.
    struct Seq(u32, u32);
    impl Task for Seq {
        fn key(&self) -> String {
            format!("v{}_s{}", self.1, self.0)
        }
        fn start_rank(&self) -> u64 {
            u64::from(self.0)
        }
    }

    /// Begun tasks first, then by rank, then by index; one worker per thread takes them in
    /// that order, so on one thread the run order is exactly the start order.
    #[test]
    fn tasks_start_begun_first_then_by_rank() {
        let dir = tempfile::tempdir().unwrap();
        let tasks: Vec<Seq> = (0..3)
            .flat_map(|v| (0..2).map(move |s| Seq(s, v)))
            .collect();
        std::fs::create_dir_all(dir.path().join("tasks")).unwrap();
        std::fs::write(dir.path().join("tasks").join("v2_s1.checkpoint"), b"x").unwrap();
        let mut todo: Vec<usize> = (0..tasks.len()).collect();
        start_order(dir.path(), &tasks, &mut todo);
        let keys: Vec<String> = todo.iter().map(|&i| tasks[i].key()).collect();
        assert_eq!(keys, ["v2_s1", "v0_s0", "v1_s0", "v2_s0", "v0_s1", "v1_s1"]);

        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let order = std::sync::Mutex::new(Vec::new());
        pool.install(|| {
            run(
                dir.path(),
                &tasks,
                1,
                Shard::default(),
                |i, _, _| {
                    order.lock().unwrap().push(i);
                    Ok::<usize, Boom>(i)
                },
                |_| {},
            )
        })
        .unwrap();
        assert_eq!(order.into_inner().unwrap(), todo);
    }

    #[test]
    fn seeds_are_distinct_and_stable() {
        let s: Vec<u64> = (0..1000).map(|i| task_seed(42, i)).collect();
        let mut u = s.clone();
        u.sort();
        u.dedup();
        assert_eq!(u.len(), 1000);
        assert_eq!(task_seed(42, 7), s[7]);
        assert_ne!(task_seed(43, 7), s[7]);
    }

    #[test]
    fn shard_parsing() {
        assert_eq!("1/4".parse::<Shard>().unwrap(), Shard { part: 1, count: 4 });
        for bad in ["4/4", "1", "a/b", "0/0", "-1/3"] {
            let e = bad.parse::<Shard>().unwrap_err();
            assert_eq!(e.field, "--shard");
        }
    }

    #[test]
    fn resume_runs_only_what_is_missing_and_shards_merge() {
        let dir = tempfile::tempdir().unwrap();
        let tasks: Vec<T> = (0..10).map(T).collect();
        let calls = AtomicUsize::new(0);
        let f = |i: usize, _: &T, seed: u64| {
            calls.fetch_add(1, Ordering::Relaxed);
            if i == 7 && seed == 0 {
                return Err(Boom(i));
            }
            Ok::<_, Boom>(seed)
        };
        let a = run(dir.path(), &tasks, 5, "0/2".parse().unwrap(), f, |_| {}).unwrap();
        assert_eq!((a.owned, a.resumed, a.ran), (5, 0, 5));
        let part: Vec<Option<u64>> = collect(dir.path(), &tasks).unwrap();
        assert_eq!(part.iter().filter(|x| x.is_some()).count(), 5);
        let b = run(dir.path(), &tasks, 5, Shard::default(), f, |_| {}).unwrap();
        assert_eq!((b.owned, b.resumed, b.ran), (10, 5, 5));
        assert_eq!(calls.load(Ordering::Relaxed), 10);
        let all: Vec<Option<u64>> = collect(dir.path(), &tasks).unwrap();
        let want: Vec<Option<u64>> = (0..10).map(|i| Some(task_seed(5, i))).collect();
        assert_eq!(all, want);
    }
}
