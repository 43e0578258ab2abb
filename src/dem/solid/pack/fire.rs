//! Overlap removal by energy minimisation with FIRE (Fast Inertial Relaxation Engine).
//!
//! Spheres of radii `r_i` in the box `[0, L]³` interact by the overlap energy
//!
//! ```text
//! U = Σ_{i<j} u(δ_ij) + Σ_i Σ_walls u(δ_iw),   δ_ij = max(0, r_i + r_j − |x_i − x_j|),
//!                                            δ_iw = max(0, r_i − distance of x_i to the wall),
//! u(δ) = δ0² (δ/δ0)^α / α                      (α = 2: the harmonic ½ δ²),
//! ```
//!
//! (unit masses; only the minimiser's path depends on them, not the minimum). The force of an
//! overlap is `u'(δ) = δ0 (δ/δ0)^(α−1)`, its stiffness `α − 1` at `δ = δ0`.
//! FIRE integrates `ẍ = −∇U` with semi-implicit Euler, mixes the velocity towards the force,
//! `v ← (1 − α) v + α |v| F/|F|`, grows the step while the power `P = F·v` stays positive and
//! stops dead (half a step back, `v = 0`, smaller step) when it turns negative.
//! Bitzek, Koskinen, Gähler, Moseler, Gumbsch, *Phys. Rev. Lett.* 97, 170201 (2006); the
//! half-step correction and the `dt_min` floor are those of "FIRE 2.0", Guénolé et al.,
//! *Comput. Mater. Sci.* 175, 109584 (2020).
//!
//! Determinism: forces are gathered per particle (each particle sums its own neighbours in
//! cell order) and global sums run over fixed-size chunks added in order, so the result is
//! bitwise the same at any rayon thread count.

use super::cells::PackNeighbours;
use crate::math::Vec3;
use rayon::prelude::*;

/// Chunk size of the deterministic parallel reductions.
const CHUNK: usize = 1024;

/// Knobs of the FIRE minimiser (lengths in units of the mean diameter).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FireParams {
    /// Initial step. Default 0.02.
    pub dt_start: f64,
    /// Largest step. Default 0.2 (the pair oscillation period at unit stiffness and mass is 2π/√2).
    pub dt_max: f64,
    /// Smallest step. Default 0.002.
    pub dt_min: f64,
    /// Steps with `P > 0` before the step may grow. Default 5.
    pub n_delay: usize,
    /// Step growth factor. Default 1.1.
    pub f_inc: f64,
    /// Step shrink factor. Default 0.5.
    pub f_dec: f64,
    /// Initial mixing parameter. Default 0.1.
    pub alpha_start: f64,
    /// Mixing decay factor. Default 0.99.
    pub f_alpha: f64,
    /// Converged when the largest net force on a particle is below this (units: stiffness ×
    /// mean diameter, i.e. an unbalanced overlap of this fraction of ⟨d⟩). Default 1e-6.
    pub force_tol: f64,
    /// Step cap. Default 20,000.
    pub max_steps: usize,
    /// Verlet skin of the neighbour lists (units of ⟨d⟩). Default 0.2.
    pub skin: f64,
    /// Exponent `α` of the overlap energy `δ0² (δ/δ0)^α / α`; 2 is harmonic. A larger `α`
    /// penalises the largest overlaps more and evens the overlap distribution out. Default 2.
    pub exponent: f64,
    /// Overlap scale `δ0` (units of ⟨d⟩) at which the stiffness is `α − 1`. Default 1
    /// (irrelevant for `α = 2`).
    pub overlap_scale: f64,
}

impl Default for FireParams {
    fn default() -> Self {
        Self {
            dt_start: 0.02,
            dt_max: 0.2,
            dt_min: 0.002,
            n_delay: 5,
            f_inc: 1.1,
            f_dec: 0.5,
            alpha_start: 0.1,
            f_alpha: 0.99,
            force_tol: 1e-6,
            max_steps: 20_000,
            skin: 0.2,
            exponent: 2.0,
            overlap_scale: 1.0,
        }
    }
}

/// What a minimisation did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FireInfo {
    /// Steps taken.
    pub steps: usize,
    /// Largest net force at the end.
    pub max_force: f64,
    /// Energy `U` at the end.
    pub energy: f64,
    /// Whether `max_force < force_tol` was reached.
    pub converged: bool,
    /// Neighbour-list rebuilds.
    pub rebuilds: usize,
}

/// The overlap law: force and energy of an overlap `δ > 0`.
#[derive(Debug, Clone, Copy)]
struct Law {
    exponent: f64,
    scale: f64,
}

impl Law {
    #[inline]
    fn eval(&self, delta: f64) -> (f64, f64) {
        if self.exponent == 2.0 {
            (delta, 0.5 * delta * delta)
        } else {
            let u = delta / self.scale;
            let m = self.exponent - 1.0;
            let f = self.scale
                * if m == m.round() {
                    u.powi(m as i32)
                } else {
                    u.powf(m)
                };
            (f, f * delta / self.exponent)
        }
    }
}

/// Net force and energy share of particle `i` (half of each pair energy, all of its walls).
fn force_on(
    i: usize,
    x: &[Vec3],
    radii: &[f64],
    box_sides: [f64; 3],
    nl: &PackNeighbours,
    law: &Law,
) -> (Vec3, f64) {
    let (p, ri) = (x[i], radii[i]);
    let mut f = Vec3::zeros();
    let mut e = 0.0;
    for &j in nl.row(i) {
        let j = j as usize;
        let d = p - x[j];
        let reach = ri + radii[j];
        let d2 = d.norm_squared();
        if d2 < reach * reach {
            let dist = d2.sqrt();
            let (fm, em) = law.eval(reach - dist);
            if dist > 0.0 {
                f += d * (fm / dist);
            } else {
                // Coincident centres: push apart along a fixed axis chosen by index order.
                f[0] += if i < j { -fm } else { fm };
            }
            e += 0.5 * em;
        }
    }
    for k in 0..3 {
        let lo = ri - p[k];
        if lo > 0.0 {
            let (fm, em) = law.eval(lo);
            f[k] += fm;
            e += em;
        }
        let hi = p[k] + ri - box_sides[k];
        if hi > 0.0 {
            let (fm, em) = law.eval(hi);
            f[k] -= fm;
            e += em;
        }
    }
    (f, e)
}

fn compute_forces(
    x: &[Vec3],
    radii: &[f64],
    box_sides: [f64; 3],
    nl: &PackNeighbours,
    law: &Law,
    f: &mut [Vec3],
) -> f64 {
    let energies: Vec<f64> = f
        .par_chunks_mut(CHUNK)
        .enumerate()
        .map(|(c, fc)| {
            let mut e = 0.0;
            for (k, fi) in fc.iter_mut().enumerate() {
                let (force, ei) = force_on(c * CHUNK + k, x, radii, box_sides, nl, law);
                *fi = force;
                e += ei;
            }
            e
        })
        .collect();
    energies.iter().sum()
}

/// `[Σ F·v, Σ |F|², Σ |v|², max |F|²]` with a fixed summation order.
fn reductions(f: &[Vec3], v: &[Vec3]) -> [f64; 4] {
    let parts: Vec<[f64; 4]> = f
        .par_chunks(CHUNK)
        .zip(v.par_chunks(CHUNK))
        .map(|(fc, vc)| {
            let mut r = [0.0; 4];
            for (fi, vi) in fc.iter().zip(vc) {
                let f2 = fi.norm_squared();
                r[0] += fi.dot(vi);
                r[1] += f2;
                r[2] += vi.norm_squared();
                r[3] = r[3].max(f2);
            }
            r
        })
        .collect();
    parts.iter().fold([0.0; 4], |a, r| {
        [a[0] + r[0], a[1] + r[1], a[2] + r[2], a[3].max(r[3])]
    })
}

/// Minimises the overlap energy of spheres `radii` at `x` in the box, in place.
///
/// Runs on a rayon worker ([`crate::dem::pool::on_pool`]), so the many small parallel loops
/// of a step do not each pay the cost of entering the pool.
pub fn relax(x: &mut [Vec3], radii: &[f64], box_sides: [f64; 3], p: &FireParams) -> FireInfo {
    crate::dem::pool::on_pool(|| relax_in_pool(x, radii, box_sides, p))
}

fn relax_in_pool(x: &mut [Vec3], radii: &[f64], box_sides: [f64; 3], p: &FireParams) -> FireInfo {
    let law = Law {
        exponent: p.exponent,
        scale: p.overlap_scale,
    };
    let n = x.len();
    let mut v = vec![Vec3::zeros(); n];
    let mut f = vec![Vec3::zeros(); n];
    let mut nl = PackNeighbours::build(x, radii, box_sides, p.skin);
    let mut anchor: Vec<Vec3> = x.to_vec();
    let mut info = FireInfo {
        rebuilds: 1,
        ..Default::default()
    };
    let mut energy = compute_forces(x, radii, box_sides, &nl, &law, &mut f);
    let (mut dt, mut alpha, mut n_pos) = (p.dt_start, p.alpha_start, 0usize);
    let half_skin2 = (0.5 * p.skin) * (0.5 * p.skin);
    for step in 0..p.max_steps {
        let [power, f2, _, fmax2] = reductions(&f, &v);
        info.steps = step;
        info.max_force = fmax2.sqrt();
        info.energy = energy;
        if info.max_force < p.force_tol {
            info.converged = true;
            return info;
        }
        if power > 0.0 {
            n_pos += 1;
            if n_pos > p.n_delay {
                dt = (dt * p.f_inc).min(p.dt_max);
                alpha *= p.f_alpha;
            }
        } else {
            n_pos = 0;
            dt = (dt * p.f_dec).max(p.dt_min);
            alpha = p.alpha_start;
            let back = 0.5 * dt;
            x.par_iter_mut().zip(v.par_iter_mut()).for_each(|(xi, vi)| {
                *xi -= *vi * back;
                *vi = Vec3::zeros();
            });
        }
        // Semi-implicit Euler: kick, mix, drift.
        v.par_iter_mut().zip(f.par_iter()).for_each(|(vi, fi)| {
            *vi += *fi * dt;
        });
        let [_, _, v2, _] = reductions(&f, &v);
        let scale = if f2 > 0.0 {
            alpha * (v2 / f2).sqrt()
        } else {
            0.0
        };
        v.par_iter_mut().zip(f.par_iter()).for_each(|(vi, fi)| {
            *vi = *vi * (1.0 - alpha) + *fi * scale;
        });
        x.par_iter_mut().zip(v.par_iter()).for_each(|(xi, vi)| {
            *xi += *vi * dt;
        });
        let moved = x
            .par_iter()
            .zip(anchor.par_iter())
            .any(|(xi, ai)| (xi - ai).norm_squared() > half_skin2);
        if moved {
            nl = PackNeighbours::build(x, radii, box_sides, p.skin);
            anchor.copy_from_slice(x);
            info.rebuilds += 1;
        }
        energy = compute_forces(x, radii, box_sides, &nl, &law, &mut f);
    }
    let [_, _, _, fmax2] = reductions(&f, &v);
    info.steps = p.max_steps;
    info.max_force = fmax2.sqrt();
    info.energy = energy;
    info
}
