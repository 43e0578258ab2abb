//! Issue 24 item 5: the time step is decided in one function (`TimeStep::decide`) and recorded
//! as it ran. A fast impact used to be built at the beam network's step, then shortened for
//! its Hertz contacts, so `params.toml [step]` (the beam step) and `impact.json` (the step that
//! ran) disagreed.
//!
//! Expected: with soft beams (`beam.modulus` = 5e8 Pa, beam step ≈ 4.4e-7 s on this body) the
//! stiffest Hertz contact of a 300 m/s impact limits the step (`dt = dt_fraction ·
//! dt_critical_contacts`, below the beams' step; the contact step falls as `v0^{-1/5}`),
//! while at 20 m/s the beams' step is shorter and runs. The world runs at exactly the recorded
//! `dt` from the first step to the last, and `dem impact` writes the same record into
//! `params.toml [step]` and `impact.json`, naming the limit.

mod dem_common;
mod util;

use attrition::dem::dynamics::step::StepLimit;
use attrition::dem::impact::specimen::Specimen;
use attrition::dem::impact::{impact_with, ImpactParams};
use attrition::dem::params::DemParams;
use util::{ok, run_in};

fn soft() -> DemParams {
    let mut p = DemParams::default();
    p.beam.modulus = 5e8;
    p
}

#[test]
fn a_fast_impact_records_the_step_it_ran_with_and_the_contacts_that_set_it() {
    let sample = dem_common::packed(150, 1);
    let dem = soft();
    let spec = Specimen::new(&sample, &dem).unwrap();
    assert_eq!(spec.step.limited_by, StepLimit::Beams);
    assert_eq!((spec.step.v0, spec.step.dt_critical_contacts), (None, None));
    for (v0, limit) in [(20.0, StepLimit::Beams), (300.0, StepLimit::Contacts)] {
        let ip = ImpactParams {
            v0,
            ..ImpactParams::default()
        };
        let mut ran = Vec::new();
        let r = impact_with(&spec, &ip, 3, |w| ran.push(w.dt())).unwrap();
        let step = r.step;
        assert_eq!(step.limited_by, limit, "v0 = {v0}: {step:?}");
        assert_eq!(step.v0, Some(v0));
        // Every step ran at the recorded one, and the record is the specimen's decision.
        assert!(
            ran.len() > 10 && ran.iter().all(|&dt| dt == step.dt),
            "v0 = {v0}"
        );
        assert_eq!(spec.impact_step(v0).unwrap(), step);
        let contacts = step.dt_critical_contacts.unwrap();
        let fraction = dem.time.dt_fraction;
        match limit {
            StepLimit::Contacts => {
                assert_eq!(step.dt, fraction * contacts);
                assert!(step.dt < spec.step.dt, "{step:?} vs {:?}", spec.step);
            }
            _ => {
                assert_eq!(step.dt, spec.step.dt);
                assert!(fraction * contacts > step.dt, "{step:?}");
            }
        }
        assert_eq!(step.dt_critical, spec.step.dt_critical);
        assert_eq!(
            step.fraction_of_critical,
            Some(step.dt / step.dt_critical.unwrap())
        );
    }
}

#[test]
fn dem_impact_writes_one_record_of_the_step_into_params_and_impact_json() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("soft.toml"), "[beam]\nmodulus = 5e8\n").unwrap();
    ok(run_in(
        dir.path(),
        &[
            "dem",
            "impact",
            "--particles",
            "150",
            "--v0",
            "300",
            "--seed",
            "3",
            "--params",
            "soft.toml",
            "--threads",
            "1",
            "--out",
            "o",
        ],
    ));
    let text = std::fs::read_to_string(dir.path().join("o/params.toml")).unwrap();
    let params: toml::Table = toml::from_str(&text).unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("o/impact.json")).unwrap())
            .unwrap();
    let step = params["step"].as_table().unwrap();
    assert_eq!(step["limited_by"].as_str(), Some("contacts"), "{text}");
    let recorded = json["step"].as_object().unwrap();
    assert_eq!(recorded.len(), step.len(), "{recorded:?} vs {step:?}");
    for (k, v) in step {
        let same = match v {
            toml::Value::Float(x) => recorded[k].as_f64() == Some(*x),
            toml::Value::Integer(x) => recorded[k].as_i64() == Some(*x),
            toml::Value::Boolean(x) => recorded[k].as_bool() == Some(*x),
            toml::Value::String(x) => recorded[k].as_str() == Some(x.as_str()),
            _ => false,
        };
        assert!(
            same,
            "step.{k}: params.toml {v}, impact.json {}",
            recorded[k]
        );
    }
    let dt = step["dt"].as_float().unwrap();
    let contacts = step["dt_critical_contacts"].as_float().unwrap();
    assert_eq!(dt, 0.5 * contacts, "{text}");
    // The step ran: the run's simulated time is its steps at dt plus the fast-forwarded time.
    let (steps, time, skipped) = (
        json["steps"].as_u64().unwrap() as f64,
        json["time"].as_f64().unwrap(),
        json["fast_forward_time"].as_f64().unwrap(),
    );
    assert!(
        ((time - skipped) / (steps * dt) - 1.0).abs() < 1e-9,
        "{time} - {skipped} vs {steps} × {dt}"
    );
}

#[test]
fn a_phase_diagram_records_the_beam_step_and_the_step_of_every_grid_speed() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("soft.toml"), "[beam]\nmodulus = 5e8\n").unwrap();
    ok(run_in(
        dir.path(),
        &[
            "dem",
            "phases",
            "--particles",
            "150",
            "--v0-min",
            "20",
            "--v0-max",
            "300",
            "--velocities",
            "2",
            "--orientations",
            "1",
            "--va-tolerance",
            "0.5",
            "--params",
            "soft.toml",
            "--threads",
            "1",
            "--out",
            "p",
        ],
    ));
    let text = std::fs::read_to_string(dir.path().join("p/params.toml")).unwrap();
    let params: toml::Table = toml::from_str(&text).unwrap();
    let step = params["step"].as_table().unwrap();
    // The sweep's [step] is the beam network's, and says so.
    assert_eq!(step["limited_by"].as_str(), Some("beams"), "{text}");
    assert!(step.get("v0").is_none(), "{text}");
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("p/phases_summary.json")).unwrap(),
    )
    .unwrap();
    let dt = step["dt"].as_float().unwrap();
    assert_eq!(summary["dt"].as_f64(), Some(dt));
    let by_speed = summary["dt_by_speed"].as_array().unwrap();
    let of = |k: usize, key: &str| by_speed[k][key].clone();
    assert_eq!(by_speed.len(), 2, "{by_speed:?}");
    assert_eq!((of(0, "v0"), of(1, "v0")), (20.0.into(), 300.0.into()));
    assert_eq!(of(0, "limited_by"), "beams");
    assert_eq!(of(0, "dt").as_f64(), Some(dt));
    assert_eq!(of(1, "limited_by"), "contacts");
    assert!(of(1, "dt").as_f64().unwrap() < dt, "{by_speed:?}");
}
