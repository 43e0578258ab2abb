//! `attrition gcf` reports only results that exist (issue 11 item 3): a face extinction lies
//! within the run. The default mesh run stops at μ = 0.100; its a faces are gone (S_a = 0 in
//! gcf.csv) at μ = 0.0985, while the power-law fit of their area extrapolates to 0.1238: the
//! observed zero crossing is reported, not the fit beyond the end of the run.

mod util;

use serde_json::Value;
use std::fs;
use util::{run_in, stderr};

#[test]
fn mesh_face_extinction_is_the_observed_crossing_within_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(dir.path(), &["gcf", "--scheme", "mesh", "--out", "o"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("o/gcf_summary.json")).unwrap())
            .unwrap();
    let mu_final = s["mu_final"].as_f64().unwrap();
    let a = s["face_extinction_mu"]["a"].as_f64().unwrap();
    assert!(a <= mu_final, "a = {a} after the run ended at {mu_final}");
    assert_eq!(s["face_extinction_methods"]["a"], "observed zero crossing");
    // It is the first row of gcf.csv with S_a = 0.
    let csv = fs::read_to_string(dir.path().join("o/gcf.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (mu_col, sa_col) = (
        head.iter().position(|&c| c == "mu").unwrap(),
        head.iter().position(|&c| c == "S_a").unwrap(),
    );
    let first_zero = lines
        .map(|l| {
            l.split(',')
                .map(|x| x.parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        })
        .find(|r| r[sa_col] == 0.0)
        .map(|r| r[mu_col])
        .unwrap();
    assert_eq!(a, first_zero);
    assert!((a - 0.0985).abs() < 5e-4, "{a}");
    let t = s["face_extinction_t"]["a"].as_f64().unwrap();
    assert!(t > 0.0 && s["face_extinction_exponent"]["a"].is_null());
    // The b and c faces do not vanish within the run: null, with the reason.
    for pair in ["b", "c"] {
        assert!(s["face_extinction_mu"][pair].is_null(), "{pair}: {s}");
        let why = s["not_reported"][format!("face_extinction_mu.{pair}")]
            .as_str()
            .unwrap();
        assert!(why.contains("within the run"), "{why}");
    }
    assert!(s["mu_star_intact"].is_null());
}
