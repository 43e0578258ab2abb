//! Regression of `μ*` through the comparator (`attrition compare`, DESIGN.md §5): the DEM's
//! from the committed 2,000-particle sweep (validation/dem/sequences, 64 sequences × 400
//! impacts) against its validated values and errors, the GCF's intact-surface lifetime
//! (Hamilton: every face pair vanishes at a finite μ) against validation/gcf, and a small live
//! sequence through the same pipeline.
//!
//! Where a model's `μ*` is not the paper's 0.34 these tests assert what the model gives (the
//! paper claims both models agree at 0.34; validation/dem/sequences/RESULTS.md says where they
//! do not).

mod util;

use util::{run_in, stderr};

/// `μ*` of the pooled abrasion sequences of the committed sweep (compare defaults: grid 0.01,
/// window [0, 0.5] with its end moved by ± 0.1, 200 bootstrap resamplings, seed 1), and errors.
const DEM_INTACT: (f64, f64) = (0.760, 0.015);
const DEM_BILINEAR: (f64, f64) = (0.406, 0.018);
/// The GCF's intact surface vanishes with its `c` faces (validation/gcf/RESULTS.md).
const GCF_INTACT: (f64, f64) = (0.504, 0.004);

fn summary(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("compare_summary.json")).unwrap())
        .unwrap()
}

fn value(s: &serde_json::Value, model: &str, how: &str) -> (f64, f64) {
    let m = &s["mu_star"][model][how];
    (
        m["value"].as_f64().unwrap_or(f64::NAN),
        m["err"].as_f64().unwrap_or(f64::NAN),
    )
}

#[test]
fn the_committed_sweep_gives_the_validated_mu_star_and_the_gcf_its_lifetime() {
    let dir = tempfile::tempdir().unwrap();
    let sweep =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("validation/dem/sequences/n2000/run");
    let o = run_in(
        dir.path(),
        &["compare", "--dem", sweep.to_str().unwrap(), "--out", "c"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&dir.path().join("c"));
    let (v, e) = value(&s, "dem", "intact");
    assert!(
        (v - DEM_INTACT.0).abs() <= DEM_INTACT.1 && e <= 2.0 * DEM_INTACT.1,
        "DEM intact μ* {v} ± {e}"
    );
    let (v, e) = value(&s, "dem", "bilinear");
    assert!(
        (v - DEM_BILINEAR.0).abs() <= DEM_BILINEAR.1 && e <= 2.0 * DEM_BILINEAR.1,
        "DEM bilinear μ* {v} ± {e}"
    );
    // Neither is the paper's 0.34 by more than its own error: the DEM's shape changes later.
    assert!(DEM_INTACT.0 - 0.34 > 10.0 * DEM_INTACT.1);
    // Hamilton's finite lifetime of the flat faces in the GCF (default scene run by compare).
    let (v, _) = value(&s, "gcf", "intact");
    assert!(
        (v - GCF_INTACT.0).abs() <= GCF_INTACT.1 + 0.002,
        "GCF intact μ* {v}"
    );
    let gcf: Vec<[f64; 4]> = csv::Reader::from_path(dir.path().join("c/gcf/gcf.csv"))
        .unwrap()
        .deserialize::<std::collections::HashMap<String, f64>>()
        .map(|r| {
            let r = r.unwrap();
            [r["mu"], r["S_a"], r["S_b"], r["S_c"]]
        })
        .collect();
    // Each face pair (a, b, c) vanishes at a finite μ, at its converged value (RESULTS.md:
    // 0.313 ± 0.004, 0.393 ± 0.005, 0.504 ± 0.004; the default resolution is within 0.002).
    for (k, (mu_e, err)) in [(0.313, 0.004), (0.393, 0.005), (0.504, 0.004)]
        .into_iter()
        .enumerate()
    {
        let gone = gcf.iter().find(|r| r[k + 1] <= 0.0).map(|r| r[0]);
        assert!(
            gone.is_some_and(|m| (m - mu_e).abs() <= err + 0.002),
            "face pair {k} vanishes at μ = {gone:?}, validated {mu_e} ± {err}"
        );
    }
    // And in the DEM: S/S0 reaches zero in the pooled abrasion sequences at the validated μ
    // (asserted above); the speeds are the abrasion phase's (mean m_r ≥ 0.1 after 400 impacts).
    let abr: Vec<f64> = s["abrasion_speeds"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|v| v.as_f64())
        .collect();
    assert_eq!(abr.len(), 3, "abrasion speeds {abr:?}");
    assert!((abr[2] - 28.98).abs() < 0.01, "abrasion speeds {abr:?}");
}

#[test]
fn a_small_live_sweep_runs_through_the_same_pipeline() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = run_in(
        d,
        &[
            "dem",
            "sweep",
            "--particles",
            "300",
            "--v0",
            "30,70",
            "--samples",
            "3",
            "--impacts",
            "80",
            "--seed",
            "5",
            "--out",
            "sw",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run_in(
        d,
        &["compare", "--dem", "sw", "--bootstrap", "20", "--out", "c"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&d.join("c"));
    // The small body wears through its outer layer within 80 impacts at 70 m/s (late: a 300-particle body is mostly outer layer).
    let speeds = s["mu_star_dem_speeds"].as_object().unwrap();
    let m = speeds["v0=70.00"]["intact"]["value"].as_f64();
    assert!(
        m.is_some_and(|m| m > 0.5 && m < 1.0),
        "{}",
        speeds["v0=70.00"]
    );
    let text = std::fs::read_to_string(d.join("c/compare.csv")).unwrap();
    assert!(text.lines().any(|l| l.starts_with("dem,v0=70.00,")));
}
