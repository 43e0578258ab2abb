//! `attrition run`: its flags, mapped to [`attrition::studies::run::RunStudy`] (the study,
//! its speed choice and `OUT/summary.md` are the library's, `studies::run`).
//!
//! The default, 2,000 particles × 3 sequences × 400 impacts at two speeds inside the body's
//! abrasion phase, takes 5–9 min on two cores by the host (validation/run/RESULTS.md). `--v0` runs
//! other speeds and summary.md names the phase of each. `--full` runs the validation-scale
//! study instead (8 speeds 17.4–104.2 m/s, across both phases, × 8 sequences × 400 impacts).

use anyhow::{bail, Result};
use attrition::dem::sequence::sweep::{SweepParams, SweepSpeeds};
use attrition::studies::run::RunStudy;
use attrition::studies::source::SampleSpec;
use clap::Args;

/// Options of `attrition run`.
#[derive(Debug, Args)]
#[command(mut_arg("out", |a| super::args::out_arg(a, "out", "Output directory (created if missing; locked against a second run while this one writes it, by DIR/.attrition.lock)")))]
pub struct RunArgs {
    #[command(flatten)]
    pub out: super::args::Out,
    /// Particles of the DEM body (packed on the fly, pack seed 1), 4 to 10,000,000. Default
    /// 2000.
    #[arg(long, allow_hyphen_values = true)]
    pub particles: Option<i64>,
    /// Impact speeds of the DEM sequences [m/s], a list A,B,… (each > 0). Default: two
    /// speeds inside the body's abrasion phase v_a < v0 < v_c, from its phase diagram (the
    /// committed one for the default body, else a quick one into OUT/phases).
    #[arg(long)]
    pub v0: Option<String>,
    /// DEM sequences per speed, >= 2 (the scaling laws' errors are a bootstrap over them).
    /// Default 3. (The old name --samples still works.)
    #[arg(long, visible_alias = "samples", allow_hyphen_values = true)]
    pub sequences: Option<i64>,
    /// Impacts per DEM sequence N_max, >= 3. Default 400.
    #[arg(long, allow_hyphen_values = true)]
    pub impacts: Option<i64>,
    /// Run the validation-scale DEM study instead (2,000 particles, 8 speeds 17.4–104.2 m/s
    /// across both phases × 8 sequences × 400 impacts, about 1 h on two cores with the
    /// default model; validation/dem/sequences/n2000_offset_healed); it fixes the DEM study,
    /// so it cannot be combined with --particles, --v0, --sequences or --impacts.
    #[arg(long)]
    pub full: bool,
    #[command(flatten)]
    pub threads: super::args::Threads,
}

/// A sweep parameter's error as `run`'s flag (its sequences per speed are `--samples`).
fn run_flag(e: attrition::error::InputError) -> anyhow::Error {
    let field = if e.field == "--sequences" {
        "--samples".to_string()
    } else {
        e.field.clone()
    };
    anyhow::anyhow!(attrition::error::InputError { field, ..e })
}

/// Runs `attrition run`.
pub fn run(a: &RunArgs) -> Result<()> {
    if a.full {
        for (flag, given) in [
            ("--particles", a.particles.is_some()),
            ("--v0", a.v0.is_some()),
            ("--sequences", a.sequences.is_some()),
            ("--impacts", a.impacts.is_some()),
        ] {
            if given {
                bail!(attrition::error::InputError::new(
                    flag,
                    "given with --full",
                    "--full runs the fixed validation-scale study (2,000 particles, 8 speeds \
                     17.4-104.2 m/s x 8 sequences x 400 impacts); drop --full to size the \
                     study yourself, or drop the flag",
                ));
            }
        }
    }
    let particles = a.particles.unwrap_or(2000);
    let sequences = a.sequences.unwrap_or(3);
    let impacts = a.impacts.unwrap_or(400);
    // The DEM flags are checked before the flows run (minutes of work must not end in a
    // refusal of a flag the user gave at the start). The scaling laws' errors are a bootstrap over each speed's sequences, and the mass
    // curve needs a few impacts (`attrition analyze` refuses less).
    for (flag, v, min, why) in [
        (
            "--sequences",
            sequences,
            2,
            "sequences per speed (the errors are a bootstrap over them)",
        ),
        (
            "--impacts",
            impacts,
            3,
            "impacts per sequence (the mass curve is fitted)",
        ),
    ] {
        if v < min {
            bail!(attrition::error::InputError::new(
                flag,
                v,
                format!("must be >= {min} {why}")
            ));
        }
    }
    let source = SampleSpec {
        particles: Some(if a.full { 2000 } else { particles }),
        pack_seed: attrition::DEFAULT_SEED,
        ..SampleSpec::default()
    };
    let sweep = SweepParams {
        // Without --v0 (and without --full) the study chooses the speeds from the body's
        // phases; the range is then unused.
        speeds: match &a.v0 {
            Some(list) if !a.full => SweepSpeeds::parse_list(list)?,
            _ => SweepSpeeds::LogRange {
                min: 17.37,
                max: 104.2,
                count: 8,
            },
        },
        sequences: if a.full { 8 } else { sequences as usize },
        impacts: if a.full { 400 } else { impacts as usize },
        ..SweepParams::default()
    };
    // --particles, --v0, --samples, --impacts by the sweep's own checks, every bound before
    // any work (issue 34: --impacts 1000001, --samples 1e8 or --v0 1e4 were refused only after
    // the flows and a phase diagram had run). Speeds chosen from the body's phases are
    // checked by the same rules once chosen; here a placeholder stands for them.
    source.check_particles()?;
    if a.v0.is_some() || a.full {
        sweep.validate().map_err(run_flag)?;
    } else {
        SweepParams {
            speeds: SweepSpeeds::List(vec![SweepParams::DEFAULT_RANGE.0]),
            ..sweep.clone()
        }
        .validate()
        .map_err(run_flag)?;
    }
    // Before anything uses rayon (packing the body does): the pool is built once.
    super::configure_threads(a.threads.n)?;
    let study = RunStudy {
        out: a.out.dir.clone(),
        source,
        sweep,
        choose_speeds: !a.full && a.v0.is_none(),
        threads: a.threads.n,
    };
    let record = attrition::studies::run::run(&study, &mut |s| print!("{s}"))?;
    print!("{}", record.report(&a.out.dir));
    Ok(())
}
