//! The polytope scheme behind [`GcfScheme`]: the fixed-normal polytope of [`super::stepper`]
//! with its adaptive step control.
//!
//! For the power flow `V = K^P` (`PolytopeParams::power ≠ 1`) every `V0/(4π)` below, the time per
//! unit of `μ`, is `V0/|dV/dt|` of the current state instead (the volume rate is no longer
//! constant); `P = 1` keeps the constant, so its runs are bitwise unchanged.
//!
//! Step control: start at `Δt = 1e-9 · V0/(4π)`, adapt by the error estimate of
//! [`super::stepper`], never exceed `Δμ = dmu_max` per step, halve after a rejection
//! (lost facet, indefinite matrix) and stop with [`GcfError::StepCollapse`] if the step falls
//! below `1e-15 · V0/(4π)`. Flat-face extinctions (face share `zero`) are events: the step is
//! shortened until the face is below `1e-6` of its initial area *and* the step that removes
//! it spans at most `Δμ = EVENT_DMU` (halving the step: a bisection of the zero crossing,
//! which matters because the area falls like `(μ_e − μ)^1.8`: a face of `3e-8 S0` can live
//! for another `Δμ = 0.002`). The face is then dropped and the midpoint of that last step is
//! recorded as its extinction (time and `μ`, uncertain by `±EVENT_DMU/2`; see
//! [`super::scheme::drive`]). With `fixed_dt` every step has that size and any rejection is
//! [`GcfError::Unstable`].

use super::row::Body;
use super::scheme::GcfScheme;
use super::stepper::{Integrator, PolytopeFlow, Rejection, StepStats, Trial};
use super::{GcfError, GcfParams};
use std::f64::consts::PI;

/// Resolution in `μ` of a recorded flat-face extinction event: the step in which a face leaves
/// the polytope spans at most this much abraded mass.
pub const EVENT_DMU: f64 = 1e-5;

/// Most trial steps (accepted or rejected) in one run before it is declared a step collapse.
pub const MAX_TRIALS: usize = 2_000_000;

/// The fixed-normal polytope flow with its step-size controller.
#[derive(Debug, Clone)]
pub struct PolytopeScheme {
    /// The flow state.
    pub flow: PolytopeFlow,
    integrator: Integrator,
    tol: f64,
    fixed: bool,
    v0: f64,
    t_life: f64,
    dt_max: f64,
    dt_event: f64,
    dmu_max: f64,
    dt: f64,
    trials: usize,
}

/// What one trial step led to.
enum TrialOutcome {
    /// Accepted; the faces that left the body.
    Accepted(Vec<usize>),
    /// Rejected; try again with the updated step.
    Retry,
}

impl PolytopeScheme {
    /// The citation of the scheme.
    pub const CITATION: &'static str =
        "fixed-normal (crystalline) polytope, dh_i/dt = -omega_i/A_i: \
         Taylor (1991), geometry after Schneider, Convex Bodies (2nd ed.) 5.1; linearly implicit \
         Euler: Hairer & Wanner, Solving ODEs II, IV.7";

    /// The controller for `flow` with the stepping parameters of `p` (`tol`, `dmu_max`,
    /// `fixed_dt`, `explicit`).
    pub fn new(mut flow: PolytopeFlow, p: &GcfParams) -> Self {
        flow.power = p.polytope.power;
        let v0 = flow.volume();
        let t_life = if p.polytope.power == 1.0 {
            v0 / (4.0 * PI)
        } else {
            // V = K^P: the time per unit of μ of the initial state, V0/|dV/dt|.
            v0 / flow.volume_rate().abs()
        };
        Self {
            flow,
            integrator: if p.polytope.explicit {
                Integrator::Explicit
            } else {
                Integrator::Implicit
            },
            tol: p.polytope.tol,
            fixed: p.fixed_dt.is_some(),
            v0,
            t_life,
            dt_max: p.polytope.dmu_max * t_life,
            dt_event: EVENT_DMU * t_life,
            dmu_max: p.polytope.dmu_max,
            dt: p.fixed_dt.unwrap_or(1e-9 * t_life),
            trials: 0,
        }
    }

    fn mu(&self) -> f64 {
        1.0 - self.flow.volume() / self.v0
    }

    /// The time per unit of abraded mass now: `V0/(4π)` for `P = 1` (Gauss–Bonnet: constant),
    /// `V0/|dV/dt|` of the current state for `V = K^P`, `P ≠ 1` (it changes as the body
    /// shrinks, like `size^(2P−2)`).
    fn time_per_mu(&self) -> f64 {
        if self.flow.power == 1.0 {
            self.t_life
        } else {
            self.v0 / self.flow.volume_rate().abs()
        }
    }

    /// `(dt_max, dt_event)` of the current state: the step caps `dmu_max` and `EVENT_DMU`.
    fn caps(&self) -> (f64, f64) {
        if self.flow.power == 1.0 {
            (self.dt_max, self.dt_event)
        } else {
            let tm = self.time_per_mu();
            (self.dmu_max * tm, EVENT_DMU * tm)
        }
    }

    /// One trial step of size `dt_try` from the state at `mu`, and the step-size update.
    fn try_step(&mut self, dt_try: f64, mu: f64) -> Result<TrialOutcome, GcfError> {
        let fixed = self.fixed;
        let dt_event = self.caps().1;
        match self.flow.trial(dt_try, self.integrator, self.tol) {
            Ok(tr) if !fixed && tr.err <= 1.0 && !tr.extinct.is_empty() && dt_try > dt_event => {
                // Bisect the extinction: the face must vanish within a step of Δμ ≤ EVENT_DMU.
                self.flow.stats.rejected += 1;
                self.flow.stats.rejected_by.event += 1;
                self.dt = (0.5 * dt_try).max(0.99 * dt_event);
                Ok(TrialOutcome::Retry)
            }
            Ok(tr) if fixed || tr.err <= 1.0 => Ok(TrialOutcome::Accepted(self.accept(tr, dt_try))),
            Ok(tr) => {
                self.flow.stats.rejected += 1;
                self.flow.stats.rejected_by.error += 1;
                self.dt = dt_try * (0.9 / tr.err.sqrt()).clamp(0.1, 0.9);
                Ok(TrialOutcome::Retry)
            }
            Err(rej) => {
                self.flow.stats.rejected += 1;
                self.flow.stats.rejected_by.count(&rej);
                if fixed {
                    return Err(GcfError::Unstable {
                        t: self.flow.t,
                        mu,
                        dt: self.dt,
                        reason: describe(&rej),
                    });
                }
                self.dt = dt_try * 0.5;
                if self.dt < 1e-15 * self.time_per_mu() {
                    return Err(GcfError::StepCollapse {
                        t: self.flow.t,
                        mu,
                        dt: self.dt,
                        reason: describe(&rej),
                    });
                }
                Ok(TrialOutcome::Retry)
            }
        }
    }

    fn accept(&mut self, tr: Trial, dt_try: f64) -> Vec<usize> {
        let err = tr.err;
        let extinct = tr.extinct.clone();
        self.flow.accept(tr);
        if !self.fixed {
            self.dt = dt_try * (0.9 / err.max(1e-10).sqrt()).clamp(0.2, 2.0);
        }
        extinct
    }
}

impl GcfScheme for PolytopeScheme {
    fn name(&self) -> &'static str {
        "polytope"
    }

    fn citation(&self) -> &'static str {
        Self::CITATION
    }

    fn body(&self) -> Body<'_> {
        let mut face_areas = [0.0; 6];
        face_areas.copy_from_slice(&self.flow.geom.area[..6]);
        Body {
            t: self.flow.t,
            vertices: &self.flow.geom.vertices,
            volume: self.flow.volume(),
            area: self.flow.geom.surface_area(),
            face_areas,
        }
    }

    /// `dV/dt = Σ A_i F_i` at the current state.
    fn volume_rate(&self) -> f64 {
        self.flow.volume_rate()
    }

    fn resolution(&self) -> usize {
        self.flow.normals.len()
    }

    fn stats(&self) -> StepStats {
        self.flow.stats
    }

    fn step(&mut self, mu_max: f64) -> Result<Vec<usize>, GcfError> {
        loop {
            self.trials += 1;
            let mu = self.mu();
            // Do not overshoot mu_max by more than a sliver.
            let tm = self.time_per_mu();
            let dt_left = (mu_max - mu) * tm * 1.0001 + 1e-12 * tm;
            let dt_try = if self.fixed {
                self.dt
            } else {
                self.dt.min(self.caps().0).min(dt_left)
            };
            let outcome = self.try_step(dt_try, mu)?;
            if self.trials > MAX_TRIALS {
                return Err(GcfError::StepCollapse {
                    t: self.flow.t,
                    mu,
                    dt: self.dt,
                    reason: format!("more than {MAX_TRIALS} trial steps"),
                });
            }
            if let TrialOutcome::Accepted(extinct) = outcome {
                return Ok(extinct);
            }
        }
    }
}

fn describe(r: &Rejection) -> String {
    match r {
        Rejection::NotPositiveDefinite => "implicit matrix not positive definite".into(),
        Rejection::FacetLost { index } => format!("facet {index} would become inactive"),
        Rejection::FaceTooFast { index } => {
            format!("flat face {index} would vanish within one step")
        }
        Rejection::NonPositive { index } => {
            format!("support number {index} would become non-positive")
        }
        Rejection::Hull(s) => format!("hull: {s}"),
    }
}
