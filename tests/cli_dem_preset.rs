//! `--preset` on the other DEM subcommands (`dem impact`, `dem phases`): an unknown name is
//! refused by name before anything runs, and params.toml records the preset and its values.

mod util;

use util::{assert_refused, run_in, stderr};

#[test]
fn unknown_preset_is_refused_by_impact_and_phases() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    for cmd in [
        vec!["dem", "impact", "--v0", "2", "--particles", "60"],
        vec!["dem", "phases", "--particles", "60"],
    ] {
        let mut args = cmd.clone();
        args.extend(["--out", o, "--preset", "Calibrated"]);
        assert_refused(
            dir.path(),
            &args,
            &["--preset", "Calibrated", "table1", "calibrated"],
            Some(&out),
        );
    }
}

#[test]
fn impact_params_toml_records_the_preset_and_its_beams() {
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(
        dir.path(),
        &[
            "dem",
            "impact",
            "--v0",
            "2",
            "--particles",
            "60",
            "--preset",
            "table1-beams",
            "--out",
            "o",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("o/params.toml")).unwrap();
    let v: toml::Table = toml::from_str(&text).unwrap();
    let dem = v["dem"].as_table().unwrap();
    assert_eq!(dem["preset"].as_str(), Some("table1-beams"), "{text}");
    assert_eq!(dem["beam"]["radius_factor"].as_float(), Some(1.0));
    assert_eq!(dem["beam"]["modulus"].as_float(), Some(6e9));
    assert_eq!(dem["beam"]["compression_breaks"].as_bool(), Some(false));
    // The step that ran is recorded beside the fraction that chose it.
    let step = v["step"].as_table().unwrap();
    let (dt, crit) = (
        step["dt"].as_float().unwrap(),
        step["dt_critical"].as_float().unwrap(),
    );
    assert_eq!(dt, 0.5 * crit, "{text}");
    assert_eq!(step["given"].as_bool(), Some(false));
    assert_eq!(step["limited_by"].as_str(), Some("beams"), "{text}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("o/impact.json")).unwrap())
            .unwrap();
    assert_eq!(json["step"]["dt"].as_f64(), Some(dt));
}

#[test]
fn the_default_preset_is_the_paper_solid_and_earlier_names_still_read() {
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(
        dir.path(),
        &[
            "dem",
            "impact",
            "--v0",
            "2",
            "--particles",
            "60",
            "--out",
            "d",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("d/params.toml")).unwrap();
    let v: toml::Table = toml::from_str(&text).unwrap();
    let dem = v["dem"].as_table().unwrap();
    assert_eq!(dem["preset"].as_str(), Some("paper"), "{text}");
    assert_eq!(dem["beam"]["radius_factor"].as_float(), Some(0.62));
    assert_eq!(dem["beam"]["modulus"].as_float(), Some(10.8e9));
    assert_eq!(dem["beam"]["compression_breaks"].as_bool(), Some(false));
    // `calibrated` is the earlier name of `paper`: the same run, recorded under the new name.
    let o = run_in(
        dir.path(),
        &[
            "dem",
            "impact",
            "--v0",
            "2",
            "--particles",
            "60",
            "--preset",
            "calibrated",
            "--out",
            "c",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let again = std::fs::read_to_string(dir.path().join("c/params.toml")).unwrap();
    assert_eq!(again, text);
}
