//! The figure of an impact-sequence study (`dem sequence`, `dem sweep`; docs/dem.md §7), drawn
//! from its rows (`sequences.csv`) alone: `sequence.png` ([`plot_sequences`]), which `figures`
//! redraws from the committed rows.

use crate::dem::sequence::SequenceRow;
use crate::io::plot::{Figure, Mark, Panel, Series};
use crate::io::OutputError;
use std::path::Path;

/// `sequence.png`: `m_r`, `c/a`, `b/a`, `R`, `S/S0` of every sequence in `rows` (one colour per
/// speed) against the impact number and against `μ`.
pub fn plot_sequences(rows: &[SequenceRow], title: &str, path: &Path) -> Result<(), OutputError> {
    let groups = crate::analysis::scaling::group(rows);
    type Get = fn(&SequenceRow) -> f64;
    // Fixed ranges: the axis ratios and R of a cuboid worn round lie in [0.6, 1] (the initial
    // 1.4 : 1.2 : 1 box has c/a = 0.71, b/a = 0.86, R = 0.78).
    let quantities: [(&str, Get, (f64, f64)); 5] = [
        ("m_r", |r| r.m_r, (0.0, 1.02)),
        ("c/a", |r| r.c_over_a(), (0.6, 1.0)),
        ("b/a", |r| r.b_over_a(), (0.6, 1.0)),
        ("R", |r| r.shape.r, (0.6, 1.0)),
        ("S/S0", |r| r.shape.s_over_s0, (0.0, 1.02)),
    ];
    let curves = |x: fn(&SequenceRow) -> f64, y: Get| -> Vec<Series> {
        let mut out = Vec::new();
        for (k, g) in groups.iter().enumerate() {
            for (j, seq) in g.sequences.iter().enumerate() {
                let pts = seq.iter().map(|r| (x(r), y(r))).collect();
                let label = if j == 0 {
                    format!("v0 = {:.1} m/s", g.v0)
                } else {
                    String::new()
                };
                out.push(Series::line(label, pts, k).with_mark(Mark::Line));
            }
        }
        out
    };
    let mut panels = Vec::new();
    for (name, y, range) in quantities {
        panels.push(Panel {
            title: format!("{title}: {name} against impacts"),
            x_label: "impact number N".into(),
            y_label: name.into(),
            series: curves(|r| r.impact as f64, y),
            y_range: Some(range),
            ..Panel::default()
        });
    }
    for (name, y, range) in quantities.into_iter().skip(1) {
        panels.push(Panel {
            title: format!("{name} against μ"),
            x_label: "relative abraded mass μ = 1 − m_r".into(),
            y_label: name.into(),
            series: curves(|r| r.mu, y),
            x_range: Some((0.0, 1.0)),
            y_range: Some(range),
            ..Panel::default()
        });
    }
    Figure::new(panels, 3).write_png(path)
}
