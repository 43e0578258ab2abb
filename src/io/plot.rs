//! PNG figures with plotters and an embedded DejaVu font (a fresh machine has no system
//! fonts, and plotters' `ttf` feature is off).
//!
//! A figure is a grid of [`Panel`]s, each a set of [`Series`] drawn as lines or points, with
//! optional vertical markers (e.g. where a face pair vanishes). Log axes are drawn by plotting
//! `log10` of the data with tick labels in the original values. Written atomically.

use super::atomic::{commit_temp, ensure_parent, temp_path};
use super::OutputError;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

static FONTS: Once = Once::new();

/// Registers the embedded DejaVu Sans as plotters' `sans-serif` family (idempotent).
pub fn register_fonts() {
    FONTS.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Italic,
            dejavu::sans::oblique(),
        );
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Oblique,
            dejavu::sans::oblique(),
        );
    });
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mark {
    /// A polyline through the points.
    Line,
    /// A dashed polyline.
    Dashed,
    /// Filled circles.
    Points,
    /// A polyline with circles on the points.
    LinePoints,
}

/// One named data series.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label (empty: not in the legend).
    pub label: String,
    /// The data.
    pub points: Vec<(f64, f64)>,
    /// How to draw it.
    pub mark: Mark,
    /// Palette index (plotters' `Palette99`).
    pub color: usize,
    /// Error bars: the half-width of each point's bar in y (empty: none; else one per point).
    pub y_err: Vec<f64>,
}

impl Series {
    /// A line series.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>, color: usize) -> Self {
        Self {
            label: label.into(),
            points,
            mark: Mark::Line,
            color,
            y_err: Vec::new(),
        }
    }

    /// A point series.
    pub fn points(label: impl Into<String>, points: Vec<(f64, f64)>, color: usize) -> Self {
        Self {
            label: label.into(),
            points,
            mark: Mark::Points,
            color,
            y_err: Vec::new(),
        }
    }

    /// Same series with error bars `y ± err` (one per point; a non-finite or zero error draws
    /// no bar).
    pub fn with_errors(mut self, err: Vec<f64>) -> Self {
        self.y_err = err;
        self
    }

    /// Same series with another mark.
    pub fn with_mark(mut self, mark: Mark) -> Self {
        self.mark = mark;
        self
    }
}

/// One chart in a figure.
/// Where a panel's legend sits (inside the plotting area): put it where the data leave room.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendAt {
    /// Upper left corner (the default).
    #[default]
    UpperLeft,
    /// Upper right corner.
    UpperRight,
    /// Lower left corner.
    LowerLeft,
    /// Lower right corner.
    LowerRight,
}

#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Caption above the chart.
    pub title: String,
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// Fixed x range (default: the data's).
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range (default: the data's, padded).
    pub y_range: Option<(f64, f64)>,
    /// Logarithmic x axis (non-positive x are dropped).
    pub log_x: bool,
    /// Logarithmic y axis (non-positive y are dropped).
    pub log_y: bool,
    /// Vertical markers: x position and label.
    pub vlines: Vec<(f64, String)>,
    /// Where the legend goes.
    pub legend: LegendAt,
}

/// A grid of panels written to one PNG.
#[derive(Debug, Clone)]
pub struct Figure {
    /// The panels, row by row.
    pub panels: Vec<Panel>,
    /// Number of columns.
    pub columns: usize,
    /// Size of one panel in pixels.
    pub panel_size: (u32, u32),
}

impl Figure {
    /// A figure of `panels` in `columns` columns of 640 × 480 pixel panels.
    pub fn new(panels: Vec<Panel>, columns: usize) -> Self {
        Self {
            panels,
            columns: columns.max(1),
            panel_size: (640, 480),
        }
    }

    /// Draws the figure to `path` (PNG), atomically.
    pub fn write_png(&self, path: &Path) -> Result<(), OutputError> {
        register_fonts();
        ensure_parent(path)?;
        let err = |e: String| OutputError::Plot {
            path: path.to_path_buf(),
            message: e,
        };
        let cols = self.columns.min(self.panels.len().max(1));
        let rows = self.panels.len().div_ceil(cols).max(1);
        let size = (
            self.panel_size.0 * cols as u32,
            self.panel_size.1 * rows as u32,
        );
        let tmp = temp_path(path);
        {
            let root = BitMapBackend::new(&tmp, size).into_drawing_area();
            root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
            let areas = root.split_evenly((rows, cols));
            for (panel, area) in self.panels.iter().zip(areas.iter()) {
                draw_panel(area, panel).map_err(|e| err(e.to_string()))?;
            }
            root.present().map_err(|e| err(e.to_string()))?;
        }
        commit_temp(&tmp, path)
    }
}

fn transform(v: f64, log: bool) -> Option<f64> {
    if log {
        (v > 0.0 && v.is_finite()).then(|| v.log10())
    } else {
        v.is_finite().then_some(v)
    }
}

fn data_range(vals: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    let p = if span > 0.0 {
        pad * span
    } else {
        0.05 * lo.abs().max(1e-12)
    };
    (lo - p, hi + p)
}

fn tick_label(v: f64, log: bool) -> String {
    if log {
        let x = 10f64.powf(v);
        if (v - v.round()).abs() < 1e-9 {
            format!("{x:.0e}")
        } else {
            format!("{x:.2e}")
        }
    } else if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e4) {
        format!("{v:.1e}")
    } else {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" {
            "0".into()
        } else {
            s.to_string()
        }
    }
}

/// The points of every series on the plotted (possibly log10) axes; points that a log axis
/// cannot show (≤ 0, not finite) are dropped.
fn transformed_points(panel: &Panel) -> Vec<Vec<(f64, f64)>> {
    panel
        .series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .filter_map(|&(x, y)| {
                    Some((transform(x, panel.log_x)?, transform(y, panel.log_y)?))
                })
                .collect()
        })
        .collect()
}

/// The error bars of every series on the plotted axes: (x, y − err, y + err); on a log y axis
/// a bar reaching below zero is cut at a tenth of its point.
fn transformed_bars(panel: &Panel) -> Vec<Vec<(f64, f64, f64)>> {
    panel
        .series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .zip(&s.y_err)
                .filter(|(_, e)| e.is_finite() && **e > 0.0)
                .filter_map(|(&(x, y), &e)| {
                    let lo = if panel.log_y && y - e <= 0.0 {
                        0.1 * y
                    } else {
                        y - e
                    };
                    Some((
                        transform(x, panel.log_x)?,
                        transform(lo, panel.log_y)?,
                        transform(y + e, panel.log_y)?,
                    ))
                })
                .collect()
        })
        .collect()
}

/// The x and y ranges on the plotted axes: the panel's, else the data's and the error bars'
/// (y padded by 5 %); an empty x range is widened to one unit.
fn axis_ranges(
    panel: &Panel,
    pts: &[Vec<(f64, f64)>],
    bars: &[Vec<(f64, f64, f64)>],
) -> ((f64, f64), (f64, f64)) {
    let (x0, x1) = match panel.x_range {
        Some((a, b)) => (
            transform(a, panel.log_x).unwrap_or(0.0),
            transform(b, panel.log_x).unwrap_or(1.0),
        ),
        None => data_range(pts.iter().flatten().map(|p| p.0), 0.0),
    };
    let (y0, y1) = match panel.y_range {
        Some((a, b)) => (
            transform(a, panel.log_y).unwrap_or(0.0),
            transform(b, panel.log_y).unwrap_or(1.0),
        ),
        None => data_range(
            pts.iter()
                .flatten()
                .map(|p| p.1)
                .chain(bars.iter().flatten().flat_map(|b| [b.1, b.2])),
            0.05,
        ),
    };
    let (x0, x1) = if x1 > x0 {
        (x0, x1)
    } else {
        (x0 - 0.5, x0 + 0.5)
    };
    ((x0, x1), (y0, y1))
}

/// The label row (0..4) of each vertical marker: labels of markers closer than 12 % of the x
/// span `x_span` to the previous one drop one row (up to four rows) so they do not overlap;
/// isolated markers keep the top row.
fn vline_label_rows(panel: &Panel, x_span: f64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..panel.vlines.len()).collect();
    order.sort_by(|&i, &j| panel.vlines[i].0.total_cmp(&panel.vlines[j].0));
    let mut row = vec![0usize; panel.vlines.len()];
    for w in 1..order.len() {
        let (prev, cur) = (order[w - 1], order[w]);
        let close = match (
            transform(panel.vlines[prev].0, panel.log_x),
            transform(panel.vlines[cur].0, panel.log_x),
        ) {
            (Some(a), Some(b)) => (b - a).abs() < 0.12 * x_span,
            _ => false,
        };
        row[cur] = if close { (row[prev] + 1) % 4 } else { 0 };
    }
    row
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
) -> Result<(), Box<dyn std::error::Error + 'static>>
where
    DB::ErrorType: 'static,
{
    let pts = transformed_points(panel);
    let bars = transformed_bars(panel);
    let ((x0, x1), (y0, y1)) = axis_ranges(panel, &pts, &bars);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let (lx, ly) = (panel.log_x, panel.log_y);
    let xf = move |v: &f64| tick_label(*v, lx);
    let yf = move |v: &f64| tick_label(*v, ly);
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let row = vline_label_rows(panel, x1 - x0);
    for (k, (x, label)) in panel.vlines.iter().enumerate() {
        if let Some(xv) = transform(*x, panel.log_x) {
            let style = ShapeStyle::from(&RGBColor(120, 120, 120)).stroke_width(1);
            chart.draw_series(DashedLineSeries::new(vec![(xv, y0), (xv, y1)], 6, 4, style))?;
            chart.draw_series(std::iter::once(Text::new(
                label.clone(),
                (xv, y1 - (0.04 + 0.06 * row[k] as f64) * (y1 - y0)),
                ("sans-serif", 13).into_font().color(&RGBColor(80, 80, 80)),
            )))?;
        }
    }
    let mut any_label = false;
    for (s, (data, bar)) in panel.series.iter().zip(pts.into_iter().zip(bars)) {
        let color = Palette99::pick(s.color).to_rgba();
        let style = ShapeStyle::from(&color).stroke_width(2);
        chart.draw_series(bar.into_iter().map(|(x, lo, hi)| {
            PathElement::new(
                vec![(x, lo), (x, hi)],
                ShapeStyle::from(&color).stroke_width(1),
            )
        }))?;
        let anno = match s.mark {
            Mark::Line => chart.draw_series(LineSeries::new(data, style))?,
            Mark::Dashed => chart.draw_series(DashedLineSeries::new(data, 8, 5, style))?,
            Mark::Points => chart.draw_series(
                data.into_iter()
                    .map(|p| Circle::new(p, 3, ShapeStyle::from(&color).filled())),
            )?,
            Mark::LinePoints => {
                chart.draw_series(LineSeries::new(data.clone(), style))?;
                chart.draw_series(
                    data.into_iter()
                        .map(|p| Circle::new(p, 3, ShapeStyle::from(&color).filled())),
                )?
            }
        };
        if !s.label.is_empty() {
            any_label = true;
            anno.label(s.label.clone()).legend(move |(x, y)| {
                PathElement::new(
                    vec![(x, y), (x + 18, y)],
                    ShapeStyle::from(&color).stroke_width(2),
                )
            });
        }
    }
    if any_label {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .position(match panel.legend {
                LegendAt::UpperLeft => SeriesLabelPosition::UpperLeft,
                LegendAt::UpperRight => SeriesLabelPosition::UpperRight,
                LegendAt::LowerLeft => SeriesLabelPosition::LowerLeft,
                LegendAt::LowerRight => SeriesLabelPosition::LowerRight,
            })
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_a_png_with_text() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f.png");
        let s: Vec<(f64, f64)> = (0..50)
            .map(|i| (i as f64 / 49.0, (i as f64 / 7.0).sin()))
            .collect();
        let fig = Figure::new(
            vec![
                Panel {
                    title: "sine".into(),
                    x_label: "μ".into(),
                    y_label: "y".into(),
                    series: vec![Series::line("sin", s.clone(), 0)],
                    vlines: vec![(0.34, "μ*".into())],
                    ..Default::default()
                },
                Panel {
                    title: "log".into(),
                    log_x: true,
                    log_y: true,
                    series: vec![Series::points("", vec![(1e-3, 1.0), (1.0, 1e-4)], 1)],
                    ..Default::default()
                },
            ],
            2,
        );
        fig.write_png(&p).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
