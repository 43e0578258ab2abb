//! The comparison is a library call (issue 24 item 3): [`attrition::compare::compare`] on the
//! committed inputs of `validation/compare/n2000` (the default flows and the 2,000-particle
//! DEM sweep) writes `compare.csv`, `compare_summary.json` and `params.toml` byte for byte as
//! committed, without the command line; its parameters are one serde struct whose defaults
//! are the flags' and whose unknown fields are refused.

use attrition::compare::{compare, CompareParams, PAPER_MU_STAR};
use std::path::{Path, PathBuf};

#[test]
fn the_library_comparison_writes_the_committed_files() {
    let c = Path::new("validation/compare/n2000");
    let p = CompareParams {
        csf: Some(c.join("csf")),
        gcf: Some(c.join("gcf")),
        dem: PathBuf::from("validation/dem/sequences/n2000/run"),
        ..CompareParams::default()
    };
    p.validate().unwrap();
    let rows = p.read_sweep().unwrap();
    let (csf, _) = p.flow_dir("csf", Path::new("unused"));
    let (gcf, _) = p.flow_dir("gcf", Path::new("unused"));
    let cmp = compare(&p, &rows, &csf, &gcf).unwrap();
    assert_eq!(cmp.summary.paper_mu_star, PAPER_MU_STAR);
    let out = tempfile::tempdir().unwrap();
    cmp.write(out.path()).unwrap();
    for f in ["compare.csv", "compare_summary.json", "params.toml"] {
        let got = std::fs::read(out.path().join(f)).unwrap();
        let want = std::fs::read(c.join(f)).unwrap();
        assert!(got == want, "{f} differs from the committed one");
    }
    // The report names every model and the output directory.
    let text = cmp.report(out.path());
    for m in ["csf |", "gcf |", "dem |", "dem v0=17.37 |"] {
        assert!(text.contains(m), "{m} missing from\n{text}");
    }
}

#[test]
fn the_parameters_are_one_serde_struct_with_the_flags_defaults() {
    let d = CompareParams::default();
    assert_eq!(
        (d.grid_step, d.window, d.onset_threshold),
        (0.01, 0.5, 0.01)
    );
    assert_eq!(d.intact_levels, vec![0.0, 0.01, 0.05]);
    assert_eq!(
        attrition::compare::list_text(&d.fit_powers),
        "0.5,0.75,1,1.25,1.5,2,2.5,3"
    );
    let p: CompareParams = toml::from_str("dem = \"x\"\ngrid_step = 0.02\n").unwrap();
    assert_eq!((p.grid_step, p.window), (0.02, 0.5));
    let e = toml::from_str::<CompareParams>("grid_stp = 0.02\n").unwrap_err();
    assert!(e.to_string().contains("grid_stp"), "{e}");
    // Validation names the flag, the value and what is allowed.
    let e = CompareParams {
        grid_step: 0.5,
        ..d.clone()
    }
    .validate()
    .unwrap_err();
    assert_eq!((e.field.as_str(), e.value.as_str()), ("--grid-step", "0.5"));
    assert!(e.allowed.contains("[1e-4, 0.1]"), "{e}");
    let e = CompareParams {
        intact_levels: vec![0.0, 0.0],
        ..d.clone()
    }
    .validate()
    .unwrap_err();
    assert!(
        e.field == "--intact-levels" && e.allowed.contains("twice"),
        "{e}"
    );
    let e = d.validate().unwrap_err();
    assert!(
        e.field == "--dem" && e.allowed.contains("sequences.csv"),
        "{e}"
    );
}
