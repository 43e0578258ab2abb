//! The record of `attrition dem pool` (docs/analysis.md §1): the phase diagrams of
//! independent packings (finished `dem phases` directories, [`super::phases`]) pooled into
//! `phases_pooled.json` ([`PooledSummary`]). [`PoolParams`] in, [`run`], the record out;
//! `dem pool` only maps `--runs` and `--out` to them.

use super::phases::{PhasesSummary, ReadError};
use crate::analysis::phase_diagram::{pool, Estimate, Pooled};
use crate::error::InputError;
use crate::io::{read_json, write_json, OutputError};
use crate::paper::{VA_OVER_VF, VA_OVER_VF_ERR};
use serde::{Deserialize, Deserializer, Serialize};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// What `dem pool` pools.
#[derive(Debug, Clone)]
pub struct PoolParams {
    /// The phase-diagram directories of independent packings (`--runs`), each with a complete
    /// `phases_summary.json`.
    pub runs: Vec<PathBuf>,
}

/// Why the packings could not be pooled.
#[derive(Debug, Error)]
pub enum PoolError {
    /// A directory's summary could not be read.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// The directories are not independent packings of one material, model and size.
    #[error(transparent)]
    Input(#[from] InputError),
}

/// One packing's estimates in `phases_pooled.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PackingRow {
    pub run: String,
    pub particles: usize,
    pub beams: usize,
    pub n_orientations: usize,
    pub v_f: Estimate,
    pub v_a: Option<Estimate>,
    pub va_over_vf: Option<Estimate>,
    pub v_1pct: Option<Estimate>,
    pub v1pct_over_vf: Option<Estimate>,
}

/// `phases_pooled.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PooledSummary {
    pub n_packings: usize,
    /// Orientations per speed in each packing.
    pub n_orientations: Vec<usize>,
    pub v_f: Option<Pooled>,
    pub v_a: Option<Pooled>,
    pub va_over_vf: Option<Pooled>,
    pub v_1pct: Option<Pooled>,
    pub v1pct_over_vf: Option<Pooled>,
    pub paper_va_over_vf: f64,
    pub paper_va_over_vf_err: f64,
    /// How `err` is formed ([`POOL_METHOD`]; see `attrition::analysis::phase_diagram::Pooled`).
    #[serde(deserialize_with = "pool_method")]
    pub method: Method,
    pub packings: Vec<PackingRow>,
}

/// The type of `method`: a `&'static str` ([`POOL_METHOD`]), named so that serde does not
/// borrow it from the input (it reads into the constant).
pub type Method = &'static str;

/// How the pooled `err` is formed (the `method` of `phases_pooled.json`).
pub const POOL_METHOD: &str = "mean over packings; err = sqrt(max(s^2, <err_i^2>)/P), s the standard deviation between packings";

/// Reads `method` back: [`POOL_METHOD`], the only one.
fn pool_method<'de, D: Deserializer<'de>>(d: D) -> Result<Method, D::Error> {
    let m = String::deserialize(d)?;
    crate::error::recorded_name("method", &m, &[POOL_METHOD])
}

/// Pools the phase diagrams of `p.runs`: refuses one packing given twice (the same directory,
/// sample or sample fingerprint), packings of other DEM parameters than the first's, or of
/// other sizes.
pub fn run(p: &PoolParams) -> Result<PooledSummary, PoolError> {
    let mut rows = Vec::new();
    let mut seen: Vec<(PathBuf, String, String, Option<String>)> = Vec::new();
    let mut first_dem: Option<(PathBuf, toml::Value)> = None;
    for dir in &p.runs {
        let s = PhasesSummary::read(dir)?;
        let record = crate::sweep::study_record(dir);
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
            return Err(PoolError::Input(InputError::new(
                "--runs",
                dir.display(),
                format!(
                    "pools independent packings: {} and {} are the same packing ({}); give each \
                     packing once",
                    first,
                    dir.display(),
                    s.sample
                ),
            )));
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
                    let diff = crate::sweep::record_diff(dem0, dem);
                    if !diff.is_empty() {
                        return Err(PoolError::Input(InputError::new(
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
                            ),
                        )));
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
        return Err(PoolError::Input(InputError::new(
            "--runs",
            &r.run,
            format!(
                "phase diagrams of samples of one size ({} has {} particles, {} has {})",
                rows[0].run, rows[0].particles, r.run, r.particles
            ),
        )));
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
        paper_va_over_vf: crate::paper::VA_OVER_VF,
        paper_va_over_vf_err: crate::paper::VA_OVER_VF_ERR,
        method: POOL_METHOD,
        packings: rows,
    };
    Ok(summary)
}

impl PooledSummary {
    /// Writes `out/phases_pooled.json`.
    pub fn write(&self, out: &Path) -> Result<(), OutputError> {
        write_json(&out.join("phases_pooled.json"), self)
    }

    /// Reads the record [`Self::write`] wrote into `dir`.
    pub fn read(dir: &Path) -> Result<Self, OutputError> {
        read_json(&dir.join("phases_pooled.json"))
    }

    /// The summary line on standard output (the record written into `out`).
    pub fn report(&self, out: &Path) -> String {
        let f = |p: Option<Pooled>| {
            p.map(|p| {
                format!(
                    "{:.4} ± {:.4} (between packings ± {:.4}, within ± {:.4})",
                    p.value, p.err, p.err_between, p.err_within
                )
            })
            .unwrap_or_else(|| "n/a (missing in some packing)".into())
        };
        format!(
            "{} packings: v_f = {} m/s; v_a = {} m/s; v_a/v_f = {} (paper {VA_OVER_VF} ± {VA_OVER_VF_ERR}); v(1 %) = {} \
             m/s; v(1 %)/v_f = {} -> {}",
            self.n_packings,
            f(self.v_f),
            f(self.v_a),
            f(self.va_over_vf),
            f(self.v_1pct),
            f(self.v1pct_over_vf),
            out.join("phases_pooled.json").display()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PHASES: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/validation/dem/onset/offset/phases"
    );

    /// The pool of the committed `offset` packings at 2,000 particles reads back as written.
    #[test]
    fn the_record_reads_back_as_written() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let ran = run(&PoolParams {
            runs: ["n2000", "n2000_pack2", "n2000_pack3"]
                .map(|n| Path::new(PHASES).join(n))
                .to_vec(),
        })
        .expect("the committed packings pool");
        ran.write(dir.path()).expect("the record writes");
        let read = PooledSummary::read(dir.path()).expect("its record reads back");
        assert_eq!(read, ran);
    }

    /// The committed `phases_pooled.json` records read.
    #[test]
    fn the_committed_records_read() {
        for d in [
            Path::new(PHASES).join("n2000_pooled"),
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("validation/dem/phases/defaults/n2000_pooled"),
        ] {
            let r = PooledSummary::read(&d).expect("a committed record reads");
            assert_eq!(r.n_packings, 3, "{}", d.display());
            assert_eq!(r.method, POOL_METHOD);
        }
    }
}
