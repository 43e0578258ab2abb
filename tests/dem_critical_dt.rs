//! The critical time step `dt_crit = 2/√λ_max(M⁻¹K)` of the beam network.
//!
//! * The matrix-free `K` used by the power iteration is the linearisation of the beam law:
//!   forces after a 1e-9 perturbation equal `−K u` to 1e-5 (geometric nonlinearity enters at
//!   1e-9, round-off of the displaced positions at ~1e-7).
//! * Velocity Verlet on the network blows up just above the estimate and stays bounded just
//!   below: at `dt = 1.1 dt_crit` the stiffest mode is amplified by ~2.4 per step, so the
//!   energy grows by > 1e6 in 300 steps; at `dt = 0.95 dt_crit` the energy stays bounded (its
//!   fluctuation can reach `1/(1 − (ω dt/2)²) ≈ 10×` for the stiffest mode) and does not grow.
//! * A requested step above the estimate is refused, naming both numbers.

mod dem_common;

use attrition::dem::dynamics::step::StepError;
use attrition::dem::dynamics::timestep::BeamOperator;
use attrition::dem::dynamics::world::{DemError, DemWorld};
use attrition::dem::params::DemParams;
use attrition::dem::solid::beam_law::BeamMaterial;
use attrition::math::{Quat, Vec3};
use dem_common::{block, kick, unbreakable, undamped};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn power_iteration_operator_is_the_linearised_beam_law() {
    let s = block(5, 4, 3, 1);
    let mut params = DemParams::default();
    params.wall.enabled = false;
    let mut w = DemWorld::from_sample(&s, &params).unwrap();
    let n = w.particles.len();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut r = || {
        Vec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        )
    };
    let u: Vec<Vec3> = (0..n).map(|_| r() * 5e-13).collect();
    let phi: Vec<Vec3> = (0..n).map(|_| r() * 1e-9).collect();
    let mut ku = vec![Vec3::zeros(); n];
    let mut kphi = vec![Vec3::zeros(); n];
    {
        let mut op = BeamOperator::new(&w.particles, &w.bonds, BeamMaterial::new(&params.beam));
        op.apply(&u, &phi, &mut ku, &mut kphi);
    }
    for i in 0..n {
        w.particles.position[i] += u[i];
        w.particles.orientation[i] = Quat::from_scaled_axis(phi[i]) * w.particles.orientation[i];
    }
    w.refresh();
    let fscale = ku.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let tscale = kphi.iter().map(|v| v.norm()).fold(0.0, f64::max);
    for i in 0..n {
        let df = (w.particles.force[i] + ku[i]).norm();
        let dt = (w.particles.torque[i] + kphi[i]).norm();
        assert!(
            df < 1e-5 * fscale,
            "particle {i}: force {:?} vs -Ku {:?}",
            w.particles.force[i],
            -ku[i]
        );
        assert!(
            dt < 1e-5 * tscale,
            "particle {i}: torque {:?} vs -Kphi {:?}",
            w.particles.torque[i],
            -kphi[i]
        );
    }
}

fn max_energy(dt_factor: f64, steps: usize) -> (f64, f64, f64) {
    let s = block(4, 4, 4, 5);
    let mut params = unbreakable(undamped());
    params.wall.enabled = false;
    let mut w = DemWorld::from_sample(&s, &params).unwrap();
    let c = w.critical().unwrap();
    assert!(c.converged, "{c:?}");
    w.set_dt_unchecked(dt_factor * c.dt_critical);
    kick(&mut w, 1e-3, 1.0, 3);
    let e0 = w.energies().total();
    let (mut first, mut last) = (0.0f64, 0.0f64);
    for k in 0..steps {
        w.step();
        let e = w.energies().total();
        if !e.is_finite() {
            return (e0, f64::INFINITY, f64::INFINITY);
        }
        if k < steps / 3 {
            first = first.max(e);
        } else if k >= 2 * steps / 3 {
            last = last.max(e);
        }
    }
    (e0, first, last)
}

#[test]
fn a_step_above_the_estimate_blows_up_and_one_below_does_not() {
    let (e0, _, last) = max_energy(1.1, 300);
    assert!(
        last > 1e6 * e0,
        "1.1 dt_crit: energy {e0:e} -> {last:e} should explode"
    );
    let (e0, first, last) = max_energy(0.95, 3000);
    assert!(last < 20.0 * e0, "0.95 dt_crit: energy {e0:e} -> {last:e}");
    assert!(
        last < 1.5 * first,
        "0.95 dt_crit: energy grows {first:e} -> {last:e}"
    );
}

#[test]
fn a_requested_step_above_the_estimate_is_refused_with_both_numbers() {
    let s = block(4, 4, 4, 5);
    let w = DemWorld::from_sample(&s, &DemParams::default()).unwrap();
    let crit = w.critical().unwrap().dt_critical;
    let mut params = DemParams::default();
    params.time.dt = Some(1.01 * crit);
    let e = DemWorld::from_sample(&s, &params).unwrap_err();
    let msg = e.to_string();
    match e {
        DemError::Step(StepError::AboveBeamCritical {
            requested,
            critical,
        }) => {
            assert_eq!(requested, 1.01 * crit);
            assert_eq!(critical, crit);
        }
        other => panic!("unexpected error {other:?}"),
    }
    assert!(msg.contains("time.dt"), "{msg}");
    assert!(msg.contains(&format!("{:e}", 1.01 * crit)), "{msg}");
    assert!(msg.contains(&format!("{crit:e}")), "{msg}");
    params.time.dt = Some(0.99 * crit);
    assert!(DemWorld::from_sample(&s, &params).is_ok());
}

#[test]
fn power_iteration_and_lanczos_agree() {
    use attrition::dem::dynamics::timestep::{critical_dt, CriticalDtParams, EigenMethod};
    let s = block(5, 4, 4, 8);
    let w = DemWorld::from_sample(&s, &DemParams::default()).unwrap();
    let mat = BeamMaterial::new(&w.params.beam);
    let mut p = CriticalDtParams {
        method: EigenMethod::Power,
        max_iterations: 20_000,
        tolerance: 1e-10,
        seed: 1,
    };
    let power = critical_dt(&w.particles, &w.bonds, mat, &p).unwrap();
    p.method = EigenMethod::Lanczos;
    let lanczos = critical_dt(&w.particles, &w.bonds, mat, &p).unwrap();
    eprintln!("power {power:?}\nlanczos {lanczos:?}");
    assert!(lanczos.converged);
    assert!(lanczos.iterations < power.iterations);
    // Both approach λ_max from below; power iteration stalls in a dense top of the spectrum,
    // so it may stay a little lower. They agree to 1e-3.
    assert!(lanczos.lambda_max >= power.lambda_max * (1.0 - 1e-9));
    assert!((lanczos.lambda_max / power.lambda_max - 1.0).abs() < 1e-3);
}

#[test]
fn removing_beams_never_raises_the_critical_frequency() {
    // A residue keeps a subset of the beams: λ_max cannot grow, so the parent's estimate is a
    // safe step for it (what `from_sample_with_critical` relies on).
    let s = block(6, 5, 4, 9);
    let parent = DemWorld::from_sample(&s, &DemParams::default()).unwrap();
    let mut cut = s.clone();
    cut.beams.retain(|b| (b[0] + 3 * b[1]) % 4 != 0);
    let child = DemWorld::from_sample(&cut, &DemParams::default()).unwrap();
    let (pc, cc) = (parent.critical().unwrap(), child.critical().unwrap());
    assert!(
        cc.lambda_max <= pc.lambda_max * (1.0 + 1e-9),
        "{cc:?} vs {pc:?}"
    );
    let reused = DemWorld::from_sample_with_critical(&cut, &DemParams::default(), pc).unwrap();
    assert_eq!(reused.dt(), parent.dt());
}

#[test]
fn an_unconverged_estimate_is_an_error_never_a_step() {
    // Lanczos approaches λ_max from below (the step from above): three iterations on a block
    // of 360 spheres are far from converged, and the estimate must not be used.
    use attrition::dem::dynamics::timestep::{critical_dt, CriticalDtError, CriticalDtParams};
    let s = block(6, 6, 10, 2);
    let w = DemWorld::from_sample(&s, &DemParams::default()).unwrap();
    let mat = BeamMaterial::new(&w.params.beam);
    let p = CriticalDtParams {
        max_iterations: 3,
        ..CriticalDtParams::default()
    };
    let e = critical_dt(&w.particles, &w.bonds, mat, &p).unwrap_err();
    assert!(
        matches!(e, CriticalDtError::NotConverged { iterations: 3, .. }),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(
        text.contains("did not converge") && text.contains("time.dt"),
        "{text}"
    );
    let full = critical_dt(&w.particles, &w.bonds, mat, &CriticalDtParams::default()).unwrap();
    if let CriticalDtError::NotConverged { dt_estimate, .. } = e {
        assert!(
            dt_estimate > full.dt_critical,
            "the partial estimate lies above the limit"
        );
    }
}
