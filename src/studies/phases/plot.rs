//! The figures of `attrition dem phases`, drawn from its files alone (`--replot`,
//! `attrition figures`): `phases.png` (the largest and second fragment against `v0 / v_f`) and
//! `fragments.png` (the fragment mass distribution above `v_f`).

use super::{HistogramRow, PhasesSummary};
use crate::analysis::phase_diagram::mean_curve;
use crate::dem::impact::row::ImpactRow;
use crate::io::plot::{Figure, Mark, Panel, Series};
use crate::io::{read_csv, OutputError};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a figure of a phase diagram could not be drawn.
#[derive(Debug, Error)]
pub enum DrawError {
    /// A file could not be read or a figure written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// `phases_summary.json` is missing or unreadable.
    #[error("cannot read {}", path.display())]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// `phases_summary.json` is not a summary.
    #[error("{} is corrupt", path.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: serde_json::Error,
    },
}

/// Draws `DIR/fragments.png` from `DIR/fragment_histogram.csv` alone: the fragment mass
/// distribution per speed above `v_f`, log–log. Nothing is drawn when it is empty.
fn plot_fragments(dir: &Path, png: &Path) -> Result<bool, OutputError> {
    let path = dir.join("fragment_histogram.csv");
    if !path.exists() {
        return Ok(false);
    }
    let rows: Vec<HistogramRow> = read_csv(&path)?;
    let mut speeds: Vec<f64> = rows.iter().map(|r| r.v0).collect();
    speeds.dedup();
    if speeds.is_empty() {
        return Ok(false);
    }
    let series: Vec<Series> = speeds
        .iter()
        .enumerate()
        .map(|(k, &v0)| {
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.v0 == v0 && r.count > 0)
                .map(|r| ((r.m_lo * r.m_hi).sqrt(), r.density))
                .collect();
            Series::line(format!("v0 = {v0:.0} m/s"), pts, k).with_mark(Mark::LinePoints)
        })
        .collect();
    let dens = rows.iter().filter(|r| r.count > 0).map(|r| r.density);
    let (dmin, dmax) = dens.fold((f64::INFINITY, 0.0f64), |(a, b), d| (a.min(d), b.max(d)));
    // Three empty decades on top for the legend (upper left), clear of the data.
    let y_range = (dmax > 0.0).then(|| (dmin / 3.0, dmax * 1e3));
    let x_lo = rows.iter().map(|r| r.m_lo).fold(f64::INFINITY, f64::min);
    let panel = Panel {
        title: "fragment mass distribution above v_f".into(),
        x_range: Some((x_lo, 1.0)),
        y_range,
        x_label: "fragment mass m / M".into(),
        y_label: "fragments per impact per unit m".into(),
        series,
        log_x: true,
        log_y: true,
        ..Panel::default()
    };
    Figure::new(vec![panel], 1).write_png(png)?;
    Ok(true)
}

/// Draws `DIR/phases.png` from `DIR/phases.csv` and `DIR/phases_summary.json` alone (and
/// `DIR/fragments.png` from `DIR/fragment_histogram.csv`).
pub fn plot(dir: &Path) -> Result<(), DrawError> {
    draw(dir, &dir.join("phases.png"), &dir.join("fragments.png"))?;
    Ok(())
}

/// Draws the phase diagram of the `dem phases` directory `dir` into `phases_png` and, when
/// `dir` holds a fragment histogram, the fragment mass distribution into `fragments_png`;
/// returns the files written.
pub fn draw(
    dir: &Path,
    phases_png: &Path,
    fragments_png: &Path,
) -> Result<Vec<PathBuf>, DrawError> {
    let mut out = Vec::new();
    if plot_fragments(dir, fragments_png)? {
        out.push(fragments_png.to_path_buf());
    }
    let rows: Vec<ImpactRow> = read_csv(&dir.join("phases.csv"))?;
    let sp = dir.join("phases_summary.json");
    let text = std::fs::read_to_string(&sp).map_err(|source| DrawError::Unreadable {
        path: sp.clone(),
        source,
    })?;
    let s: PhasesSummary =
        serde_json::from_str(&text).map_err(|source| DrawError::Corrupt { path: sp, source })?;
    let vf = s.v_f.value;
    let c = mean_curve(&rows);
    let x: Vec<f64> = c.v0.iter().map(|v| v / vf).collect();
    let mut vlines = vec![(1.0, "v_f".to_string())];
    if let Some(r) = s.va_over_vf {
        vlines.push((r.value, "v_a".into()));
    }
    vlines.push((crate::paper::VA_OVER_VF, "paper v_a".into()));
    // Room on the left for the legend (upper left), clear of the data and the line labels.
    let xmin = x
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .min(crate::paper::VA_OVER_VF)
        / 8.0;
    let xmax = x.iter().copied().fold(0.0, f64::max).max(1.0) * 1.3;
    let title = format!(
        "N = {}: v_f = {:.1} m/s{}",
        s.particles,
        vf,
        s.va_over_vf
            .map(|r| format!(", v_a/v_f = {:.3} ± {:.3}", r.value, r.err))
            .unwrap_or_default()
    );
    let p1 = Panel {
        title,
        x_label: "v0 / v_f".into(),
        y_label: "largest fragment m_1st".into(),
        series: vec![
            Series::line(
                "<m_1st>",
                x.iter().copied().zip(c.m_1st.iter().copied()).collect(),
                0,
            )
            .with_mark(Mark::LinePoints),
            Series::points(
                "each impact",
                rows.iter().map(|r| (r.v0 / vf, r.m_1st)).collect(),
                3,
            ),
        ],
        x_range: Some((xmin, xmax)),
        y_range: Some((0.0, 1.05)),
        log_x: true,
        vlines: vlines.clone(),
        ..Panel::default()
    };
    let p2 = Panel {
        title: "second largest fragment".into(),
        x_label: "v0 / v_f".into(),
        y_label: "m_2nd".into(),
        series: vec![
            Series::line(
                "<m_2nd>",
                x.iter().copied().zip(c.m_2nd.iter().copied()).collect(),
                1,
            )
            .with_mark(Mark::LinePoints),
            Series::points(
                "each impact",
                rows.iter().map(|r| (r.v0 / vf, r.m_2nd)).collect(),
                3,
            ),
        ],
        x_range: Some((xmin, xmax)),
        log_x: true,
        vlines,
        ..Panel::default()
    };
    Figure::new(vec![p1, p2], 1).write_png(phases_png)?;
    out.push(phases_png.to_path_buf());
    Ok(out)
}
