//! The output-directory lock: two runs must not write one `--out` at the same time (their
//! files would mix, the last writer winning file by file).
//!
//! [`OutLock::acquire`] creates the directory if needed and then the lock file
//! `DIR/.attrition.lock` atomically (the full content is written to a temporary file first
//! and hard-linked into place, which fails if the lock exists; `create_new` where hard links
//! are not supported). The file holds the holder's pid, host, start time and command line, so
//! a refused run can say who holds the directory. Dropping the lock removes the file (only if
//! it is still this run's) and the directories the lock created, if they are still empty, so
//! a run refused or failed before writing anything leaves no `--out` behind.
//!
//! A killed run (`kill -9`, Ctrl-C) cannot remove its lock. A lock whose process is gone is
//! *stale* and is taken over with a warning: on Linux a pid is alive if `/proc/PID` exists, is
//! not a zombie and was started at the time recorded in the lock (so a reused pid does not
//! count). A lock written on another host (a shared file system) cannot be checked from here
//! and is always respected; the message says which file to delete if that run is gone.
//!
//! Sharded sweeps (`dem phases --shard i/n`) may run side by side in one directory: each
//! shard takes its own lock ([`OutLock::acquire_shard`]), which excludes a second run of the
//! same shard and an unsharded run, but not the other shards.

use super::OutputError;
use serde::{Deserialize, Serialize};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

/// File name of the lock of an unsharded run.
pub const LOCK_NAME: &str = ".attrition.lock";

/// The exclusive lock of an output directory, held until dropped (RAII).
#[derive(Debug)]
pub struct OutLock {
    /// The lock file.
    path: PathBuf,
    /// This run's identity, as written in the lock file.
    token: String,
    /// The directories this lock created (deepest first), removed on drop if left empty.
    created: Vec<PathBuf>,
}

/// What a lock file holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Holder {
    pid: u32,
    host: String,
    /// Start of the run, seconds since 1970 (UTC).
    started_unix: u64,
    /// Start time of the process in clock ticks since boot (`/proc/PID/stat` field 22), to
    /// tell a live run from a reused pid; absent where there is no `/proc`.
    start_ticks: Option<u64>,
    command: String,
    /// pid, start and a clock reading: unique to this lock.
    token: String,
}

/// Which other lock files in the directory exclude this one.
#[derive(Debug, Clone, Copy)]
enum Excludes {
    /// Every other lock (an unsharded run excludes all shards).
    All,
    /// The unsharded lock only (a shard excludes the unsharded run, not the other shards).
    Unsharded,
}

impl OutLock {
    /// Locks the `--out` directory `dir` (creating it if needed). Refuses, naming the
    /// directory and the other run's pid, if another live run holds it; takes over a stale
    /// lock with a warning on standard error. Call it once per run, after the flags are
    /// checked and before the work, and keep the value alive until the last file is written:
    /// `let _lock = OutLock::acquire(&args.out)?;` (not `let _ = …`, which drops it at once).
    pub fn acquire(dir: &Path) -> Result<OutLock, OutputError> {
        Self::acquire_for("--out", dir)
    }

    /// As [`OutLock::acquire`], for a directory given by another flag (e.g. `--figures`),
    /// which the messages name.
    pub fn acquire_for(flag: &str, dir: &Path) -> Result<OutLock, OutputError> {
        Self::acquire_named(flag, dir, LOCK_NAME, Excludes::All)
    }

    /// The lock of shard `part` of `count` of a sweep into `dir` (`--shard part/count`):
    /// with `count <= 1` the plain [`OutLock::acquire`]; else the lock file
    /// `DIR/.attrition.shard-PART-of-COUNT.lock`, which excludes a second run of the same
    /// shard and an unsharded run, but not the other shards.
    pub fn acquire_shard(dir: &Path, part: usize, count: usize) -> Result<OutLock, OutputError> {
        if count <= 1 {
            return Self::acquire(dir);
        }
        let name = format!(".attrition.shard-{part}-of-{count}.lock");
        Self::acquire_named("--out", dir, &name, Excludes::Unsharded)
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn acquire_named(
        flag: &str,
        dir: &Path,
        name: &str,
        excludes: Excludes,
    ) -> Result<OutLock, OutputError> {
        if let Some(file) = super::file_in_the_way(dir) {
            return Err(OutputError::OutIsFile {
                flag: flag.into(),
                dir: dir.to_path_buf(),
                file,
            });
        }
        let created: Vec<PathBuf> = dir
            .ancestors()
            .filter(|a| !a.as_os_str().is_empty())
            .take_while(|a| !a.exists())
            .map(Path::to_path_buf)
            .collect();
        fs::create_dir_all(dir).map_err(|source| match super::file_in_the_way(dir) {
            Some(file) => OutputError::OutIsFile {
                flag: flag.into(),
                dir: dir.to_path_buf(),
                file,
            },
            None => OutputError::Io {
                path: dir.to_path_buf(),
                source,
            },
        })?;
        let me = Holder::this_run();
        let text = toml::to_string(&me).expect("a lock holder always serialises");
        // From here on, dropping `lock` undoes what was done (the lock file once it is ours,
        // the directories created).
        let lock = OutLock {
            path: dir.join(name),
            token: me.token.clone(),
            created,
        };
        let mut taken = false;
        for _ in 0..5 {
            match create_exclusive(&lock.path, &text) {
                Ok(()) => {
                    taken = true;
                    break;
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    check_holder(flag, dir, &lock.path)?;
                }
                // Named by the directory: the lock file means nothing to the user.
                Err(source) => {
                    return Err(OutputError::Io {
                        path: dir.to_path_buf(),
                        source,
                    })
                }
            }
        }
        if !taken {
            // Five stale locks in a row: another run keeps taking them over.
            return Err(OutputError::Locked {
                flag: flag.into(),
                dir: dir.to_path_buf(),
                holder: "another run is taking the lock at this moment".into(),
                hint: String::new(),
            });
        }
        for other in other_locks(dir, name, excludes) {
            // On refusal `lock` is dropped here, which removes this run's lock file.
            check_holder(flag, dir, &other)?;
        }
        Ok(lock)
    }
}

impl Drop for OutLock {
    fn drop(&mut self) {
        let ours = fs::read_to_string(&self.path)
            .ok()
            .and_then(|t| toml::from_str::<Holder>(&t).ok())
            .is_some_and(|h| h.token == self.token);
        if ours {
            let _ = fs::remove_file(&self.path);
        }
        for d in &self.created {
            if fs::remove_dir(d).is_err() {
                break;
            }
        }
    }
}

/// Writes `text` to the new file `path`; `AlreadyExists` if it is there.
fn create_exclusive(path: &Path, text: &str) -> std::io::Result<()> {
    let tmp = path.with_file_name(format!(
        "{}.{}.tmp",
        path.file_name().and_then(|n| n.to_str()).unwrap_or("lock"),
        std::process::id()
    ));
    let write_new = |p: &Path| -> std::io::Result<()> {
        let mut f = fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(p)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()
    };
    let _ = fs::remove_file(&tmp);
    if write_new(&tmp).is_ok() {
        let linked = fs::hard_link(&tmp, path);
        let _ = fs::remove_file(&tmp);
        match linked {
            Ok(()) => return Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => return Err(e),
            Err(_) => {} // no hard links here: fall back to create_new
        }
    }
    let r = write_new(path);
    if let Err(e) = &r {
        if e.kind() != std::io::ErrorKind::AlreadyExists {
            let _ = fs::remove_file(path);
        }
    }
    r
}

/// The other lock files of `dir` that exclude the lock `name`.
fn other_locks(dir: &Path, name: &str, excludes: Excludes) -> Vec<PathBuf> {
    match excludes {
        Excludes::Unsharded => vec![dir.join(LOCK_NAME)],
        Excludes::All => fs::read_dir(dir)
            .map(|rd| {
                rd.filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .filter(|n| n != name && n.starts_with(".attrition") && n.ends_with(".lock"))
                    .map(|n| dir.join(n))
                    .collect()
            })
            .unwrap_or_default(),
    }
    .into_iter()
    .filter(|p| p.exists())
    .collect()
}

/// Looks at an existing lock file: `Err(Locked)` if its run is alive (or cannot be judged);
/// `Ok` if it is gone or was stale and has been removed (with a warning).
fn check_holder(flag: &str, dir: &Path, lock: &Path) -> Result<(), OutputError> {
    let locked = |holder: String, hint: String| OutputError::Locked {
        flag: flag.into(),
        dir: dir.to_path_buf(),
        holder,
        hint,
    };
    let mut text = None;
    for attempt in 0..10 {
        match fs::read_to_string(lock) {
            Ok(t) if toml::from_str::<Holder>(&t).is_ok() => {
                text = Some(t);
                break;
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
            // Empty or partial (written by `create_new` just now?): look again shortly.
            _ if attempt < 9 => std::thread::sleep(Duration::from_millis(50)),
            Ok(t) => text = Some(t),
            Err(e) => {
                return Err(OutputError::Read {
                    path: lock.to_path_buf(),
                    message: e.to_string(),
                })
            }
        }
    }
    let text = text.unwrap_or_default();
    let delete_hint = format!(
        "; if that run is no longer running, delete {}",
        lock.display()
    );
    let holder = match toml::from_str::<Holder>(&text) {
        Ok(h) => h,
        Err(_) => {
            let young = fs::metadata(lock)
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok())
                .is_some_and(|age| age < Duration::from_secs(10));
            if young {
                return Err(locked("a run that is starting".into(), delete_hint));
            }
            warn_takeover(flag, dir, "an unreadable lock file");
            return take_over(lock, &text).map(|_| ());
        }
    };
    match holder.alive() {
        Some(false) => {
            warn_takeover(
                flag,
                dir,
                &format!(
                    "the lock of pid {} (`{}`), which is no longer running",
                    holder.pid, holder.command
                ),
            );
            take_over(lock, &text).map(|_| ())
        }
        Some(true) => Err(locked(holder.describe(), String::new())),
        None => Err(locked(
            holder.describe(),
            format!(
                " (the lock was written on another host or system, where this run cannot \
                 check it){delete_hint}"
            ),
        )),
    }
}

fn warn_takeover(flag: &str, dir: &Path, what: &str) {
    eprintln!("warning: {flag} {}: taking over {what}", dir.display());
}

/// Removes the stale lock `lock` whose content was `expected`, unless another run replaced it
/// meanwhile (then it is put back). Returns whether it was removed.
fn take_over(lock: &Path, expected: &str) -> Result<bool, OutputError> {
    let aside = lock.with_file_name(format!(
        "{}.stale.{}",
        lock.file_name().and_then(|n| n.to_str()).unwrap_or("lock"),
        std::process::id()
    ));
    match fs::rename(lock, &aside) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(source) => {
            return Err(OutputError::Io {
                path: lock.to_path_buf(),
                source,
            })
        }
    }
    let moved = fs::read_to_string(&aside).unwrap_or_default();
    if moved == expected {
        let _ = fs::remove_file(&aside);
        Ok(true)
    } else {
        // Another run took the lock between our look and the rename: give it back.
        let _ = fs::hard_link(&aside, lock);
        let _ = fs::remove_file(&aside);
        Ok(false)
    }
}

impl Holder {
    fn this_run() -> Holder {
        let pid = std::process::id();
        let now = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .unwrap_or_default();
        let mut command: String = std::env::args()
            .map(|a| {
                if a.is_empty() || a.contains(char::is_whitespace) {
                    format!("'{a}'")
                } else {
                    a
                }
            })
            .collect::<Vec<_>>()
            .join(" ");
        if command.chars().count() > 300 {
            command = command.chars().take(300).collect::<String>() + "…";
        }
        Holder {
            pid,
            host: host_name(),
            started_unix: now.as_secs(),
            start_ticks: start_ticks(pid),
            command,
            token: format!("{pid}-{}-{}", now.as_secs(), now.subsec_nanos()),
        }
    }

    /// Whether the holder still runs: `None` if that cannot be told from here (another host,
    /// no `/proc`).
    fn alive(&self) -> Option<bool> {
        if self.host != host_name() || !Path::new("/proc/self/stat").exists() {
            return None;
        }
        let Some(stat) = proc_stat(self.pid) else {
            return Some(false);
        };
        if stat.state == 'Z' || stat.state == 'X' {
            return Some(false);
        }
        match self.start_ticks {
            Some(t) => Some(t == stat.start_ticks),
            None => Some(true),
        }
    }

    fn describe(&self) -> String {
        let now = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .unwrap_or_default()
            .as_secs();
        format!(
            "pid {} on host {}, started {} s ago: `{}`",
            self.pid,
            self.host,
            now.saturating_sub(self.started_unix),
            self.command
        )
    }
}

/// This host's name (`/proc/sys/kernel/hostname`, else `/etc/hostname`, else `$HOSTNAME`).
pub fn host_name() -> String {
    fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| fs::read_to_string("/etc/hostname"))
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "unknown".into())
}

struct ProcStat {
    state: char,
    start_ticks: u64,
}

/// State and start time of process `pid` from `/proc/PID/stat` (Linux); `None` if it does
/// not exist.
fn proc_stat(pid: u32) -> Option<ProcStat> {
    let text = fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // "pid (comm) state ppid …": comm may hold spaces and parentheses, so split after the last ')'.
    let rest = &text[text.rfind(')')? + 1..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    Some(ProcStat {
        state: f.first()?.chars().next()?,
        // Field 22 (starttime); `f[0]` is field 3.
        start_ticks: f.get(19)?.parse().ok()?,
    })
}

fn start_ticks(pid: u32) -> Option<u64> {
    proc_stat(pid).map(|s| s.start_ticks)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_lock_refuses_a_second_one_and_is_removed_on_drop() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("a").join("b");
        let lock = OutLock::acquire(&dir).unwrap();
        assert!(dir.join(LOCK_NAME).is_file());
        let e = OutLock::acquire(&dir).unwrap_err();
        let t = e.to_string();
        assert!(t.contains(&dir.display().to_string()), "{t}");
        assert!(t.contains(&format!("pid {}", std::process::id())), "{t}");
        drop(lock);
        // Nothing else was written: the lock file and both created directories are gone.
        assert!(!tmp.path().join("a").exists());
    }

    #[test]
    fn a_directory_with_files_stays_and_a_file_is_no_directory() {
        let tmp = tempfile::tempdir().unwrap();
        let lock = OutLock::acquire(tmp.path()).unwrap();
        fs::write(tmp.path().join("x.csv"), b"1\n").unwrap();
        drop(lock);
        assert!(tmp.path().join("x.csv").is_file());
        assert!(!tmp.path().join(LOCK_NAME).exists());
        let f = tmp.path().join("x.csv");
        let e = OutLock::acquire(&f).unwrap_err().to_string();
        assert_eq!(
            e,
            format!("--out {} is a file, not a directory", f.display())
        );
        let e = OutLock::acquire_for("--figures", &f.join("sub"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("--figures "), "{e}");
        assert!(e.ends_with(&format!("{} is a file, not a directory", f.display())));
    }

    #[test]
    fn a_stale_lock_is_taken_over_and_another_host_is_respected() {
        let tmp = tempfile::tempdir().unwrap();
        let mut dead = Holder::this_run();
        dead.pid = u32::MAX - 1; // beyond any pid_max
        dead.token = "dead".into();
        fs::write(tmp.path().join(LOCK_NAME), toml::to_string(&dead).unwrap()).unwrap();
        let lock = OutLock::acquire(tmp.path()).unwrap();
        let now: Holder =
            toml::from_str(&fs::read_to_string(tmp.path().join(LOCK_NAME)).unwrap()).unwrap();
        assert_eq!(now.pid, std::process::id());
        drop(lock);
        let mut far = dead.clone();
        far.host = "some-other-host".into();
        fs::write(tmp.path().join(LOCK_NAME), toml::to_string(&far).unwrap()).unwrap();
        let e = OutLock::acquire(tmp.path()).unwrap_err().to_string();
        assert!(e.contains("some-other-host") && e.contains("delete"), "{e}");
        // The refused run left the other host's lock alone.
        assert!(tmp.path().join(LOCK_NAME).is_file());
    }

    #[test]
    fn shards_exclude_themselves_and_the_unsharded_run_only() {
        let tmp = tempfile::tempdir().unwrap();
        let s0 = OutLock::acquire_shard(tmp.path(), 0, 2).unwrap();
        let s1 = OutLock::acquire_shard(tmp.path(), 1, 2).unwrap();
        assert!(OutLock::acquire_shard(tmp.path(), 0, 2).is_err());
        assert!(OutLock::acquire(tmp.path()).is_err());
        drop((s0, s1));
        let all = OutLock::acquire_shard(tmp.path(), 0, 1).unwrap();
        assert!(OutLock::acquire_shard(tmp.path(), 1, 2).is_err());
        drop(all);
        assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 0);
    }
}
