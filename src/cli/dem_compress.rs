//! `attrition dem compress`: the virtual uniaxial compression test of the DEM solid
//! (calibration against Table 1: E = 7.4 ± 0.5 GPa, ν = 0.2, strength 110 MPa).
//!
//! The flags and their mapping to [`CompressStudy`]; the runner, its record and its figure are
//! [`attrition::studies::compress`]'s (what it writes: its doc).

use super::args::DemParamsSource;
use anyhow::Result;
use attrition::dem::calibration::compress::CompressParams;
use attrition::studies::compress::{self, CompressSource, CompressStudy};
use clap::Args;
use std::path::PathBuf;

/// Options of `attrition dem compress`.
///
/// The sample is, in order: --sample FILE, --lattice NX,NY,NZ, else a random packing of
/// --particles spheres (`dem pack` defaults, seed --seed) of shape --sample-shape.
#[derive(Debug, Args)]
#[command(mut_arg("seed", |a| a.help("Seed of the packing (or of the lattice jitter and radii)")), mut_arg("out", |a| super::args::out_arg(a, "out/dem_compress", "Output directory (created if missing; locked against a second run while this one writes it, by DIR/.attrition.lock)")))]
pub struct CompressArgs {
    #[command(flatten)]
    pub out: super::args::Out,
    #[command(flatten)]
    pub dem: DemParamsSource,
    /// A sample file written by `attrition dem pack` (loaded along z as it lies).
    #[arg(long, conflicts_with_all = ["lattice", "particles", "sample_shape"])]
    pub sample: Option<PathBuf>,
    /// Jittered simple-cubic lattice sample instead of a random packing: particles along
    /// x,y,z (loaded along z), e.g. 10,10,20.
    #[arg(long, value_delimiter = ',', conflicts_with_all = ["particles", "sample_shape"])]
    pub lattice: Option<Vec<usize>>,
    /// Spheres of the random packing made on the fly (4 to 10,000,000).
    #[arg(long, default_value_t = 2000, allow_hyphen_values = true)]
    pub particles: i64,
    /// Shape of the packed sample: tall (box 1:1:2, height = 2 x width: the calibration
    /// sample, as rock specimens) or impact (the 1.4:1.2:1.0 impact body loaded along its
    /// short side, height/width 0.77: the glued platens then hold the lateral expansion back,
    /// ν comes out lower and E, strength higher).
    #[arg(long, default_value = "tall", value_name = "SHAPE")]
    pub sample_shape: String,
    #[command(flatten)]
    pub seed: super::args::Seed,
    /// Axial strain rate ε̇ [1/s]; the top platen moves at ε̇H after a 20 µs ramp. The default
    /// 20 is quasi-static: a 2,000-particle tall sample (H ≈ 9 mm, wave transit H/c ≈ 5 µs)
    /// reaches its peak (≈ 1.5 % strain) in ≈ 0.75 ms, ≈ 150 transits; 40 s⁻¹ changes E by
    /// < 1e-4 and the strength by < 1 % (validation/dem/RESULTS.md §7.2).
    #[arg(long, default_value_t = CompressParams::default().strain_rate, allow_hyphen_values = true)]
    pub strain_rate: f64,
    /// Axial strain at which the test stops if the sample has not failed.
    #[arg(long, default_value_t = CompressParams::default().max_strain, allow_hyphen_values = true)]
    pub max_strain: f64,
    /// Axial beam damping ratio during the test (dimensionless, fraction of critical; it
    /// replaces beam.damping_ratio; E, ν and strength do not depend on it).
    #[arg(long, default_value_t = CompressParams::default().beam_damping, allow_hyphen_values = true)]
    pub beam_damping: f64,
    #[command(flatten)]
    pub threads: super::args::Threads,
}

/// Runs `attrition dem compress`.
pub fn run(args: &CompressArgs) -> Result<()> {
    let dem = args.dem.dem_params()?;
    let params = CompressParams {
        strain_rate: args.strain_rate,
        max_strain: args.max_strain,
        beam_damping: args.beam_damping,
        ..CompressParams::default()
    };
    let source = if let Some(p) = &args.sample {
        CompressSource::File(p.clone())
    } else if let Some(l) = &args.lattice {
        CompressSource::Lattice(l.clone())
    } else {
        CompressSource::Packed {
            shape: args.sample_shape.clone(),
            particles: args.particles,
        }
    };
    let study = CompressStudy {
        dem,
        params,
        source,
        seed: args.seed.n,
        threads: args.threads.n,
        out: args.out.dir.clone(),
    };
    let record = compress::run(&study).map_err(super::study_error::<CompressArgs>)?;
    println!("{}", record.report(&args.out.dir));
    Ok(())
}
