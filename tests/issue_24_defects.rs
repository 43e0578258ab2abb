//! Issue 24, defects of the hostile-input campaign: each bad input is refused before any work,
//! with a message naming the flag or field, the value and what is allowed.
//!
//! * defect 8: a sweep directory that lost its `params.toml` resumed under another `--seed`
//!   would mix sequences of two seeds: the task files' own seeds are checked;
//! * defect 10: `analyze --phases` with the phase diagram of another sample (another body
//!   size, other DEM parameters) would put a foreign `v_f` beside the sweep's `v_c`;
//! * weak: negative numbers reach the flag's own check (not clap's "unexpected argument"), a
//!   damaged task file says to delete it, `figures --only ""` names no figure (not "all"),
//!   `figures --out FILE` says it is a file, `--v0 60,30` is the sweep of `--v0 30,60`.

mod util;

use std::path::{Path, PathBuf};
use util::{assert_refused, ok, run_in, stderr};

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn tiny_sweep(d: &Path, seed: &str) -> std::process::Output {
    run_in(
        d,
        &[
            "dem",
            "sweep",
            "--particles",
            "20",
            "--v0",
            "30",
            "--sequences",
            "2",
            "--impacts",
            "1",
            "--seed",
            seed,
            "--out",
            "sw",
        ],
    )
}

#[test]
fn defect_8_a_sweep_without_params_toml_refuses_another_seed() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    ok(tiny_sweep(d, "3"));
    let csv = std::fs::read(d.join("sw/sequences.csv")).unwrap();
    std::fs::remove_file(d.join("sw/params.toml")).unwrap();
    let o = tiny_sweep(d, "4");
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("invalid --seed = 4") && e.contains("another master seed"),
        "{e}"
    );
    assert!(e.contains("v0_3.000000e1_s000.json"), "{e}");
    // The seed that made the tasks resumes them: the same sequences, byte for byte.
    ok(tiny_sweep(d, "3"));
    assert_eq!(std::fs::read(d.join("sw/sequences.csv")).unwrap(), csv);
}

#[test]
fn weak_a_damaged_task_file_says_to_delete_it() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    ok(tiny_sweep(d, "3"));
    std::fs::write(d.join("sw/tasks/v0_3.000000e1_s001.json"), "{ not json").unwrap();
    let o = tiny_sweep(d, "3");
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("v0_3.000000e1_s001.json") && e.contains("damaged task file"),
        "{e}"
    );
    assert!(e.contains("delete it and rerun"), "{e}");
}

#[test]
fn weak_analyze_partial_on_a_running_sweep_says_to_give_out() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    ok(tiny_sweep(d, "3"));
    // The sweep "still running": its directory locked by a live process (this one).
    let _running = attrition::io::OutLock::acquire(&d.join("sw")).unwrap();
    let o = run_in(d, &["analyze", "sw", "--partial"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("analyze --partial") && e.contains("give --out DIR"),
        "{e}"
    );
    // With --out the lock is not in the way (whatever the two short sequences allow).
    let e = stderr(&run_in(d, &["analyze", "sw", "--partial", "--out", "o"]));
    assert!(!e.contains("give --out DIR"), "{e}");
}

#[test]
fn defect_10_analyze_refuses_the_phase_diagram_of_another_sample() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let sweep = repo("validation/dem/sequences/n2000/run");
    let phases = repo("validation/dem/phases/defaults/n2000_pack1/run");
    let sweep_s = sweep.to_str().unwrap();
    // Another body size.
    let mut s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(phases.join("phases_summary.json")).unwrap())
            .unwrap();
    s["particles"] = 1000.into();
    std::fs::create_dir(d.join("small")).unwrap();
    std::fs::write(d.join("small/phases_summary.json"), s.to_string()).unwrap();
    assert_refused(
        d,
        &[
            "analyze",
            sweep_s,
            "--phases",
            "small/phases_summary.json",
            "--out",
            "o",
        ],
        &[
            "--phases",
            "small/phases_summary.json",
            "particles: 1000 there, 2000 in the sweep",
        ],
        Some(&d.join("o")),
    );
    // The same body, other DEM parameters (its params.toml beside it).
    std::fs::create_dir(d.join("stiff")).unwrap();
    std::fs::copy(
        phases.join("phases_summary.json"),
        d.join("stiff/phases_summary.json"),
    )
    .unwrap();
    let p = std::fs::read_to_string(phases.join("params.toml")).unwrap();
    let stiff = p.replacen("modulus = 3000000000.0", "modulus = 6000000000.0", 1);
    assert_ne!(p, stiff);
    std::fs::write(d.join("stiff/params.toml"), stiff).unwrap();
    assert_refused(
        d,
        &[
            "analyze",
            sweep_s,
            "--phases",
            "stiff/phases_summary.json",
            "--out",
            "o",
        ],
        &["--phases", "dem.material.modulus", "6000000000"],
        Some(&d.join("o")),
    );
    // The sweep's own phase diagram is accepted and gives v_c / v_f.
    let ph = phases.join("phases_summary.json");
    ok(run_in(
        d,
        &[
            "analyze",
            sweep_s,
            "--phases",
            ph.to_str().unwrap(),
            "--bootstrap",
            "2",
            "--out",
            "o",
        ],
    ));
    let j: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("o/scaling.json")).unwrap()).unwrap();
    assert!(j.to_string().contains("v_f"), "{j}");
    // Single impacts do not use [dem.sequence] (the residue between impacts): a phase diagram
    // that differs from the sweep only there is the same body's.
    std::fs::create_dir(d.join("healed")).unwrap();
    std::fs::copy(
        phases.join("phases_summary.json"),
        d.join("healed/phases_summary.json"),
    )
    .unwrap();
    assert!(!p.contains("[dem.sequence]"), "{p}");
    std::fs::write(
        d.join("healed/params.toml"),
        format!("{p}\n[dem.sequence]\nresidue = \"healed\"\n"),
    )
    .unwrap();
    ok(run_in(
        d,
        &[
            "analyze",
            sweep_s,
            "--phases",
            "healed/phases_summary.json",
            "--bootstrap",
            "2",
            "--out",
            "o2",
        ],
    ));
}

#[test]
fn weak_negative_numbers_reach_the_flags_own_check() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    for (args, needles) in [
        (
            &["analyze", "sw", "--seed", "-1", "--out", "o"][..],
            &["--seed", "-1"][..],
        ),
        (
            &[
                "compare",
                "--dem",
                "sw",
                "--grid-step",
                "-0.01",
                "--out",
                "o",
            ][..],
            &["--grid-step", "-0.01", "[1e-4, 0.1]"][..],
        ),
        (
            &["compare", "--dem", "sw", "--window", "-0.5", "--out", "o"][..],
            &["--window", "-0.5"][..],
        ),
        (
            &["analyze", "sw", "--bootstrap", "-3", "--out", "o"][..],
            &["--bootstrap", "-3"][..],
        ),
    ] {
        assert_refused(d, args, needles, Some(&d.join("o")));
        let e = stderr(&run_in(d, args));
        assert!(!e.contains("unexpected argument"), "{args:?}: {e}");
    }
}

#[test]
fn weak_figures_refuses_an_empty_only_and_a_file_as_out() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let root = env!("CARGO_MANIFEST_DIR");
    for only in ["", ","] {
        assert_refused(
            d,
            &["figures", "--root", root, "--only", only, "--out", "o"],
            &["--only", "names no figure", "--list"],
            Some(&d.join("o")),
        );
    }
    std::fs::write(d.join("file.png"), "x").unwrap();
    assert_refused(
        d,
        &[
            "figures", "--root", root, "--only", "csf_", "--out", "file.png",
        ],
        &["--out", "file.png", "is a file"],
        None,
    );
    assert_eq!(std::fs::read(d.join("file.png")).unwrap(), b"x");
}

#[test]
fn weak_the_order_of_a_speed_list_does_not_change_the_sweep() {
    // A task's seed derives from its index: the list runs in ascending order, so `--v0
    // 250,120` is the sweep of `--v0 120,250`, byte for byte.
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let sweep = |list: &str, out: &str| {
        ok(run_in(
            d,
            &[
                "dem",
                "sweep",
                "--particles",
                "20",
                "--v0",
                list,
                "--sequences",
                "2",
                "--impacts",
                "2",
                "--out",
                out,
            ],
        ));
        std::fs::read(d.join(out).join("sequences.csv")).unwrap()
    };
    let a = sweep("250,120", "a");
    assert_eq!(a, sweep("120,250", "b"));
    // Not vacuous: the impacts break the body, so the orientations (the seeds) matter.
    let text = String::from_utf8(a).unwrap();
    let col = text
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "m_r")
        .unwrap();
    assert!(
        text.lines()
            .skip(1)
            .any(|l| l.split(',').nth(col).unwrap().parse::<f64>().unwrap() < 0.99),
        "no impact broke the body: {text}"
    );
}

#[test]
fn weak_a_sequence_length_that_would_never_finish_is_refused_up_front() {
    // `--impacts 9223372036854775807` used to start a sweep that could not end, its progress
    // total overflowing; the length is bounded (the paper's is 400).
    let t = tempfile::tempdir().unwrap();
    for cmd in [
        &["dem", "sweep", "--v0", "30"][..],
        &["dem", "sequence", "--v0", "30"],
    ] {
        for n in ["9223372036854775807", "1000001"] {
            let mut args = cmd.to_vec();
            args.extend(["--particles", "20", "--impacts", n, "--out", "o"]);
            assert_refused(t.path(), &args, &["--impacts", n, "1 to 1,000,000"], None);
        }
    }
}

/// The rows of `sequences.csv` are checked as read (`an_csv_nan`, `an_csv_truncated_rows`): a
/// damaged file is refused by its row and column, not by a column of the output it would
/// have made (`m_r_asymptotic[0].fit_rms of row 0 is NaN`), and a file cut short is not
/// analysed as if its sequences had ended.
#[test]
fn weak_a_damaged_sequences_csv_is_refused_by_its_row_and_column() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let o = run_in(
        d,
        &[
            "dem",
            "sweep",
            "--particles",
            "20",
            "--v0",
            "30,60",
            "--sequences",
            "2",
            "--impacts",
            "3",
            "--seed",
            "1",
            "--out",
            "sw",
        ],
    );
    let _ = ok(o);
    let text = std::fs::read_to_string(d.join("sw/sequences.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 4 * 4, "{text}");
    let damaged = |name: &str, body: Vec<String>| {
        let dir = d.join(name);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::copy(d.join("sw/params.toml"), dir.join("params.toml")).unwrap();
        std::fs::write(dir.join("sequences.csv"), body.join("\n") + "\n").unwrap();
        name.to_string()
    };
    // m_r of row 3 (the second impact of the first sequence) is NaN.
    let mut nan: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    let mut f: Vec<&str> = lines[3].split(',').collect();
    f[3] = "NaN";
    nan[3] = f.join(",");
    let n = damaged("nan", nan);
    assert_refused(
        d,
        &["analyze", &n, "--out", "o1"],
        &[
            "sequences.csv",
            "row 3",
            "m_r = NaN",
            "must be finite",
            "rerun the `dem sweep`",
        ],
        Some(&d.join("o1")),
    );
    // Cut after the second impact of the last sequence.
    let cut: Vec<String> = lines[..lines.len() - 1]
        .iter()
        .map(|l| l.to_string())
        .collect();
    let c = damaged("cut", cut);
    assert_refused(
        d,
        &["analyze", &c, "--out", "o2"],
        &["ends at impact 2", "made 3 impacts", "cut short"],
        Some(&d.join("o2")),
    );
    // A row lost in the middle of a sequence.
    let mut gap: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    gap.remove(2);
    let g = damaged("gap", gap);
    assert_refused(
        d,
        &["analyze", &g, "--out", "o3"],
        &["row 2", "impact 2", "follows impact 0", "without a gap"],
        Some(&d.join("o3")),
    );
    // The untouched file is analysed.
    let _ = ok(run_in(d, &["analyze", "sw", "--out", "o4"]));
}
