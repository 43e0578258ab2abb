//! Guards of the DEM against runs that cannot be trusted (issue 11, items 6–8): every stiffness
//! that can act is inside the step (beam damping; Hertz contacts at the overlaps an impact can
//! reach, `attrition::dem::dynamics::timestep::contact_critical_dt`), a run that goes unstable is an
//! error and writes nothing, (nearly)
//! coincident particles are refused by name, impact speeds outside what a step resolves are
//! refused naming the bound, and `--max-steps N` is exactly N.

mod util;

use std::path::Path;
use util::{assert_refused, run_in, stderr};

/// Packs a 300-sphere sample into `dir/s` and returns the path of its sample.json.
fn pack(dir: &Path) -> String {
    let o = run_in(
        dir,
        &[
            "dem",
            "pack",
            "--particles",
            "300",
            "--seed",
            "3",
            "--out",
            "s",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    dir.join("s/sample.json").to_str().unwrap().to_string()
}

fn impact_json(dir: &Path, out: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join(out).join("impact.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn heavy_beam_damping_shortens_the_step_and_the_balance_closes() {
    // damping_ratio = 5 used to blow up (kinetic energy 1e3 × the input, exit 0): the stable
    // step of a damped oscillator is (2/ω)(√(1+ζ²) − ζ), 0.099 of the undamped one at ζ = 5.
    let dir = tempfile::tempdir().unwrap();
    let s = pack(dir.path());
    std::fs::write(dir.path().join("d.toml"), "[beam]\ndamping_ratio = 5\n").unwrap();
    for (out, params) in [("plain", None), ("damped", Some("d.toml"))] {
        let mut args = vec!["dem", "impact", "--sample", &s, "--v0", "50", "--out", out];
        if let Some(p) = params {
            args.extend(["--params", p]);
        }
        let o = run_in(dir.path(), &args);
        assert!(o.status.success(), "{out}: {}", stderr(&o));
    }
    let (a, b) = (
        impact_json(dir.path(), "plain"),
        impact_json(dir.path(), "damped"),
    );
    let ratio = b["step"]["dt"].as_f64().unwrap() / a["step"]["dt"].as_f64().unwrap();
    assert!(
        (ratio - (26f64.sqrt() - 5.0)).abs() < 1e-12,
        "dt ratio {ratio}"
    );
    let e = &b["energies"];
    assert!(
        e["balance_error_relative"].as_f64().unwrap().abs() < 1e-2,
        "{e}"
    );
    assert!(e["final_kinetic"].as_f64().unwrap() < e["initial_total"].as_f64().unwrap());
}

#[test]
fn a_run_that_goes_unstable_is_an_error_and_writes_nothing() {
    // Particles 1e5 times stiffer than the sample was packed for: the overlaps of unbonded
    // neighbours then hold ~1e7 times the impact's energy, the spheres fly apart at ~1e4 m/s
    // and the integration blows up whatever the step (measured at dt fractions 0.5 to 0.05).
    // It used to be written as a result; now it stops with an error naming what it saw.
    let dir = tempfile::tempdir().unwrap();
    let s = pack(dir.path());
    std::fs::write(dir.path().join("k.toml"), "[material]\nmodulus = 3e14\n").unwrap();
    let out = dir.path().join("o");
    assert_refused(
        dir.path(),
        &[
            "dem",
            "impact",
            "--sample",
            &s,
            "--v0",
            "20",
            "--params",
            "k.toml",
            "--out",
            out.to_str().unwrap(),
        ],
        &["went unstable", "the result is not written"],
        Some(&out),
    );
}

#[test]
fn coincident_and_nearly_coincident_particles_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let s = pack(dir.path());
    let text = std::fs::read_to_string(&s).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    for (name, frac) in [("same.json", 0.0), ("near.json", 0.05)] {
        let p8 = v["positions"][8].clone();
        let r = v["radii"][8].as_f64().unwrap();
        let mut p9 = p8.clone();
        p9[0] = serde_json::json!(p8[0].as_f64().unwrap() + frac * r);
        v["positions"][9] = p9;
        std::fs::write(dir.path().join(name), serde_json::to_string(&v).unwrap()).unwrap();
        for cmd in [
            vec!["dem", "check", "--sample", name],
            vec!["dem", "impact", "--sample", name, "--v0", "5", "--out", "o"],
        ] {
            assert_refused(
                dir.path(),
                &cmd,
                &["positions[8], positions[9]", "overlap by at most 0.25"],
                Some(&dir.path().join("o")),
            );
        }
    }
}

#[test]
fn impact_speeds_a_step_cannot_resolve_are_refused_naming_the_bound() {
    let dir = tempfile::tempdir().unwrap();
    let s = pack(dir.path());
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    assert_refused(
        dir.path(),
        &["dem", "impact", "--sample", &s, "--v0", "1e-9", "--out", o],
        &["--v0", "0.000000001", ">= 0.001 m/s"],
        Some(&out),
    );
    assert_refused(
        dir.path(),
        &["dem", "impact", "--sample", &s, "--v0", "1e4", "--out", o],
        &["v0 = 10000", "of the smallest radius", "use v0 <="],
        Some(&out),
    );
    assert_refused(
        dir.path(),
        &[
            "dem",
            "phases",
            "--sample",
            &s,
            "--v0-min",
            "10",
            "--v0-max",
            "1e6",
            "--velocities",
            "2",
            "--samples",
            "1",
            "--out",
            o,
        ],
        &["v0 = 1000000", "use v0 <="],
        None,
    );
}

#[test]
fn max_steps_is_exact() {
    let dir = tempfile::tempdir().unwrap();
    let s = pack(dir.path());
    for n in ["1", "15"] {
        let out = dir.path().join(format!("o{n}"));
        assert_refused(
            dir.path(),
            &[
                "dem",
                "impact",
                "--sample",
                &s,
                "--v0",
                "20",
                "--max-steps",
                n,
                "--out",
                out.to_str().unwrap(),
            ],
            &[&format!("within max_steps = {n} steps")],
            Some(&out),
        );
    }
}
