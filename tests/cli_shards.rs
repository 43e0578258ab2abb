//! Sharded sweeps without a scheduler (the Slurm run is `validation/cluster/run.sh`): the
//! shards of `dem sweep` and `dem phases` merged with `--shard merge` give files byte-identical
//! to one unsharded run; a merge with a missing or unfinished shard fails naming its index and
//! the missing tasks; shards made with another seed, sample or parameters are refused, naming
//! the key that differs.

mod util;

use std::path::Path;
use util::{ok, run_in, stderr, SMALL_PHASES};

const SWEEP: [&str; 12] = [
    "dem",
    "sweep",
    "--particles",
    "150",
    "--v0",
    "30,90",
    "--samples",
    "3",
    "--impacts",
    "4",
    "--threads",
    "1",
];

fn sweep(dir: &Path, out: &str, seed: &str, extra: &[&str]) -> std::process::Output {
    let mut args: Vec<&str> = SWEEP.to_vec();
    args.extend_from_slice(&["--seed", seed, "--out", out]);
    args.extend_from_slice(extra);
    run_in(dir, &args)
}

fn refused(o: std::process::Output, needles: &[&str]) -> String {
    let e = stderr(&o);
    assert!(!o.status.success(), "expected a refusal, got success: {e}");
    for n in needles {
        assert!(e.contains(n), "the message does not name '{n}': {e}");
    }
    e
}

fn same(d: &Path, a: &str, b: &str, files: &[&str]) {
    for f in files {
        let x = std::fs::read(d.join(a).join(f)).unwrap();
        let y = std::fs::read(d.join(b).join(f)).unwrap();
        assert!(x == y, "{a}/{f} and {b}/{f} differ");
    }
}

#[test]
fn sweep_shards_merge_byte_identical_and_a_missing_shard_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(sweep(d, "ref", "4", &[]));
    ok(sweep(d, "sh", "4", &["--shard", "0/3"]));
    ok(sweep(d, "sh", "4", &["--shard", "2/3"]));
    // Shard 1/3 never ran: the merge names it, its tasks, and writes nothing merged.
    let e = refused(
        sweep(d, "sh", "4", &["--shard", "merge"]),
        &[
            "missing 2 of 6 sequences",
            "owned by shards 1/3 (of --shard i/3)",
            "shard 1/3 never ran",
            "--array=1",
            "v0_3.000000e1_s001",
            "v0_9.000000e1_s001",
        ],
    );
    assert!(!e.contains("0/3") && !e.contains("2/3"), "{e}");
    assert!(!d.join("sh/sequences.csv").exists());
    // A shard killed half-way (its record still says running, one task written).
    ok(sweep(d, "sh", "4", &["--shard", "1/3"]));
    std::fs::remove_file(d.join("sh/tasks/v0_9.000000e1_s001.json")).unwrap();
    let rec = d.join("sh/shards/1_of_3.toml");
    let text = std::fs::read_to_string(&rec).unwrap();
    assert!(text.contains("state = \"finished\""), "{text}");
    std::fs::write(
        &rec,
        text.replace("state = \"finished\"", "state = \"running\""),
    )
    .unwrap();
    refused(
        sweep(d, "sh", "4", &["--shard", "merge"]),
        &[
            "missing 1 of 6 sequences",
            "shards 1/3",
            "shard 1/3 started its sequences tasks and did not finish",
            "v0_9.000000e1_s001",
        ],
    );
    // Resubmit that shard: it runs only the lost sequence (4 impacts; the last shard to end
    // finds every task there and writes the merged files too); the merge is byte-identical.
    let o = ok(sweep(d, "sh", "4", &["--shard", "1/3"]));
    assert!(
        util::stdout(&o).contains("6 sequences, 24 impacts (4 run now"),
        "{}",
        util::stdout(&o)
    );
    ok(sweep(d, "sh", "4", &["--shard", "merge"]));
    same(
        d,
        "ref",
        "sh",
        &["sequences.csv", "sequences.png", "params.toml"],
    );
    assert_eq!(std::fs::read_dir(d.join("sh/tasks")).unwrap().count(), 6);
}

#[test]
fn a_merge_refuses_shards_of_another_seed_sample_or_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Into the same directory: the second shard is refused at once (params.toml).
    ok(sweep(d, "x", "4", &["--shard", "0/2"]));
    refused(
        sweep(d, "x", "5", &["--shard", "1/2"]),
        &["invalid --out x", "seed: was 4, now 5"],
    );
    // Shards run apart and copied together: the merge names the shard and the key.
    let cases: &[(&str, &[&str], &str)] = &[
        ("5", &[], "seed: was 5, now 4"),
        ("4", &["--pack-seed", "2"], "sample_fingerprint"),
        // A shard run with a larger step cap than the merge's: a lowered cap is a difference
        // (a raised one is not: every finished task met the criterion below the old cap).
        ("4", &["--max-steps", "999999"], "impact.max_steps"),
    ];
    for (k, (seed, extra, needle)) in cases.iter().enumerate() {
        let y = format!("y{k}");
        let mut args = vec!["--shard", "1/2"];
        args.extend_from_slice(extra);
        ok(sweep(d, &y, seed, &args));
        let merged = format!("m{k}");
        copy_dir(&d.join("x"), &d.join(&merged));
        for sub in ["tasks", "shards"] {
            for e in std::fs::read_dir(d.join(&y).join(sub)).unwrap() {
                let e = e.unwrap();
                std::fs::copy(e.path(), d.join(&merged).join(sub).join(e.file_name())).unwrap();
            }
        }
        refused(
            sweep(d, &merged, "4", &["--shard", "merge"]),
            &["shard 1/2", "1_of_2.toml", "other parameters", needle],
        );
        assert!(!d.join(&merged).join("sequences.csv").exists());
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &to.join(e.file_name()));
        } else {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

fn phases(dir: &Path, out: &str, extra: &[&str]) -> std::process::Output {
    let mut args: Vec<&str> = SMALL_PHASES.to_vec();
    args.extend_from_slice(&["--threads", "1", "--out", out]);
    args.extend_from_slice(extra);
    run_in(dir, &args)
}

#[test]
fn phases_shards_merge_byte_identical_after_two_passes() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(phases(d, "ref", &[]));
    ok(phases(d, "sh", &["--shard", "0/2"]));
    refused(
        phases(d, "sh", &["--shard", "merge"]),
        &[
            "missing 4 of 8 grid impacts",
            "owned by shards 1/2 (of --shard i/2)",
            "shard 1/2 never ran",
        ],
    );
    // Shard 1/2 completes the grid and bisects its orientation; 0/2 ended before that.
    ok(phases(d, "sh", &["--shard", "1/2"]));
    refused(
        phases(d, "sh", &["--shard", "merge"]),
        &[
            "the grid is complete",
            "missing 1 of 2 onset bisections",
            "shards 0/2",
            "finished its grid tasks while the grid was incomplete",
            "onset_s000",
        ],
    );
    // The second pass of the array bisects what is left; the merge is byte-identical.
    ok(phases(d, "sh", &["--shard", "0/2"]));
    ok(phases(d, "sh", &["--shard", "1/2"]));
    ok(phases(d, "sh", &["--shard", "merge"]));
    same(
        d,
        "ref",
        "sh",
        &[
            "phases.csv",
            "fragment_histogram.csv",
            "phases.png",
            "params.toml",
        ],
    );
    // A shard of other parameters is refused by name, in the same directory too.
    refused(
        phases(d, "sh", &["--shard", "1/2", "--max-steps", "99999"]),
        &["invalid --out sh", "impact.max_steps"],
    );
}
