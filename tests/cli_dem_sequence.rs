//! `attrition dem sequence` and `dem sweep`: the files and their columns; the same master seed
//! gives a byte-identical sequences.csv on 1 and 2 threads, after losing tasks and resuming,
//! and from two shards merged; bad input is refused by name.

mod util;

use std::path::Path;
use util::{assert_refused, ok, run_in, stderr, stdout};

const COLUMNS: &str =
    "v0,sample,impact,m_r,mu,c_over_a,b_over_a,R,S_over_S0,n_fragments,broken_beams,";

fn sweep(dir: &Path, out: &str, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "dem",
        "sweep",
        "--particles",
        "150",
        "--v0",
        "30,90",
        "--samples",
        "2",
        "--impacts",
        "6",
        "--seed",
        "4",
        "--out",
        out,
    ];
    args.extend_from_slice(extra);
    run_in(dir, &args)
}

#[test]
fn same_seed_same_sequences_any_threads_resume_and_shards() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(sweep(d, "a", &["--threads", "1"]));
    ok(sweep(d, "b", &["--threads", "2"]));
    let a = std::fs::read(d.join("a/sequences.csv")).unwrap();
    assert_eq!(
        a,
        std::fs::read(d.join("b/sequences.csv")).unwrap(),
        "1 vs 2 threads"
    );
    let text = String::from_utf8(a.clone()).unwrap();
    assert!(
        text.starts_with(COLUMNS),
        "{}",
        text.lines().next().unwrap()
    );
    // 2 speeds x 2 sequences, each impact 0 plus up to 6 impacts.
    let rows = text.lines().count() - 1;
    assert!(rows > 4 && rows <= 4 * 7, "{rows}");
    for f in [
        "timing.csv",
        "sweep_summary.json",
        "sequences.png",
        "params.toml",
    ] {
        assert!(d.join("a").join(f).exists(), "{f}");
    }
    // Lose two sequences (as a kill would) and resume: the same bytes.
    let mut tasks: Vec<_> = std::fs::read_dir(d.join("b/tasks"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    tasks.sort();
    std::fs::remove_file(&tasks[0]).unwrap();
    std::fs::remove_file(&tasks[3]).unwrap();
    std::fs::remove_file(d.join("b/sequences.csv")).unwrap();
    ok(sweep(d, "b", &["--threads", "2"]));
    assert_eq!(
        std::fs::read(d.join("b/sequences.csv")).unwrap(),
        a,
        "after resume"
    );
    // Two shards, then a rerun without --shard merges.
    let o = ok(sweep(d, "c", &["--shard", "0/2"]));
    assert!(
        stdout(&o).contains("rerun without --shard"),
        "{}",
        stdout(&o)
    );
    assert!(!d.join("c/sequences.csv").exists());
    ok(sweep(d, "c", &["--shard", "1/2"]));
    ok(sweep(d, "c", &[]));
    assert_eq!(
        std::fs::read(d.join("c/sequences.csv")).unwrap(),
        a,
        "shards merged"
    );
}

#[test]
fn a_single_sequence_writes_its_files_and_residue_frames() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = ok(run_in(
        d,
        &[
            "dem",
            "sequence",
            "--particles",
            "150",
            "--v0",
            "40",
            "--impacts",
            "4",
            "--seed",
            "3",
            "--vtk",
            "--out",
            "s",
        ],
    ));
    assert!(
        stdout(&o).contains("impacts at v0 = 40.00 m/s"),
        "{}",
        stdout(&o)
    );
    let text = std::fs::read_to_string(d.join("s/sequence.csv")).unwrap();
    assert!(text.starts_with(COLUMNS));
    // The other readings of S/S0 are appended after the old columns, which keep their order.
    assert!(
        text.lines().next().unwrap().ends_with(
            ",particles,beams_intact,m_1st,steps,S_over_S0_undamaged,S_over_S0_first_layer"
        ),
        "{}",
        text.lines().next().unwrap()
    );
    assert_eq!(text.lines().count(), 1 + 5);
    for f in [
        "timing.csv",
        "sequence_summary.json",
        "sequence.png",
        "params.toml",
    ] {
        assert!(d.join("s").join(f).exists(), "{f}");
    }
    assert!(d.join("s/vtk/residue_0004.vtk").exists());
    assert!(d.join("s/vtk/residue_beams_0000.vtk").exists());
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("s/sequence_summary.json")).unwrap())
            .unwrap();
    assert_eq!(s["end"], "completed");
    assert_eq!(s["impacts"], 4);
}

#[test]
fn bad_input_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = d.join("o");
    let o = out.to_str().unwrap();
    let seq = ["dem", "sequence", "--particles", "50", "--out", o];
    assert_refused(
        d,
        &[&seq[..], &["--v0", "30", "--impacts", "0"]].concat(),
        &["--impacts", "0"],
        Some(&out),
    );
    assert_refused(
        d,
        &[&seq[..], &["--v0", "30", "--impacts", "-3"]].concat(),
        &["--impacts", "-3"],
        Some(&out),
    );
    assert_refused(
        d,
        &[&seq[..], &["--v0", "0"]].concat(),
        &["--v0", "0"],
        Some(&out),
    );
    let sw = ["dem", "sweep", "--particles", "50", "--out", o];
    let cases: &[(&[&str], &[&str])] = &[
        (&["--v0", ","], &["--v0", "at least one speed"]),
        (&["--v0", ""], &["--v0"]),
        (&["--v0", "20,x"], &["--v0", "x"]),
        (&["--v0", "20,-5"], &["--v0", "-5"]),
        (&["--v0", "20,20"], &["--v0", "at most once"]),
        (&["--impacts", "0"], &["--impacts", "0"]),
        (&["--samples", "0"], &["--sequences", "0"]),
        (&["--velocities", "1"], &["--velocities", "1"]),
        (&["--v0-min", "50", "--v0-max", "20"], &["--v0-max", "20"]),
        (&["--shard", "3/2"], &["--shard", "3/2"]),
    ];
    for (extra, needles) in cases {
        assert_refused(d, &[&sw[..], extra].concat(), needles, Some(&out));
    }
    // A sample file of another format version.
    ok(run_in(
        d,
        &["dem", "pack", "--particles", "60", "--out", "p"],
    ));
    let text = std::fs::read_to_string(d.join("p/sample.json")).unwrap();
    let v2 = text.replacen("\"format_version\":1", "\"format_version\":2", 1);
    assert_ne!(v2, text, "the sample file names its format version");
    std::fs::write(d.join("v2.json"), v2).unwrap();
    let o2 = run_in(
        d,
        &[
            "dem", "sequence", "--sample", "v2.json", "--v0", "30", "--out", "q",
        ],
    );
    assert!(
        !o2.status.success() && stderr(&o2).contains("format_version"),
        "{}",
        stderr(&o2)
    );
    // Resuming into a sweep of other parameters, or of another sample, names what differs.
    let base = [
        "dem",
        "sweep",
        "--v0",
        "30",
        "--samples",
        "1",
        "--impacts",
        "1",
        "--out",
        "r",
    ];
    ok(run_in(d, &[&base[..], &["--particles", "60"]].concat()));
    let e = run_in(
        d,
        &[&base[..], &["--particles", "60", "--max-steps", "1000"]].concat(),
    );
    assert!(
        !e.status.success() && stderr(&e).contains("impact.max_steps"),
        "{}",
        stderr(&e)
    );
    let e = run_in(
        d,
        &[&base[..], &["--particles", "60", "--pack-seed", "2"]].concat(),
    );
    assert!(
        !e.status.success() && stderr(&e).contains("sample_fingerprint"),
        "{}",
        stderr(&e)
    );
}
