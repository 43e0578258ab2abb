//! Bad input is refused with an error naming the field and the value, never a panic:
//! non-positive moduli, thresholds and steps, Poisson ratios out of (−1, 0.5), unknown keys in
//! a parameter file, and malformed samples.

mod dem_common;

use attrition::dem::dynamics::world::{DemError, DemWorld};
use attrition::dem::params::DemParams;

fn refused(toml: &str, field: &str, value: &str) {
    let e = DemParams::from_toml_str(toml).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains(field),
        "'{toml}': message does not name {field}: {msg}"
    );
    assert!(
        msg.contains(value),
        "'{toml}': message does not name {value}: {msg}"
    );
}

#[test]
fn non_positive_values_are_refused_by_name() {
    refused("[beam]\nmodulus = 0.0", "beam.modulus", "0");
    refused("[beam]\nmodulus = -6e9", "beam.modulus", "-6000000000");
    refused("[material]\nmodulus = -1.0", "material.modulus", "-1");
    refused("[wall]\nmodulus = 0.0", "wall.modulus", "0");
    refused(
        "[beam]\nstrain_threshold = 0.0",
        "beam.strain_threshold",
        "0",
    );
    refused(
        "[beam]\nbending_threshold_deg = -3.0",
        "beam.bending_threshold_deg",
        "-3",
    );
    refused("[beam]\nradius_factor = 0.0", "beam.radius_factor", "0");
    refused("[beam]\npoisson = 0.5", "beam.poisson", "0.5");
    refused("[material]\npoisson = -1.5", "material.poisson", "-1.5");
    refused("[time]\ndt = 0.0", "time.dt", "0");
    refused("[time]\ndt = -1e-8", "time.dt", "-0.00000001");
    refused("[time]\ndt_fraction = 1.5", "time.dt_fraction", "1.5");
    refused("[time]\nskin_factor = 0.0", "time.skin_factor", "0");
    refused(
        "[contact]\ndamping_normal = 1.0",
        "contact.damping_normal",
        "1",
    );
    refused("[contact]\nfriction = -0.1", "contact.friction", "-0.1");
    refused("[beam]\nmodulus = nan", "beam.modulus", "NaN");
}

#[test]
fn unknown_fields_are_refused_by_name() {
    refused("[beam]\nyoungs = 6e9", "parameter file", "youngs");
    refused("[beams]\nmodulus = 6e9", "parameter file", "beams");
    refused("seed = 3\n[time]\ndtt = 1e-8", "parameter file", "seed");
    refused("[beam]\nmodulus = \"six\"", "parameter file", "string");
    // A value of the wrong type names its field.
    refused("[beam]\nmodulus = \"six\"", "beam.modulus", "six");
    refused("[contact]\nbonded_hertz = 2", "contact.bonded_hertz", "2");
}

#[test]
fn a_world_refuses_bad_params_and_bad_samples() {
    let s = dem_common::block(3, 3, 3, 1);
    let mut p = DemParams::default();
    p.beam.modulus = -1.0;
    let e = DemWorld::from_sample(&s, &p).unwrap_err();
    assert!(
        matches!(e, DemError::Input(ref i) if i.field == "beam.modulus"),
        "{e}"
    );
    let mut bad = s.clone();
    bad.radii[4] = 0.0;
    let e = DemWorld::from_sample(&bad, &DemParams::default()).unwrap_err();
    assert!(e.to_string().contains("sample.radii[4]"), "{e}");
    let mut bad = s.clone();
    bad.beams[0] = [5, 5];
    let e = DemWorld::from_sample(&bad, &DemParams::default()).unwrap_err();
    assert!(e.to_string().contains("sample.beams[0]"), "{e}");
    let mut bad = s.clone();
    bad.beams.push([0, 999]);
    let e = DemWorld::from_sample(&bad, &DemParams::default()).unwrap_err();
    assert!(e.to_string().contains("999"), "{e}");
    let mut bad = s.clone();
    bad.positions[2][1] = f64::NAN;
    let e = DemWorld::from_sample(&bad, &DemParams::default()).unwrap_err();
    assert!(e.to_string().contains("sample.positions[2]"), "{e}");
    // Loose spheres without beams need an explicit step.
    let mut loose = s.clone();
    loose.beams.clear();
    let e = DemWorld::from_sample(&loose, &DemParams::default()).unwrap_err();
    assert!(e.to_string().contains("time.dt"), "{e}");
}
