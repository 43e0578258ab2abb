//! A sample ready to be hit: the sample, its DEM parameters and its time step, resolved once.
//!
//! The critical step `2/√λ_max` of a sample ([`crate::dem::dynamics::timestep`]) does not change when the
//! body is rotated or translated, so a sweep over orientations and speeds estimates it once
//! per sample ([`Specimen::new`]) and every impact reuses it
//! ([`crate::dem::impact::impact_specimen`]) instead of running the Lanczos iteration again.
//! The step itself is decided by [`TimeStep::decide`]: once per specimen for its beam network
//! ([`Specimen::step`], the `[step]` record of a sweep) and once per impact with the limit of
//! its contacts at `v0` ([`Specimen::impact_step`], the step that impact runs with and records).

use crate::dem::dynamics::neighbor::NO_BOND;
use crate::dem::dynamics::step::TimeStep;
use crate::dem::dynamics::timestep::CriticalDtInfo;
use crate::dem::dynamics::world::{DemError, DemWorld};
use crate::dem::params::DemParams;
use crate::dem::solid::sample::Sample;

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
    /// The step of the sample's beam network ([`TimeStep::decide`] without a contact
    /// limit): what every world of the specimen runs with unless an impact's contacts need a
    /// shorter one ([`Specimen::impact_step`]).
    pub step: TimeStep,
    /// The largest overlap of unbonded neighbours at rest (the packing's), on top of which
    /// an impact's contacts press \[m\]; a rotation does not change it.
    pub overlap0: f64,
}

impl<'a> Specimen<'a> {
    /// Validates `dem` and `sample`, estimates the critical step (an estimate that does not
    /// converge is an error) and decides the beam network's step from it, checking `time.dt`
    /// against it. A sample without an intact beam has no estimate: it runs at `time.dt`, and
    /// without it the world refuses ([`crate::dem::dynamics::step::StepError::NoBeams`]).
    pub fn new(sample: &'a Sample, dem: &'a DemParams) -> Result<Self, DemError> {
        let w = DemWorld::from_sample(sample, dem)?;
        Ok(Self {
            sample,
            dem,
            critical: w.critical(),
            step: w.time_step(),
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
            step: self.step,
            overlap0: self.overlap0,
        }
    }

    /// The world of an impact at `v0`: at rest in the sample's configuration, with the
    /// estimate reused and the step of [`Specimen::impact_step`] (its contacts' limit at
    /// `v0`).
    pub fn impact_world(&self, v0: f64) -> Result<DemWorld, DemError> {
        DemWorld::for_impact(self.sample, self.dem, self.critical, v0, self.overlap0)
    }

    /// The step an impact of this specimen at `v0` runs with: the beam network's, or shorter
    /// when the Hertz contacts the impact can make are stiffer (named in
    /// [`TimeStep::limited_by`]); the record the impact writes.
    pub fn impact_step(&self, v0: f64) -> Result<TimeStep, DemError> {
        DemWorld::impact_step(self.sample, self.dem, self.critical, v0, self.overlap0)
    }
}
