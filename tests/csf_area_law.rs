//! `dA/dt = −2π` for every simple closed curve (the curvature integrates to the turning
//! number 2π): rectangle, regular hexagon and a non-convex L-shaped polygon, each scheme that
//! applies. The measured rate is the least-squares slope of `A(t)` over the whole run.
//!
//! Error budget (rectangle-like curves, run to μ = 0.95):
//! * BGN (here with its order-1, backward-Euler-type step): time error ≈ 3·dt_max (the area defect of a step is
//!   `≈ π τ²/r²`, integrated to μ = 0.95), and semi-discrete `dA/dt = −Σ 2tan(θ_j/2)` ≈
//!   `−2π − (2π)³/(12M²)`, i.e. relative `+3.3/M²`, of the opposite sign.
//! * explicit: semi-discrete `−Σ sin θ_j`, relative `−6.6/M²`, plus an O(dt) forward-Euler error.
//! * crystalline: the semi-discrete law is exact (`Σ Δθ_i = 2π`); only the O(dt) time error
//!   of its linearly implicit Euler step remains.
//!
//! With M = 100 and dt_max = 1e-4 the bounds are ≈ 6e-4 (BGN, two terms of opposite sign),
//! ≈ 1e-3 (explicit, same sign), ≈ 1.2e-4 (crystalline, measured 1.24e-3·dt_max/1e-3); the
//! tolerances below are ≈ 1.5–2.5× those. Measured (2026-12): BGN 2.4e-4, explicit 9.9e-4,
//! crystalline 1.24e-4 on the rectangle.

use attrition::flow::csf::{run, CsfError, CsfParams, InitialShape, RunOptions, Scheme};
use std::f64::consts::PI;

fn rel_error(shape: &InitialShape, scheme: Scheme, m: usize, dt_max: f64) -> f64 {
    let p = CsfParams {
        scheme,
        bgn_order: 1,
        vertices: m,
        dt_max,
        ..Default::default()
    };
    let r = run(shape, &p, RunOptions::default()).unwrap();
    assert!(r.summary.mu_end >= 0.95 - 1e-9);
    let rate = r
        .summary
        .area_rate
        .expect("a run to mu = 0.95 measures its rate");
    let e = (rate + 2.0 * PI).abs() / (2.0 * PI);
    eprintln!(
        "{:?} {:?} M={m} dt_max={dt_max}: dA/dt = {rate} (rel. error {e:.3e})",
        shape_name(shape),
        scheme,
    );
    e
}

fn shape_name(s: &InitialShape) -> &'static str {
    match s {
        InitialShape::Rect { .. } => "rect",
        InitialShape::Ngon { .. } => "ngon",
        InitialShape::Polygon { .. } => "polygon",
    }
}

fn l_shape() -> InitialShape {
    InitialShape::Polygon {
        vertices: vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ],
    }
}

#[test]
fn rectangle_area_rate_is_minus_two_pi() {
    let rect = InitialShape::default();
    assert!(rel_error(&rect, Scheme::Bgn, 100, 1e-4) < 1.2e-3);
    assert!(rel_error(&rect, Scheme::Explicit, 100, 1e-4) < 1.5e-3);
    assert!(rel_error(&rect, Scheme::Crystalline, 100, 1e-4) < 3e-4);
}

/// The default run (BGN with BDF2 in time, M = 300, dt_max = 1e-3): the time error is
/// O(dt²) ≲ 1e-5 and the spatial error dominates — measured 5.6e-5 (it falls like ≈ M^-1.7 on
/// the rectangle: 1.2e-4, 5.6e-5, 3.4e-5 at M = 200, 300, 400).
#[test]
fn default_run_meets_the_area_law_to_1e_4() {
    let r = run(
        &InitialShape::default(),
        &CsfParams::default(),
        RunOptions::default(),
    )
    .unwrap();
    let e = r.summary.area_rate_rel_error.unwrap();
    eprintln!(
        "default run: rel. area-law error {e:.3e}, {} steps",
        r.summary.steps
    );
    assert!(e < 1e-4, "{e}");
}

#[test]
fn hexagon_area_rate_is_minus_two_pi() {
    let hex = InitialShape::Ngon { n: 6, radius: 1.0 };
    assert!(rel_error(&hex, Scheme::Bgn, 96, 1e-4) < 1.2e-3);
    assert!(rel_error(&hex, Scheme::Explicit, 96, 1e-4) < 1.5e-3);
    assert!(rel_error(&hex, Scheme::Crystalline, 96, 1e-4) < 3e-4);
}

/// The L shape is not convex: its crystalline (fixed-normal) polygon does not exist, so that
/// scheme refuses it; BGN and explicit obey the law there too (the reentrant corner turns by
/// −π/2 and the turning still sums to 2π).
#[test]
fn non_convex_polygon_area_rate_is_minus_two_pi() {
    let l = l_shape();
    assert!(rel_error(&l, Scheme::Bgn, 120, 1e-4) < 1.2e-3);
    assert!(rel_error(&l, Scheme::Explicit, 120, 1e-4) < 1.5e-3);
    let p = CsfParams {
        scheme: Scheme::Crystalline,
        ..Default::default()
    };
    assert_eq!(
        run(&l, &p, RunOptions::default()).unwrap_err(),
        CsfError::NotConvex
    );
}

/// The crystalline scheme has no spatial error in the area law, so its error is the time
/// error alone and must halve with the step (first order).
#[test]
fn crystalline_area_law_error_is_first_order_in_dt() {
    let rect = InitialShape::default();
    let e1 = rel_error(&rect, Scheme::Crystalline, 64, 4e-4);
    let e2 = rel_error(&rect, Scheme::Crystalline, 64, 2e-4);
    let order = (e1 / e2).log2();
    eprintln!("crystalline area-law order in dt: {order:.3}");
    assert!((order - 1.0).abs() < 0.2, "{order}");
}
