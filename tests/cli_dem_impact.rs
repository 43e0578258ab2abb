//! `attrition dem impact`: the files it writes and the inputs it refuses (field, value and
//! what is allowed named; nothing written).

mod util;

use util::{assert_refused, run_in, stderr};

#[test]
fn impact_writes_its_json_params_and_vtk_frames() {
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(
        dir.path(),
        &[
            "dem",
            "impact",
            "--particles",
            "120",
            "--v0",
            "30",
            "--seed",
            "2",
            "--out",
            "o",
            "--vtk",
            "--vtk-every",
            "100",
            "--threads",
            "1",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("o/impact.json")).unwrap();
    let j: serde_json::Value = serde_json::from_str(&text).unwrap();
    for k in [
        "v0",
        "m_1st",
        "m_2nd",
        "fragments",
        "n_fragments",
        "broken_beams",
        "energies",
        "steps",
        "step",
        "dt",
    ] {
        assert!(j.get(k).is_some(), "impact.json lacks {k}: {text}");
    }
    // The top-level `dt` of docs/contracts.md §2 is the step that ran, the same as the record's.
    assert_eq!(j["dt"], j["step"]["dt"], "{text}");
    for k in [
        "dt",
        "dt_critical",
        "limited_by",
        "v0",
        "dt_critical_contacts",
    ] {
        assert!(j["step"].get(k).is_some(), "step lacks {k}: {text}");
    }
    for k in [
        "initial_kinetic",
        "final_kinetic",
        "elastic_left",
        "broken_beams",
        "dissipated_damping",
        "dissipated_friction",
        "balance_error",
        "balance_error_relative",
    ] {
        assert!(j["energies"].get(k).is_some(), "energies lack {k}");
    }
    assert_eq!(j["v0"], 30.0);
    let sum: f64 = j["fragments"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .sum();
    assert!((sum - 1.0).abs() < 1e-12);
    let params = std::fs::read_to_string(dir.path().join("o/params.toml")).unwrap();
    assert!(
        params.contains("seed = 2") && params.contains("v0 = 30"),
        "{params}"
    );
    assert!(dir.path().join("o/vtk/particles_000000.vtk").exists());
    assert!(dir.path().join("o/vtk/beams_000100.vtk").exists());
}

#[test]
fn bad_impact_inputs_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = d.join("o");
    let o = out.to_str().unwrap();
    for (v0, shown) in [("0", "0"), ("-2", "-2"), ("nan", "NaN")] {
        assert_refused(
            d,
            &["dem", "impact", "--particles", "50", "--v0", v0, "--out", o],
            &["--v0", shown],
            Some(&out),
        );
    }
    assert_refused(
        d,
        &["dem", "impact", "--v0", "3", "--out", o],
        &["--sample", "--particles"],
        Some(&out),
    );
    assert_refused(
        d,
        &["dem", "impact", "--particles", "2", "--v0", "3", "--out", o],
        &["--particles", "2"],
        Some(&out),
    );
    // A sample file of another format version.
    let old = d.join("old.json");
    std::fs::write(
        &old,
        r#"{"format_version":7,"seed":1,"box_sides":[1,1,1],"density":3000,"positions":[],"radii":[],"beams":[],"outer":[]}"#,
    )
    .unwrap();
    assert_refused(
        d,
        &[
            "dem",
            "impact",
            "--sample",
            old.to_str().unwrap(),
            "--v0",
            "3",
            "--out",
            o,
        ],
        &["format_version", "7"],
        Some(&out),
    );
}
