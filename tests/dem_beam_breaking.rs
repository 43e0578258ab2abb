//! The breaking rule `(ε/ε_th)² + max(Θ_i, Θ_j)/Θ_th ≥ 1`, evaluated after a step of the world
//! on two held (driven, at rest) particles so that the configuration is exact: a beam at ratio
//! `1 + 1e-6` breaks, at `1 − 1e-6` it does not — in tension, in bending and combined; in
//! compression only with the literal rule (`beam.compression_breaks = true`): by default a
//! shortened beam does not break by its strain. A broken beam never heals.

mod dem_common;

use attrition::dem::dynamics::world::DemWorld;
use attrition::dem::params::DemParams;
use attrition::math::{Quat, Vec3};
use dem_common::spheres;

const R: f64 = 2.5e-4;

/// Two particles bonded at rest length `2R`, then `j` moved to strain `eps` and turned by
/// `theta` about z (so `Θ_j = theta`, `Θ_i = 0`); returns whether the beam broke in one step.
fn breaks(eps: f64, theta: f64) -> bool {
    breaks_with(eps, theta, DemParams::default())
}

fn breaks_with(eps: f64, theta: f64, mut params: DemParams) -> bool {
    let mut s = spheres(&[[0.0, 0.0, 1e-3], [2.0 * R, 0.0, 1e-3]], &[R, R]);
    s.beams = vec![[0, 1]];
    params.time.dt = Some(1e-9);
    let mut w = DemWorld::from_sample(&s, &params).unwrap();
    w.particles.driven = vec![true, true];
    w.particles.position[1] = Vec3::new(2.0 * R * (1.0 + eps), 0.0, 1e-3);
    w.particles.orientation[1] = Quat::from_scaled_axis(Vec3::z() * theta);
    w.refresh();
    let info = w.step();
    assert_eq!(w.particles.position[1].x, 2.0 * R * (1.0 + eps));
    let broke = info.newly_broken.len() == 1;
    assert_eq!(broke, w.bonds.broken[0]);
    broke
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
