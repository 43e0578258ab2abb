//! The onset screen of issue 22 (validation/dem/onset, written by `validation/dem/onset/run.sh`
//! and `first_crack.sh`): `dem_onset.png`, per model variant, the first-crack speed against
//! the body size by two readings, the state of the first broken beams, the wall overlap at the
//! first crack, and the sequence screen's residual mass, drawn from every
//! `VARIANT/onset_summary.json`, `VARIANT/first_crack_nN.csv` and
//! `VARIANT/sequences/sequences.csv`.

use super::{num, Cells};
use crate::dem::sequence::SequenceRow;
use crate::io::plot::{Figure, LegendAt, Mark, Panel, Series};
use crate::io::read_csv;
use std::path::Path;

/// Draws `png` from the variant directories under `dir` (those with an
/// `onset_summary.json`; variants sorted by name).
pub fn draw(dir: &Path, png: &Path) -> super::Drawn {
    let mut variants: Vec<String> = std::fs::read_dir(dir)
        .map_err(|e| crate::io::read_error(dir, &e))?
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("onset_summary.json").is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    variants.sort();
    let (mut fb, mut loss, mut state, mut overlap, mut screen) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (c, v) in variants.iter().enumerate() {
        let s: serde_json::Value = crate::io::read_json(&dir.join(v).join("onset_summary.json"))?;
        let pts = |reading: &str| -> (Vec<(f64, f64)>, Vec<f64>) {
            let mut p = Vec::new();
            let mut e = Vec::new();
            if let Some(sizes) = s["sizes"].as_array() {
                for z in sizes {
                    let r = &z["readings"][reading]["over_vf"];
                    if let (Some(n), Some(x), Some(err)) = (
                        z["particles"].as_f64(),
                        r["value"].as_f64(),
                        r["err"].as_f64(),
                    ) {
                        p.push((n, x));
                        e.push(err);
                    }
                }
            }
            (p, e)
        };
        let (p, e) = pts("first_beam");
        fb.push(
            Series::line(v.clone(), p, c)
                .with_mark(Mark::LinePoints)
                .with_errors(e),
        );
        let (p, e) = pts("loss_0.3pct");
        loss.push(
            Series::line(v.clone(), p, c)
                .with_mark(Mark::LinePoints)
                .with_errors(e),
        );
        let (mut st, mut ov) = (Vec::new(), Vec::new());
        for n in [300, 1000, 2000, 12000] {
            let f = dir.join(v).join(format!("first_crack_n{n}.csv"));
            if !f.is_file() {
                continue;
            }
            let rows: Vec<Cells> = read_csv(&f)?;
            for r in &rows {
                st.push((100.0 * num(r, "break_strain"), num(r, "break_theta_deg")));
                ov.push((n as f64, num(r, "break_wall_overlap_r")));
            }
        }
        if !st.is_empty() {
            state.push(Series::points(v.clone(), st, c));
            overlap.push(Series::points(v.clone(), ov, c));
        }
        let sq = dir.join(v).join("sequences/sequences.csv");
        if sq.is_file() {
            let rows: Vec<SequenceRow> = read_csv(&sq)?;
            let mut by_k: std::collections::BTreeMap<u32, (f64, u32)> = Default::default();
            for r in rows.iter().filter(|r| (r.v0 - 29.0).abs() < 1e-9) {
                let e = by_k.entry(r.impact).or_insert((0.0, 0));
                e.0 += r.m_r;
                e.1 += 1;
            }
            let p: Vec<(f64, f64)> = by_k
                .iter()
                .map(|(&k, &(m, n))| (k as f64, m / n as f64))
                .collect();
            if !p.is_empty() {
                screen.push(Series::line(v.clone(), p, c));
            }
        }
    }
    let paper = |x0: f64, x1: f64| {
        Series::line(
            format!("paper {} (N = 12,000)", crate::paper::VA_OVER_VF),
            vec![
                (x0, crate::paper::VA_OVER_VF),
                (x1, crate::paper::VA_OVER_VF),
            ],
            30,
        )
        .with_mark(Mark::Dashed)
    };
    fb.push(paper(250.0, 13000.0));
    loss.push(paper(250.0, 13000.0));
    let panels = vec![
        Panel {
            title: "v_a / v_f, first broken beam (mean ± s.e., 8 orientations)".into(),
            x_label: "particles N".into(),
            y_label: "v_a / v_f".into(),
            series: fb,
            log_x: true,
            log_y: true,
            legend: LegendAt::LowerLeft,
            ..Panel::default()
        },
        Panel {
            title: "v / v_f at 0.3 % mass loss per impact".into(),
            x_label: "particles N".into(),
            y_label: "v(0.3 %) / v_f".into(),
            series: loss,
            log_x: true,
            log_y: true,
            legend: LegendAt::LowerLeft,
            ..Panel::default()
        },
        Panel {
            title: "first broken beam at the onset: strain and bending angle".into(),
            x_label: "axial strain ε [%] (threshold 2 %)".into(),
            y_label: "bending angle Θ [°] (threshold 3°)".into(),
            series: state,
            legend: LegendAt::UpperRight,
            ..Panel::default()
        },
        Panel {
            title: "largest wall overlap δ/r at the first crack".into(),
            x_label: "particles N".into(),
            y_label: "δ / r".into(),
            series: overlap,
            log_x: true,
            legend: LegendAt::LowerLeft,
            ..Panel::default()
        },
        Panel {
            title: "sequence screen: mean m_r at 29 m/s (N = 2,000, 4 sequences)".into(),
            x_label: "impacts".into(),
            y_label: "m_r".into(),
            series: screen,
            y_range: Some((0.0, 1.02)),
            legend: LegendAt::LowerLeft,
            ..Panel::default()
        },
    ];
    let mut f = Figure::new(panels, 2);
    f.panel_size = (760, 520);
    f.write_png(png)?;
    Ok(vec![png.to_path_buf()])
}
