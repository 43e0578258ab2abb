//! The breaking rule `(ε/ε_th)² + max(Θ_i, Θ_j)/Θ_th ≥ 1`, evaluated after a step of the world
//! on two held (driven, at rest) particles so that the configuration is exact: a beam at ratio
//! `1 + 1e-6` breaks, at `1 − 1e-6` it does not — in tension, in bending and combined; in
//! compression only with the literal rule (`beam.compression_breaks = true`): by default a
//! shortened beam does not break by its strain. A broken beam never heals.

mod dem_common;

use attrition::dem::dynamics::world::DemWorld;
use attrition::dem::params::DemParams;
use attrition::math::Vec3;
use dem_common::{held_pair_breaks, spheres, PAIR_R as R};

/// [`dem_common::held_pair_breaks`] under `params`.
fn breaks_with(eps: f64, theta: f64, params: DemParams) -> bool {
    held_pair_breaks(eps, theta, params)
}

/// Whether the beam of the held pair breaks at strain `eps` and end rotation `theta`, with
/// the default parameters.
fn breaks(eps: f64, theta: f64) -> bool {
    held_pair_breaks(eps, theta, DemParams::default())
}

#[test]
fn tension_breaks_at_the_strain_threshold() {
    assert!(breaks(0.02 * (1.0 + 1e-6), 0.0));
    assert!(!breaks(0.02 * (1.0 - 1e-6), 0.0));
}

#[test]
fn compression_counts_only_in_the_literal_rule() {
    // Default: the axial term counts stretching only, so twice the threshold strain in
    // compression leaves the beam intact.
    assert!(!breaks(-0.02 * 2.0, 0.0));
    // The literal signed rule, with the bending rule it allows (`breaks`; the default
    // `offset` is refused with it, and a parameter file naming only compression_breaks gets
    // `breaks`).
    let mut literal = DemParams::default();
    literal.beam.compression_breaks = true;
    literal.beam.compressed_bending = attrition::dem::params::CompressedBending::Breaks;
    assert_eq!(
        DemParams::from_toml_str("[beam]\ncompression_breaks = true").unwrap(),
        literal
    );
    assert!(breaks_with(-0.02 * (1.0 + 1e-6), 0.0, literal.clone()));
    assert!(!breaks_with(-0.02 * (1.0 - 1e-6), 0.0, literal));
}

#[test]
fn bending_breaks_at_three_degrees() {
    let th = 3f64.to_radians();
    assert!(breaks(0.0, th * (1.0 + 1e-6)));
    assert!(!breaks(0.0, th * (1.0 - 1e-6)));
}

#[test]
fn combined_load_adds_squared_strain_and_angle_ratios() {
    // (ε/ε_th)² = 1/2 and Θ/Θ_th = 1/2.
    let eps = 0.02 / 2f64.sqrt();
    let th = 1.5f64.to_radians();
    assert!(breaks(eps * (1.0 + 1e-5), th));
    assert!(!breaks(eps * (1.0 - 1e-5), th));
}

#[test]
fn a_broken_beam_never_heals_and_exerts_no_force() {
    let mut s = spheres(&[[0.0, 0.0, 1e-3], [2.0 * R, 0.0, 1e-3]], &[R, R]);
    s.beams = vec![[0, 1]];
    let mut params = DemParams::default();
    params.time.dt = Some(1e-9);
    let mut w = DemWorld::from_sample(&s, &params).unwrap();
    w.particles.driven = vec![true, true];
    w.particles.position[1].x = 2.0 * R * 1.03;
    w.refresh();
    w.step();
    assert!(w.bonds.broken[0]);
    // Back to the rest length: no beam force, no Hertz force (distance = min(2R, l0)).
    w.particles.position[1].x = 2.0 * R;
    w.refresh();
    w.step();
    assert!(w.bonds.broken[0]);
    assert_eq!(w.bonds.broken_count(), 1);
    assert_eq!(w.particles.force[1], Vec3::zeros());
    // Pushed closer than l0, the pair now repels by Hertz.
    w.particles.position[1].x = 2.0 * R * (1.0 - 1e-3);
    w.refresh();
    assert!(w.particles.force[1].x > 0.0);
}
