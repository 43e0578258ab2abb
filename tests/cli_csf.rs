//! `attrition csf` and `attrition run` write the four contracted files with the contracted
//! columns and keys, and `--help` documents every flag.

mod util;

use std::fs;

#[test]
fn csf_writes_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let o = util::run_in(
        dir.path(),
        &["csf", "--vertices", "60", "--dt-max", "2e-4", "--out", "o"],
    );
    assert!(o.status.success(), "{}", util::stderr(&o));
    let out = dir.path().join("o");
    let csv = fs::read_to_string(out.join("csf.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "t,mu,area,perimeter,R,b_over_a,flat_fraction"
    );
    assert!(csv.lines().count() > 100);
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("csf_summary.json")).unwrap()).unwrap();
    for key in [
        "area_rate",
        "mu_star_bilinear",
        "scheme",
        "resolution",
        "vertices",
    ] {
        assert!(s.get(key).is_some(), "summary lacks {key}: {s}");
    }
    assert_eq!(s["scheme"], "bgn");
    assert_eq!(s["resolution"], 60);
    let rate = s["area_rate"].as_f64().unwrap();
    assert!((rate + 2.0 * std::f64::consts::PI).abs() < 0.02, "{rate}");
    let params: toml::Table = fs::read_to_string(out.join("params.toml"))
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(params["params"]["vertices"].as_integer(), Some(60));
    assert_eq!(params["shape"]["kind"].as_str(), Some("rect"));
    let png = fs::read(out.join("csf.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert_eq!(fs::read_dir(&out).unwrap().count(), 4);
}

#[test]
fn polygon_file_with_and_without_header() {
    let dir = tempfile::tempdir().unwrap();
    let body = "0,0\n2,0\n2,1\n1,1\n1,2\n0,2\n";
    fs::write(dir.path().join("h.csv"), format!("x,y\n{body}")).unwrap();
    fs::write(dir.path().join("n.csv"), format!("# an L shape\n{body}\n")).unwrap();
    for f in ["h.csv", "n.csv"] {
        let o = util::run_in(
            dir.path(),
            &[
                "csf",
                "--polygon",
                f,
                "--vertices",
                "60",
                "--dt-max",
                "2e-4",
                "--out",
                &format!("o_{f}"),
            ],
        );
        assert!(o.status.success(), "{f}: {}", util::stderr(&o));
        let s =
            fs::read_to_string(dir.path().join(format!("o_{f}")).join("csf_summary.json")).unwrap();
        assert!(s.contains("\"area0\": 3.0"), "{s}");
    }
}

#[test]
fn run_writes_the_default_scene() {
    // The flows at their defaults; the DEM study shrunk to seconds (its default size is a
    // 5 min study, not a test). With --threads: every command `run` calls configures the
    // same pool (issue 24: it failed after all its work, "already been initialized").
    let dir = tempfile::tempdir().unwrap();
    let o = util::run_in(
        dir.path(),
        &[
            "run",
            "--particles",
            "150",
            "--samples",
            "2",
            "--impacts",
            "8",
            "--v0",
            "40,70",
            "--threads",
            "1",
        ],
    );
    assert!(o.status.success(), "{}", util::stderr(&o));
    for f in ["csf.csv", "csf_summary.json", "csf.png", "params.toml"] {
        assert!(dir.path().join("out/csf").join(f).is_file(), "missing {f}");
    }
    for f in [
        "gcf/gcf.csv",
        "dem/sequences.csv",
        "dem/scaling.json",
        "compare/compare.csv",
        "compare/compare.png",
        "summary.md",
    ] {
        assert!(dir.path().join("out").join(f).is_file(), "missing {f}");
    }
    let md = fs::read_to_string(dir.path().join("out/summary.md")).unwrap();
    assert!(md.contains("| gcf | 0.50"), "{md}");
    assert!(md.contains("0.34"), "{md}");
    // μ* at the levels and by the onset beside the old two (issue 23), the GCF's S/S0 = 0.05
    // at 0.331 and its b/a onset at 0.364.
    assert!(
        md.contains("S/S0 = 0.05") && md.contains("b/a onset"),
        "{md}"
    );
    assert!(md.contains("0.331 ±") && md.contains("0.364 ±"), "{md}");
    assert!(
        md.contains("by the definition of the intact surface"),
        "{md}"
    );
    // The body's own phase diagram (a quick one: not the committed default body) and the
    // phase of each given speed (issue 22 item 7).
    assert!(dir.path().join("out/phases/phases_summary.json").is_file());
    assert!(
        md.contains("a quick phase diagram of this body") && md.contains("The speeds run (given)"),
        "{md}"
    );
    assert!(md.contains("70.00 m/s") && md.contains("above v_c"), "{md}");
}

#[test]
fn run_chooses_its_speeds_in_the_abrasion_phase_or_refuses() {
    // A 150-particle body breaks its first beam (v_a ≈ 0.46 v_f) above the default model's
    // v_c = 0.21 v_f: it has no abrasion phase, so `run` without --v0 refuses before any
    // sequence runs and names the flag that overrides.
    let dir = tempfile::tempdir().unwrap();
    let o = util::run_in(
        dir.path(),
        &[
            "run",
            "--particles",
            "150",
            "--samples",
            "2",
            "--impacts",
            "8",
            "--threads",
            "1",
        ],
    );
    let err = util::stderr(&o);
    assert!(!o.status.success(), "{err}");
    assert!(
        err.contains("no abrasion phase") && err.contains("--v0") && err.contains("v_a ="),
        "{err}"
    );
    assert!(!dir.path().join("out/dem").exists());
}

#[test]
fn help_explains_every_flag() {
    let dir = tempfile::tempdir().unwrap();
    let o = util::run_in(dir.path(), &["csf", "--help"]);
    let h = util::stdout(&o);
    for flag in [
        "--rect",
        "--ngon",
        "--radius",
        "--polygon",
        "--scheme",
        "--vertices",
        "--mu-max",
        "--t-max",
        "--delta",
        "--dt ",
        "--dt-min",
        "--dt-ratio",
        "--dt-max",
        "--explicit-cfl",
        "--sample-dmu",
        "--out",
    ] {
        assert!(h.contains(flag), "--help lacks {flag}:\n{h}");
    }
    for word in [
        "[default: 0.95]",
        "[default: 0.001]",
        "[length]",
        "[length²]",
        "h²/2",
    ] {
        assert!(h.contains(word), "--help lacks {word}:\n{h}");
    }
}

/// The flow has no randomness and no threads: the same flags give a byte-identical CSV.
#[test]
fn same_input_gives_identical_csv() {
    let dir = tempfile::tempdir().unwrap();
    for out in ["a", "b"] {
        let o = util::run_in(
            dir.path(),
            &["csf", "--ngon", "7", "--vertices", "70", "--out", out],
        );
        assert!(o.status.success(), "{}", util::stderr(&o));
    }
    let a = fs::read(dir.path().join("a/csf.csv")).unwrap();
    let b = fs::read(dir.path().join("b/csf.csv")).unwrap();
    assert_eq!(a, b);
}
