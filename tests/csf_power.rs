//! The power flows `V = κ^P` on the crystalline scheme (`CsfParams::power`): the circle law
//! `r^(P+1) = r0^(P+1) − (P+1) t` at several `P`, converging in the number of normals, and
//! the refusal of the schemes that are linear in `κ`.
//!
//! On the regular `M`-gon with its `M` side normals the crystalline flow is exactly
//! self-similar: every side has `Δθ = 2π/M` and `L = 2h tan(π/M)`, so
//! `dh/dt = −(c_M/h)^P` with `c_M = (π/M)/tan(π/M) = 1 − O(M⁻²)`, and
//! `h^(P+1) = h0^(P+1) − (P+1) c_M^P t`: the circle's law to `O(M⁻²)`, for every `P`.

use attrition::flow::csf::{run, CsfParams, InitialShape, RunOptions, Scheme};
use std::f64::consts::PI;

/// The inradius `h` of the run's polygon at every sample: `A = M h² tan(π/M)`.
fn law_error(power: f64, m: usize, exact_discrete: bool) -> f64 {
    let shape = InitialShape::Ngon { n: m, radius: 1.0 };
    let p = CsfParams {
        scheme: Scheme::Crystalline,
        vertices: m,
        power,
        mu_max: 0.9,
        dt_max: 2e-5,
        dt_life: 0.002,
        ..Default::default()
    };
    let r = run(&shape, &p, RunOptions::default()).unwrap();
    let tan = (PI / m as f64).tan();
    let cm = (PI / m as f64) / tan;
    let q = power + 1.0;
    let h = |area: f64| (area / (m as f64 * tan)).sqrt();
    let h0q = h(r.samples[0].area).powf(q);
    let rate = if exact_discrete { cm.powf(power) } else { 1.0 };
    r.samples
        .iter()
        .map(|s| (h(s.area).powf(q) - (h0q - q * rate * s.t)).abs() / h0q)
        .fold(0.0, f64::max)
}

#[test]
fn the_crystalline_polygon_follows_the_circle_law_and_converges_in_m() {
    for power in [0.5, 1.0, 1.5, 2.0] {
        // Against its own discrete law (c_M^P): only the time error (first order, small).
        let own = law_error(power, 64, true);
        // Against the circle's: O(M⁻²) from c_M, quartered on doubling M.
        let e: Vec<f64> = [16, 32, 64]
            .iter()
            .map(|&m| law_error(power, m, false))
            .collect();
        eprintln!("P = {power}: own-law error {own:e}; circle-law error at M = 16, 32, 64: {e:?}");
        assert!(own < 2e-4, "P = {power}: {own}");
        for w in e.windows(2) {
            let ratio = w[0] / w[1];
            assert!(
                ratio > 3.3 && ratio < 4.5,
                "P = {power}: second order in M expected, ratio {ratio} ({e:?})"
            );
        }
    }
}

#[test]
fn power_one_is_the_plain_scheme_and_other_schemes_refuse_a_power() {
    let shape = InitialShape::default();
    let p = CsfParams {
        scheme: Scheme::Crystalline,
        ..Default::default()
    };
    let r1 = run(&shape, &p, RunOptions::default()).unwrap();
    // Continuity at P = 1: the general-P arithmetic at P = 1 + 1e-9.
    let rp = run(
        &shape,
        &CsfParams {
            power: 1.0 + 1e-9,
            ..p.clone()
        },
        RunOptions::default(),
    )
    .unwrap();
    let (a, b) = (r1.samples.last().unwrap(), rp.samples.last().unwrap());
    assert!(
        (a.shape.b_over_a - b.shape.b_over_a).abs() < 1e-6,
        "{} {}",
        a.shape.b_over_a,
        b.shape.b_over_a
    );
    assert!((a.mu - b.mu).abs() < 1e-6);
    assert_eq!(r1.summary.area_rate_exact, Some(-2.0 * PI));
    assert_eq!(rp.summary.area_rate_exact, None);
    assert!(rp.summary.not_reported.contains_key("area_rate_exact"));
    for scheme in [Scheme::Bgn, Scheme::Explicit] {
        let e = CsfParams {
            scheme,
            power: 2.0,
            ..Default::default()
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(e.contains("power") && e.contains("crystalline"), "{e}");
    }
    let e = CsfParams {
        scheme: Scheme::Crystalline,
        power: 0.0,
        ..Default::default()
    }
    .validate()
    .unwrap_err()
    .to_string();
    assert!(e.contains("power") && e.contains("[0.1, 5]"), "{e}");
}
