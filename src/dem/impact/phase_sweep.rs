//! The single-impact sweep behind the energy phase diagram (docs/dem.md §8, docs/analysis.md §1): impacts over
//! a log-spaced grid of `K_v` velocities × `K` orientations, and a bisection in `v0` per
//! orientation for the onset of damage `v_a` (the smallest `v0` that breaks a beam).
//!
//! Orientations: sample `s` is always hit in the orientation drawn from
//! [`orientation_seed`]`(master, s)`, at every velocity and in its bisection (common random
//! numbers: `⟨m_2nd⟩(v0)` compares like with like, and `v_a` of orientation `s` is bracketed
//! by the grid impacts of the same orientation). Every result depends on the master seed and
//! the task only, never on the thread count, the shard split or the order tasks run in.
//!
//! Velocity grid: `v_k = v_min (v_max/v_min)^{k/(K_v−1)}`, `k = 0 … K_v−1`.
//!
//! The analysis of the rows (`v_f`, `v_a`, their ratio) lives in [`crate::analysis::phase_diagram`].

use crate::dem::impact::row::ImpactRow;
use crate::dem::impact::specimen::Specimen;
use crate::dem::impact::{impact_specimen, ImpactError, ImpactParams};
use crate::error::InputError;
use serde::{Deserialize, Serialize};

/// The grid of a phase sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PhasesParams {
    /// Smallest impact speed \[m/s\]. Default 1. Range: > 0.
    pub v0_min: f64,
    /// Largest impact speed \[m/s\]. Default 100. Range: > `v0_min`.
    pub v0_max: f64,
    /// Number of log-spaced velocities `K_v`. Default 16. Range: ≥ 2.
    pub velocities: usize,
    /// Orientations per velocity `K`. Default 4. Range: ≥ 1.
    pub samples: usize,
    /// Relative tolerance of the `v_a` bisection: it stops at `hi − lo ≤ tol · hi`.
    /// Default 0.01. Range: (0, 1).
    pub va_tolerance: f64,
}

impl Default for PhasesParams {
    fn default() -> Self {
        Self {
            v0_min: 1.0,
            v0_max: 100.0,
            velocities: 16,
            samples: 4,
            va_tolerance: 0.01,
        }
    }
}

impl PhasesParams {
    /// Checks every field; the error names the flag.
    pub fn validate(&self) -> Result<(), InputError> {
        super::check_v0("--v0-min", self.v0_min)?;
        if !(self.v0_max.is_finite() && self.v0_max > self.v0_min) {
            return Err(InputError::new(
                "--v0-max",
                self.v0_max,
                format!(
                    "must be finite and > --v0-min = {} (an empty or inverted range has no velocities)",
                    self.v0_min
                ),
            ));
        }
        if self.velocities < 2 {
            return Err(InputError::new(
                "--velocities",
                self.velocities,
                "must be >= 2 (log-spaced from --v0-min to --v0-max)",
            ));
        }
        if self.samples == 0 {
            return Err(InputError::new(
                "--orientations",
                0,
                "must be >= 1 orientation per velocity",
            ));
        }
        // The grid impacts and one bisection per orientation.
        crate::tasks::check_task_count(
            "--velocities/--orientations (the grid and one onset bisection per orientation: (velocities + 1) x orientations)",
            self.velocities.saturating_add(1),
            self.samples,
            "impacts",
        )?;
        if !(self.va_tolerance > 0.0 && self.va_tolerance < 1.0) {
            return Err(InputError::new(
                "--va-tolerance",
                self.va_tolerance,
                "must lie in (0, 1)",
            ));
        }
        Ok(())
    }

    /// The log-spaced velocities, ascending.
    pub fn grid(&self) -> Vec<f64> {
        crate::tasks::log_speeds(self.v0_min, self.v0_max, self.velocities)
    }
}

/// What `attrition dem phases` computes (and `attrition run` composes for its quick phase
/// diagram): the grid and its bisection, the master seed of the orientations, the step cap of
/// an impact. How it runs (threads, shard, output directory) is the caller's. The flags take
/// their defaults from [`PhasesStudy::default`].
#[derive(Debug, Clone, PartialEq)]
pub struct PhasesStudy {
    /// The grid and the `v_a` bisection. Default [`PhasesParams::default`].
    pub grid: PhasesParams,
    /// Master seed: orientation `s` is drawn from [`orientation_seed`]`(seed, s)`. Default 1.
    pub seed: u64,
    /// Safety cap on the steps of one impact ([`ImpactParams::max_steps`]). Default 500,000.
    pub max_steps: u64,
    /// When an impact ends ([`ImpactParams::end`]). Default `rebound`.
    pub end: crate::dem::impact::ImpactEnd,
}

impl Default for PhasesStudy {
    fn default() -> Self {
        Self {
            grid: PhasesParams::default(),
            seed: crate::DEFAULT_SEED,
            max_steps: ImpactParams::default().max_steps,
            end: crate::dem::impact::ImpactEnd::Rebound,
        }
    }
}

impl PhasesStudy {
    /// The impact parameters of the study: the defaults with its step cap, validated (the
    /// error names the field).
    pub fn impact(&self) -> Result<ImpactParams, InputError> {
        let ip = ImpactParams {
            end: self.end,
            ..ImpactParams::with_step_cap(self.max_steps)
        };
        ip.validate()?;
        Ok(ip)
    }
}

/// The orientation seed of sample `s` of a sweep with master seed `master`.
pub fn orientation_seed(master: u64, s: usize) -> u64 {
    crate::tasks::task_seed(master, s as u64)
}

/// One grid impact: its `phases.csv` row and its fragment masses (fractions of the body,
/// largest first), kept in the task file for the fragment mass distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridImpact {
    /// The `phases.csv` row.
    #[serde(flatten)]
    pub row: ImpactRow,
    /// Every fragment's mass as a fraction of the body, largest first.
    pub fragments: Vec<f64>,
    /// Wall time of this impact \[s\] (absent in task files written before it was recorded):
    /// the cost of a study is the sum over its task files, whichever invocation ran them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_s: Option<f64>,
}

/// One impact of the grid.
pub fn impact_row(
    spec: &Specimen,
    ip: &ImpactParams,
    master: u64,
    s: usize,
) -> Result<GridImpact, ImpactError> {
    let t0 = std::time::Instant::now();
    let r = impact_specimen(spec, ip, orientation_seed(master, s))?;
    Ok(GridImpact {
        row: ImpactRow {
            v0: ip.v0,
            sample: s as u32,
            m_1st: r.m_1st,
            m_2nd: r.m_2nd,
            n_fragments: r.n_fragments as u32,
            broken_beams: r.broken_beams as u32,
            steps: r.steps,
        },
        fragments: r.fragments,
        wall_s: Some(t0.elapsed().as_secs_f64()),
    })
}

/// Result of the `v_a` bisection of one orientation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OnsetRow {
    /// Sample / orientation index.
    pub sample: u32,
    /// Largest speed found without a broken beam \[m/s\].
    pub lo: f64,
    /// Smallest speed found with a broken beam \[m/s\].
    pub hi: f64,
    /// Impacts the bisection ran.
    pub impacts: u32,
    /// The largest fragment's mass fraction at `hi` when the bisection ran an impact there
    /// (`< 1`: the first crack already lost a particle); absent when `hi` is the grid's.
    #[serde(default)]
    pub m_1st_at_hi: Option<f64>,
    /// Wall time of the bisection's impacts \[s\] (absent in task files written before it
    /// was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_s: Option<f64>,
}

impl OnsetRow {
    /// The threshold estimate, the bracket's midpoint \[m/s\].
    pub fn v_a(&self) -> f64 {
        0.5 * (self.lo + self.hi)
    }
}

/// Bisection in `v0` for the first broken beam of orientation `s`, from a bracket known from
/// the grid: `bracket = (lo, hi)`, `lo` breaks no beam, `hi` breaks at least one. Stops at `hi − lo ≤ tol · hi`.
pub fn onset_bisection(
    spec: &Specimen,
    ip: &ImpactParams,
    master: u64,
    s: usize,
    bracket: (f64, f64),
    tol: f64,
) -> Result<OnsetRow, ImpactError> {
    let t0 = std::time::Instant::now();
    let (mut lo, mut hi) = bracket;
    let seed = orientation_seed(master, s);
    let mut impacts = 0;
    let mut m_1st_at_hi = None;
    while hi - lo > tol * hi {
        let mid = (lo * hi).sqrt();
        let p = ImpactParams {
            v0: mid,
            ..ip.clone()
        };
        impacts += 1;
        let r = impact_specimen(spec, &p, seed)?;
        if r.broken_beams > 0 {
            hi = mid;
            m_1st_at_hi = Some(r.m_1st);
        } else {
            lo = mid;
        }
    }
    Ok(OnsetRow {
        sample: s as u32,
        lo,
        hi,
        impacts,
        m_1st_at_hi,
        wall_s: Some(t0.elapsed().as_secs_f64()),
    })
}

/// The grid bracket of the onset of orientation `s`: the largest grid speed without a broken
/// beam below the smallest one with a broken beam. `None` if the grid has no such pair.
pub fn grid_bracket(rows: &[ImpactRow], s: u32) -> Option<(f64, f64)> {
    let mut r: Vec<&ImpactRow> = rows.iter().filter(|r| r.sample == s).collect();
    r.sort_by(|a, b| a.v0.total_cmp(&b.v0));
    let hi = r.iter().find(|r| r.broken_beams > 0)?.v0;
    let lo = r
        .iter()
        .filter(|r| r.v0 < hi && r.broken_beams == 0)
        .map(|r| r.v0)
        .fold(f64::NAN, f64::max);
    if lo.is_nan() {
        None
    } else {
        Some((lo, hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_log_spaced_and_bad_ranges_are_named() {
        let p = PhasesParams {
            v0_min: 1.0,
            v0_max: 100.0,
            velocities: 3,
            ..Default::default()
        };
        let g = p.grid();
        assert_eq!(g.len(), 3);
        assert!((g[1] - 10.0).abs() < 1e-12 && g[0] == 1.0 && g[2] == 100.0);
        let bad = PhasesParams {
            v0_max: 1.0,
            ..p.clone()
        };
        assert_eq!(bad.validate().unwrap_err().field, "--v0-max");
        let bad = PhasesParams {
            samples: 0,
            ..p.clone()
        };
        assert_eq!(bad.validate().unwrap_err().field, "--orientations");
        let bad = PhasesParams { v0_min: 0.0, ..p };
        assert_eq!(bad.validate().unwrap_err().field, "--v0-min");
    }
}
