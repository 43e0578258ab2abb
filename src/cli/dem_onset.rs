//! `attrition dem onset`: the onset of damage across body sizes (issue 22, item 1). Reads the
//! phase diagrams of one model variant at several sizes (`dem phases` directories), reads the
//! onset every way (`attrition::analysis::onset`), fits `v_a ∝ N^−κ` per reading, and writes
//! `DIR/onset_summary.json`: `kappa` (first broken beam) and `kappa_by_reading`,
//! `va_over_vf` per size (`n300`, …; first broken beam), `va_readings` per size (every
//! reading, `{v, over_vf}`), `va_paper_reading` (the reading argued to be the paper's, at the
//! largest size), `v_f`, the first-crack energy `½ M v_a²` per size and reading, and, with
//! `--sweep`, the mean residual mass of a sequence screen after 50, 100, 150, 200 impacts.

use anyhow::{bail, Context, Result};
use attrition::analysis::onset::{size_exponent, READINGS};
use attrition::analysis::phase_diagram::Estimate;
use attrition::dem::impact::row::ImpactRow;
use attrition::dem::sequence::SequenceRow;
use attrition::dem::solid::sample::Sample;
use attrition::error::InputError;
use attrition::io::{read_csv, write_json};
use attrition::studies::phases::{va_readings, PhasesSummary, VaReading};
use clap::Args;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Options of `attrition dem onset`.
#[derive(Debug, Args)]
pub struct OnsetArgs {
    /// Phase-diagram directories of one model variant at different body sizes (written by
    /// `dem phases`, each with phases.csv and phases_summary.json), comma separated.
    #[arg(long, value_delimiter = ',', required = true, num_args = 1..)]
    pub runs: Vec<PathBuf>,
    /// The name of the model variant (recorded; e.g. the parameter file's stem).
    #[arg(long, default_value = "default")]
    pub variant: String,
    /// The reading of v_a taken as the paper's: first_beam, first_particle, loss_0.1pct,
    /// loss_0.3pct, loss_1pct. The default, a mean loss of 0.3 % per impact, is the visible
    /// loss on the paper's linear m_1st axis, where one lost particle (8e-5 of a
    /// 12,000-particle body) does not show (validation/dem/onset/RESULTS.md §3, §7).
    #[arg(long, default_value = "loss_0.3pct")]
    pub paper_reading: String,
    /// A sequence sweep directory (`dem sweep`) of the same variant: its mean m_r after 50,
    /// 100, 150, 200 impacts per speed is added to the summary. (The old name --sequences
    /// still works; `--sequences` is a count in every other command.)
    #[arg(long, visible_alias = "sequences", value_name = "SWEEP_DIR")]
    pub sweep: Option<PathBuf>,
    /// Output directory (created if missing): DIR/onset_summary.json.
    #[arg(long, default_value = "out/dem_onset")]
    pub out: PathBuf,
}

/// One size's entry.
#[derive(Debug, Serialize)]
struct SizeRow {
    run: String,
    particles: usize,
    /// Total mass of the body \[kg\] (from its sample file, else N × the nominal sphere).
    mass: f64,
    /// Where `mass` came from: the sample file, or the `dem pack` defaults (and why).
    mass_from: String,
    v_f: Estimate,
    readings: BTreeMap<String, VaReading>,
    /// `½ M v²` of every reading \[J\].
    energy: BTreeMap<String, Estimate>,
}

/// The paper's reading at the largest size.
#[derive(Debug, Serialize)]
struct PaperReading {
    name: String,
    particles: usize,
    value: f64,
    err: f64,
    paper: f64,
    paper_err: f64,
}

/// Mean residual mass of the sequence screen at one speed.
#[derive(Debug, Serialize)]
struct ScreenRow {
    v0: f64,
    sequences: usize,
    /// `impact → mean m_r` over the sequences that reached it (a destroyed sequence counts
    /// with its last residue).
    m_r: BTreeMap<u32, f64>,
}

/// `onset_summary.json`.
#[derive(Debug, Serialize)]
struct OnsetSummary {
    variant: String,
    commit: String,
    kappa: Option<Estimate>,
    kappa_by_reading: BTreeMap<String, Estimate>,
    va_over_vf: BTreeMap<String, Estimate>,
    va_readings: BTreeMap<String, BTreeMap<String, VaReading>>,
    va_paper_reading: Option<PaperReading>,
    v_f: BTreeMap<String, Estimate>,
    first_crack_energy_j: BTreeMap<String, BTreeMap<String, Estimate>>,
    sizes: Vec<SizeRow>,
    sequence_screen: Vec<ScreenRow>,
}

/// The mass of the body a phase diagram ran on (the run `dir`) and where it came from: its
/// sample file's (a relative path is looked up from here, then from every directory above the
/// run's: where it was run from), else the `dem pack` defaults' for `particles`, said on
/// standard error and in the record (a sample file that is gone was replaced without a word).
fn body_mass(s: &PhasesSummary, dir: &Path) -> (f64, String) {
    // dem pack defaults: Table 1's <d> = 0.5 mm, 3000 kg/m³.
    use attrition::paper::table1::{DENSITY, MEAN_DIAMETER};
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
            eprintln!(
                "warning: --runs {}: cannot read its sample file {path} ({why}); the first-crack \
                 energy uses the dem pack defaults' mass for {} particles",
                dir.display(),
                s.particles
            );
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
    attrition::BUILD_COMMIT.to_string()
}

/// Runs `attrition dem onset`.
pub fn run(a: &OnsetArgs) -> Result<()> {
    if !READINGS.contains(&a.paper_reading.as_str()) {
        bail!(InputError::new(
            "--paper-reading",
            &a.paper_reading,
            format!("must be one of {}", READINGS.join(", "))
        ));
    }
    let mut sizes = Vec::new();
    // One model variant: every run's resolved DEM parameters (`[dem]` of its params.toml,
    // the residue rule included) are the first run's, and the --sequences sweep's too
    // (issue 34 defect 7: a `compressed_bending = "never"` body was fitted with default
    // ones, and a sweep of another residue rule accepted).
    let mut first_dem: Option<(PathBuf, toml::Value)> = None;
    let mut same_variant = |flag: &str, dir: &Path| -> Result<()> {
        let Some(dem) = super::study_record(dir).and_then(|r| r.get("dem").cloned()) else {
            return Ok(());
        };
        match &first_dem {
            None => first_dem = Some((dir.to_path_buf(), dem)),
            Some((d0, dem0)) => {
                let diff = super::record_diff(dem0, &dem);
                if !diff.is_empty() {
                    bail!(InputError::new(
                        flag,
                        dir.display(),
                        format!(
                            "is another model variant than {} (dem.{}): `dem onset` reads one \
                             variant; run it once per variant",
                            d0.display(),
                            diff.join("; dem.")
                        )
                    ));
                }
            }
        }
        Ok(())
    };
    for dir in &a.runs {
        same_variant("--runs", dir)?;
    }
    if let Some(d) = &a.sweep {
        same_variant("--sweep", d)?;
    }
    for dir in &a.runs {
        let s = PhasesSummary::read(dir)?;
        let rows: Vec<ImpactRow> = read_csv(&dir.join("phases.csv"))?;
        let readings = va_readings(&rows, &s.onset, s.v_a, s.v_f);
        let (mass, mass_from) = body_mass(&s, dir);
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
        bail!(InputError::new(
            "--runs",
            &w[1].run,
            format!(
                "one phase diagram per body size ({} and {} both have {} particles)",
                w[0].run, w[1].run, w[0].particles
            )
        ));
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
    let largest = sizes.last().context("no --runs")?;
    let va_paper_reading = largest
        .readings
        .get(&a.paper_reading)
        .map(|r| PaperReading {
            name: a.paper_reading.clone(),
            particles: largest.particles,
            value: r.over_vf.value,
            err: r.over_vf.err,
            paper: attrition::paper::VA_OVER_VF,
            paper_err: attrition::paper::VA_OVER_VF_ERR,
        });
    let sequence_screen = match &a.sweep {
        None => Vec::new(),
        Some(d) => screen(d)?,
    };
    let summary = OnsetSummary {
        variant: a.variant.clone(),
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
    std::fs::create_dir_all(&a.out).with_context(|| {
        format!(
            "invalid --out = {}: cannot create the directory",
            a.out.display()
        )
    })?;
    write_json(&a.out.join("onset_summary.json"), &summary)?;
    println!(
        "{}: kappa (first beam) = {}",
        a.variant,
        summary
            .kappa
            .map(|k| format!("{:.3} ± {:.3}", k.value, k.err))
            .unwrap_or_else(|| "undetermined".into())
    );
    for s in &summary.sizes {
        let r: Vec<String> = READINGS
            .iter()
            .map(|&n| match s.readings.get(n) {
                Some(r) => format!("{n} {:.3}±{:.3}", r.over_vf.value, r.over_vf.err),
                None => format!("{n} -"),
            })
            .collect();
        println!(
            "  N = {}: v_f = {:.1} m/s; v/v_f: {}",
            s.particles,
            s.v_f.value,
            r.join(", ")
        );
    }
    for r in &summary.sequence_screen {
        let m: Vec<String> = r.m_r.iter().map(|(k, v)| format!("{k}: {v:.3}")).collect();
        println!("  screen v0 = {} m/s: m_r {}", r.v0, m.join(", "));
    }
    println!("wrote {}", a.out.join("onset_summary.json").display());
    Ok(())
}

/// The sequence screen of a sweep directory: mean `m_r` after 50, 100, 150, 200 impacts.
fn screen(dir: &Path) -> Result<Vec<ScreenRow>> {
    let rows: Vec<SequenceRow> = read_csv(&dir.join("sequences.csv"))
        .with_context(|| format!("invalid --sweep {}", dir.display()))?;
    attrition::dem::sequence::check_rows(&rows, None)
        .map_err(|why| anyhow::anyhow!("invalid --sweep {}: sequences.csv {why}", dir.display()))?;
    let longest = rows.iter().map(|r| r.impact).max().unwrap_or(0);
    if longest < 50 {
        bail!(InputError::new(
            "--sweep",
            dir.display(),
            format!(
                "holds {} rows, the longest sequence {longest} impacts: the screen reads the mean \
                 m_r after 50, 100, 150 and 200 impacts, so it needs sequences of 50 impacts or \
                 more",
                rows.len()
            )
        ));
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
