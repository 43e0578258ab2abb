//! The comparison as one study: a [`CompareParams`] in, a [`Comparison`] out — the common grid,
//! every model aligned on it, `μ*` of each by every reading, the summary and its figure
//! ([`super::figure`]); with `fit` the power `P` of `V = K^P` that best matches the DEM
//! ([`super::flow_fit`]). `attrition compare` only maps its flags to a [`CompareParams`].
//!
//! The DEM speeds are split into the abrasion phase and the cleavage phase as `attrition
//! analyze` does ([`crate::analysis::scaling::Laws::abrasion`]); the abrasion speeds are pooled
//! (`variant = abrasion`). Files (written by [`Comparison::write`] into the output directory):
//!
//! * `compare.csv` — `model,variant,mu,quantity,value,err,n` on the grid `0, d, 2d, …`: the
//!   flows (`err` 0), every DEM speed (`v0=…`, mean ± standard error over its sequences) and
//!   the abrasion speeds pooled (`abrasion`);
//! * `compare_summary.json` — [`Summary`]: `mu_star.<model>.{intact,bilinear}` as `{value,
//!   err, err_is}` for `csf`, `gcf`, `dem` (the DEM's from the pooled abrasion sequences), at
//!   every intact level, by the onset, per DEM speed, the DEM's by each reading of its intact
//!   surface; whether the abrasion-phase shape evolution depends on the speed;
//! * `compare.png` ([`super::figure::plot`]) and `params.toml` (the resolved parameters).

use super::figure;
use super::params::{CompareError, CompareParams, WINDOW_MOVE};
use super::{
    bilinear_with_window, ensemble, ensemble_level_crossing, ensemble_mu_star_bilinear,
    ensemble_mu_star_intact, ensemble_onset, first_rise, grid, level_crossing, mean_b_over_a,
    mu_star_intact, speed_independence, MuStar, Point, Quantity, Spread, PAPER_MU_STAR,
};
use crate::analysis::scaling::{group, scaling_laws, SpeedGroup};
use crate::dem::sequence::SequenceRow;
use crate::error::InputError;
use crate::flow::csf::CsfRow;
use crate::flow::gcf::GcfRow;
use crate::io::{read_csv, read_json, read_text, write_csv, write_json, write_toml, OutputError};
use crate::series::ShapeSeries;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// The resolved parameters (`params.toml` of the comparison).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Resolved {
    /// The CSF run directory read.
    pub csf: String,
    /// The GCF run directory read.
    pub gcf: String,
    /// The DEM sweep read.
    pub dem: String,
    /// [`CompareParams::partial`]: the sweep's finished task files were read, not its
    /// `sequences.csv`; written only when true, so a finished sweep's record is as before.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub partial: bool,
    /// [`CompareParams::grid_step`].
    pub grid_step: f64,
    /// [`CompareParams::window`].
    pub window: f64,
    /// [`WINDOW_MOVE`].
    pub window_move: f64,
    /// [`CompareParams::bootstrap`].
    pub bootstrap: usize,
    /// [`CompareParams::seed`].
    pub seed: u64,
    /// [`CompareParams::intact_levels`].
    pub intact_levels: Vec<f64>,
    /// [`CompareParams::onset_threshold`].
    pub onset_threshold: f64,
    /// The DEM speeds of the abrasion phase [m/s].
    pub abrasion_speeds: Vec<f64>,
}

/// `μ*` of one model or variant by both definitions; `None` with the reason when it has none.
#[derive(Debug, Clone, Serialize, Deserialize, Default)]
#[serde(default)]
pub struct BothWays {
    /// `μ*` (A): `S/S0 = 0`.
    pub intact: Option<MuStar>,
    /// Why there is no `intact`.
    pub intact_none: Option<String>,
    /// `μ*` (B): the bilinear break of `b/a`.
    pub bilinear: Option<MuStar>,
    /// Why there is no `bilinear`.
    pub bilinear_none: Option<String>,
    /// μ* (A) at each `--intact-levels` level, keyed by the level (`"0"`, `"0.01"`, …).
    pub intact_levels: BTreeMap<String, Option<MuStar>>,
    /// Why a level has none.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub intact_levels_none: BTreeMap<String, String>,
    /// μ* (B) by the onset of b/a (`--onset-threshold`).
    pub onset: Option<MuStar>,
    /// Why there is no `onset`.
    pub onset_none: Option<String>,
    /// DEM (pooled) only: μ* (A) (S/S0 = 0) by each reading of the intact surface
    /// (`detached`, the default `S_over_S0`; `undamaged`; `first_layer`), and at every level.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub intact_by_definition: Option<BTreeMap<String, Option<MuStar>>>,
    /// The same at every level.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub intact_by_definition_levels: Option<BTreeMap<String, BTreeMap<String, Option<MuStar>>>>,
    /// Why a reading has none.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub intact_by_definition_none: BTreeMap<String, String>,
}

/// `compare_summary.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Summary {
    /// `csf`, `gcf`, `dem` (the pooled abrasion sequences).
    pub mu_star: BTreeMap<String, BothWays>,
    /// Every DEM speed on its own.
    pub mu_star_dem_speeds: BTreeMap<String, BothWays>,
    /// The DEM speeds of the abrasion phase [m/s].
    pub abrasion_speeds: Vec<f64>,
    /// The other DEM speeds [m/s].
    pub cleavage_speeds: Vec<f64>,
    /// How far the abrasion speeds' curves lie from the pooled one, per quantity.
    pub speed_independence: BTreeMap<String, Option<Spread>>,
    /// The paper's `μ*` ([`PAPER_MU_STAR`]).
    pub paper_mu_star: f64,
    /// The window of the bilinear fit.
    pub window: [f64; 2],
    /// The grid step.
    pub grid_step: f64,
    /// `--onset-threshold`.
    pub onset_threshold: f64,
}

/// The readings of the DEM's intact surface: name and its column of `sequence.csv`
/// (`None`: a file written before the column existed).
type Reading = (&'static str, fn(&SequenceRow) -> Option<f64>);
const READINGS: [Reading; 3] = [
    ("detached", |r| Some(r.shape.s_over_s0)),
    ("undamaged", |r| r.s_over_s0_undamaged),
    ("first_layer", |r| r.s_over_s0_first_layer),
];

/// The key of a level in `intact_levels`: its shortest decimal form (`0`, `0.01`), in
/// exponent form below 1e-4 (`1e-300`, not a key of 300 digits: issue 34).
pub fn level_key(level: f64) -> String {
    if level != 0.0 && level.abs() < 1e-4 {
        format!("{level:e}")
    } else {
        format!("{level}")
    }
}

/// μ* (A) of the pooled sequences by every reading of `S/S0` ([`READINGS`]), at level 0 and
/// at every level, into `b`.
fn by_definition(raw: &[Vec<SequenceRow>], p: &CompareParams, b: &mut BothWays) {
    let mut at0 = BTreeMap::new();
    let mut all = BTreeMap::new();
    for (name, col) in READINGS {
        let series: Option<Vec<ShapeSeries>> = raw
            .iter()
            .map(|rows| {
                let mut s = ShapeSeries::from_sequence(name, rows);
                for (row, r) in s.rows.iter_mut().zip(rows) {
                    row.shape.s_over_s0 = col(r)?;
                }
                Some(s)
            })
            .collect();
        let Some(series) = series else {
            b.intact_by_definition_none.insert(
                name.into(),
                format!("sequences.csv has no S_over_S0_{name} column (written before it existed): rerun the sweep"),
            );
            at0.insert(name.to_string(), None);
            continue;
        };
        at0.insert(name.to_string(), ensemble_mu_star_intact(&series).0);
        let per: BTreeMap<String, Option<MuStar>> = p
            .intact_levels
            .iter()
            .map(|&l| (level_key(l), ensemble_level_crossing(&series, l).0))
            .collect();
        all.insert(name.to_string(), per);
    }
    b.intact_by_definition = Some(at0);
    b.intact_by_definition_levels = Some(all);
}

/// The recorded series of a flow run directory (`which` = `csf` or `gcf`).
fn flow_series(dir: &Path, which: &str) -> Result<ShapeSeries, CompareError> {
    let path = dir.join(format!("{which}.csv"));
    if !path.exists() {
        return Err(InputError::new(
            format!("--{which}"),
            dir.display(),
            format!("no {which}.csv in it (a directory written by `attrition {which}`)"),
        )
        .into());
    }
    Ok(if which == "csf" {
        ShapeSeries::from_csf("default", &read_csv::<CsfRow>(&path)?)
    } else {
        ShapeSeries::from_gcf("default", &read_csv::<GcfRow>(&path)?)
    })
}

/// The μ at which the GCF's a, b, c face pairs vanish (`gcf_summary.json`), if recorded.
fn gcf_faces(dir: &Path) -> Option<[f64; 3]> {
    let text = std::fs::read_to_string(dir.join("gcf_summary.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    let f = &v["face_extinction_mu"];
    Some([f["a"].as_f64()?, f["b"].as_f64()?, f["c"].as_f64()?])
}

fn flow_mu_star(s: &ShapeSeries, g: &[f64], p: &CompareParams) -> BothWays {
    let mut b = BothWays::default();
    for &level in &p.intact_levels {
        let key = level_key(level);
        let m = level_crossing(s, level).map(|(m, step)| MuStar {
            value: m,
            err: step,
            err_is: "the recorded μ step across the crossing".into(),
        });
        if m.is_none() {
            b.intact_levels_none.insert(
                key.clone(),
                format!("S/S0 never falls to {level} in the run"),
            );
        }
        b.intact_levels.insert(key, m);
    }
    match first_rise(&s.column(|r| Some(r.shape.b_over_a)), p.onset_threshold) {
        Some((m, step)) => {
            b.onset = Some(MuStar {
                value: m,
                err: step,
                err_is: "the recorded μ step across the rise".into(),
            })
        }
        None => {
            b.onset_none = Some(format!(
                "b/a never exceeds its initial value by {} in the run",
                p.onset_threshold
            ))
        }
    }
    match mu_star_intact(s) {
        Some(m) => {
            // The resolution: the μ step to the row before.
            let k = s.rows.iter().position(|r| r.mu == m).unwrap_or(0);
            let step = if k > 0 { m - s.rows[k - 1].mu } else { 0.0 };
            b.intact = Some(MuStar {
                value: m,
                err: step,
                err_is: "the recorded μ step at the vanishing".into(),
            });
        }
        None => b.intact_none = Some("S/S0 never reaches 0 in the run".into()),
    }
    let pts = mean_b_over_a(std::slice::from_ref(s), g, 1);
    let hi = p.window;
    match bilinear_with_window(&pts, hi, WINDOW_MOVE) {
        Ok((v, w)) => {
            b.bilinear = Some(MuStar {
                value: v,
                err: w,
                err_is: format!(
                    "the change of the break when the window end {hi} moves by ± {WINDOW_MOVE}"
                ),
            })
        }
        Err(e) => b.bilinear_none = Some(e.to_string()),
    }
    b
}

fn dem_mu_star(series: &[ShapeSeries], g: &[f64], p: &CompareParams) -> BothWays {
    let mut b = BothWays::default();
    for &level in &p.intact_levels {
        let key = level_key(level);
        let (m, missing) = ensemble_level_crossing(series, level);
        if m.is_none() {
            b.intact_levels_none.insert(
                key.clone(),
                format!("no sequence fell to S/S0 = {level} ({missing} sequences)"),
            );
        }
        b.intact_levels.insert(key, m);
    }
    match ensemble_onset(series, g, p.onset_threshold, p.bootstrap, p.seed) {
        Ok(m) => b.onset = Some(m),
        Err(e) => b.onset_none = Some(e),
    }
    let (intact, missing) = ensemble_mu_star_intact(series);
    match intact {
        Some(mut m) => {
            if missing > 0 {
                m.err_is = format!(
                    "{} ({missing} sequences never lost their intact surface)",
                    m.err_is
                );
            }
            b.intact = Some(m)
        }
        None => {
            b.intact_none = Some(format!(
                "no sequence lost all of its intact surface ({missing})"
            ))
        }
    }
    match ensemble_mu_star_bilinear(series, g, p.window, WINDOW_MOVE, p.bootstrap, p.seed) {
        Ok(m) => b.bilinear = Some(m),
        Err(e) => b.bilinear_none = Some(e),
    }
    b
}

/// The DEM's points: every speed, and the abrasion speeds pooled; their `μ*` and the spread of
/// the abrasion speeds around the pooled curves go into `summary`. Returns the pooled series
/// and their rows.
fn dem_part(
    p: &CompareParams,
    groups: &[SpeedGroup],
    abrasion: &[f64],
    g: &[f64],
    points: &mut Vec<Point>,
    summary: &mut Summary,
) -> Result<(Vec<ShapeSeries>, Vec<Vec<SequenceRow>>), CompareError> {
    let mut pooled_series = Vec::new();
    let mut pooled_raw: Vec<Vec<SequenceRow>> = Vec::new();
    let mut per_speed_points: BTreeMap<usize, Vec<Vec<Point>>> = BTreeMap::new();
    for gr in groups {
        let label = format!("v0={:.2}", gr.v0);
        let series: Vec<ShapeSeries> = gr
            .sequences
            .iter()
            .map(|s| ShapeSeries::from_sequence(&label, s))
            .collect();
        let min_n = (series.len() / 2).max(1);
        for (k, q) in Quantity::ALL.iter().enumerate() {
            let pts = ensemble("dem", &label, &series, *q, g, min_n);
            if abrasion.contains(&gr.v0) {
                per_speed_points.entry(k).or_default().push(pts.clone());
            }
            points.extend(pts);
        }
        summary
            .mu_star_dem_speeds
            .insert(label, dem_mu_star(&series, g, p));
        if abrasion.contains(&gr.v0) {
            pooled_series.extend(series);
            pooled_raw.extend(gr.sequences.iter().cloned());
        }
    }
    if pooled_series.is_empty() {
        return Err(InputError::new(
            "--dem",
            p.dem.display(),
            "no speed of the sweep is in the abrasion phase",
        )
        .into());
    }
    let min_n = (pooled_series.len() / 2).max(1);
    for (k, q) in Quantity::ALL.iter().enumerate() {
        let pooled = ensemble("dem", "abrasion", &pooled_series, *q, g, min_n);
        let per = per_speed_points.get(&k).cloned().unwrap_or_default();
        summary
            .speed_independence
            .insert(q.name().into(), speed_independence(&per, &pooled));
        points.extend(pooled);
    }
    Ok((pooled_series, pooled_raw))
}

/// One comparison: every model on the grid, `μ*` of each, what was read.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The rows of `compare.csv`.
    pub points: Vec<Point>,
    /// `compare_summary.json`.
    pub summary: Summary,
    /// `params.toml`.
    pub resolved: Resolved,
    /// The μ at which the GCF's a, b, c face pairs vanish, if its run recorded them.
    pub gcf_faces: Option<[f64; 3]>,
    /// The pooled abrasion-phase DEM sequences.
    pub pooled: Vec<ShapeSeries>,
    /// The common grid.
    pub grid: Vec<f64>,
}

/// Compares the DEM sweep `rows` ([`CompareParams::read_sweep`]) with the flow runs in
/// `csf_dir` and `gcf_dir` (see [`CompareParams::flow_dir`]) under `p` (validated by the
/// caller, [`CompareParams::validate`]).
pub fn compare(
    p: &CompareParams,
    rows: &[SequenceRow],
    csf_dir: &Path,
    gcf_dir: &Path,
) -> Result<Comparison, CompareError> {
    let groups = group(rows);
    let abrasion = scaling_laws(&groups).abrasion;
    let csf = flow_series(csf_dir, "csf")?;
    let gcf = flow_series(gcf_dir, "gcf")?;
    let faces = gcf_faces(gcf_dir);
    let g = grid(p.grid_step, 1.0);
    let mut points: Vec<Point> = Vec::new();
    for q in Quantity::ALL {
        points.extend(ensemble(
            "csf",
            "default",
            std::slice::from_ref(&csf),
            q,
            &g,
            1,
        ));
        points.extend(ensemble(
            "gcf",
            "default",
            std::slice::from_ref(&gcf),
            q,
            &g,
            1,
        ));
    }
    let mut summary = Summary {
        mu_star: BTreeMap::new(),
        mu_star_dem_speeds: BTreeMap::new(),
        abrasion_speeds: abrasion.clone(),
        cleavage_speeds: groups
            .iter()
            .map(|g| g.v0)
            .filter(|v| !abrasion.contains(v))
            .collect(),
        speed_independence: BTreeMap::new(),
        paper_mu_star: PAPER_MU_STAR,
        window: [0.0, p.window],
        grid_step: p.grid_step,
        onset_threshold: p.onset_threshold,
    };
    summary
        .mu_star
        .insert("csf".into(), flow_mu_star(&csf, &g, p));
    summary
        .mu_star
        .insert("gcf".into(), flow_mu_star(&gcf, &g, p));
    let (pooled, pooled_raw) = dem_part(p, &groups, &abrasion, &g, &mut points, &mut summary)?;
    let mut dem = dem_mu_star(&pooled, &g, p);
    by_definition(&pooled_raw, p, &mut dem);
    summary.mu_star.insert("dem".into(), dem);
    let resolved = Resolved {
        csf: csf_dir.display().to_string(),
        gcf: gcf_dir.display().to_string(),
        dem: p.dem.display().to_string(),
        partial: p.partial,
        grid_step: p.grid_step,
        window: p.window,
        window_move: WINDOW_MOVE,
        bootstrap: p.bootstrap,
        seed: p.seed,
        intact_levels: p.intact_levels.clone(),
        onset_threshold: p.onset_threshold,
        abrasion_speeds: abrasion,
    };
    Ok(Comparison {
        points,
        summary,
        resolved,
        gcf_faces: faces,
        pooled,
        grid: g,
    })
}

impl Comparison {
    /// Writes `compare.csv`, `compare_summary.json` and `params.toml` into `out`.
    pub fn write(&self, out: &Path) -> Result<(), OutputError> {
        write_csv(&out.join("compare.csv"), &self.points)?;
        write_json(&out.join("compare_summary.json"), &self.summary)?;
        write_toml(&out.join("params.toml"), &self.resolved)
    }

    /// Draws `compare.png` into `out` ([`figure::plot`]).
    pub fn draw(&self, out: &Path) -> Result<(), OutputError> {
        figure::plot(
            &out.join("compare.png"),
            &self.points,
            &self.summary,
            self.gcf_faces,
        )
    }

    /// Draws `compare.png` of the comparison recorded in `dir` (its `compare.csv`,
    /// `compare_summary.json`, and the GCF face extinctions of the GCF run its `params.toml`
    /// names, relative to `base`, the directory the comparison ran in) into `png`, without
    /// comparing again: the same figure as [`Comparison::draw`] made when it ran.
    pub fn draw_recorded(dir: &Path, base: &Path, png: &Path) -> Result<(), OutputError> {
        let points: Vec<Point> = read_csv(&dir.join("compare.csv"))?;
        let summary: Summary = read_json(&dir.join("compare_summary.json"))?;
        let params = dir.join("params.toml");
        let resolved: Resolved =
            toml::from_str(&read_text(&params)?).map_err(|e| OutputError::Read {
                path: params.clone(),
                message: e.to_string(),
            })?;
        let faces = gcf_faces(&base.join(&resolved.gcf));
        figure::plot(png, &points, &summary, faces)
    }

    /// The summary as text: `μ*` of every model by every reading, the DEM per speed, the
    /// speed independence; the last line names `out`.
    pub fn report(&self, out: &Path) -> String {
        let s = &self.summary;
        let mut lines = vec![
            format!("μ* (paper: {PAPER_MU_STAR} for the DEM and the flows alike)"),
            format!(
                "model | intact surface S/S0 = 0 | bilinear break of b/a on [0, {}] | b/a onset (+{}) | S/S0 falls to",
                s.window[1], s.onset_threshold
            ),
        ];
        let line = |m: &str, b: &BothWays| {
            format!(
                "{m} | {} | {} | {} | {}",
                fmt(&b.intact, &b.intact_none),
                fmt(&b.bilinear, &b.bilinear_none),
                fmt(&b.onset, &b.onset_none),
                levels_text(b)
            )
        };
        for (m, b) in &s.mu_star {
            lines.push(line(m, b));
        }
        if let Some(d) = s
            .mu_star
            .get("dem")
            .and_then(|b| b.intact_by_definition.as_ref())
        {
            let text: Vec<String> = d
                .iter()
                .map(|(k, m)| match m {
                    Some(m) => format!("{k} {:.3} ± {:.3}", m.value, m.err),
                    None => format!("{k} none"),
                })
                .collect();
            lines.push(format!(
                "dem μ* (A) by the reading of S/S0: {}",
                text.join(", ")
            ));
        }
        for (m, b) in &s.mu_star_dem_speeds {
            lines.push(line(&format!("dem {m}"), b));
        }
        for (q, c) in &s.speed_independence {
            if let Some(c) = c {
                lines.push(format!(
                    "abrasion speeds against their pooled curve, {q}: rms deviation {:.4}, largest {:.4} at μ = {:.2} (mean standard error {:.4}, {} points)",
                    c.rms_deviation, c.max_deviation, c.max_at_mu, c.mean_err, c.points
                ));
            }
        }
        lines.push(format!("wrote {}", out.display()));
        lines.join("\n")
    }
}

fn fmt(m: &Option<MuStar>, none: &Option<String>) -> String {
    match m {
        Some(m) => format!("{:.3} ± {:.3}", m.value, m.err),
        None => format!("none ({})", none.as_deref().unwrap_or("")),
    }
}

fn levels_text(b: &BothWays) -> String {
    b.intact_levels
        .iter()
        .map(|(k, m)| match m {
            Some(m) => format!("{k}: {:.3} ± {:.3}", m.value, m.err),
            None => format!("{k}: none"),
        })
        .collect::<Vec<_>>()
        .join(", ")
}
