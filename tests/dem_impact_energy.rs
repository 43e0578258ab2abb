//! Energy balance of a single impact with every dissipative term switched off (γ_n = γ_t = 0,
//! μ = 0, no beam damping): `E_0 + E_contact at break = E_kin + E_elastic + E_broken +
//! balance_error`, and the measured dissipation must be exactly zero. (With damping and
//! friction: `tests/dem_impact_balance.rs`.)
//!
//! * **without breaking** `balance_error` is the integration error of velocity Verlet (second
//!   order; the shadow energy fluctuates by O(dt²) and returns when contacts end). Measured on
//!   300 spheres: |error| ≤ 1e-7 E_0 at 2–5 m/s and 2e-6 E_0 at 40 m/s with unbreakable
//!   beams. Bound: 1e-5 E_0.
//! * **with breaking** the residual was ≈ +1.3 % of E_0 and first order in dt while a beam
//!   marked broken after the step still pulled in the next step's first half-kick. Beams now
//!   break at `t_n` (their force acts in the half-kick that ends there, not in the one that
//!   starts there; tests/dem_breaking_energy.rs checks a pair to round-off against the exact
//!   Verlet bound). Measured at 40 m/s, dt fraction 0.5, 0.25, 0.125: +1.3e-3, +1.8e-6,
//!   −3.5e-4 of E_0 — ten times smaller and no longer systematic: what is left is Verlet's
//!   O(dt²) error through the Hertz contacts (the Hertz energy a beam broken in compression
//!   leaves behind is booked as `contact_at_break`). Bound: |residual| < 3e-3 E_0 at every
//!   step (it was 3e-2), and the error falls more than 2.2× when dt halves (below).
//!
//! These bounds were measured with beam section = particle section (`table1-beams`), whose
//! critical step is half the default one (9.7e-8 against 1.9e-7 s on the 12,000 sample): the
//! error is Verlet's through the Hertz contacts, which the softer default beams leave as they
//! were, so it is set by the absolute step. The default beams at dt fraction 0.25, 0.125, 0.0625
//! run the same absolute steps and are held to the same bounds (measured 1.19e-3, 4.2e-4 of
//! E_0 at the first two); at the default fraction 0.5 (twice the step) second order allows
//! four times the bound, and 4.4e-3 of E_0 was measured.

use attrition::dem::impact::{impact, ImpactParams, ImpactResult};
mod dem_common;
use attrition::dem::params::DemParams;
use attrition::dem::solid::sample::Sample;

/// Today's model without any dissipation, at `dt_fraction` of the critical step.
fn conservative(dt_fraction: f64) -> DemParams {
    without_dissipation(DemParams::default(), dt_fraction)
}

/// The model before issue 22 (`stock.toml`) without any dissipation: the breaking scenes below
/// (40 m/s on 300 spheres) were measured with it; today's `offset` rule breaks nothing there.
fn conservative_old_model(dt_fraction: f64) -> DemParams {
    without_dissipation(dem_common::stock(), dt_fraction)
}

fn without_dissipation(mut p: DemParams, dt_fraction: f64) -> DemParams {
    p.contact.damping_normal = 0.0;
    p.contact.damping_tangential = 0.0;
    p.contact.friction = 0.0;
    p.beam.damping_ratio = 0.0;
    p.time.dt_fraction = dt_fraction;
    p
}

fn sample() -> Sample {
    dem_common::packed(300, 2)
}

fn run(s: &Sample, p: &DemParams, v0: f64, seed: u64) -> ImpactResult {
    impact(
        s,
        p,
        &ImpactParams {
            v0,
            ..ImpactParams::default()
        },
        seed,
    )
    .unwrap()
}

fn residual(r: &ImpactResult) -> f64 {
    r.energies.balance_error_relative
}

#[test]
fn energy_balance_closes_without_dissipation_or_breaking() {
    let s = sample();
    let mut unbreakable = conservative(0.5);
    unbreakable.beam.strain_threshold = 1e6;
    unbreakable.beam.bending_threshold_deg = 1e9;
    for (v0, seed, p) in [
        (2.0, 1, &conservative(0.5)),
        (5.0, 2, &conservative(0.5)),
        (40.0, 3, &unbreakable),
    ] {
        let r = run(&s, p, v0, seed);
        assert_eq!(r.broken_beams, 0);
        let rel = residual(&r);
        assert!(rel.abs() < 1e-5, "v0 {v0}: residual {rel:e} of E0");
        let e = &r.energies;
        assert_eq!(e.dissipated_damping + e.dissipated_friction, 0.0);
        assert_eq!(e.contact_at_break, 0.0);
    }
}

/// With breaking, the balance stays within the bound at every step (see the module docs).
#[test]
fn breaking_residual_is_small_old_model() {
    let s = sample();
    let r: Vec<f64> = [0.25, 0.125, 0.0625]
        .iter()
        .map(|&f| {
            let r = run(&s, &conservative_old_model(f), 40.0, 3);
            assert!(r.broken_beams > 0);
            residual(&r)
        })
        .collect();
    assert!(r.iter().all(|x| x.abs() < 3e-3), "{r:?}");
    // The default step, twice the first: second order allows 4× the bound.
    let d = run(&s, &conservative_old_model(0.5), 40.0, 3);
    assert!(d.broken_beams > 0);
    assert!(
        residual(&d).abs() < 4.0 * 3e-3,
        "default step: {:e}",
        residual(&d)
    );
}

#[test]
fn breaking_balance_closes_and_converges_old_model() {
    let s = sample();
    let r: Vec<f64> = [0.25, 0.125]
        .iter()
        .map(|&f| {
            let r = run(&s, &conservative_old_model(f), 40.0, 3);
            assert!(r.broken_beams > 0);
            let e = &r.energies;
            assert_eq!(e.dissipated_damping + e.dissipated_friction, 0.0);
            residual(&r).abs()
        })
        .collect();
    // Measured 1.8e-3 and 5.0e-4 (ratio 3.6).
    assert!(r[0] < 4e-3, "{r:?}");
    assert!(r[0] / r[1] > 2.2, "{r:?}");
}

#[test]
fn damping_dissipates() {
    // With the Table 1 damping the measured dissipation is a real loss: a sizeable part.
    let r = run(&sample(), &DemParams::default(), 2.0, 1);
    let e = &r.energies;
    assert!(
        e.dissipated_damping + e.dissipated_friction > 0.01 * e.initial_total,
        "{e:?}"
    );
}
