//! `attrition run`: the main job — both mean-field flows and a DEM sequence study on the
//! embedded default scenes, side by side on `μ` (docs/contracts.md). [`RunStudy`] →
//! [`run`] → [`RunRecord`] (`OUT/summary.md`).
//!
//! 1. `OUT/csf`: the curve-shortening flow of the 1.4 × 1.2 rectangle (`attrition csf`
//!    defaults); `OUT/gcf`: the Gauss curvature flow of the 1.4 × 1.2 × 1.0 cuboid (`attrition
//!    gcf` defaults) — seconds.
//! 2. `OUT/dem`: a sweep of impact sequences (`attrition dem sweep`) on the body of
//!    [`RunStudy::source`] at the sweep's speeds × sequences × impacts, then its scaling laws
//!    (`attrition analyze`). With [`RunStudy::choose_speeds`] the speeds are chosen inside the
//!    body's own abrasion phase, `v_a < v0 < v_c` ([`abrasion`]): two speeds log-spaced between
//!    the first broken beam `v_a` of its phase diagram (the committed one of the default body
//!    when the recipe matches, else a quick one into `OUT/phases`) and `v_c = 0.19 v_f` (the
//!    plateau reading of the default model's sequences at 2,000 particles).
//! 3. `OUT/compare`: `attrition compare` of the three.
//! 4. `OUT/summary.md` ([`summary`]): the `μ*` table of every model by both definitions with
//!    errors, the paper's 0.34 beside them, the DEM's scaling numbers, the figure paths, and
//!    how this run relates to the committed comparison inside the abrasion phase at the
//!    paper's size.

pub mod abrasion;
mod summary;

use super::analyze::{self, AnalyzeRun};
use super::error::{Because, Result, StudyError};
use super::source::SampleSpec;
use super::sweep::SweepStudy;
use crate::analysis::scaling::AnalyzeParams;
use crate::compare::CompareParams;
use crate::dem::sequence::sweep::{SweepParams, SweepSpeeds};
use crate::io::{write_atomic, OutLock};
use std::path::{Path, PathBuf};

pub use abrasion::{abrasion_speeds, body_phases, BodyPhases, COMMITTED_DIR, V_C_OVER_V_F};

/// One `attrition run`.
#[derive(Debug, Clone)]
pub struct RunStudy {
    /// Output directory (locked while the run writes it).
    pub out: PathBuf,
    /// The DEM body (packed on the fly by `run`).
    pub source: SampleSpec,
    /// The DEM sweep; its speeds are replaced when [`Self::choose_speeds`] is set.
    pub sweep: SweepParams,
    /// Choose two DEM speeds inside the body's abrasion phase (else the sweep's speeds as
    /// given, checked against the body's own step before any work).
    pub choose_speeds: bool,
    /// `--threads` (0: every core).
    pub threads: usize,
}

/// What `run` wrote: `OUT/summary.md`.
#[derive(Debug, Clone)]
pub struct RunRecord {
    /// The text of `OUT/summary.md`.
    pub summary_md: String,
    /// The body's phases the speeds were read against.
    pub phases: BodyPhases,
    /// The DEM speeds run [m/s].
    pub speeds: Vec<f64>,
}

impl RunRecord {
    /// Where the summary is, for the report.
    pub fn report(&self, out: &Path) -> String {
        format!("wrote {}\n", out.join("summary.md").display())
    }
}

/// Runs the study `r`. `report` receives each sub-study's report (what the command prints on
/// standard output) as it finishes; progress goes to standard error.
pub fn run(r: &RunStudy, report: &mut dyn FnMut(&str)) -> Result<RunRecord> {
    let out = &r.out;
    let mut sweep = r.sweep.clone();
    // The body, once (packed on the fly: the sweep packs its own).
    let (sample, _) = r.source.load()?;
    // Given speeds against the body's own step (a speed too fast for it was refused by the
    // sweep, after the flows and a phase diagram had run).
    if !r.choose_speeds {
        let dem = r.source.dem_params()?;
        let spec = crate::dem::impact::specimen::Specimen::new(&sample, &dem)?;
        for v in sweep.speed_list()? {
            spec.impact_step(v).because(|| "invalid --v0".to_string())?;
        }
    }
    let _lock = OutLock::acquire(out)?;
    let t0 = std::time::Instant::now();
    let phases = body_phases(&r.source, &sample, r.threads, out, report)?;
    if r.choose_speeds {
        let v = abrasion_speeds(phases.v_a.value, phases.v_c, 2);
        if v.is_empty() {
            return Err(StudyError::Invalid(format!(
                "the body has no abrasion phase by its phase diagram (v_a = {:.2} m/s >= v_c = \
                 {:.2} m/s = {} v_f; {}): give the speeds with --v0",
                phases.v_a.value, phases.v_c, V_C_OVER_V_F, phases.source
            )));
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
    let csf = super::csf::run_default(&out.join("csf"))?;
    report(&csf.report(&out.join("csf")));
    let gcf = super::gcf::run_default(&out.join("gcf"))?;
    report(&format!("{}\n", gcf.report(&out.join("gcf"))));
    let dem = out.join("dem");
    eprintln!("DEM sequences into {} …", dem.display());
    let swept = super::sweep::run(&SweepStudy {
        source: r.source.clone(),
        params: sweep.clone(),
        threads: r.threads,
        shard: "0/1".into(),
        out: dem.clone(),
    })
    .because(|| "the DEM sweep of `attrition run` failed".to_string())?;
    report(&format!("{}\n", swept.report(&dem)));
    let scaling = analyze::run(
        &AnalyzeRun {
            threads: r.threads,
            ..AnalyzeRun::of(dem.clone(), None)
        },
        &AnalyzeParams::default(),
        &mut |w| eprintln!("{w}"),
    )?;
    report(&scaling.report(&dem));
    let cmp = out.join("compare");
    let compared = super::compare::run(
        &CompareParams {
            csf: Some(out.join("csf")),
            gcf: Some(out.join("gcf")),
            dem: dem.clone(),
            fit: true,
            ..CompareParams::default()
        },
        &cmp,
    )?;
    report(&compared.report(&cmp));
    let md = summary::summary_md(out, t0.elapsed().as_secs_f64(), &phases, r.choose_speeds)?;
    write_atomic(&out.join("summary.md"), md.as_bytes())?;
    Ok(RunRecord {
        summary_md: md,
        phases,
        speeds,
    })
}
