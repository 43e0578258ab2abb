//! Stability of the polytope scheme's time stepping (issue 3 item 6): explicit Euler with a
//! fixed step is stable below the CFL-like bound `Δt_crit = 2/ρ(∂F/∂h)` and fails above it
//! (detected: a facet is lost, reported as an error); the adaptive implicit stepper rejects
//! trial steps that would lose a facet and recovers.

use attrition::flow::gcf::stepper::{Integrator, Rejection};
use attrition::flow::gcf::PolytopeParams;
use attrition::flow::gcf::{
    initial_flow, run, run_flow, FaceShare, GcfError, GcfParams, NormalSet, PolytopeFlow,
};

fn sphere(n: usize) -> PolytopeFlow {
    let normals = NormalSet::fibonacci(n, FaceShare::Voronoi).unwrap();
    let h = vec![1.0; normals.len()];
    PolytopeFlow::new(normals, h).unwrap()
}

fn explicit(dt: f64) -> GcfParams {
    GcfParams {
        fixed_dt: Some(dt),
        mu_max: 0.3,
        polytope: PolytopeParams {
            explicit: true,
            ..Default::default()
        },
        ..Default::default()
    }
}

#[test]
fn explicit_euler_is_stable_below_the_bound_and_fails_above() {
    let f = sphere(300);
    let bound = f.explicit_bound();
    // Δt_crit ∝ size³ and r³ falls to 0.7 r0³ by μ = 0.3: 0.5 Δt_crit(0) stays below the bound
    // for the whole run.
    let r = run_flow(f.clone(), &explicit(0.5 * bound)).unwrap();
    let last = r.samples.last().unwrap();
    assert!(last.mu >= 0.3 && last.shape.r > 0.99, "{last:?}");
    // Twice the bound: the stiffest mode grows by |1 − Δt λ| ≈ 3 per step and a facet
    // leaves the polytope within a few steps (measured: 6).
    let dt = 2.0 * bound;
    match run_flow(f, &explicit(dt)) {
        Err(GcfError::Unstable { t, reason, .. }) => {
            assert!(
                t <= 10.0 * dt * 1.0001,
                "failed only after {} steps",
                t / dt
            );
            assert!(
                reason.contains("facet") || reason.contains("support"),
                "{reason}"
            );
        }
        other => panic!(
            "expected instability, got {:?}",
            other.map(|r| r.samples.len())
        ),
    }
}

#[test]
fn implicit_step_that_would_lose_a_facet_is_rejected_as_facet_lost() {
    // A sphere polytope whose facet 0 keeps a tiny but positive Gauss-image share: it barely
    // moves while its neighbours move inward by ~Δt ω/A, so a long enough step cuts it off
    // (like a flat face, but with ω > 0 it must stay): the implicit stepper must reject the
    // step with FacetLost naming facet 0 — not accept it, not report another reason.
    let mut normals = NormalSet::fibonacci(300, FaceShare::Voronoi).unwrap();
    normals.omega[0] = 1e-12;
    let h = vec![1.0; normals.len()];
    let mut f = PolytopeFlow::new(normals, h).unwrap();
    let t_life = f.volume() / (4.0 * std::f64::consts::PI);
    // A short step keeps it (its area shrinks but stays positive) ...
    assert!(f.trial(1e-5 * t_life, Integrator::Implicit, 1e-4).is_ok());
    // ... a long one (neighbours move in by ~0.04, more than the facet's ~0.2 width squared
    // over 2) loses it.
    match f.trial(0.3 * t_life, Integrator::Implicit, 1e-4) {
        Err(Rejection::FacetLost { index }) => assert_eq!(index, 0),
        other => panic!(
            "expected FacetLost {{ index: 0 }}, got {:?}",
            other.map(|t| t.err)
        ),
    }
    // The adaptive run counts its rejections by reason, and they add up.
    let p = GcfParams {
        mu_max: 0.35,
        polytope: PolytopeParams {
            normals: 125,
            ..Default::default()
        },
        ..Default::default()
    };
    let r = run(&p).unwrap();
    let b = r.stats.rejected_by;
    let sum = b.error
        + b.not_positive_definite
        + b.facet_lost
        + b.face_too_fast
        + b.non_positive
        + b.hull
        + b.event;
    assert_eq!(sum, r.stats.rejected, "{b:?}");
    // The a faces vanished (μ ≈ 0.312): their extinction was bisected (event rejections).
    assert!(b.event > 0, "{b:?}");
}

#[test]
fn implicit_trial_steps_are_rejected_when_a_facet_would_vanish() {
    let p = GcfParams {
        polytope: PolytopeParams {
            cap_density: 1.0,
            normals: 300,
            ..Default::default()
        },
        ..Default::default()
    };
    let mut f = initial_flow(&p).unwrap();
    let t_life = f.volume() / (4.0 * std::f64::consts::PI);
    // From the barely rounded cuboid a step of 5 % of the lifetime cannot be taken: either a
    // facet is lost or the factorisation is indefinite, or the error estimate is far above 1.
    match f.trial(0.05 * t_life, Integrator::Implicit, p.polytope.tol) {
        Err(Rejection::FacetLost { .. })
        | Err(Rejection::NotPositiveDefinite)
        | Err(Rejection::NonPositive { .. })
        | Err(Rejection::FaceTooFast { .. }) => {}
        Ok(t) => assert!(t.err > 1.0, "a huge first step was accepted: err {}", t.err),
        Err(e) => panic!("unexpected rejection {e:?}"),
    }
    // Explicit Euler with the same step loses facets outright.
    assert!(f
        .trial(0.05 * t_life, Integrator::Explicit, p.polytope.tol)
        .is_err());
    // The adaptive run rejects trial steps (facet loss, flat-face events) and still completes.
    let r = run(&p).unwrap();
    assert!(
        r.stats.rejected > 0 && r.stats.accepted > 100,
        "{:?}",
        r.stats
    );
}
