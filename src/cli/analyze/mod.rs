//! `attrition analyze SWEEP_DIR`: the flags of the scaling laws of a sweep of impact sequences
//! (docs/analysis.md §2–3) — the asymptotic residual mass `m_r^a(v0)`, `v_c` and `β`, the
//! collapse exponents `α` (mass) and `γ` (shape), the saturated axis ratios — with bootstrap
//! errors over sequences. The analysis, its record (`scaling.json`, `mass_curves.csv`) and its
//! figures (`scaling_*.png`) are the library's ([`attrition::studies::analyze`], whose doc lists
//! the files); this file maps the flags to them and prints the report. `--replot` redraws the
//! figures from `sequences.csv` and the `scaling.json` in `--out`, without analysing again
//! (`attrition figures` does the same).

use anyhow::Result;
use attrition::analysis::scaling::AnalyzeParams;
use attrition::io::OutLock;
use attrition::studies::analyze::{self, draw_recorded, AnalyzeRun, ScalingPngs};
use clap::Args;
use std::path::PathBuf;

/// Options of `attrition analyze` (the defaults of what it computes are
/// [`AnalyzeParams::default`]'s).
#[derive(Debug, Args)]
#[command(mut_arg("seed", |a| a.help("Seed of the bootstrap")), mut_arg("out", |a| a.help("Output directory (default: SWEEP_DIR)")))]
pub struct AnalyzeArgs {
    /// A directory written by `attrition dem sweep`.
    pub sweep: PathBuf,
    /// The phase diagram of the same sample (`phases_summary.json` of `dem phases`), for v_f
    /// and v_c/v_f.
    #[arg(long)]
    pub phases: Option<PathBuf>,
    /// Bootstrap resamplings of the sequences (for the errors), 2 to 100,000.
    #[arg(long, allow_hyphen_values = true, default_value_t = AnalyzeParams::default().bootstrap)]
    pub bootstrap: usize,
    #[command(flatten)]
    pub seed: super::args::Seed,
    /// Read the sequences finished so far from SWEEP_DIR/tasks (a sweep still running).
    #[arg(long)]
    pub partial: bool,
    #[command(flatten)]
    pub threads: super::args::Threads,
    #[command(flatten)]
    pub out: super::args::OutBeside,
    /// Redraw the three figures from the records alone, without analysing again: the
    /// sweep's sequences.csv and the scaling.json an earlier `analyze` wrote in the output
    /// directory (the same PNGs, byte for byte).
    #[arg(long, conflicts_with_all = ["phases", "partial", "bootstrap", "seed", "threads"])]
    pub replot: bool,
}

/// Runs `attrition analyze`.
pub fn run(a: &AnalyzeArgs) -> Result<()> {
    if a.replot {
        let out = a.out.dir.clone().unwrap_or_else(|| a.sweep.clone());
        let png = ScalingPngs::in_dir(&out);
        let _lock = OutLock::acquire(&out)?;
        draw_recorded(&a.sweep, &out.join("scaling.json"), &png)?;
        println!(
            "redrew {} from {}",
            out.display(),
            out.join("scaling.json").display()
        );
        return Ok(());
    }
    let r = AnalyzeRun {
        sweep: a.sweep.clone(),
        phases: a.phases.clone(),
        partial: a.partial,
        threads: a.threads.n,
        out: a.out.dir.clone(),
    };
    let p = AnalyzeParams {
        bootstrap: a.bootstrap,
        seed: a.seed.n,
    };
    let record = analyze::run(&r, &p, &mut |w| eprintln!("{w}"))?;
    print!("{}", record.report(&r.out.unwrap_or(r.sweep)));
    Ok(())
}
