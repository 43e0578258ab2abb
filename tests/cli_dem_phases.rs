//! `attrition dem phases`: same master seed ⇒ byte-identical phases.csv with 1 and 2 threads;
//! resume after losing a task loses nothing; the summary has v_a, v_f and their ratio; bad
//! grids are refused by name with nothing written.

mod util;

use util::{assert_refused, run_in, stderr, SMALL_PHASES};

fn phases(dir: &std::path::Path, out: &str, threads: &str) {
    let mut args: Vec<&str> = SMALL_PHASES.to_vec();
    args.extend_from_slice(&["--threads", threads, "--out", out]);
    let o = run_in(dir, &args);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn same_seed_same_csv_any_thread_count_and_resume() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    phases(d, "a", "1");
    phases(d, "b", "2");
    let a = std::fs::read(d.join("a/phases.csv")).unwrap();
    let b = std::fs::read(d.join("b/phases.csv")).unwrap();
    assert_eq!(a, b, "phases.csv differs between 1 and 2 threads");
    let text = String::from_utf8(a.clone()).unwrap();
    assert!(text.starts_with("v0,sample,m_1st,m_2nd,n_fragments,broken_beams,steps\n"));
    assert_eq!(text.lines().count(), 1 + 4 * 2);
    let cost = |dir: &str| -> (f64, f64, u64) {
        let v: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(d.join(dir).join("phases_summary.json")).unwrap(),
        )
        .unwrap();
        (
            v["wall_seconds"].as_f64().unwrap(),
            v["impact_seconds_total"].as_f64().unwrap(),
            v["tasks_untimed"].as_u64().unwrap(),
        )
    };
    let (_, total_before, untimed) = cost("b");
    assert_eq!(untimed, 0, "every task file records its wall time");
    assert!(total_before > 0.0);
    // Lose one task and the outputs, rerun: same bytes.
    let tasks: Vec<_> = std::fs::read_dir(d.join("b/tasks"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_str().unwrap().contains("v0_"))
        .collect();
    std::fs::remove_file(&tasks[3]).unwrap();
    std::fs::remove_file(d.join("b/phases.csv")).unwrap();
    phases(d, "b", "2");
    assert_eq!(std::fs::read(d.join("b/phases.csv")).unwrap(), a);
    // The resumed summary keeps the cost of the tasks it did not rerun (issue 24: it used to
    // report only the invocation's own time, near zero for a resumed study): the total is
    // the first total with one task's time replaced by its rerun's.
    let (wall_now, total_after, untimed) = cost("b");
    assert_eq!(untimed, 0);
    assert!(
        total_after > 0.5 * total_before && total_after < 2.0 * total_before,
        "resumed total {total_after} s against {total_before} s before"
    );
    assert!(
        total_after > wall_now,
        "{total_after} <= this invocation's {wall_now}"
    );
    // One packing twice (the same directory, or two runs of the same sample) is not two
    // packings: `dem pool` refuses it (issue 24: the error shrank by √2).
    for runs in ["a,a", "a,./a", "a,b"] {
        assert_refused(
            d,
            &["dem", "pool", "--runs", runs, "--out", "pooled"],
            &["--runs", "same packing"],
            None,
        );
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("a/phases_summary.json")).unwrap())
            .unwrap();
    for k in ["v_a", "v_f", "va_over_vf"] {
        assert!(s[k]["value"].is_f64() && s[k]["err"].is_f64(), "{k}: {s}");
    }
    assert!(d.join("a/phases.png").exists());
    // A different grid into the same directory is refused.
    let out = d.join("a");
    let o = run_in(
        d,
        &[
            "dem",
            "phases",
            "--particles",
            "150",
            "--v0-min",
            "3",
            "--v0-max",
            "100",
            "--velocities",
            "4",
            "--samples",
            "2",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert!(!o.status.success() && stderr(&o).contains("--out"));
}

#[test]
fn bad_grids_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = d.join("o");
    let o = out.to_str().unwrap();
    let base = ["dem", "phases", "--particles", "50", "--out", o];
    let cases: &[(&[&str], &[&str])] = &[
        (&["--v0-min", "0"], &["--v0-min", "0"]),
        (&["--v0-min", "-1"], &["--v0-min", "-1"]),
        (&["--v0-min", "10", "--v0-max", "5"], &["--v0-max", "5"]),
        (&["--v0-min", "10", "--v0-max", "10"], &["--v0-max", "10"]),
        (&["--samples", "0"], &["--orientations", "0"]),
        (&["--velocities", "0"], &["--velocities", "0"]),
        (&["--velocities", "1"], &["--velocities", "1"]),
        (&["--shard", "2/2"], &["--shard", "2/2"]),
    ];
    for (extra, needles) in cases {
        let mut args: Vec<&str> = base.to_vec();
        args.extend_from_slice(extra);
        assert_refused(d, &args, needles, Some(&out));
    }
}
