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

use attrition::figures::dem_work_precision::{Row, SPEEDS};
use attrition::io::write_csv;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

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
        for &v in &SPEEDS {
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
                late_c_over_a_err: late.as_ref().and_then(|x| x["late_c_over_a_err"].as_f64()),
                late_b_over_a: late.as_ref().and_then(|x| x["late_b_over_a"].as_f64()),
                late_b_over_a_err: late.as_ref().and_then(|x| x["late_b_over_a_err"].as_f64()),
                v_f: vf.as_ref().and_then(|x| x["v_f"]["value"].as_f64()),
                v_f_err: vf.as_ref().and_then(|x| x["v_f"]["err"].as_f64()),
                sequence_seconds: wall / seqs.len().max(1) as f64,
                sequences: seqs.len(),
            });
        }
    }
    write_csv(&wp.join("work_precision.csv"), &rows).expect("cannot write work_precision.csv");
    let png = root.join("figures/dem_work_precision.png");
    attrition::figures::dem_work_precision::draw(&rows, &png).expect("cannot draw the figure");
    for r in &rows {
        println!("{r:?}");
    }
}
