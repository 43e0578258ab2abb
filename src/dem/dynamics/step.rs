//! The time step of a world, decided once ([`TimeStep::decide`]) from the limits of
//! [`crate::dem::dynamics::timestep`] and recorded as it was decided (issue 24 item 5).
//!
//! Velocity Verlet is stable below the critical step of the stiffest mode that can act. Two
//! stiffnesses act in an impact:
//!
//! * the beam network: `dt_b = (2/√λ_max)(√(1+ζ_b²) − ζ_b)`, `λ_max` of `M⁻¹K`
//!   ([`crate::dem::dynamics::timestep::critical_dt`]) shortened by the axial beam damping ratio
//!   `ζ_b` ([`damped_limit`]);
//! * the Hertz contacts of an impact at `v0`: `dt_c`, the critical step of the stiffest contact
//!   the smallest or the largest sphere can make ([`ContactLimit::of`], the contact law's
//!   [`ContactLaw::critical_dt`]). A world that is not set up for an impact (a compression
//!   test, a mechanics test) has no such limit.
//!
//! Without `time.dt` the step is `dt = time.dt_fraction × min(dt_b, dt_c)` (the beams' when the
//! two are equal); a given `time.dt` above `dt_b` or `dt_c` is refused, and so is an impact so
//! fast that a sphere travels more than [`MAX_TRAVEL_PER_STEP`] of the smallest radius in one
//! step. The record [`TimeStep`] names both critical steps and the one that set `dt`; the
//! world runs at exactly its `dt`, and every output that states a step (`params.toml [step]`,
//! `impact.json`, the summaries) writes this record or its `dt`.

use crate::dem::dynamics::contact::ContactLaw;
use crate::dem::dynamics::timestep::{damped_limit, CriticalDtInfo};
use crate::dem::params::TimeParams;
use crate::dem::solid::particle::ParticleSet;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Largest travel of a sphere in one step at the impact speed, in units of the smallest
/// radius: `v0 dt ≤ 0.5 r_min`. Beyond it a sphere meets the wall or a neighbour half a radius
/// deep within one step, where no step resolves the Hertz contact.
pub const MAX_TRAVEL_PER_STEP: f64 = 0.5;

/// Which limit set the step ([`TimeStep::limited_by`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StepLimit {
    /// `time.dt` was given (and lies below every limit).
    Given,
    /// `time.dt_fraction` × the beam network's critical step (shortened by beam damping).
    Beams,
    /// `time.dt_fraction` × the critical step of the stiffest Hertz contact of the impact,
    /// below the beam network's.
    Contacts,
}

/// The limit the Hertz contacts of an impact at `v0` put on the step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLimit {
    /// Impact speed \[m/s\].
    pub v0: f64,
    /// Critical step of the stiffest contact the impact can make, with the contact damping
    /// ([`ContactLaw::critical_dt`]) \[s\].
    pub dt_critical: f64,
    /// Smallest particle radius (for the travel per step) \[m\].
    pub r_min: f64,
}

impl ContactLimit {
    /// The limit of an impact at `v0` of the spheres `p` under `law`, on top of the largest
    /// overlap `overlap0` the body already holds \[m\]: the smaller of the smallest and the
    /// largest sphere's critical steps. `p` must hold a particle.
    pub fn of(law: &impl ContactLaw, p: &ParticleSet, v0: f64, overlap0: f64) -> Self {
        let mut dt_critical = f64::INFINITY;
        for i in [p.smallest(), p.largest()] {
            dt_critical = dt_critical.min(law.critical_dt(p.mass[i], p.radius[i], v0, overlap0));
        }
        Self {
            v0,
            dt_critical,
            r_min: p.radius[p.smallest()],
        }
    }
}

/// The step a world runs with and where it came from: the `[step]` table of `params.toml`
/// and the `step` of `impact.json`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeStep {
    /// The step that runs \[s\].
    pub dt: f64,
    /// The critical step of the sample's beam network, `2/√λ_max` of `M⁻¹K` \[s\] (before the
    /// beam damping shortens it). Absent for a sample without an intact beam, which runs at
    /// the given `time.dt`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt_critical: Option<f64>,
    /// `dt / dt_critical` (absent with `dt_critical`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fraction_of_critical: Option<f64>,
    /// Whether `dt` was given (`time.dt`) rather than decided from a critical step.
    pub given: bool,
    /// Lanczos iterations of the beam network's estimate (0 without one).
    pub eigen_iterations: usize,
    /// The limit that set `dt`: `given`, `beams` or `contacts`.
    pub limited_by: StepLimit,
    /// The impact speed the contact limit is for \[m/s\]; absent for a step decided without
    /// one (the beam network's step of a sample, which an impact may shorten).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v0: Option<f64>,
    /// Critical step of the stiffest Hertz contact an impact at `v0` can make, with the
    /// contact damping \[s\] (absent with `v0`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt_critical_contacts: Option<f64>,
}

/// Why no step could be decided.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StepError {
    /// No intact beam, so no critical step of the network, and no `time.dt`.
    #[error(
        "the sample has no intact beam, so its critical time step cannot be estimated; give \
         time.dt explicitly"
    )]
    NoBeams,
    /// The requested step is above the critical step of the beam network.
    #[error(
        "invalid time.dt = {requested:e} s: above the critical step {critical:e} s of this \
         sample (2/sqrt(lambda_max) of M^-1 K of its beam network, shortened by \
         beam.damping_ratio); use time.dt <= {critical:e} s, or leave it out to get \
         time.dt_fraction x the critical step"
    )]
    AboveBeamCritical {
        /// The requested step \[s\].
        requested: f64,
        /// The beam network's critical step, shortened by the beam damping \[s\].
        critical: f64,
    },
    /// The requested step is above the critical step of the Hertz contacts at this speed.
    #[error(
        "invalid time.dt = {requested:e} s for v0 = {v0} m/s: above the critical step \
         {critical:e} s of the stiffest Hertz contact an impact at this speed can make (wall \
         and sphere pairs, with contact.damping_normal); use time.dt <= {critical:e} s or leave \
         it out"
    )]
    AboveContactCritical {
        /// Impact speed \[m/s\].
        v0: f64,
        /// The given step \[s\].
        requested: f64,
        /// The contacts' critical step \[s\].
        critical: f64,
    },
    /// The impact is so fast that a sphere crosses a sizeable part of its radius in one step.
    #[error(
        "invalid v0 = {v0} m/s: at the step dt = {dt:e} s a sphere would travel {travel:.3} of \
         the smallest radius {r_min:e} m per step, more than the {max} that resolves a contact; \
         use v0 <= {v_max:.1} m/s (or a smaller time.dt)",
        travel = v0 * dt / r_min,
        max = MAX_TRAVEL_PER_STEP
    )]
    TooFast {
        /// Impact speed \[m/s\].
        v0: f64,
        /// The step \[s\].
        dt: f64,
        /// Smallest particle radius \[m\].
        r_min: f64,
        /// Largest speed allowed at this step \[m/s\].
        v_max: f64,
    },
}

impl TimeStep {
    /// The step of a world: from the beam network's estimate `beams` (`None` without an intact
    /// beam) with axial beam damping ratio `beam_damping`, the contact limit of its impact
    /// (`None` outside an impact) and the `time` settings (see the module docs). Refuses a
    /// given `time.dt` above either limit, no step at all (no beam, no `time.dt`) and an
    /// impact too fast for the step.
    pub fn decide(
        beams: Option<&CriticalDtInfo>,
        beam_damping: f64,
        contacts: Option<ContactLimit>,
        time: &TimeParams,
    ) -> Result<Self, StepError> {
        let beam_limit = beams.map(|c| damped_limit(c.dt_critical, beam_damping));
        let (mut dt, mut limited_by) = match (time.dt, beam_limit) {
            (Some(dt), Some(c)) if dt > c => {
                return Err(StepError::AboveBeamCritical {
                    requested: dt,
                    critical: c,
                })
            }
            (Some(dt), _) => (dt, StepLimit::Given),
            (None, Some(c)) => (time.dt_fraction * c, StepLimit::Beams),
            (None, None) => return Err(StepError::NoBeams),
        };
        if let Some(c) = contacts {
            match time.dt {
                Some(given) if given > c.dt_critical => {
                    return Err(StepError::AboveContactCritical {
                        v0: c.v0,
                        requested: given,
                        critical: c.dt_critical,
                    })
                }
                Some(_) => {}
                None => {
                    let dt_c = time.dt_fraction * c.dt_critical;
                    if dt_c < dt {
                        (dt, limited_by) = (dt_c, StepLimit::Contacts);
                    }
                }
            }
            if c.v0 * dt > MAX_TRAVEL_PER_STEP * c.r_min {
                return Err(StepError::TooFast {
                    v0: c.v0,
                    dt,
                    r_min: c.r_min,
                    v_max: MAX_TRAVEL_PER_STEP * c.r_min / dt,
                });
            }
        }
        let dt_critical = beams.map(|c| c.dt_critical);
        Ok(Self {
            dt,
            dt_critical,
            fraction_of_critical: dt_critical.map(|c| dt / c),
            given: time.dt.is_some(),
            eigen_iterations: beams.map_or(0, |c| c.iterations),
            limited_by,
            v0: contacts.map(|c| c.v0),
            dt_critical_contacts: contacts.map(|c| c.dt_critical),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn beams(dt_critical: f64) -> CriticalDtInfo {
        CriticalDtInfo {
            dt_critical,
            lambda_max: 4.0 / (dt_critical * dt_critical),
            iterations: 40,
            converged: true,
        }
    }

    fn contacts(v0: f64, dt_critical: f64) -> ContactLimit {
        ContactLimit {
            v0,
            dt_critical,
            r_min: 2e-4,
        }
    }

    #[test]
    fn the_smaller_limit_sets_the_step_and_is_named() {
        let time = TimeParams::default();
        let b = beams(2e-7);
        let slow = TimeStep::decide(Some(&b), 0.0, Some(contacts(20.0, 5e-7)), &time).unwrap();
        assert_eq!((slow.dt, slow.limited_by), (1e-7, StepLimit::Beams));
        assert_eq!(slow.dt_critical_contacts, Some(5e-7));
        let fast = TimeStep::decide(Some(&b), 0.0, Some(contacts(300.0, 1e-7)), &time).unwrap();
        assert_eq!((fast.dt, fast.limited_by), (5e-8, StepLimit::Contacts));
        assert_eq!(
            (fast.v0, fast.fraction_of_critical),
            (Some(300.0), Some(0.25))
        );
        // Beam damping shortens the beams' limit: (√(1+ζ²) − ζ) at ζ = 0.75 is 1/2.
        let damped = TimeStep::decide(Some(&b), 0.75, None, &time).unwrap();
        assert_eq!((damped.dt, damped.limited_by), (5e-8, StepLimit::Beams));
        assert_eq!((damped.v0, damped.dt_critical_contacts), (None, None));
    }

    #[test]
    fn a_given_step_is_checked_against_both_limits() {
        let b = beams(2e-7);
        let time = |dt| TimeParams {
            dt: Some(dt),
            ..TimeParams::default()
        };
        let ok = TimeStep::decide(Some(&b), 0.0, Some(contacts(30.0, 3e-7)), &time(1.5e-7));
        assert_eq!(ok.unwrap().limited_by, StepLimit::Given);
        let e = TimeStep::decide(Some(&b), 0.0, None, &time(2.5e-7)).unwrap_err();
        assert!(matches!(e, StepError::AboveBeamCritical { .. }), "{e}");
        let e = TimeStep::decide(Some(&b), 0.0, Some(contacts(30.0, 1e-7)), &time(1.5e-7));
        assert!(
            matches!(e, Err(StepError::AboveContactCritical { v0, .. }) if v0 == 30.0),
            "{e:?}"
        );
        let none = TimeStep::decide(None, 0.0, None, &TimeParams::default()).unwrap_err();
        assert_eq!(none, StepError::NoBeams);
        let loose = TimeStep::decide(None, 0.0, None, &time(1e-8)).unwrap();
        assert_eq!((loose.dt_critical, loose.eigen_iterations), (None, 0));
    }

    #[test]
    fn an_impact_that_outruns_the_step_is_refused() {
        // 0.5 r_min / dt = 0.5 · 2e-4 / 1e-7 = 1000 m/s.
        let b = beams(2e-7);
        let time = TimeParams::default();
        assert!(TimeStep::decide(Some(&b), 0.0, Some(contacts(999.0, 1e-6)), &time).is_ok());
        let e = TimeStep::decide(Some(&b), 0.0, Some(contacts(1001.0, 1e-6)), &time).unwrap_err();
        match e {
            StepError::TooFast { v_max, .. } => assert!((v_max - 1000.0).abs() < 1e-9),
            other => panic!("{other:?}"),
        }
    }
}
