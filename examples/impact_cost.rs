//! What an abrasion-phase impact costs and what each knob that makes it cheaper changes
//! (issue 32 item 1; validation/perf/impact_cost/run.sh, validation/perf/RESULTS.md §10).
//!
//! ```text
//! cargo run --release --example impact_cost -- run SAMPLE V0 SEED IMPACTS OUT.csv
//! cargo run --release --example impact_cost -- report OUT_DIR A.csv [B.csv …]
//! ```
//!
//! `run` hits the residues of one sequence (sample `SAMPLE` at `V0`, sequence seed `SEED`: impact
//! `k` is drawn from `task_seed(SEED, k)` as in `dem sweep`, a task file's `seed`) once with every
//! variant, in the same process, one after the other on the same residue and orientation; the
//! sequence goes on with the baseline's residue (so every variant meets the same residues).
//! One CSV row per impact and variant: its cost (steps, particle-steps, wall seconds) and its
//! outcome (fragments, m_1st, broken beams, the last break, and whether its largest fragment is
//! the baseline's particle for particle).
//!
//! `IMPACT_COST_VARIANTS=baseline,mixed+dt0.8` (names comma separated) runs only those
//! variants; the baseline always runs, first.
//!
//! `report` reads such files and writes `OUT_DIR/impact_cost.json` (per variant: seconds per
//! impact, the ratio to the baseline measured in the same run, the paired change of the loss
//! per impact `1 − m_1st` with its standard error, the impacts whose largest fragment differs)
//! and `OUT_DIR/impact_cost.png` (core-seconds per impact against the change in m_1st).

use attrition::dem::impact::fragments::fragments_of;
use attrition::dem::impact::specimen::Specimen;
use attrition::dem::impact::{impact_outcome, ImpactEnd, ImpactParams};
use attrition::dem::params::{DemParams, Precision, ResidueBeams};
use attrition::dem::solid::sample::Sample;
use attrition::io::plot::{Figure, Panel, Series};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;
use std::time::Instant;

/// One knob setting: the impact's end rule, its look-ahead interval, the step fraction and
/// the precision of the beam law.
struct Variant {
    name: &'static str,
    end: ImpactEnd,
    lookahead_every: u64,
    dt_fraction: f64,
    precision: Precision,
}

const VARIANTS: [Variant; 6] = [
    Variant {
        name: "baseline",
        end: ImpactEnd::Rebound,
        lookahead_every: 100,
        dt_fraction: 0.5,
        precision: Precision::F64,
    },
    Variant {
        name: "lookahead10",
        end: ImpactEnd::Rebound,
        lookahead_every: 10,
        dt_fraction: 0.5,
        precision: Precision::F64,
    },
    Variant {
        name: "partition",
        end: ImpactEnd::Partition,
        lookahead_every: 100,
        dt_fraction: 0.5,
        precision: Precision::F64,
    },
    Variant {
        name: "mixed",
        end: ImpactEnd::Rebound,
        lookahead_every: 100,
        dt_fraction: 0.5,
        precision: Precision::Mixed,
    },
    Variant {
        name: "dt0.8",
        end: ImpactEnd::Rebound,
        lookahead_every: 100,
        dt_fraction: 0.8,
        precision: Precision::F64,
    },
    Variant {
        name: "mixed+dt0.8",
        end: ImpactEnd::Rebound,
        lookahead_every: 100,
        dt_fraction: 0.8,
        precision: Precision::Mixed,
    },
];

/// The settings the 12,000-particle study runs with (validation/dem/sequences/n12000_study).
const STUDY_VARIANT: &str = "mixed+dt0.8";
const STUDY_VARIANT_TEXT: &str =
    "end = rebound, lookahead_every = 100, dt_fraction = 0.8, precision = mixed";

#[derive(Debug, Clone, Serialize, Deserialize)]
struct Row {
    v0: f64,
    seed: u64,
    impact: u64,
    variant: String,
    particles: usize,
    steps: u64,
    particle_steps: u64,
    wall_s: f64,
    n_fragments: usize,
    m_1st: f64,
    broken: usize,
    last_break_step: u64,
    stop: String,
    balance_error_relative: f64,
    same_largest: bool,
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    match args.get(1).map(String::as_str) {
        Some("run") if args.len() == 7 => run(&args[2..]),
        Some("report") if args.len() >= 4 => report(Path::new(&args[2]), &args[3..]),
        _ => {
            eprintln!(
                "usage: impact_cost run SAMPLE V0 SEED IMPACTS OUT.csv\n       \
                 impact_cost report OUT_DIR A.csv [B.csv …]"
            );
            std::process::exit(2);
        }
    }
}

fn run(a: &[String]) {
    let sample = Sample::read(Path::new(&a[0])).expect("a sample file");
    let v0: f64 = a[1].parse().expect("V0 in m/s");
    let seed: u64 = a[2].parse().expect("a seed");
    let impacts: u64 = a[3].parse().expect("a number of impacts");
    let out = Path::new(&a[4]);
    // IMPACT_COST_VARIANTS=baseline,mixed+dt0.8 runs only those (the baseline always, first).
    let only = std::env::var("IMPACT_COST_VARIANTS").ok();
    let chosen: Vec<&Variant> = VARIANTS
        .iter()
        .filter(|v| {
            v.name == "baseline"
                || only
                    .as_deref()
                    .is_none_or(|o| o.split(',').any(|n| n == v.name))
        })
        .collect();
    let dems: Vec<DemParams> = chosen
        .iter()
        .map(|v| {
            let mut d = DemParams::default();
            d.time.dt_fraction = v.dt_fraction;
            d.time.precision = v.precision;
            d
        })
        .collect();
    let specs: Vec<Specimen> = dems
        .iter()
        .map(|d| Specimen::new(&sample, d).expect("a valid sample"))
        .collect();
    let mut w = csv::Writer::from_path(out).expect("a writable CSV");
    let mut residue = sample.clone();
    for k in 1..=impacts {
        let mut base_keep: Option<Vec<u32>> = None;
        let mut next = None;
        for (v, spec) in chosen.iter().zip(&specs) {
            let ip = ImpactParams {
                v0,
                end: v.end,
                lookahead_every: v.lookahead_every,
                ..ImpactParams::default()
            };
            let t = Instant::now();
            let part = spec.part(&residue);
            let (r, world) =
                impact_outcome(&part, &ip, attrition::sweep::task_seed(seed, k), |_| {})
                    .expect("an impact");
            let keep = fragments_of(&world).largest();
            let cut = if r.broken_beams > 0 {
                Some(match dems[0].sequence.residue {
                    ResidueBeams::Damaged => residue.residue(&keep, &world.bonds.broken),
                    ResidueBeams::Healed => {
                        residue.residue(&keep, &vec![false; world.bonds.broken.len()])
                    }
                })
            } else {
                None
            };
            let wall_s = t.elapsed().as_secs_f64();
            let same = base_keep.as_ref().is_none_or(|b| *b == keep);
            if base_keep.is_none() {
                base_keep = Some(keep);
                next = Some(cut);
            }
            w.serialize(Row {
                v0,
                seed,
                impact: k,
                variant: v.name.to_string(),
                particles: residue.len(),
                steps: r.steps,
                particle_steps: r.particle_steps,
                wall_s,
                n_fragments: r.n_fragments,
                m_1st: r.m_1st,
                broken: r.broken_beams,
                last_break_step: r.last_break_step,
                stop: format!("{:?}", r.stop).to_lowercase(),
                balance_error_relative: r.energies.balance_error_relative,
                same_largest: same,
            })
            .expect("a CSV row");
            w.flush().expect("a CSV row");
        }
        if let Some(Some(cut)) = next {
            residue = cut;
        }
        eprintln!("impact {k}: {} particles left", residue.len());
        if residue.len() <= 1 {
            break;
        }
    }
}

#[derive(Debug, Serialize)]
struct VariantReport {
    variant: String,
    impacts: usize,
    s_per_impact: f64,
    /// Baseline seconds per impact over these seconds per impact (same impacts, same run).
    speedup: f64,
    steps_per_impact: f64,
    /// Mean of `(1 − m_1st) − (1 − m_1st, baseline)` over the impacts, and its standard error.
    loss_change: f64,
    loss_change_se: f64,
    /// The baseline's mean loss per impact `1 − m_1st`.
    baseline_loss: f64,
    /// Impacts whose largest fragment is not the baseline's particle for particle.
    largest_differs: usize,
    /// Impacts whose fragment count differs from the baseline's.
    count_differs: usize,
    /// Largest |m_1st − m_1st (baseline)|.
    max_abs_m1_change: f64,
    /// Largest |balance error| / E_0.
    max_balance_error: f64,
}

fn report(out: &Path, files: &[String]) {
    let mut rows: Vec<Row> = Vec::new();
    for f in files {
        let mut r = csv::Reader::from_path(f).expect("a CSV of impact_cost run");
        rows.extend(r.deserialize().map(|x| x.expect("a row")));
    }
    let key = |r: &Row| (r.v0.to_bits(), r.seed, r.impact);
    let base: std::collections::HashMap<_, &Row> = rows
        .iter()
        .filter(|r| r.variant == "baseline")
        .map(|r| (key(r), r))
        .collect();
    let mut reports = Vec::new();
    for v in &VARIANTS {
        let mine: Vec<(&Row, &Row)> = rows
            .iter()
            .filter(|r| r.variant == v.name)
            .filter_map(|r| base.get(&key(r)).map(|b| (r, *b)))
            .collect();
        let n = mine.len();
        if n == 0 {
            continue;
        }
        let nf = n as f64;
        let s: f64 = mine.iter().map(|(r, _)| r.wall_s).sum();
        let sb: f64 = mine.iter().map(|(_, b)| b.wall_s).sum();
        let d: Vec<f64> = mine.iter().map(|(r, b)| b.m_1st - r.m_1st).collect();
        let mean = d.iter().sum::<f64>() / nf;
        let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (nf - 1.0).max(1.0);
        reports.push(VariantReport {
            variant: v.name.to_string(),
            impacts: n,
            s_per_impact: s / nf,
            speedup: sb / s,
            steps_per_impact: mine.iter().map(|(r, _)| r.steps as f64).sum::<f64>() / nf,
            loss_change: mean,
            loss_change_se: (var / nf).sqrt(),
            baseline_loss: mine.iter().map(|(_, b)| 1.0 - b.m_1st).sum::<f64>() / nf,
            largest_differs: mine.iter().filter(|(r, _)| !r.same_largest).count(),
            count_differs: mine
                .iter()
                .filter(|(r, b)| r.n_fragments != b.n_fragments)
                .count(),
            max_abs_m1_change: d.iter().fold(0.0, |m: f64, x| m.max(x.abs())),
            max_balance_error: mine
                .iter()
                .fold(0.0, |m: f64, (r, _)| m.max(r.balance_error_relative.abs())),
        });
    }
    std::fs::create_dir_all(out).expect("the output directory");
    let json = serde_json::to_string_pretty(&reports).expect("JSON");
    std::fs::write(out.join("impact_cost_variants.json"), json + "\n").expect("written");
    // The record of issue 32 item 1: the baseline against the settings the study runs with.
    let find = |name: &str| reports.iter().find(|r| r.variant == name);
    if let (Some(b), Some(a)) = (find("baseline"), find(STUDY_VARIANT)) {
        let mut speeds: Vec<f64> = rows.iter().map(|r| r.v0).collect();
        speeds.sort_by(f64::total_cmp);
        speeds.dedup();
        let load = |f: &str| {
            std::fs::read_to_string(out.join(f))
                .map(|s| s.trim().to_string())
                .unwrap_or_default()
        };
        let record = serde_json::json!({
            "n12000": {
                "before_s_per_impact": b.s_per_impact,
                "after_s_per_impact": a.s_per_impact,
                "ratio": b.s_per_impact / a.s_per_impact,
                "before": "defaults: end = rebound, lookahead_every = 100, dt_fraction = 0.5, precision = f64",
                "after": STUDY_VARIANT_TEXT,
                "impacts": a.impacts,
                "speeds_m_per_s": speeds,
                "loss_change_per_impact": a.loss_change,
                "loss_change_per_impact_se": a.loss_change_se,
                "baseline_loss_per_impact": a.baseline_loss,
                "load_before": load("load_before.txt"),
                "load_after": load("load_after.txt"),
                "how": "examples/impact_cost.rs via validation/perf/impact_cost/run.sh: every variant on the same residue and orientation, one after the other in one process (two processes, one per core, one thread each); the baseline runs first on each residue",
            }
        });
        let text = serde_json::to_string_pretty(&record).expect("JSON") + "\n";
        std::fs::write(out.join("../impact_cost.json"), text).expect("written");
    }
    for r in &reports {
        println!(
            "{:<16} {:>4} impacts  {:>7.3} s/impact  ×{:.2}  {:>7.0} steps  Δloss {:+.2e} ± {:.1e} \
             (baseline loss {:.2e})  largest differs {}  count differs {}",
            r.variant,
            r.impacts,
            r.s_per_impact,
            r.speedup,
            r.steps_per_impact,
            r.loss_change,
            r.loss_change_se,
            r.baseline_loss,
            r.largest_differs,
            r.count_differs
        );
    }
    // Speed against accuracy: one point per variant, the paired change of the mean loss per
    // impact (relative to the baseline's loss) with its standard error.
    let series: Vec<Series> = reports
        .iter()
        .enumerate()
        .map(|(i, r)| {
            Series::points(
                format!("{} (×{:.2})", r.variant, r.speedup),
                vec![(r.s_per_impact, r.loss_change / r.baseline_loss)],
                i,
            )
            .with_errors(vec![r.loss_change_se / r.baseline_loss])
        })
        .collect();
    let x_max = reports.iter().map(|r| r.s_per_impact).fold(0.0, f64::max);
    let panel = Panel {
        x_range: Some((0.0, 1.15 * x_max)),
        title: "12,000-particle abrasion-phase impacts: cost against accuracy".into(),
        x_label: "core-seconds per impact".into(),
        y_label: "paired change of the loss per impact, relative".into(),
        series,
        ..Panel::default()
    };
    Figure::new(vec![panel], 1)
        .write_png(&out.join("impact_cost.png"))
        .expect("a PNG");
    let _ = std::io::stdout().flush();
}
