//! `attrition dem onset`: the onset of damage across body sizes (issue 22, item 1). The study is
//! the library record [`attrition::studies::onset`] (`DIR/onset_summary.json`); this command
//! maps its flags to [`OnsetParams`] and prints the summary.

use anyhow::{Context, Result};
use attrition::analysis::onset::READINGS;
use attrition::studies::onset::{self, OnsetParams};
use clap::Args;
use std::path::PathBuf;

/// Options of `attrition dem onset`.
#[derive(Debug, Args)]
#[command(mut_arg("out", |a| super::args::out_arg(a, "out/dem_onset", "Output directory (created if missing): DIR/onset_summary.json")))]
pub struct OnsetArgs {
    /// Phase-diagram directories of one model variant at different body sizes (written by
    /// `dem phases`, each with phases.csv and phases_summary.json), comma separated.
    #[arg(long, value_delimiter = ',', required = true, num_args = 1..)]
    pub runs: Vec<PathBuf>,
    /// The name of the model variant (recorded; e.g. the parameter file's stem).
    #[arg(long, default_value = "default")]
    pub variant: String,
    /// The reading of v_a taken as the paper's: first_beam, first_particle, loss_0.1pct,
    /// loss_0.3pct, loss_1pct. The default, a mean loss of 0.3 % per impact, is the visible
    /// loss on the paper's linear m_1st axis, where one lost particle (8e-5 of a
    /// 12,000-particle body) does not show (validation/dem/onset/RESULTS.md §3, §7).
    #[arg(long, default_value = "loss_0.3pct")]
    pub paper_reading: String,
    /// A sequence sweep directory (`dem sweep`) of the same variant: its mean m_r after 50,
    /// 100, 150, 200 impacts per speed is added to the summary. (The old name --sequences
    /// still works; `--sequences` is a count in every other command.)
    #[arg(long, visible_alias = "sequences", value_name = "SWEEP_DIR")]
    pub sweep: Option<PathBuf>,
    #[command(flatten)]
    pub out: super::args::Out,
}

/// Runs `attrition dem onset`.
pub fn run(a: &OnsetArgs) -> Result<()> {
    let summary = onset::run(
        &OnsetParams {
            runs: a.runs.clone(),
            variant: a.variant.clone(),
            paper_reading: a.paper_reading.clone(),
            sweep: a.sweep.clone(),
        },
        &mut |w| eprintln!("{w}"),
    )?;
    std::fs::create_dir_all(&a.out.dir).with_context(|| {
        format!(
            "invalid --out = {}: cannot create the directory",
            a.out.dir.display()
        )
    })?;
    summary.write(&a.out.dir)?;
    println!(
        "{}: kappa (first beam) = {}",
        a.variant,
        summary
            .kappa
            .map(|k| format!("{:.3} ± {:.3}", k.value, k.err))
            .unwrap_or_else(|| "undetermined".into())
    );
    for s in &summary.sizes {
        let r: Vec<String> = READINGS
            .iter()
            .map(|&n| match s.readings.get(n) {
                Some(r) => format!("{n} {:.3}±{:.3}", r.over_vf.value, r.over_vf.err),
                None => format!("{n} -"),
            })
            .collect();
        println!(
            "  N = {}: v_f = {:.1} m/s; v/v_f: {}",
            s.particles,
            s.v_f.value,
            r.join(", ")
        );
    }
    for r in &summary.sequence_screen {
        let m: Vec<String> = r.m_r.iter().map(|(k, v)| format!("{k}: {v:.3}")).collect();
        println!("  screen v0 = {} m/s: m_r {}", r.v0, m.join(", "));
    }
    println!("wrote {}", a.out.dir.join("onset_summary.json").display());
    Ok(())
}
