//! The record of `attrition dem onset` (issue 22 item 1; docs/analysis.md §1): the onset of
//! damage across body sizes. [`OnsetParams`] in (the phase diagrams of one model variant at
//! several sizes, `dem phases` directories, and optionally a sequence sweep), [`run`], the
//! record `onset_summary.json` out ([`OnsetSummary`]): `kappa` (first broken beam) and
//! `kappa_by_reading`, `va_over_vf` per size (`n300`, …; first broken beam), `va_readings` per
//! size (every reading, `{v, over_vf}`), `va_paper_reading` (the reading argued to be the
//! paper's, at the largest size), `v_f`, the first-crack energy `½ M v_a²` per size and reading,
//! and, with a sweep, the mean residual mass of a sequence screen after 50, 100, 150, 200
//! impacts. Its figure is [`crate::figures::dem_onset`]. `dem onset` only maps its flags.

use super::phases::{va_readings, PhasesSummary, ReadError, VaReading};
use crate::analysis::onset::{size_exponent, READINGS};
use crate::analysis::phase_diagram::Estimate;
use crate::dem::impact::row::ImpactRow;
use crate::dem::sequence::SequenceRow;
use crate::dem::solid::sample::Sample;
use crate::error::InputError;
use crate::io::{read_csv, read_json, write_json, OutputError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// What `dem onset` reads.
#[derive(Debug, Clone)]
pub struct OnsetParams {
    /// Phase-diagram directories of one model variant at different body sizes (`--runs`).
    pub runs: Vec<PathBuf>,
    /// The name of the model variant (recorded).
    pub variant: String,
    /// The reading of `v_a` taken as the paper's (one of [`READINGS`]).
    pub paper_reading: String,
    /// A sequence sweep directory of the same variant (`--sweep`).
    pub sweep: Option<PathBuf>,
}

/// Why the onset record could not be made.
#[derive(Debug, Error)]
pub enum OnsetError {
    /// A flag's value is not usable (the error names it).
    #[error(transparent)]
    Input(#[from] InputError),
    /// A phase diagram's summary could not be read.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// A file could not be read.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// No phase diagram was given.
    #[error("no --runs")]
    NoRuns,
    /// The sweep's `sequences.csv` could not be read.
    #[error("invalid --sweep {}", dir.display())]
    Sweep {
        /// The sweep directory.
        dir: PathBuf,
        /// The cause.
        source: OutputError,
    },
    /// The sweep's `sequences.csv` is damaged.
    #[error("invalid --sweep {}: sequences.csv {why}", dir.display())]
    SweepRows {
        /// The sweep directory.
        dir: PathBuf,
        /// What is wrong with its rows.
        why: String,
    },
}

/// One size's entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SizeRow {
    pub run: String,
    pub particles: usize,
    /// Total mass of the body \[kg\] (from its sample file, else N × the nominal sphere).
    pub mass: f64,
    /// Where `mass` came from: the sample file, or the `dem pack` defaults (and why).
    pub mass_from: String,
    pub v_f: Estimate,
    pub readings: BTreeMap<String, VaReading>,
    /// `½ M v²` of every reading \[J\].
    pub energy: BTreeMap<String, Estimate>,
}

/// The paper's reading at the largest size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PaperReading {
    pub name: String,
    pub particles: usize,
    pub value: f64,
    pub err: f64,
    pub paper: f64,
    pub paper_err: f64,
}

/// Mean residual mass of the sequence screen at one speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScreenRow {
    pub v0: f64,
    pub sequences: usize,
    /// `impact → mean m_r` over the sequences that reached it (a destroyed sequence counts
    /// with its last residue).
    pub m_r: BTreeMap<u32, f64>,
}

/// `onset_summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OnsetSummary {
    pub variant: String,
    pub commit: String,
    pub kappa: Option<Estimate>,
    pub kappa_by_reading: BTreeMap<String, Estimate>,
    pub va_over_vf: BTreeMap<String, Estimate>,
    pub va_readings: BTreeMap<String, BTreeMap<String, VaReading>>,
    pub va_paper_reading: Option<PaperReading>,
    pub v_f: BTreeMap<String, Estimate>,
    pub first_crack_energy_j: BTreeMap<String, BTreeMap<String, Estimate>>,
    pub sizes: Vec<SizeRow>,
    pub sequence_screen: Vec<ScreenRow>,
}

/// The mass of the body a phase diagram ran on (the run `dir`) and where it came from: its
/// sample file's (a relative path is looked up from here, then from every directory above the
/// run's: where it was run from), else the `dem pack` defaults' for `particles`, said on
/// standard error and in the record (a sample file that is gone was replaced without a word).
fn body_mass(s: &PhasesSummary, dir: &Path, warn: &mut dyn FnMut(&str)) -> (f64, String) {
    // dem pack defaults: Table 1's <d> = 0.5 mm, 3000 kg/m³.
    use crate::paper::table1::{DENSITY, MEAN_DIAMETER};
    let defaults = s.particles as f64 * DENSITY * 4.0 / 3.0
        * std::f64::consts::PI
        * (MEAN_DIAMETER / 2.0).powi(3);
    let Some(path) = s.sample.strip_prefix("file ") else {
        // dem pack defaults: <d> = 0.5 mm, 3000 kg/m³.
        return (defaults, "dem pack defaults (packed on the fly)".into());
    };
    let given = Path::new(path);
    let found = if given.is_absolute() || given.exists() {
        Some(given.to_path_buf())
    } else {
        std::fs::canonicalize(dir)
            .ok()
            .and_then(|d| d.ancestors().map(|a| a.join(given)).find(|p| p.exists()))
    };
    match found.as_deref().map(Sample::read) {
        Some(Ok(sample)) => (
            (0..sample.len()).map(|i| sample.mass(i)).sum(),
            format!("sample file {}", found.unwrap_or_default().display()),
        ),
        other => {
            let why = match other {
                Some(Err(e)) => e.to_string(),
                _ => "no such file".into(),
            };
            warn(&format!(
                "warning: --runs {}: cannot read its sample file {path} ({why}); the first-crack \
                 energy uses the dem pack defaults' mass for {} particles",
                dir.display(),
                s.particles
            ));
            (
                defaults,
                format!("dem pack defaults (the sample file {path} cannot be read: {why})"),
            )
        }
    }
}

/// The commit the binary was built from (`build.rs`), not the current directory's (issue 34
/// defect 9: another repository's HEAD when run inside one, `unknown` from `/`).
fn commit() -> String {
    crate::BUILD_COMMIT.to_string()
}

/// Reads the phase diagrams of `p.runs` (and the sweep `p.sweep`) into the onset record;
/// `warn` hears what is taken in place of a missing input (a sample file that cannot be read).
pub fn run(p: &OnsetParams, warn: &mut dyn FnMut(&str)) -> Result<OnsetSummary, OnsetError> {
    if !READINGS.contains(&p.paper_reading.as_str()) {
        return Err(OnsetError::Input(InputError::new(
            "--paper-reading",
            &p.paper_reading,
            format!("must be one of {}", READINGS.join(", ")),
        )));
    }
    let mut sizes = Vec::new();
    // One model variant: every run's resolved DEM parameters (`[dem]` of its params.toml,
    // the residue rule included) are the first run's, and the --sequences sweep's too
    // (issue 34 defect 7: a `compressed_bending = "never"` body was fitted with default
    // ones, and a sweep of another residue rule accepted).
    let mut first_dem: Option<(PathBuf, toml::Value)> = None;
    let mut same_variant = |flag: &str, dir: &Path| -> Result<(), OnsetError> {
        let Some(dem) = crate::sweep::study_record(dir).and_then(|r| r.get("dem").cloned()) else {
            return Ok(());
        };
        match &first_dem {
            None => first_dem = Some((dir.to_path_buf(), dem)),
            Some((d0, dem0)) => {
                let diff = crate::sweep::record_diff(dem0, &dem);
                if !diff.is_empty() {
                    return Err(OnsetError::Input(InputError::new(
                        flag,
                        dir.display(),
                        format!(
                            "is another model variant than {} (dem.{}): `dem onset` reads one \
                             variant; run it once per variant",
                            d0.display(),
                            diff.join("; dem.")
                        ),
                    )));
                }
            }
        }
        Ok(())
    };
    for dir in &p.runs {
        same_variant("--runs", dir)?;
    }
    if let Some(d) = &p.sweep {
        same_variant("--sweep", d)?;
    }
    for dir in &p.runs {
        let s = PhasesSummary::read(dir)?;
        let rows: Vec<ImpactRow> = read_csv(&dir.join("phases.csv"))?;
        let readings = va_readings(&rows, &s.onset, s.v_a, s.v_f);
        let (mass, mass_from) = body_mass(&s, dir, warn);
        let energy = readings
            .iter()
            .map(|(k, r)| {
                (
                    k.clone(),
                    Estimate {
                        value: 0.5 * mass * r.v.value * r.v.value,
                        err: mass * r.v.value * r.v.err,
                    },
                )
            })
            .collect();
        sizes.push(SizeRow {
            run: dir.display().to_string(),
            particles: s.particles,
            mass,
            mass_from,
            v_f: s.v_f,
            readings,
            energy,
        });
    }
    sizes.sort_by_key(|s| s.particles);
    if let Some(w) = sizes.windows(2).find(|w| w[0].particles == w[1].particles) {
        return Err(OnsetError::Input(InputError::new(
            "--runs",
            &w[1].run,
            format!(
                "one phase diagram per body size ({} and {} both have {} particles)",
                w[0].run, w[1].run, w[0].particles
            ),
        )));
    }
    let key = |n: usize| format!("n{n}");
    let kappa_by_reading: BTreeMap<String, Estimate> = READINGS
        .iter()
        .filter_map(|&name| {
            let pts: Vec<(f64, Estimate)> = sizes
                .iter()
                .filter_map(|s| s.readings.get(name).map(|r| (s.particles as f64, r.v)))
                .collect();
            size_exponent(&pts).map(|k| (name.to_string(), k))
        })
        .collect();
    let largest = sizes.last().ok_or(OnsetError::NoRuns)?;
    let va_paper_reading = largest
        .readings
        .get(&p.paper_reading)
        .map(|r| PaperReading {
            name: p.paper_reading.clone(),
            particles: largest.particles,
            value: r.over_vf.value,
            err: r.over_vf.err,
            paper: crate::paper::VA_OVER_VF,
            paper_err: crate::paper::VA_OVER_VF_ERR,
        });
    let sequence_screen = match &p.sweep {
        None => Vec::new(),
        Some(d) => screen(d)?,
    };
    let summary = OnsetSummary {
        variant: p.variant.clone(),
        commit: commit(),
        kappa: kappa_by_reading.get("first_beam").copied(),
        va_over_vf: sizes
            .iter()
            .filter_map(|s| {
                s.readings
                    .get("first_beam")
                    .map(|r| (key(s.particles), r.over_vf))
            })
            .collect(),
        va_readings: sizes
            .iter()
            .map(|s| (key(s.particles), s.readings.clone()))
            .collect(),
        va_paper_reading,
        v_f: sizes.iter().map(|s| (key(s.particles), s.v_f)).collect(),
        first_crack_energy_j: sizes
            .iter()
            .map(|s| (key(s.particles), s.energy.clone()))
            .collect(),
        kappa_by_reading,
        sizes,
        sequence_screen,
    };
    Ok(summary)
}

impl OnsetSummary {
    /// Writes `out/onset_summary.json` (the directory must exist).
    pub fn write(&self, out: &Path) -> Result<(), OutputError> {
        write_json(&out.join("onset_summary.json"), self)
    }

    /// Reads the record [`Self::write`] wrote into `dir`.
    pub fn read(dir: &Path) -> Result<Self, OutputError> {
        read_json(&dir.join("onset_summary.json"))
    }
}

/// The sequence screen of a sweep directory: mean `m_r` after 50, 100, 150, 200 impacts.
fn screen(dir: &Path) -> Result<Vec<ScreenRow>, OnsetError> {
    let rows: Vec<SequenceRow> =
        read_csv(&dir.join("sequences.csv")).map_err(|source| OnsetError::Sweep {
            dir: dir.to_path_buf(),
            source,
        })?;
    crate::dem::sequence::check_rows(&rows, None).map_err(|why| OnsetError::SweepRows {
        dir: dir.to_path_buf(),
        why,
    })?;
    let longest = rows.iter().map(|r| r.impact).max().unwrap_or(0);
    if longest < 50 {
        return Err(OnsetError::Input(InputError::new(
            "--sweep",
            dir.display(),
            format!(
                "holds {} rows, the longest sequence {longest} impacts: the screen reads the mean \
                 m_r after 50, 100, 150 and 200 impacts, so it needs sequences of 50 impacts or \
                 more",
                rows.len()
            ),
        )));
    }
    let mut speeds: Vec<f64> = rows.iter().map(|r| r.v0).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    Ok(speeds
        .into_iter()
        .map(|v0| {
            let at_v: Vec<&SequenceRow> = rows.iter().filter(|r| r.v0 == v0).collect();
            let mut seqs: Vec<u32> = at_v.iter().map(|r| r.sample).collect();
            seqs.sort_unstable();
            seqs.dedup();
            let m_r = [50u32, 100, 150, 200]
                .into_iter()
                .filter_map(|k| {
                    let ms: Vec<f64> = seqs
                        .iter()
                        .filter_map(|&s| {
                            at_v.iter()
                                .filter(|r| r.sample == s && r.impact <= k)
                                .max_by_key(|r| r.impact)
                                .map(|r| r.m_r)
                        })
                        .collect();
                    let reached = at_v.iter().any(|r| r.impact >= k);
                    (reached && !ms.is_empty())
                        .then(|| (k, ms.iter().sum::<f64>() / ms.len() as f64))
                })
                .collect();
            ScreenRow {
                v0,
                sequences: seqs.len(),
                m_r,
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    const OFFSET: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/validation/dem/onset/offset");

    /// The onset record of the committed `offset` phase diagrams reads back as written.
    #[test]
    fn the_record_reads_back_as_written() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let phases = Path::new(OFFSET).join("phases");
        let ran = run(
            &OnsetParams {
                runs: ["n300", "n1000"].map(|n| phases.join(n)).to_vec(),
                variant: "offset".into(),
                paper_reading: "loss_0.3pct".into(),
                sweep: None,
            },
            &mut |_| {},
        )
        .expect("the committed phase diagrams read");
        ran.write(dir.path()).expect("the record writes");
        let read = OnsetSummary::read(dir.path()).expect("its record reads back");
        assert_eq!(read, ran);
    }

    /// The committed `validation/dem/onset/*/onset_summary.json` are of an older format:
    /// written before `sizes[].mass_from` was recorded, they do not read as today's record
    /// (rerun `dem onset` on their phase diagrams to read them).
    #[test]
    fn the_committed_records_are_older() {
        let onset = Path::new(OFFSET).parent().expect("validation/dem/onset");
        let mut n = 0;
        for e in std::fs::read_dir(onset).expect("the onset records") {
            let dir = e.expect("a directory entry").path();
            if dir.join("onset_summary.json").is_file() {
                let e = OnsetSummary::read(&dir).expect_err("an older record");
                assert!(
                    e.to_string().contains("mass_from"),
                    "{}: {e}",
                    dir.display()
                );
                n += 1;
            }
        }
        assert!(n >= 14, "{n} records");
    }
}
