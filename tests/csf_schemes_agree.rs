//! Two independent discretisations — BGN (parametric FEM, vertices move freely) and the
//! crystalline scheme (fixed normals, sides of the rectangle exactly flat) — agree on
//! `b/a(μ)` of the 1.4 × 1.2 rectangle at fine resolution, and on its bilinear break `μ*`.
//!
//! Tolerance: the crystalline curve is a K-gon with normals every 2π/K, so its extents differ
//! from the smooth curve's by `O(r (π/K)²)` relative ≈ 2.5e-4 for K = 200 at the end, and its
//! corners move at `O(1/K)` different speeds early on; BGN's error is O(h²) + O(dt). Measured
//! max |Δ(b/a)| at M = K = 200 is ≈ 1e-3 (the crystalline b/a starts rising a little later);
//! we require < 3e-3 for b/a and < 0.01 for μ*.

use attrition::flow::csf::{run, CsfParams, CsfRow, InitialShape, RunOptions, Scheme};

fn interp(s: &[CsfRow], mu: f64) -> f64 {
    let k = s.iter().position(|r| r.mu >= mu).unwrap();
    let (a, b) = (&s[k - 1], &s[k]);
    a.shape.b_over_a + (b.shape.b_over_a - a.shape.b_over_a) * (mu - a.mu) / (b.mu - a.mu)
}

#[test]
fn bgn_and_crystalline_agree_on_b_over_a() {
    let go = |scheme| {
        let p = CsfParams {
            scheme,
            vertices: 200,
            dt_max: 1e-4,
            ..Default::default()
        };
        run(&InitialShape::default(), &p, RunOptions::default()).unwrap()
    };
    let (b, c) = (go(Scheme::Bgn), go(Scheme::Crystalline));
    let mut worst: f64 = 0.0;
    for i in 1..90 {
        let mu = i as f64 * 0.01;
        worst = worst.max((interp(&b.samples, mu) - interp(&c.samples, mu)).abs());
    }
    let (mb, mc) = (
        b.summary.mu_star_bilinear.unwrap(),
        c.summary.mu_star_bilinear.unwrap(),
    );
    eprintln!("max |Δ b/a| = {worst:.3e}; μ* bgn {mb:.4}, crystalline {mc:.4}");
    assert!(worst < 3e-3, "{worst}");
    assert!((mb - mc).abs() < 0.01, "{mb} {mc}");
}
