//! Raw flags → validated run plans → models → files. The only place that knows about files,
//! flags and exit codes; the library below it only returns series.

mod analyze;
mod args;
mod compare;
mod csf;
mod dem;
mod dem_compress;
mod dem_impact;
mod dem_onset;
mod dem_phases;
mod dem_pool;
mod dem_sequence;
mod dem_sweep;
mod figures;
mod gcf;
mod run;

use anyhow::Result;
use attrition::error::InputError;
use clap::{Args, Parser, Subcommand};

pub use args::configure_threads;

/// attrition — curvature flows and bonded-particle DEM side by side, aligned on the relative
/// abraded mass μ = 1 − m_r.
///
/// Mean field: the curve-shortening flow V = κ on polygons (csf) and the Gauss curvature flow
/// V = K on cuboids (gcf). All flows are dimensionless: lengths in units of the body, time in
/// the matching unit (the speed constant drops out against μ). Every run writes its CSV, a
/// summary JSON, a PNG and the fully resolved parameters (params.toml) into --out.
#[derive(Debug, Parser)]
#[command(name = "attrition", version, about, long_about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The main job on the embedded default scenes, side by side on μ: the curve-shortening
    /// flow of the 1.4 × 1.2 rectangle into DIR/csf, the Gauss curvature flow of the
    /// 1.4 × 1.2 × 1.0 cuboid into DIR/gcf, a DEM study of impact sequences on a 2,000-particle
    /// body into DIR/dem (about 5 min on two cores; --full: the validation-scale study), their
    /// comparison into DIR/compare, and DIR/summary.md (μ* of every model, both ways).
    Run(run::RunArgs),
    /// Curve-shortening flow V = κ of a polygon (2D); writes csf.csv, csf_summary.json, csf.png,
    /// params.toml.
    Csf(csf::CsfArgs),
    /// Gauss curvature flow V = K of a cuboid (3D); writes gcf.csv, gcf_summary.json, gcf.png,
    /// params.toml.
    Gcf(gcf::GcfArgs),
    /// Bonded-particle DEM: `dem pack` makes a sample (spheres + beams), `dem check` reads one,
    /// `dem compress` runs the calibration test.
    Dem(dem::DemArgs),
    /// The scaling laws of a `dem sweep` of impact sequences: asymptotic residual mass
    /// m_r^a(v0), v_c and β (m_r^a = A (v_c − v0)^β), the collapse exponents α (mass, N v0^α)
    /// and γ (c/a, b/a), saturated axis ratios, with bootstrap errors; writes scaling.json,
    /// mass_curves.csv, scaling_mass.png, scaling_asymptote.png, scaling_shape.png.
    Analyze(analyze::AnalyzeArgs),
    /// The flows and the DEM sequences side by side on μ: c/a, b/a, R, S/S0 of every model on
    /// one μ grid (the DEM per speed and pooled over the abrasion phase, mean ± standard
    /// error), μ* of every model by both definitions (S/S0 = 0; the bilinear break of b/a)
    /// with errors; writes compare.csv, compare_summary.json, compare.png, params.toml.
    Compare(compare::CompareArgs),
    /// Redraws every PNG under figures/ from the CSV and JSON committed in validation/,
    /// without simulating (seconds); --list names each figure's data and the study that
    /// wrote them, --gallery writes figures/GALLERY.md.
    Figures(figures::FiguresArgs),
}

/// The message of an error and of its causes, each said once: "outer: cause: root cause".
///
/// `anyhow`'s `{:#}` joins every error of the chain, but many error types already end their
/// own message with their cause's (a `thiserror` variant `"cannot write {path}: {source}"`
/// whose `source` is also its `#[source]`, as `std::io::Error` in `OutputError::Io`, or
/// `SweepError::Task`), so the cause came out twice ("File exists (os error 17): File exists
/// (os error 17)", a whole impact error repeated). A cause whose text the message so far
/// already holds is left out.
pub fn error_chain(e: &anyhow::Error) -> String {
    let mut msg = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if text.is_empty() || msg.contains(&text) {
            continue;
        }
        if !msg.is_empty() {
            msg.push_str(": ");
        }
        msg.push_str(&text);
    }
    msg
}

/// The one field-to-flag mapping: names a library field as the flag a user of command `A`
/// types, so that a message says what can be changed. The last dotted segment, with `_` as `-`
/// (`compress.beam_damping` → `--beam-damping`, `mu_max` → `--mu-max`, `v0` → `--v0`), becomes
/// the flag when `A` has a flag of that long name (read from `A`'s clap definition, so there is
/// no second list); a trailing qualifier is kept (`rect a` → `--rect a`). A field `A` has no flag
/// for (a parameter-file setting such as `beam.damping_ratio`), or one already named as a flag,
/// keeps its name.
pub fn flag_error<A: Args>(e: InputError) -> anyhow::Error {
    anyhow::anyhow!(InputError {
        field: flag_name::<A>(&e.field),
        ..e
    })
}

/// A study's error for the user of command `A`: a parameter out of range named as `A`'s flag
/// ([`flag_error`]), every other error as it is.
pub fn study_error<A: Args>(e: attrition::studies::error::StudyError) -> anyhow::Error {
    match e {
        attrition::studies::error::StudyError::Input(i) => flag_error::<A>(i),
        other => anyhow::anyhow!(other),
    }
}

/// The flag of command `A` for library field `field` (see [`flag_error`]), else `field`.
fn flag_name<A: Args>(field: &str) -> String {
    if field.starts_with("--") {
        return field.to_string();
    }
    let (head, tail) = field.split_at(field.find(' ').unwrap_or(field.len()));
    let long = head.rsplit('.').next().unwrap_or(head).replace('_', "-");
    let cmd = A::augment_args(clap::Command::new("attrition"));
    if cmd
        .get_arguments()
        .any(|a| a.get_long() == Some(long.as_str()))
    {
        format!("--{long}{tail}")
    } else {
        field.to_string()
    }
}

/// Parses the command line and runs the chosen subcommand.
pub fn run() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(a) => run::run(&a),
        Command::Csf(a) => csf::run(&a),
        Command::Gcf(a) => gcf::run(&a),
        Command::Dem(a) => dem::run(&a),
        Command::Analyze(a) => analyze::run(&a),
        Command::Compare(a) => compare::run(&a),
        Command::Figures(a) => figures::run(&a),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, thiserror::Error)]
    #[error("cannot write x: {source}")]
    struct Outer {
        source: std::io::Error,
    }

    #[test]
    fn each_cause_is_said_once() {
        let io = std::io::Error::new(std::io::ErrorKind::AlreadyExists, "File exists");
        let e = anyhow::Error::new(Outer { source: io }).context("in run");
        assert_eq!(error_chain(&e), "in run: cannot write x: File exists");
        let plain = anyhow::anyhow!("root").context("middle").context("top");
        assert_eq!(error_chain(&plain), "top: middle: root");
    }

    #[test]
    fn library_fields_are_named_by_the_flags_of_the_command() {
        let name = flag_name::<dem_compress::CompressArgs>;
        assert_eq!(name("compress.beam_damping"), "--beam-damping");
        assert_eq!(name("compress.strain_rate"), "--strain-rate");
        // No flag of that name: the parameter-file name stays.
        assert_eq!(name("beam.damping_ratio"), "beam.damping_ratio");
        assert_eq!(flag_name::<dem_impact::ImpactArgs>("v0"), "--v0");
        assert_eq!(flag_name::<gcf::GcfArgs>("mesh_cfl"), "--mesh-cfl");
        assert_eq!(flag_name::<gcf::GcfArgs>("cuboid[0] (A)"), "cuboid[0] (A)");
        assert_eq!(flag_name::<csf::CsfArgs>("rect a"), "--rect a");
        assert_eq!(flag_name::<csf::CsfArgs>("--v0-min"), "--v0-min");
        let e = flag_error::<csf::CsfArgs>(InputError::new("mu_max", 2, "must be in (0, 1)"));
        assert_eq!(e.to_string(), "invalid --mu-max = 2: must be in (0, 1)");
    }

    /// The defaults a default scene runs with are the flags' defaults (one source).
    #[test]
    fn default_args_are_the_flags_defaults() {
        #[derive(Debug, Parser)]
        struct G {
            #[command(flatten)]
            a: gcf::GcfArgs,
        }
        #[derive(Debug, Parser)]
        struct C {
            #[command(flatten)]
            a: csf::CsfArgs,
        }
        let g = G::try_parse_from(["gcf"]).unwrap().a;
        assert_eq!(format!("{g:?}"), format!("{:?}", gcf::GcfArgs::default()));
        let c = C::try_parse_from(["csf"]).unwrap().a;
        assert_eq!(format!("{c:?}"), format!("{:?}", csf::CsfArgs::default()));
    }

    #[test]
    fn seeds_are_parsed_and_negative_ones_named() {
        assert_eq!(args::parse_seed("7"), Ok(7));
        assert_eq!(args::parse_seed(&u64::MAX.to_string()), Ok(u64::MAX));
        assert!(args::parse_seed("-1")
            .unwrap_err()
            .contains("never negative"));
        assert!(args::parse_seed("1.5")
            .unwrap_err()
            .contains("integer from 0"));
    }

    #[test]
    fn thread_counts_above_the_bound_are_refused() {
        assert!(attrition::studies::threads::check_threads(
            "--threads",
            attrition::studies::threads::max_threads()
        )
        .is_ok());
        let e = attrition::studies::threads::check_threads("--threads", 100_000).unwrap_err();
        assert_eq!(e.field, "--threads");
        assert!(
            e.allowed
                .contains(&attrition::studies::threads::max_threads().to_string()),
            "{e}"
        );
    }
}
