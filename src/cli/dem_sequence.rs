//! `attrition dem sequence`: the flags of one impact sequence (docs/dem.md §7). The study, its
//! files (`sequence.csv`, `timing.csv`, `sequence_summary.json`, `sequence.png`,
//! `params.toml`, with `--vtk` the residue after every impact) and its progress lines are the
//! library's ([`attrition::studies::sequence`], whose doc lists the files); this file maps the
//! flags to its [`SequenceStudy`] and prints the report.

use super::args::SampleSource;
use anyhow::Result;
use attrition::dem::impact::ImpactParams;
use attrition::dem::sequence::SequenceParams;
use attrition::studies::sequence::{self, SequenceStudy};
use clap::Args;

/// Options of `attrition dem sequence`.
#[derive(Debug, Args)]
#[command(mut_arg("seed", |a| a.help("Seed of the orientations (impact k is drawn from a seed derived from it and k)")), mut_arg("out", |a| super::args::out_arg(a, "out/dem_sequence", "Output directory (created if missing)")))]
pub struct SequenceArgs {
    #[command(flatten)]
    pub source: SampleSource,
    /// Impact speed of every impact [m/s], > 0. The paper's abrasion phase is 0.12–0.22 v_f;
    /// with the default model at 2,000 particles (v_f ≈ 174 m/s), 17–29 m/s leave 99.6–95.8 %
    /// of the body after 400 impacts (the residue levels off), 37–62 m/s leave 85–11 %, and
    /// from about 80 m/s the body is debris (validation/dem/sequences/RESULTS.md §2,
    /// n2000_offset_healed).
    #[arg(long, allow_hyphen_values = true)]
    pub v0: f64,
    #[command(flatten)]
    pub seed: super::args::Seed,
    /// Largest number of impacts N_max, 1 to 1,000,000; the sequence ends earlier when the
    /// residue is a single particle (destroyed).
    #[arg(long, default_value_t = SequenceParams::default().impacts as i64, allow_hyphen_values = true)]
    pub impacts: i64,
    /// Safety cap on the steps of one impact (reaching it is an error).
    #[arg(long, allow_hyphen_values = true, default_value_t = ImpactParams::default().max_steps)]
    pub max_steps: u64,
    /// Write the residue after every impact (reference configuration) as ParaView files
    /// DIR/vtk/residue_NNNN.vtk and residue_beams_NNNN.vtk.
    #[arg(long)]
    pub vtk: bool,
    #[command(flatten)]
    pub threads: super::args::Threads,
    #[command(flatten)]
    pub out: super::args::Out,
}

/// The `--impacts` flag as a validated setting.
pub fn sequence_params(impacts: i64) -> Result<SequenceParams> {
    let sp = SequenceParams {
        impacts: usize::try_from(impacts).unwrap_or(0),
    };
    sp.validate().map_err(|e| {
        anyhow::anyhow!(attrition::error::InputError {
            value: impacts.to_string(),
            ..e
        })
    })?;
    Ok(sp)
}

/// Runs `attrition dem sequence`.
pub fn run(a: &SequenceArgs) -> Result<()> {
    let sp = sequence_params(a.impacts)?;
    let ip = ImpactParams {
        v0: a.v0,
        max_steps: a.max_steps,
        ..ImpactParams::default()
    };
    ip.validate().map_err(super::flag_error::<SequenceArgs>)?;
    let study = SequenceStudy {
        source: a.source.spec(),
        impact: ip,
        sequence: sp,
        seed: a.seed.n,
        vtk: a.vtk,
        threads: a.threads.n,
        out: a.out.dir.clone(),
    };
    let summary = sequence::run(&study)?;
    println!("{}", summary.report(&a.out.dir));
    Ok(())
}
