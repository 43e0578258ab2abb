//! The runner of `attrition compare` (docs/shape.md, docs/analysis.md §4, docs/contracts.md):
//! [`CompareParams`] → [`run`] → [`CompareRecord`]. The comparison and its files are
//! [`crate::compare`]'s ([`Comparison`]: `compare.csv`, `compare_summary.json`,
//! `compare.png`, `params.toml`; with `fit`, [`FitOutcome`]: `fit.json`, `compare_fit.png`);
//! this runner runs a flow that is not given on its default scene first (into `OUT/csf` or
//! `OUT/gcf`, seconds: [`super::csf::run_default`], [`super::gcf::run_default`]).

use super::csf::CsfRecord;
use super::error::{Because, Result, StudyError};
use super::gcf::GcfRecord;
use crate::compare::{CompareParams, Comparison, FitOutcome};
use crate::dem::sequence::SequenceRow;
use crate::error::InputError;
use crate::io::OutLock;
use std::path::{Path, PathBuf};

/// A finished comparison: the flows run on their default scenes, the comparison and, with
/// `fit`, the fit.
#[derive(Debug)]
pub struct CompareRecord {
    /// The CSF run on its default scene, and its directory (`None` when `csf` was given).
    pub csf_run: Option<(PathBuf, CsfRecord)>,
    /// The GCF run on its default scene, and its directory (`None` when `gcf` was given).
    pub gcf_run: Option<(PathBuf, GcfRecord)>,
    /// The comparison (its files written into the output directory).
    pub comparison: Comparison,
    /// The fit of `V = K^P` (`None` without `fit`).
    pub fit: Option<FitOutcome>,
}

/// The comparison under `p` into `out`: the flows not given run on their default scenes
/// first. Without a fit (`FitOutcome::None`, e.g. the DEM has not abraded) it says why on
/// standard error: not a failure, written into `fit.json`.
pub fn run(p: &CompareParams, out: &Path) -> Result<CompareRecord> {
    super::out::refuse_other_study(out, "compare")?;
    p.validate()?;
    let _lock = OutLock::acquire(out)?;
    let rows = match p.partial {
        false => p.read_sweep()?,
        true => finished_so_far(p)?,
    };
    let (csf, csf_run) = p.flow_dir("csf", out);
    let csf_run = match csf_run {
        true => Some((csf.clone(), super::csf::run_default(&csf)?)),
        false => None,
    };
    let (gcf, gcf_run) = p.flow_dir("gcf", out);
    let gcf_run = match gcf_run {
        true => Some((gcf.clone(), super::gcf::run_default(&gcf)?)),
        false => None,
    };
    let c = crate::compare::compare(p, &rows, &csf, &gcf)?;
    c.write(out)?;
    c.draw(out).because(|| "cannot draw compare.png".into())?;
    let mut fit = None;
    if p.fit {
        let f = crate::compare::fit(p, &c)?;
        f.write(out, p.fit_normals)?;
        match &f {
            FitOutcome::None(why) => eprintln!("--fit: no fit: {why}"),
            FitOutcome::Fitted { .. } => {
                f.draw(out, &c)
                    .because(|| "cannot draw compare_fit.png".into())?;
            }
        }
        fit = Some(f);
    }
    Ok(CompareRecord {
        csf_run,
        gcf_run,
        comparison: c,
        fit,
    })
}

/// The sequences of the running sweep `p.dem` finished so far (`p.partial`), without the
/// speeds that have fewer than two (no bootstrap error; said on standard error).
fn finished_so_far(p: &CompareParams) -> Result<Vec<SequenceRow>> {
    let rows = super::analyze::read_task_rows(&p.dem, "--dem")?;
    let groups = crate::analysis::scaling::group(&rows);
    let (kept, left): (Vec<_>, Vec<_>) = groups.iter().partition(|g| g.sequences.len() >= 2);
    if kept.is_empty() {
        return Err(StudyError::Input(InputError::new(
            "--dem",
            p.dem.display(),
            "no speed of the running sweep has two finished sequences yet (the errors are a \
             bootstrap over them): compare it later",
        )));
    }
    if !left.is_empty() {
        eprintln!(
            "note: --partial leaves out {} (fewer than two finished sequences: no bootstrap error)",
            left.iter()
                .map(|g| format!("v0 = {} m/s ({} sequence)", g.v0, g.sequences.len()))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let keep: Vec<f64> = kept.iter().map(|g| g.v0).collect();
    Ok(rows.into_iter().filter(|r| keep.contains(&r.v0)).collect())
}

impl CompareRecord {
    /// What `attrition compare` prints of this comparison written into `out`, each line
    /// ending in a newline: the reports of the flows it ran, the fit's, then the
    /// comparison's; only the flows' when a fit was asked for and there is none.
    pub fn report(&self, out: &Path) -> String {
        let mut s = String::new();
        if let Some((dir, r)) = &self.csf_run {
            s.push_str(&r.report(dir));
        }
        if let Some((dir, r)) = &self.gcf_run {
            s.push_str(&r.report(dir));
            s.push('\n');
        }
        match &self.fit {
            Some(FitOutcome::None(_)) => {}
            Some(f) => s.push_str(&format!(
                "{}\n{}\n",
                f.report(),
                self.comparison.report(out)
            )),
            None => s.push_str(&format!("{}\n", self.comparison.report(out))),
        }
        s
    }
}
