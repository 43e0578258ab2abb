//! The DEM's speed against accuracy over the body size (validation/dem/work_precision):
//!
//! ```text
//! cargo run --release --example dem_work_precision
//! ```
//!
//! Reads, for N = 300, 1,000 (validation/dem/work_precision/nN/{run,compare,phases}), 2,000
//! and 12,000 (validation/dem/sequences/nN/run, validation/compare/nN, the phase diagrams of
//! validation/dem/phases), the comparator's `μ*` per speed (both definitions), the late axis
//! ratios, `v_f`, and the one-core cost of a sequence at that speed (the sum of its impacts'
//! wall times, `timing.csv`). Writes `validation/dem/work_precision/work_precision.csv` and
//! `figures/dem_work_precision.png` (each quantity against N and against the cost). Missing
//! inputs are skipped with a line on standard error.

use attrition::io::plot::{Figure, LegendAt, Mark, Panel, Series};
use attrition::io::write_csv;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Debug, Serialize)]
struct Row {
    particles: usize,
    v0: f64,
    mu_star_intact: Option<f64>,
    mu_star_intact_err: Option<f64>,
    mu_star_bilinear: Option<f64>,
    mu_star_bilinear_err: Option<f64>,
    late_c_over_a: Option<f64>,
    late_b_over_a: Option<f64>,
    v_f: Option<f64>,
    v_f_err: Option<f64>,
    /// One-core seconds of one 400-impact sequence at this speed (mean over sequences).
    sequence_seconds: f64,
    sequences: usize,
}

fn json(p: &Path) -> Option<serde_json::Value> {
    let t = std::fs::read_to_string(p)
        .map_err(|_| eprintln!("skipping {}: not found", p.display()))
        .ok()?;
    serde_json::from_str(&t).ok()
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let wp = root.join("validation/dem/work_precision");
    let sets: Vec<(usize, PathBuf, PathBuf, PathBuf)> = vec![
        (
            300,
            wp.join("n300/run"),
            wp.join("n300/compare"),
            wp.join("n300/phases/phases_summary.json"),
        ),
        (
            1000,
            wp.join("n1000/run"),
            wp.join("n1000/compare"),
            wp.join("n1000/phases/phases_summary.json"),
        ),
        (
            2000,
            root.join("validation/dem/sequences/n2000/run"),
            root.join("validation/compare/n2000"),
            root.join("validation/dem/phases/defaults/n2000_pack1/run/phases_summary.json"),
        ),
        (
            12000,
            root.join("validation/dem/sequences/n12000/run"),
            root.join("validation/compare/n12000"),
            root.join("validation/dem/phases_summary.json"),
        ),
    ];
    let speeds = [22.43635875231176, 28.98043719415294, 37.433246153532224];
    let mut rows = Vec::new();
    for (n, run, cmp, phases) in &sets {
        let (Some(c), Some(s)) = (
            json(&cmp.join("compare_summary.json")),
            json(&run.join("scaling.json")).or_else(|| json(&cmp.join("../run/scaling.json"))),
        ) else {
            continue;
        };
        let vf = json(phases);
        let timing = match attrition::io::read_csv::<BTreeMap<String, f64>>(&run.join("timing.csv"))
        {
            Ok(t) => t,
            Err(_) => {
                eprintln!("skipping N = {n}: no timing.csv");
                continue;
            }
        };
        for &v in &speeds {
            let key = format!("v0={v:.2}");
            let m = &c["mu_star_dem_speeds"][&key];
            if m.is_null() {
                continue;
            }
            let t: Vec<&BTreeMap<String, f64>> = timing.iter().filter(|r| r["v0"] == v).collect();
            let seqs: std::collections::BTreeSet<u64> =
                t.iter().map(|r| r["sample"] as u64).collect();
            let wall: f64 = t.iter().map(|r| r["wall_s"]).sum();
            let late = s["m_r_asymptotic"]
                .as_array()
                .and_then(|a| a.iter().find(|x| x["v0"].as_f64() == Some(v)).cloned());
            rows.push(Row {
                particles: *n,
                v0: v,
                mu_star_intact: m["intact"]["value"].as_f64(),
                mu_star_intact_err: m["intact"]["err"].as_f64(),
                mu_star_bilinear: m["bilinear"]["value"].as_f64(),
                mu_star_bilinear_err: m["bilinear"]["err"].as_f64(),
                late_c_over_a: late.as_ref().and_then(|x| x["late_c_over_a"].as_f64()),
                late_b_over_a: late.as_ref().and_then(|x| x["late_b_over_a"].as_f64()),
                v_f: vf.as_ref().and_then(|x| x["v_f"]["value"].as_f64()),
                v_f_err: vf.as_ref().and_then(|x| x["v_f"]["err"].as_f64()),
                sequence_seconds: wall / seqs.len().max(1) as f64,
                sequences: seqs.len(),
            });
        }
    }
    write_csv(&wp.join("work_precision.csv"), &rows).expect("cannot write work_precision.csv");
    type Get = fn(&Row) -> Option<f64>;
    let quantities: [(&str, Get); 5] = [
        ("μ* (A): S/S0 = 0", |r| r.mu_star_intact),
        ("μ* (B): bilinear b/a", |r| r.mu_star_bilinear),
        ("late c/a", |r| r.late_c_over_a),
        ("late b/a", |r| r.late_b_over_a),
        ("v_f [m/s]", |r| r.v_f),
    ];
    let mut panels = Vec::new();
    for (name, get) in quantities {
        for by_cost in [false, true] {
            let series: Vec<Series> = speeds
                .iter()
                .enumerate()
                .filter(|(k, _)| name != "v_f [m/s]" || *k == 0)
                .map(|(k, &v)| {
                    let pts = rows
                        .iter()
                        .filter(|r| r.v0 == v)
                        .filter_map(|r| {
                            get(r).map(|y| {
                                (
                                    if by_cost {
                                        r.sequence_seconds
                                    } else {
                                        r.particles as f64
                                    },
                                    y,
                                )
                            })
                        })
                        .collect();
                    let label = if name == "v_f [m/s]" {
                        "v_f".to_string()
                    } else {
                        format!("v0 = {v:.1} m/s")
                    };
                    Series::line(label, pts, k).with_mark(Mark::LinePoints)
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
                legend: LegendAt::LowerRight,
                ..Panel::default()
            });
        }
    }
    Figure::new(panels, 2)
        .write_png(&root.join("figures/dem_work_precision.png"))
        .expect("cannot draw the figure");
    for r in &rows {
        println!("{r:?}");
    }
}
