//! What a sweep of impact sequences computes (`attrition dem sweep`, and `attrition run`,
//! which composes one): the speeds, the sequences per speed, their length, the master seed and
//! the step cap of an impact. How it runs (threads, shard, output directory) is the caller's.
//!
//! One place for the defaults: the flags of `dem sweep` take theirs from
//! [`SweepParams::default`], and `run` starts from it too.

use crate::dem::impact::{check_v0, ImpactEnd, ImpactParams};
use crate::dem::sequence::SequenceParams;
use crate::error::InputError;
use crate::tasks::{check_distinct_speeds, log_speeds};

/// The speeds of a sweep: a list, or a log-spaced range.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepSpeeds {
    /// These speeds \[m/s\] (each once), run in ascending order whatever the order given:
    /// a task's seed derives from its index, so `--v0 60,30` and `--v0 30,60` are the same
    /// sweep.
    List(Vec<f64>),
    /// `count` log-spaced speeds from `min` to `max` \[m/s\] (both ends included; one speed
    /// when `count = 1` and `min = max`).
    LogRange {
        /// Smallest speed \[m/s\].
        min: f64,
        /// Largest speed \[m/s\].
        max: f64,
        /// Number of speeds.
        count: usize,
    },
}

impl SweepSpeeds {
    /// A list `A,B,…` of speeds \[m/s\] (the value of `--v0`; blanks and empty items
    /// skipped). The error names `--v0`: not a number, or no speed at all.
    pub fn parse_list(list: &str) -> Result<Self, InputError> {
        let v: Vec<f64> = list
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(|s| {
                s.parse::<f64>()
                    .map_err(|_| InputError::new("--v0", s, "every speed must be a number [m/s]"))
            })
            .collect::<Result<_, _>>()?;
        if v.is_empty() {
            return Err(InputError::new(
                "--v0",
                format!("'{list}'"),
                "give at least one speed, e.g. --v0 20,30,40",
            ));
        }
        Ok(Self::List(v))
    }
}

/// The parameters of a sweep of impact sequences (the impact law and the solid are
/// [`crate::dem::params::DemParams`], the body the sample).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepParams {
    /// The speeds. Default 5 log-spaced speeds from 20 to 100 m/s.
    pub speeds: SweepSpeeds,
    /// Sequences per speed `K` (independent orientation streams). Default 4. Range: 1 to
    /// 100,000.
    pub sequences: usize,
    /// Largest number of impacts per sequence `N_max`. Default 400. Range: ≥ 1.
    pub impacts: usize,
    /// Master seed: sequence `s` at speed `k` is drawn from a seed derived from it and the
    /// task's index ([`crate::tasks::task_seed`]). Default 1.
    pub seed: u64,
    /// Safety cap on the steps of one impact ([`ImpactParams::max_steps`]). Default 500,000.
    pub max_steps: u64,
    /// When an impact ends ([`ImpactParams::end`]). Default `rebound`.
    pub end: ImpactEnd,
}

/// Largest number of sequences per speed.
pub const MAX_SEQUENCES: usize = 100_000;
/// What `--sequences` allows.
pub const SEQUENCES_ALLOWED: &str = "must be 1 to 100,000 sequences per speed";
/// Largest number of speeds of a log-spaced range.
pub const MAX_SPEEDS: usize = 10_000;
/// What `--velocities` allows.
pub const VELOCITIES_ALLOWED: &str = "must be 2 to 10,000 log-spaced speeds (or use --v0 A,B,…)";

impl Default for SweepParams {
    fn default() -> Self {
        Self {
            speeds: SweepSpeeds::LogRange {
                min: Self::DEFAULT_RANGE.0,
                max: Self::DEFAULT_RANGE.1,
                count: Self::DEFAULT_RANGE.2,
            },
            sequences: 4,
            impacts: SequenceParams::default().impacts,
            seed: crate::DEFAULT_SEED,
            max_steps: ImpactParams::default().max_steps,
            end: ImpactEnd::Rebound,
        }
    }
}

impl SweepParams {
    /// The default speeds: `(min, max, count)` of a log-spaced range \[m/s\].
    pub const DEFAULT_RANGE: (f64, f64, usize) = (20.0, 100.0, 5);

    /// The speeds \[m/s\], validated: every speed a valid impact speed, a list without
    /// repeats, a range with `max > min` and 2 to [`MAX_SPEEDS`] speeds, and no two speeds
    /// sharing a task key. The error names the flag.
    pub fn speed_list(&self) -> Result<Vec<f64>, InputError> {
        match &self.speeds {
            SweepSpeeds::List(v) => {
                if v.is_empty() {
                    return Err(InputError::new(
                        "--v0",
                        "''",
                        "give at least one speed, e.g. --v0 20,30,40",
                    ));
                }
                for &x in v {
                    check_v0("--v0", x)?;
                }
                let mut sorted = v.clone();
                sorted.sort_by(f64::total_cmp);
                sorted.dedup();
                if sorted.len() != v.len() {
                    let list = v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
                    return Err(InputError::new(
                        "--v0",
                        list.join(","),
                        "every speed at most once",
                    ));
                }
                check_distinct_speeds("--v0", v)?;
                Ok(sorted)
            }
            &SweepSpeeds::LogRange { min, max, count } => {
                check_v0("--v0-min", min)?;
                if count == 1 && max == min {
                    return Ok(vec![min]);
                }
                if !(max.is_finite() && max > min) {
                    return Err(InputError::new(
                        "--v0-max",
                        max,
                        format!("must be finite and > --v0-min = {min}"),
                    ));
                }
                if !(2..=MAX_SPEEDS).contains(&count) {
                    return Err(InputError::new("--velocities", count, VELOCITIES_ALLOWED));
                }
                let v = log_speeds(min, max, count);
                check_distinct_speeds("--v0-min/--v0-max/--velocities", &v)?;
                Ok(v)
            }
        }
    }

    /// The sequence parameters, validated (the error names `--impacts`).
    pub fn sequence(&self) -> Result<SequenceParams, InputError> {
        let sp = SequenceParams {
            impacts: self.impacts,
        };
        sp.validate()?;
        Ok(sp)
    }

    /// The impact parameters of the sweep: the defaults with its step cap and end rule (the
    /// `[impact]` record of its `params.toml`; `v0` is the default's, every task sets its own).
    pub fn impact(&self) -> ImpactParams {
        ImpactParams {
            end: self.end,
            ..ImpactParams::with_step_cap(self.max_steps)
        }
    }

    /// Checks every field ([`Self::speed_list`], the sequences, [`Self::sequence`], and
    /// [`Self::impact`] at every speed) and returns the speeds. An impact parameter's error
    /// names its field (`max_steps`).
    pub fn validate(&self) -> Result<Vec<f64>, InputError> {
        let speeds = self.speed_list()?;
        if !(1..=MAX_SEQUENCES).contains(&self.sequences) {
            return Err(InputError::new(
                "--sequences",
                self.sequences,
                SEQUENCES_ALLOWED,
            ));
        }
        crate::tasks::check_task_count("--sequences", speeds.len(), self.sequences, "sequences")?;
        self.sequence()?;
        let ip = self.impact();
        for &v0 in &speeds {
            ImpactParams { v0, ..ip.clone() }.validate()?;
        }
        Ok(speeds)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_valid_and_log_spaced() {
        let v = SweepParams::default().validate().unwrap();
        assert_eq!(v.len(), 5);
        assert_eq!((v[0], v[4]), (20.0, 100.0));
        let r = v[1] / v[0];
        for w in v.windows(2) {
            assert!((w[1] / w[0] - r).abs() < 1e-12);
        }
    }

    #[test]
    fn a_list_runs_in_ascending_order() {
        let p = |v: Vec<f64>| SweepParams {
            speeds: SweepSpeeds::List(v),
            ..SweepParams::default()
        };
        assert_eq!(p(vec![60.0, 30.0]).validate().unwrap(), vec![30.0, 60.0]);
        assert_eq!(
            p(vec![60.0, 30.0]).validate(),
            p(vec![30.0, 60.0]).validate()
        );
    }

    #[test]
    fn errors_name_the_flag() {
        let bad = |speeds: SweepSpeeds, flag: &str| {
            let p = SweepParams {
                speeds,
                ..SweepParams::default()
            };
            let e = p.validate().unwrap_err();
            assert_eq!(e.field, flag, "{e}");
        };
        bad(SweepSpeeds::List(vec![]), "--v0");
        bad(SweepSpeeds::List(vec![30.0, 30.0]), "--v0");
        bad(SweepSpeeds::List(vec![30.0, 30.000_000_1]), "--v0");
        bad(
            SweepSpeeds::LogRange {
                min: 30.0,
                max: 20.0,
                count: 3,
            },
            "--v0-max",
        );
        bad(
            SweepSpeeds::LogRange {
                min: 20.0,
                max: 30.0,
                count: 1,
            },
            "--velocities",
        );
        let p = SweepParams {
            sequences: 0,
            ..SweepParams::default()
        };
        assert_eq!(p.validate().unwrap_err().field, "--sequences");
        let p = SweepParams {
            impacts: 0,
            ..SweepParams::default()
        };
        assert_eq!(p.validate().unwrap_err().field, "--impacts");
    }
}
