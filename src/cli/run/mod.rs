//! `attrition run`: the main job — both mean-field flows and a DEM sequence study on the
//! embedded default scenes, side by side on `μ` (docs/contracts.md).
//!
//! 1. `OUT/csf`: the curve-shortening flow of the 1.4 × 1.2 rectangle (`attrition csf`
//!    defaults); `OUT/gcf`: the Gauss curvature flow of the 1.4 × 1.2 × 1.0 cuboid (`attrition
//!    gcf` defaults) — seconds.
//! 2. `OUT/dem`: a sweep of impact sequences (`attrition dem sweep`) on a body packed on the
//!    fly (`--particles`, pack seed 1, default DEM parameters), at `--v0` × `--sequences`
//!    sequences × `--impacts`, then its scaling laws (`attrition analyze`). Without `--v0` the
//!    speeds are chosen inside the body's own abrasion phase, `v_a < v0 < v_c` ([`abrasion`]):
//!    two speeds log-spaced between the first broken beam `v_a` of its phase diagram (the
//!    committed one of the default body when the recipe matches, else a quick one into
//!    `OUT/phases`) and `v_c = 0.19 v_f` (the plateau reading of the default model's sequences). The
//!    default, 2,000 particles × 3 sequences × 400 impacts, takes about 5 min on two cores.
//!    In the default model's abrasion phase the residue levels off after losing a few per
//!    cent (validation/dem/variants/RESULTS.md), so its `μ*` is not reached and summary.md
//!    says so; `--v0` runs other speeds and summary.md names the phase of each. `--full` runs
//!    the validation-scale study instead (8 speeds 17.4–104.2 m/s, across both phases, × 8
//!    sequences × 400 impacts).
//! 3. `OUT/compare`: `attrition compare` of the three.
//! 4. `OUT/summary.md`: the `μ*` table of every model by both definitions with errors, the
//!    paper's 0.34 beside them, the DEM's scaling numbers and the figure paths.

mod abrasion;
mod summary;

use anyhow::{bail, Context, Result};
use attrition::analysis::scaling::AnalyzeParams;
use attrition::compare::CompareParams;
use attrition::dem::sequence::sweep::{SweepParams, SweepSpeeds};
use attrition::io::{write_atomic, OutLock};
use attrition::studies::analyze::{self, AnalyzeRun};
use attrition::studies::source::SampleSpec;
use attrition::studies::sweep::SweepStudy;
use clap::Args;
use std::path::PathBuf;

/// Options of `attrition run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Output directory (created if missing; locked against a second run while this one
    /// writes it, by DIR/.attrition.lock).
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Particles of the DEM body (packed on the fly, pack seed 1), 4 to 10,000,000. Default
    /// 2000.
    #[arg(long, allow_hyphen_values = true)]
    pub particles: Option<i64>,
    /// Impact speeds of the DEM sequences [m/s], a list A,B,… (each > 0). Default: two
    /// speeds inside the body's abrasion phase v_a < v0 < v_c, from its phase diagram (the
    /// committed one for the default body, else a quick one into OUT/phases).
    #[arg(long)]
    pub v0: Option<String>,
    /// DEM sequences per speed, >= 2 (the scaling laws' errors are a bootstrap over them).
    /// Default 3. (The old name --samples still works.)
    #[arg(long, visible_alias = "samples", allow_hyphen_values = true)]
    pub sequences: Option<i64>,
    /// Impacts per DEM sequence N_max, >= 3. Default 400.
    #[arg(long, allow_hyphen_values = true)]
    pub impacts: Option<i64>,
    /// Run the validation-scale DEM study instead (2,000 particles, 8 speeds 17.4–104.2 m/s
    /// across both phases × 8 sequences × 400 impacts, about 1 h on two cores with the
    /// default model; validation/dem/sequences/n2000_offset_healed); it fixes the DEM study,
    /// so it cannot be combined with --particles, --v0, --sequences or --impacts.
    #[arg(long)]
    pub full: bool,
    #[command(flatten)]
    pub threads: super::args::Threads,
}

/// A sweep parameter's error as `run`'s flag (its sequences per speed are `--samples`).
fn run_flag(e: attrition::error::InputError) -> anyhow::Error {
    let field = if e.field == "--sequences" {
        "--samples".to_string()
    } else {
        e.field.clone()
    };
    anyhow::anyhow!(attrition::error::InputError { field, ..e })
}

/// Runs `attrition run`.
pub fn run(a: &RunArgs) -> Result<()> {
    if a.full {
        for (flag, given) in [
            ("--particles", a.particles.is_some()),
            ("--v0", a.v0.is_some()),
            ("--sequences", a.sequences.is_some()),
            ("--impacts", a.impacts.is_some()),
        ] {
            if given {
                bail!(attrition::error::InputError::new(
                    flag,
                    "given with --full",
                    "--full runs the fixed validation-scale study (2,000 particles, 8 speeds \
                     17.4-104.2 m/s x 8 sequences x 400 impacts); drop --full to size the \
                     study yourself, or drop the flag",
                ));
            }
        }
    }
    let particles = a.particles.unwrap_or(2000);
    let sequences = a.sequences.unwrap_or(3);
    let impacts = a.impacts.unwrap_or(400);
    // The DEM flags are checked before the flows run (minutes of work must not end in a
    // refusal of a flag the user gave at the start). The scaling laws' errors are a bootstrap over each speed's sequences, and the mass
    // curve needs a few impacts (`attrition analyze` refuses less).
    for (flag, v, min, why) in [
        (
            "--sequences",
            sequences,
            2,
            "sequences per speed (the errors are a bootstrap over them)",
        ),
        (
            "--impacts",
            impacts,
            3,
            "impacts per sequence (the mass curve is fitted)",
        ),
    ] {
        if v < min {
            bail!(attrition::error::InputError::new(
                flag,
                v,
                format!("must be >= {min} {why}")
            ));
        }
    }
    let dem = a.out.join("dem");
    let source = SampleSpec {
        particles: Some(if a.full { 2000 } else { particles }),
        pack_seed: attrition::DEFAULT_SEED,
        ..SampleSpec::default()
    };
    let mut sweep = SweepParams {
        // Without --v0 (and without --full) the speeds are chosen below, from the body's
        // phases; the range is then unused.
        speeds: match &a.v0 {
            Some(list) if !a.full => SweepSpeeds::parse_list(list)?,
            _ => SweepSpeeds::LogRange {
                min: 17.37,
                max: 104.2,
                count: 8,
            },
        },
        sequences: if a.full { 8 } else { sequences as usize },
        impacts: if a.full { 400 } else { impacts as usize },
        ..SweepParams::default()
    };
    // --particles, --v0, --samples, --impacts by the sweep's own checks, every bound before
    // any work (issue 34: --impacts 1000001, --samples 1e8 or --v0 1e4 were refused only after
    // the flows and a phase diagram had run). Speeds chosen from the body's phases are
    // checked by the same rules once chosen; here a placeholder stands for them.
    source.check_particles()?;
    if a.v0.is_some() || a.full {
        sweep.validate().map_err(run_flag)?;
    } else {
        SweepParams {
            speeds: SweepSpeeds::List(vec![SweepParams::DEFAULT_RANGE.0]),
            ..sweep.clone()
        }
        .validate()
        .map_err(run_flag)?;
    }
    // Before anything uses rayon (packing the body does): the pool is built once.
    super::configure_threads(a.threads.n)?;
    // Given speeds against the body's own step (a speed too fast for it was refused by the
    // sweep, after the flows and a phase diagram had run).
    if a.v0.is_some() || a.full {
        let (sample, _) = source.load()?;
        let dem = source.dem_params()?;
        let spec = attrition::dem::impact::specimen::Specimen::new(&sample, &dem)?;
        for v in sweep.speed_list()? {
            spec.impact_step(v)
                .map_err(|e| anyhow::anyhow!("invalid --v0: {e}"))?;
        }
    }
    let _lock = OutLock::acquire(&a.out)?;
    let t0 = std::time::Instant::now();
    let phases = abrasion::body_phases(&source, a.threads.n, &a.out)?;
    let chosen = !a.full && a.v0.is_none();
    if chosen {
        let v = abrasion::abrasion_speeds(phases.v_a.value, phases.v_c, 2);
        if v.is_empty() {
            bail!(
                "the body has no abrasion phase by its phase diagram (v_a = {:.2} m/s >= v_c = \
                 {:.2} m/s = {} v_f; {}): give the speeds with --v0",
                phases.v_a.value,
                phases.v_c,
                abrasion::V_C_OVER_V_F,
                phases.source
            );
        }
        sweep.speeds = SweepSpeeds::List(v);
    }
    let speeds = sweep.speed_list()?;
    eprintln!(
        "v_a = {:.2} m/s, v_c = {:.2} m/s ({}); DEM speeds {}",
        phases.v_a.value,
        phases.v_c,
        phases.source,
        speeds
            .iter()
            .map(|v| format!("{v:.2} m/s ({})", phases.phase_of(*v)))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let csf = attrition::studies::csf::run_default(&a.out.join("csf"))?;
    print!("{}", csf.report(&a.out.join("csf")));
    let gcf = attrition::studies::gcf::run_default(&a.out.join("gcf"))?;
    println!("{}", gcf.report(&a.out.join("gcf")));
    eprintln!("DEM sequences into {} …", dem.display());
    let swept = attrition::studies::sweep::run(&SweepStudy {
        source: source.clone(),
        params: sweep.clone(),
        threads: a.threads.n,
        shard: "0/1".into(),
        out: dem.clone(),
    })
    .context("the DEM sweep of `attrition run` failed")?;
    println!("{}", swept.report(&dem));
    let scaling = analyze::run(
        &AnalyzeRun {
            threads: a.threads.n,
            ..AnalyzeRun::of(dem.clone(), None)
        },
        &AnalyzeParams::default(),
        &mut |w| eprintln!("{w}"),
    )?;
    print!("{}", scaling.report(&dem));
    let cmp = a.out.join("compare");
    let compared = attrition::studies::compare::run(
        &CompareParams {
            csf: Some(a.out.join("csf")),
            gcf: Some(a.out.join("gcf")),
            dem: dem.clone(),
            fit: true,
            ..CompareParams::default()
        },
        &cmp,
    )?;
    print!("{}", compared.report(&cmp));
    let md = summary::summary_md(&a.out, t0.elapsed().as_secs_f64(), &phases, chosen)?;
    write_atomic(&a.out.join("summary.md"), md.as_bytes())?;
    println!("wrote {}", a.out.join("summary.md").display());
    Ok(())
}
