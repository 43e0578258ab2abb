//! The vertex-mesh scheme: discrete Gauss–Bonnet makes its volume rate exactly `−4π`; its
//! mesh failures (tangling near the corners) are detected and reported; where it is valid it
//! agrees with the polytope scheme on the shape (area, projected circularity).

use attrition::flow::gcf::mesh::run_mesh_partial;
use attrition::flow::gcf::MeshParams;
use attrition::flow::gcf::PolytopeParams;
use attrition::flow::gcf::{run, GcfError, GcfParams, Scheme};
use std::f64::consts::PI;

fn mesh(m: usize, cfl: f64, mu_max: f64) -> GcfParams {
    GcfParams {
        scheme: Scheme::Mesh,
        mu_max,
        mesh: MeshParams {
            subdivisions: m,
            cfl,
        },
        ..Default::default()
    }
}

#[test]
fn volume_rate_is_four_pi_while_the_mesh_is_valid() {
    let (r, _) = run_mesh_partial(&mesh(8, 0.05, 0.3)).unwrap();
    for &q in &r.volume_rate {
        // Σ_v δ_v = 4π on a closed genus-0 mesh, to rounding of O(V) angles.
        assert!((q + 4.0 * PI).abs() < 1e-9, "{q}");
    }
    // Explicit Euler: the volume defect is first order in Δt; with vertices moving ≤ 5 % of
    // an edge per step it stays below 1 % of V0.
    let v0 = r.samples[0].volume;
    for s in &r.samples {
        let d = (s.volume - (v0 - 4.0 * PI * s.t)).abs() / v0;
        assert!(d < 0.01, "t = {}: defect {d}", s.t);
    }
}

#[test]
fn tangling_is_detected_and_reported() {
    // A fine mesh with large steps folds over near a corner early.
    let p = mesh(24, 0.2, 0.95);
    match run(&p) {
        Err(GcfError::MeshFailure { mu, reason, .. }) => {
            assert!(
                reason.contains("tangled") || reason.contains("depletion"),
                "{reason}"
            );
            assert!(mu < 0.5, "{mu}");
        }
        other => panic!(
            "expected a mesh failure, got {:?}",
            other.map(|r| r.samples.len())
        ),
    }
}

#[test]
fn schemes_agree_where_both_are_valid() {
    let (m, failure) = run_mesh_partial(&mesh(12, 0.02, 0.1)).unwrap();
    assert!(failure.is_none(), "{failure:?}");
    let p = run(&GcfParams {
        mu_max: 0.1,
        polytope: PolytopeParams {
            cap_density: 1.0,
            normals: 1000,
            ..Default::default()
        },
        ..Default::default()
    })
    .unwrap();
    let at = |s: &[attrition::flow::gcf::GcfRow], mu: f64| {
        s[s.partition_point(|x| x.mu < mu).min(s.len() - 1)]
    };
    for mu in [0.02, 0.05, 0.09] {
        let (a, b) = (at(&m.samples, mu), at(&p.samples, mu));
        // Both resolutions have O(h) ~ 0.08 edge / ~ 6° normal spacing: the shape agrees to
        // about 1 % (measured differences: area 0.3–0.8 %, R < 0.004).
        assert!(
            (a.area - b.area).abs() < 0.015 * b.area,
            "mu {mu}: {} vs {}",
            a.area,
            b.area
        );
        assert!(
            (a.shape.r - b.shape.r).abs() < 0.01,
            "mu {mu}: R {} vs {}",
            a.shape.r,
            b.shape.r
        );
        // S/S0 is not compared: the schemes disagree on it by construction (0.39 vs 0.82 at
        // μ = 0.01, validation/gcf/RESULTS.md §4). The mesh counts a triangle as intact only
        // if all three vertices are still on a face plane, so every mesh cell touching the
        // moved edge region is lost at once (a strip one cell wide, ~1/12 of a side per
        // edge); the polytope's flat faces shrink continuously. The mesh value is
        // resolution-limited and below the polytope's.
        assert!(
            a.shape.s_over_s0 < b.shape.s_over_s0,
            "mu {mu}: S/S0 {} vs {}",
            a.shape.s_over_s0,
            b.shape.s_over_s0
        );
        // The polytope keeps the box exactly; the mesh does not: vertices next to the moved
        // corners get a negative angle defect (a discrete saddle) and move outward, bulging
        // the faces by ~0.2 % of the size (measured). A mesh artefact, bounded here.
        assert!((b.a - 1.4).abs() < 1e-12 && (b.c - 1.0).abs() < 1e-12);
        for (x, x0) in [(a.a, 1.4), (a.b, 1.2), (a.c, 1.0)] {
            assert!(
                x >= x0 - 1e-12 && x < x0 * 1.005,
                "mu {mu}: mesh extent {x} vs {x0}"
            );
        }
    }
}
