//! `attrition dem compress`: the virtual uniaxial compression test of the DEM solid
//! (calibration against Table 1: E = 7.4 ± 0.5 GPa, ν = 0.2, strength 110 MPa).
//!
//! Writes `DIR/compress.csv` (`time_s,strain,stress_pa,lateral_strain,broken_beams`),
//! `DIR/compress_summary.json` (E, ν, strength, beside Table 1's values; the preset; the
//! sample's height/width), `DIR/compress.png` (stress–strain and lateral–axial strain) and
//! `DIR/params.toml` (the resolved parameters, the preset name included). Everything is
//! validated before anything is written.

use super::args::DemParamsSource;
use anyhow::{bail, Context, Result};
use attrition::dem::calibration::compress::{
    compress, compression_sample, CompressParams, SampleShape,
};
use attrition::dem::dynamics::world::DemError;
use attrition::dem::params::DemParams;
use attrition::dem::solid::lattice::{lattice_sample, LatticeParams};
use attrition::dem::solid::sample::Sample;
use attrition::figures::dem_material::{draw_compress, CompressLabel, CurvePoint};
use attrition::io::{write_csv, write_json, write_toml, OutLock};
use clap::Args;
use serde::Serialize;
use std::path::PathBuf;

/// Options of `attrition dem compress`.
///
/// The sample is, in order: --sample FILE, --lattice NX,NY,NZ, else a random packing of
/// --particles spheres (`dem pack` defaults, seed --seed) of shape --sample-shape.
#[derive(Debug, Args)]
pub struct CompressArgs {
    /// Output directory (created if missing; locked against a second run while this one
    /// writes it, by DIR/.attrition.lock).
    #[arg(long, default_value = "out/dem_compress")]
    pub out: PathBuf,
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
    /// Seed of the packing (or of the lattice jitter and radii).
    #[arg(long, default_value_t = attrition::DEFAULT_SEED, allow_hyphen_values = true, value_parser = super::parse_seed)]
    pub seed: u64,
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

#[derive(Serialize)]
struct Resolved<'a> {
    seed: u64,
    sample: String,
    compress: &'a CompressParams,
    dem: &'a DemParams,
}

#[derive(Serialize)]
struct Summary {
    youngs_modulus_gpa: f64,
    paper_youngs_modulus_gpa: f64,
    paper_youngs_modulus_err_gpa: f64,
    youngs_modulus_in_paper_band: bool,
    poisson_ratio: f64,
    paper_poisson_ratio: f64,
    strength_mpa: f64,
    paper_strength_mpa: f64,
    strain_at_peak: f64,
    /// Whether the stress still rose at the test's largest strain (`max_strain`): the sample
    /// did not fail, and `strength_mpa` is only a lower bound.
    strength_is_lower_bound: bool,
    strain_rate: f64,
    dt: f64,
    dt_critical: f64,
    steps: u64,
    particles: usize,
    beams: usize,
    beams_per_particle: f64,
    height_m: f64,
    area_m2: f64,
    height_over_width: f64,
    preset: String,
    sample: String,
}

/// The sample to compress, validated flags first (nothing is packed before every flag is
/// checked).
enum Source {
    File(PathBuf),
    Lattice([usize; 3]),
    Packed(SampleShape, usize),
}

fn source(args: &CompressArgs) -> Result<Source> {
    if let Some(p) = &args.sample {
        return Ok(Source::File(p.clone()));
    }
    if let Some(l) = &args.lattice {
        if l.len() != 3 || l.iter().any(|&n| n < 3) {
            bail!("invalid --lattice = {l:?}: need three counts NX,NY,NZ, each >= 3");
        }
        return Ok(Source::Lattice([l[0], l[1], l[2]]));
    }
    let shape = SampleShape::from_name("--sample-shape", &args.sample_shape)?;
    let particles = attrition::dem::solid::pack::check_particles(args.particles)?;
    shape.pack_params(particles, args.seed).validate()?;
    Ok(Source::Packed(shape, particles))
}

/// Runs `attrition dem compress`.
pub fn run(args: &CompressArgs) -> Result<()> {
    let dem = args.dem.dem_params()?;
    let cp = CompressParams {
        strain_rate: args.strain_rate,
        max_strain: args.max_strain,
        beam_damping: args.beam_damping,
        ..CompressParams::default()
    };
    cp.validate().map_err(super::flag_error::<CompressArgs>)?;
    let src = source(args)?;
    super::configure_threads(args.threads.n)?;
    super::refuse_other_study(&args.out, "dem compress")?;
    let _lock = OutLock::acquire(&args.out)?;
    let (sample, kind): (Sample, String) = match src {
        Source::File(p) => (Sample::read(&p)?, format!("file {}", p.display())),
        Source::Lattice(l) => (
            lattice_sample(&LatticeParams::new(l[0], l[1], l[2], args.seed)),
            format!("jittered simple-cubic lattice {}x{}x{}", l[0], l[1], l[2]),
        ),
        Source::Packed(shape, n) => {
            let s = shape.sides();
            (
                compression_sample(shape, n, args.seed).context("cannot pack the sample")?,
                format!(
                    "packed on the fly: {n} particles, {} box {}:{}:{} (x:y:z), dem pack defaults, seed {}",
                    shape.name(),
                    s[0],
                    s[1],
                    s[2],
                    args.seed
                ),
            )
        }
    };
    let r = compress(&sample, &dem, &cp).map_err(|e| match e {
        DemError::Input(i) => super::flag_error::<CompressArgs>(i),
        e => e.into(),
    })?;
    let summary = Summary {
        youngs_modulus_gpa: r.youngs_modulus / 1e9,
        paper_youngs_modulus_gpa: attrition::paper::table1::YOUNGS_MODULUS / 1e9,
        paper_youngs_modulus_err_gpa: attrition::paper::table1::YOUNGS_MODULUS_ERR / 1e9,
        youngs_modulus_in_paper_band: (r.youngs_modulus / 1e9
            - attrition::paper::table1::YOUNGS_MODULUS / 1e9)
            .abs()
            <= attrition::paper::table1::YOUNGS_MODULUS_ERR / 1e9,
        poisson_ratio: r.poisson_ratio,
        paper_poisson_ratio: attrition::paper::table1::POISSON_RATIO,
        strength_mpa: r.strength / 1e6,
        paper_strength_mpa: attrition::paper::table1::STRENGTH / 1e6,
        strain_at_peak: r.strain_at_peak,
        strength_is_lower_bound: r.strain_at_peak >= 0.98 * cp.max_strain,
        strain_rate: cp.strain_rate,
        dt: r.dt,
        dt_critical: r.dt_critical,
        steps: r.steps,
        particles: r.particles,
        beams: r.beams,
        beams_per_particle: r.beams as f64 / r.particles as f64,
        height_m: r.height,
        area_m2: r.area,
        height_over_width: sample.box_sides[2] / (sample.box_sides[0] * sample.box_sides[1]).sqrt(),
        preset: dem.preset.name().into(),
        sample: kind.clone(),
    };
    let out = &args.out;
    write_csv(&out.join("compress.csv"), &r.series)?;
    write_json(&out.join("compress_summary.json"), &summary)?;
    write_toml(
        &out.join("params.toml"),
        &Resolved {
            seed: args.seed,
            sample: kind,
            compress: &cp,
            dem: &dem,
        },
    )?;
    plot(out, &r, &summary, dem.preset)?;
    println!(
        "preset {}: E = {:.3} GPa (paper 7.4 ± 0.5), nu = {:.3} (paper 0.2), strength {} {:.1} MPa (paper 110) \
         at strain {:.4}{}; H/W = {:.2}, {} particles, {} beams, dt = {:.3e} s (critical {:.3e} s), {} steps; wrote {}",
        dem.preset,
        summary.youngs_modulus_gpa,
        summary.poisson_ratio,
        if summary.strength_is_lower_bound { ">" } else { "=" },
        summary.strength_mpa,
        summary.strain_at_peak,
        if summary.strength_is_lower_bound {
            " (no failure within the test's largest strain: a lower bound)"
        } else {
            ""
        },
        summary.height_over_width,
        r.particles,
        r.beams,
        r.dt,
        r.dt_critical,
        r.steps,
        out.display()
    );
    Ok(())
}

/// Draws `DIR/compress.png`: the axial stress and the lateral strain of the middle third
/// against the axial strain, Table 1's lines dashed.
fn plot(
    out: &std::path::Path,
    r: &attrition::dem::calibration::compress::CompressResult,
    summary: &Summary,
    preset: attrition::dem::params::Preset,
) -> Result<()> {
    let curve: Vec<CurvePoint> = r
        .series
        .iter()
        .map(|s| CurvePoint {
            strain: s.strain,
            stress_pa: s.stress_pa,
            lateral_strain: s.lateral_strain,
        })
        .collect();
    let label = CompressLabel {
        preset: Some(preset.to_string()),
        youngs_modulus_gpa: summary.youngs_modulus_gpa,
        strength_mpa: summary.strength_mpa,
        poisson_ratio: summary.poisson_ratio,
        particles: r.particles,
        height_over_width: Some(summary.height_over_width),
    };
    draw_compress(&curve, &label, &out.join("compress.png"))?;
    Ok(())
}
