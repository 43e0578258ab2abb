//! The figures of the comparison, drawn from its rows ([`super::Point`]) and its summary:
//! `compare.png` ([`plot`]) and, with the fit, `compare_fit.png` ([`plot_fit`]).

use super::{Point, Quantity, Summary, PAPER_MU_STAR};
use crate::compare::fit::{FitResult, Member};
use crate::io::plot::{Figure, LegendAt, Mark, Panel, Series};
use crate::io::OutputError;
use std::path::Path;

/// `compare_fit.png`: c/a, b/a, R, S/S0 on one μ axis — the DEM pooled ± s.e., the best-fit
/// flow `V = K^P` (interpolated in P), the GCF (P = 1).
pub fn plot_fit(
    path: &Path,
    points: &[Point],
    members: &[Member],
    r: &FitResult,
    g: &[f64],
) -> Result<(), OutputError> {
    let panels = crate::compare::fit::FIT_QUANTITIES
        .iter()
        .map(|&q| {
            let dem = curve(points, "dem", "abrasion", q);
            let mut series = vec![Series::line(
                "DEM, abrasion speeds pooled ± s.e.",
                dem.iter().map(|p| (p.0, p.1)).collect(),
                20,
            )
            .with_mark(Mark::LinePoints)];
            for sign in [-1.0, 1.0] {
                series.push(Series::line(
                    "",
                    dem.iter().map(|p| (p.0, p.1 + sign * p.2)).collect(),
                    20,
                ));
            }
            let best: Vec<(f64, f64)> = g
                .iter()
                .filter_map(|&mu| {
                    crate::compare::fit::family_value(members, q, mu, r.best_on_range)
                        .map(|y| (mu, y))
                })
                .collect();
            series.push(Series::line(
                match r.p.estimate() {
                    Some(e) => format!("V = K^P, best P = {:.2} ± {:.2}", e.value, e.err),
                    None => format!("V = K^P, P not determined ({:.2} drawn)", r.best_on_range),
                },
                best,
                3,
            ));
            let gcf = curve(points, "gcf", "default", q);
            series.push(
                Series::line("GCF (P = 1)", gcf.iter().map(|p| (p.0, p.1)).collect(), 1)
                    .with_mark(Mark::Dashed),
            );
            Panel {
                title: format!("{}: the DEM and the best-fit flow", q.name()),
                x_label: "relative abraded mass μ = 1 − m_r".into(),
                y_label: q.name().into(),
                series,
                x_range: Some((0.0, 1.0)),
                legend: if q == Quantity::SOverS0 {
                    LegendAt::UpperRight
                } else {
                    LegendAt::LowerRight
                },
                ..Panel::default()
            }
        })
        .collect();
    Figure::new(panels, 2).write_png(path)
}

/// The series of `(model, variant)` for quantity `q`: (μ, value, err) on the grid.
fn curve(points: &[Point], m: &str, v: &str, q: Quantity) -> Vec<(f64, f64, f64)> {
    points
        .iter()
        .filter(|p| p.model == m && p.variant == v && p.quantity == q)
        .map(|p| (p.mu, p.value, p.err))
        .collect()
}

/// `compare.png`, three rows on one μ axis [0, 1]: b/a and R of the abrasion phase (the DEM
/// pooled with its standard-error band and each abrasion speed dashed, the GCF, the CSF, μ*
/// (B) of each marked with its value); S/S0 (μ* (A) of each, the GCF's face extinctions:
/// Hamilton's finite lifetime of the flat faces) and c/a; the DEM's cleavage speeds apart (b/a,
/// R: no smooth evolution). Legends sit where the curves leave room (below the rising ratios);
/// the S/S0 panel, whose curves fill its corners, takes its colours from the others.
pub fn plot(
    path: &Path,
    points: &[Point],
    s: &Summary,
    gcf_faces: Option<[f64; 3]>,
) -> Result<(), OutputError> {
    let speed = |v: f64| format!("v0={v:.2}");
    // Colours: one per model and speed, the same in every panel.
    // Palette99: 0 red, 1 green, 3.. the speeds; 20 is black.
    let (c_dem, c_gcf, c_csf) = (20, 1, 0);
    let speed_color = |k: usize| 3 + k;
    let flows = [("gcf", c_gcf), ("csf", c_csf)];
    let value_line = |pts: &[(f64, f64, f64)]| pts.iter().map(|p| (p.0, p.1)).collect::<Vec<_>>();
    let with_band = |out: &mut Vec<Series>, pts: &[(f64, f64, f64)], label: &str, color: usize| {
        out.push(Series::line(label, value_line(pts), color).with_mark(Mark::LinePoints));
        for sign in [-1.0, 1.0] {
            let band = pts.iter().map(|p| (p.0, p.1 + sign * p.2)).collect();
            out.push(Series::line("", band, color));
        }
    };
    let mark = |m: &str, intact: bool| -> Option<(f64, String)> {
        let b = s.mu_star.get(m)?;
        let x = if intact { &b.intact } else { &b.bilinear };
        x.as_ref().map(|x| (x.value, format!("{m} {:.2}", x.value)))
    };
    let paper = (PAPER_MU_STAR, format!("paper {PAPER_MU_STAR}"));
    let abrasion_panel = |q: Quantity, labels: bool| -> Panel {
        let mut series = Vec::new();
        let pooled = curve(points, "dem", "abrasion", q);
        if !pooled.is_empty() {
            let l = if labels {
                "DEM, abrasion speeds pooled ± s.e."
            } else {
                ""
            };
            with_band(&mut series, &pooled, l, c_dem);
        }
        for (k, v) in s.abrasion_speeds.iter().enumerate() {
            let pts = curve(points, "dem", &speed(*v), q);
            let l = if labels {
                format!("DEM {v:.1} m/s")
            } else {
                String::new()
            };
            series.push(Series::line(l, value_line(&pts), speed_color(k)).with_mark(Mark::Dashed));
        }
        for (m, c) in flows {
            let pts = curve(points, m, "default", q);
            if !pts.is_empty() {
                let l = if labels {
                    m.to_uppercase()
                } else {
                    String::new()
                };
                series.push(Series::line(l, value_line(&pts), c).with_mark(Mark::LinePoints));
            }
        }
        let intact = q == Quantity::SOverS0;
        let mut vlines: Vec<(f64, String)> = ["dem", "gcf", "csf"]
            .iter()
            .filter_map(|m| mark(m, intact))
            .chain(std::iter::once(paper.clone()))
            .collect();
        if intact {
            if let Some(f) = gcf_faces {
                vlines.push((f[0], format!("gcf a faces {:.2}", f[0])));
                vlines.push((f[1], format!("gcf b faces {:.2}", f[1])));
            }
        }
        // The four descriptors of docs/shape.md have their own titles and ranges; any other
        // gets a plain panel.
        let (title, y_range, legend) = if q == Quantity::SOverS0 {
            (
                "S/S0: μ* (A) where it vanishes, GCF faces (colours above)".to_string(),
                (0.0, 1.02),
                LegendAt::UpperRight,
            )
        } else if q == Quantity::COverA {
            (
                "c/a: abrasion phase".into(),
                (0.35, 1.02),
                LegendAt::LowerRight,
            )
        } else if q == Quantity::BOverA {
            (
                "b/a: abrasion phase, μ* (B) = bilinear break".into(),
                (0.5, 1.02),
                LegendAt::LowerRight,
            )
        } else if q == Quantity::R {
            (
                "R: abrasion phase (μ* (B) marked)".into(),
                (0.5, 1.02),
                LegendAt::LowerRight,
            )
        } else {
            (
                format!("{}: abrasion phase", q.name()),
                (0.0, 1.02),
                LegendAt::LowerRight,
            )
        };
        Panel {
            title,
            x_label: "relative abraded mass μ = 1 − m_r".into(),
            y_label: q.name().into(),
            series,
            x_range: Some((0.0, 1.0)),
            y_range: Some(y_range),
            vlines,
            legend,
            ..Panel::default()
        }
    };
    let cleavage_panel = |q: Quantity| -> Panel {
        let mut series = Vec::new();
        let pooled = curve(points, "dem", "abrasion", q);
        if !pooled.is_empty() {
            series.push(Series::line(
                "abrasion pooled (reference)",
                value_line(&pooled),
                c_dem,
            ));
        }
        for (k, v) in s.cleavage_speeds.iter().enumerate() {
            let pts = curve(points, "dem", &speed(*v), q);
            let c = speed_color(s.abrasion_speeds.len() + k);
            series.push(
                Series::line(format!("DEM {v:.1} m/s"), value_line(&pts), c)
                    .with_mark(Mark::LinePoints),
            );
        }
        Panel {
            title: format!("{}: DEM cleavage-phase speeds", q.name()),
            x_label: "relative abraded mass μ = 1 − m_r".into(),
            y_label: q.name().into(),
            series,
            x_range: Some((0.0, 1.0)),
            y_range: Some((0.5, 1.02)),
            legend: LegendAt::LowerRight,
            ..Panel::default()
        }
    };
    let mut panels = vec![
        abrasion_panel(Quantity::BOverA, true),
        abrasion_panel(Quantity::R, true),
        abrasion_panel(Quantity::SOverS0, false),
        abrasion_panel(Quantity::COverA, true),
    ];
    // The cleavage panels only when the sweep has cleavage speeds (else they would be empty).
    if !s.cleavage_speeds.is_empty() {
        panels.push(cleavage_panel(Quantity::BOverA));
        panels.push(cleavage_panel(Quantity::R));
    }
    Figure::new(panels, 2).write_png(path)
}
