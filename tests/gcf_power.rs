//! The power flows `V = K^P` on the polytope scheme (`PolytopeParams::power`): the exact shrinking
//! sphere `r^(2P+1) = r0^(2P+1) − (2P+1) t` at several `P`, converging in the number of
//! normals, and `P = 1` as the limit of the general-`P` arithmetic.

use attrition::flow::gcf::PolytopeParams;
use attrition::flow::gcf::{run, run_flow, FaceShare, GcfParams, NormalSet, PolytopeFlow};
use std::f64::consts::PI;

/// `max_t |r^(2P+1) − (r0^(2P+1) − (2P+1) t)| / r0^(2P+1)` of the circumscribed polytope of the
/// unit sphere with `n` Fibonacci normals (Voronoi shares) under `V = K^P`, `r` the
/// volume-equivalent radius, to `μ = 0.8`, with steps fine enough that the time error
/// (first order, ≲ the Δμ cap) is far below the `O(1/N)` error of the normal set.
fn sphere_law_error(power: f64, n: usize) -> f64 {
    let normals = NormalSet::fibonacci(n, FaceShare::Voronoi).unwrap();
    let h = vec![1.0; normals.len()];
    let flow = PolytopeFlow::new(normals, h).unwrap();
    let p = GcfParams {
        mu_max: 0.8,
        polytope: PolytopeParams {
            power,
            dmu_max: 2.5e-4,
            tol: 1e-5,
            ..Default::default()
        },
        ..Default::default()
    };
    let r = run_flow(flow, &p).unwrap();
    let q = 2.0 * power + 1.0;
    let radius = |v: f64| (3.0 * v / (4.0 * PI)).cbrt();
    let r0q = radius(r.samples[0].volume).powf(q);
    let mut worst: f64 = 0.0;
    for s in &r.samples {
        let exact = r0q - q * s.t;
        worst = worst.max((radius(s.volume).powf(q) - exact).abs() / r0q);
        // Round all along: equal extents.
        assert!(
            s.shape.solid_c_over_a() > 0.98,
            "P = {power}, N = {n}: c/a = {}",
            s.shape.solid_c_over_a()
        );
    }
    // The run reached μ = 0.8: r^(2P+1) fell to 0.2^((2P+1)/3) of its start.
    assert!(r.samples.last().unwrap().mu >= 0.8 - 1e-9);
    worst
}

#[test]
fn sphere_shrinks_by_the_exact_power_law_and_converges_in_the_normals() {
    for power in [0.5, 1.5, 2.0] {
        let e: Vec<f64> = [150, 300, 600]
            .iter()
            .map(|&n| sphere_law_error(power, n))
            .collect();
        eprintln!("P = {power}: max relative error of r^(2P+1) at N = 150, 300, 600: {e:?}");
        // First order in 1/N: the facet areas of the circumscribed polytope are
        // A_i = ω_i h² (1 + O(1/N)), so every facet moves at (1 + O(1/N)) h^(−2P).
        for w in e.windows(2) {
            let ratio = w[0] / w[1];
            assert!(
                ratio > 1.6 && ratio < 2.6,
                "P = {power}: error ratio {ratio} on doubling N ({e:?})"
            );
        }
        // And small: 2P+1 times the 1/N facet error (P = 1: the 3/N of gcf_flow_laws).
        assert!(
            e[2] < (2.0 * power + 1.0) / 600.0,
            "P = {power}: error {} at N = 600",
            e[2]
        );
    }
}

#[test]
fn the_general_power_arithmetic_tends_to_the_gauss_curvature_flow() {
    // P = 1 runs the plain scheme's arithmetic (bitwise the Gauss curvature flow, see
    // validation/gcf/RESULTS.md); P = 1 ± 1e-9 runs the general K^P formulas (speeds,
    // scaled implicit system, volume-defect estimate, step caps from dV/dt). They must agree
    // with it to O(1e-9) wherever the run does not branch on a step decision, and the face
    // extinctions — the scheme's most sensitive output — to the event resolution.
    let base = GcfParams {
        mu_max: 0.7,
        polytope: PolytopeParams {
            normals: 150,
            cap_density: 1.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let r1 = run(&base).unwrap();
    for power in [1.0 - 1e-9, 1.0 + 1e-9] {
        let rp = run(&GcfParams {
            polytope: PolytopeParams {
                power,
                ..base.polytope.clone()
            },
            ..base.clone()
        })
        .unwrap();
        for (a, b) in r1.extinction.iter().zip(&rp.extinction) {
            let (a, b) = (a.unwrap().mu, b.unwrap().mu);
            assert!((a - b).abs() < 2e-5, "P = {power}: face pair at {a} vs {b}");
        }
        let (l1, lp) = (r1.samples.last().unwrap(), rp.samples.last().unwrap());
        assert!((l1.shape.b_over_a - lp.shape.b_over_a).abs() < 1e-4);
        assert!((l1.shape.solid_c_over_a() - lp.shape.solid_c_over_a()).abs() < 1e-4);
    }
}

#[test]
fn the_power_orders_the_face_extinctions() {
    // A larger P slows the low-curvature parts (K < 1 after the body has rounded) against the
    // edges, so the faces, which wait until the rounded region has eaten them, last longer in μ.
    let mu_c = |power: f64| {
        let r = run(&GcfParams {
            polytope: PolytopeParams {
                power,
                normals: 150,
                cap_density: 1.0,
                ..Default::default()
            },
            ..Default::default()
        })
        .unwrap();
        r.extinction[2].unwrap().mu
    };
    let (lo, mid, hi) = (mu_c(0.75), mu_c(1.0), mu_c(1.5));
    eprintln!("c faces vanish at mu = {lo}, {mid}, {hi} for P = 0.75, 1, 1.5");
    assert!(lo < mid && mid < hi, "{lo} {mid} {hi}");
}

#[test]
fn power_is_validated_and_the_mesh_refuses_it() {
    for bad in [0.0, 0.05, 6.0, f64::NAN, -1.0] {
        let e = GcfParams {
            polytope: PolytopeParams {
                power: bad,
                ..Default::default()
            },
            ..Default::default()
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(e.contains("power") && e.contains("[0.1, 5]"), "{e}");
    }
    let e = GcfParams {
        scheme: attrition::flow::gcf::Scheme::Mesh,
        polytope: PolytopeParams {
            power: 2.0,
            ..Default::default()
        },
        ..Default::default()
    }
    .validate()
    .unwrap_err()
    .to_string();
    assert!(e.contains("power") && e.contains("mesh"), "{e}");
}
