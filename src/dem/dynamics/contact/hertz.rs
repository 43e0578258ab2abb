//! Hertz contacts with normal damping and Coulomb-capped viscous friction: pure pair laws
//! (after parry's one function per shape pair), sphere–sphere and sphere–wall.
//!
//! Normal force (Hertz 1882; Johnson, *Contact Mechanics*, 1985, §4.2):
//! `F_e = (4/3) E* √R* δ^{3/2}`, energy `(8/15) E* √R* δ^{5/2}`, tangent stiffness
//! `k_n = 2 E* √(R* δ)`. Damping (see [`crate::dem::params::ContactParams`]): `F_n = F_e + c_n δ̇`,
//! `c_n = 2 γ_n √(m* k_n)`, clamped at `F_n ≥ 0`. Tangential: `F_t = −min(c_t |v_t|, μ F_n) t̂`
//! with `c_t = 2 γ_t √(m* k_n)` and `v_t` the sliding velocity of the contact points.
//!
//! Dissipation. With `δ̇ = −v_n` (`v_n = n · (v_j − v_i)`, positive when the bodies separate)
//! the contact's power on the pair is `f_n v_n + f_t · v_c` (the torques' power is included:
//! `τ_i · ω_i + τ_j · ω_j` turns the centre velocities into the contact-point velocity `v_c`)
//! and the elastic energy changes at `dU/dt = f_e δ̇ = −f_e v_n`. The contact therefore removes
//! mechanical energy at the rate
//!
//! * normal: `D_n = −(f_n v_n − f_e v_n) = (f_e − f_n) v_n`. Unclamped, `f_e − f_n = c_n v_n`, so
//!   `D_n = c_n v_n² ≥ 0`; clamped (`f_n = 0`, which happens only when `f_e − c_n v_n < 0`, i.e.
//!   `v_n > f_e / c_n ≥ 0`), `D_n = f_e v_n ≥ 0`: during a fast separation the elastic energy
//!   the spring still holds is released into nothing. Either way `D_n ≥ 0`;
//! * tangential: `D_t = −f_t · v_c = |f_t| |v_t| ≥ 0` for the viscous law (`f_t` is
//!   antiparallel to `v_t`, and `v_c` differs from `v_t` only along `n`): it has no tangential
//!   spring, so all tangential work is lost. With the spring
//!   ([`crate::dem::dynamics::contact::tangential`]) `D_t` is the net work of the tangential
//!   force, ≥ 0 over a whole contact only.
//!
//! The law returns the dissipative parts of the force ([`ContactForce::damping_force`],
//! `(f_n − f_e) n`, and [`ContactForce::friction_force`], `f_t`, with the torques), from which
//! the rates follow at the velocities the force is computed from,
//! `D_n = −damping_force · (v_j − v_i)` and
//! `D_t = −(friction_force · (v_j − v_i) + τ_i · ω_i + τ_j · ω_j)` (the tests check both
//! against the definitions above), and from which a time stepper computes the work the
//! dissipative forces do on its discrete trajectory
//! ([`crate::dem::dynamics::world::DemWorld::dissipated`]).
//!
//! Lever arms are `r_i' = r_i d/(r_i + r_j)` (they add up to the centre distance, so the pair
//! conserves angular momentum exactly). For a formerly bonded pair the overlap is measured
//! from `reach = min(r_i + r_j, l0)` (docs/dem.md §4).
//!
//! Undamped head-on collision (Johnson §11.4): largest overlap
//! `δ_max = (15 m* v² / (16 E* √R*))^{2/5}` and duration `t_c = 2.9432 δ_max / v`
//! (`2.9432 = 2 ∫₀¹ dx/√(1 − x^{5/2})`), i.e. `t_c = 2.8682 (m*² / (R* E*² v))^{1/5}`
//! ([`hertz_contact_time`]). Note: the constant 2.9432 multiplies `δ_max/v`; written directly
//! against `(m*²/(R* E*² v))^{1/5}` it becomes `2.9432 (15/16)^{2/5} = 2.8682` (Johnson's
//! "2.87"); the test `dem_hertz_contact` measures the latter.

use super::tangential::{tangential_force, Tangential};
use super::{Body, ContactForce, ContactLaw};
use crate::math::Vec3;

/// Material constants of one kind of contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactMaterial {
    /// Effective modulus `E*` \[Pa\].
    pub e_star: f64,
    /// Coulomb coefficient `μ`.
    pub friction: f64,
    /// Normal damping ratio `γ_n`.
    pub damping_normal: f64,
    /// Tangential damping ratio `γ_t`.
    pub damping_tangential: f64,
    /// Whether `γ_n`, `γ_t` are rates \[1/s\] (`c = γ m*`) rather than damping ratios
    /// (`c = 2γ√(m* k_n)`).
    pub damping_rate: bool,
    /// The tangential law.
    pub tangential: Tangential,
    /// `k_t/k_n` of the tangential spring.
    pub stiffness_ratio: f64,
}

/// Elastic Hertz energy `(8/15) E* √R* δ^{5/2}` \[J\].
#[inline]
pub fn hertz_energy(e_star: f64, r_star: f64, delta: f64) -> f64 {
    8.0 / 15.0 * e_star * (r_star * delta).sqrt() * delta * delta
}

/// Largest overlap of an undamped head-on impact at relative speed `v` \[m\].
pub fn hertz_max_overlap(m_star: f64, r_star: f64, e_star: f64, v: f64) -> f64 {
    (15.0 * m_star * v * v / (16.0 * e_star * r_star.sqrt())).powf(0.4)
}

/// Undamped Hertz contact duration of a head-on impact at relative speed `v`,
/// `2.9432 δ_max / v` \[s\].
pub fn hertz_contact_time(m_star: f64, r_star: f64, e_star: f64, v: f64) -> f64 {
    2.9432 * hertz_max_overlap(m_star, r_star, e_star, v) / v
}

/// Normal and tangential force of a contact along unit normal `n` (from `i` to `j`): `f_n` the
/// magnitude pushing `j` along `n`, `v_n = n · (v_j − v_i)`, `v_t` the sliding velocity,
/// `spring` the tangential history and `dt` its advance ([`tangential_force`]); returns
/// `(f_n, f_t, f_n − f_e)` (see the module docs).
#[allow(clippy::too_many_arguments)]
#[inline]
fn contact_force(
    mat: &ContactMaterial,
    r_star: f64,
    m_star: f64,
    delta: f64,
    n: Vec3,
    v_n: f64,
    v_t: Vec3,
    spring: &mut Vec3,
    dt: f64,
) -> (f64, Vec3, f64) {
    let sq = (r_star * delta).sqrt();
    let k_n = 2.0 * mat.e_star * sq;
    let (c_n, c_t) = if mat.damping_rate {
        (mat.damping_normal * m_star, mat.damping_tangential * m_star)
    } else {
        let root = (m_star * k_n).sqrt();
        (
            2.0 * mat.damping_normal * root,
            2.0 * mat.damping_tangential * root,
        )
    };
    let f_e = 4.0 / 3.0 * mat.e_star * sq * delta;
    let f_n = (f_e - c_n * v_n).max(0.0);
    let f_t = tangential_force(
        mat.tangential,
        mat.stiffness_ratio,
        k_n,
        c_t,
        mat.friction * f_n,
        n,
        v_t,
        spring,
        dt,
    );
    (f_n, f_t, f_n - f_e)
}

/// Hertz contact of spheres `i` and `j` whose overlap is measured from `reach`
/// (`r_i + r_j`, or `min(r_i + r_j, l0)` for a formerly bonded pair). `None` without overlap.
#[inline]
pub fn hertz_sphere_sphere(
    bi: &Body,
    bj: &Body,
    reach: f64,
    mat: &ContactMaterial,
    spring: &mut Vec3,
    dt: f64,
) -> Option<ContactForce> {
    let c = bj.position - bi.position;
    let d2 = c.norm_squared();
    if d2 >= reach * reach {
        if mat.tangential == Tangential::Spring {
            *spring = Vec3::zeros();
        }
        return None;
    }
    let d = d2.sqrt();
    let delta = reach - d;
    let n = c / d;
    let rs = bi.radius + bj.radius;
    let r_star = bi.radius * bj.radius / rs;
    let m_star = bi.mass * bj.mass / (bi.mass + bj.mass);
    let li = bi.radius * d / rs;
    let lj = bj.radius * d / rs;
    let dv = bj.velocity - bi.velocity;
    let v_c = dv - bj.omega.cross(&n) * lj - bi.omega.cross(&n) * li;
    let v_n = n.dot(&dv);
    let v_t = v_c - n * n.dot(&v_c);
    let (f_n, f_t, f_d) = contact_force(mat, r_star, m_star, delta, n, v_n, v_t, spring, dt);
    let nxt = n.cross(&f_t);
    Some(ContactForce {
        force: n * f_n + f_t,
        torque_i: -li * nxt,
        torque_j: -lj * nxt,
        overlap: delta,
        damping_force: n * f_d,
        friction_force: f_t,
    })
}

/// Hertz contact of sphere `b` with the wall `z = 0` (normal `+z`, `R* = r`, `m* = m`).
/// `None` without overlap.
#[inline]
pub fn hertz_sphere_wall(
    b: &Body,
    mat: &ContactMaterial,
    spring: &mut Vec3,
    dt: f64,
) -> Option<ContactForce> {
    let z = b.position.z;
    let delta = b.radius - z;
    if delta <= 0.0 {
        if mat.tangential == Tangential::Spring {
            *spring = Vec3::zeros();
        }
        return None;
    }
    let n = Vec3::z();
    let arm = z.max(0.0);
    // Velocity of the sphere's point touching the wall: v + ω × (−arm n).
    let v_c = b.velocity - b.omega.cross(&n) * arm;
    let v_n = b.velocity.z;
    let v_t = Vec3::new(v_c.x, v_c.y, 0.0);
    let (f_n, f_t, f_d) = contact_force(mat, b.radius, b.mass, delta, n, v_n, v_t, spring, dt);
    Some(ContactForce {
        force: n * f_n + f_t,
        torque_i: -arm * n.cross(&f_t),
        torque_j: Vec3::zeros(),
        overlap: delta,
        damping_force: n * f_d,
        friction_force: f_t,
    })
}

/// The Hertz law of a world: the pair and wall materials ([`crate::dem::dynamics::contact::ContactLaw`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hertz {
    /// Particle–particle contacts.
    pub pair: ContactMaterial,
    /// Particle–wall contacts.
    pub wall: ContactMaterial,
}

impl Hertz {
    /// The law of the parameters: `E*` of two particles and of a particle on the wall, the
    /// contact damping ratios and friction (the same for both kinds).
    pub fn from_params(p: &crate::dem::params::DemParams) -> Self {
        let c = &p.contact;
        let pair = ContactMaterial {
            e_star: p.particle_effective_modulus(),
            friction: c.friction,
            damping_normal: c.damping_normal,
            damping_tangential: c.damping_tangential,
            damping_rate: c.damping == crate::dem::params::ContactDamping::Rate,
            tangential: c.tangential,
            stiffness_ratio: p.tangential_stiffness_ratio(),
        };
        let wall = ContactMaterial {
            e_star: p.wall_effective_modulus(),
            ..pair
        };
        Self { pair, wall }
    }
}

impl ContactLaw for Hertz {
    fn name(&self) -> &'static str {
        "hertz"
    }
    fn citation(&self) -> &'static str {
        "Hertz 1882; K. L. Johnson, Contact Mechanics, 1985, §4.2; damping after Tsuji et al., \
         Powder Technol. 71, 1992"
    }
    #[inline]
    fn sphere_sphere(
        &self,
        bi: &Body,
        bj: &Body,
        reach: f64,
        spring: &mut Vec3,
        dt: f64,
    ) -> Option<ContactForce> {
        hertz_sphere_sphere(bi, bj, reach, &self.pair, spring, dt)
    }
    #[inline]
    fn sphere_wall(&self, b: &Body, spring: &mut Vec3, dt: f64) -> Option<ContactForce> {
        hertz_sphere_wall(b, &self.wall, spring, dt)
    }
    fn pair_energy(&self, r_star: f64, delta: f64) -> f64 {
        hertz_energy(self.pair.e_star, r_star, delta)
    }
    fn wall_energy(&self, r: f64, delta: f64) -> f64 {
        hertz_energy(self.wall.e_star, r, delta)
    }
    fn critical_dt(&self, mass: f64, radius: f64, v0: f64, overlap0: f64) -> f64 {
        let m = &self.pair;
        let zeta = if m.damping_rate {
            0.0
        } else {
            m.damping_normal
        };
        let dt = crate::dem::dynamics::timestep::contact_critical_dt(
            mass,
            radius,
            self.wall.e_star,
            m.e_star,
            zeta,
            v0,
            overlap0,
        );
        match m.tangential {
            Tangential::Viscous => dt,
            // The sliding mode of a sphere on a tangential spring `k_t` (translation and
            // rolling together, effective mass 2m/7): ω_t² = 3.5 k_t/m, against ω_n² = k_n/m.
            Tangential::Spring => dt / (3.5 * m.stiffness_ratio).max(1.0).sqrt(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Elastic Hertz force `(4/3) E* √R* δ^{3/2}` \[N\] (the law computes it inline).
    fn hertz_elastic_force(e_star: f64, r_star: f64, delta: f64) -> f64 {
        4.0 / 3.0 * e_star * (r_star * delta).sqrt() * delta
    }

    /// The two rates of energy loss of contact `c` by their definitions (module docs), at the
    /// state it was computed from: `D_n = (f_e − f_n) v_n`, with `f_e` the Hertz force at its
    /// overlap (`E*`, `R*`), `f_n = c.force · n` and `v_n = n · (v_j − v_i)`, and
    /// `D_t = −f_t · v_c`, with `v_c` the velocity of `j`'s contact point relative to `i`'s
    /// \[W\]. The law returns neither: only the force parts they come from.
    fn rates(
        c: &ContactForce,
        e_star: f64,
        r_star: f64,
        n: Vec3,
        v_n: f64,
        v_c: Vec3,
    ) -> (f64, f64) {
        let f_e = hertz_elastic_force(e_star, r_star, c.overlap);
        let f_n = c.force.dot(&n);
        ((f_e - f_n) * v_n, -c.friction_force.dot(&v_c))
    }

    #[test]
    fn static_force_is_hertz() {
        let mat = ContactMaterial {
            e_star: 1.6e9,
            friction: 1.0,
            damping_normal: 0.25,
            damping_tangential: 0.05,
            damping_rate: false,
            tangential: Tangential::Viscous,
            stiffness_ratio: 1.0,
        };
        let b = |x: f64| Body {
            position: Vec3::new(x, 0.0, 0.0),
            velocity: Vec3::zeros(),
            omega: Vec3::zeros(),
            radius: 2.5e-4,
            mass: 2e-7,
        };
        let delta = 1e-6;
        let c = hertz_sphere_sphere(
            &b(0.0),
            &b(5e-4 - delta),
            5e-4,
            &mat,
            &mut Vec3::zeros(),
            0.0,
        )
        .unwrap();
        let f = 4.0 / 3.0 * 1.6e9 * (1.25e-4_f64).sqrt() * delta.powf(1.5);
        assert!((c.force.x - f).abs() < 1e-9 * f);
        assert!(
            hertz_sphere_sphere(&b(0.0), &b(5e-4), 5e-4, &mat, &mut Vec3::zeros(), 0.0).is_none()
        );
    }

    /// Power identity at one state: the contact's power on the bodies (forces on the centres
    /// and torques on the spins) plus the rate of its Hertz energy equals `−(D_n + D_t)`.
    #[test]
    fn dissipation_is_minus_the_rate_of_mechanical_energy() {
        let mat = ContactMaterial {
            e_star: 1.6e9,
            friction: 0.7,
            damping_normal: 0.25,
            damping_tangential: 0.3,
            damping_rate: false,
            tangential: Tangential::Viscous,
            stiffness_ratio: 1.0,
        };
        let (ri, rj) = (2.5e-4, 1.8e-4);
        let reach = ri + rj;
        for (k, (dv, wi, wj)) in [
            // approaching and sliding, viscous tangential force
            ((-0.01, 0.001, 0.0), (0.0, 0.0, 3.0), (1.0, 0.0, 0.0)),
            // approaching fast and spinning: Coulomb cap
            ((-0.5, 0.3, -0.2), (0.0, 200.0, 50.0), (-100.0, 0.0, 30.0)),
            // separating slowly: unclamped
            ((1e-4, 0.0, 0.02), (0.0, 0.0, 0.0), (0.0, 5.0, 0.0)),
            // separating fast: the clamp f_n = 0 is active
            ((10.0, 0.1, 0.0), (10.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
        ]
        .into_iter()
        .enumerate()
        {
            let n = Vec3::new(0.6, 0.0, 0.8);
            let d = reach - 2e-6;
            let bi = Body {
                position: Vec3::new(1e-3, 2e-3, -1e-3),
                velocity: Vec3::new(0.1, -0.2, 0.05),
                omega: Vec3::new(wi.0, wi.1, wi.2),
                radius: ri,
                mass: 1.7e-7,
            };
            let bj = Body {
                position: bi.position + n * d,
                velocity: bi.velocity + Vec3::new(dv.0, dv.1, dv.2),
                omega: Vec3::new(wj.0, wj.1, wj.2),
                radius: rj,
                mass: 0.6e-7,
            };
            let c = hertz_sphere_sphere(&bi, &bj, reach, &mat, &mut Vec3::zeros(), 0.0).unwrap();
            let power = c.force.dot(&bj.velocity) - c.force.dot(&bi.velocity)
                + c.torque_i.dot(&bi.omega)
                + c.torque_j.dot(&bj.omega);
            let r_star = ri * rj / reach;
            let v_n = n.dot(&(bj.velocity - bi.velocity));
            let du_dt = -hertz_elastic_force(mat.e_star, r_star, reach - d) * v_n;
            let scale = power.abs() + du_dt.abs();
            // The contact points' relative velocity (lever arms r_i d/(r_i + r_j)).
            let rel = bj.velocity - bi.velocity;
            let (li, lj) = (ri * d / reach, rj * d / reach);
            let v_c = rel - bj.omega.cross(&n) * lj - bi.omega.cross(&n) * li;
            let (d_n, d_t) = rates(&c, mat.e_star, r_star, n, v_n, v_c);
            let d_sum = d_n + d_t;
            // The dissipative parts of the force do exactly this work.
            let p_fric =
                c.friction_force.dot(&rel) + c.torque_i.dot(&bi.omega) + c.torque_j.dot(&bj.omega);
            assert!((c.damping_force.dot(&rel) + d_n).abs() < 1e-12 * scale);
            assert!((p_fric + d_t).abs() < 1e-12 * scale);
            // ≥ 0 in both branches of the clamp (module docs), also in floating point.
            assert!(
                d_n >= 0.0 && d_t >= 0.0,
                "case {k}: D_n {d_n:e}, D_t {d_t:e}"
            );
            assert!(
                (d_sum + power + du_dt).abs() < 1e-12 * scale,
                "case {k}: D {d_sum:e}, -(P + dU/dt) {:e}",
                -(power + du_dt)
            );
            if k == 3 {
                assert_eq!(c.force.dot(&n), 0.0, "clamp expected");
                assert!(d_n > 0.0);
            }
        }
    }

    /// State `[z, v_x, v_z, ω_y, E_n, E_t]` of a sphere on the wall: RK4 right-hand side.
    fn wall_rhs(y: &[f64; 6], b0: &Body, mat: &ContactMaterial) -> [f64; 6] {
        let b = Body {
            position: Vec3::new(0.0, 0.0, y[0]),
            velocity: Vec3::new(y[1], 0.0, y[2]),
            omega: Vec3::new(0.0, y[3], 0.0),
            ..*b0
        };
        let c = hertz_sphere_wall(&b, mat, &mut Vec3::zeros(), 0.0).unwrap_or_default();
        let inertia = 0.4 * b.mass * b.radius * b.radius;
        // The contact point `−z n` below the centre (`n = ẑ`, `R* = r`).
        let n = Vec3::z();
        let v_c = b.velocity - b.omega.cross(&n) * y[0].max(0.0);
        let (d_n, d_t) = rates(&c, mat.e_star, b.radius, n, b.velocity.z, v_c);
        [
            y[2],
            c.force.x / b.mass,
            c.force.z / b.mass,
            c.torque_i.y / inertia,
            d_n,
            d_t,
        ]
    }

    /// Integrates one bounce on the wall with RK4 (`steps` per undamped contact time) from
    /// `z = r`, `v = (v_x, 0, −v_z)`, `ω = 0` until the sphere leaves; returns
    /// (kinetic energy lost, integrated `D_n`, integrated `D_t`, `e = v_z'/v_z`).
    fn bounce(mat: &ContactMaterial, vx: f64, vz: f64, steps: usize) -> (f64, f64, f64, f64) {
        let b0 = Body {
            position: Vec3::zeros(),
            velocity: Vec3::zeros(),
            omega: Vec3::zeros(),
            radius: 2.5e-4,
            mass: 1.7e-7,
        };
        let inertia = 0.4 * b0.mass * b0.radius * b0.radius;
        let kin = |y: &[f64; 6]| {
            0.5 * b0.mass * (y[1] * y[1] + y[2] * y[2]) + 0.5 * inertia * y[3] * y[3]
        };
        let dt = hertz_contact_time(b0.mass, b0.radius, mat.e_star, vz) / steps as f64;
        let mut y = [b0.radius, vx, -vz, 0.0, 0.0, 0.0];
        let k0 = kin(&y);
        let add = |y: &[f64; 6], k: &[f64; 6], h: f64| -> [f64; 6] {
            std::array::from_fn(|i| y[i] + h * k[i])
        };
        for _ in 0..10 * steps {
            let k1 = wall_rhs(&y, &b0, mat);
            let k2 = wall_rhs(&add(&y, &k1, 0.5 * dt), &b0, mat);
            let k3 = wall_rhs(&add(&y, &k2, 0.5 * dt), &b0, mat);
            let k4 = wall_rhs(&add(&y, &k3, dt), &b0, mat);
            for i in 0..6 {
                y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            if y[0] > b0.radius && y[2] > 0.0 {
                break;
            }
        }
        assert!(y[0] > b0.radius, "still in contact");
        (k0 - kin(&y), y[4], y[5], y[2] / vz)
    }

    /// A damped normal bounce: the integrated `D_n` equals the kinetic energy lost,
    /// `½ m v² (1 − e²)`, to the quadrature error of RK4 on the non-smooth Hertz law (the
    /// clamp is active at the end of every damped contact, where `f_e ∝ δ^{3/2}` falls below
    /// `c_n v_n ∝ δ^{1/4}`). Measured: relative difference 1.4e-10 with 2,000 RK4 steps per
    /// contact time, 4.7e-12 with 20,000 (order ≈ 1.5: the law is not smooth at `δ = 0`);
    /// `e = 0.479`. Bound 1e-7.
    #[test]
    fn damped_bounce_dissipation_equals_energy_lost() {
        let mat = ContactMaterial {
            e_star: 5e9,
            friction: 0.0,
            damping_normal: 0.25,
            damping_tangential: 0.0,
            damping_rate: false,
            tangential: Tangential::Viscous,
            stiffness_ratio: 1.0,
        };
        let (lost, d_n, d_t, e) = bounce(&mat, 0.0, 1.0, 2_000);
        assert!(e > 0.3 && e < 0.9, "e = {e}");
        assert_eq!(d_t, 0.0);
        let m = 1.7e-7;
        assert!((lost - 0.5 * m * (1.0 - e * e)).abs() < 1e-12 * lost);
        assert!(
            (d_n - lost).abs() < 1e-7 * lost,
            "D_n {d_n:e}, lost {lost:e}"
        );
    }

    /// An oblique bounce with friction only (γ_n = 0): the sphere slides, starts to roll, and
    /// the integrated `D_t` equals the translational + rotational kinetic energy lost (14 % of
    /// the initial kinetic energy). Measured: relative difference 2.4e-9 (viscous, capped) and
    /// 5.4e-10 (Coulomb) with 2,000 steps, 3.7e-11 with 20,000. Bound 1e-7.
    #[test]
    fn friction_only_sliding_dissipation_equals_energy_lost() {
        for (mu, gamma_t) in [(0.3, 10.0), (1.0, 0.2)] {
            let mat = ContactMaterial {
                e_star: 5e9,
                friction: mu,
                damping_normal: 0.0,
                damping_tangential: gamma_t,
                damping_rate: false,
                tangential: Tangential::Viscous,
                stiffness_ratio: 1.0,
            };
            let (lost, d_n, d_t, e) = bounce(&mat, 1.0, 1.0, 2_000);
            assert!((e - 1.0).abs() < 1e-6, "e = {e}");
            assert_eq!(d_n, 0.0);
            assert!(lost > 0.01 * 1.7e-7, "lost {lost:e}");
            assert!(
                (d_t - lost).abs() < 1e-7 * lost,
                "D_t {d_t:e}, lost {lost:e}"
            );
        }
    }
}
