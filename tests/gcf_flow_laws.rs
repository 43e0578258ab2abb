//! Exact laws of the Gauss curvature flow, checked on whole runs of the polytope scheme
//! (docs/gcf.md): `dV/dt = −4π` (Gauss–Bonnet), the sphere `r³ = r0³ − 3t` staying round,
//! the bounding box exactly constant while the faces that pin it have area (Hamilton's flat
//! sides), `S/S0` non-increasing, and independence of the initial rounding radius.

use attrition::flow::gcf::PolytopeParams;
use attrition::flow::gcf::{run, run_flow, FaceShare, GcfParams, NormalSet, PolytopeFlow};
use std::f64::consts::PI;

/// Uniform normal sets (no cap refinement): the plain scheme of docs/gcf.md.
fn params(normals: usize) -> GcfParams {
    GcfParams {
        polytope: PolytopeParams {
            normals,
            cap_density: 1.0,
            ..Default::default()
        },
        ..Default::default()
    }
}

/// `max_t |V(t) − (V0 − 4π t)| / V0` over the run.
fn volume_defect(p: &GcfParams) -> f64 {
    let r = run(p).unwrap();
    // The instantaneous rate Σ A_i F_i = −Σω_i is −4π to rounding at every state.
    for &q in &r.volume_rate {
        assert!((q + 4.0 * PI).abs() < 1e-11, "instantaneous dV/dt = {q}");
    }
    let v0 = r.samples[0].volume;
    r.samples
        .iter()
        .map(|s| ((s.volume - (v0 - 4.0 * PI * s.t)) / v0).abs())
        .fold(0.0, f64::max)
}

#[test]
fn volume_decreases_at_four_pi() {
    // dV/dt = −4π holds exactly in continuous time; linearly implicit Euler is first order,
    // so the discrete volume defect is O(Δt): halving every step (Δμ cap halved, tolerance
    // quartered since the error-controlled Δt ∝ tol^½) must halve the largest defect, and at
    // the default steps it is ≲ the Δμ cap (0.002).
    let mut p = params(300);
    let d1 = volume_defect(&p);
    p.polytope.dmu_max /= 2.0;
    p.polytope.tol /= 4.0;
    let d2 = volume_defect(&p);
    eprintln!("max volume defect: {d1:e} at the default steps, {d2:e} at half");
    assert!(d1 < 0.002, "{d1}");
    let ratio = d1 / d2;
    assert!(
        ratio > 1.7 && ratio < 2.4,
        "first order expected, ratio {ratio}"
    );
}

#[test]
fn sphere_shrinks_as_r_cubed_and_stays_round() {
    // Circumscribed polytope of the unit sphere, every normal with its Voronoi share.
    let normals = NormalSet::fibonacci(600, FaceShare::Voronoi).unwrap();
    let h = vec![1.0; normals.len()];
    let flow = PolytopeFlow::new(normals, h).unwrap();
    let p = GcfParams {
        mu_max: 0.9,
        ..Default::default()
    };
    let r = run_flow(flow, &p).unwrap();
    let v0 = r.samples[0].volume;
    for s in &r.samples {
        // Volume-equivalent radius: r³ = r0³ − 3t up to the first-order volume defect
        // (≲ 2e-3 relative, see volume_decreases_at_four_pi).
        let r3 = 3.0 * s.volume / (4.0 * PI);
        let r03 = 3.0 * v0 / (4.0 * PI);
        assert!(
            (r3 - (r03 - 3.0 * s.t)).abs() < 2e-3 * r03,
            "t = {}: r³ = {r3}, exact {}",
            s.t,
            r03 - 3.0 * s.t
        );
        // Round: equal extents and a circular projection, to the facet size (~ N^-1/2 angle,
        // whose second-order effect on extents is ~ 1/N ≈ 2e-3).
        assert!(
            s.shape.solid_c_over_a() > 0.99,
            "t = {}: c/a = {}",
            s.t,
            s.shape.solid_c_over_a()
        );
        assert!(s.shape.r > 0.99, "t = {}: R = {}", s.t, s.shape.r);
    }
    // The support numbers stay equal to each other: the speed of every facet is ≈ 1/r².
    let f = r.final_flow.unwrap();
    let hs: Vec<f64> = f.h.clone();
    let (lo, hi) = hs
        .iter()
        .fold((f64::INFINITY, 0f64), |(l, u), &x| (l.min(x), u.max(x)));
    let mean = hs.iter().sum::<f64>() / hs.len() as f64;
    eprintln!("final h spread {:e}, mean {mean}", (hi - lo) / mean);
    assert!((hi - lo) / mean < 0.01, "h in [{lo}, {hi}]");
    // h³ ≈ 1 − 3t for the facets themselves (circumscribed: A_i ≈ ω_i h², speed ≈ 1/h²).
    let t = f.t;
    // Tolerance: the circumscribed polytope has A_i = ω_i h² (1 + O(1/N)), so every facet
    // moves at (1 − O(1/N))/h² and h³ lags 1 − 3t by O(1/N) ≈ 2e-3 for N = 600, plus the
    // first-order time error (≲ 2e-3 r0³ above). Measured: 3.6e-3 at t = 0.3 (h³ ≈ 0.1;
    // the h spread, 1e-4, is a different quantity). 5e-3 = 3/N.
    assert!(
        (mean.powi(3) - (1.0 - 3.0 * t)).abs() < 5e-3,
        "h³ = {} vs 1 − 3t = {}",
        mean.powi(3),
        1.0 - 3.0 * t
    );
}

#[test]
fn flat_faces_pin_the_box_and_intact_surface_never_grows() {
    let r = run(&params(400)).unwrap();
    // Axis x carries a0 = 1.4 (the a faces), y b0, z c0. A pair pins its extent until the
    // first of its two faces vanishes.
    let pinned = |axis: usize| {
        let (p, m) = (r.face_extinction[2 * axis], r.face_extinction[2 * axis + 1]);
        p.unwrap().t.min(m.unwrap().t)
    };
    let (ta, tb, tc) = (pinned(0), pinned(1), pinned(2));
    let (mut seen_a, mut seen_b, mut seen_c) = (0, 0, 0);
    for s in &r.samples {
        // Hamilton: while a face has area it does not move (zero Gauss-image share), so the
        // extent a pair pins is exactly the initial one (to rounding of the vertices).
        assert_eq!(s.s_a > 0.0, s.t < r.extinction[0].unwrap().t);
        if s.t < ta {
            assert!((s.a - 1.4).abs() < 1e-12, "mu {}: a = {}", s.mu, s.a);
            seen_a += 1;
        }
        if s.t < tb {
            assert!((s.b - 1.2).abs() < 1e-12, "mu {}: b = {}", s.mu, s.b);
            seen_b += 1;
        }
        if s.t < tc {
            assert!((s.c - 1.0).abs() < 1e-12, "mu {}: c = {}", s.mu, s.c);
            seen_c += 1;
        }
    }
    assert!(seen_a > 10 && seen_b > seen_a && seen_c > seen_b);
    for w in r.samples.windows(2) {
        // A flat face only loses area (its neighbours move in, it does not move).
        assert!(
            w[1].shape.s_over_s0 <= w[0].shape.s_over_s0 + 1e-13,
            "S/S0 grew at mu {}: {} -> {}",
            w[1].mu,
            w[0].shape.s_over_s0,
            w[1].shape.s_over_s0
        );
        for (x, y) in [
            (w[0].s_a, w[1].s_a),
            (w[0].s_b, w[1].s_b),
            (w[0].s_c, w[1].s_c),
        ] {
            assert!(y <= x + 1e-13);
        }
    }
    // All three pairs vanish, smallest faces first.
    let e = r.extinction.map(|e| e.unwrap().mu);
    assert!(e[0] < e[1] && e[1] < e[2], "{e:?}");
    assert_eq!(r.samples.last().unwrap().shape.s_over_s0, 0.0);
}

#[test]
fn results_do_not_depend_on_the_rounding_radius() {
    let ext = |rounding: f64| {
        let base = params(400);
        let p = GcfParams {
            mu_max: 0.7,
            polytope: PolytopeParams {
                rounding,
                ..base.polytope.clone()
            },
            ..base
        };
        run(&p).unwrap().extinction.map(|e| e.unwrap().mu)
    };
    let base = ext(1e-3);
    for rounding in [1e-4, 1e-2] {
        let e = ext(rounding);
        for k in 0..3 {
            // The resolution error at this N is ~0.03 (RESULTS.md); the rounding radius must
            // change the extinction μ by an order of magnitude less.
            assert!(
                (e[k] - base[k]).abs() < 3e-3,
                "rounding {rounding}: {e:?} vs {base:?}"
            );
        }
    }
}

#[test]
fn face_pairs_follow_the_extents_not_the_axis_labels() {
    // The same cuboid with its sides on other body axes: the a/b/c pairs are named by the
    // sorted extents, so the extinction μ must agree up to the normal set's own anisotropy
    // (the Fibonacci set is not symmetric under axis permutations: ≲ 0.003 at this resolution,
    // measured 0.002 on the cube's three pairs).
    let ext = |cuboid: [f64; 3]| {
        let p = GcfParams {
            cuboid,
            mu_max: 0.6,
            polytope: PolytopeParams {
                normals: 125,
                ..Default::default()
            },
            ..Default::default()
        };
        run(&p).unwrap().extinction.map(|e| e.unwrap().mu)
    };
    let base = ext([1.4, 1.2, 1.0]);
    for cuboid in [[1.0, 1.2, 1.4], [1.2, 1.0, 1.4]] {
        let e = ext(cuboid);
        for k in 0..3 {
            assert!(
                (e[k] - base[k]).abs() < 3e-3,
                "{cuboid:?}: {e:?} vs {base:?}"
            );
        }
    }
}
