//! The end rules of an impact (`[impact] end`, issue 32 item 1): `rebound` (every fragment
//! clear of the wall, the default) and `partition` (the fragments can no longer change).
//!
//! What must hold:
//! * the partition rule does not change the dynamics, it only stops earlier: on the same
//!   seed its run is the rebound run cut short, so it takes at most as many steps, breaks at
//!   most as many beams, and when it broke as many its fragments are the rebound's, mass for
//!   mass, and its last break is at the same step;
//! * its energy account still closes (the balance is a state function of the step it ends);
//! * the default writes no new field into a study's `params.toml` (the records of studies
//!   run before it existed read and resume unchanged), and a misspelt rule is refused with
//!   the allowed names.

mod dem_common;

use attrition::dem::impact::{impact, ImpactEnd, ImpactParams, StopReason};
use attrition::dem::params::DemParams;
use attrition::dem::solid::sample::Sample;
use std::sync::OnceLock;

fn sample() -> &'static Sample {
    static S: OnceLock<Sample> = OnceLock::new();
    S.get_or_init(|| dem_common::packed(300, 1))
}

/// The rule with its approach guard loosened to `v0` (every particle may fall back at up to
/// the impact speed): with the default 0.1 it seldom ends a run of this body (a hit sets it
/// spinning), and what is tested here (a cut-short run of the same dynamics) holds whatever
/// the settings.
fn ip(v0: f64, end: ImpactEnd) -> ImpactParams {
    ImpactParams {
        v0,
        end,
        partition_approach: 1.0,
        ..ImpactParams::default()
    }
}

#[test]
fn the_partition_rule_is_the_rebound_run_cut_short() {
    // The default model breaks this body from ≈ 70 m/s on (tests/dem_common::stock).
    let dem = DemParams::default();
    let mut partition_ends = 0;
    let mut same = 0;
    for v0 in [90.0, 120.0] {
        for seed in [1, 2, 3, 4] {
            let r = impact(sample(), &dem, &ip(v0, ImpactEnd::Rebound), seed).unwrap();
            let p = impact(sample(), &dem, &ip(v0, ImpactEnd::Partition), seed).unwrap();
            let at = format!("v0 {v0} seed {seed}");
            assert_ne!(r.stop, StopReason::Partition, "{at}");
            assert!(p.steps <= r.steps, "{at}: {} > {}", p.steps, r.steps);
            assert!(p.broken_beams <= r.broken_beams, "{at}");
            assert!(
                r.broken_beams > 0,
                "{at}: nothing broke, the test sees nothing"
            );
            assert!(
                r.last_break_step > 0 && r.last_break_step <= r.steps,
                "{at}"
            );
            if p.stop == StopReason::Partition {
                partition_ends += 1;
            }
            if p.broken_beams == r.broken_beams {
                same += 1;
                assert_eq!(p.fragments, r.fragments, "{at}");
                assert_eq!(p.n_fragments, r.n_fragments, "{at}");
                assert_eq!(p.last_break_step, r.last_break_step, "{at}");
            }
            let bound = ImpactParams::default().max_balance_error;
            assert!(
                p.energies.balance_error_relative.abs() < bound,
                "{at}: {:?}",
                p.energies
            );
        }
    }
    assert!(partition_ends > 0, "the partition rule never ended a run");
    assert!(same > 0, "no run kept the rebound's fragments");
}

#[test]
fn the_default_end_writes_nothing_new_and_a_bad_name_is_refused() {
    let text = toml::to_string(&ImpactParams::default()).unwrap();
    assert!(!text.contains("end"), "{text}");
    assert!(!text.contains("partition"), "{text}");
    let p = ImpactParams {
        end: ImpactEnd::Partition,
        ..ImpactParams::default()
    };
    let text = toml::to_string(&p).unwrap();
    assert!(text.contains("end = \"partition\""), "{text}");
    let back: ImpactParams = toml::from_str(&text).unwrap();
    assert_eq!(back, p);
    assert_eq!(ImpactEnd::parse_flag("partition"), Ok(ImpactEnd::Partition));
    let e = ImpactEnd::parse_flag("partiton").unwrap_err();
    assert!(e.contains("'rebound'") && e.contains("'partition'"), "{e}");
    let bad = ImpactParams {
        partition_load_ratio: 1.5,
        ..p
    };
    let e = bad.validate().unwrap_err();
    assert_eq!(e.field, "partition_load_ratio", "{e}");
}
