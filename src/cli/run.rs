//! `attrition run`: the main job — both mean-field flows and a DEM sequence study on the
//! embedded default scenes, side by side on `μ` (DESIGN.md §6).
//!
//! 1. `OUT/csf`: the curve-shortening flow of the 1.4 × 1.2 rectangle (`attrition csf`
//!    defaults); `OUT/gcf`: the Gauss curvature flow of the 1.4 × 1.2 × 1.0 cuboid (`attrition
//!    gcf` defaults) — seconds.
//! 2. `OUT/dem`: a sweep of impact sequences (`attrition dem sweep`) on a body packed on the
//!    fly (`--particles`, pack seed 1, default DEM parameters), at `--v0` × `--samples`
//!    sequences × `--impacts`, then its scaling laws (`attrition analyze`). The default, 2,000
//!    particles at 22.4 and 29.0 m/s × 3 sequences × 400 impacts (about 5 min on two cores),
//!    was the smallest study of validation/dem/sequences that gave both `μ*` with the model
//!    before issue 22 (22.4 m/s reached the bilinear window, μ ≈ 0.6; 29 m/s lost the whole
//!    outer layer, μ ≈ 0.76). With today's default (`offset` + `healed`) both speeds lie in the
//!    abrasion phase, whose residue levels off after losing 1–5 % (validation/dem/variants/
//!    RESULTS.md), so the DEM's `μ*` is reported as not determined there; choosing the speeds
//!    from the body's own phases is issue 22's item 7, not done yet. `--full` runs the
//!    validation-scale study instead (8 speeds 17.4–104.2 m/s × 8 sequences × 400 impacts).
//! 3. `OUT/compare`: `attrition compare` of the three.
//! 4. `OUT/summary.md`: the `μ*` table of every model by both definitions with errors, the
//!    paper's 0.34 beside them, the DEM's scaling numbers and the figure paths.

use super::analyze::AnalyzeArgs;
use super::dem_impact::{DemParamsSource, SampleSource};
use super::dem_sweep::SweepArgs;
use anyhow::{bail, Context, Result};
use attrition::compare::{CompareParams, PAPER_MU_STAR};
use attrition::io::{read_json, write_atomic, OutLock};
use clap::Args;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Options of `attrition run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Output directory (created if missing; locked against a second run while this one
    /// writes it, by DIR/.attrition.lock).
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Particles of the DEM body (packed on the fly, pack seed 1), 4 to 10,000,000. Default
    /// 2000.
    #[arg(long, allow_hyphen_values = true)]
    pub particles: Option<i64>,
    /// Impact speeds of the DEM sequences [m/s], a list A,B,… (each > 0). Default
    /// 22.43635875231176,28.98043719415294.
    #[arg(long)]
    pub v0: Option<String>,
    /// DEM sequences per speed, >= 2 (the scaling laws' errors are a bootstrap over them).
    /// Default 3.
    #[arg(long, allow_hyphen_values = true)]
    pub samples: Option<i64>,
    /// Impacts per DEM sequence N_max, >= 3. Default 400.
    #[arg(long, allow_hyphen_values = true)]
    pub impacts: Option<i64>,
    /// Run the validation-scale DEM study instead (2,000 particles, 8 speeds 17.4–104.2 m/s
    /// × 8 sequences × 400 impacts, about 25 min on two cores; validation/dem/sequences);
    /// it fixes the DEM study, so it cannot be combined with --particles, --v0, --samples or
    /// --impacts.
    #[arg(long)]
    pub full: bool,
    /// Worker threads (0 = one per core). Results do not depend on it.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0)]
    pub threads: usize,
}

/// Runs `attrition run`.
pub fn run(a: &RunArgs) -> Result<()> {
    if a.full {
        for (flag, given) in [
            ("--particles", a.particles.is_some()),
            ("--v0", a.v0.is_some()),
            ("--samples", a.samples.is_some()),
            ("--impacts", a.impacts.is_some()),
        ] {
            if given {
                bail!(attrition::error::InputError::new(
                    flag,
                    "given with --full",
                    "--full runs the fixed validation-scale study (2,000 particles, 8 speeds \
                     17.4-104.2 m/s x 8 sequences x 400 impacts); drop --full to size the \
                     study yourself, or drop the flag",
                ));
            }
        }
    }
    let particles = a.particles.unwrap_or(2000);
    let samples = a.samples.unwrap_or(3);
    let impacts = a.impacts.unwrap_or(400);
    // The DEM flags are checked before the flows run (minutes of work must not end in a
    // refusal of a flag the user gave at the start). The scaling laws' errors are a bootstrap over each speed's sequences, and the mass
    // curve needs a few impacts (`attrition analyze` refuses less).
    for (flag, v, min, why) in [
        (
            "--samples",
            samples,
            2,
            "sequences per speed (the errors are a bootstrap over them)",
        ),
        (
            "--impacts",
            impacts,
            3,
            "impacts per sequence (the mass curve is fitted)",
        ),
    ] {
        if v < min {
            bail!(attrition::error::InputError::new(
                flag,
                v,
                format!("must be >= {min} {why}")
            ));
        }
    }
    let dem = a.out.join("dem");
    let source = SampleSource {
        sample: None,
        particles: Some(if a.full { 2000 } else { particles }),
        pack_seed: 1,
        dem: DemParamsSource {
            preset: None,
            params: None,
        },
    };
    let sweep = SweepArgs {
        source,
        v0: if a.full {
            None
        } else {
            Some(
                a.v0.clone()
                    .unwrap_or_else(|| "22.43635875231176,28.98043719415294".into()),
            )
        },
        v0_min: 17.37,
        v0_max: 104.2,
        velocities: 8,
        sequences: if a.full { 8 } else { samples },
        impacts: if a.full { 400 } else { impacts },
        seed: 1,
        max_steps: attrition::dem::impact::ImpactParams::default().max_steps,
        threads: a.threads,
        shard: "0/1".into(),
        out: dem.clone(),
    };
    // --particles and --v0 by the sweep's own checks.
    sweep.source.check_particles()?;
    super::dem_sweep::speeds(&sweep)?;
    let _lock = OutLock::acquire(&a.out)?;
    let t0 = std::time::Instant::now();
    super::csf::run_default(&a.out.join("csf"))?;
    super::gcf::run_default(&a.out.join("gcf"))?;
    eprintln!("DEM sequences into {} …", dem.display());
    super::dem_sweep::run(&sweep).context("the DEM sweep of `attrition run` failed")?;
    super::analyze::run(&AnalyzeArgs {
        sweep: dem.clone(),
        phases: None,
        bootstrap: 200,
        seed: 1,
        partial: false,
        threads: a.threads,
        out: None,
        quiet: false,
    })?;
    let cmp = a.out.join("compare");
    super::compare::run_params(
        &CompareParams {
            csf: Some(a.out.join("csf")),
            gcf: Some(a.out.join("gcf")),
            dem: dem.clone(),
            fit: true,
            ..CompareParams::default()
        },
        &cmp,
        false,
    )?;
    let md = summary_md(&a.out, t0.elapsed().as_secs_f64())?;
    write_atomic(&a.out.join("summary.md"), md.as_bytes())?;
    println!("wrote {}", a.out.join("summary.md").display());
    Ok(())
}

fn est(v: &serde_json::Value) -> String {
    match (v["value"].as_f64(), v["err"].as_f64()) {
        // An error below the third decimal (a flow's recorded μ step) keeps one digit.
        (Some(x), Some(e)) if e < 5e-4 => format!("{x:.4} ± {e:.0e}"),
        (Some(x), Some(e)) => format!("{x:.3} ± {e:.3}"),
        _ => "—".into(),
    }
}

/// The fragmentation speed of the default body (2,000 particles, pack seed 1) from its phase
/// diagram, `validation/dem/phases/defaults/n2000_pack1` (16 speeds × 8 orientations; not
/// rerun by `attrition run`) [m/s]: value, standard error; and `v_a / v_f` there.
const DEFAULT_BODY_V_F: (f64, f64) = (174.59, 6.24);
const DEFAULT_BODY_VA_OVER_VF: (f64, f64) = (0.081, 0.018);

/// `OUT/summary.md` from the files the run wrote.
fn summary_md(out: &Path, wall: f64) -> Result<String> {
    let c: serde_json::Value = read_json(&out.join("compare/compare_summary.json"))?;
    let s: serde_json::Value = read_json(&out.join("dem/scaling.json"))?;
    let w: serde_json::Value = read_json(&out.join("dem/sweep_summary.json"))?;
    let mut m = String::new();
    let _ = writeln!(m, "# attrition run — summary\n");
    let _ = writeln!(
        m,
        "Both curvature flows and a DEM sequence study on the default scenes, aligned on the relative abraded mass μ = 1 − m_r (this invocation: {wall:.0} s wall; a resumed DEM sweep counts only the sequences it ran).\n"
    );
    let abrasion = c["abrasion_speeds"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|v| v.as_f64())
        .map(|v| format!("{v:.2}"))
        .collect::<Vec<_>>()
        .join(", ");
    let _ = writeln!(m, "## μ* of every model\n");
    let _ = writeln!(
        m,
        "| model | μ* (A): S/S0 = 0 | S/S0 = 0.01 | S/S0 = 0.05 | μ* (B): bilinear break of b/a on [0, {}] | b/a onset (+{}) | paper |",
        c["window"][1], c["onset_threshold"]
    );
    let _ = writeln!(m, "|---|---|---|---|---|---|---|");
    for model in ["csf", "gcf", "dem"] {
        let b = &c["mu_star"][model];
        let cell = |k: &str, none: &str| {
            if b[k].is_null() {
                format!("none: {}", b[none].as_str().unwrap_or(""))
            } else {
                est(&b[k])
            }
        };
        let level = |k: &str| {
            let v = &b["intact_levels"][k];
            if v.is_null() {
                format!(
                    "none: {}",
                    b["intact_levels_none"][k].as_str().unwrap_or("")
                )
            } else {
                est(v)
            }
        };
        let paper = if model == "csf" {
            "—".to_string()
        } else {
            PAPER_MU_STAR.to_string()
        };
        let _ = writeln!(
            m,
            "| {model} | {} | {} | {} | {} | {} | {paper} |",
            cell("intact", "intact_none"),
            level("0.01"),
            level("0.05"),
            cell("bilinear", "bilinear_none"),
            cell("onset", "onset_none")
        );
    }
    if let Ok(f) = read_json::<serde_json::Value>(&out.join("compare/fit.json")) {
        let _ = writeln!(
            m,
            "\nThe mean-field flow the DEM follows (`compare/fit.json`, `compare/compare_fit.png`): {}.",
            if f["p"].is_null() {
                format!("no fit ({})", f["none"].as_str().unwrap_or(""))
            } else {
                format!(
                    "V = K^P with P = {}{} (c/a, b/a, R, S/S0 on μ, weighted by their standard errors and a floor of {}), χ²/dof = {}",
                    est(&f["p"]),
                    if f["at_bound"].as_bool() == Some(true) { ", at the end of the range tried: a bound" } else { "" },
                    f["floor"],
                    f["chi2_per_dof"]
                        .as_f64()
                        .map_or("—".to_string(), |v| format!("{v:.1}"))
                )
            }
        );
    }
    if let Some(defs) = c["mu_star"]["dem"]["intact_by_definition"].as_object() {
        let _ = writeln!(
            m,
            "\nThe DEM's μ* (A) (S/S0 = 0) by the definition of the intact surface (`sequence.csv`; the paper's {PAPER_MU_STAR} beside them): {}.",
            ["detached", "undamaged", "first_layer"]
                .iter()
                .filter_map(|k| defs.get(*k).map(|v| format!(
                    "{k} {}",
                    if v.is_null() { "none".to_string() } else { est(v) }
                )))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let _ = writeln!(
        m,
        "\nThe DEM row pools the abrasion-phase speeds {} m/s; every speed on its own is in `compare/compare_summary.json`. The errors: DEM, bootstrap over sequences and the window end ± 0.1; flows, the recorded μ step and the window.\n",
        abrasion
    );
    let _ = writeln!(m, "## The DEM's phases\n");
    let speeds: Vec<f64> = w["speeds"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|sp| sp["v0"].as_f64())
        .collect();
    let default_body = w["sample"].as_str()
        == Some("packed on the fly: 2000 particles, dem pack defaults, seed 1");
    if default_body {
        let (vf, vf_err) = DEFAULT_BODY_V_F;
        let ratios: Vec<String> = speeds
            .iter()
            .map(|v| format!("{v:.2} m/s = {:.3} v_f", v / vf))
            .collect();
        let _ = writeln!(
            m,
            "The phase diagram of a 2,000-particle packing of pack seed 1 (`validation/dem/phases/defaults/n2000_pack1`, not rerun here; the same recipe as this body): v_f = {vf:.1} ± {vf_err:.1} m/s, v_a/v_f = {:.3} ± {:.3} (paper 0.124 ± 0.004). The speeds run: {}; the paper's abrasion phase ends at v_c = 0.224 v_f = {:.1} m/s.",
            DEFAULT_BODY_VA_OVER_VF.0,
            DEFAULT_BODY_VA_OVER_VF.1,
            ratios.join(", "),
            0.224 * vf
        );
    }
    let vc = if s["v_c"].is_null() {
        "not determined from these speeds (the fit needs three or more)".to_string()
    } else if s["v_c_at_bound"].as_bool() == Some(true) {
        format!(
            "{} m/s, at an end of its bracket: only a bound",
            est(&s["v_c"])
        )
    } else {
        format!("{} m/s", est(&s["v_c"]))
    };
    let _ = writeln!(
        m,
        "From the sequences (`dem/scaling.json`): v_c {vc}; abrasion-phase speeds {abrasion} m/s (cleavage speeds, if any, are shown apart in `compare/compare.png`).\n"
    );
    let _ = writeln!(m, "## The DEM study\n");
    let _ = writeln!(
        m,
        "{} particles, {} sequences, {} impacts. Scaling (`dem/scaling.json`; the paper's in brackets): α = {} by collapse, {} by lifetimes (2.1 ± 0.15); γ = {} (3.0 ± 0.07); late c/a = {}, b/a = {} (0.865, 0.925).\n",
        w["particles"], w["sequences"], w["impacts"], est(&s["alpha"]), est(&s["alpha_lifetime"]), est(&s["gamma"]), est(&s["saturated_c_over_a"]), est(&s["saturated_b_over_a"])
    );
    let _ = writeln!(
        m,
        "| v0 [m/s] | sequences | destroyed | final m_r | final c/a | final b/a | s per impact |"
    );
    let _ = writeln!(m, "|---|---|---|---|---|---|---|");
    for sp in w["speeds"].as_array().into_iter().flatten() {
        let f = |k: &str| sp[k].as_f64().unwrap_or(f64::NAN);
        let _ = writeln!(
            m,
            "| {:.2} | {} | {} | {:.3} | {:.3} | {:.3} | {:.2} |",
            f("v0"),
            sp["sequences"],
            sp["destroyed"],
            f("mean_final_m_r"),
            f("mean_final_c_over_a"),
            f("mean_final_b_over_a"),
            f("mean_wall_per_impact_s")
        );
    }
    let _ = writeln!(m, "\n## Figures\n");
    for (p, what) in [
        (
            "compare/compare.png",
            "b/a, R, S/S0, c/a against μ, every model, μ* of each marked with its value, the GCF face extinctions, the DEM cleavage speeds apart",
        ),
        (
            "dem/sequences.png",
            "every DEM sequence against impacts and against μ",
        ),
        (
            "dem/scaling_mass.png",
            "m_r against N, raw and collapsed on N v0^α",
        ),
        (
            "dem/scaling_shape.png",
            "c/a, b/a against N, raw and collapsed on N v0^γ",
        ),
        ("csf/csf.png", "the 2D flow"),
        ("gcf/gcf.png", "the 3D flow"),
    ] {
        let _ = writeln!(m, "- `{p}`: {what}");
    }
    Ok(m)
}
