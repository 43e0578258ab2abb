//! A sample ready to be hit: the sample, its DEM parameters and its time step, resolved once.
//!
//! The critical step `2/√λ_max` of a sample ([`crate::dem::dynamics::timestep`]) does not change when the
//! body is rotated or translated, so a sweep over orientations and speeds estimates it once
//! per sample ([`Specimen::new`]) and every impact reuses it
//! ([`crate::dem::impact::impact_specimen`]) instead of running the Lanczos iteration again.
//! [`TimeStep`] is the record of the step that runs, written into `params.toml`.

use crate::dem::dynamics::neighbor::NO_BOND;
use crate::dem::dynamics::timestep::CriticalDtInfo;
use crate::dem::dynamics::world::{DemError, DemWorld};
use crate::dem::params::DemParams;
use crate::dem::solid::sample::Sample;
use serde::{Deserialize, Serialize};

/// The step a run uses and where it came from (the `[step]` table of `params.toml`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeStep {
    /// The step that ran \[s\].
    pub dt: f64,
    /// The critical step of the sample's beam network, `2/√λ_max` of `M⁻¹K` \[s\] (the
    /// step is `dt_fraction` × this, shortened by beam damping if any; an impact fast enough
    /// for its Hertz contacts to be stiffer shortens it further and records it in its own
    /// `dt`). Absent for a sample without an intact beam, which runs at the given `time.dt`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt_critical: Option<f64>,
    /// `dt / dt_critical` (absent with `dt_critical`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fraction_of_critical: Option<f64>,
    /// Whether `dt` was given (`time.dt`) rather than `time.dt_fraction × dt_critical`.
    pub given: bool,
    /// Lanczos iterations of the estimate.
    pub eigen_iterations: usize,
}

/// The largest overlap `r_i + r_j − d` of the candidate pairs without a beam (0 if none) \[m\].
fn largest_unbonded_overlap(w: &DemWorld) -> f64 {
    let (p, n) = (&w.particles, &w.neighbors);
    (0..n.pairs.len())
        .filter(|&k| n.bond[k] == NO_BOND)
        .map(|k| {
            let [i, j] = n.pairs[k].map(|x| x as usize);
            p.radius[i] + p.radius[j] - (p.position[j] - p.position[i]).norm()
        })
        .fold(0.0f64, f64::max)
}

/// A sample with its parameters and its critical step (estimated once).
#[derive(Debug, Clone)]
pub struct Specimen<'a> {
    /// The body.
    pub sample: &'a Sample,
    /// The parameters every impact of it runs with.
    pub dem: &'a DemParams,
    /// The critical-step estimate of the sample's intact beam network; `None` for a sample
    /// without an intact beam (one sphere, a loose packing), which needs `time.dt`.
    pub critical: Option<CriticalDtInfo>,
    /// The step its worlds run with (before an impact's contact limit,
    /// [`crate::dem::impact::impact_world`]) \[s\].
    pub dt: f64,
    /// The largest overlap of unbonded neighbours at rest (the packing's), on top of which
    /// an impact's contacts press \[m\]; a rotation does not change it.
    pub overlap0: f64,
}

impl<'a> Specimen<'a> {
    /// Validates `dem` and `sample`, estimates the critical step (an estimate that does not
    /// converge is an error) and checks `time.dt` against it. A sample without an intact beam
    /// has no estimate: it runs at `time.dt`, and without it the world refuses
    /// ([`crate::dem::dynamics::timestep::CriticalDtError::NoBeams`]).
    pub fn new(sample: &'a Sample, dem: &'a DemParams) -> Result<Self, DemError> {
        let w = DemWorld::from_sample(sample, dem)?;
        Ok(Self {
            sample,
            dem,
            critical: w.critical(),
            dt: w.dt(),
            overlap0: largest_unbonded_overlap(&w),
        })
    }

    /// The specimen of a residue cut out of this one's sample ([`Sample::residue`]: a subset
    /// of its particles at their reference positions and of its beams), estimating nothing
    /// again: removing particles and beams cannot raise `λ_max` of `M⁻¹K` (the residue's
    /// matrix is a principal submatrix of the symmetrised `M^{-1/2} K M^{-1/2}` with a
    /// positive semi-definite part taken away: Cauchy interlacing and Weyl), so this
    /// critical step and step stay safe, and no pair of the residue overlaps more than the
    /// whole body's.
    pub fn part<'b>(&self, sample: &'b Sample) -> Specimen<'b>
    where
        'a: 'b,
    {
        Specimen {
            sample,
            dem: self.dem,
            critical: self.critical,
            dt: self.dt,
            overlap0: self.overlap0,
        }
    }

    /// A world at rest in the sample's configuration, with the estimate reused.
    pub fn world(&self) -> Result<DemWorld, DemError> {
        match self.critical {
            Some(c) => DemWorld::from_sample_with_critical(self.sample, self.dem, c),
            None => DemWorld::from_sample(self.sample, self.dem),
        }
    }

    /// The record of the step the impacts of this specimen run with.
    pub fn time_step(&self) -> TimeStep {
        let dt_critical = self.critical.map(|c| c.dt_critical);
        let dt = self.dt;
        TimeStep {
            dt,
            dt_critical,
            fraction_of_critical: dt_critical.map(|c| dt / c),
            given: self.dem.time.dt.is_some(),
            eigen_iterations: self.critical.map_or(0, |c| c.iterations),
        }
    }
}
