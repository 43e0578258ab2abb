//! What one impact is told ([`ImpactParams`], its TOML table `[impact]`), how it ends
//! ([`ImpactEnd`]) and the one rule for an impact speed ([`check_v0`], [`V0_MIN`]).

use crate::error::InputError;
use serde::{Deserialize, Serialize};

/// Settings of a single impact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImpactParams {
    /// Impact speed `v0` toward the wall \[m/s\]. Default 10. Range: > 0, finite.
    pub v0: f64,
    /// Gap between the lowest sphere and the wall at the start, in units of the first step's
    /// travel `v0 dt`. Default 0.5 (first contact within the first step). Range: ≥ 0.
    pub gap: f64,
    /// Steps between two checks of the stop criterion. Default 10. Range: ≥ 1.
    pub check_every: u64,
    /// Steps between two rigid look-aheads of the stop criterion
    /// ([`crate::dem::impact::flight::clears_wall_rigidly`]);
    /// a multiple of `check_every` is best. Default 100. Range: ≥ 1.
    pub lookahead_every: u64,
    /// Safety margin of the rigid look-ahead, in mean particle radii (covers the fragments'
    /// vibrations, strains ≤ 2 %). Default 0.1. Range: > 0.
    pub lookahead_margin: f64,
    /// Fast-forward the free flight of the whole (unbroken) body between two wall contacts
    /// rigidly (see [`impact_with`](super::impact_with)). Default true.
    pub fast_forward: bool,
    /// Steps simulated in full before a predicted wall approach after a fast-forward.
    /// Default 50. Range: ≥ 1.
    pub fast_forward_lead: u64,
    /// Safety cap on the number of steps; reaching it is an error ([`ImpactError::StepCap`](super::ImpactError::StepCap)).
    /// Default 500,000. Range: ≥ 1.
    pub max_steps: u64,
    /// Retire the fragments that have flown off (see the module documentation): the run
    /// goes on with the rest only. Default true; the observer of [`impact_with`](super::impact_with) then sees
    /// the particles still simulated.
    pub retire: bool,
    /// Retire when the fragments that may retire hold at least this fraction of the
    /// particles still simulated (or when the rest would be a single fragment, which can then
    /// be fast-forwarded). Default 0.25. Range: (0, 1].
    pub retire_fraction: f64,
    /// Fragments within this gap of each other (surface to surface, in mean particle radii)
    /// retire together or not at all. Default 0.5. Range: ≥ 0.
    pub retire_gap: f64,
    /// Fragments retire only once the body has stopped cracking (no beam broken since the
    /// last look-ahead: while cracks still run, the debris flying among the pieces can still
    /// break them), and only while every intact beam of theirs is below this load ratio.
    /// Default 0.5. Range: (0, 1].
    pub retire_load_ratio: f64,
    /// Largest `|balance_error_relative|` accepted at the end of an impact; above it the run
    /// is an error ([`ImpactError::Unstable`](super::ImpactError::Unstable)), never a result. Measured on stable runs: at
    /// most 4.8e-3 of `E_0` at the default step (tests/dem_impact_balance.rs), 1.3e-3 at
    /// 12,000 particles. Default 0.05. During the run the kinetic energy may never exceed
    /// twice the energy the impact holds (`E_0` plus the Hertz energy released by breaking):
    /// that is an error at once. Range: (0, 1].
    pub max_balance_error: f64,
    /// When the impact ends ([`ImpactEnd`]). Default `rebound` (every fragment clear of the
    /// wall); `partition` ends it once the fragments can no longer change. Written to a
    /// study's `params.toml` only when it is not the default, so the records of studies run
    /// before it existed read and resume unchanged.
    #[serde(skip_serializing_if = "ImpactEnd::is_rebound")]
    pub end: ImpactEnd,
    /// `end = "partition"`: the largest load ratio of an intact beam must stay below this
    /// value. Default 0.7. Range: (0, 1].
    #[serde(skip_serializing_if = "is_default_partition_load_ratio")]
    pub partition_load_ratio: f64,
    /// `end = "partition"`: for this many steps in a row, without a beam breaking.
    /// Default 100. Range: ≥ 1.
    #[serde(skip_serializing_if = "is_default_partition_quiet_steps")]
    pub partition_quiet_steps: u64,
    /// `end = "partition"`: while no particle of a fragment of at least
    /// `partition_min_particles` particles moves toward the wall faster than this fraction of
    /// `v0` (a corner swinging back onto the wall or a fragment on its way back could still
    /// break beams). Default 0.1. Range: (0, 1].
    #[serde(skip_serializing_if = "is_default_partition_approach")]
    pub partition_approach: f64,
    /// `end = "partition"`: fragments smaller than this many particles are not watched by
    /// `partition_approach` (debris: it may still chip, which changes the fragment count but
    /// neither the largest fragment nor the second). Default 10. Range: ≥ 1.
    #[serde(skip_serializing_if = "is_default_partition_min_particles")]
    pub partition_min_particles: usize,
}

/// When an impact ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ImpactEnd {
    /// Every fragment clear of the wall (the stop criterion of the module documentation):
    /// the masses, the energies and the restitution are final.
    #[default]
    Rebound,
    /// The partition is final: after the whole body's momentum has turned away from the wall,
    /// no beam broke and every intact beam stayed below `partition_load_ratio` for
    /// `partition_quiet_steps` steps in a row, while no particle of a fragment of at least
    /// `partition_min_particles` moved toward the wall faster than `partition_approach · v0`
    /// (checked every `check_every` steps); or the rebound rule
    /// held first. The fragments (masses, count, which particles) are what a rebound would
    /// give unless a beam breaks later, which the rule's three conditions guard against and
    /// `validation/perf/impact_cost.json` measures; the energies and the restitution are those
    /// of that step, not of the end of the rebound (`stop = "partition"` in the result).
    Partition,
}

impl ImpactEnd {
    fn is_rebound(&self) -> bool {
        *self == ImpactEnd::Rebound
    }

    /// The value of `--end`: `rebound` or `partition`; the error lists the names.
    pub fn parse_flag(text: &str) -> Result<Self, String> {
        match text.trim() {
            "rebound" => Ok(Self::Rebound),
            "partition" => Ok(Self::Partition),
            _ => Err(
                "must be 'rebound' (every fragment clear of the wall: final masses, energies \
                 and restitution) or 'partition' (the fragments can no longer change: final \
                 masses only, validation/perf/impact_cost.json)"
                    .to_string(),
            ),
        }
    }
}

fn is_default_partition_load_ratio(x: &f64) -> bool {
    *x == ImpactParams::default().partition_load_ratio
}

fn is_default_partition_quiet_steps(x: &u64) -> bool {
    *x == ImpactParams::default().partition_quiet_steps
}

fn is_default_partition_approach(x: &f64) -> bool {
    *x == ImpactParams::default().partition_approach
}

fn is_default_partition_min_particles(x: &usize) -> bool {
    *x == ImpactParams::default().partition_min_particles
}

impl Default for ImpactParams {
    fn default() -> Self {
        Self {
            v0: 10.0,
            gap: 0.5,
            check_every: 10,
            lookahead_every: 100,
            lookahead_margin: 0.1,
            fast_forward: true,
            fast_forward_lead: 50,
            max_steps: 500_000,
            retire: true,
            retire_fraction: 0.25,
            retire_gap: 0.5,
            retire_load_ratio: 0.5,
            max_balance_error: 0.05,
            end: ImpactEnd::Rebound,
            partition_load_ratio: 0.7,
            partition_quiet_steps: 100,
            partition_approach: 0.1,
            partition_min_particles: 10,
        }
    }
}

impl ImpactParams {
    /// The defaults with the step cap `max_steps` (what a study records as its `[impact]`;
    /// every task sets its own `v0`).
    pub fn with_step_cap(max_steps: u64) -> Self {
        Self {
            max_steps,
            ..Self::default()
        }
    }

    /// Checks every field; the error names the field.
    pub fn validate(&self) -> Result<(), InputError> {
        check_v0("v0", self.v0)?;
        use crate::error::{require_at_least, require_fraction, require_non_negative};
        require_non_negative("gap", self.gap)?;
        require_at_least("check_every", self.check_every, 1, "step")?;
        require_at_least("lookahead_every", self.lookahead_every, 1, "step")?;
        crate::error::require_positive("lookahead_margin", self.lookahead_margin)?;
        require_at_least("fast_forward_lead", self.fast_forward_lead, 1, "step")?;
        require_at_least("max_steps", self.max_steps, 1, "step")?;
        require_fraction("retire_fraction", self.retire_fraction)?;
        require_fraction("retire_load_ratio", self.retire_load_ratio)?;
        require_fraction("max_balance_error", self.max_balance_error)?;
        require_fraction("partition_load_ratio", self.partition_load_ratio)?;
        require_at_least(
            "partition_quiet_steps",
            self.partition_quiet_steps,
            1,
            "step",
        )?;
        require_fraction("partition_approach", self.partition_approach)?;
        require_at_least(
            "partition_min_particles",
            self.partition_min_particles as u64,
            1,
            "particle",
        )?;
        require_non_negative("retire_gap", self.retire_gap)
    }
}

/// The one rule for an impact speed, wherever it is given (`v0`, `dem sweep --v0`,
/// `--v0-min` of `dem phases` and `dem sweep`): a finite number `≥ V0_MIN` [m/s]. The error
/// names `field`.
pub fn check_v0(field: &str, v0: f64) -> Result<(), InputError> {
    if v0.is_finite() && v0 >= V0_MIN {
        return Ok(());
    }
    Err(InputError::new(
        field,
        v0,
        format!(
            "the impact speed must be a finite number >= {V0_MIN} m/s (below it the \
             rebound takes millions of steps and nothing can break: the onset of \
             damage is near 10 m/s)"
        ),
    ))
}

/// Smallest impact speed accepted \[m/s\]: at 1e-3 m/s the Hertz overlap is ~1e-4 of a
/// radius and the rebound already takes tens of thousands of steps; slower impacts break
/// nothing (the onset of damage is near 10 m/s) and only cost time.
pub const V0_MIN: f64 = 1e-3;
