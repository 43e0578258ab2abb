//! The curve-shortening-flow study (validation/csf, written by `examples/csf_study.rs`):
//! `csf_b_over_a.png`, `csf_mu_star.png`, `csf_flat_delta.png`, `csf_work_precision.png`,
//! `csf_stability.png`, drawn from the study's CSVs alone.

use super::{groups, png, Drawn};
use crate::compare::PAPER_MU_STAR;
use crate::io::plot::{Figure, Mark, Panel, Series};
use crate::io::read_csv;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// `mu_star.csv`: the bilinear break μ* of b/a(μ) of the 1.4 × 1.2 rectangle, per scheme and M.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MuStarRow {
    pub scheme: String,
    pub m: usize,
    pub dt_max: f64,
    pub mu_star: f64,
    pub plateau: f64,
    pub slope: f64,
    pub rms: f64,
    pub area_rate_rel_error: f64,
    pub mu_flat_zero: f64,
    pub steps: usize,
    pub wall_s: f64,
}

/// `b_over_a.csv`: b/a(μ) at M = 400 for every scheme.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BoaRow {
    pub scheme: String,
    pub mu: f64,
    pub b_over_a: f64,
    pub flat_fraction: f64,
}

/// `flat_delta.csv`: the flat fraction within δ against μ.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FlatRow {
    pub scheme: String,
    pub delta: f64,
    pub mu: f64,
    pub flat_fraction: f64,
}

/// `work_precision.csv`: the relative area-law error |Ȧ + 2π|/2π against wall time.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct WpRow {
    pub scheme: String,
    pub m: usize,
    pub dt_max: f64,
    pub steps: usize,
    pub wall_s: f64,
    pub area_rate_rel_error: f64,
}

/// `stability.csv`: the explicit scheme without its guard over (dt/h², M).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StabRow {
    pub m: usize,
    pub dt_over_h2: f64,
    pub stable: u8,
    pub steps_or_failure_step: usize,
    pub area_rate_rel_error: f64,
    pub r_final: f64,
    pub detail: String,
}

/// Draws the five CSF study figures into `fig` from the CSVs in `dir`.
pub fn draw(dir: &Path, fig: &Path) -> Drawn {
    let mut out = Vec::new();
    // b/a(μ) per scheme with μ* markers.
    let boa: Vec<BoaRow> = read_csv(&dir.join("b_over_a.csv"))?;
    let mus: Vec<MuStarRow> = read_csv(&dir.join("mu_star.csv"))?;
    let schemes = groups(&boa, |r| r.scheme.clone());
    let series = schemes
        .iter()
        .enumerate()
        .map(|(i, s)| {
            Series::line(
                s.clone(),
                boa.iter()
                    .filter(|r| &r.scheme == s)
                    .map(|r| (r.mu, r.b_over_a))
                    .collect(),
                i,
            )
        })
        .collect();
    let vlines = mus
        .iter()
        .filter(|r| r.m == 400 && r.scheme == "bgn (BDF2)")
        .map(|r| (r.mu_star, format!(" μ* = {:.3} (bgn)", r.mu_star)))
        .chain(std::iter::once((
            PAPER_MU_STAR,
            format!(" paper μ* ≈ {PAPER_MU_STAR}"),
        )))
        .collect();
    let zoom = Panel {
        title: "b/a near the break (M = 400) and the paper's 3D μ*".into(),
        x_label: "μ = 1 − A/A0".into(),
        y_label: "b/a".into(),
        series: schemes
            .iter()
            .enumerate()
            .map(|(i, s)| {
                Series::line(
                    s.clone(),
                    boa.iter()
                        .filter(|r| &r.scheme == s && r.mu <= 0.4)
                        .map(|r| (r.mu, r.b_over_a))
                        .collect(),
                    i,
                )
            })
            .collect(),
        x_range: Some((0.0, 0.4)),
        vlines,
        ..Default::default()
    };
    Figure::new(
        vec![
            Panel {
                title: "CSF: b/a(μ) of the 1.4 × 1.2 rectangle, M = 400".into(),
                x_label: "μ = 1 − A/A0".into(),
                y_label: "b/a".into(),
                series,
                x_range: Some((0.0, 1.0)),
                ..Default::default()
            },
            zoom,
        ],
        2,
    )
    .write_png(&png(&mut out, fig, "csf_b_over_a.png"))?;

    // μ* against M.
    let schemes = groups(&mus, |r| r.scheme.clone());
    Figure::new(
        vec![Panel {
            title: "bilinear break μ* of b/a(μ) against resolution".into(),
            x_label: "M (vertices / normals)".into(),
            y_label: "μ*".into(),
            series: schemes
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    Series::line(
                        s.clone(),
                        mus.iter()
                            .filter(|r| &r.scheme == s)
                            .map(|r| (r.m as f64, r.mu_star))
                            .collect(),
                        i,
                    )
                    .with_mark(Mark::LinePoints)
                })
                .collect(),
            log_x: true,
            y_range: Some((0.10, 0.16)),
            ..Default::default()
        }],
        1,
    )
    .write_png(&png(&mut out, fig, "csf_mu_star.png"))?;

    // Flat fraction against μ for several δ.
    let flat: Vec<FlatRow> = read_csv(&dir.join("flat_delta.csv"))?;
    let panels = ["bgn", "crystalline"]
        .iter()
        .map(|sch| {
            let deltas = groups(
                &flat.iter().filter(|r| r.scheme == *sch).collect::<Vec<_>>(),
                |r| format!("{:e}", r.delta),
            );
            Panel {
                title: format!("flat fraction within δ ({sch}, M = 800)"),
                x_label: "μ = 1 − A/A0".into(),
                y_label: "flat fraction".into(),
                series: deltas
                    .iter()
                    .enumerate()
                    .map(|(i, d)| {
                        Series::line(
                            format!("δ = {d}"),
                            flat.iter()
                                .filter(|r| r.scheme == *sch && format!("{:e}", r.delta) == *d)
                                .map(|r| (r.mu, r.flat_fraction))
                                .collect(),
                            i,
                        )
                    })
                    .collect(),
                x_range: Some((0.0, 0.3)),
                y_range: Some((0.0, 1.02)),
                ..Default::default()
            }
        })
        .collect();
    Figure::new(panels, 2).write_png(&png(&mut out, fig, "csf_flat_delta.png"))?;

    // Work-precision.
    let wp: Vec<WpRow> = read_csv(&dir.join("work_precision.csv"))?;
    let schemes = groups(&wp, |r| r.scheme.clone());
    Figure::new(
        vec![Panel {
            title: "work-precision: area law dA/dt = −2π, 1.4 × 1.2 rectangle".into(),
            x_label: "wall time of the run [s]".into(),
            y_label: "|dA/dt + 2π| / 2π".into(),
            series: schemes
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    Series::line(
                        s.clone(),
                        wp.iter()
                            .filter(|r| &r.scheme == s)
                            .map(|r| (r.wall_s, r.area_rate_rel_error.max(1e-9)))
                            .collect(),
                        i,
                    )
                    .with_mark(Mark::LinePoints)
                })
                .collect(),
            log_x: true,
            log_y: true,
            vlines: vec![(0.05, " 50 ms".into())],
            ..Default::default()
        }],
        1,
    )
    .write_png(&png(&mut out, fig, "csf_work_precision.png"))?;

    // Stability chart.
    let st: Vec<StabRow> = read_csv(&dir.join("stability.csv"))?;
    let pts = |s: u8| {
        st.iter()
            .filter(|r| r.stable == s)
            .map(|r| (r.dt_over_h2, r.m as f64))
            .collect()
    };
    Figure::new(
        vec![Panel {
            title: "explicit X_t = X_ss without its guard: each step dt = r·h²".into(),
            x_label: "dt / h²  (h = current minimum edge length)".into(),
            y_label: "M (vertices)".into(),
            series: vec![
                Series::points("stable (ran to μ = 0.95)", pts(1), 2),
                Series::points("unstable (blow-up detected)", pts(0), 0),
            ],
            log_y: true,
            x_range: Some((0.25, 0.75)),
            y_range: Some((15.0, 330.0)),
            vlines: vec![(0.5, " bound h²/2".into())],
            ..Default::default()
        }],
        1,
    )
    .write_png(&png(&mut out, fig, "csf_stability.png"))?;
    Ok(out)
}
