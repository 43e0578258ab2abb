//! The Gauss-curvature-flow study (validation/gcf, written by `validation/gcf/run_study.sh`,
//! `run_caps.sh` and `gcf_study stability`): `gcf_convergence.png`, `gcf_work_precision.png`,
//! `gcf_stability.png`, drawn from `convergence.csv`, `caps.csv` and `stability.csv` alone.

use super::{num, png, Cells, Drawn};
use crate::compare::PAPER_MU_STAR;
use crate::io::plot::{Figure, Mark, Panel, Series};
use crate::io::read_csv;
use std::collections::BTreeMap;
use std::path::Path;

/// Best estimates of the face-extinction μ (a, b, c) at N → ∞ (validation/gcf/RESULTS.md).
pub const REFERENCE: [f64; 3] = [0.313, 0.393, 0.504];

/// Draws the three GCF study figures into `fig` from the CSVs in `dir`.
pub fn draw(dir: &Path, fig: &Path) -> Drawn {
    let mut out = Vec::new();
    let conv: Vec<Cells> = read_csv(&dir.join("convergence.csv"))?;
    let caps: Vec<Cells> = read_csv(&dir.join("caps.csv"))?;
    let stab: Vec<Cells> = read_csv(&dir.join("stability.csv"))?;
    // Convergence: μ_e per pair against N (log x), one line per normal set.
    let mut sets: Vec<(String, Vec<&BTreeMap<String, String>>)> = Vec::new();
    for share in ["voronoi", "zero"] {
        sets.push((
            format!("uniform, face share {share}"),
            conv.iter().filter(|r| r["face_share"] == share).collect(),
        ));
    }
    for (cap, d) in [("20", "16"), ("15", "64")] {
        sets.push((
            format!("caps {cap}°, density {d}"),
            caps.iter()
                .filter(|r| r["cap_deg"] == cap && r["cap_density"] == d)
                .collect(),
        ));
    }
    let mut panels = Vec::new();
    for (k, pair) in ["a", "b", "c"].iter().enumerate() {
        let key = format!("mu_{pair}");
        let mut series: Vec<Series> = sets
            .iter()
            .enumerate()
            .map(|(c, (name, rows))| {
                Series::line(
                    name.clone(),
                    rows.iter()
                        .map(|r| (num(r, "resolution"), num(r, &key)))
                        .collect(),
                    c,
                )
                .with_mark(Mark::LinePoints)
            })
            .collect();
        series.push(
            Series::line(
                format!("best estimate {}", REFERENCE[k]),
                vec![(400.0, REFERENCE[k]), (10000.0, REFERENCE[k])],
                8,
            )
            .with_mark(Mark::Dashed),
        );
        panels.push(Panel {
            title: format!("{pair} faces: extinction μ"),
            x_label: "number of normals".into(),
            y_label: "μ_e".into(),
            series,
            log_x: true,
            ..Default::default()
        });
    }
    let mut bil: Vec<Series> = sets
        .iter()
        .enumerate()
        .map(|(c, (name, rows))| {
            Series::line(
                name.clone(),
                rows.iter()
                    .map(|r| (num(r, "resolution"), num(r, "mu_star_bilinear")))
                    .collect(),
                c,
            )
            .with_mark(Mark::LinePoints)
        })
        .collect();
    bil.push(
        Series::line(
            format!("paper μ* = {PAPER_MU_STAR}"),
            vec![(400.0, PAPER_MU_STAR), (10000.0, PAPER_MU_STAR)],
            8,
        )
        .with_mark(Mark::Dashed),
    );
    panels.push(Panel {
        title: "μ* (bilinear break of b/a)".into(),
        x_label: "number of normals".into(),
        y_label: "μ*".into(),
        series: bil,
        log_x: true,
        ..Default::default()
    });
    Figure::new(panels, 2).write_png(&png(&mut out, fig, "gcf_convergence.png"))?;
    // Work–precision: max over pairs of |μ_e − best estimate| against CPU time.
    let err = |r: &BTreeMap<String, String>| {
        ["a", "b", "c"]
            .iter()
            .enumerate()
            .map(|(k, p)| (num(r, &format!("mu_{p}")) - REFERENCE[k]).abs())
            .fold(0.0, f64::max)
    };
    let time_key = |r: &BTreeMap<String, String>| {
        let c = num(r, "cpu_s");
        if c.is_finite() {
            c
        } else {
            num(r, "wall_s")
        }
    };
    let series: Vec<Series> = sets
        .iter()
        .enumerate()
        .map(|(c, (name, rows))| {
            Series::line(
                name.clone(),
                rows.iter().map(|r| (time_key(r), err(r))).collect(),
                c,
            )
            .with_mark(Mark::LinePoints)
        })
        .chain([
            Series::line("target ±0.005", vec![(0.3, 0.005), (100.0, 0.005)], 8)
                .with_mark(Mark::Dashed),
            Series::line(
                "uncertainty of the best estimate (±0.004)",
                vec![(0.3, 0.004), (100.0, 0.004)],
                12,
            )
            .with_mark(Mark::Dashed),
        ])
        .collect();
    Figure::new(
        vec![Panel {
            title: "work–precision: face-extinction μ (max over a, b, c)".into(),
            x_label: "CPU time per run to μ = 0.95 [s]".into(),
            y_label: "|μ_e − best estimate|".into(),
            series,
            log_x: true,
            log_y: true,
            vlines: vec![(10.0, "10 s".into())],
            ..Default::default()
        }],
        1,
    )
    .write_png(&png(&mut out, fig, "gcf_work_precision.png"))?;
    // Stability.
    let poly: Vec<(f64, f64)> = stab
        .iter()
        .filter(|r| r["scheme"] == "polytope_sphere")
        .map(|r| (num(r, "step_fraction"), num(r, "mu_reached")))
        .collect();
    let theory: Vec<(f64, f64)> = (0..=40)
        .map(|i| {
            let f = 0.1 + 2.9 * i as f64 / 40.0;
            (f, (1.0 - f).max(0.0))
        })
        .collect();
    let mut mesh_series = Vec::new();
    for (c, m) in stab
        .iter()
        .filter(|r| r["scheme"] == "mesh")
        .map(|r| r["resolution"].clone())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .enumerate()
    {
        mesh_series.push(
            Series::line(
                format!("mesh, {m} vertices"),
                stab.iter()
                    .filter(|r| r["scheme"] == "mesh" && r["resolution"] == m)
                    .map(|r| (num(r, "step_fraction"), num(r, "mu_reached")))
                    .collect(),
                c + 1,
            )
            .with_mark(Mark::LinePoints),
        );
    }
    Figure::new(
        vec![
            Panel {
                title: "polytope, explicit Euler, fixed Δt = f·Δt_crit(0), sphere".into(),
                x_label: "f".into(),
                y_label: "μ reached (0.95 = run completed)".into(),
                series: vec![
                    Series::line("measured", poly, 0).with_mark(Mark::LinePoints),
                    Series::line("onset: Δt > Δt_crit(μ) = (1 − μ) Δt_crit(0)", theory, 8)
                        .with_mark(Mark::Dashed),
                ],
                y_range: Some((0.0, 1.0)),
                ..Default::default()
            },
            Panel {
                title: "vertex mesh: where it tangles".into(),
                x_label: "step: largest vertex move per step [edge lengths]".into(),
                y_label: "μ reached (0.95 = run completed)".into(),
                series: mesh_series,
                log_x: true,
                y_range: Some((0.0, 1.0)),
                ..Default::default()
            },
        ],
        2,
    )
    .write_png(&png(&mut out, fig, "gcf_stability.png"))?;
    Ok(out)
}
