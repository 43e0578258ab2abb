//! The flags several commands share, declared once: where the body comes from
//! ([`SampleSource`]: `--sample` or `--particles` with `--pack-seed`, and the DEM parameters
//! [`DemParamsSource`]: `--preset`, `--params`; the library's [`SampleSpec`]), every `--threads` ([`Threads`]; its rule
//! is the library's, [`attrition::studies::threads`]: [`configure_threads`]), every `--seed`
//! ([`Seed`], parsed by [`parse_seed`]) and every `--out` ([`Out`], or [`OutBeside`] where the
//! default is another argument's directory).
//!
//! A command states what its `--seed` seeds and where its `--out` defaults, on the struct that
//! flattens the flag: `#[command(mut_arg("seed", |a| a.help("…")))]` (clap applies a struct's
//! `command` attributes after its arguments, flattened ones included).

use anyhow::Result;
use attrition::dem::params::DemParams;
use attrition::studies::source::SampleSpec;
pub use attrition::studies::threads::configure_threads;
use clap::Args;
use std::path::PathBuf;

/// `--threads`, one flag for every command that runs in parallel (its rule:
/// [`attrition::studies::threads`]).
#[derive(Debug, Args, Clone, Copy)]
pub struct Threads {
    /// Worker threads (0 = one per core, or RAYON_NUM_THREADS), at most 4 x the cores. Results
    /// do not depend on it.
    #[arg(
        id = "threads",
        long = "threads",
        value_name = "THREADS",
        allow_hyphen_values = true,
        default_value_t = 0
    )]
    pub n: usize,
}

/// `--seed`, one flag for every command that draws random numbers: an integer from 0 to
/// 2^64 − 1, default [`attrition::DEFAULT_SEED`]. Its help (what it seeds) is the command's,
/// by `mut_arg("seed", …)`.
#[derive(Debug, Args, Clone, Copy)]
pub struct Seed {
    /// Seed (ChaCha8).
    #[arg(
        id = "seed",
        long = "seed",
        value_name = "SEED",
        allow_hyphen_values = true,
        default_value_t = attrition::DEFAULT_SEED,
        value_parser = parse_seed
    )]
    pub n: u64,
}

/// `--out DIR`, the output directory of every command that writes one. Its default and help
/// are the command's, by `mut_arg("out", |a| out_arg(a, "out/…", "…"))`.
#[derive(Debug, Args, Clone)]
pub struct Out {
    /// Output directory (created if missing).
    #[arg(id = "out", long = "out", value_name = "OUT")]
    pub dir: PathBuf,
}

/// The `--out` of a command: its default directory and its help (`mut_arg("out", |a|
/// out_arg(a, "out/…", "…"))`).
pub fn out_arg(a: clap::Arg, default: &'static str, help: &'static str) -> clap::Arg {
    a.required(false).default_value(default).help(help)
}

/// `--out DIR` where its default is another argument's directory (the sweep's for `analyze`,
/// the repository's `figures/` for `figures`); the help says which.
#[derive(Debug, Args, Clone)]
pub struct OutBeside {
    /// Output directory.
    #[arg(id = "out", long = "out", value_name = "OUT")]
    pub dir: Option<PathBuf>,
}

/// Value parser of [`Seed`] and of `--pack-seed`: an integer from 0 to 2^64 − 1. Both take it
/// with `allow_hyphen_values = true`, so that `--seed -1` reaches it and is refused by name
/// instead of clap's "unexpected argument '-1'".
pub fn parse_seed(text: &str) -> Result<u64, String> {
    text.trim().parse::<u64>().map_err(|_| {
        let negative = text.trim().parse::<i128>().is_ok_and(|v| v < 0);
        format!(
            "must be an integer from 0 to {}{}",
            u64::MAX,
            if negative {
                " (a seed is never negative)"
            } else {
                ""
            }
        )
    })
}

/// Where the body comes from (shared by `dem impact` and `dem phases`).
#[derive(Debug, Args, Clone)]
pub struct SampleSource {
    /// A sample file written by `attrition dem pack` (sample.json).
    #[arg(long, conflicts_with = "particles")]
    pub sample: Option<PathBuf>,
    /// Pack a sample of N spheres on the fly with the `dem pack` defaults instead of reading
    /// one (4 to 10,000,000).
    #[arg(long, allow_hyphen_values = true)]
    pub particles: Option<i64>,
    /// Seed of the on-the-fly packing (with --particles).
    #[arg(long, default_value_t = attrition::DEFAULT_SEED, allow_hyphen_values = true, value_parser = parse_seed)]
    pub pack_seed: u64,
    #[command(flatten)]
    pub dem: DemParamsSource,
}

/// Where the DEM parameters come from (shared by `dem impact`, `dem phases`, `dem compress`).
#[derive(Debug, Args, Clone)]
pub struct DemParamsSource {
    /// Named starting parameters: paper (the default: Table 1 with calibrated beams,
    /// beam.radius_factor = 0.62, beam.modulus = 10.8e9, which reproduce Table 1's E, ν,
    /// strength in the compression test; the paper does not give the beam section) or
    /// table1-beams (beam section = particle section, E^b = 6 GPa: twice as stiff and strong).
    /// Both run today's model: the offset breaking rule (a shortened beam breaks by bending only
    /// when Θ/Θ_th + ε/ε_th >= 1: compression offsets bending) and the healed residue. Other
    /// rules are [beam] compressed_bending = "breaks" | "never" | "threshold" (breaks: the model
    /// before issue 22) and compression_breaks = true (the literal signed rule) in a --params
    /// file. Earlier names: calibrated = paper, table1 = table1-beams.
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// DEM parameters (TOML with tables material, beam, contact, wall, time, sequence; SI
    /// units). The file overrides exactly the fields it names on top of the preset (--preset,
    /// else its own top-level preset = "…", else paper); naming two different presets is
    /// refused.
    /// DIR/params.toml records the resolved values and the preset name.
    #[arg(long)]
    pub params: Option<PathBuf>,
}

impl DemParamsSource {
    /// The resolved DEM parameters (preset + file), validated; cheap, before any output.
    pub fn dem_params(&self) -> Result<DemParams> {
        Ok(SampleSpec {
            preset: self.preset.clone(),
            params: self.params.clone(),
            ..SampleSpec::default()
        }
        .dem_params()?)
    }
}

impl SampleSource {
    /// The flags as the library's [`SampleSpec`].
    pub fn spec(&self) -> SampleSpec {
        SampleSpec {
            sample: self.sample.clone(),
            particles: self.particles,
            pack_seed: self.pack_seed,
            preset: self.dem.preset.clone(),
            params: self.dem.params.clone(),
        }
    }
}
