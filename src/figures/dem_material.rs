//! The DEM solid's studies (validation/dem): the calibration sweep (`dem_calibration.png`), the
//! stress–strain curves of the presets (`dem_stress_strain.png`), one compression test
//! (`dem compress`'s `compress.png`) and the sample's wall profile and beam counts (`dem
//! check --figures`'s `sample.png`), each drawn from the CSV and JSON the run wrote.

use super::{cell, Cells, Drawn};
use crate::io::plot::{Figure, Mark, Panel, Series};
use crate::io::{read_csv, OutputError};
use crate::studies::compress::{draw_compress, CompressLabel, CurvePoint};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// One run of the calibration sweep (`sweep.csv`, `tall.csv` of validation/dem/calibration).
struct Row {
    rf: f64,
    nub: f64,
    seed: u64,
    e: f64,
    nu: f64,
    s: f64,
    dtc: f64,
    /// Beam modulus E^b [GPa].
    eb: f64,
}

/// One plotted quantity: title, y label, accessor, Table 1 value and error (if any).
type Quantity = (
    &'static str,
    &'static str,
    fn(&Row) -> f64,
    Option<(f64, f64)>,
);

fn read_sweep(path: &Path) -> Result<Vec<Row>, OutputError> {
    let rows: Vec<Cells> = read_csv(path)?;
    rows.iter()
        .enumerate()
        .map(|(i, r)| {
            let f = |k: &str| cell(r, k, path, i);
            Ok(Row {
                rf: f("radius_factor")?,
                nub: f("beam_poisson")?,
                seed: f("seed")? as u64,
                e: f("E_GPa")?,
                nu: f("nu")?,
                s: f("strength_MPa")?,
                dtc: f("dt_crit")?,
                eb: f("beam_modulus_GPa")?,
            })
        })
        .collect()
}

/// `dem_calibration.png`: Young's modulus, Poisson ratio, strength and critical time step
/// against the beam radius factor `r_b / r`, from `DIR/sweep.csv` (and `DIR/tall.csv`, if
/// present, as points; only rows with E^b = 6 GPa), Table 1 (E = 7.4 ± 0.5 GPa, ν = 0.2,
/// 110 MPa) dashed.
pub fn draw_calibration(dir: &Path, png: &Path) -> Drawn {
    let rows: Vec<Row> = read_sweep(&dir.join("sweep.csv"))?
        .into_iter()
        .filter(|r| (r.eb - 6.0).abs() < 1e-9)
        .collect();
    let tall_path = dir.join("tall.csv");
    let tall = if tall_path.exists() {
        read_sweep(&tall_path)?
    } else {
        Vec::new()
    };
    // Groups: (beam Poisson ratio, seed) -> rows sorted by radius factor.
    let mut groups: BTreeMap<(u64, u64), Vec<&Row>> = BTreeMap::new();
    for r in &rows {
        groups
            .entry(((r.nub * 100.0).round() as u64, r.seed))
            .or_default()
            .push(r);
    }
    let xr = (0.45, 1.05);
    let quantities: [Quantity; 4] = [
        ("Young's modulus", "E [GPa]", |r| r.e, Some((7.4, 0.5))),
        ("Poisson ratio", "nu", |r| r.nu, Some((0.2, 0.0))),
        (
            "Strength (peak stress)",
            "sigma_c [MPa]",
            |r| r.s,
            Some((110.0, 0.0)),
        ),
        (
            "Critical time step (estimate)",
            "dt_crit [1e-8 s]",
            |r| r.dtc * 1e8,
            None,
        ),
    ];
    let mut panels = Vec::new();
    for (title, ylab, q, paper) in quantities {
        let mut series = Vec::new();
        for ((nub, seed), g) in groups.iter_mut() {
            g.sort_by(|a, b| a.rf.total_cmp(&b.rf));
            let pts: Vec<(f64, f64)> = g.iter().map(|r| (r.rf, q(r))).collect();
            let label = format!("beam nu = {:.2}, seed {seed}", *nub as f64 / 100.0);
            // The radius-factor sweeps (beam nu = 0.3) as lines; single settings as points.
            let (color, mark) = match (*nub, *seed) {
                (30, 1) => (3, Mark::LinePoints),
                (30, _) => (1, Mark::LinePoints),
                (20, _) => (4, Mark::Points),
                _ => (7, Mark::Points),
            };
            series.push(Series::line(label, pts, color).with_mark(mark));
        }
        if !tall.is_empty() {
            // Only the runs at Table 1's E^b = 6 GPa belong on these axes.
            let pts = tall
                .iter()
                .filter(|r| (r.eb - 6.0).abs() < 1e-9)
                .map(|r| (r.rf, q(r)))
                .collect();
            series.push(Series::points("tall sample H = 2W, seed 1", pts, 5));
        }
        if let Some((v, err)) = paper {
            series.push(
                Series::line("paper (Table 1)", vec![(xr.0, v), (xr.1, v)], 0)
                    .with_mark(Mark::Dashed),
            );
            if err > 0.0 {
                for (k, y) in [v - err, v + err].into_iter().enumerate() {
                    let lab = if k == 0 { "paper +- 0.5 GPa" } else { "" };
                    series.push(
                        Series::line(lab, vec![(xr.0, y), (xr.1, y)], 6).with_mark(Mark::Dashed),
                    );
                }
            }
        }
        panels.push(Panel {
            title: format!("{title}, random packing N = 2000"),
            x_label: "beam radius / particle radius (radius_factor)".into(),
            y_label: ylab.into(),
            series,
            x_range: Some(xr),
            ..Panel::default()
        });
    }
    Figure::new(panels, 2).write_png(png)?;
    Ok(vec![png.to_path_buf()])
}

/// (axial strain %, axial stress MPa, lateral strain %) of the curve in `path`.
fn curve(path: &Path) -> Result<Vec<(f64, f64, f64)>, OutputError> {
    let rows: Vec<CurvePoint> = read_csv(path)?;
    Ok(rows
        .iter()
        .map(|p| {
            (
                100.0 * p.strain,
                p.stress_pa / 1e6,
                100.0 * p.lateral_strain,
            )
        })
        .collect())
}

/// `dem_stress_strain.png`: axial stress and lateral strain of the middle third against the
/// axial strain for `DIR/{table1,calibrated}_{tall,impact}.csv` (copies of `compress.csv`),
/// Table 1 black dashed; tall (1:1:2) samples solid, the squat impact body dashed.
pub fn draw_stress_strain(dir: &Path, png: &Path) -> Drawn {
    let mut stress = Vec::new();
    let mut lateral = Vec::new();
    let mut eps_max: f64 = 0.0;
    for (color, preset) in [(0, "table1"), (3, "calibrated")] {
        for (shape, label, mark) in [
            ("tall", "tall 1:1:2", Mark::Line),
            ("impact", "squat impact body (dashed)", Mark::Dashed),
        ] {
            let path = dir.join(format!("{preset}_{shape}.csv"));
            if !path.exists() {
                continue;
            }
            let c = curve(&path)?;
            eps_max = c.iter().map(|p| p.0).fold(eps_max, f64::max);
            let name = format!("{preset}, {label}");
            stress.push(
                Series::line(name.clone(), c.iter().map(|p| (p.0, p.1)).collect(), color)
                    .with_mark(mark),
            );
            lateral.push(
                Series::line(name, c.iter().map(|p| (p.0, p.2)).collect(), color).with_mark(mark),
            );
        }
    }
    let black = 20;
    use crate::paper::table1::{POISSON_RATIO, STRENGTH, YOUNGS_MODULUS};
    stress.push(
        Series::line(
            format!(
                "Table 1: E = {} GPa to {} MPa (black dashed)",
                YOUNGS_MODULUS / 1e9,
                STRENGTH / 1e6
            ),
            vec![
                (0.0, 0.0),
                (100.0 * STRENGTH / YOUNGS_MODULUS, STRENGTH / 1e6),
            ],
            black,
        )
        .with_mark(Mark::Dashed),
    );
    lateral.push(
        Series::line(
            format!("Table 1: ν = {POISSON_RATIO} (black dashed)"),
            vec![(0.0, 0.0), (eps_max, POISSON_RATIO * eps_max)],
            black,
        )
        .with_mark(Mark::Dashed),
    );
    let panels = vec![
        Panel {
            title: "Compression, N = 2,000: axial stress".into(),
            x_label: "axial strain [%]".into(),
            y_label: "axial stress [MPa]".into(),
            series: stress,
            ..Panel::default()
        },
        Panel {
            title: "Lateral strain of the middle third (slope = ν)".into(),
            x_label: "axial strain [%]".into(),
            y_label: "lateral strain [%]".into(),
            series: lateral,
            ..Panel::default()
        },
    ];
    Figure::new(panels, 2).write_png(png)?;
    Ok(vec![png.to_path_buf()])
}

/// [`draw_compress`] from a `dem compress` directory: `DIR/compress.csv` and
/// `DIR/compress_summary.json`.
pub fn draw_compress_dir(dir: &Path, png: &Path) -> Drawn {
    let curve: Vec<CurvePoint> = read_csv(&dir.join("compress.csv"))?;
    let sp = dir.join("compress_summary.json");
    let s: serde_json::Value = crate::io::read_json(&sp)?;
    let num = |k: &str| {
        s.get(k)
            .and_then(serde_json::Value::as_f64)
            .ok_or_else(|| OutputError::Read {
                path: sp.clone(),
                message: format!("no number '{k}'"),
            })
    };
    let label = CompressLabel {
        preset: s.get("preset").and_then(|v| v.as_str()).map(String::from),
        youngs_modulus_gpa: num("youngs_modulus_gpa")?,
        strength_mpa: num("strength_mpa")?,
        poisson_ratio: num("poisson_ratio")?,
        particles: num("particles")? as usize,
        height_over_width: num("height_over_width").ok(),
    };
    draw_compress(&curve, &label, png)
}

/// A row of `dem check --figures`'s `sample_profile.csv`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ProfileRow {
    /// Distance to the nearest wall / ⟨d⟩.
    pub wall_distance_rel: f64,
    /// Local solid fraction.
    pub solid_fraction: f64,
    /// Grid points averaged at this distance.
    pub grid_points: usize,
}

/// A row of `dem check --figures`'s `sample_beams.csv`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BeamCountRow {
    /// Beams of a particle.
    pub beams: usize,
    /// Fraction of the particles at least 2⟨d⟩ from every wall with this many beams.
    pub interior_fraction: f64,
    /// Fraction of the outer-layer particles (within ⟨d⟩ of a wall) with this many beams.
    pub outer_fraction: f64,
}

/// `dem check --figures`'s `sample.png`: the solid fraction against the distance to the
/// nearest wall (`nominal`: the whole box's) and the beams-per-particle distribution.
pub fn draw_sample(
    rows: &[ProfileRow],
    hist: &[BeamCountRow],
    particles: usize,
    nominal: f64,
    png: &Path,
) -> Drawn {
    let p1 = Panel {
        title: format!("Solid fraction near the walls (N = {})", particles),
        x_label: "distance to the nearest wall / <d>".into(),
        y_label: "solid fraction".into(),
        series: vec![
            Series::line(
                "local solid fraction",
                rows.iter()
                    .map(|r| (r.wall_distance_rel, r.solid_fraction))
                    .collect(),
                0,
            ),
            Series::line(
                format!("whole box {nominal:.3}"),
                vec![(0.0, nominal), (4.0, nominal)],
                1,
            )
            .with_mark(Mark::Dashed),
        ],
        y_range: Some((0.0, 1.0)),
        ..Panel::default()
    };
    let p2 = Panel {
        title: "Beams per particle".into(),
        x_label: "beams of a particle".into(),
        y_label: "fraction of particles".into(),
        series: vec![
            Series::line(
                "interior (>= 2<d> from walls)",
                hist.iter()
                    .map(|r| (r.beams as f64, r.interior_fraction))
                    .collect(),
                0,
            )
            .with_mark(Mark::LinePoints),
            Series::line(
                "outer layer (< <d> from a wall)",
                hist.iter()
                    .map(|r| (r.beams as f64, r.outer_fraction))
                    .collect(),
                2,
            )
            .with_mark(Mark::LinePoints),
        ],
        ..Panel::default()
    };
    Figure::new(vec![p1, p2], 2).write_png(png)?;
    Ok(vec![png.to_path_buf()])
}
