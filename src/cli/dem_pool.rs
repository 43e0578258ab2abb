//! `attrition dem pool`: the phase diagrams of independent packings (`dem phases`
//! directories) pooled into `DIR/phases_pooled.json` (docs/analysis.md §1).

use anyhow::{bail, Result};
use attrition::analysis::phase_diagram::{pool, Estimate, Pooled};
use attrition::io::write_json;
use attrition::paper::{VA_OVER_VF, VA_OVER_VF_ERR};
use attrition::studies::phases::PhasesSummary;
use clap::Args;
use serde::Serialize;
use std::path::PathBuf;

/// Options of `attrition dem pool`.
#[derive(Debug, Args)]
pub struct PoolArgs {
    /// Phase-diagram directories of independent packings (written by `dem phases`), comma
    /// separated; each must hold a complete phases_summary.json.
    #[arg(long, value_delimiter = ',', required = true, num_args = 1..)]
    pub runs: Vec<PathBuf>,
    /// Output directory (created if missing): DIR/phases_pooled.json.
    #[arg(long, default_value = "out/dem_pool")]
    pub out: PathBuf,
}

/// One packing's estimates in `phases_pooled.json`.
#[derive(Debug, Serialize)]
struct PackingRow {
    run: String,
    particles: usize,
    beams: usize,
    n_orientations: usize,
    v_f: Estimate,
    v_a: Option<Estimate>,
    va_over_vf: Option<Estimate>,
    v_1pct: Option<Estimate>,
    v1pct_over_vf: Option<Estimate>,
}

/// `phases_pooled.json`.
#[derive(Debug, Serialize)]
struct PooledSummary {
    n_packings: usize,
    /// Orientations per speed in each packing.
    n_orientations: Vec<usize>,
    v_f: Option<Pooled>,
    v_a: Option<Pooled>,
    va_over_vf: Option<Pooled>,
    v_1pct: Option<Pooled>,
    v1pct_over_vf: Option<Pooled>,
    paper_va_over_vf: f64,
    paper_va_over_vf_err: f64,
    /// How `err` is formed (see `attrition::analysis::phase_diagram::Pooled`).
    method: &'static str,
    packings: Vec<PackingRow>,
}

/// Runs `attrition dem pool`.
pub fn run_pool(a: &PoolArgs) -> Result<()> {
    let mut rows = Vec::new();
    let mut seen: Vec<(PathBuf, String, String, Option<String>)> = Vec::new();
    let mut first_dem: Option<(PathBuf, toml::Value)> = None;
    for dir in &a.runs {
        let s = PhasesSummary::read(dir)?;
        let record = super::study_record(dir);
        // One packing counted twice would shrink the error by √2 (issue 24): the same
        // directory, or two directories of the same sample, are refused; the same sample is
        // its fingerprint, not its path (a copy of the sample file elsewhere is the same
        // packing: issue 34 defect 6).
        let fingerprint = record
            .as_ref()
            .and_then(|r| r.get("sample_fingerprint"))
            .and_then(toml::Value::as_str)
            .map(str::to_string);
        let canon = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.clone());
        if let Some((_, first, _, _)) = seen.iter().find(|(c, _, smp, fp)| {
            *c == canon || *smp == s.sample || (fp.is_some() && *fp == fingerprint)
        }) {
            bail!(attrition::error::InputError::new(
                "--runs",
                dir.display(),
                format!(
                    "pools independent packings: {} and {} are the same packing ({}); give each \
                     packing once",
                    first,
                    dir.display(),
                    s.sample
                )
            ));
        }
        seen.push((
            canon,
            dir.display().to_string(),
            s.sample.clone(),
            fingerprint,
        ));
        // Packings of one material and model only: the resolved DEM parameters of every
        // run's params.toml are the first run's (issue 34 defect 6: `paper` and
        // `table1-beams` solids were pooled together).
        if let Some(dem) = record.as_ref().and_then(|r| r.get("dem")) {
            match &first_dem {
                None => first_dem = Some((dir.clone(), dem.clone())),
                Some((d0, dem0)) => {
                    let diff = super::record_diff(dem0, dem);
                    if !diff.is_empty() {
                        bail!(attrition::error::InputError::new(
                            "--runs",
                            dir.display(),
                            format!(
                                "pools packings of one material and model: its DEM parameters \
                                 differ from {}'s ({}); pool each parameter set on its own",
                                d0.display(),
                                diff.iter()
                                    .map(|d| format!("dem.{d}"))
                                    .collect::<Vec<_>>()
                                    .join("; ")
                            )
                        ));
                    }
                }
            }
        }
        rows.push(PackingRow {
            run: dir.display().to_string(),
            particles: s.particles,
            beams: s.beams,
            n_orientations: s.n_orientations,
            v_f: s.v_f,
            v_a: s.v_a,
            va_over_vf: s.va_over_vf,
            v_1pct: s.v_1pct,
            v1pct_over_vf: s.v1pct_over_vf,
        });
    }
    if let Some(r) = rows.iter().find(|r| r.particles != rows[0].particles) {
        bail!(attrition::error::InputError::new(
            "--runs",
            &r.run,
            format!(
                "phase diagrams of samples of one size ({} has {} particles, {} has {})",
                rows[0].run, rows[0].particles, r.run, r.particles
            )
        ));
    }
    let all = |f: fn(&PackingRow) -> Option<Estimate>| -> Option<Pooled> {
        let v: Option<Vec<Estimate>> = rows.iter().map(f).collect();
        v.and_then(|v| pool(&v))
    };
    let summary = PooledSummary {
        n_packings: rows.len(),
        n_orientations: rows.iter().map(|r| r.n_orientations).collect(),
        v_f: all(|r| Some(r.v_f)),
        v_a: all(|r| r.v_a),
        va_over_vf: all(|r| r.va_over_vf),
        v_1pct: all(|r| r.v_1pct),
        v1pct_over_vf: all(|r| r.v1pct_over_vf),
        paper_va_over_vf: attrition::paper::VA_OVER_VF,
        paper_va_over_vf_err: attrition::paper::VA_OVER_VF_ERR,
        method: "mean over packings; err = sqrt(max(s^2, <err_i^2>)/P), s the standard deviation between packings",
        packings: rows,
    };
    let _lock = attrition::io::OutLock::acquire(&a.out)?;
    write_json(&a.out.join("phases_pooled.json"), &summary)?;
    let f = |p: Option<Pooled>| {
        p.map(|p| {
            format!(
                "{:.4} ± {:.4} (between packings ± {:.4}, within ± {:.4})",
                p.value, p.err, p.err_between, p.err_within
            )
        })
        .unwrap_or_else(|| "n/a (missing in some packing)".into())
    };
    println!(
        "{} packings: v_f = {} m/s; v_a = {} m/s; v_a/v_f = {} (paper {VA_OVER_VF} ± {VA_OVER_VF_ERR}); v(1 %) = {} \
         m/s; v(1 %)/v_f = {} -> {}",
        summary.n_packings,
        f(summary.v_f),
        f(summary.v_a),
        f(summary.va_over_vf),
        f(summary.v_1pct),
        f(summary.v1pct_over_vf),
        a.out.join("phases_pooled.json").display()
    );
    Ok(())
}
