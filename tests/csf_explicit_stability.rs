//! The explicit scheme's stability bound `dt ≤ h²/2` (h the minimum edge length), both sides:
//! * just below (explicit_cfl = 0.95, i.e. every step 0.95·h²/2): stable and accurate — the
//!   area law holds to its O(1/M²) + O(dt) error;
//! * just above (1.05·h²/2): refused up front with a message naming dt and h²/2;
//! * forced just above (`check_stability = false`): the zig-zag mode grows by
//!   |1 − 4dt/h²| = 1.1 per step and the blow-up is detected as `Unstable` — never a series of
//!   garbage.

use attrition::flow::csf::curve::{initial_polygon, min_edge, resample_keep_corners};
use attrition::flow::csf::{run, CsfError, CsfParams, InitialShape, RunOptions, Scheme};
use std::f64::consts::PI;

const M: usize = 60;

fn h0() -> f64 {
    let c = initial_polygon(&InitialShape::default()).unwrap();
    min_edge(&resample_keep_corners(&c, M).unwrap())
}

#[test]
fn just_below_the_bound_is_stable_and_accurate() {
    let p = CsfParams {
        scheme: Scheme::Explicit,
        vertices: M,
        explicit_cfl: 0.95,
        dt_max: 1.0, // the stability cap decides
        ..Default::default()
    };
    let r = run(&InitialShape::default(), &p, RunOptions::default()).unwrap();
    // Semi-discrete −Σ sin θ_j: relative (2π)²/(6M²) = 6.6/M²; forward Euler's area defect
    // per step ≈ τ/(2r²) relative with τ = 0.95·h²/2, h = 2πr/M: 9.4/M². Both slow the
    // area loss: 16/M² ≈ 4.4e-3 at M = 60 (measured 4.2e-3); tolerance 1.5×.
    let e = (r.summary.area_rate.unwrap() + 2.0 * PI).abs() / (2.0 * PI);
    eprintln!(
        "cfl 0.95: {} steps, rel. area-law error {e:.3e}",
        r.summary.steps
    );
    assert!(e < 1.5 * 16.0 / (M * M) as f64, "{e}");
    assert!(r.samples.last().unwrap().shape.r > 0.999);
}

#[test]
fn just_above_the_bound_is_refused_up_front() {
    let h = h0();
    for p in [
        CsfParams {
            scheme: Scheme::Explicit,
            vertices: M,
            explicit_cfl: 1.05,
            ..Default::default()
        },
        CsfParams {
            scheme: Scheme::Explicit,
            vertices: M,
            dt: Some(1.05 * 0.5 * h * h),
            ..Default::default()
        },
    ] {
        let e = run(&InitialShape::default(), &p, RunOptions::default()).unwrap_err();
        match &e {
            CsfError::StabilityBound { dt, bound, t, .. } => {
                assert!((dt / bound - 1.05).abs() < 1e-12);
                assert!((bound - 0.5 * h * h).abs() < 1e-15);
                assert_eq!(*t, 0.0);
            }
            other => panic!("expected StabilityBound, got {other:?}"),
        }
        let msg = e.to_string();
        assert!(msg.contains("dt = ") && msg.contains("h²/2 = "), "{msg}");
    }
}

#[test]
fn forced_run_above_the_bound_blows_up_and_is_detected() {
    let h = h0();
    let p = CsfParams {
        scheme: Scheme::Explicit,
        vertices: M,
        dt: Some(1.05 * 0.5 * h * h),
        ..Default::default()
    };
    let opts = RunOptions {
        check_stability: false,
        ..Default::default()
    };
    match run(&InitialShape::default(), &p, opts) {
        Err(CsfError::Unstable { t, step, reason }) => {
            eprintln!("detected at step {step}, t = {t:.4}: {reason}");
            assert!(step < 2000);
        }
        other => panic!("expected Unstable, got {other:?}"),
    }
    // Forced (unchecked) just below the bound, each step 0.95·h²/2 of the current curve: no
    // false alarm. (A *fixed* step 0.95·h0²/2 is not "below the bound" for long: the first step
    // moves each corner vertex by ≈ 0.67 h along its diagonal, the corner edges shrink to
    // ≈ 0.7 h and the same dt is then ≈ 1.9× their bound — the detector rightly fires.)
    let p = CsfParams {
        dt: None,
        explicit_cfl: 0.95,
        dt_max: 1.0,
        ..p
    };
    let r = run(&InitialShape::default(), &p, opts).unwrap();
    assert!(r.summary.mu_end >= 0.95 - 1e-9);
}
