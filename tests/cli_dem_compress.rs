//! `attrition dem compress`: the compression test runs on a small lattice and writes its
//! files; bad flags and parameter files are refused by name, leaving nothing behind.

mod util;

use util::{assert_refused, run_in, stderr};

#[test]
fn small_compression_test_writes_csv_json_png_and_params() {
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(
        dir.path(),
        &[
            "dem",
            "compress",
            "--out",
            "o",
            "--lattice",
            "5,5,10",
            "--strain-rate",
            "400",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "compress.csv",
        "compress_summary.json",
        "compress.png",
        "params.toml",
    ] {
        assert!(dir.path().join("o").join(f).exists(), "{f} missing");
    }
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("o/compress_summary.json")).unwrap(),
    )
    .unwrap();
    // The jittered lattice is deterministic: its E is pinned (6.886 GPa measured, issue 33) to
    // 1 %. Under today's `offset` rule the block does not fail within 5 % strain: the
    // strength is a lower bound, far above Table 1's 110 MPa (measured 348.5 MPa; the open
    // conflict of docs/dem.md §3).
    let e = s["youngs_modulus_gpa"].as_f64().unwrap();
    assert!((e / 6.886 - 1.0).abs() < 0.01, "E = {e} GPa");
    assert_eq!(
        s["paper_youngs_modulus_gpa"],
        attrition::paper::table1::YOUNGS_MODULUS / 1e9
    );
    assert_eq!(s["strength_is_lower_bound"], true, "{s}");
    let strength = s["strength_mpa"].as_f64().unwrap();
    assert!(strength > 300.0, "strength {strength} MPa");
    // Linear elasticity of the beam network: at a fixed geometry and beam Poisson ratio every
    // beam stiffness is proportional to the beam modulus E_b, so doubling E_b doubles the
    // sample's E and leaves its Poisson ratio unchanged (the Hertz contacts carry nothing at
    // these small strains); a Poisson ratio of a stable isotropic solid lies in (0, 0.5).
    let nu = s["poisson_ratio"].as_f64().unwrap();
    assert!(nu > 0.0 && nu < 0.5, "nu = {nu}");
    // Pinned as E is (measured 0.2191).
    assert!((nu - 0.219).abs() < 0.005, "nu = {nu}");
    std::fs::write(dir.path().join("stiff.toml"), "[beam]\nmodulus = 21.6e9\n").unwrap();
    let o = run_in(
        dir.path(),
        &[
            "dem",
            "compress",
            "--out",
            "o2",
            "--lattice",
            "5,5,10",
            "--strain-rate",
            "400",
            "--params",
            "stiff.toml",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s2: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("o2/compress_summary.json")).unwrap(),
    )
    .unwrap();
    let (e2, nu2) = (
        s2["youngs_modulus_gpa"].as_f64().unwrap(),
        s2["poisson_ratio"].as_f64().unwrap(),
    );
    assert!(
        (e2 / e - 2.0).abs() < 0.01,
        "E {e} -> {e2} GPa for twice E_b"
    );
    assert!((nu2 - nu).abs() < 0.005, "nu {nu} -> {nu2}");
}

#[test]
fn bad_flags_and_files_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    assert_refused(
        dir.path(),
        &["dem", "compress", "--out", o, "--strain-rate=0"],
        &["--strain-rate", "0"],
        Some(&out),
    );
    assert_refused(
        dir.path(),
        &["dem", "compress", "--out", o, "--lattice", "2,5,5"],
        &["--lattice", "2"],
        Some(&out),
    );
    std::fs::write(dir.path().join("p.toml"), "[beam]\nmodulus = -6e9\n").unwrap();
    assert_refused(
        dir.path(),
        &["dem", "compress", "--out", o, "--params", "p.toml"],
        &["beam.modulus", "-6000000000"],
        Some(&out),
    );
    std::fs::write(dir.path().join("q.toml"), "[beam]\nstiffness = 6e9\n").unwrap();
    assert_refused(
        dir.path(),
        &["dem", "compress", "--out", o, "--params", "q.toml"],
        &["stiffness"],
        Some(&out),
    );
    std::fs::write(dir.path().join("r.toml"), "[time]\ndt = 1e-6\n").unwrap();
    assert_refused(
        dir.path(),
        &["dem", "compress", "--out", o, "--params", "r.toml"],
        &["time.dt", "critical"],
        Some(&out),
    );
}

#[test]
fn a_sample_file_can_be_compressed_and_a_bad_one_is_refused() {
    use attrition::dem::solid::lattice::{lattice_sample, LatticeParams};
    let dir = tempfile::tempdir().unwrap();
    let s = lattice_sample(&LatticeParams::new(4, 4, 9, 2));
    std::fs::write(
        dir.path().join("s.json"),
        serde_json::to_string(&s).unwrap(),
    )
    .unwrap();
    let o = run_in(
        dir.path(),
        &[
            "dem",
            "compress",
            "--out",
            "o",
            "--sample",
            "s.json",
            "--strain-rate",
            "400",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = std::fs::read_to_string(dir.path().join("o/compress_summary.json")).unwrap();
    assert!(summary.contains("s.json"), "{summary}");
    let mut bad = s.clone();
    bad.radii[3] = -1.0;
    std::fs::write(
        dir.path().join("b.json"),
        serde_json::to_string(&bad).unwrap(),
    )
    .unwrap();
    let out = dir.path().join("ob");
    assert_refused(
        dir.path(),
        &[
            "dem",
            "compress",
            "--out",
            out.to_str().unwrap(),
            "--sample",
            "b.json",
        ],
        &["b.json", "radii[3]", "-1"],
        Some(&out),
    );
}

#[test]
fn preset_gives_the_starting_values_the_file_overrides_and_params_toml_records_both() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("p.toml"), "[beam]\nmodulus = 7e9\n").unwrap();
    let o = run_in(
        dir.path(),
        &[
            "dem",
            "compress",
            "--out",
            "o",
            "--lattice",
            "5,5,10",
            "--strain-rate",
            "400",
            "--preset",
            "table1-beams",
            "--params",
            "p.toml",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("o/params.toml")).unwrap();
    let v: toml::Table = toml::from_str(&text).unwrap();
    let dem = v["dem"].as_table().unwrap();
    assert_eq!(dem["preset"].as_str(), Some("table1-beams"), "{text}");
    let beam = dem["beam"].as_table().unwrap();
    assert_eq!(beam["radius_factor"].as_float(), Some(1.0), "{text}");
    assert_eq!(beam["modulus"].as_float(), Some(7e9), "{text}");
    // The written [dem] table is a complete parameter file: it resolves to itself.
    let dem_text = toml::to_string(dem).unwrap();
    let back = attrition::dem::params::DemParams::from_toml_str(&dem_text).unwrap();
    assert_eq!(back.beam.modulus, 7e9);
    assert_eq!(back.beam.radius_factor, 1.0);
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("o/compress_summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(s["preset"], "table1-beams");
}

#[test]
fn unknown_or_conflicting_presets_and_shapes_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    assert_refused(
        dir.path(),
        &["dem", "compress", "--out", o, "--preset", "table2"],
        &["--preset", "table2", "table1", "calibrated"],
        Some(&out),
    );
    std::fs::write(dir.path().join("p.toml"), "preset = \"paper\"\n").unwrap();
    assert_refused(
        dir.path(),
        &[
            "dem",
            "compress",
            "--out",
            o,
            "--preset",
            "table1-beams",
            "--params",
            "p.toml",
        ],
        &["preset", "table1-beams", "paper"],
        Some(&out),
    );
    std::fs::write(dir.path().join("q.toml"), "preset = \"stiff\"\n").unwrap();
    assert_refused(
        dir.path(),
        &["dem", "compress", "--out", o, "--params", "q.toml"],
        &["preset", "stiff", "table1-beams"],
        Some(&out),
    );
    assert_refused(
        dir.path(),
        &["dem", "compress", "--out", o, "--sample-shape", "cube"],
        &["--sample-shape", "cube", "tall", "impact"],
        Some(&out),
    );
    assert_refused(
        dir.path(),
        &["dem", "compress", "--out", o, "--particles", "2"],
        &["--particles", "2"],
        Some(&out),
    );
}

#[test]
fn the_default_sample_is_a_tall_random_packing_and_impact_is_squat() {
    let dir = tempfile::tempdir().unwrap();
    for (shape, hw) in [("tall", 2.0), ("impact", 1.0 / (1.4f64 * 1.2).sqrt())] {
        let o = run_in(
            dir.path(),
            &[
                "dem",
                "compress",
                "--out",
                shape,
                "--particles",
                "200",
                "--strain-rate",
                "200",
                "--sample-shape",
                shape,
            ],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let s: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join(shape).join("compress_summary.json")).unwrap(),
        )
        .unwrap();
        let got = s["height_over_width"].as_f64().unwrap();
        assert!((got - hw).abs() < 1e-9, "{shape}: H/W = {got}");
        assert_eq!(s["particles"], 200);
        assert!(s["sample"].as_str().unwrap().contains(shape));
    }
}
