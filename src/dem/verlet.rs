//! Velocity Verlet in two halves (integration only; forces are computed in between), after
//! LAMMPS `fix nve/bpm/sphere`:
//!
//! 1. [`half_kick_drift`]: `v ← v + (dt/2) F/m`, `x ← x + dt v`, `ω ← ω + (dt/2) T/I`,
//!    `q ← exp(dt ω) q` (exact rotation by the rotation vector `dt ω` in the world frame,
//!    [`exp_rotation`], renormalised;
//!    spheres have isotropic inertia `I = (2/5) m r²`, so `ω` needs no gyroscopic term);
//! 2. forces and torques at the new positions;
//! 3. [`half_kick`]: `v ← v + (dt/2) F/m`, `ω ← ω + (dt/2) T/I`.
//!
//! Second order, symplectic for the translational part (Hairer, Lubich, Wanner, *Geometric
//! Numerical Integration*, 2006, §I.3); stable for `ω_max dt < 2`. Driven particles keep their
//! velocity and orientation.

use super::particle::{Frame, ParticleSet};
use crate::math::{Quat, Vec3};
use nalgebra::Quaternion;
use rayon::prelude::*;

const MIN_LEN: usize = 256;

/// `|φ|²` below which [`exp_rotation`] uses its series (`|φ| < 0.02`).
const EXP_SERIES_LIMIT: f64 = 4e-4;

/// The unit quaternion `exp(φ/2) = (cos(|φ|/2), sin(|φ|/2) φ/|φ|)` of the rotation vector `φ`.
/// For `|φ| < 0.02` (every step of a stable run: `ω dt` is far below 1) by the Taylor series of
/// `cos x` and `sin x / x` in `x² = |φ|²/4` to `x⁶` (truncation `x⁸/8! < 2.5e-23` and
/// `x⁸/9! < 3e-24` for `x < 0.01`, far below round-off), which needs no square root and no
/// libm call; libm (`Quat::from_scaled_axis`) above.
#[inline]
pub fn exp_rotation(phi: Vec3) -> Quaternion<f64> {
    let t2 = phi.norm_squared();
    if t2 < EXP_SERIES_LIMIT {
        let x2 = 0.25 * t2;
        let c = 1.0 - x2 * (0.5 - x2 * (1.0 / 24.0 - x2 * (1.0 / 720.0)));
        let s = 0.5 * (1.0 - x2 * (1.0 / 6.0 - x2 * (1.0 / 120.0 - x2 * (1.0 / 5040.0))));
        Quaternion::new(c, s * phi.x, s * phi.y, s * phi.z)
    } else {
        Quat::from_scaled_axis(phi).into_inner()
    }
}

/// First half: kick by half a step, drift a full step, rotate; refreshes rotation matrices
/// and packed frames (one pass over the particles).
pub fn half_kick_drift(p: &mut ParticleSet, dt: f64) {
    let h = 0.5 * dt;
    (
        p.position.par_iter_mut(),
        p.velocity.par_iter_mut(),
        p.omega.par_iter_mut(),
        p.orientation.par_iter_mut(),
        p.rotation.par_iter_mut(),
        p.frame.par_iter_mut(),
        p.force.par_iter(),
        p.torque.par_iter(),
        p.mass.par_iter(),
        p.radius.par_iter(),
        p.driven.par_iter(),
    )
        .into_par_iter()
        .with_min_len(MIN_LEN)
        .for_each(|(x, v, w, q, rot, fr, f, t, m, r, d)| {
            if !*d {
                *v += f * (h / m);
                *w += t * (h / (0.4 * m * r * r));
                *q = Quat::new_normalize(exp_rotation(*w * dt) * q.into_inner());
                *rot = *q.to_rotation_matrix().matrix();
            }
            *x += *v * dt;
            *fr = Frame::new(x, q);
        });
}

/// Second half: kick by half a step with the new forces.
pub fn half_kick(p: &mut ParticleSet, dt: f64) {
    let h = 0.5 * dt;
    p.velocity
        .par_iter_mut()
        .zip(p.omega.par_iter_mut())
        .zip(p.force.par_iter().zip(p.torque.par_iter()))
        .zip(p.mass.par_iter().zip(p.radius.par_iter()))
        .zip(p.driven.par_iter())
        .with_min_len(MIN_LEN)
        .for_each(|((((v, w), (f, t)), (m, r)), d)| {
            if *d {
                return;
            }
            *v += f * (h / m);
            *w += t * (h / (0.4 * m * r * r));
        });
}

/// Largest displacement `dt |v|` of the next drift (diagnostics) \[m\].
pub fn max_drift(p: &ParticleSet, dt: f64) -> f64 {
    p.velocity.iter().map(Vec3::norm).fold(0.0, f64::max) * dt
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The series equals libm's exponential to round-off below its limit and the rotation
    /// stays unit: 1e6 steps of 1e-3 rad keep `|q|` within 1e-15 of 1 and compose to the
    /// exact total rotation (1000 rad about a fixed axis) to the accumulated round-off of
    /// 1e6 products (~1e6 × 1e-16 relative, bounded here by 1e-9 rad).
    #[test]
    fn exp_series_is_libm_to_round_off_and_stays_unit() {
        for k in 0..=200 {
            let t = 0.02 * k as f64 / 200.0 * 0.999;
            let phi = Vec3::new(0.3, -0.5, 0.81).normalize() * t;
            let a = exp_rotation(phi);
            let b = Quat::from_scaled_axis(phi).into_inner();
            assert!(
                (a.coords - b.coords).norm() < 3e-16,
                "t = {t}: {a:?} vs {b:?}"
            );
        }
        let axis = Vec3::new(1.0, 2.0, -0.5).normalize();
        let mut q = Quat::identity();
        let steps = 1_000_000;
        for _ in 0..steps {
            q = Quat::new_normalize(exp_rotation(axis * 1e-3) * q.into_inner());
            assert!((q.norm() - 1.0).abs() < 1e-15);
        }
        let exact = Quat::from_scaled_axis(axis * (1e-3 * steps as f64));
        assert!(q.angle_to(&exact) < 1e-9, "{}", q.angle_to(&exact));
    }
}
