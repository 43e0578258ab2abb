//! Time stepping of the fixed-normal polytope: `dh_i/dt = F_i(h) = −ω_i / A_i(h)`, or for the
//! power flow `V = K^P` ([`PolytopeFlow::power`]) `F_i = −(ω_i/A_i)^P`, whose linearly implicit
//! system is, row `i` scaled by `A_i^(P+1)/(P ω_i^P)`, the symmetric
//! `(diag(A_i^(P+1)/(P ω_i^P)) − Δt J) Δh = −Δt A/P` (the one below at `P = 1`).
//!
//! * **Linearly implicit Euler** (Rosenbrock–Euler; Hairer & Wanner, *Solving ODEs II*, §IV.7):
//!   `(I − Δt ∂F/∂h) Δh = Δt F(h)`. With `∂F_i/∂h_j = (ω_i/A_i²) ∂A_i/∂h_j` and the symmetric
//!   area Jacobian `J = ∂A/∂h` (see [`super::polytope`]), multiplying row `i` by `A_i²/ω_i`
//!   gives the *symmetric* system `(diag(A_i²/ω_i) − Δt J) Δh = −Δt A`, solved by a sparse
//!   Cholesky factorisation (faer). It is positive definite for small enough `Δt`; a failed
//!   factorisation rejects the step. Normals with `ω_i = 0` (flat faces in the
//!   [`FaceShare::Zero`](super::normals::FaceShare) scheme) do not move and are not unknowns.
//! * **Explicit Euler** `Δh = Δt F(h)`: exists to chart its stability limit; it fails (a facet is
//!   lost, or the error grows without bound) above a CFL-like bound `Δt ≲ min_i A_i² / (ω_i |J_ii|)`.
//! * **Error estimate**: the Euler–trapezoid difference `e = (Δt/2) max_i |F_i(h + Δh) − F_i(h)|`,
//!   compared with `tol × V^{1/3}`, and the step's discrete Gauss–Bonnet defect
//!   `|ΔV + 4π Δt| / V` compared with `0.1 tol` (both `O(Δt²)` per step); step-size update
//!   `Δt ← Δt · clamp(0.9 (tol/e)^{1/2}, 0.2, 2)`.
//! * **Rejection** when a facet with `ω_i > 0` would become inactive (its dual point falls
//!   inside the hull of the others), when a support number would turn non-positive, or when the
//!   factorisation fails.

use super::hull::Hull3;
use super::normals::NormalSet;
use super::polytope::{dual_points, Geometry};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};

/// Which time integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// Linearly implicit Euler (one sparse SPD solve per step).
    Implicit,
    /// Explicit Euler.
    Explicit,
}

/// Why a trial step was rejected.
#[derive(Debug, Clone, PartialEq)]
pub enum Rejection {
    /// The implicit matrix is not positive definite at this step size.
    NotPositiveDefinite,
    /// Facet `index` (with `ω > 0`) would become inactive.
    FacetLost {
        /// Normal index.
        index: usize,
    },
    /// A flat face (`ω = 0`) would vanish while still larger than the event threshold: shorten
    /// the step to locate its extinction.
    FaceTooFast {
        /// Normal index.
        index: usize,
    },
    /// Support number `index` would become non-positive (origin left the body).
    NonPositive {
        /// Normal index.
        index: usize,
    },
    /// The hull of the dual points could not be built.
    Hull(String),
}

/// Counters of the stepping.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected trial steps.
    pub rejected: usize,
    /// Edge flips in hull repairs.
    pub flips: usize,
    /// Hull rebuilds from scratch (repair got stuck).
    pub rebuilds: usize,
    /// Symbolic factorisations (sparsity pattern changed).
    pub symbolic: usize,
    /// Rejected trial steps by reason (they add up to `rejected`).
    pub rejected_by: RejectionCounts,
}

/// Rejected trial steps by reason.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RejectionCounts {
    /// Error estimate above the tolerance.
    pub error: usize,
    /// [`Rejection::NotPositiveDefinite`].
    pub not_positive_definite: usize,
    /// [`Rejection::FacetLost`].
    pub facet_lost: usize,
    /// [`Rejection::FaceTooFast`].
    pub face_too_fast: usize,
    /// [`Rejection::NonPositive`].
    pub non_positive: usize,
    /// [`Rejection::Hull`].
    pub hull: usize,
    /// A flat face vanished within a step longer than the event resolution: the step is
    /// shortened so the extinction lands within `Δμ ≤ EVENT_DMU` (see [`super::run()`]).
    pub event: usize,
}

impl RejectionCounts {
    /// Counts one rejection `r`.
    pub fn count(&mut self, r: &Rejection) {
        match r {
            Rejection::NotPositiveDefinite => self.not_positive_definite += 1,
            Rejection::FacetLost { .. } => self.facet_lost += 1,
            Rejection::FaceTooFast { .. } => self.face_too_fast += 1,
            Rejection::NonPositive { .. } => self.non_positive += 1,
            Rejection::Hull(_) => self.hull += 1,
        }
    }
}

/// A computed trial step, not yet accepted.
#[derive(Debug, Clone)]
pub struct Trial {
    /// Step size.
    pub dt: f64,
    /// New support numbers.
    pub h: Vec<f64>,
    /// New dual hull.
    pub hull: Hull3,
    /// New geometry.
    pub geom: Geometry,
    /// Error estimate relative to the tolerance (accept if ≤ 1).
    pub err: f64,
    /// Flat faces that became inactive in this step.
    pub extinct: Vec<usize>,
}

/// The state of the polytope flow.
#[derive(Debug, Clone)]
pub struct PolytopeFlow {
    /// Normals and shares.
    pub normals: NormalSet,
    /// Support numbers.
    pub h: Vec<f64>,
    /// Hull of the dual points.
    pub hull: Hull3,
    /// Current geometry.
    pub geom: Geometry,
    /// Time.
    pub t: f64,
    /// Counters.
    pub stats: StepStats,
    /// Area of each flat face at the start (event threshold reference).
    pub face_area0: Vec<f64>,
    /// A flat face may vanish within one step once its area is below this fraction of its
    /// initial area.
    pub extinction_fraction: f64,
    /// Per-step volume defect allowed, in units of `tol` (relative to `V`).
    pub volume_tol: f64,
    /// The power `P` of the flow `V = K^P`: facet speeds `F_i = −(ω_i/A_i)^P`. Default 1
    /// (the Gauss curvature flow; the arithmetic of `P = 1` is exactly that of the plain
    /// scheme, so its output is bitwise unchanged).
    pub power: f64,
    symbolic: Option<(Vec<usize>, Vec<usize>, SymbolicLlt<usize>)>,
}

/// Errors building the initial state.
#[derive(Debug, Clone, PartialEq)]
pub enum InitError {
    /// Some normals are not facets of the initial polytope.
    Inactive {
        /// How many.
        count: usize,
    },
    /// The hull of the dual points failed.
    Hull(String),
}

impl PolytopeFlow {
    /// The flow from support numbers `h` (every normal must be an active facet).
    pub fn new(normals: NormalSet, h: Vec<f64>) -> Result<Self, InitError> {
        let (hull, geom) =
            Geometry::from_scratch(&normals.n, &h).map_err(|e| InitError::Hull(e.to_string()))?;
        let count = geom.active.iter().filter(|&&a| !a).count();
        if count > 0 {
            return Err(InitError::Inactive { count });
        }
        let face_area0 = geom.area.clone();
        Ok(Self {
            normals,
            h,
            hull,
            geom,
            t: 0.0,
            stats: StepStats::default(),
            face_area0,
            extinction_fraction: 1e-6,
            volume_tol: 0.1,
            power: 1.0,
            symbolic: None,
        })
    }

    /// Facet speeds `F_i = −(ω_i / A_i)^P` (0 for inactive facets and for `ω_i = 0`).
    pub fn speeds(&self) -> Vec<f64> {
        speeds_pow(&self.normals.omega, &self.geom, self.power)
    }

    /// `dV/dt = Σ A_i F_i` of the current state (`−Σ ω_i = −4π` for `P = 1`).
    pub fn volume_rate(&self) -> f64 {
        self.speeds()
            .iter()
            .zip(&self.geom.area)
            .map(|(f, a)| f * a)
            .sum()
    }

    /// The explicit-Euler stability bound of the current state, `Δt_crit = 2 / ρ`, with `ρ` the
    /// spectral radius of `∂F/∂h = diag(ω/A²) J` on the moving facets, by 300 power
    /// iterations on the similar symmetric matrix `D^½ J D^½`, `D = diag(ω/A²)` (its spectrum
    /// is real; the stiff modes are the negative ones). It scales like `size³`: a fixed explicit
    /// step that is stable now becomes unstable as the body shrinks.
    pub fn explicit_bound(&self) -> f64 {
        let (diag, off) = self.geom.jacobian();
        let n = self.h.len();
        let moving: Vec<bool> = (0..n)
            .map(|i| self.geom.active[i] && self.normals.omega[i] > 0.0)
            .collect();
        let d: Vec<f64> = (0..n)
            .map(|i| {
                if !moving[i] {
                    0.0
                } else if self.power == 1.0 {
                    (self.normals.omega[i]).sqrt() / self.geom.area[i]
                } else {
                    // ∂F_i/∂h_j = P ω_i^P A_i^(−P−1) J_ij.
                    let (w, a, q) = (self.normals.omega[i], self.geom.area[i], self.power);
                    (q * w.powf(q) / a.powf(q + 1.0)).sqrt()
                }
            })
            .collect();
        let matvec = |x: &[f64], y: &mut [f64]| {
            for i in 0..n {
                y[i] = diag[i] * d[i] * d[i] * x[i];
            }
            for &(i, j, v) in &off {
                let (i, j) = (i as usize, j as usize);
                y[i] += d[i] * v * d[j] * x[j];
                y[j] += d[j] * v * d[i] * x[i];
            }
        };
        let mut x: Vec<f64> = (0..n)
            .map(|i| {
                if moving[i] {
                    (1.0 + i as f64).sin()
                } else {
                    0.0
                }
            })
            .collect();
        let mut y = vec![0.0; n];
        let mut rho = 0.0;
        for _ in 0..300 {
            matvec(&x, &mut y);
            let norm = y.iter().map(|v| v * v).sum::<f64>().sqrt();
            let xn = x.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm == 0.0 || xn == 0.0 {
                break;
            }
            rho = norm / xn;
            for (xi, yi) in x.iter_mut().zip(&y) {
                *xi = yi / norm;
            }
        }
        2.0 / rho
    }

    /// Volume `V = (1/3) Σ h_i A_i`.
    pub fn volume(&self) -> f64 {
        self.geom.volume(&self.h)
    }

    /// The moving unknowns: active facets with `ω > 0`.
    fn unknowns(&self) -> Vec<usize> {
        (0..self.h.len())
            .filter(|&i| self.geom.active[i] && self.normals.omega[i] > 0.0)
            .collect()
    }

    /// Solves `(diag(A²/ω) − Δt J) Δh = −Δt A` on the moving unknowns.
    fn implicit_increment(&mut self, dt: f64) -> Result<Vec<f64>, Rejection> {
        let unk = self.unknowns();
        let mut local = vec![usize::MAX; self.h.len()];
        for (k, &i) in unk.iter().enumerate() {
            local[i] = k;
        }
        let (diag, off) = self.geom.jacobian();
        let m = unk.len();
        let mut trip: Vec<Triplet<usize, usize, f64>> = Vec::with_capacity(m + off.len());
        let q = self.power;
        for (k, &i) in unk.iter().enumerate() {
            let a = self.geom.area[i];
            // Row i of (I − Δt ∂F/∂h) times A_i^(P+1)/(P ω_i^P): symmetric, because J is.
            let scale = if q == 1.0 {
                a * a / self.normals.omega[i]
            } else {
                a.powf(q + 1.0) / (q * self.normals.omega[i].powf(q))
            };
            trip.push(Triplet::new(k, k, scale - dt * diag[i]));
        }
        for &(i, j, v) in &off {
            let (li, lj) = (local[i as usize], local[j as usize]);
            if li != usize::MAX && lj != usize::MAX {
                trip.push(Triplet::new(li.max(lj), li.min(lj), -dt * v));
            }
        }
        let mat = SparseColMat::<usize, f64>::try_new_from_triplets(m, m, &trip)
            .map_err(|_| Rejection::NotPositiveDefinite)?;
        let sym = mat.symbolic();
        let reuse = matches!(&self.symbolic, Some((cp, ri, _)) if cp.as_slice() == sym.col_ptr() && ri.as_slice() == sym.row_idx());
        if !reuse {
            let s = SymbolicLlt::try_new(sym, Side::Lower)
                .map_err(|_| Rejection::NotPositiveDefinite)?;
            self.symbolic = Some((sym.col_ptr().to_vec(), sym.row_idx().to_vec(), s));
            self.stats.symbolic += 1;
        }
        let s = self.symbolic.as_ref().unwrap().2.clone();
        let llt = Llt::try_new_with_symbolic(s, mat.as_ref(), Side::Lower)
            .map_err(|_| Rejection::NotPositiveDefinite)?;
        let mut rhs = Mat::<f64>::zeros(m, 1);
        for (k, &i) in unk.iter().enumerate() {
            rhs[(k, 0)] = if q == 1.0 {
                -dt * self.geom.area[i]
            } else {
                -dt * self.geom.area[i] / q
            };
        }
        llt.solve_in_place(rhs.as_mut());
        let mut dh = vec![0.0; self.h.len()];
        for (k, &i) in unk.iter().enumerate() {
            dh[i] = rhs[(k, 0)];
        }
        Ok(dh)
    }

    /// Computes a trial step of size `dt` with tolerance `tol` (relative to `V^{1/3}`).
    pub fn trial(&mut self, dt: f64, integrator: Integrator, tol: f64) -> Result<Trial, Rejection> {
        let f0 = self.speeds();
        let dh = match integrator {
            Integrator::Implicit => self.implicit_increment(dt)?,
            Integrator::Explicit => f0.iter().map(|f| dt * f).collect(),
        };
        let h: Vec<f64> = self.h.iter().zip(&dh).map(|(h, d)| h + d).collect();
        if let Some(index) =
            (0..h.len()).find(|&i| self.geom.active[i] && (h[i].is_nan() || h[i] <= 0.0))
        {
            return Err(Rejection::NonPositive { index });
        }
        let pts = dual_points(&self.normals.n, &h);
        let mut hull = self.hull.clone();
        let (hull, rebuilt, flips) = match hull.repair(&pts) {
            Ok(f) => (hull, false, f),
            Err(_) => (
                Hull3::build(&pts).map_err(|e| Rejection::Hull(e.to_string()))?,
                true,
                0,
            ),
        };
        let geom = Geometry::new(&self.normals.n, &h, &hull);
        let mut extinct = Vec::new();
        for i in 0..h.len() {
            if self.geom.active[i] && !geom.active[i] {
                if self.normals.omega[i] > 0.0 {
                    return Err(Rejection::FacetLost { index: i });
                }
                if self.geom.area[i] > self.extinction_fraction * self.face_area0[i] {
                    return Err(Rejection::FaceTooFast { index: i });
                }
                extinct.push(i);
            }
        }
        // A facet can stay a hull vertex with zero area (its dual point exactly on a face of
        // the hull of the others): as good as lost.
        if let Some(index) = (0..h.len()).find(|&i| {
            geom.active[i]
                && self.normals.omega[i] > 0.0
                && (geom.area[i].is_nan() || geom.area[i] <= 0.0)
        }) {
            return Err(Rejection::FacetLost { index });
        }
        self.stats.flips += flips;
        if rebuilt {
            self.stats.rebuilds += 1;
        }
        let f1 = speeds_pow(&self.normals.omega, &geom, self.power);
        let emax = f0
            .iter()
            .zip(&f1)
            .zip(&geom.active)
            .filter(|(_, &a)| a)
            .map(|((a, b), _)| (a - b).abs())
            .fold(0.0, f64::max);
        let v1 = geom.volume(&h).max(0.0);
        let size = v1.cbrt();
        // Discrete Gauss–Bonnet defect of this step, relative to the volume.
        let v0 = self.volume();
        let defect = if self.power == 1.0 {
            let w: f64 = self.normals.omega.iter().sum();
            (v1 - (v0 - w * dt)).abs() / v0
        } else {
            // V = K^P: dV/dt = Σ A_i F_i is no longer a constant; the defect against the
            // tangent V0 + Δt dV/dt is the step's O(Δt²) volume error all the same.
            let rate: f64 = f0.iter().zip(&self.geom.area).map(|(f, a)| f * a).sum();
            (v1 - (v0 + rate * dt)).abs() / v0
        };
        let err = (0.5 * dt * emax / (tol * size)).max(defect / (self.volume_tol * tol));
        Ok(Trial {
            dt,
            h,
            hull,
            geom,
            err,
            extinct,
        })
    }

    /// Accepts a trial step.
    pub fn accept(&mut self, trial: Trial) {
        self.t += trial.dt;
        self.h = trial.h;
        self.hull = trial.hull;
        self.geom = trial.geom;
        self.stats.accepted += 1;
    }
}

/// `F_i = −ω_i / A_i` (0 where inactive or `ω_i = 0`).
pub fn speeds(omega: &[f64], geom: &Geometry) -> Vec<f64> {
    speeds_pow(omega, geom, 1.0)
}

/// `F_i = −(ω_i / A_i)^P` (0 where inactive or `ω_i = 0`); `P = 1` is [`speeds`] bit for bit.
pub fn speeds_pow(omega: &[f64], geom: &Geometry, power: f64) -> Vec<f64> {
    omega
        .iter()
        .zip(&geom.area)
        .zip(&geom.active)
        .map(|((&w, &a), &act)| {
            if !(act && w > 0.0) {
                0.0
            } else if power == 1.0 {
                -w / a
            } else {
                -(w / a).powf(power)
            }
        })
        .collect()
}
