//! The messages of refused runs say what is wrong once and in the user's terms (issue 11,
//! item 9; reliability report `bad-input.md`, "Weak messages"): an `--out` that is a file, an
//! OS error or a chained error printed once, the field of a NaN in a sample file, a missing
//! file read back by `--replot` with the command that makes it, the flag behind a compression
//! test that broke down, and `--seed -1`, `--threads 100000` refused by name. Every refusal
//! leaves no `--out` behind.

mod util;

use std::fs;
use std::path::Path;
use util::{assert_refused, run_in, stderr};

/// `attrition dem pack --particles 300 --out s` in `dir`; returns the sample file's text.
fn pack_300(dir: &Path) -> String {
    let o = run_in(dir, &["dem", "pack", "--particles", "300", "--out", "s"]);
    assert!(o.status.success(), "{}", stderr(&o));
    fs::read_to_string(dir.join("s/sample.json")).unwrap()
}

#[test]
fn an_out_that_is_a_file_is_named_so_once() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("f"), "keep").unwrap();
    for args in [
        &["csf", "--out", "f"][..],
        &["run", "--out", "f"],
        &["dem", "pack", "--particles", "300", "--out", "f"],
        &["dem", "compress", "--lattice", "5,5,10", "--out", "f"],
    ] {
        let o = run_in(dir.path(), args);
        let err = stderr(&o);
        assert!(!o.status.success(), "{args:?}: {err}");
        assert!(
            err.contains("--out f is a file, not a directory"),
            "{args:?}: {err}"
        );
        assert!(!err.contains("os error"), "{args:?}: {err}");
    }
    // gcf checks its --out itself (before taking the lock): its message holds the OS error
    // once.
    let o = run_in(dir.path(), &["gcf", "--out", "f"]);
    let err = stderr(&o);
    assert!(!o.status.success(), "{err}");
    assert!(err.contains("--out = f"), "{err}");
    assert_eq!(err.matches("(os error").count(), 1, "{err}");
    // Below a file: the file is named.
    assert_refused(
        dir.path(),
        &["run", "--out", "f/x"],
        &["--out f/x: f is a file, not a directory"],
        None,
    );
    pack_300(dir.path());
    assert_refused(
        dir.path(),
        &[
            "dem",
            "check",
            "--sample",
            "s/sample.json",
            "--figures",
            "f",
        ],
        &["--figures f is a file, not a directory"],
        None,
    );
    assert_eq!(fs::read_to_string(dir.path().join("f")).unwrap(), "keep");
}

#[test]
fn an_os_error_and_a_chained_error_are_printed_once() {
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(dir.path(), &["dem", "check", "--sample", "missing.json"]);
    let err = stderr(&o);
    assert!(!o.status.success());
    assert!(err.contains("missing.json"), "{err}");
    assert_eq!(err.matches("os error 2").count(), 1, "{err}");
    // A task of a sweep failing: "task … failed: <its error>" and not its error again.
    let o = run_in(
        dir.path(),
        &[
            "dem",
            "phases",
            "--particles",
            "300",
            "--v0-min",
            "10",
            "--v0-max",
            "1000",
            "--velocities",
            "4",
            "--samples",
            "1",
            "--max-steps",
            "1",
            "--threads",
            "1",
            "--out",
            "ph",
        ],
    );
    let err = stderr(&o);
    assert!(!o.status.success(), "{err}");
    assert!(err.contains("max_steps"), "{err}");
    assert_eq!(
        err.matches("did not complete its rebound").count(),
        1,
        "{err}"
    );
}

#[test]
fn a_nan_in_a_sample_file_names_its_field() {
    let dir = tempfile::tempdir().unwrap();
    let text = pack_300(dir.path());
    // positions[5][1] := NaN (JSON has no NaN; a hand-edited or foreign file may).
    let mut at = text.find("\"positions\":[[").unwrap() + "\"positions\":[[".len();
    for _ in 0..5 {
        at = text[at..].find("],[").unwrap() + at + 3;
    }
    let y0 = text[at..].find(',').unwrap() + at + 1;
    let y1 = text[y0..].find(',').unwrap() + y0;
    let bad = format!("{}NaN{}", &text[..y0], &text[y1..]);
    fs::write(dir.path().join("nan.json"), bad).unwrap();
    let column = format!("line 1 column {}", y0 + 1);
    let needles = [
        "nan.json",
        column.as_str(),
        "positions[5][1]",
        "`NaN`",
        "JSON has no NaN",
    ];
    assert_refused(
        dir.path(),
        &["dem", "check", "--sample", "nan.json"],
        &needles,
        None,
    );
    let out = dir.path().join("imp");
    assert_refused(
        dir.path(),
        &[
            "dem", "impact", "--sample", "nan.json", "--v0", "10", "--out", "imp",
        ],
        &needles,
        Some(&out),
    );
    assert!(!out.exists());
}

#[test]
fn replot_of_an_empty_directory_says_what_is_missing_and_how_to_make_it() {
    let dir = tempfile::tempdir().unwrap();
    fs::create_dir(dir.path().join("e")).unwrap();
    let o = run_in(dir.path(), &["dem", "phases", "--replot", "--out", "e"]);
    let err = stderr(&o);
    assert!(!o.status.success());
    assert!(
        err.contains("cannot read e/phases.csv: no such file"),
        "{err}"
    );
    assert!(err.contains("`attrition dem phases --out e`"), "{err}");
    assert!(!err.contains("serialise"), "{err}");
}

#[test]
fn heavy_beam_damping_in_a_compression_test_is_stable_and_changes_no_modulus() {
    // `--beam-damping 5` used to blow the test up within 50 steps (and blame `record_every`).
    // The step now covers the damping: the stable step of a damped oscillator is
    // (2/ω)(√(1+ζ²) − ζ), so ζ = 5 runs at (√26 − 5)/(√1.01 − 0.1) of the default (ζ = 0.1)
    // step, and the quasi-static test gives the same modulus.
    let dir = tempfile::tempdir().unwrap();
    let mut e = Vec::new();
    let mut dt = Vec::new();
    for (out, damping) in [("c5", "5"), ("c01", "0.1")] {
        let o = run_in(
            dir.path(),
            &[
                "dem",
                "compress",
                "--lattice",
                "5,5,10",
                "--beam-damping",
                damping,
                "--strain-rate",
                "400",
                "--threads",
                "1",
                "--out",
                out,
            ],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let text = std::fs::read_to_string(dir.path().join(out).join("compress_summary.json"));
        let v: serde_json::Value = serde_json::from_str(&text.unwrap()).unwrap();
        e.push(v["youngs_modulus_gpa"].as_f64().unwrap());
        dt.push(v["dt"].as_f64().unwrap());
    }
    let expected = (26f64.sqrt() - 5.0) / (1.01f64.sqrt() - 0.1);
    assert!((dt[0] / dt[1] - expected).abs() < 1e-12, "{dt:?}");
    assert!((e[0] / e[1] - 1.0).abs() < 1e-2, "{e:?}");
}

#[test]
fn a_negative_seed_and_too_many_threads_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    for args in [
        &["dem", "pack", "--seed", "-1", "--out", "o"][..],
        &["dem", "compress", "--seed", "-1", "--out", "o"],
    ] {
        assert_refused(
            dir.path(),
            args,
            &["'-1'", "--seed", "never negative"],
            Some(&out),
        );
    }
    assert_refused(
        dir.path(),
        &["dem", "pack", "--seed", "x", "--out", "o"],
        &["'x'", "--seed", "integer from 0"],
        Some(&out),
    );
    for args in [
        &[
            "dem",
            "pack",
            "--particles",
            "300",
            "--threads",
            "100000",
            "--out",
            "o",
        ][..],
        &[
            "dem",
            "compress",
            "--lattice",
            "5,5,10",
            "--threads",
            "100000",
            "--out",
            "o",
        ],
    ] {
        assert_refused(
            dir.path(),
            args,
            &["--threads = 100000", "at most", "cores available"],
            Some(&out),
        );
    }
    assert!(!out.exists());
}

/// `attrition run` checks its DEM flags before the flows run (issue 24: `--full` silently
/// ignored `--particles`; a bad DEM flag was refused only after the flows' minutes of work):
/// each refusal names the flag and leaves no `--out` behind.
#[test]
fn run_refuses_its_dem_flags_up_front() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    for (args, needles) in [
        (
            &["run", "--full", "--particles", "300", "--out", "o"][..],
            &["--particles", "--full"][..],
        ),
        (
            &["run", "--full", "--impacts", "5", "--out", "o"],
            &["--impacts"],
        ),
        (
            &["run", "--particles", "2", "--out", "o"],
            &["--particles", "2"],
        ),
        // `--sequences` is the count's name; the old `--samples` still reaches the same check.
        (
            &["run", "--sequences", "0", "--out", "o"],
            &["--sequences", "0"],
        ),
        (
            &["run", "--samples", "0", "--out", "o"],
            &["--sequences", "0"],
        ),
        (&["run", "--v0", "30,-1", "--out", "o"], &["--v0 = -1"]),
    ] {
        assert_refused(dir.path(), args, needles, Some(&out));
        // Refused at once, before the flows (which take seconds) run.
        assert!(!out.join("csf").exists(), "{args:?} ran the flows first");
    }
}

/// Speeds equal to 7 significant digits would share one task file (issue 24: one speed's
/// results lost, the other's written twice): refused by name, in `dem sweep` and `dem phases`.
#[test]
fn speeds_sharing_a_task_file_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    assert_refused(
        dir.path(),
        &[
            "dem",
            "sweep",
            "--particles",
            "20",
            "--v0",
            "30,30.0000001",
            "--out",
            "o",
        ],
        &["--v0", "30 and 30.0000001"],
        Some(&out),
    );
    assert_refused(
        dir.path(),
        &[
            "dem",
            "phases",
            "--particles",
            "20",
            "--v0-min",
            "30",
            "--v0-max",
            "30.000001",
            "--velocities",
            "5",
            "--out",
            "o",
        ],
        &["--v0-min/--v0-max/--velocities"],
        None,
    );
}

/// A directory that holds another command's study is refused before anything is written
/// (issue 24: `compare --dem D --out D`, `dem sequence --out SWEEP_DIR`, `dem impact --out
/// PHASES_DIR` overwrote the study's params.toml, so it could no longer be resumed or merged).
#[test]
fn another_commands_study_directory_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (marker, args, names) in [
        (
            "phases.csv",
            &[
                "dem",
                "impact",
                "--particles",
                "20",
                "--v0",
                "10",
                "--out",
                "st",
            ][..],
            "`dem phases`",
        ),
        (
            "sweep_summary.json",
            &[
                "dem",
                "sequence",
                "--particles",
                "20",
                "--v0",
                "10",
                "--impacts",
                "1",
                "--out",
                "st",
            ],
            "`dem sweep`",
        ),
        (
            "sweep_summary.json",
            &["compare", "--dem", "st", "--out", "st"],
            "`dem sweep`",
        ),
        (
            "tasks/x.json",
            &[
                "dem",
                "impact",
                "--particles",
                "20",
                "--v0",
                "10",
                "--out",
                "st",
            ],
            "tasks/",
        ),
    ] {
        let st = d.join("st");
        let _ = std::fs::remove_dir_all(&st);
        std::fs::create_dir_all(st.join("tasks")).unwrap();
        if !marker.starts_with("tasks") {
            std::fs::remove_dir(st.join("tasks")).unwrap();
        }
        std::fs::write(st.join(marker), "keep").unwrap();
        std::fs::write(st.join("params.toml"), "keep").unwrap();
        assert_refused(d, args, &["--out", names], None);
        assert_eq!(
            std::fs::read_to_string(st.join("params.toml")).unwrap(),
            "keep"
        );
    }
}

/// Sizes that would exhaust memory are bounded up front and refused by name (issue 24:
/// `--velocities 1e9`, `--samples 1e9`, `--bootstrap 1e8` aborted in the allocator, leaving a
/// stale lock).
#[test]
fn absurd_sizes_are_refused_up_front() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = d.join("o");
    for (args, needle) in [
        (
            &[
                "dem",
                "phases",
                "--particles",
                "20",
                "--velocities",
                "1000000000",
                "--out",
                "o",
            ][..],
            "--velocities",
        ),
        (
            &[
                "dem",
                "phases",
                "--particles",
                "20",
                "--samples",
                "1000000000",
                "--out",
                "o",
            ],
            "--orientations",
        ),
        (
            &[
                "dem",
                "sweep",
                "--particles",
                "20",
                "--v0-min",
                "10",
                "--v0-max",
                "20",
                "--velocities",
                "1000000000",
                "--out",
                "o",
            ],
            "--velocities",
        ),
        (
            &[
                "dem",
                "sweep",
                "--particles",
                "20",
                "--v0",
                "10",
                "--samples",
                "1000000000",
                "--out",
                "o",
            ],
            "--sequences",
        ),
        (&["analyze", "o", "--bootstrap", "100000000"], "--bootstrap"),
    ] {
        assert_refused(d, args, &[needle], Some(&out));
        assert!(
            !out.join(".attrition.lock").exists(),
            "{args:?} left a lock"
        );
    }
}

#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    // `attrition figures --list | head -0`: the reader is gone before the first line. The
    // program must end as a Unix tool does (SIGPIPE), not panic in `println!` with a
    // backtrace on stderr.
    // The reader is closed before the program starts, so the first write always meets a
    // closed pipe (closing it after the spawn raced the program: under load it could write
    // its whole list into the pipe's buffer first and exit 0, about one run in four).
    use std::process::{Command, Stdio};
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = Command::new(util::bin())
        .args(["figures", "--list"])
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        // SIGPIPE (13) ended it.
        assert_eq!(o.status.signal(), Some(13), "{:?}: {err}", o.status);
    }
}
