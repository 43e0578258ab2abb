//! Embedded curves stay embedded (Gage–Hamilton, Grayson): no sampled curve of a non-convex
//! input ever self-intersects (checked independently with
//! `shape::polygon::first_self_intersection`), for BGN and the explicit scheme (the
//! crystalline scheme needs convex input).

use attrition::flow::csf::{run, CsfParams, InitialShape, RunOptions, Scheme};
use attrition::shape::polygon::first_self_intersection;

/// A comb: a rectangle with two deep slots, narrow fingers (non-convex, three reentrant pairs).
fn comb() -> InitialShape {
    InitialShape::Polygon {
        vertices: vec![
            [0.0, 0.0],
            [3.0, 0.0],
            [3.0, 2.0],
            [2.4, 2.0],
            [2.4, 0.5],
            [1.8, 0.5],
            [1.8, 2.0],
            [1.2, 2.0],
            [1.2, 0.5],
            [0.6, 0.5],
            [0.6, 2.0],
            [0.0, 2.0],
        ],
    }
}

#[test]
fn non_convex_curves_stay_embedded() {
    let l = InitialShape::Polygon {
        vertices: vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ],
    };
    for shape in [l, comb()] {
        for scheme in [Scheme::Bgn, Scheme::Explicit] {
            let p = CsfParams {
                scheme,
                vertices: 160,
                dt_max: 1e-4,
                sample_dmu: 0.01,
                ..Default::default()
            };
            let opts = RunOptions {
                record_curves: true,
                ..Default::default()
            };
            let r = run(&shape, &p, opts).unwrap();
            assert!(r.curves.len() > 50);
            for (k, c) in r.curves.iter().enumerate() {
                assert_eq!(
                    first_self_intersection(c),
                    None,
                    "{scheme:?}: sample {k} (μ = {}) self-intersects",
                    r.samples[k].mu
                );
            }
            // And it becomes round.
            assert!(r.samples.last().unwrap().shape.r > 0.995);
        }
    }
}
