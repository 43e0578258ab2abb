//! The DEM's speed against accuracy over the body size (validation/dem/work_precision,
//! written by `examples/dem_work_precision.rs`): `dem_work_precision.png`, μ* both ways, the
//! late axis ratios and v_f against N and against the one-core cost of a sequence, drawn from
//! `work_precision.csv`.

use crate::io::plot::{Figure, LegendAt, Mark, Panel, Series};
use crate::io::read_csv;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The abrasion-phase speeds of the study [m/s] (the sweeps' v0 = 17.37 · 1.2915^k).
pub const SPEEDS: [f64; 3] = [22.43635875231176, 28.98043719415294, 37.433246153532224];

/// One (N, v0) of `work_precision.csv`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Row {
    pub particles: usize,
    pub v0: f64,
    pub mu_star_intact: Option<f64>,
    pub mu_star_intact_err: Option<f64>,
    pub mu_star_bilinear: Option<f64>,
    pub mu_star_bilinear_err: Option<f64>,
    pub late_c_over_a: Option<f64>,
    /// Standard error of `late_c_over_a` over the sequences.
    #[serde(default)]
    pub late_c_over_a_err: Option<f64>,
    pub late_b_over_a: Option<f64>,
    /// Standard error of `late_b_over_a` over the sequences.
    #[serde(default)]
    pub late_b_over_a_err: Option<f64>,
    pub v_f: Option<f64>,
    pub v_f_err: Option<f64>,
    /// One-core seconds of one 400-impact sequence at this speed (mean over sequences).
    pub sequence_seconds: f64,
    pub sequences: usize,
}

/// [`draw`] from `work_precision.csv`.
pub fn draw_csv(csv: &Path, png: &Path) -> super::Drawn {
    let rows: Vec<Row> = read_csv(csv)?;
    draw(&rows, png)
}

/// Draws `dem_work_precision.png`: each quantity against N and against the cost, one line per
/// speed, with error bars (one standard error) where the row has one.
pub fn draw(rows: &[Row], png: &Path) -> super::Drawn {
    // (value, standard error; NaN where the study has none).
    type Get = fn(&Row) -> Option<(f64, f64)>;
    let quantities: [(&str, Get); 5] = [
        ("μ* (A): S/S0 = 0", |r| {
            r.mu_star_intact
                .map(|v| (v, r.mu_star_intact_err.unwrap_or(f64::NAN)))
        }),
        ("μ* (B): bilinear b/a", |r| {
            r.mu_star_bilinear
                .map(|v| (v, r.mu_star_bilinear_err.unwrap_or(f64::NAN)))
        }),
        ("late c/a", |r| {
            r.late_c_over_a
                .map(|v| (v, r.late_c_over_a_err.unwrap_or(f64::NAN)))
        }),
        ("late b/a", |r| {
            r.late_b_over_a
                .map(|v| (v, r.late_b_over_a_err.unwrap_or(f64::NAN)))
        }),
        ("v_f [m/s]", |r| {
            r.v_f.map(|v| (v, r.v_f_err.unwrap_or(f64::NAN)))
        }),
    ];
    // Room (a factor 2) at both ends, so that no point or bar sits on the frame.
    let span = |xs: Vec<f64>| {
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = xs.iter().copied().fold(0.0, f64::max);
        if lo.is_finite() && hi > 0.0 {
            (lo / 2.0, hi * 2.0)
        } else {
            (1.0, 10.0)
        }
    };
    let size = span(rows.iter().map(|r| r.particles as f64).collect());
    let cost = span(rows.iter().map(|r| r.sequence_seconds).collect());
    let mut panels = Vec::new();
    for (name, get) in quantities {
        for by_cost in [false, true] {
            let series: Vec<Series> = SPEEDS
                .iter()
                .enumerate()
                .filter(|(k, _)| name != "v_f [m/s]" || *k == 0)
                .map(|(k, &v)| {
                    let (pts, err): (Vec<(f64, f64)>, Vec<f64>) = rows
                        .iter()
                        .filter(|r| r.v0 == v)
                        .filter_map(|r| {
                            let x = if by_cost {
                                r.sequence_seconds
                            } else {
                                r.particles as f64
                            };
                            get(r).map(|(y, e)| ((x, y), e))
                        })
                        .unzip();
                    let label = if name == "v_f [m/s]" {
                        "v_f".to_string()
                    } else {
                        format!("v0 = {v:.1} m/s")
                    };
                    Series::line(label, pts, k)
                        .with_mark(Mark::LinePoints)
                        .with_errors(err)
                })
                .collect();
            panels.push(Panel {
                title: format!("{name} against {}", if by_cost { "cost" } else { "size" }),
                x_label: if by_cost {
                    "one-core seconds per 400-impact sequence".into()
                } else {
                    "particles N".into()
                },
                y_label: name.into(),
                series,
                log_x: true,
                x_range: Some(if by_cost { cost } else { size }),
                legend: LegendAt::LowerRight,
                ..Panel::default()
            });
        }
    }
    Figure::new(panels, 2).write_png(png)?;
    Ok(vec![png.to_path_buf()])
}
