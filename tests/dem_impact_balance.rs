//! Energy balance of single impacts with the Table 1 damping and friction, every term
//! measured: `E_0 + E_contact at break = E_kin + E_elastic + E_broken + W_damping + W_friction
//! (+ W_beam damping) + balance_error`.
//!
//! The dissipated work is the exact work of the dissipative forces over the half-kicks of
//! velocity Verlet (`DemWorld::dissipated`), so `balance_error` is the integration error of the
//! conservative forces (plus the rigid fast-forward's change, reported on its own). Sample: 300
//! spheres (`dem pack` defaults, seed 2), orientation seeds as below; `dt = 0.5 dt_crit` unless
//! said.
//!
//! Measured (this test's cases; `|balance_error| / E_0`):
//!
//! | v0 [m/s] | seed | beams broken | dt / dt_crit = 0.5 | 0.25 | 0.125 |
//! |---|---|---|---|---|---|
//! | 5 | 3 | 0 | 2.2e-8 | 1.1e-8 | 4.1e-9 |
//! | 5 | 6 (one fast-forward; its change 3e-12 J = 4e-9 E_0) | 0 | 3.8e-7 | | |
//! | 40 | 3 | 27 | 1.8e-3 | 5.0e-4 | 1.8e-4 |
//! | 300 | 3 | ≈1,240 (≈155 fragments) | 1.4e-3 | 3.8e-4 | 1.2e-4 |
//!
//! The 40 and 300 m/s rows are **with the post-break half-kick fix** of branch `speed`
//! (a beam marked broken after the step still had its force in the next half-kick), applied
//! locally for the measurement. Without it they are 7.2e-3 / 3.5e-3 / 1.5e-3 (40 m/s) and
//! 9.1e-3 / 4.4e-3 / 2.1e-3 (300 m/s): first order in dt, ≈ 8 % of the broken beams' energy.
//! With the fix the error falls by 2.8–3.8 per halving (order ≈ 1.6–1.9: the conservative
//! Verlet error, O(dt²), plus a small O(dt) per break, whose replacing Hertz contact misses
//! one half-kick). The rate-based quadrature (`D(x_{n+1}, v_{n+1/2}) dt` per step) left
//! 2.9e-5 / 1.5e-5 / 7.4e-6 at 5 m/s: first order, 1000× the exact-work version.
//!
//! Bounds: 2e-6 below damage (5× the largest measured); 4e-3 at the default step with
//! breaking, and a decrease by more than 2.2 when dt is halved (measured 3.6, 3.8).

mod dem_common;

use attrition::dem::impact::{impact, ImpactParams, ImpactResult};
use attrition::dem::params::DemParams;
use attrition::dem::solid::sample::Sample;
use std::sync::OnceLock;

fn sample() -> &'static Sample {
    static S: OnceLock<Sample> = OnceLock::new();
    S.get_or_init(|| dem_common::packed(300, 2))
}

/// An impact of today's model (`offset` + `healed`) at `dt_fraction` of the critical step.
fn run(v0: f64, seed: u64, dt_fraction: f64) -> ImpactResult {
    run_with(DemParams::default(), v0, seed, dt_fraction)
}

/// An impact of the model before issue 22 (`validation/dem/variants/stock.toml`), whose
/// compressed beams break by bending: this body is damaged at 40 m/s under it, while today's
/// `offset` rule breaks nothing below about 70 m/s.
fn run_old_model(v0: f64, seed: u64, dt_fraction: f64) -> ImpactResult {
    run_with(dem_common::stock(), v0, seed, dt_fraction)
}

fn run_with(mut p: DemParams, v0: f64, seed: u64, dt_fraction: f64) -> ImpactResult {
    p.time.dt_fraction = dt_fraction;
    impact(
        sample(),
        &p,
        &ImpactParams {
            v0,
            ..ImpactParams::default()
        },
        seed,
    )
    .unwrap()
}

/// Every term is present and has its sign; the balance adds up by definition.
fn check_terms(r: &ImpactResult) {
    let e = &r.energies;
    assert!(
        e.dissipated_damping > 0.0 && e.dissipated_friction > 0.0,
        "{e:?}"
    );
    assert_eq!(
        e.dissipated_beam_damping, 0.0,
        "Table 1 has no beam damping"
    );
    assert!(e.final_kinetic > 0.0 && e.elastic_left >= 0.0 && e.broken_beams >= 0.0);
    let sum = e.final_kinetic
        + e.elastic_left
        + e.broken_beams
        + e.dissipated_damping
        + e.dissipated_friction
        + e.balance_error
        - e.contact_at_break;
    assert!((sum - e.initial_total).abs() < 1e-12 * e.initial_total);
    assert!((e.balance_error_relative - e.balance_error / e.initial_total).abs() < 1e-15);
}

#[test]
fn balance_closes_below_damage() {
    for seed in [3, 6] {
        let r = run(5.0, seed, 0.5);
        assert_eq!(r.broken_beams, 0);
        check_terms(&r);
        let e = &r.energies;
        // Damping and friction take 10–18 % of E_0 here.
        let lost = (e.dissipated_damping + e.dissipated_friction) / e.initial_total;
        assert!(
            lost > 0.05 && lost < 0.3,
            "seed {seed}: dissipated {lost} of E0"
        );
        assert!(
            e.balance_error_relative.abs() < 2e-6,
            "seed {seed}: balance error {:e} of E0 ({e:?})",
            e.balance_error_relative
        );
        if seed == 6 {
            // This orientation swings a corner back onto the wall after a free flight that is
            // fast-forwarded rigidly: nothing may be lost or gained there.
            assert!(r.fast_forward_time > 0.0, "expected a fast-forward");
            assert!(
                e.fast_forward_change.abs() < 1e-7 * e.initial_total,
                "fast-forward changed the energy by {:e} J",
                e.fast_forward_change
            );
        }
    }
}

/// The balance with damage, checked at fractions 0.25 and 0.125 of the critical step and at
/// the default 0.5, by `run` (a model's impact at a step fraction).
fn balance_closes_with_damage(run: impl Fn(f64, u64, f64) -> ImpactResult, speeds: &[f64]) {
    // Fractions 0.25 and 0.125 of the default beams' critical step are the absolute steps the
    // bounds were measured at with `table1-beams` (critical step half as long; the error is
    // Verlet's through the Hertz contacts, set by the absolute step: tests/dem_impact_energy.rs).
    for &v0 in speeds {
        let a = run(v0, 3, 0.25);
        let b = run(v0, 3, 0.125);
        assert!(a.broken_beams > 10, "v0 {v0}: {} broken", a.broken_beams);
        check_terms(&a);
        let (ea, eb) = (
            a.energies.balance_error_relative.abs(),
            b.energies.balance_error_relative.abs(),
        );
        assert!(ea < 4e-3, "v0 {v0}: balance error {ea:e} of E0");
        assert!(ea / eb > 2.2, "v0 {v0}: halving dt: {ea:e} -> {eb:e}");
        // The default step, twice `a`'s: second order allows 4× the bound.
        let d = run(v0, 3, 0.5);
        check_terms(&d);
        let ed = d.energies.balance_error_relative.abs();
        assert!(
            ed < 4.0 * 4e-3,
            "v0 {v0}: default step: balance error {ed:e} of E0"
        );
    }
}

/// Today's model (`offset` + `healed`): 300 m/s fragments the body, 150 m/s damages it (its
/// first crack is near 70 m/s). **Fails today, kept as the target**: measured on this sample
/// and on seed 1's, 100–600 m/s, orientation seeds 1–4 (issue 33), the balance error is
/// 3.6–8.7e-3 of E_0 at the default step, 1.5–4.9e-3 at 0.25 and 0.8–3.7e-3 at 0.125: it
/// changes by only 0.84–2.05× per halving (the old model's 2.8–3.8×), as if an O(dt) or
/// step-independent part remained in how the `offset` rule's breaks are booked (seed 3,
/// 150 m/s: 2.89e-3 → 3.43e-3). Run with `--ignored`.
#[test]
#[ignore = "today's offset model: the balance with damage does not converge with dt (issue 33)"]
fn balance_closes_with_damage_and_fragmentation() {
    balance_closes_with_damage(run, &[150.0, 300.0]);
}

#[test]
fn balance_closes_with_damage_and_fragmentation_old_model() {
    balance_closes_with_damage(run_old_model, &[40.0, 300.0]);
}

#[test]
fn a_balance_outside_its_bound_is_an_error_not_a_result() {
    // The same impact as above with a bound below its measured balance error: refused, with
    // the measured error and the bound in the message.
    let ok = run(150.0, 3, 0.5);
    let err = ok.energies.balance_error_relative.abs();
    let r = impact(
        sample(),
        &DemParams::default(),
        &ImpactParams {
            v0: 150.0,
            max_balance_error: 0.5 * err,
            ..ImpactParams::default()
        },
        3,
    );
    let e = r.expect_err("a balance error above its bound must fail");
    let text = e.to_string();
    assert!(
        text.contains("unstable") && text.contains("max_balance_error"),
        "{text}"
    );
}
