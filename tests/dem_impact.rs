//! Single impacts of a small packed sample (300 spheres, `dem pack` defaults) on the wall.
//!
//! Expected physics:
//! * well below the onset of damage (v0 = 2 m/s; the onset of this sample is ≈ 14 m/s) no beam
//!   breaks, the body leaves the wall with `0 < e < 1` (damped Hertz contacts with γ_n = 0.25
//!   and friction dissipate; an oblique hit also turns translation into spin, so `e` is well
//!   below the single-sphere value) and loses kinetic energy;
//! * far above the fragmentation velocity (v0 = 1000 m/s) the body shatters: the largest
//!   fragment holds less than 5 % of the mass;
//! * fragment masses always sum to 1 (to round-off: 1e-12);
//! * the stop criterion ends every run and never too early: stepping the final state on for
//!   1,500 more steps (≈ 75 µs, several times the contact duration) no particle touches the
//!   wall again and the fragment masses do not change.

mod dem_common;

use attrition::dem::dynamics::world::DemWorld;
use attrition::dem::impact::fragments::fragments_of;
use attrition::dem::impact::{impact, impact_with, ImpactParams, StopReason};
use attrition::dem::params::DemParams;
use attrition::dem::solid::sample::Sample;
use std::sync::OnceLock;

fn sample() -> &'static Sample {
    static S: OnceLock<Sample> = OnceLock::new();
    S.get_or_init(|| dem_common::packed(300, 1))
}

fn ip(v0: f64) -> ImpactParams {
    ImpactParams {
        v0,
        ..ImpactParams::default()
    }
}

#[test]
fn below_onset_nothing_breaks_and_the_body_rebounds() {
    let dem = DemParams::default();
    for seed in [1, 2, 3] {
        let r = impact(sample(), &dem, &ip(2.0), seed).unwrap();
        assert_eq!(r.broken_beams, 0, "seed {seed}");
        assert_eq!(r.n_fragments, 1);
        assert_eq!(r.m_1st, 1.0);
        assert_eq!(r.m_2nd, 0.0);
        assert!(
            r.restitution > 0.02 && r.restitution < 1.0,
            "seed {seed}: restitution {}",
            r.restitution
        );
        let e = &r.energies;
        assert!(e.final_kinetic < e.initial_kinetic);
        assert!(
            e.dissipated_damping > 0.0 && e.dissipated_friction > 0.0,
            "{e:?}"
        );
        assert_eq!(r.stop, StopReason::Rebound);
    }
}

#[test]
fn far_above_fragmentation_the_body_shatters() {
    let r = impact(sample(), &DemParams::default(), &ip(1000.0), 4).unwrap();
    assert!(r.m_1st < 0.05, "m_1st = {}", r.m_1st);
    assert!(r.n_fragments > 200, "{} fragments", r.n_fragments);
    let sum: f64 = r.fragments.iter().sum();
    assert!((sum - 1.0).abs() < 1e-12, "sum {sum}");
}

#[test]
fn fragment_masses_sum_to_one_and_are_sorted() {
    let mut last: Option<(f64, usize, usize)> = None;
    for v0 in [60.0, 100.0, 150.0] {
        // One orientation for all speeds: damage grows with the impact energy.
        let r = impact(sample(), &DemParams::default(), &ip(v0), 5).unwrap();
        let sum: f64 = r.fragments.iter().sum();
        assert!((sum - 1.0).abs() < 1e-12, "v0 {v0}: sum {sum}");
        assert!(r.fragments.windows(2).all(|w| w[0] >= w[1]));
        assert_eq!(r.fragments.len(), r.n_fragments);
        assert_eq!(r.m_1st, r.fragments[0]);
        assert_eq!(r.m_2nd, r.fragments.get(1).copied().unwrap_or(0.0));
        assert!(r.broken_beams > 0, "v0 {v0} should break beams");
        // The physics: a faster hit of the same body in the same orientation breaks more
        // beams, leaves a smaller largest fragment and more fragments.
        if let Some((m1, broken, n)) = last {
            assert!(
                r.broken_beams > broken,
                "v0 {v0}: {} <= {broken} broken",
                r.broken_beams
            );
            assert!(r.m_1st <= m1, "v0 {v0}: m_1st {} > {m1}", r.m_1st);
            assert!(
                r.n_fragments >= n,
                "v0 {v0}: {} < {n} fragments",
                r.n_fragments
            );
        }
        last = Some((r.m_1st, r.broken_beams, r.n_fragments));
    }
}

#[test]
fn the_stop_criterion_never_stops_while_the_rebound_goes_on() {
    let dem = DemParams::default();
    for (v0, seed) in [(2.0, 11), (5.0, 12), (20.0, 13), (60.0, 14)] {
        let mut last: Option<DemWorld> = None;
        let r = impact_with(
            &attrition::dem::impact::specimen::Specimen::new(sample(), &dem).unwrap(),
            &ip(v0),
            seed,
            |w| last = Some(w.clone()),
        )
        .unwrap();
        let mut w = last.unwrap();
        assert_eq!(w.step, r.steps);
        let before = fragments_of(&w).mass_fractions;
        for _ in 0..1500 {
            let info = w.step();
            assert_eq!(
                info.wall_contacts,
                0,
                "v0 {v0}: a particle touched the wall {} steps after the stop",
                w.step - r.steps
            );
        }
        assert_eq!(fragments_of(&w).mass_fractions, before, "v0 {v0}");
    }
}

#[test]
fn the_step_cap_is_an_error_not_a_silent_stop() {
    let p = ImpactParams {
        max_steps: 20,
        ..ip(5.0)
    };
    let e = impact(sample(), &DemParams::default(), &p, 1).unwrap_err();
    assert!(e.to_string().contains("max_steps = 20"), "{e}");
    // It says what keeps the run going: the body, still moving toward the wall, and what the
    // fast-forward sees.
    let s = e.to_string();
    assert!(
        s.contains("a fragment of") && s.contains("fast-forward:"),
        "{s}"
    );
}

#[test]
fn bad_impact_speed_is_named() {
    for v in [0.0, -3.0, f64::NAN] {
        let e = impact(sample(), &DemParams::default(), &ip(v), 1).unwrap_err();
        assert!(e.to_string().contains("v0"), "{e}");
    }
}

#[test]
fn fast_forward_agrees_with_the_full_free_flight() {
    // The same low-speed impact (a spinning body that swings back onto the wall) with the
    // free flight simulated step by step and fast-forwarded rigidly: same outcome, restitution
    // within 3 % (measured 1 %: the internal vibrations are carried along frozen in phase),
    // far fewer steps.
    let dem = DemParams::default();
    let full = impact(
        sample(),
        &dem,
        &ImpactParams {
            fast_forward: false,
            ..ip(5.0)
        },
        1,
    )
    .unwrap();
    let fast = impact(sample(), &dem, &ip(5.0), 1).unwrap();
    assert!(
        fast.fast_forward_time > 0.0,
        "this impact should fast-forward"
    );
    assert_eq!(full.broken_beams, fast.broken_beams);
    assert!(
        (fast.restitution - full.restitution).abs() < 0.03 * full.restitution,
        "restitution {} vs {}",
        fast.restitution,
        full.restitution
    );
    assert!(
        fast.steps * 2 < full.steps,
        "{} vs {}",
        fast.steps,
        full.steps
    );
}
