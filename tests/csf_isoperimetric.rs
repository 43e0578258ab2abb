//! Gage (1983): for convex curves the isoperimetric ratio `P²/A` is non-increasing under the
//! curve-shortening flow (and `R = 4πA/P² → 1`). Checked on every sample of the rectangle and
//! the hexagon for all three schemes, allowing only round-off (1e-12 relative).
//!
//! BGN is checked with its backward-Euler-type step (order 1), which inherits the discrete
//! length decrease BGN prove for it. BDF2 is not monotonicity-preserving: near the round stage,
//! where P²/A creeps towards its discrete minimum `4M tan(π/M)`, it was measured to let P²/A
//! rise by ≈ 3e-10 relative between samples (hexagon, M = 96); it gets a 1e-8 allowance.

use attrition::flow::csf::{run, CsfParams, InitialShape, RunOptions, Scheme};

#[test]
fn isoperimetric_ratio_never_increases_for_convex_curves() {
    for shape in [
        InitialShape::default(),
        InitialShape::Ngon { n: 6, radius: 1.0 },
    ] {
        for (scheme, order, tol) in [
            (Scheme::Bgn, 1, 1e-12),
            (Scheme::Bgn, 2, 1e-8),
            (Scheme::Explicit, 1, 1e-12),
            (Scheme::Crystalline, 1, 1e-12),
        ] {
            let p = CsfParams {
                scheme,
                bgn_order: order,
                vertices: 96,
                dt_max: 1e-4,
                ..Default::default()
            };
            let r = run(&shape, &p, RunOptions::default()).unwrap();
            let q: Vec<f64> = r
                .samples
                .iter()
                .map(|s| s.perimeter * s.perimeter / s.area)
                .collect();
            for (k, w) in q.windows(2).enumerate() {
                assert!(
                    w[1] <= w[0] * (1.0 + tol),
                    "{scheme:?} (order {order}) {shape:?}: P²/A rose from {} to {} at sample {k}",
                    w[0],
                    w[1]
                );
            }
            let last = r.samples.last().unwrap().shape.r;
            assert!(last > 0.999, "{scheme:?}: R = {last} at μ = 0.95");
        }
    }
}
