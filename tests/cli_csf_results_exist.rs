//! `attrition csf` reports only results that exist (issue 11 items 2 and 3): no bilinear μ*
//! for a curve whose b/a has no plateau followed by a rise (a square: b/a ≡ 1 to round-off; a
//! regular hexagon: b/a rises from the start), no area rate for a run too short to measure one,
//! and no fixed step longer than the curve's lifetime A0/(2π). The default rectangle keeps its
//! μ* = 0.1298.

mod util;

use serde_json::Value;
use std::fs;
use util::{assert_refused, run_in, stderr, stdout};

/// Runs `csf args… --out o` and returns (stdout, csf_summary.json).
fn csf(args: &[&str]) -> (String, Value) {
    let dir = tempfile::tempdir().unwrap();
    let mut a = vec!["csf", "--out", "o"];
    a.extend_from_slice(args);
    let o = run_in(dir.path(), &a);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    let js = fs::read_to_string(dir.path().join("o/csf_summary.json")).unwrap();
    (stdout(&o), serde_json::from_str(&js).unwrap())
}

fn assert_no_mu_star(args: &[&str], reason: &str) {
    let (out, s) = csf(args);
    assert!(s["mu_star_bilinear"].is_null(), "{args:?}: {s}");
    assert!(s["bilinear"].is_null(), "{args:?}: {s}");
    let why = s["not_reported"]["mu_star_bilinear"].as_str().unwrap();
    assert!(why.contains(reason), "{args:?}: {why}");
    assert!(out.contains("mu*_bilinear = n/a"), "{out}");
    assert!(out.contains("n/a mu_star_bilinear: "), "{out}");
}

#[test]
fn a_square_has_no_bilinear_mu_star() {
    // Was 0.927 (--rect 1,1): a fit to round-off.
    assert_no_mu_star(&["--rect", "1,1"], "never rises above its initial value");
    // The same square as a file, in either orientation (was 0.936 and 0.909).
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in [
        ("ccw.csv", "0,0\n1,0\n1,1\n0,1\n"),
        ("cw.csv", "0,0\n0,1\n1,1\n1,0\n"),
    ] {
        let f = dir.path().join(name);
        fs::write(&f, text).unwrap();
        assert_no_mu_star(
            &["--polygon", f.to_str().unwrap()],
            "never rises above its initial value",
        );
    }
}

#[test]
fn a_regular_hexagon_has_no_bilinear_mu_star() {
    // Was 0.0000: b/a rises from the start, the break sits at the window's edge.
    assert_no_mu_star(&["--ngon", "6"], "no initial plateau");
}

#[test]
fn the_default_rectangle_keeps_its_mu_star() {
    let (out, s) = csf(&[]);
    let m = s["mu_star_bilinear"].as_f64().unwrap();
    assert!((m - 0.1298).abs() < 5e-5, "{m}");
    assert!(out.contains("mu*_bilinear = 0.1298"), "{out}");
    assert_eq!(s["not_reported"], serde_json::json!({}));
    assert!(s["area_rate"].as_f64().is_some());
}

#[test]
fn a_run_too_short_to_measure_reports_no_area_rate() {
    // Was dA/dt = +10626 (rel. error 1.69e3).
    let (out, s) = csf(&["--t-max", "1e-12"]);
    assert!(s["area_rate"].is_null(), "{s}");
    assert!(s["area_rate_rel_error"].is_null(), "{s}");
    let why = s["not_reported"]["area_rate"].as_str().unwrap();
    assert!(
        why.contains("too little to measure a rate") && why.contains("1e-3"),
        "{why}"
    );
    assert!(out.contains("dA/dt = n/a"), "{out}");
    // Just above the threshold (μ = 2π t/A0 = 1.1e-3) the rate is measured.
    let (_, s) = csf(&["--t-max", "3e-4"]);
    let rate = s["area_rate"].as_f64().unwrap();
    assert!((rate + 2.0 * std::f64::consts::PI).abs() < 0.1 * 2.0 * std::f64::consts::PI);
}

#[test]
fn a_fixed_step_longer_than_the_lifetime_is_refused() {
    // The 1.4 × 1.2 rectangle lives A0/(2π) = 1.68/(2π) = 0.267380.
    for scheme in ["bgn", "crystalline"] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("o");
        assert_refused(
            dir.path(),
            &["csf", "--scheme", scheme, "--dt", "1", "--out", "o"],
            &["--dt", "= 1", "lifetime A0/(2π) = 0.267380", "shorter"],
            Some(&out),
        );
        assert!(!out.exists());
    }
    // Just below the lifetime a step is accepted (the run then fails or ends, but not on --dt).
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(dir.path(), &["csf", "--dt", "0.1", "--out", "o"]);
    assert!(!stderr(&o).contains("lifetime"), "{}", stderr(&o));
}

#[test]
fn help_documents_what_is_not_reported() {
    let dir = tempfile::tempdir().unwrap();
    let h = stdout(&run_in(dir.path(), &["csf", "--help"]));
    for word in ["not_reported", "mu = 1e-3", "plateau", "lifetime A0/(2π)"] {
        assert!(h.contains(word), "csf --help lacks {word}:\n{h}");
    }
    let h = stdout(&run_in(dir.path(), &["gcf", "--help"]));
    for word in ["not_reported", "within the run", "observed zero crossing"] {
        assert!(h.contains(word), "gcf --help lacks {word}:\n{h}");
    }
}
