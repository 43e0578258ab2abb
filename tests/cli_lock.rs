//! Two runs into one `--out` at the same time (issue 11, item 11): the second is refused,
//! naming the directory and the other run's pid; a lock left by a killed run is taken over
//! with a warning; a finished run leaves no lock file.

mod util;

use attrition::io::OutLock;
use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use util::{bin, run_in, stderr};

const LOCK: &str = ".attrition.lock";

#[test]
fn a_held_lock_refuses_a_run_and_a_released_one_lets_it_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let lock = OutLock::acquire(&out).unwrap();
    let args = ["dem", "pack", "--particles", "300", "--out", "o"];
    let o = run_in(dir.path(), &args);
    let err = stderr(&o);
    assert!(!o.status.success(), "{err}");
    assert!(
        err.contains("--out o is in use by another attrition run"),
        "{err}"
    );
    assert!(
        err.contains(&format!("pid {}", std::process::id())),
        "{err}"
    );
    assert!(!out.join("sample.json").exists());
    assert!(
        out.join(LOCK).is_file(),
        "the refused run removed the other's lock"
    );
    drop(lock);
    assert!(!out.exists(), "the lock left the directory it created");
    let o = run_in(dir.path(), &args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("sample.json").is_file());
    assert!(!out.join(LOCK).exists(), "a finished run left its lock");
}

fn wait_for(path: &Path) {
    let t0 = Instant::now();
    while !path.exists() {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "{path:?} never appeared"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// A first run holds the lock while it waits for its sample on standard input; a second run
/// into the same `--out` is refused; the first is killed (`kill -9`: no chance to clean up)
/// and a third run takes its stale lock over with a warning.
#[cfg(target_os = "linux")]
#[test]
fn two_processes_one_out_and_a_killed_run_s_stale_lock() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let mut first = Command::new(bin())
        .args([
            "dem",
            "compress",
            "--sample",
            "/dev/stdin",
            "--threads",
            "1",
            "--out",
            "o",
        ])
        .current_dir(dir.path())
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    wait_for(&out.join(LOCK));
    let o = run_in(dir.path(), &["csf", "--out", "o"]);
    let err = stderr(&o);
    let _ = first.kill();
    let _ = first.wait();
    assert!(!o.status.success(), "{err}");
    assert!(
        err.contains("--out o is in use by another attrition run"),
        "{err}"
    );
    assert!(err.contains(&format!("pid {}", first.id())), "{err}");
    assert!(err.contains("dem compress"), "{err}");
    assert!(!out.join("csf.csv").exists());
    // The killed run's lock is still there, stale.
    assert!(out.join(LOCK).is_file());
    let o = run_in(dir.path(), &["csf", "--out", "o"]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("warning: --out o: taking over the lock of pid"),
        "{err}"
    );
    assert!(err.contains("no longer running"), "{err}");
    assert!(out.join("csf.csv").is_file());
    assert!(!out.join(LOCK).exists());
    let left: Vec<_> = fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name())
        .filter(|n| n.to_string_lossy().starts_with('.'))
        .collect();
    assert!(left.is_empty(), "hidden files left: {left:?}");
}
