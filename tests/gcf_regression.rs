//! Regression of Hamilton's finite intact-surface lifetime on the default cuboid
//! 1.4 × 1.2 × 1.0 (issue 3 item 4), at resolutions CI affords in about a second each.
//!
//! Pinned values and tolerances come from validation/gcf/RESULTS.md: the cap-refined set
//! (15° caps, density 64, 125 base normals, 937 normals in all) gives the face-extinction μ
//! within 0.0032 of its own values at 2, 4 and 8 times the base resolution, and within 0.005
//! of the N → ∞ estimates (a 0.313, b 0.393, c 0.504); the uniform set at N = 500 is ~0.05
//! high (the N^-½ error), pinned to catch any change of the scheme.
//!
//! The extinction is recorded at the zero crossing of the face area (the step that removes a
//! face spans at most `EVENT_DMU = 1e-5` in μ); before that fix it was recorded at the end of
//! a step of up to Δμ = 0.002 and came out late by up to 0.0018 (c faces). The pinned values
//! and limits were revised by that shift; the tolerances are unchanged.

use attrition::flow::gcf::run::EVENT_DMU;
use attrition::flow::gcf::summary::pair_column;
use attrition::flow::gcf::PolytopeParams;
use attrition::flow::gcf::{run, summarize, GcfParams};
use attrition::shape::FacePair;

const BEST: [f64; 3] = [0.313, 0.393, 0.504];

fn extinction(p: &GcfParams) -> ([f64; 3], f64) {
    let r = run(p).unwrap();
    let s = summarize(p, &r);
    // Each pair's extinction is the later of its two faces, and it lies at the zero crossing:
    // within EVENT_DMU of the last sample where the pair still had intact area.
    let faces = [
        s.face_extinction_mu_faces.a,
        s.face_extinction_mu_faces.b,
        s.face_extinction_mu_faces.c,
    ];
    for (k, pair) in FacePair::ALL.into_iter().enumerate() {
        let e = s.face_extinction_mu.get(pair).unwrap();
        let [f0, f1] = faces[k];
        assert_eq!(e, f0.unwrap().max(f1.unwrap()), "pair {k}");
        let last = r
            .samples
            .iter()
            .filter(|x| pair_column(x, pair) > 0.0)
            .map(|x| x.mu)
            .fold(0.0, f64::max);
        assert!(
            e >= last && e - last <= EVENT_DMU,
            "pair {k}: extinction {e}, last positive area at {last}"
        );
    }
    let e = s.face_extinction_mu;
    (
        [e.a.unwrap(), e.b.unwrap(), e.c.unwrap()],
        s.mu_star_bilinear.unwrap(),
    )
}

#[test]
fn cap_refined_face_extinction_is_pinned_and_near_the_limit() {
    let p = GcfParams {
        polytope: PolytopeParams {
            normals: 125,
            cap_density: 64.0,
            cap_deg: 15.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let (e, bil) = extinction(&p);
    let pinned = [0.312039, 0.392367, 0.503341];
    for k in 0..3 {
        assert!(
            (e[k] - pinned[k]).abs() < 0.0032,
            "pair {k}: {} vs {}",
            e[k],
            pinned[k]
        );
        assert!(
            (e[k] - BEST[k]).abs() < 0.005,
            "pair {k}: {} vs limit {}",
            e[k],
            BEST[k]
        );
    }
    // The bilinear μ* of b/a over [0, 0.95]: 0.278 here, 0.285 ± 0.004 in the limit (it
    // depends on the fit window: 0.285–0.329, validation/gcf/RESULTS.md §2).
    assert!((bil - 0.278081).abs() < 0.01, "{bil}");
    // The a faces vanish first, then b, then c; S/S0 → 0 with the c faces.
    assert!(e[0] < e[1] && e[1] < e[2]);
}

#[test]
fn uniform_normals_at_n500_are_pinned() {
    let p = GcfParams {
        polytope: PolytopeParams {
            cap_density: 1.0,
            normals: 500,
            ..Default::default()
        },
        ..Default::default()
    };
    let (e, _) = extinction(&p);
    let pinned = [0.357465, 0.451026, 0.562959];
    for k in 0..3 {
        // Step-size and rounding changes move these by < 0.001 (tests/gcf_flow_laws.rs).
        assert!(
            (e[k] - pinned[k]).abs() < 0.003,
            "pair {k}: {} vs {}",
            e[k],
            pinned[k]
        );
    }
}

#[test]
fn bilinear_break_is_null_before_any_face_vanishes_and_reports_its_window() {
    // b/a stays exactly 6/7 until the a faces vanish at μ ≈ 0.313: a run to μ = 0.1 has no
    // break to report (it used to report a meaningless value).
    let p = GcfParams {
        mu_max: 0.1,
        polytope: PolytopeParams {
            normals: 125,
            ..Default::default()
        },
        ..Default::default()
    };
    let s = summarize(&p, &run(&p).unwrap());
    assert_eq!(s.mu_star_bilinear, None);
    assert_eq!(s.mu_star_bilinear_window[0], 0.0);
    assert!((s.mu_star_bilinear_window[1] - 0.1).abs() < 1e-3);
}
