//! Exact identities of the fixed-normal polytope (docs/gcf.md):
//! `Σω = 4π`; Euler's identity `Σ_j (∂A_i/∂h_j) h_j = 2A_i`; the exact Jacobian against
//! central finite differences; `V = (1/3) Σ h_i A_i` against the volume of the convex hull of
//! the vertices (an independent construction).

use attrition::flow::gcf::polytope::{hull_volume, rounded_cuboid_support, Geometry};
use attrition::flow::gcf::PolytopeParams;
use attrition::flow::gcf::{initial_flow, run, FaceShare, GcfParams, NormalSet};
use std::f64::consts::PI;

#[test]
fn gauss_image_shares_sum_to_four_pi() {
    for n in [30usize, 200, 2000, 8000] {
        for share in [FaceShare::Voronoi, FaceShare::Zero] {
            let s = NormalSet::fibonacci(n, share).unwrap();
            let sum: f64 = s.omega.iter().sum();
            // A sum of O(n) spherical triangles, each exact to rounding: 1e-11 is ~100 ulp of 4π·n.
            assert!((sum - 4.0 * PI).abs() < 1e-11, "n={n} {share:?}: {sum}");
            // Quasi-uniform: every share within a factor 2 of the mean.
            let mean = 4.0 * PI / (s.len() - if share == FaceShare::Zero { 6 } else { 0 }) as f64;
            for &w in &s.omega[6..] {
                assert!(
                    w > 0.5 * mean && w < 2.0 * mean,
                    "n={n}: share {w} vs mean {mean}"
                );
            }
        }
    }
}

fn initial(n: usize) -> (Vec<attrition::math::Vec3>, Vec<f64>, Geometry) {
    let s = NormalSet::fibonacci(n, FaceShare::Voronoi).unwrap();
    let h = rounded_cuboid_support(&s.n, [1.4, 1.2, 1.0], 0.01);
    let (_, g) = Geometry::from_scratch(&s.n, &h).unwrap();
    (s.n, h, g)
}

#[test]
fn euler_identity_and_volume_on_the_rounded_cuboid() {
    let (_n, h, g) = initial(600);
    assert_eq!(g.active_count(), h.len(), "every normal must be a facet");
    let sums = g.euler_sums(&h);
    let amax = g.area.iter().copied().fold(0.0, f64::max);
    for (i, (s, a)) in sums.iter().zip(&g.area).enumerate() {
        // Both sides are sums of O(10) terms of size ≤ amax: rounding error ≲ 1e-13 amax.
        assert!(
            (s - 2.0 * a).abs() < 1e-11 * amax,
            "facet {i}: Σ J_ij h_j = {s}, 2A = {}",
            2.0 * a
        );
    }
    let v = g.volume(&h);
    let vh = hull_volume(&g.vertices).unwrap();
    assert!((v - vh).abs() < 1e-12 * v, "{v} vs hull {vh}");
    // The rounded cuboid: V = abc − (edge and corner deficit) ≈ 1.68 − O(r).
    assert!((v - 1.68).abs() < 0.01, "{v}");
}

#[test]
fn jacobian_matches_central_differences() {
    let (n, h, g) = initial(300);
    let (diag, off) = g.jacobian();
    // A few facets and their neighbours; step 1e-7 of the size: the O(ε²) truncation and the
    // O(u/ε) rounding are both ≲ 1e-8 relative.
    let eps = 1e-7;
    let area_at = |hh: &[f64]| {
        let (_, gg) = Geometry::from_scratch(&n, hh).unwrap();
        gg.area
    };
    for &j in &[0usize, 7, 50, 123, 299] {
        let mut hp = h.clone();
        let mut hm = h.clone();
        hp[j] += eps;
        hm[j] -= eps;
        let (ap, am) = (area_at(&hp), area_at(&hm));
        for i in 0..h.len() {
            let fd = (ap[i] - am[i]) / (2.0 * eps);
            let exact = if i == j {
                diag[i]
            } else {
                off.iter()
                    .find(|e| (e.0 as usize, e.1 as usize) == (i.min(j), i.max(j)))
                    .map_or(0.0, |e| e.2)
            };
            let scale = diag[j].abs().max(1e-3);
            assert!(
                // Measured max 1.0e-8 (the O(ε²) + O(u/ε) FD error above): 5e-8.
                (fd - exact).abs() < 5e-8 * scale,
                "dA_{i}/dh_{j}: exact {exact}, finite difference {fd}"
            );
        }
    }
}

#[test]
fn identities_hold_along_a_run() {
    // Mid-run states: rerun to several μ and check the identities there.
    for mu_max in [0.2, 0.6] {
        let p = GcfParams {
            mu_max,
            polytope: PolytopeParams {
                cap_density: 1.0,
                normals: 400,
                ..Default::default()
            },
            ..Default::default()
        };
        let r = run(&p).unwrap();
        assert!(r.samples.last().unwrap().mu >= mu_max);
        let f = r.final_flow.unwrap();
        let g = &f.geom;
        let amax = g.area.iter().copied().fold(0.0, f64::max);
        for (i, (s, a)) in g.euler_sums(&f.h).iter().zip(&g.area).enumerate() {
            if g.active[i] {
                assert!((s - 2.0 * a).abs() < 1e-11 * amax, "mu {mu_max}, facet {i}");
            }
        }
        let v = f.volume();
        let vh = hull_volume(&g.vertices).unwrap();
        assert!((v - vh).abs() < 1e-12 * v, "{v} vs hull {vh}");
        // The fresh hull of the dual points has the same active set as the repaired one.
        let (_, fresh) = Geometry::from_scratch(&f.normals.n, &f.h).unwrap();
        assert_eq!(fresh.active, g.active);
        for (a, b) in fresh.area.iter().zip(&g.area) {
            assert!((a - b).abs() < 1e-12 * amax);
        }
        let _ = initial_flow(&p).unwrap();
    }
}
