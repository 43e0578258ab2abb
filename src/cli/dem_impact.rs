//! `attrition dem impact`: the flags of one impact of the bonded body on the wall (docs/dem.md
//! §6, docs/contracts.md). The study, its files (`impact.json`, `params.toml`, with `--vtk`
//! ParaView frames) and its progress lines are the library's
//! ([`attrition::studies::impact`], whose doc lists the files); this file maps the flags to
//! its [`ImpactStudy`] and prints the report. Everything is validated before anything is
//! written.

use super::args::SampleSource;
use anyhow::Result;
use attrition::dem::impact::ImpactParams;
use attrition::studies::impact::{self, ImpactStudy};
use clap::Args;

/// Options of `attrition dem impact`.
#[derive(Debug, Args)]
#[command(mut_arg("seed", |a| a.help("Seed of the orientation (uniform on SO(3); ChaCha8)")), mut_arg("out", |a| super::args::out_arg(a, "out/dem_impact", "Output directory (created if missing)")))]
pub struct ImpactArgs {
    #[command(flatten)]
    pub source: SampleSource,
    /// Impact speed toward the wall [m/s], > 0.
    #[arg(long, allow_hyphen_values = true)]
    pub v0: f64,
    #[command(flatten)]
    pub seed: super::args::Seed,
    /// Safety cap on the number of steps (reaching it is an error, never a silent stop).
    #[arg(long, allow_hyphen_values = true, default_value_t = ImpactParams::default().max_steps)]
    pub max_steps: u64,
    /// Simulate every step of the free flight between contacts instead of fast-forwarding the
    /// fragments rigidly to the next contact that can start.
    #[arg(long)]
    pub no_fast_forward: bool,
    /// Keep simulating the fragments that have flown off (by default they are retired once
    /// the body has stopped cracking, and the run goes on with the rest; see impact.json
    /// `retirements`, `retired_encounters`).
    #[arg(long)]
    pub no_retire: bool,
    /// Write ParaView frames (legacy VTK) to DIR/vtk/ every --vtk-every steps (from step 0).
    /// Implies --no-retire, so that every frame holds every particle.
    #[arg(long)]
    pub vtk: bool,
    /// Steps between two VTK frames (with --vtk), >= 1.
    #[arg(long, allow_hyphen_values = true, default_value_t = 200)]
    pub vtk_every: u64,
    #[command(flatten)]
    pub threads: super::args::Threads,
    #[command(flatten)]
    pub out: super::args::Out,
}

/// Runs `attrition dem impact`.
pub fn run(a: &ImpactArgs) -> Result<()> {
    let ip = ImpactParams {
        v0: a.v0,
        max_steps: a.max_steps,
        fast_forward: !a.no_fast_forward,
        retire: !(a.no_retire || a.vtk),
        ..ImpactParams::default()
    };
    ip.validate().map_err(super::flag_error::<ImpactArgs>)?;
    let record = impact::run(&ImpactStudy {
        source: a.source.spec(),
        impact: ip,
        seed: a.seed.n,
        vtk: a.vtk,
        vtk_every: a.vtk_every,
        threads: a.threads.n,
        out: a.out.dir.clone(),
    })?;
    println!("{}", record.report(&a.out.dir));
    Ok(())
}
