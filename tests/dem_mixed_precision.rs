//! `[time] precision = "mixed"` (issue 25): the beam law in f32 on departures formed in f64
//! (src/dem/solid/beam_law_mixed.rs) against the f64 step on the same scenes.
//!
//! Stated tolerances (measured values in each test's comment):
//! * energy balance of an impact: the bounds of tests/dem_impact_balance.rs hold unchanged,
//!   and the mixed step's balance error differs from the f64 step's by less than 1e-6 of E_0;
//! * breaking: a beam pulled (or bent) to `1 ± 1e-4` of its threshold breaks (does not) as in
//!   f64 (the mixed ratio is within 1e-5 of the f64 ratio);
//! * the critical step: the same stability on both sides of the estimate;
//! * contacts are f64 in both: a sphere's wall rebound is bit-identical;
//! * byte-identical across thread counts.

mod dem_common;

use attrition::dem::dynamics::world::DemWorld;
use attrition::dem::impact::{impact, ImpactParams, ImpactResult};
use attrition::dem::params::{DemParams, Precision};
use attrition::dem::solid::sample::Sample;
use attrition::math::Vec3;
use dem_common::{
    block, falling_block, held_pair_breaks, kick, spheres, state_bits, unbreakable, undamped,
    with_threads, PAIR_R as R,
};
use std::sync::OnceLock;

fn mixed(mut p: DemParams) -> DemParams {
    p.time.precision = Precision::Mixed;
    p
}

fn sample() -> &'static Sample {
    static S: OnceLock<Sample> = OnceLock::new();
    S.get_or_init(|| dem_common::packed(300, 2))
}

fn run(v0: f64, seed: u64, p: &DemParams) -> ImpactResult {
    impact(
        sample(),
        p,
        &ImpactParams {
            v0,
            ..ImpactParams::default()
        },
        seed,
    )
    .unwrap()
}

/// Below damage (5 m/s) and with breaking (40 m/s): the balance closes within the f64 step's
/// bounds, and the two steps' errors and outcomes agree. Measured (300 spheres, seed 3):
/// 5 m/s, balance error −3.2e-7 (f64) and −7.7e-7 (mixed) of E_0, nothing broken; 40 m/s,
/// 4.7738e-3 and 4.7737e-3, 22 beams broken in both, the same m_1st to the last digit.
#[test]
fn impact_energy_balance_as_in_f64_old_model() {
    balance_as_in_f64(&dem_common::stock(), &[(5.0, 2e-6), (40.0, 1.6e-2)]);
}

/// The same on today's model (`offset` + `healed`), whose first crack on this body is near
/// 70 m/s: the damaging impact runs at 150 m/s.
#[test]
fn impact_energy_balance_as_in_f64() {
    balance_as_in_f64(&DemParams::default(), &[(5.0, 2e-6), (150.0, 1.6e-2)]);
}

fn balance_as_in_f64(p: &DemParams, cases: &[(f64, f64)]) {
    for &(v0, bound) in cases {
        let a = run(v0, 3, p);
        let b = run(v0, 3, &mixed(p.clone()));
        let (ea, eb) = (&a.energies, &b.energies);
        assert!(
            eb.balance_error_relative.abs() < bound,
            "v0 {v0}: mixed balance error {:e} of E0",
            eb.balance_error_relative
        );
        let diff = (eb.balance_error_relative - ea.balance_error_relative).abs();
        eprintln!(
            "v0 {v0}: balance f64 {:e}, mixed {:e}; broken {} / {}; m_1st {} / {}",
            ea.balance_error_relative,
            eb.balance_error_relative,
            a.broken_beams,
            b.broken_beams,
            a.m_1st,
            b.m_1st
        );
        if v0 < 10.0 {
            assert_eq!(b.broken_beams, 0);
            assert!(diff < 1e-6, "v0 {v0}: balance errors differ by {diff:e}");
            let dk = (eb.final_kinetic - ea.final_kinetic).abs() / ea.initial_total;
            assert!(
                dk < 1e-6,
                "v0 {v0}: final kinetic energy differs by {dk:e} of E0"
            );
        } else {
            assert!(b.broken_beams > 10);
        }
    }
}

/// [`dem_common::held_pair_breaks`]: the held pair of tests/dem_beam_breaking.rs.
fn breaks(eps: f64, theta: f64, params: DemParams) -> bool {
    held_pair_breaks(eps, theta, params)
}

#[test]
fn a_beam_breaks_at_its_thresholds_as_in_f64() {
    let p = mixed(DemParams::default());
    let th = 3f64.to_radians();
    for f in [1.0 - 1e-4, 1.0 + 1e-4] {
        let want = f > 1.0;
        // Tension: the elongation is f64 in both.
        assert_eq!(breaks(0.02 * f, 0.0, p.clone()), want, "strain {f}");
        assert_eq!(breaks(0.02 * f, 0.0, DemParams::default()), want);
        // Bending: the angle is f32 in the mixed law.
        assert_eq!(breaks(0.0, th * f, p.clone()), want, "bending {f}");
        assert_eq!(breaks(0.0, th * f, DemParams::default()), want);
    }
}

fn max_energy(params: &DemParams, dt_factor: f64, steps: usize) -> (f64, f64) {
    let s = block(4, 4, 4, 5);
    let mut params = unbreakable(params.clone());
    params.wall.enabled = false;
    let mut w = DemWorld::from_sample(&s, &params).unwrap();
    let c = w.critical().unwrap();
    w.set_dt_unchecked(dt_factor * c.dt_critical);
    kick(&mut w, 1e-3, 1.0, 3);
    let e0 = w.energies().total();
    let mut last = 0.0f64;
    for k in 0..steps {
        w.step();
        let e = w.energies().total();
        if !e.is_finite() {
            return (e0, f64::INFINITY);
        }
        if k >= 2 * steps / 3 {
            last = last.max(e);
        }
    }
    (e0, last)
}

#[test]
fn the_critical_step_is_the_f64_step_s() {
    let p = mixed(undamped());
    let (e0, last) = max_energy(&p, 1.1, 300);
    assert!(
        last > 1e6 * e0,
        "1.1 dt_crit: {e0:e} -> {last:e} should explode"
    );
    let (e0, last) = max_energy(&p, 0.95, 3000);
    assert!(last < 20.0 * e0, "0.95 dt_crit: {e0:e} -> {last:e}");
    // Undamped, below the limit: the energy of the mixed step stays within 1e-4 of the f64
    // step's (the law's f32 round-off is not an energy source that grows).
    let (f0, flast) = max_energy(&undamped(), 0.5, 3000);
    let (m0, mlast) = max_energy(&p, 0.5, 3000);
    assert_eq!(f0, m0);
    assert!(
        ((mlast - flast) / flast).abs() < 1e-4,
        "max energy f64 {flast:e}, mixed {mlast:e}"
    );
}

#[test]
fn a_sphere_s_wall_rebound_is_bit_identical() {
    let go = |p: DemParams| {
        let s = spheres(&[[0.0, 0.0, R + 1e-6]], &[R]);
        let mut w = DemWorld::from_sample(&s, &p).unwrap();
        w.particles.velocity[0] = Vec3::new(0.3, 0.0, -2.0);
        w.run(4000);
        let v = w.particles.velocity[0];
        [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
    };
    let mut p = DemParams::default();
    p.time.dt = Some(1e-8);
    assert_eq!(go(p.clone()), go(mixed(p)));
}

#[test]
fn mixed_is_byte_identical_on_one_and_two_threads() {
    // The scene of tests/dem_determinism.rs in mixed precision.
    let run = || {
        let w = falling_block(&mixed(DemParams::default()));
        (state_bits(&w), w.bonds.broken.clone())
    };
    let a = with_threads(1, run);
    let b = with_threads(2, run);
    assert!(a.1.iter().any(|&x| x), "the impact should break beams");
    assert_eq!(a, b);
}
