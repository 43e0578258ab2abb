//! `attrition dem …`: the bonded-particle DEM: `pack` (make a sample), `check`
//! (read a sample file back, validate it and print its summary), `compress` (calibration),
//! `impact` (one impact), `phases` (the single-impact phase diagram), `pool` (phase diagrams
//! of independent packings pooled).

use anyhow::{Context, Result};
use attrition::dem::solid::pack::PackParams;
use attrition::dem::solid::sample::Sample;
use attrition::error::InputError;
use attrition::io::OutLock;
use attrition::studies::pack::{self, PackStudy};
use clap::{Args, Subcommand};
use std::path::PathBuf;

/// Options of `attrition dem`.
#[derive(Debug, Args)]
pub struct DemArgs {
    #[command(subcommand)]
    pub command: DemCommand,
}

/// The `dem` subcommands.
#[derive(Debug, Subcommand)]
pub enum DemCommand {
    /// Pack N spheres in an a0:b0:c0 cuboid at a solid fraction, bond them along the Delaunay
    /// edges, and write DIR/sample.json, DIR/sample_summary.json, DIR/params.toml (and with
    /// --vtk DIR/particles.vtk, DIR/beams.vtk for ParaView).
    Pack(PackArgs),
    /// Read a sample file, check it (format version, lengths, finite values, beam indices)
    /// and print its summary as JSON.
    Check(CheckArgs),
    /// Virtual uniaxial compression test between two glued platens at a quasi-static strain
    /// rate (calibration against Table 1: Young's modulus, Poisson ratio, strength). Sample:
    /// --sample FILE, --lattice NX,NY,NZ, or by default a random packing of --particles
    /// spheres in a tall 1:1:2 box (--sample-shape impact: the squat impact body). Writes
    /// compress.csv, compress_summary.json, compress.png (stress–strain), params.toml.
    Compress(super::dem_compress::CompressArgs),
    /// One impact of the body on the wall z = 0 at --v0 in a random orientation; writes
    /// impact.json (fragments, broken beams, energies, steps) and params.toml.
    Impact(super::dem_impact::ImpactArgs),
    /// Single impacts over a log-spaced v0 grid x orientations and the energy phase diagram
    /// (v_a, v_f); writes phases.csv, phases_summary.json, phases.png.
    Phases(super::dem_phases::PhasesArgs),
    /// Pool the phase diagrams of independent packings (directories written by `dem
    /// phases`): v_f, v_a, v_a/v_f and v(1 %) as means over the packings, with errors that
    /// cover the spread between them; writes DIR/phases_pooled.json.
    Pool(super::dem_pool::PoolArgs),
    /// The onset of damage across body sizes: reads `dem phases` directories of one model
    /// variant at several N, reads v_a every way (first broken beam, first lost particle,
    /// 0.1 %, 0.3 %, 1 % mass loss), fits v_a ~ N^-kappa; writes DIR/onset_summary.json.
    Onset(super::dem_onset::OnsetArgs),
    /// An impact sequence: the body hit again and again at --v0, its largest fragment (in its
    /// undeformed reference configuration, broken beams kept broken) re-oriented at random
    /// and hit again, up to --impacts impacts or until it is a single particle; writes
    /// sequence.csv (m_r, μ, c/a, b/a, R, S/S0 after every impact), timing.csv,
    /// sequence_summary.json, sequence.png, params.toml.
    Sequence(super::dem_sequence::SequenceArgs),
    /// Impact sequences over speeds (--v0 A,B,… or a log range) x --sequences per
    /// speed, in parallel, resumable and shardable; writes sequences.csv (every row of every
    /// sequence), timing.csv, sweep_summary.json, sequences.png, params.toml. `attrition
    /// analyze DIR` fits the scaling laws.
    Sweep(super::dem_sweep::SweepArgs),
}

/// `PackParams::default().sides` as the `--sides` flag reads it.
fn default_sides() -> String {
    let [a, b, c] = PackParams::default().sides;
    format!("{a:?},{b:?},{c:?}")
}

/// Options of `attrition dem pack`.
#[derive(Debug, Args)]
#[command(mut_arg("seed", |a| a.help("Seed of the packing (diameters and initial positions; ChaCha8)")), mut_arg("out", |a| super::args::out_arg(a, "out/dem", "Output directory (created if missing; locked against a second run while this one writes it, by DIR/.attrition.lock)")))]
pub struct PackArgs {
    /// Number of spheres N (4 to 10,000,000).
    #[arg(long, default_value_t = PackParams::default().particles as i64, allow_hyphen_values = true)]
    pub particles: i64,
    #[command(flatten)]
    pub seed: super::args::Seed,
    /// Relative box sides A,B,C along x,y,z with A >= B >= C > 0 (the box is scaled to the
    /// solid fraction).
    #[arg(long, default_value_t = default_sides(), allow_hyphen_values = true)]
    pub sides: String,
    /// Solid fraction Σ V_i / V_box, spheres confined by the walls (0 < φ <= 0.74).
    #[arg(long, default_value_t = PackParams::default().solid_fraction, allow_hyphen_values = true)]
    pub solid_fraction: f64,
    /// Mean sphere diameter <d> [m].
    #[arg(long, default_value_t = PackParams::default().mean_diameter, allow_hyphen_values = true)]
    pub mean_diameter: f64,
    /// Relative spread of the diameters: uniform in <d>(1 ± spread/2), 0 <= spread < 1.
    #[arg(long, default_value_t = PackParams::default().spread, allow_hyphen_values = true)]
    pub spread: f64,
    /// Particle density [kg/m³].
    #[arg(long, default_value_t = PackParams::default().density, allow_hyphen_values = true)]
    pub density: f64,
    /// Delaunay edges longer than this times (r_i + r_j) get no beam (slivers along the surface); >= 1.
    #[arg(long, default_value_t = PackParams::default().beam_cutoff, allow_hyphen_values = true)]
    pub beam_cutoff: f64,
    /// Also bond every non-Delaunay pair whose centres lie within this times (r_i + r_j): a
    /// denser beam network (0 = none, the default; else 1 to --beam-cutoff).
    #[arg(long, default_value_t = PackParams::default().extra_beam_reach, allow_hyphen_values = true)]
    pub extra_beam_reach: f64,
    /// Exponent of the overlap energy in the final relaxation (2 = harmonic, up to 6); larger
    /// evens the overlaps out.
    #[arg(long, default_value_t = PackParams::default().overlap_exponent, allow_hyphen_values = true)]
    pub overlap_exponent: f64,
    #[command(flatten)]
    pub threads: super::args::Threads,
    /// Also write ParaView files (legacy VTK): DIR/particles.vtk and DIR/beams.vtk.
    #[arg(long)]
    pub vtk: bool,
    #[command(flatten)]
    pub out: super::args::Out,
}

/// Options of `attrition dem check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The sample file (written by `dem pack`).
    #[arg(long)]
    pub sample: PathBuf,
    /// Also write the wall profile of the solid fraction and the beam-count distribution to
    /// DIR/sample_profile.csv, DIR/sample_beams.csv and DIR/sample.png.
    #[arg(long, value_name = "DIR")]
    pub figures: Option<PathBuf>,
}

fn parse_sides(text: &str) -> Result<[f64; 3], InputError> {
    let bad = || {
        InputError::new(
            "--sides",
            text,
            "must be three comma-separated numbers A,B,C with A >= B >= C > 0",
        )
    };
    let v: Vec<f64> = text
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    if v.len() != 3 {
        return Err(bad());
    }
    Ok([v[0], v[1], v[2]])
}

impl PackArgs {
    /// Raw flags → validated parameters.
    pub fn params(&self) -> Result<PackParams, InputError> {
        let p = PackParams {
            particles: attrition::dem::solid::pack::check_particles(self.particles)?,
            seed: self.seed.n,
            sides: parse_sides(&self.sides)?,
            solid_fraction: self.solid_fraction,
            mean_diameter: self.mean_diameter,
            spread: self.spread,
            density: self.density,
            beam_cutoff: self.beam_cutoff,
            extra_beam_reach: self.extra_beam_reach,
            overlap_exponent: self.overlap_exponent,
        };
        p.validate()?;
        Ok(p)
    }
}

/// Runs `attrition dem …`.
pub fn run(args: &DemArgs) -> Result<()> {
    match &args.command {
        DemCommand::Pack(a) => run_pack(a),
        DemCommand::Check(a) => run_check(a),
        DemCommand::Compress(a) => super::dem_compress::run(a),
        DemCommand::Impact(a) => super::dem_impact::run(a),
        DemCommand::Phases(a) => super::dem_phases::run(a),
        DemCommand::Pool(a) => super::dem_pool::run_pool(a),
        DemCommand::Onset(a) => super::dem_onset::run(a),
        DemCommand::Sequence(a) => super::dem_sequence::run(a),
        DemCommand::Sweep(a) => super::dem_sweep::run(a),
    }
}

fn run_pack(a: &PackArgs) -> Result<()> {
    let params = a.params()?;
    let record = pack::run(&PackStudy {
        params,
        vtk: a.vtk,
        threads: a.threads.n,
        out: a.out.dir.clone(),
    })?;
    println!("{}", record.report(&a.out.dir));
    Ok(())
}

fn run_check(a: &CheckArgs) -> Result<()> {
    let _lock = a
        .figures
        .as_deref()
        .map(|dir| OutLock::acquire_for("--figures", dir))
        .transpose()?;
    let t0 = std::time::Instant::now();
    let sample = Sample::read(&a.sample)?;
    eprintln!(
        "{}: {} particles, {} beams, read and checked in {:.3} s",
        a.sample.display(),
        sample.len(),
        sample.beams.len(),
        t0.elapsed().as_secs_f64()
    );
    if let Some(dir) = &a.figures {
        write_figures(&sample, dir)?;
    }
    let text = serde_json::to_string_pretty(&sample.summary())?;
    use std::io::Write;
    writeln!(std::io::stdout().lock(), "{text}").context("cannot print the summary")?;
    Ok(())
}

fn write_figures(sample: &Sample, dir: &std::path::Path) -> Result<()> {
    use attrition::dem::solid::measure::solid_fraction_profile;
    use attrition::figures::dem_material::{draw_sample, BeamCountRow, ProfileRow};
    use attrition::io::write_csv;
    use attrition::math::Vec3;
    use attrition::shape::intact::outer_layer;
    let d = sample.mean_diameter();
    let xs: Vec<Vec3> = sample.positions.iter().map(|p| Vec3::from(*p)).collect();
    let prof = solid_fraction_profile(
        &xs,
        &sample.radii,
        sample.box_sides,
        d / 12.0,
        d / 12.0,
        4.0 * d,
    );
    let rows: Vec<ProfileRow> = prof
        .iter()
        .map(|&(s, f, n)| ProfileRow {
            wall_distance_rel: s / d,
            solid_fraction: f,
            grid_points: n,
        })
        .collect();
    let b = sample.box_sides;
    let hi = Vec3::new(b[0], b[1], b[2]);
    let interior: Vec<bool> = outer_layer(&xs, Vec3::zeros(), hi, 2.0 * d)
        .into_iter()
        .map(|o| !o)
        .collect();
    let deg: Vec<usize> = sample
        .beams_per_particle()
        .into_iter()
        .map(|k| k as usize)
        .collect();
    let kmax = deg.iter().copied().max().unwrap_or(0);
    let (mut hin, mut hout) = (vec![0usize; kmax + 1], vec![0usize; kmax + 1]);
    for i in 0..sample.len() {
        if interior[i] {
            hin[deg[i]] += 1;
        }
        if sample.outer[i] {
            hout[deg[i]] += 1;
        }
    }
    let (nin, nout) = (
        hin.iter().sum::<usize>().max(1),
        hout.iter().sum::<usize>().max(1),
    );
    let hist: Vec<BeamCountRow> = (0..=kmax)
        .map(|k| BeamCountRow {
            beams: k,
            interior_fraction: hin[k] as f64 / nin as f64,
            outer_fraction: hout[k] as f64 / nout as f64,
        })
        .collect();
    write_csv(&dir.join("sample_profile.csv"), &rows)?;
    write_csv(&dir.join("sample_beams.csv"), &hist)?;
    draw_sample(
        &rows,
        &hist,
        sample.len(),
        sample.solid_fraction(),
        &dir.join("sample.png"),
    )?;
    Ok(())
}
