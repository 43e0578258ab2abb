//! `attrition dem pool`: the phase diagrams of independent packings (`dem phases`
//! directories) pooled into `DIR/phases_pooled.json` (docs/analysis.md §1); the study is the
//! library record [`attrition::studies::pool`].

use anyhow::Result;
use attrition::studies::pool::{self, PoolParams};
use clap::Args;
use std::path::PathBuf;

/// Options of `attrition dem pool`.
#[derive(Debug, Args)]
pub struct PoolArgs {
    /// Phase-diagram directories of independent packings (written by `dem phases`), comma
    /// separated; each must hold a complete phases_summary.json.
    #[arg(long, value_delimiter = ',', required = true, num_args = 1..)]
    pub runs: Vec<PathBuf>,
    /// Output directory (created if missing): DIR/phases_pooled.json.
    #[arg(long, default_value = "out/dem_pool")]
    pub out: PathBuf,
}

/// Runs `attrition dem pool`.
pub fn run_pool(a: &PoolArgs) -> Result<()> {
    let summary = pool::run(&PoolParams {
        runs: a.runs.clone(),
    })?;
    let _lock = attrition::io::OutLock::acquire(&a.out)?;
    summary.write(&a.out)?;
    println!("{}", summary.report(&a.out));
    Ok(())
}
