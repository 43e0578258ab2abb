//! Regression of `μ*` through the comparator (`attrition compare`, docs/analysis.md §4): the DEM's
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

/// `μ*` of the pooled abrasion sequences of the committed sweep of the model before issue 22
/// (`validation/dem/sequences/n2000`, `stock.toml`; compare defaults: grid 0.01,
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
fn the_committed_sweep_gives_the_validated_mu_star_and_the_gcf_its_lifetime_old_model() {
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

/// `μ*` (A) at the levels and `μ*` (B) by the onset on the committed sweep (compare defaults:
/// levels 0, 0.01, 0.05, onset threshold 0.01): (value, tolerance) as measured
/// (validation/compare/RESULTS.md §4).
const GCF_LEVELS: [(&str, f64, f64); 3] = [
    ("0", 0.505, 0.004),
    ("0.01", 0.435, 0.004),
    ("0.05", 0.331, 0.004),
];
const DEM_LEVELS: [(&str, f64, f64); 3] = [
    ("0", 0.760, 0.015),
    ("0.01", 0.706, 0.013),
    ("0.05", 0.586, 0.010),
];
const GCF_ONSET: (f64, f64) = (0.364, 0.004);
const DEM_ONSET: (f64, f64) = (0.441, 0.015);

#[test]
fn mu_star_at_levels_and_by_the_onset_keep_the_old_keys() {
    let dir = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sweep = root.join("validation/dem/sequences/n2000/run");
    let gcf = root.join("validation/compare/n2000/gcf");
    let o = run_in(
        dir.path(),
        &[
            "compare",
            "--dem",
            sweep.to_str().unwrap(),
            "--gcf",
            gcf.to_str().unwrap(),
            "--out",
            "c",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&dir.path().join("c"));
    for (model, levels) in [("gcf", GCF_LEVELS), ("dem", DEM_LEVELS)] {
        let m = &s["mu_star"][model];
        // The old keys stay, and level 0 is the old μ* (A).
        assert!(m["intact"].is_object() && m["bilinear"].is_object(), "{m}");
        assert_eq!(m["intact_levels"]["0"]["value"], m["intact"]["value"]);
        for (key, v, tol) in levels {
            let x = m["intact_levels"][key]["value"].as_f64().unwrap();
            let e = m["intact_levels"][key]["err"].as_f64().unwrap();
            assert!(
                (x - v).abs() <= tol && e <= tol,
                "{model} S/S0 = {key} at {x} ± {e}"
            );
        }
    }
    // The CSF has every level too (its flat fraction falls to each).
    for key in ["0", "0.01", "0.05"] {
        assert!(s["mu_star"]["csf"]["intact_levels"][key]["value"].is_f64());
    }
    for (model, (v, tol)) in [("gcf", GCF_ONSET), ("dem", DEM_ONSET)] {
        let x = s["mu_star"][model]["onset"]["value"].as_f64().unwrap();
        assert!((x - v).abs() <= tol, "{model} onset {x}");
    }
    // What the issue saw: read where S/S0 has practically vanished (0.05), the GCF is at the
    // paper's 0.34 (within 0.01) and the DEM is not (by more than 20 of its errors).
    let g05 = s["mu_star"]["gcf"]["intact_levels"]["0.05"]["value"]
        .as_f64()
        .unwrap();
    assert!((g05 - 0.34).abs() < 0.01, "{g05}");
    let d05 = &s["mu_star"]["dem"]["intact_levels"]["0.05"];
    assert!(d05["value"].as_f64().unwrap() - 0.34 > 20.0 * d05["err"].as_f64().unwrap());
    assert_eq!(s["onset_threshold"].as_f64(), Some(0.01));
    // Bad levels and thresholds are refused by name, value and what is allowed.
    for (flag, value, allowed) in [
        ("--intact-levels", "0,1.5", "[0, 1)"),
        ("--intact-levels", "0,x", "not a number"),
        ("--intact-levels", "0.05,0.05", "twice"),
        ("--onset-threshold", "0", "(0, 0.5)"),
        ("--onset-threshold", "NaN", "(0, 0.5)"),
    ] {
        let o = run_in(
            dir.path(),
            &[
                "compare",
                "--dem",
                sweep.to_str().unwrap(),
                flag,
                value,
                "--out",
                "bad",
            ],
        );
        let e = stderr(&o);
        assert!(!o.status.success(), "{flag} {value} accepted");
        assert!(
            e.contains(flag) && e.contains(allowed),
            "{flag} {value}: {e}"
        );
    }
}

#[test]
fn a_small_live_sweep_runs_through_the_same_pipeline() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // The model before issue 22 (validation/dem/variants/stock.toml), whose small body wears
    // through its outer layer at 70 m/s: with the default `offset` rule and healed residue a
    // 300-particle body hardly abrades at 30 m/s (m_r 0.995 after 80 impacts) and is cleaved
    // rather than worn at 90 m/s (m_r 0.26, its outer layer never lost), so no intact μ* on
    // this budget (measured, seed 5).
    let stock =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("validation/dem/variants/stock.toml");
    let o = run_in(
        d,
        &[
            "dem",
            "sweep",
            "--params",
            stock.to_str().unwrap(),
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

#[test]
fn the_fit_writes_its_contract_and_refuses_bad_families() {
    // A coarse family (two powers, 100 base normals: seconds) through `compare --fit` on the
    // committed sweep: fit.json with family, p {value, err}, chi2_per_dof and a residual per
    // descriptor, and compare_fit.png. (What the fit finds at the defaults is in
    // validation/compare/RESULTS.md §5.)
    let dir = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sweep = root.join("validation/dem/sequences/n2000/run");
    let gcf = root.join("validation/compare/n2000/gcf");
    let csf = root.join("validation/compare/n2000/csf");
    let base = [
        "compare",
        "--dem",
        sweep.to_str().unwrap(),
        "--gcf",
        gcf.to_str().unwrap(),
        "--csf",
        csf.to_str().unwrap(),
        "--bootstrap",
        "20",
    ];
    let mut args: Vec<&str> = base.to_vec();
    args.extend([
        "--fit",
        "--fit-powers",
        "0.75,1.5",
        "--fit-normals",
        "100",
        "--out",
        "f",
    ]);
    let o = run_in(dir.path(), &args);
    assert!(o.status.success(), "{}", stderr(&o));
    let f: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("f/fit.json")).unwrap())
            .unwrap();
    assert_eq!(f["family"], "gcf_power");
    // P is a measurement `{value, err}` inside the range, or `{value: null, reason}` where
    // the data do not determine it (at an end of the range, issue 34); the χ² minimum the
    // figure draws is recorded either way.
    let best = f["best_on_range"].as_f64().unwrap();
    assert!((0.75..=1.5).contains(&best), "{f}");
    match f["p"]["value"].as_f64() {
        Some(p) => {
            assert!((0.75..=1.5).contains(&p), "{f}");
            assert!(f["p"]["err"].as_f64().unwrap() > 0.0, "{f}");
        }
        None => assert!(f["p"]["reason"].is_string(), "{f}"),
    }
    assert!(f["chi2_per_dof"].as_f64().unwrap() > 0.0);
    for q in ["c_over_a", "b_over_a", "R", "S_over_S0"] {
        assert!(f["residual"][q]["rms"].as_f64().is_some(), "{q}: {f}");
    }
    assert!(f["bloore"].as_str().unwrap().contains("not fitted"));
    assert!(dir.path().join("f/compare_fit.png").is_file());
    for (flag, value, allowed) in [
        ("--fit-powers", "1", "at least two"),
        ("--fit-powers", "1,0.5", "increase"),
        ("--fit-powers", "0.5,9", "outside"),
        ("--fit-floor", "-1", "[0, 0.1]"),
    ] {
        let mut args: Vec<&str> = base.to_vec();
        args.extend(["--fit", flag, value, "--out", "bad"]);
        let o = run_in(dir.path(), &args);
        let e = stderr(&o);
        assert!(!o.status.success(), "{flag} {value} accepted");
        assert!(
            e.contains(flag) && e.contains(allowed),
            "{flag} {value}: {e}"
        );
    }
}

/// `μ*` (B) on the default model's 2,000-particle study (issue 22:
/// validation/dem/sequences/n2000_offset_healed, 8 speeds × 8 sequences × 400 impacts;
/// validation/dem/variants/RESULTS.md): at 0.36 v_f, the fastest speed whose residue keeps a
/// body, as measured (value, tolerance = its error).
const DEFAULT_DEM_BILINEAR_62: (f64, f64) = (0.386, 0.024);

#[test]
fn the_default_models_abrasion_phase_keeps_its_shape_and_its_fastest_abrading_speed_gives_mu_star()
{
    let dir = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sweep = root.join("validation/dem/sequences/n2000_offset_healed/run");
    let flows = root.join("validation/compare/n2000");
    let o = run_in(
        dir.path(),
        &[
            "compare",
            "--dem",
            sweep.to_str().unwrap(),
            "--csf",
            flows.join("csf").to_str().unwrap(),
            "--gcf",
            flows.join("gcf").to_str().unwrap(),
            "--out",
            "c",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&dir.path().join("c"));
    // The finite residue: the pooled abrasion sequences never reach the bilinear window, and
    // the comparator says so instead of fitting a break.
    let dem = &s["mu_star"]["dem"];
    assert!(dem["bilinear"].is_null(), "{dem}");
    assert!(
        dem["bilinear_none"]
            .as_str()
            .is_some_and(|w| w.contains("short of the window end")),
        "{dem}"
    );
    let b = &s["mu_star_dem_speeds"]["v0=62.45"]["bilinear"];
    let (v, e) = (b["value"].as_f64().unwrap(), b["err"].as_f64().unwrap());
    assert!(
        (v - DEFAULT_DEM_BILINEAR_62.0).abs() <= DEFAULT_DEM_BILINEAR_62.1
            && e <= 2.0 * DEFAULT_DEM_BILINEAR_62.1,
        "μ* (B) at 62.45 m/s: {v} ± {e}"
    );
    // Inside issue 22's target band [0.28, 0.40] and the paper's 0.34 within 2 errors.
    assert!(
        (0.28..=0.40).contains(&v) && (v - 0.34).abs() <= 2.0 * e,
        "{v} ± {e}"
    );
    // μ* (A) of the pooled abrasion sequences, as committed in
    // validation/compare/n2000_offset_healed/compare_summary.json (README): S/S0 = 0 and 0.05.
    for (level, (want, tol)) in [("0", DEFAULT_DEM_INTACT), ("0.05", DEFAULT_DEM_INTACT_05)] {
        let m = &dem["intact_levels"][level];
        let (v, e) = (m["value"].as_f64().unwrap(), m["err"].as_f64().unwrap());
        assert!(
            (v - want).abs() <= tol && e <= 2.0 * tol,
            "μ* (A) at S/S0 = {level}: {v} ± {e}"
        );
    }
}

/// `μ*` (A) of the default model's pooled 2,000-particle abrasion sequences (value, tolerance =
/// its error): S/S0 = 0 and S/S0 = 0.05 (validation/compare/RESULTS.md §6).
const DEFAULT_DEM_INTACT: (f64, f64) = (0.836, 0.025);
const DEFAULT_DEM_INTACT_05: (f64, f64) = (0.693, 0.013);

/// The default model at 12,000 particles (validation/dem/sequences/n12000_offset_healed, 3
/// speeds × 2 sequences × 400 impacts; validation/compare/RESULTS.md §7): μ* (A) 0.846 ± 0.013
/// and the b/a onset 0.492 ± 0.006 at 48.4 m/s, and no bilinear break on the pooled sequences.
const DEFAULT_N12000_INTACT: (f64, f64) = (0.846, 0.013);
const DEFAULT_N12000_ONSET_48: (f64, f64) = (0.492, 0.006);

#[test]
fn the_default_model_at_12000_particles_gives_its_committed_mu_star() {
    let dir = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sweep = root.join("validation/dem/sequences/n12000_offset_healed/run");
    let flows = root.join("validation/compare/n2000");
    let o = run_in(
        dir.path(),
        &[
            "compare",
            "--dem",
            sweep.to_str().unwrap(),
            "--csf",
            flows.join("csf").to_str().unwrap(),
            "--gcf",
            flows.join("gcf").to_str().unwrap(),
            "--out",
            "c",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&dir.path().join("c"));
    let dem = &s["mu_star"]["dem"];
    assert!(dem["bilinear"].is_null(), "{dem}");
    // Since issue 32 item 3 the three speeds give no v_c (a fit of three parameters to three
    // points), so the pooled abrasion speeds are those that kept a tenth of the body: 22.4 and
    // 29.0 m/s, whose residues keep their intact surface (μ ≤ 0.35). μ* (A) 0.846 ± 0.013 is
    // 48.4 m/s's alone (it had been pooled in by that v_c).
    assert_eq!(
        s["abrasion_speeds"].as_array().map(Vec::len),
        Some(2),
        "{s}"
    );
    assert!(dem["intact"].is_null(), "{dem}");
    assert!(
        dem["intact_none"]
            .as_str()
            .is_some_and(|r| r.contains("no sequence lost all of its intact surface")),
        "{dem}"
    );
    let fast = s["mu_star_dem_speeds"]
        .as_object()
        .unwrap()
        .iter()
        .find(|(k, _)| k.starts_with("v0=48.3"))
        .map(|(_, m)| m.clone())
        .unwrap_or_else(|| panic!("no 48.4 m/s speed: {}", s["mu_star_dem_speeds"]));
    let (v, e) = (
        fast["intact"]["value"].as_f64().unwrap(),
        fast["intact"]["err"].as_f64().unwrap(),
    );
    assert!(
        (v - DEFAULT_N12000_INTACT.0).abs() <= DEFAULT_N12000_INTACT.1
            && e <= 2.0 * DEFAULT_N12000_INTACT.1,
        "μ* (A) at 48.4 m/s {v} ± {e}"
    );
    let speed = &fast["onset"];
    let (v, e) = (
        speed["value"].as_f64().unwrap(),
        speed["err"].as_f64().unwrap(),
    );
    assert!(
        (v - DEFAULT_N12000_ONSET_48.0).abs() <= DEFAULT_N12000_ONSET_48.1
            && e <= 2.0 * DEFAULT_N12000_ONSET_48.1,
        "b/a onset at 48.4 m/s: {v} ± {e}"
    );
    // Later than the paper's 0.34 and the GCF's onset, by more than its error.
    assert!(v - attrition::paper::MU_STAR > 10.0 * e, "{v} ± {e}");
}
