//! `attrition dem phases`: the flags of single impacts over a log-spaced `v0` grid × `K`
//! orientations and the energy phase diagram (docs/dem.md §8, docs/analysis.md §1). The
//! resumable, shardable study (grid impacts, then a bisection of each orientation's onset),
//! its files (`phases.csv`, `phases_summary.json`, `fragment_histogram.csv`, `phases.png`,
//! `fragments.png`, `params.toml`) and its progress lines are the library's
//! ([`attrition::studies::phases`], whose runner's doc lists the files); this file maps the
//! flags to its [`PhasesRun`] and prints the report.

use super::args::SampleSource;
use anyhow::{bail, Result};
use attrition::dem::impact::phase_sweep::{PhasesParams, PhasesStudy};
use attrition::studies::phases::{self, PhasesRun};
use clap::Args;

/// Options of `attrition dem phases`.
#[derive(Debug, Args)]
#[command(mut_arg("seed", |a| a.help("Master seed: orientation s is drawn from a seed derived from it and s")), mut_arg("out", |a| super::args::out_arg(a, "out/dem_phases", "Output directory (created if missing); rerunning into it resumes")))]
pub struct PhasesArgs {
    #[command(flatten)]
    pub source: SampleSource,
    /// Smallest impact speed [m/s], > 0.
    #[arg(long, default_value_t = PhasesParams::default().v0_min, allow_hyphen_values = true)]
    pub v0_min: f64,
    /// Largest impact speed [m/s], > --v0-min.
    #[arg(long, default_value_t = PhasesParams::default().v0_max, allow_hyphen_values = true)]
    pub v0_max: f64,
    /// Number of log-spaced impact speeds K_v, >= 2.
    #[arg(long, default_value_t = PhasesParams::default().velocities as i64, allow_hyphen_values = true)]
    pub velocities: i64,
    /// Orientations per speed K (uniform on SO(3), one per sample index), >= 1 (the old name
    /// --samples still works).
    #[arg(long, visible_alias = "samples", default_value_t = PhasesParams::default().samples as i64, allow_hyphen_values = true)]
    pub orientations: i64,
    /// Relative tolerance of the v_a bisection (hi - lo <= tol * hi), in (0, 1).
    #[arg(long, default_value_t = PhasesParams::default().va_tolerance, allow_hyphen_values = true)]
    pub va_tolerance: f64,
    #[command(flatten)]
    pub seed: super::args::Seed,
    /// Safety cap on the steps of one impact (reaching it is an error).
    #[arg(long, allow_hyphen_values = true, default_value_t = PhasesStudy::default().max_steps)]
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
    /// Only redraw DIR/phases.png from DIR/phases.csv and DIR/phases_summary.json.
    #[arg(long)]
    pub replot: bool,
    #[command(flatten)]
    pub out: super::args::Out,
}

impl PhasesArgs {
    /// The flags as library parameters; the errors name the flag.
    pub fn study(&self) -> Result<PhasesStudy> {
        Ok(PhasesStudy {
            grid: self.phases_params()?,
            seed: self.seed.n,
            max_steps: self.max_steps,
            end: self.end,
        })
    }

    fn phases_params(&self) -> Result<PhasesParams> {
        if !(2..=10_000).contains(&self.velocities) {
            bail!(attrition::error::InputError::new(
                "--velocities",
                self.velocities,
                "must be 2 to 10,000 (log-spaced from --v0-min to --v0-max)"
            ));
        }
        if !(1..=100_000).contains(&self.orientations) {
            bail!(attrition::error::InputError::new(
                "--orientations",
                self.orientations,
                "must be 1 to 100,000 orientations per velocity"
            ));
        }
        let p = PhasesParams {
            v0_min: self.v0_min,
            v0_max: self.v0_max,
            velocities: self.velocities as usize,
            samples: self.orientations as usize,
            va_tolerance: self.va_tolerance,
        };
        p.validate()?;
        Ok(p)
    }
}

/// Runs `attrition dem phases`.
pub fn run(a: &PhasesArgs) -> Result<()> {
    if a.replot {
        let _lock = attrition::io::OutLock::acquire(&a.out.dir)?;
        return Ok(phases::plot(&a.out.dir)?);
    }
    let outcome = phases::run(&PhasesRun {
        source: a.source.spec(),
        study: a.study()?,
        threads: a.threads.n,
        shard: a.shard.clone(),
        out: a.out.dir.clone(),
    })?;
    if let Some(line) = outcome.report(&a.out.dir) {
        println!("{line}");
    }
    Ok(())
}
