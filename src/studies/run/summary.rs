//! `OUT/summary.md` of `attrition run`, from the files the run wrote and the body's phases.

use super::abrasion::{BodyPhases, V_C_OVER_V_F};
use crate::analysis::determined::Determined;
use crate::compare::PAPER_MU_STAR;
use crate::io::read_json;
use crate::paper::{
    ALPHA, ALPHA_ERR, GAMMA, GAMMA_ERR, SATURATED_B_OVER_A, SATURATED_C_OVER_A, VA_OVER_VF,
    VA_OVER_VF_ERR, VC_OVER_VF,
};
use crate::studies::error::Result;
use std::fmt::Write as _;
use std::path::Path;

/// A recorded estimate (`{value, err}`) as text; a quantity the data do not determine
/// (`analysis::determined`: `{value: null, reason}`, or `null` in older records) as
/// "not determined (reason)", never a value with a vanishing error.
fn est(v: &serde_json::Value) -> String {
    match (v["value"].as_f64(), v["err"].as_f64()) {
        (Some(x), Some(e)) => {
            // The rules of `analyze` and `compare --fit`: an error of a few ulps (a bootstrap
            // on data that do not vary) is no measurement. (An error of exactly 0 is a flow's:
            // a deterministic model, its μ read on its own samples.)
            let d = Determined::of(x, e);
            match d.estimate() {
                None if e != 0.0 => d.display(3),
                // An error below the third decimal (a flow's recorded μ step) keeps one digit.
                _ if e < 5e-4 => format!("{x:.4} ± {e:.0e}"),
                _ => format!("{x:.3} ± {e:.3}"),
            }
        }
        _ => match v["reason"].as_str() {
            Some(r) => format!("not determined ({r})"),
            None => "—".into(),
        },
    }
}

/// Whether a recorded estimate holds a value (not `null`, not `{value: null, reason}`).
fn has_value(v: &serde_json::Value) -> bool {
    v["value"].as_f64().is_some()
}

/// `OUT/summary.md` from the files the run wrote.
pub fn summary_md(out: &Path, wall: f64, phases: &BodyPhases, chosen: bool) -> Result<String> {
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
    // The sequences' abrasion speeds are those below the fitted v_c (or that kept a residue of
    // 0.1): by the body's phase diagram they are its abrasion phase only where it has one.
    let no_phase = phases.v_c <= phases.v_a.value;
    let pooled = if no_phase {
        format!(
            "speeds that kept a residue ({abrasion} m/s; the body has no abrasion phase by its phase diagram: v_a = {:.2} m/s >= v_c = {:.2} m/s)",
            phases.v_a.value, phases.v_c
        )
    } else {
        format!("abrasion-phase speeds {abrasion} m/s")
    };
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
            if f["p"].is_null() || f["none"].is_string() {
                format!("no fit ({})", f["none"].as_str().unwrap_or(""))
            } else if !has_value(&f["p"]) {
                format!(
                    "V = K^P, P {} (χ² least at {} on the powers tried)",
                    est(&f["p"]),
                    f["best_on_range"]
                        .as_f64()
                        .map_or("—".to_string(), |v| format!("{v:.3}"))
                )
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
    if c["mu_star"]["dem"]["bilinear"].is_null() && c["mu_star"]["dem"]["intact"].is_null() {
        let _ = writeln!(
            m,
            "\nThe DEM's μ* is not reached at these speeds ({} particles): the residue loses too little mass to get near μ ≈ {}.{} The comparison inside the abrasion phase at the paper's size is validation/dem/sequences/n12000_paper (running; its comparison goes to validation/compare). Speeds near or above v_c (`--v0`, or `--full`) reach larger μ.",
            w["particles"],
            PAPER_MU_STAR,
            if w["particles"].as_u64().is_some_and(|n| n < 12_000) {
                " Below 12,000 particles that is mostly a size effect, not the paper's abrasion phase: at the same speeds the default model's 2,000- and 4,000-particle residues level off after a few per cent while 8,000 and 12,000 keep abrading (validation/dem/sequences/size/RESULTS.md)."
            } else {
                ""
            }
        );
    }
    let _ = writeln!(
        m,
        "\nThe DEM row pools the {pooled}; every speed on its own is in `compare/compare_summary.json`. The errors: DEM, bootstrap over sequences and the window end ± 0.1; flows, the recorded μ step and the window.\n"
    );
    let _ = writeln!(m, "## The DEM's phases\n");
    let speeds: Vec<f64> = w["speeds"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|sp| sp["v0"].as_f64())
        .collect();
    let vf = phases.v_f.value;
    let ratios: Vec<String> = speeds
        .iter()
        .map(|v| format!("{v:.2} m/s = {:.3} v_f ({})", v / vf, phases.phase_of(*v)))
        .collect();
    let _ = writeln!(
        m,
        "The body's phases, from {}: v_a = {:.2} ± {:.2} m/s (first broken beam), v_f = {:.1} ± {:.1} m/s, v_a/v_f = {:.3} (paper {VA_OVER_VF} ± {VA_OVER_VF_ERR}); the abrasion phase ends at v_c = {V_C_OVER_V_F} v_f = {:.1} m/s (where the default model's residue stops levelling off, validation/dem/sequences/n2000_offset_healed; the paper's v_c is {VC_OVER_VF} v_f). The speeds run{}: {}.",
        phases.source,
        phases.v_a.value,
        phases.v_a.err,
        vf,
        phases.v_f.err,
        phases.v_a.value / vf,
        phases.v_c,
        if chosen {
            ", chosen log-spaced inside the abrasion phase v_a < v0 < v_c"
        } else {
            " (given)"
        },
        ratios.join(", ")
    );
    let vc = if !has_value(&s["v_c"]) {
        match s["v_c"]["reason"].as_str() {
            Some(r) => format!("not determined ({r})"),
            None => "not determined from these speeds (the fit needs three or more)".to_string(),
        }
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
        "From the sequences (`dem/scaling.json`): v_c {vc}; {pooled} (cleavage speeds, if any, are shown apart in `compare/compare.png`).\n"
    );
    let _ = writeln!(m, "## The DEM study\n");
    let _ = writeln!(
        m,
        "{} particles, {} sequences, {} impacts. Scaling (`dem/scaling.json`; the paper's in brackets): α = {} by collapse, {} by lifetimes ({ALPHA} ± {ALPHA_ERR}); γ = {} ({GAMMA:.1} ± {GAMMA_ERR}); late c/a = {}, b/a = {} ({SATURATED_C_OVER_A}, {SATURATED_B_OVER_A}).\n",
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
