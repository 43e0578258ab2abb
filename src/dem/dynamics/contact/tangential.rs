//! The tangential force of a contact (docs/dem.md §4): viscous (no spring, today's default)
//! or a Cundall–Strack spring with the Coulomb cap, so that the friction coefficient acts.
//!
//! **Viscous:** `F_t = −min(c_t |v_t|, μ F_n) t̂`. The force vanishes with the sliding
//! velocity, so a contact never sticks and `μ F_n` is reached only at high sliding speed
//! (issue 22: at the wall, `c_t v_t ≈ 0.4 N` against `μ F_n ≈ 60 N`; μ is inert).
//!
//! **Spring** (Cundall & Strack, *Géotechnique* 29, 1979; the update of LAMMPS
//! `pair granular` `tangential linear_history`/`mindlin`, Luding, *Granular Matter* 10, 2008,
//! eqs. 17–20). Each contact keeps the elastic tangential displacement `ξ`:
//!
//! 1. `ξ` is turned into the current tangent plane, keeping its length:
//!    `ξ ← (ξ − n(n·ξ)) |ξ| / |ξ − n(n·ξ)|`;
//! 2. when the step advances, `ξ ← ξ + v_t dt` (`v_t` the sliding velocity of the contact
//!    points);
//! 3. trial force `F_t = −k_t ξ − c_t v_t`, with `k_t = κ_t k_n` (`k_n = 2E*√(R*δ)` the
//!    tangent normal stiffness; Mindlin's ratio for like spheres is `2(1−ν)/(2−ν)`);
//! 4. Coulomb: if `|F_t| > μ F_n`, `F_t ← μ F_n F_t/|F_t|` and the spring is shortened to
//!    match, `ξ = −(F_t + c_t v_t)/k_t` (slip);
//! 5. the history is dropped when the contact opens.
//!
//! Below the cap a sphere resting on the wall under a tangential pull `P < μ F_n` sticks
//! (the spring holds it, up to the creep of the damper); above it, it slides with
//! `F_t = μ F_n`. Energy: the spring's work is booked with the friction
//! ([`super::ContactForce::friction_force`]); its rate `−F_t · v_t` is negative while the spring
//! gives back what it stored, so the friction account is the net work of the tangential
//! force (it closes the balance exactly; it is ≥ 0 only over a whole contact).

pub use crate::dem::params::Tangential;
use crate::math::Vec3;

/// The tangential force of a contact of tangent normal stiffness `k_n`, damping coefficient
/// `c_t`, Coulomb bound `cap = μ F_n` and sliding velocity `v_t` (in the tangent plane of
/// the unit normal `n`). `spring` is the contact's history (used and updated by
/// [`Tangential::Spring`] only); `dt > 0` advances it by one step, `dt = 0` evaluates the
/// force again at the same step without advancing. `kappa` is `k_t/k_n`. Returns the force
/// on the body whose sliding velocity is `v_t` (its rate of work lost, `−F_t · v_t`, is
/// `|F_t| |v_t| ≥ 0` for the viscous law).
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn tangential_force(
    law: Tangential,
    kappa: f64,
    k_n: f64,
    c_t: f64,
    cap: f64,
    n: Vec3,
    v_t: Vec3,
    spring: &mut Vec3,
    dt: f64,
) -> Vec3 {
    match law {
        Tangential::Viscous => {
            let vt = v_t.norm();
            if vt > 0.0 {
                let mag = (c_t * vt).min(cap);
                v_t * (-mag / vt)
            } else {
                Vec3::zeros()
            }
        }
        Tangential::Spring => {
            let mut xi = *spring;
            let len2 = xi.norm_squared();
            if len2 > 0.0 {
                let p = xi - n * n.dot(&xi);
                let p2 = p.norm_squared();
                xi = if p2 > 0.0 {
                    p * (len2 / p2).sqrt()
                } else {
                    Vec3::zeros()
                };
            }
            xi += v_t * dt;
            let k_t = kappa * k_n;
            let mut f = -k_t * xi - c_t * v_t;
            let f2 = f.norm_squared();
            if f2 > cap * cap {
                f *= cap / f2.sqrt();
                xi = if k_t > 0.0 {
                    -(f + c_t * v_t) / k_t
                } else {
                    Vec3::zeros()
                };
            }
            if dt > 0.0 {
                *spring = xi;
            }
            f
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stick below the cap: a constant sliding velocity loads the spring linearly,
    /// `F_t = −k_t v t − c_t v`, until `μ F_n`; then the force stays at the cap, antiparallel
    /// to the sliding, and the spring holds `(μF_n − c_t v)/k_t`.
    #[test]
    fn spring_loads_linearly_then_slips_at_the_cap() {
        let (k_n, c_t, cap, dt) = (1e6, 0.5, 2.0, 1e-7);
        let v = Vec3::new(0.3, 0.0, 0.0);
        let mut xi = Vec3::zeros();
        for step in 1..=200 {
            let f = tangential_force(
                Tangential::Spring,
                0.8,
                k_n,
                c_t,
                cap,
                Vec3::z(),
                v,
                &mut xi,
                dt,
            );
            let elastic = 0.8 * k_n * 0.3 * dt * step as f64 + c_t * 0.3;
            if elastic < cap {
                assert!((f.x + elastic).abs() < 1e-12 * cap, "step {step}: {f:?}");
            } else {
                assert!((f.x + cap).abs() < 1e-12 * cap, "step {step}: {f:?}");
                assert!((xi.x - (cap - c_t * 0.3) / (0.8 * k_n)).abs() < 1e-15);
            }
            assert_eq!((f.y, f.z), (0.0, 0.0));
        }
        // An evaluation without advancing leaves the history as it is.
        let before = xi;
        let _ = tangential_force(
            Tangential::Spring,
            0.8,
            k_n,
            c_t,
            cap,
            Vec3::z(),
            v,
            &mut xi,
            0.0,
        );
        assert_eq!(xi, before);
    }

    /// The history turns with the contact plane and keeps its length.
    #[test]
    fn history_is_turned_into_the_tangent_plane() {
        let mut xi = Vec3::new(1e-7, 0.0, 0.0);
        let n = Vec3::new(1.0, 0.0, 1.0).normalize();
        let _ = tangential_force(
            Tangential::Spring,
            1.0,
            1e6,
            0.0,
            1e9,
            n,
            Vec3::zeros(),
            &mut xi,
            1e-7,
        );
        assert!(xi.dot(&n).abs() < 1e-22);
        assert!((xi.norm() - 1e-7).abs() < 1e-20);
    }
}
