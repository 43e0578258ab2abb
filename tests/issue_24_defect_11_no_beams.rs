//! Issue 24 defect 11: a sample with no intact beam (a loose packing: every beam broken) could
//! not be impacted even with `[time] dt` given, because the specimen demanded the beam
//! network's critical-step estimate. With `time.dt` it now runs at that step; without it the
//! refusal still says to give `time.dt`.
//!
//! Expected physics of the loose packing hitting the wall at 5 m/s: nothing holds the spheres
//! together, so no beam breaks (none is intact), every sphere is its own fragment
//! (`n_fragments` = particles, the fragment masses are the sphere masses and sum to 1), and the
//! run ends with the spheres flying off the wall (energy is only lost, never gained).

mod dem_common;

use attrition::dem::impact::specimen::Specimen;
use attrition::dem::impact::{impact, ImpactParams};
use attrition::dem::params::DemParams;

#[test]
fn a_sample_without_an_intact_beam_is_impacted_at_the_given_step() {
    let mut loose = dem_common::packed(30, 1);
    loose.broken = (0..loose.beams.len() as u32).collect();
    // Without time.dt: refused, saying what to give.
    let dem = DemParams::default();
    let e = Specimen::new(&loose, &dem).unwrap_err().to_string();
    assert!(e.contains("time.dt"), "{e}");
    // With time.dt: the specimen has no estimate and runs at the given step.
    let mut dem = DemParams::default();
    dem.time.dt = Some(2e-8);
    let spec = Specimen::new(&loose, &dem).unwrap();
    assert!(spec.critical.is_none());
    let step = spec.step;
    assert_eq!((step.dt, step.dt_critical, step.given), (2e-8, None, true));
    let ip = ImpactParams {
        v0: 5.0,
        ..ImpactParams::default()
    };
    let r = impact(&loose, &dem, &ip, 1).unwrap();
    assert_eq!(r.broken_beams, 0);
    assert_eq!(r.n_fragments, r.particles);
    assert_eq!(r.particles, 30);
    let total: f64 = loose.radii.iter().map(|x| x.powi(3)).sum();
    let largest = loose.radii.iter().map(|x| x.powi(3)).fold(0.0, f64::max) / total;
    assert!(
        (r.m_1st - largest).abs() < 1e-12,
        "{} vs {largest}",
        r.m_1st
    );
    let sum: f64 = r.fragments.iter().sum();
    assert!((sum - 1.0).abs() < 1e-12);
    assert!(r.energies.final_kinetic <= r.energies.initial_kinetic * (1.0 + 1e-9));
}
