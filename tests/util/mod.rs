//! Shared helpers for the CLI tests: run the `attrition` binary in a temporary directory and
//! check what it printed and left behind. Include with `mod util;` from a test file.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A small `dem phases` grid (150 particles, 4 speeds × 2 orientations, seed 9), shared by the
/// phase-diagram and shard tests; callers add `--threads` and `--out`.
pub const SMALL_PHASES: [&str; 16] = [
    "dem",
    "phases",
    "--particles",
    "150",
    "--v0-min",
    "3",
    "--v0-max",
    "200",
    "--velocities",
    "4",
    "--samples",
    "2",
    "--va-tolerance",
    "0.2",
    "--seed",
    "9",
];

/// `o`, after asserting that the command succeeded (its stderr otherwise).
pub fn ok(o: Output) -> Output {
    assert!(o.status.success(), "{}", stderr(&o));
    o
}

/// The built `attrition` binary.
pub fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_attrition"))
}

/// Runs `attrition args…` with `dir` as the working directory.
pub fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(bin())
        .args(args)
        .current_dir(dir)
        .output()
        .expect("cannot start the attrition binary")
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Asserts that `attrition args…` fails with a message naming every one of `needles`
/// (typically the field and the offending value), and leaves no file in `out` (if given).
pub fn assert_refused(dir: &Path, args: &[&str], needles: &[&str], out: Option<&Path>) {
    let o = run_in(dir, args);
    let err = stderr(&o);
    assert!(
        !o.status.success(),
        "expected failure for {args:?}, got success; stderr: {err}"
    );
    for n in needles {
        assert!(
            err.contains(n),
            "message for {args:?} does not name '{n}': {err}"
        );
    }
    assert!(
        !err.contains("panicked"),
        "{args:?} panicked instead of reporting: {err}"
    );
    if let Some(out) = out {
        let left: Vec<_> = std::fs::read_dir(out)
            .map(|d| d.filter_map(|e| e.ok()).map(|e| e.path()).collect())
            .unwrap_or_default();
        assert!(left.is_empty(), "{args:?} left files behind: {left:?}");
    }
}
