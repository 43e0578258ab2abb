//! The study of one curve-shortening flow, `attrition csf` (docs/csf.md, docs/contracts.md):
//! [`CsfStudy`] → [`run`] → [`CsfRecord`] (`write`, `read`, `draw`, `report`). The flow
//! itself is [`crate::flow::csf`]'s.
//!
//! Writes into `out`, once the whole run has finished (a refused or failed run leaves no file
//! behind):
//!
//! * `csf.csv` — one row per `μ` step (columns of [`CsfRow`]);
//! * `csf_summary.json` — the requested resolution, the initial shape and the run's
//!   [`CsfSummary`]; results that do not exist are `null`, explained under `not_reported`;
//! * `params.toml` — the resolved parameters ([`Resolved`]);
//! * `csf.png` — `R`, `b/a` (with the bilinear `μ*`) and the flat fraction against `μ`.

use super::error::{Result, StudyError};
use crate::flow::csf::{self, CsfError, CsfParams, CsfRow, CsfSummary, InitialShape};
use crate::io::plot::{Figure, Panel, Series};
use crate::io::{read_csv, read_json, write_csv, write_json, write_toml, OutLock, OutputError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One flow: the initial curve, the flow's parameters and where it goes.
#[derive(Debug, Clone)]
pub struct CsfStudy {
    /// The initial curve.
    pub shape: InitialShape,
    /// The flow's parameters.
    pub params: CsfParams,
    /// The CSV file the polygon came from, if any (recorded in `params.toml`, named in the
    /// refusal of an inadmissible polygon).
    pub polygon_file: Option<PathBuf>,
    /// Output directory.
    pub out: PathBuf,
}

impl CsfStudy {
    /// The default scene (`attrition csf` without flags, `attrition run`, `compare` without
    /// `--csf`): the 1.4 × 1.2 rectangle, BGN, to `μ = 0.95`, into `out`.
    pub fn default_scene(out: &Path) -> Self {
        Self {
            shape: InitialShape::Rect { a: 1.4, b: 1.2 },
            params: CsfParams::default(),
            polygon_file: None,
            out: out.to_path_buf(),
        }
    }
}

/// The fully resolved parameters of a run (`params.toml`).
#[derive(Debug, Serialize)]
pub struct Resolved {
    /// The CSV file the polygon came from, if any.
    pub polygon_file: Option<String>,
    /// The initial curve.
    pub shape: InitialShape,
    /// The flow's parameters.
    pub params: CsfParams,
}

/// The record of a run: `csf_summary.json` (and the rows of `csf.csv`, not in the JSON).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CsfRecord {
    /// Requested resolution M (`--vertices`).
    pub resolution: usize,
    /// The initial curve.
    pub shape: InitialShape,
    /// The run's summary.
    #[serde(flatten)]
    pub summary: CsfSummary,
    /// The rows of `csf.csv`.
    #[serde(skip)]
    pub samples: Vec<CsfRow>,
}

/// Runs the flow `a` and writes its files (the module's doc).
pub fn run(a: &CsfStudy) -> Result<CsfRecord> {
    a.params.validate()?;
    super::out::refuse_other_study(&a.out, "csf")?;
    let _lock = OutLock::acquire(&a.out)?;
    let result =
        csf::run(&a.shape, &a.params, csf::RunOptions::default()).map_err(|e| match e {
            CsfError::Input(i) => StudyError::Input(i),
            CsfError::Polygon(p) => StudyError::Invalid(match &a.polygon_file {
                Some(f) => format!("invalid --polygon {}: {p}", f.display()),
                None => p.to_string(),
            }),
            other => StudyError::Other(Box::new(other)),
        })?;
    let record = CsfRecord {
        resolution: a.params.vertices,
        shape: a.shape.clone(),
        summary: result.summary,
        samples: result.samples,
    };
    record.write(&a.out)?;
    write_toml(
        &a.out.join("params.toml"),
        &Resolved {
            polygon_file: a.polygon_file.as_ref().map(|p| p.display().to_string()),
            shape: a.shape.clone(),
            params: a.params.clone(),
        },
    )?;
    record.draw(&a.out.join("csf.png"))?;
    Ok(record)
}

/// Runs the default scene ([`CsfStudy::default_scene`]) into `out`.
pub fn run_default(out: &Path) -> Result<CsfRecord> {
    run(&CsfStudy::default_scene(out))
}

impl CsfRecord {
    /// Writes `dir/csf.csv` and `dir/csf_summary.json`.
    pub fn write(&self, dir: &Path) -> Result<(), OutputError> {
        write_csv(&dir.join("csf.csv"), &self.samples)?;
        write_json(&dir.join("csf_summary.json"), self)
    }

    /// Reads the record a run wrote into `dir`.
    pub fn read(dir: &Path) -> Result<Self, OutputError> {
        let mut r: Self = read_json(&dir.join("csf_summary.json"))?;
        r.samples = read_csv(&dir.join("csf.csv"))?;
        Ok(r)
    }

    /// Draws `csf.png` into `path`: `R`, `b/a` (with the bilinear `μ*`) and the flat fraction
    /// against `μ`.
    pub fn draw(&self, path: &Path) -> Result<(), OutputError> {
        figure(&self.samples, &self.summary).write_png(path)
    }

    /// The lines `attrition csf` prints of this run written into `out`.
    pub fn report(&self, out: &Path) -> String {
        let summary = &self.summary;
        let na = || "n/a".to_string();
        let rate = match (
            summary.area_rate,
            summary.area_rate_rel_error,
            summary.area_rate_exact,
        ) {
            (Some(r), Some(e), Some(x)) => {
                format!("{r:.6} (exact -2π = {x:.6}, rel. error {e:.2e})")
            }
            (Some(r), _, None) => {
                format!("{r:.6} (V = κ^{}: no constant exact rate)", summary.power)
            }
            (_, _, Some(x)) => format!("n/a (exact -2π = {x:.6})"),
            _ => na(),
        };
        let mut s = format!(
            "csf: {} M={} steps={} t_end={:.5} mu_end={:.4}: dA/dt = {rate}, mu*_bilinear = {}, \
             {:.3} s\n",
            summary.scheme,
            summary.vertices,
            summary.steps,
            summary.t_end,
            summary.mu_end,
            summary
                .mu_star_bilinear
                .map(|m| format!("{m:.4}"))
                .unwrap_or_else(na),
            summary.wall_time_s
        );
        s.push_str(&format!(
            "wrote {}/{{csf.csv, csf_summary.json, params.toml, csf.png}}\n",
            out.display()
        ));
        for (what, why) in &summary.not_reported {
            s.push_str(&format!("n/a {what}: {why}\n"));
        }
        s
    }
}

fn figure(s: &[CsfRow], summary: &CsfSummary) -> Figure {
    let scheme = &summary.scheme;
    let pick = |f: fn(&CsfRow) -> f64| s.iter().map(|r| (r.mu, f(r))).collect();
    let mut vlines = Vec::new();
    if let Some(m) = summary.mu_star_bilinear {
        vlines.push((m, format!(" μ* = {m:.3}")));
    }
    let m = summary.vertices;
    let panel = |title: String, y: &str, pts: Vec<(f64, f64)>, color: usize| Panel {
        title,
        x_label: "μ = 1 − A/A0".into(),
        y_label: y.into(),
        series: vec![Series::line("", pts, color)],
        x_range: Some((0.0, 1.0)),
        ..Default::default()
    };
    let mut boa = panel(
        format!("b/a ({scheme}, M = {m})"),
        "b/a",
        pick(|r| r.shape.b_over_a),
        1,
    );
    boa.vlines = vlines;
    let mut flat = panel(
        format!("flat fraction, δ = {}", summary.delta),
        "flat fraction",
        pick(|r| r.shape.s_over_s0),
        4,
    );
    flat.y_range = Some((0.0, 1.02));
    Figure::new(
        vec![
            panel(
                format!("circularity R = 4πA/P² ({scheme})"),
                "R",
                pick(|r| r.shape.r),
                0,
            ),
            boa,
            flat,
        ],
        3,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What a run writes reads back as the record it returned.
    #[test]
    fn the_record_reads_back_as_written() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let mut study = CsfStudy::default_scene(dir.path());
        study.params.mu_max = 0.3;
        let ran = run(&study).expect("the default scene runs");
        let read = CsfRecord::read(dir.path()).expect("its record reads back");
        assert_eq!(read.resolution, ran.resolution);
        assert_eq!(read.shape, ran.shape);
        assert_eq!(read.summary, ran.summary);
        assert_eq!(read.samples, ran.samples);
        assert!(dir.path().join("csf.png").is_file());
    }
}
