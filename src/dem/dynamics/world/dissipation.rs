//! The energy the dissipative forces remove, measured on the discrete trajectory
//! ([`Dissipation`]): normal damping and friction of the contacts, axial beam damping.

use super::*;

/// Energy removed by the dissipative forces, split by mechanism \[J\]
/// ([`DemWorld::dissipated`]).
///
/// Measured, not a residual: the work the dissipative forces do on the discrete trajectory.
/// Those forces are the normal damping `(f_n − f_e) n` and the friction `f_t` (with its
/// torques) of every particle–particle and wall contact ([`crate::dem::dynamics::contact::hertz`]), and the axial beam
/// damping `−c (n · Δv) n` if `beam.damping_ratio > 0`. The forces of step `n+1` are evaluated
/// after the drift, at `x_{n+1}` with the half-step velocities `v_{n+1/2}` of velocity Verlet,
/// and act in two half-kicks, `v_{n+1/2} → v_{n+1}` (this step) and `v_{n+1} → v_{n+3/2}`
/// (the next). Within a kick the force is constant and its power `P(v) = F_d · v` (torques:
/// `T_d · ω`) is linear in the velocity, so the work of a kick is exactly `h P(v̄)` with the
/// mean velocity `v̄ = v_{after} ∓ (h/2) a` (`h = dt/2`, `a = F/m`, `α = T/I` the kick's total
/// acceleration). [`DemWorld::step`] adds the second half-kick of the previous forces before
/// its first half-kick and the first half-kick of the new forces after its second one: at
/// every full step `dissipated()` is the exact kinetic-energy change the dissipative forces
/// caused, so the energy balance `E_0 − E − W` is the Verlet error of the conservative forces
/// alone (O(dt²), measured in `tests/dem_impact_balance.rs`).
///
/// The simpler quadrature "instantaneous rate `D(x_{n+1}, v_{n+1/2})` × dt per force
/// evaluation" (the rates of [`crate::dem::dynamics::contact::ContactForce`]) samples the rate half a step off
/// and is only first order: on 300-sphere impacts at 5 m/s it left a balance error of
/// 2.9e-5 / 1.5e-5 / 7.4e-6 of `E_0` at dt = 0.5 / 0.25 / 0.125 `dt_crit` (0.03 % of the
/// dissipated energy at the default step).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Dissipation {
    /// Normal damping of Hertz contacts (particle–particle and wall).
    pub normal: f64,
    /// Friction (tangential force) of Hertz contacts (particle–particle and wall).
    pub friction: f64,
    /// Axial damping of the intact beams (0 unless `beam.damping_ratio > 0`).
    pub beam_damping: f64,
}

impl Dissipation {
    /// Sum of the three terms.
    pub fn total(&self) -> f64 {
        self.normal + self.friction + self.beam_damping
    }
}

impl std::ops::AddAssign for Dissipation {
    fn add_assign(&mut self, o: Self) {
        self.normal += o.normal;
        self.friction += o.friction;
        self.beam_damping += o.beam_damping;
    }
}

impl DemWorld {
    /// Energy dissipated by damping and friction since the world was made (the work of the
    /// dissipative forces on the discrete trajectory, exact at every full step; see
    /// [`Dissipation`]) \[J\].
    pub fn dissipated(&self) -> Dissipation {
        self.dissipated
    }

    /// Keeps the axial damping forces of the beams of the current force evaluation (if
    /// damped); the pair loop keeps the dissipative forces of the pairs, the per-particle
    /// gather those of the wall contacts.
    pub(super) fn store_beam_damping(&mut self) {
        let p = &self.particles;
        let zeta = self.beam_mat.damping_ratio;
        if zeta > 0.0 {
            let bonds = &self.bonds;
            let k = &self.beam_k;
            self.beam_damp.resize(bonds.len(), Vec3::zeros());
            self.beam_damp
                .par_iter_mut()
                .enumerate()
                .with_min_len(MIN_LEN)
                .for_each(|(b, out)| {
                    *out = if bonds.broken[b] {
                        Vec3::zeros()
                    } else {
                        // The axial damping of the beam law: force −c (n · Δv) n on j.
                        let [i, j] = bonds.pairs[b];
                        let (i, j) = (i as usize, j as usize);
                        let n = (p.position[j] - p.position[i]).normalize();
                        let m_star = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
                        let c = 2.0 * zeta * (m_star * k[b].axial).sqrt();
                        n * (-c * n.dot(&(p.velocity[j] - p.velocity[i])))
                    };
                });
        }
    }

    /// Energy the stored dissipative forces remove in a half-kick of length `h` that has just
    /// been done (`sign = −1`) or is about to be done (`sign = +1`): `−h P(v + sign (h/2) a)`
    /// with the current velocities and accelerations (see [`Dissipation`]). Summed in a fixed
    /// order (pair slots in chunks, then the wall contacts, then the beams in chunks).
    pub(super) fn kick_work(&self, h: f64, sign: f64) -> Dissipation {
        let p = &self.particles;
        let s = sign * 0.5 * h;
        // Mean velocity and angular velocity of particle i over the kick.
        let mean = |i: usize| -> (Vec3, Vec3) {
            if p.driven[i] {
                (p.velocity[i], p.omega[i])
            } else {
                (
                    p.velocity[i] + p.force[i] * (s / p.mass[i]),
                    p.omega[i] + p.torque[i] * (s / p.inertia(i)),
                )
            }
        };
        let mut d = Dissipation::default();
        if self.contact_state.contacts > 0 {
            let nl = &self.neighbors;
            let active = &self.contact_state.active;
            let sums: Vec<[f64; 2]> = self
                .contact_state
                .active_out
                .par_chunks(SUM_CHUNK)
                .enumerate()
                .map(|(ch, outs)| {
                    let mut a = [0.0, 0.0];
                    for (k, o) in outs.iter().enumerate() {
                        if o.damping == Vec3::zeros() && o.friction == Vec3::zeros() {
                            continue;
                        }
                        let [i, j] = nl.pairs[active[ch * SUM_CHUNK + k] as usize];
                        let ((vi, wi), (vj, wj)) = (mean(i as usize), mean(j as usize));
                        let rel = vj - vi;
                        a[0] += o.damping.dot(&rel);
                        a[1] += o.friction.dot(&rel) + o.torque_i.dot(&wi) + o.torque_j.dot(&wj);
                    }
                    a
                })
                .collect();
            for a in sums {
                d.normal -= h * a[0];
                d.friction -= h * a[1];
            }
        }
        for o in &self.contact_state.wall_out {
            let (v, w) = mean(o.particle as usize);
            d.normal -= h * o.damping.dot(&v);
            d.friction -= h * (o.friction.dot(&v) + o.torque.dot(&w));
        }
        if self.beam_mat.damping_ratio > 0.0 && !self.beam_damp.is_empty() {
            let bonds = &self.bonds;
            let sums: Vec<f64> = self
                .beam_damp
                .par_chunks(SUM_CHUNK)
                .enumerate()
                .map(|(ch, fs)| {
                    let mut a = 0.0;
                    for (k, f) in fs.iter().enumerate() {
                        let b = ch * SUM_CHUNK + k;
                        if bonds.broken[b] {
                            continue;
                        }
                        let [i, j] = bonds.pairs[b];
                        a += f.dot(&(mean(j as usize).0 - mean(i as usize).0));
                    }
                    a
                })
                .collect();
            for a in sums {
                d.beam_damping -= h * a;
            }
        }
        d
    }
}
