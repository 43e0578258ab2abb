//! Critical time step of a bonded sample: `dt_crit = 2/√λ_max` with `λ_max` the largest
//! eigenvalue of `M⁻¹K`, `K` the stiffness of the intact beam network linearised at the current
//! configuration (6 DOF per particle: translation and rotation, masses `m` and inertias
//! `(2/5) m r²`). Velocity Verlet is stable for `ω_max dt < 2` (Hairer, Lubich, Wanner 2006,
//! §I.5; the central-difference limit of Belytschko, Liu, Moran, *Nonlinear Finite Elements*,
//! 2000, §6.3).
//!
//! `λ_max` comes from the symmetric `A = M^{-1/2} K M^{-1/2}`, applied matrix-free beam by
//! beam with the linearised Euler–Bernoulli element of [`crate::dem::solid::beam_law`], either by power
//! iteration (Rayleigh quotient) or by Lanczos on the same products (default; far fewer
//! products when the top of the spectrum is dense). Both estimates increase monotonically
//! towards `λ_max` (so `dt_crit` is approached from above); the iteration stops when the
//! estimate changes by less than `tolerance` over 10 iterations. An estimate that has not
//! converged within `max_iterations` is an error ([`CriticalDtError::NotConverged`]), never
//! used: it lies below `λ_max`, so its step would lie above the real limit.
//! Two more limits cover every stiffness that can act ([`damped_limit`],
//! [`contact_critical_dt`]): viscous damping shortens the stable step of an oscillator of
//! damping ratio `ζ` to `(2/ω)(√(1+ζ²) − ζ)` (central differences with damping: Belytschko,
//! Liu, Moran 2000, §6.3.2), applied to the beam network with the axial beam damping ratio;
//! and a Hertz contact, whose stiffness `2E*√(R δ)` grows with the overlap, is bounded at the
//! largest overlap an impact at `v0` can make (the sphere's whole kinetic energy stored in
//! one contact), with its damping ratio `γ_n`. The step of an impact is `dt_fraction` × the
//! smallest of the three (a given `time.dt` above any of them is refused), decided in one
//! place: [`crate::dem::dynamics::step::TimeStep::decide`].
//!
//! Params / Info / Error triple after faer's `conjugate_gradient`.

use crate::dem::solid::beam_law::BeamMaterial;
use crate::dem::solid::bond::BondSet;
use crate::dem::solid::particle::ParticleSet;
use crate::math::Vec3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use thiserror::Error;

/// How `λ_max` is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EigenMethod {
    /// Plain power iteration with the Rayleigh quotient (slow when the top of the spectrum
    /// is dense: thousands of products at 12,000 particles).
    Power,
    /// Lanczos (Krylov acceleration of the power iteration from the same products; the top
    /// Ritz value of the tridiagonal matrix, by Sturm bisection; Golub & Van Loan,
    /// *Matrix Computations*, §10.1). Converges in ~100 products. The default.
    Lanczos,
}

/// Settings of the eigenvalue iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalDtParams {
    /// The iteration. Default [`EigenMethod::Lanczos`].
    pub method: EigenMethod,
    /// Maximum number of iterations. Default 2000.
    pub max_iterations: usize,
    /// Relative change of the Rayleigh quotient over 10 iterations that ends the iteration.
    /// Default 1e-7.
    pub tolerance: f64,
    /// Seed of the random start vector. Default 0.
    pub seed: u64,
}

impl Default for CriticalDtParams {
    fn default() -> Self {
        Self {
            method: EigenMethod::Lanczos,
            max_iterations: 2000,
            tolerance: 1e-7,
            seed: 0,
        }
    }
}

/// Result of the estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalDtInfo {
    /// `2/√λ_max` \[s\].
    pub dt_critical: f64,
    /// `λ_max` \[1/s²\].
    pub lambda_max: f64,
    /// Iterations done.
    pub iterations: usize,
    /// Whether the tolerance was met.
    pub converged: bool,
}

/// Why no estimate could be made.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CriticalDtError {
    /// No intact beam: the network has no stiffness (give `time.dt` explicitly).
    #[error("the sample has no intact beam, so its critical time step cannot be estimated; give time.dt explicitly")]
    NoBeams,
    /// The iteration stopped at `max_iterations` before its tolerance was met. Its estimate
    /// approaches `λ_max` from below (the step from above), so it is not a safe bound.
    #[error(
        "the critical time step estimate did not converge in {iterations} iterations (last \
         estimate {dt_estimate:e} s, relative change {change:e} over 10 iterations, tolerance \
         {tolerance:e}); the estimate lies above the true limit, so it is not used: give \
         time.dt explicitly, well below {dt_estimate:e} s"
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// `2/√λ` of the last estimate \[s\].
        dt_estimate: f64,
        /// Relative change of the estimate over its last 10 iterations.
        change: f64,
        /// The tolerance that was not met.
        tolerance: f64,
    },
}

/// The stable step of an oscillator of critical step `dt` with viscous damping ratio `zeta`:
/// `dt (√(1 + ζ²) − ζ)` (1 without damping, 0.41 at critical damping, 0.099 at ζ = 5).
pub fn damped_limit(dt: f64, zeta: f64) -> f64 {
    dt * ((1.0 + zeta * zeta).sqrt() - zeta)
}

/// The critical step of the stiffest Hertz contact an impact at `v0` can make, for spheres of
/// mass `mass` and radius `radius`: against the wall (effective modulus `e_wall`, approach speed
/// `v0`, mass `m`, `R = r`) and between two of them (`e_pair`, approach speed `2 v0`, reduced
/// mass `m/2`, `R* = r/2`). The largest overlap is the one that stores the whole approach
/// energy, `½ m v² = (8/15) E* √R δ^{5/2}` (capped at `R`), where the tangent stiffness
/// `k = 2E*√(R δ)` gives `ω = √(k/m)`; on top of the largest overlap `overlap0` the body
/// already holds (unbonded neighbours of the packing) \[m\]; with the contact damping ratio
/// `gamma` ([`damped_limit`]). \[s\]
pub fn contact_critical_dt(
    mass: f64,
    radius: f64,
    e_wall: f64,
    e_pair: f64,
    gamma: f64,
    v0: f64,
    overlap0: f64,
) -> f64 {
    let crit = |m: f64, r: f64, e: f64, v: f64| {
        let reach = ((15.0 * m * v * v) / (16.0 * e * r.sqrt())).powf(0.4);
        let delta = (reach + overlap0).min(r);
        let k = 2.0 * e * (r * delta).sqrt();
        2.0 / (k / m).sqrt()
    };
    let wall = crit(mass, radius, e_wall, v0);
    let pair = crit(0.5 * mass, 0.5 * radius, e_pair, 2.0 * v0);
    damped_limit(wall.min(pair), gamma)
}

/// Linearised beam network: `(K u)` for translations `u` and rotations `phi`, written into
/// `out_f`, `out_t` (forces/torques are `−K u`). Driven particles are held (zero DOF).
pub struct BeamOperator<'a> {
    particles: &'a ParticleSet,
    bonds: &'a BondSet,
    mat: BeamMaterial,
    buf: Vec<[Vec3; 3]>,
}

impl<'a> BeamOperator<'a> {
    /// The operator of the intact beams of `bonds` at the particles' current configuration.
    pub fn new(particles: &'a ParticleSet, bonds: &'a BondSet, mat: BeamMaterial) -> Self {
        Self {
            particles,
            bonds,
            mat,
            buf: vec![[Vec3::zeros(); 3]; bonds.len()],
        }
    }

    /// Computes `K [u; phi]` into `(ku, kphi)`.
    pub fn apply(&mut self, u: &[Vec3], phi: &[Vec3], ku: &mut [Vec3], kphi: &mut [Vec3]) {
        let p = self.particles;
        let b = self.bonds;
        let mat = self.mat;
        self.buf
            .par_iter_mut()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(k, out)| {
                if b.broken[k] {
                    *out = [Vec3::zeros(); 3];
                    return;
                }
                let [i, j] = b.pairs[k];
                let (i, j) = (i as usize, j as usize);
                let c = p.position[j] - p.position[i];
                let l = c.norm();
                let n = c / l;
                let (k_ax, k_b, k_t) = mat.stiffness(b.radius[k], b.rest_length[k]);
                let du = u[j] - u[i];
                let psi = n.cross(&du) / l;
                let perp = |v: Vec3| v - n * n.dot(&v);
                let th_i = perp(phi[i]) - psi;
                let th_j = perp(phi[j]) - psi;
                let m_i = k_b * (4.0 * th_i + 2.0 * th_j);
                let m_j = k_b * (2.0 * th_i + 4.0 * th_j);
                let f_j = -k_ax * n.dot(&du) * n + (m_i + m_j).cross(&n) / l;
                let tau = n.dot(&(phi[j] - phi[i]));
                let t_i = k_t * tau * n - m_i;
                let t_j = -k_t * tau * n - m_j;
                *out = [f_j, t_i, t_j];
            });
        let buf = &self.buf;
        ku.par_iter_mut()
            .zip(kphi.par_iter_mut())
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, (f, t))| {
                let mut sf = Vec3::zeros();
                let mut st = Vec3::zeros();
                if !p.driven[i] {
                    for l in b.links(i) {
                        let o = &buf[l.bond as usize];
                        if (l.other as usize) > i {
                            sf -= o[0];
                            st += o[1];
                        } else {
                            sf += o[0];
                            st += o[2];
                        }
                    }
                }
                *f = -sf;
                *t = -st;
            });
    }
}

/// `A = M^{-1/2} K M^{-1/2}` on vectors `[translations; rotations]` of length `2n`.
struct Scaled<'a> {
    op: BeamOperator<'a>,
    sm: Vec<f64>,
    si: Vec<f64>,
    u: Vec<Vec3>,
    phi: Vec<Vec3>,
    ku: Vec<Vec3>,
    kphi: Vec<Vec3>,
}

impl Scaled<'_> {
    fn apply(&mut self, x: &[Vec3], y: &mut [Vec3]) {
        let n = self.sm.len();
        for i in 0..n {
            self.u[i] = x[i] * self.sm[i];
            self.phi[i] = x[n + i] * self.si[i];
        }
        self.op
            .apply(&self.u, &self.phi, &mut self.ku, &mut self.kphi);
        for i in 0..n {
            y[i] = self.ku[i] * self.sm[i];
            y[n + i] = self.kphi[i] * self.si[i];
        }
    }
}

fn dot(a: &[Vec3], b: &[Vec3]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x.dot(y)).sum()
}

/// Largest eigenvalue of the symmetric tridiagonal matrix with diagonal `a` and
/// off-diagonal `b` (`b.len() = a.len() − 1`), by Sturm-sequence bisection.
fn tridiagonal_max_eigenvalue(a: &[f64], b: &[f64]) -> f64 {
    let k = a.len();
    let below = |x: f64| -> usize {
        let mut count = 0;
        let mut d = a[0] - x;
        if d < 0.0 {
            count += 1;
        }
        for i in 1..k {
            let dd = if d == 0.0 { 1e-300 } else { d };
            d = a[i] - x - b[i - 1] * b[i - 1] / dd;
            if d < 0.0 {
                count += 1;
            }
        }
        count
    };
    let mut lo = a.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let mut hi = (0..k)
        .map(|i| {
            a[i] + if i > 0 { b[i - 1].abs() } else { 0.0 }
                + if i + 1 < k { b[i].abs() } else { 0.0 }
        })
        .fold(f64::NEG_INFINITY, f64::max);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if below(mid) == k {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Estimates the critical step of the intact beam network of `bonds` on `particles`.
pub fn critical_dt(
    particles: &ParticleSet,
    bonds: &BondSet,
    mat: BeamMaterial,
    params: &CriticalDtParams,
) -> Result<CriticalDtInfo, CriticalDtError> {
    if bonds.intact_count() == 0 {
        return Err(CriticalDtError::NoBeams);
    }
    let n = particles.len();
    let mut a = Scaled {
        op: BeamOperator::new(particles, bonds, mat),
        sm: (0..n).map(|i| 1.0 / particles.mass[i].sqrt()).collect(),
        si: (0..n).map(|i| 1.0 / particles.inertia(i).sqrt()).collect(),
        u: vec![Vec3::zeros(); n],
        phi: vec![Vec3::zeros(); n],
        ku: vec![Vec3::zeros(); n],
        kphi: vec![Vec3::zeros(); n],
    };
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let mut x: Vec<Vec3> = (0..2 * n)
        .map(|k| {
            if particles.driven[k % n] {
                Vec3::zeros()
            } else {
                Vec3::new(
                    rng.random::<f64>() - 0.5,
                    rng.random::<f64>() - 0.5,
                    rng.random::<f64>() - 0.5,
                )
            }
        })
        .collect();
    let s = 1.0 / dot(&x, &x).sqrt();
    x.iter_mut().for_each(|v| *v *= s);
    let mut y = vec![Vec3::zeros(); 2 * n];
    let mut history: Vec<f64> = Vec::new();
    let mut converged = false;
    let mut it = 0;
    let mut lambda = 0.0;
    match params.method {
        EigenMethod::Power => {
            while it < params.max_iterations {
                it += 1;
                a.apply(&x, &mut y);
                lambda = dot(&x, &y);
                history.push(lambda);
                let s = 1.0 / dot(&y, &y).sqrt();
                for (xi, yi) in x.iter_mut().zip(&y) {
                    *xi = yi * s;
                }
                if it > 10 && (lambda - history[it - 11]).abs() <= params.tolerance * lambda {
                    converged = true;
                    break;
                }
            }
        }
        EigenMethod::Lanczos => {
            let mut prev = vec![Vec3::zeros(); 2 * n];
            let (mut alpha, mut beta) = (Vec::new(), Vec::new());
            let mut b_prev = 0.0;
            while it < params.max_iterations {
                it += 1;
                a.apply(&x, &mut y);
                let al = dot(&x, &y);
                for k in 0..2 * n {
                    y[k] -= al * x[k] + b_prev * prev[k];
                }
                alpha.push(al);
                let b = dot(&y, &y).sqrt();
                lambda = tridiagonal_max_eigenvalue(&alpha, &beta);
                history.push(lambda);
                if b <= 1e-14 * lambda.abs() {
                    converged = true; // invariant subspace: exact
                    break;
                }
                if it > 10 && (lambda - history[it - 11]).abs() <= params.tolerance * lambda {
                    converged = true;
                    break;
                }
                beta.push(b);
                std::mem::swap(&mut prev, &mut x);
                for (xi, yi) in x.iter_mut().zip(&y) {
                    *xi = yi / b;
                }
                b_prev = b;
            }
        }
    }
    if !converged {
        let k = history.len();
        let change = if k > 10 {
            (lambda - history[k - 11]).abs() / lambda
        } else {
            f64::INFINITY
        };
        return Err(CriticalDtError::NotConverged {
            iterations: it,
            dt_estimate: 2.0 / lambda.sqrt(),
            change,
            tolerance: params.tolerance,
        });
    }
    Ok(CriticalDtInfo {
        dt_critical: 2.0 / lambda.sqrt(),
        lambda_max: lambda,
        iterations: it,
        converged,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damping_shortens_the_stable_step_of_an_oscillator() {
        // Central differences on x'' + 2ζω x' + ω² x = 0 with the damping force taken at the
        // half-step velocity is stable up to dt = (2/ω)(√(1+ζ²) − ζ): check a hair below and
        // above it by running the recurrence.
        let w: f64 = 1.0;
        for zeta in [0.0, 0.3, 1.0, 5.0] {
            let dt_c = damped_limit(2.0 / w, zeta);
            let grows = |dt: f64| {
                // The DEM's scheme: the force of step n+1 is evaluated at x_{n+1} with the
                // half-step velocity and acts in both half-kicks around t_{n+1}.
                let (mut x, mut v) = (1.0f64, 0.0f64);
                let mut a = -w * w * x;
                for _ in 0..20_000 {
                    let vh = v + 0.5 * dt * a;
                    x += dt * vh;
                    a = -w * w * x - 2.0 * zeta * w * vh;
                    v = vh + 0.5 * dt * a;
                }
                x.is_nan() || x.abs() >= 1e3
            };
            assert!(!grows(0.98 * dt_c), "zeta {zeta}: unstable below the limit");
            assert!(grows(1.05 * dt_c), "zeta {zeta}: stable above the limit");
        }
    }

    #[test]
    fn the_contact_step_falls_with_speed_as_v_to_the_minus_one_fifth() {
        // ω ∝ δ^{1/4} ∝ v^{1/5}: a ten times faster impact shortens the step by 10^{-1/5}.
        let (m, r, e) = (1.96e-7, 2.5e-4, 3.07e9);
        let a = contact_critical_dt(m, r, e, 1.6e9, 0.0, 1.0, 0.0);
        let b = contact_critical_dt(m, r, e, 1.6e9, 0.0, 10.0, 0.0);
        assert!((b / a - 10f64.powf(-0.2)).abs() < 1e-12, "{}", b / a);
    }

    #[test]
    fn sturm_bisection_finds_the_top_eigenvalue() {
        // Tridiagonal (2, -1): eigenvalues 2 - 2 cos(kπ/(m+1)).
        let m = 50;
        let a = vec![2.0; m];
        let b = vec![-1.0; m - 1];
        let exact = 2.0 - 2.0 * (m as f64 * std::f64::consts::PI / (m as f64 + 1.0)).cos();
        assert!((tridiagonal_max_eigenvalue(&a, &b) - exact).abs() < 1e-12);
    }
}
