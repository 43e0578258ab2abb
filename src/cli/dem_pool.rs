//! `attrition dem pool`: the phase diagrams of independent packings (`dem phases`
//! directories) pooled into `DIR/phases_pooled.json` (docs/analysis.md §1); the study is the
//! library record [`attrition::studies::pool`].

use anyhow::Result;
use attrition::studies::pool::{self, PoolParams};
use clap::Args;
use std::path::PathBuf;

/// Options of `attrition dem pool`.
#[derive(Debug, Args)]
#[command(mut_arg("out", |a| super::args::out_arg(a, "out/dem_pool", "Output directory (created if missing): DIR/phases_pooled.json")))]
pub struct PoolArgs {
    /// Phase-diagram directories of independent packings (written by `dem phases`), comma
    /// separated; each must hold a complete phases_summary.json.
    #[arg(long, value_delimiter = ',', required = true, num_args = 1..)]
    pub runs: Vec<PathBuf>,
    #[command(flatten)]
    pub out: super::args::Out,
}

/// Runs `attrition dem pool`.
pub fn run_pool(a: &PoolArgs) -> Result<()> {
    let summary = pool::run(&PoolParams {
        runs: a.runs.clone(),
    })?;
    let _lock = attrition::io::OutLock::acquire(&a.out.dir)?;
    summary.write(&a.out.dir)?;
    println!("{}", summary.report(&a.out.dir));
    Ok(())
}
