//! `attrition dem sweep`: the flags of impact sequences over a list of speeds × `K` sequences
//! per speed (docs/dem.md §7–8), the data of the scaling laws (`attrition analyze`). The
//! resumable, shardable study, its task files and checkpoints, its merged files
//! (`sequences.csv`, `timing.csv`, `sweep_summary.json`, `sequences.png`, `params.toml`) and
//! its progress lines are the library's ([`attrition::studies::sweep`], whose doc says what a
//! task is and lists the files); this file maps the flags to its [`SweepStudy`] and prints the
//! report.

use super::args::SampleSource;
use anyhow::Result;
use attrition::dem::sequence::sweep::{
    SweepParams, SweepSpeeds, SEQUENCES_ALLOWED, VELOCITIES_ALLOWED,
};
use attrition::error::InputError;
use attrition::studies::sweep::{self, SweepStudy};
use clap::Args;

/// Options of `attrition dem sweep`.
#[derive(Debug, Args)]
#[command(mut_arg("seed", |a| a.help("Master seed: sequence s at speed k is drawn from a seed derived from it and the task index")), mut_arg("out", |a| super::args::out_arg(a, "out/dem_sweep", "Output directory (created if missing); rerunning into it resumes")))]
pub struct SweepArgs {
    #[command(flatten)]
    pub source: SampleSource,
    /// Impact speeds as a list A,B,… [m/s], each > 0, run in ascending order whatever the order
    /// given (a sequence's seed derives from its task index); instead of
    /// --v0-min/--v0-max/--velocities.
    #[arg(long, value_name = "A,B,…", conflicts_with_all = ["v0_min", "v0_max", "velocities"])]
    pub v0: Option<String>,
    /// Smallest speed of a log-spaced range [m/s], > 0.
    #[arg(long, default_value_t = SweepParams::DEFAULT_RANGE.0, allow_hyphen_values = true)]
    pub v0_min: f64,
    /// Largest speed of the range [m/s], > --v0-min.
    #[arg(long, default_value_t = SweepParams::DEFAULT_RANGE.1, allow_hyphen_values = true)]
    pub v0_max: f64,
    /// Number of log-spaced speeds, >= 2 (or 1 with --v0-min = --v0-max).
    #[arg(long, default_value_t = SweepParams::DEFAULT_RANGE.2 as i64, allow_hyphen_values = true)]
    pub velocities: i64,
    /// Sequences per speed K (independent orientation streams of the sample), >= 1 (the old
    /// name --samples still works).
    #[arg(
        long,
        visible_alias = "samples",
        default_value_t = SweepParams::default().sequences as i64,
        allow_hyphen_values = true
    )]
    pub sequences: i64,
    /// Largest number of impacts per sequence N_max, 1 to 1,000,000.
    #[arg(long, default_value_t = SweepParams::default().impacts as i64, allow_hyphen_values = true)]
    pub impacts: i64,
    #[command(flatten)]
    pub seed: super::args::Seed,
    /// Safety cap on the steps of one impact (reaching it is an error).
    #[arg(long, allow_hyphen_values = true, default_value_t = SweepParams::default().max_steps)]
    pub max_steps: u64,
    /// When an impact ends: 'rebound' (every fragment clear of the wall; the default, and
    /// what every committed study ran with) or 'partition' (earlier, once no beam is loaded,
    /// none broke for 100 steps and no fragment falls back toward the wall; final masses,
    /// energies and restitution of that step; in the abrasion phase it seldom ends earlier:
    /// validation/perf/RESULTS.md §10).
    #[arg(long, default_value = "rebound", value_parser = attrition::dem::impact::ImpactEnd::parse_flag)]
    pub end: attrition::dem::impact::ImpactEnd,
    #[command(flatten)]
    pub threads: super::args::Threads,
    /// Run only the tasks i mod n (cluster job array). `merge`: run none, merge the finished
    /// shards, or fail naming the missing tasks and the shard indices that own them. Rerunning
    /// without --shard also merges, running what is missing.
    #[arg(long, default_value = "0/1", value_name = "i/n|merge")]
    pub shard: String,
    #[command(flatten)]
    pub out: super::args::Out,
}

impl SweepArgs {
    /// The flags as library parameters ([`SweepParams`]; its `validate` checks the rest).
    /// The errors name the flag.
    pub fn params(&self) -> Result<SweepParams, InputError> {
        let speeds = match &self.v0 {
            Some(list) => SweepSpeeds::parse_list(list)?,
            None => SweepSpeeds::LogRange {
                min: self.v0_min,
                max: self.v0_max,
                count: usize::try_from(self.velocities).map_err(|_| {
                    InputError::new("--velocities", self.velocities, VELOCITIES_ALLOWED)
                })?,
            },
        };
        let sequences = usize::try_from(self.sequences)
            .map_err(|_| InputError::new("--sequences", self.sequences, SEQUENCES_ALLOWED))?;
        let impacts = usize::try_from(self.impacts).map_err(|_| {
            InputError::new(
                "--impacts",
                self.impacts,
                attrition::dem::sequence::IMPACTS_ALLOWED,
            )
        })?;
        Ok(SweepParams {
            speeds,
            sequences,
            impacts,
            seed: self.seed.n,
            max_steps: self.max_steps,
            end: self.end,
        })
    }
}

/// Runs `attrition dem sweep`.
pub fn run(a: &SweepArgs) -> Result<()> {
    let params = a.params()?;
    params.validate().map_err(super::flag_error::<SweepArgs>)?;
    let outcome = sweep::run(&SweepStudy {
        source: a.source.spec(),
        params,
        threads: a.threads.n,
        shard: a.shard.clone(),
        out: a.out.dir.clone(),
    })?;
    println!("{}", outcome.report(&a.out.dir));
    Ok(())
}
