//! `attrition compare`: the curvature flows and the DEM sequences side by side on the relative
//! abraded mass `μ`. The comparison is the library's ([`attrition::compare::study`], docs/shape.md,
//! docs/analysis.md §4, docs/contracts.md) and so is its runner ([`attrition::studies::compare`]:
//! a flow that is not given runs on its default scene into `OUT/csf` or `OUT/gcf`, seconds);
//! this file maps the flags to a [`CompareParams`] and prints the report.
//!
//! Writes into `--out`: `compare.csv`, `compare_summary.json`, `compare.png`, `params.toml`;
//! with `--fit` also `fit.json` and `compare_fit.png` (see [`attrition::compare::study`]).

use anyhow::Result;
use attrition::compare::{list_text, parse_levels, parse_powers, CompareParams};
use clap::Args;
use std::path::PathBuf;

/// Options of `attrition compare` (the defaults are [`CompareParams::default`]'s).
#[derive(Debug, Args)]
#[command(mut_arg("seed", |a| a.help("Seed of the bootstrap")), mut_arg("out", |a| super::args::out_arg(a, "out/compare", "Output directory")))]
pub struct CompareArgs {
    /// A `csf` run directory (csf.csv); without it the default CSF scene runs into OUT/csf.
    #[arg(long)]
    pub csf: Option<PathBuf>,
    /// A `gcf` run directory (gcf.csv); without it the default GCF scene runs into OUT/gcf.
    #[arg(long)]
    pub gcf: Option<PathBuf>,
    /// A `dem sweep` directory (sequences.csv).
    #[arg(long)]
    pub dem: PathBuf,
    /// Read the sequences finished so far from DEM/tasks (a sweep still running); a speed with
    /// fewer than two finished sequences is left out (no bootstrap error) and named.
    #[arg(long)]
    pub partial: bool,
    /// Step d of the common μ grid 0, d, 2d, …, in [1e-4, 0.1] (at most 10,001 grid points:
    /// finer than any model resolves).
    #[arg(long, allow_hyphen_values = true, default_value_t = CompareParams::default().grid_step)]
    pub grid_step: f64,
    /// Upper end of the window 0 ≤ μ ≤ hi of the bilinear fit of b/a(μ) (μ* (B)), in (0.1, 1);
    /// its error includes the change of the break when the end moves by ± 0.1.
    #[arg(long, allow_hyphen_values = true, default_value_t = CompareParams::default().window)]
    pub window: f64,
    /// μ* (A) at levels: the μ where S/S0 first falls to each of these levels (comma-separated,
    /// each in [0, 1)), for every model; 0 is the old μ* (A), `mu_star.<model>.intact`.
    /// Written as `mu_star.<model>.intact_levels."<level>"`.
    #[arg(long, default_value_t = list_text(&CompareParams::default().intact_levels), allow_hyphen_values = true)]
    pub intact_levels: String,
    /// μ* (B) by the onset: the μ where b/a first exceeds its value at μ = 0 by this much
    /// (absolute, in (0, 0.5)), for every model (the DEM's on its mean curve). The default
    /// 0.01 is about 1 % of the initial b/a (0.857): far above the scatter of the DEM's pooled
    /// b/a before it rises (a standard error below 1e-4 per grid point on the 2,000-particle
    /// sweep of validation/dem/sequences), small against the rise that follows.
    /// Written as `mu_star.<model>.onset`.
    #[arg(long, default_value_t = CompareParams::default().onset_threshold, allow_hyphen_values = true)]
    pub onset_threshold: f64,
    /// Fit the power P of the flow V = K^P (polytope scheme) to the DEM's pooled c/a, b/a, R
    /// and S/S0 on μ, weighted by their standard errors (plus --fit-floor in quadrature), with a
    /// bootstrap error over sequences: writes fit.json and compare_fit.png. Runs the flow at
    /// every --fit-powers (a few seconds each).
    #[arg(long)]
    pub fit: bool,
    /// The powers P at which the flow runs for --fit (comma-separated, increasing, each in
    /// [0.1, 5], at least two); between them the descriptors are interpolated linearly in P.
    #[arg(long, requires = "fit", default_value_t = list_text(&CompareParams::default().fit_powers), allow_hyphen_values = true)]
    pub fit_powers: String,
    /// The error floor of --fit, added in quadrature to every DEM standard error (absolute, in
    /// [0, 0.1]): the flows' resolution and the DEM's particle granularity, which the
    /// standard errors do not hold.
    #[arg(long, requires = "fit", default_value_t = CompareParams::default().fit_floor, allow_hyphen_values = true)]
    pub fit_floor: f64,
    /// Base normals of the --fit flow runs (the polytope's --normals; with the default caps
    /// 250 gives about 1,900 normals), in [26, 1000000].
    #[arg(long, requires = "fit", allow_hyphen_values = true, default_value_t = CompareParams::default().fit_normals)]
    pub fit_normals: usize,
    /// Bootstrap resamplings of the DEM sequences, >= 2.
    #[arg(long, allow_hyphen_values = true, default_value_t = CompareParams::default().bootstrap)]
    pub bootstrap: usize,
    #[command(flatten)]
    pub seed: super::args::Seed,
    #[command(flatten)]
    pub out: super::args::Out,
}

impl CompareArgs {
    /// The flags as library parameters; the lists parsed (an error names the flag).
    pub fn params(&self) -> Result<CompareParams> {
        let mut p = CompareParams {
            csf: self.csf.clone(),
            gcf: self.gcf.clone(),
            dem: self.dem.clone(),
            partial: self.partial,
            grid_step: self.grid_step,
            window: self.window,
            onset_threshold: self.onset_threshold,
            fit: self.fit,
            fit_floor: self.fit_floor,
            fit_normals: self.fit_normals,
            bootstrap: self.bootstrap,
            seed: self.seed.n,
            ..CompareParams::default()
        };
        p.intact_levels = parse_levels(&self.intact_levels)?;
        // The powers are read only for --fit (as before: a bad list without --fit is ignored).
        if self.fit {
            p.fit_powers = parse_powers(&self.fit_powers)?;
        }
        Ok(p)
    }
}

/// Runs `attrition compare`.
pub fn run(a: &CompareArgs) -> Result<()> {
    let p = a.params()?;
    let record = attrition::studies::compare::run(&p, &a.out.dir)?;
    print!("{}", record.report(&a.out.dir));
    Ok(())
}
