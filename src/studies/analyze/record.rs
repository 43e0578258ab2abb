//! `scaling.json`: the record of `analyze`, every law a `Determined` (value with error, or
//! the reason the data do not determine it), and its printed report.

use crate::analysis::determined::{self, Determined};
use crate::analysis::phase_diagram::Estimate;
use crate::analysis::scaling::{mean_curve, AnalyzeParams, Laws, SpeedGroup};
use crate::dem::sequence::SequenceRow;
use crate::paper::{
    ALPHA, ALPHA_ERR, BETA, BETA_ERR, GAMMA, GAMMA_ERR, SATURATED_B_OVER_A, SATURATED_C_OVER_A,
    VC_OVER_VF, VC_OVER_VF_ERR,
};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

use super::AnalyzeRun;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct SpeedOut {
    pub(super) v0: f64,
    /// `m_r^a` from the reached plateau (`analysis::scaling::Levels::m_plateau`: the mean
    /// residue after the last impact, where it lost less than 1 % of itself over the last
    /// quarter); `null` where the residue did not level off (`reason`).
    pub(super) value: Option<f64>,
    /// Its bootstrap error; `null` where the data do not determine `m_r^a` (`reason`).
    err: Option<f64>,
    /// Why `m_r^a` is not determined (`analysis::determined`); absent where it is.
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<String>,
    /// The mean residue after the last impact.
    pub(super) m_r_last: f64,
    /// `(m(3N/4) − m(N)) / m(3N/4)` of the mean residue.
    late_loss: Option<f64>,
    /// The asymptote `m_a` of the exponential fit m_a + (1 − m_a) e^(−N/N_c): an
    /// extrapolation, kept for comparison (`m_r^a` is `value`).
    pub(super) fit_m_a: f64,
    n_c: Determined,
    /// Whether the fit's plateau is reached (N_max >= 3 N_c, on a curve that left its
    /// initial value).
    reached: bool,
    /// Whether c/a or b/a rose by `SHAPE_RISE` (0.02) or more.
    shape_rises: bool,
    /// Whether c/a and b/a changed by less than `SHAPE_LEVEL` (0.01) since 3N/4.
    shape_levelled: bool,
    /// Mass and shape both levelled off after a rise: the late ratios are saturation values.
    saturated: bool,
    /// Root-mean-square residual of the fit m_a + (1 − m_a) e^(−N/N_c) to <m_r>(N): how well
    /// the paper's f ≈ exp(−x) describes this speed.
    fit_rms: f64,
    sequences: usize,
    destroyed: usize,
    /// `⟨c/a⟩`, `⟨b/a⟩` over the last tenth of the sequences (those still alive there).
    late_c_over_a: Option<f64>,
    late_b_over_a: Option<f64>,
    /// Standard errors of `late_c_over_a`, `late_b_over_a` over the sequences; `null` where
    /// every sequence gives the same value (an error that vanishes is none).
    late_c_over_a_err: Option<f64>,
    late_b_over_a_err: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Dispersions {
    alpha: Option<[f64; 2]>,
    gamma: Option<[f64; 2]>,
    gamma_pca: Option<[f64; 2]>,
}

/// `scaling.json`. Every law is a [`Determined`]: `{value, err}`, or `{value: null, err: null,
/// reason}` where the data do not determine it (`analysis::determined`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScalingRecord {
    pub(super) v_c: Determined,
    /// Whether the fitted v_c lies at an end of its search bracket (then it is only a bound,
    /// and beta with it is not determined by the data).
    v_c_at_bound: Option<bool>,
    /// The bracket v_c was searched in \[m/s\]: above the fastest speed that kept a residue,
    /// at or below the first faster one that destroyed it.
    v_c_bracket: Option<[f64; 2]>,
    /// The amplitude `A` of the fit `m_r^a = A (v_c − v0)^β` (its point estimate), so the
    /// figure's power law can be redrawn from this record.
    pub(super) v_c_amplitude: Option<f64>,
    v_f: Determined,
    vc_over_vf: Determined,
    /// `v_c` by the plateau of the residue (`analysis::scaling::plateau_reading`): between
    /// the fastest speed below which every residue levelled off and the next one; the error
    /// is half the bracket.
    v_c_plateau: Determined,
    vc_plateau_over_vf: Determined,
    /// Its data: every speed's relative loss over the last quarter of the sequences, the
    /// bracket, the threshold.
    plateau: Option<PlateauOut>,
    pub(super) alpha: Determined,
    alpha_lifetime: Determined,
    pub(super) beta: Determined,
    pub(super) gamma: Determined,
    gamma_pca: Determined,
    /// The shape collapse with γ := α (μ-universality): D of c/a, b/a at γ = α beside D at
    /// the best γ, and their ratio with its bootstrap error.
    gamma_at_alpha: Option<crate::analysis::scaling::GammaAtAlpha>,
    gamma_at_alpha_ratio: Determined,
    pub(super) m_r_asymptotic: Vec<SpeedOut>,
    /// The speeds γ is measured on: abrasion-phase speeds whose shape rises.
    gamma_speeds: Vec<f64>,
    /// The speeds whose late ratios are the saturation values.
    saturated_speeds: Vec<f64>,
    /// Speeds of a `--partial` analysis left out: fewer than two finished sequences (no
    /// bootstrap error), `[v0, sequences]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    speeds_left_out: Vec<[f64; 2]>,
    saturated_c_over_a: Determined,
    saturated_b_over_a: Determined,
    /// `[D at the exponent, D unscaled]` of every collapse.
    collapse_dispersion: Dispersions,
    pub(super) abrasion_speeds: Vec<f64>,
    pub(super) n_max: usize,
    pub(super) sequences: usize,
    bootstrap: usize,
    partial: bool,
    paper: Paper,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct PlateauOut {
    /// `[v0, (m(3N/4) − m(N)) / m(3N/4)]` per speed.
    late_loss: Vec<[f64; 2]>,
    levelled_up_to: Option<f64>,
    first_not_levelled: Option<f64>,
    threshold: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Paper {
    vc_over_vf: [f64; 2],
    alpha: [f64; 2],
    beta: [f64; 2],
    gamma: [f64; 2],
    saturated_c_over_a: f64,
    saturated_b_over_a: f64,
}

/// Whether the mean curves of `get` of every speed in `gs` never leave their initial values
/// (`analysis::determined::never_leaves_initial`); `true` for no speed.
fn curves_flat(gs: &[&SpeedGroup], n_max: usize, get: fn(&SequenceRow) -> f64) -> bool {
    gs.iter().all(|g| {
        let s: Vec<&[SequenceRow]> = g.sequences.iter().map(|x| x.as_slice()).collect();
        let c = mean_curve(&s, n_max, get, false);
        determined::never_leaves_initial(&c.iter().map(|p| p.1).collect::<Vec<_>>())
    })
}

/// The record of the laws `laws` of `groups` with their bootstrap `reps`: every law
/// [`Determined`] by the rules of `analysis::determined` (a fit at its bound, a vanishing or
/// non-finite error, a curve that never leaves its initial value: undetermined, with why).
pub(super) fn summarise(
    laws: &Laws,
    reps: &[Laws],
    groups: &[SpeedGroup],
    v_f: Option<Estimate>,
    a: &AnalyzeRun,
    p: &AnalyzeParams,
    speeds_left_out: Vec<[f64; 2]>,
) -> ScalingRecord {
    let rep =
        |f: &dyn Fn(&Laws) -> Option<f64>| -> Vec<f64> { reps.iter().filter_map(f).collect() };
    // The point estimate with its bootstrap error, or why the data do not determine it.
    let det = |f: &dyn Fn(&Laws) -> Option<f64>, none: &str| match f(laws) {
        Some(v) => Determined::from_bootstrap(v, &rep(f)),
        None => Determined::undetermined(none),
    };
    let all: Vec<&SpeedGroup> = groups.iter().collect();
    let ab: Vec<&SpeedGroup> = groups
        .iter()
        .filter(|g| laws.abrasion.contains(&g.v0))
        .collect();
    let n_max = laws.n_max;
    let mass_flat = curves_flat(&all, n_max, |r| r.m_r);
    let c_flat = curves_flat(&ab, n_max, |r| r.c_over_a());
    let b_flat = curves_flat(&ab, n_max, |r| r.b_over_a());
    let c_pca_flat = curves_flat(&ab, n_max, |r| r.c_over_a_pca);
    let b_pca_flat = curves_flat(&ab, n_max, |r| r.b_over_a_pca);
    let no_abrasion = ab.is_empty();
    let flat = |cond: bool, what: &str| {
        if no_abrasion {
            "no abrasion-phase speed".to_string()
        } else if cond {
            format!("{}: {what}", determined::NEVER_LEAVES_INITIAL)
        } else {
            String::new()
        }
    };
    // A shape law: undetermined without abrasion-phase speeds or on curves that never move.
    let shape_law = |d: Determined, cond: bool, what: &str| {
        let why = flat(cond, what);
        d.unless(!why.is_empty(), why)
    };
    let bracket = laws.critical.map_or(String::new(), |c| {
        format!(
            "v_c = {:.2} m/s at an end of its bracket [{:.2}, {:.2}] m/s: only a bound",
            c.v_c, c.bracket[0], c.bracket[1]
        )
    });
    let at_bound = laws.critical.is_some_and(|c| c.at_bound);
    let no_critical = format!(
        "{}: {} speed(s) whose residue levelled off with m_r^a > {}, for the three parameters \
         of m_r^a = A (v_c - v0)^beta; at least {} needed",
        determined::NO_DEGREES_OF_FREEDOM,
        laws.critical_points,
        crate::analysis::scaling::M_FLOOR,
        crate::analysis::scaling::CRITICAL_MIN_POINTS
    );
    let no_critical = no_critical.as_str();
    let v_c = det(&|l| l.critical.map(|c| c.v_c), no_critical).at_bound(at_bound, &bracket);
    let beta = det(&|l| l.critical.map(|c| c.beta), no_critical).at_bound(at_bound, &bracket);
    // A standard error over sequences that vanishes (every sequence the same) is none.
    let late_err = |e: Estimate| Determined::of(e.value, e.err).estimate().map(|e| e.err);
    let m_r_asymptotic = laws
        .asymptotes
        .iter()
        .enumerate()
        .map(|(k, (v0, asy))| {
            let g = &groups[k];
            let never = format!("{}: m_r stays 1", determined::NEVER_LEAVES_INITIAL);
            let lv = laws.levels[k];
            let m_a = match lv.m_plateau {
                Some(m) => Determined::from_bootstrap(
                    m,
                    &rep(&|l| l.levels.get(k).and_then(|p| p.m_plateau)),
                ),
                None => Determined::undetermined(format!(
                    "{}: the mean residue lost {} of itself over the last quarter (levelled \
                     below {})",
                    determined::NOT_LEVELLED,
                    lv.late_loss.map_or("-".into(), |l| format!("{l:.4}")),
                    crate::analysis::scaling::PLATEAU_LOSS
                )),
            }
            .unless(asy.flat, never.clone());
            let n_c = Determined::from_bootstrap(
                asy.n_c,
                &rep(&|l| l.asymptotes.get(k).map(|p| p.1.n_c)),
            )
            .at_bound(
                asy.at_bound,
                &format!(
                    "N_c = {:.3} at an end of its bracket [{}, {}] impacts",
                    asy.n_c,
                    crate::analysis::scaling::N_C_BRACKET.0,
                    crate::analysis::scaling::N_C_BRACKET.1
                ),
            )
            .unless(asy.flat, never);
            SpeedOut {
                v0: *v0,
                value: m_a.value(),
                err: m_a.estimate().map(|e| e.err),
                reason: m_a.reason().map(str::to_string),
                m_r_last: lv.m_last,
                late_loss: lv.late_loss,
                fit_m_a: asy.m_a,
                n_c,
                reached: asy.reached,
                shape_rises: lv.shape_rises,
                shape_levelled: lv.shape_levelled,
                saturated: lv.saturated(),
                fit_rms: asy.rms,
                sequences: g.sequences.len(),
                destroyed: g
                    .sequences
                    .iter()
                    .filter(|s| s.last().is_some_and(|r| r.particles <= 1))
                    .count(),
                late_c_over_a: laws.late_ratios.get(k).and_then(|p| p.1).map(|e| e.value),
                late_b_over_a: laws.late_ratios.get(k).and_then(|p| p.2).map(|e| e.value),
                late_c_over_a_err: laws.late_ratios.get(k).and_then(|p| p.1).and_then(late_err),
                late_b_over_a_err: laws.late_ratios.get(k).and_then(|p| p.2).and_then(late_err),
            }
        })
        .collect();
    let pair = |c: Option<crate::analysis::scaling::Collapse>| {
        c.map(|c| [c.dispersion, c.dispersion_unscaled])
    };
    let v_f = v_f.map_or_else(
        || Determined::undetermined("no --phases given"),
        Determined::from,
    );
    let plateau_v_c = match &laws.plateau {
        None => Determined::undetermined("the sequences are shorter than 4 impacts"),
        Some(p) => match (p.v_c, p.levelled_up_to) {
            (Some(e), _) => Determined::of(e.value, e.err),
            (None, None) => Determined::undetermined(
                "not located: the slowest speed's residue did not level off",
            ),
            (None, Some(_)) => Determined::undetermined(format!(
                "{}: every speed's residue levelled off (v_c is above the fastest)",
                determined::AT_BOUND
            )),
        },
    };
    let no_collapse = "no collapse: fewer than two speeds, or a dispersion that varies by less \
                       than 5 % over [0, 8] or is least at its end";
    let alpha = det(&|l| l.alpha.map(|c| c.exponent), no_collapse).unless(
        mass_flat,
        format!(
            "{}: m_r stays 1 at every speed",
            determined::NEVER_LEAVES_INITIAL
        ),
    );
    let alpha_lifetime = det(
        &|l| l.alpha_lifetime,
        "fewer than two speeds whose mean residual mass fell to 0.9 or below",
    );
    // γ only from abrasion-phase speeds whose shape rises (issue 32 item 3): flat ratios
    // collapse at any γ.
    let rising = format!(
        "{}: {} abrasion-phase speed(s) whose c/a or b/a rose by {} or more; a collapse needs 2",
        determined::DOES_NOT_RISE,
        laws.gamma_speeds.len(),
        crate::analysis::scaling::SHAPE_RISE
    );
    let few_rising = laws.gamma_speeds.len() < 2;
    let gamma = shape_law(
        det(&|l| l.gamma.map(|c| c.exponent), no_collapse),
        c_flat && b_flat,
        "c/a and b/a of every abrasion-phase speed",
    )
    .unless(few_rising, rising.clone());
    let gamma_pca = shape_law(
        det(&|l| l.gamma_pca.map(|c| c.exponent), no_collapse),
        c_pca_flat && b_pca_flat,
        "the principal-axis c/a and b/a of every abrasion-phase speed",
    )
    .unless(few_rising, rising.clone());
    let gamma_at_alpha_ratio = shape_law(
        det(
            &|l| l.gamma_at_alpha.map(|g| g.ratio),
            "needs alpha, gamma and a best gamma that leaves a dispersion",
        ),
        c_flat && b_flat,
        "c/a and b/a of every abrasion-phase speed",
    );
    // The ratio to the best γ's dispersion says nothing where that γ is not determined.
    let gamma_at_alpha_ratio = match (gamma.reason(), alpha.reason()) {
        (Some(r), _) => Determined::undetermined(format!("gamma is not determined: {r}")),
        (None, Some(r)) => Determined::undetermined(format!("alpha is not determined: {r}")),
        _ => gamma_at_alpha_ratio,
    };
    // Saturation values only where mass and shape both levelled off after a rise.
    let per_speed: Vec<String> = laws
        .levels
        .iter()
        .map(|l| {
            format!(
                "{:.2} m/s: mass {}, shape {}",
                l.v0,
                if l.mass_levelled {
                    "levelled"
                } else {
                    "falling"
                },
                match (l.shape_rises, l.shape_levelled) {
                    (false, _) => "did not rise",
                    (true, true) => "rose and levelled",
                    (true, false) => "still rising",
                }
            )
        })
        .collect();
    let saturated = format!(
        "{}: no speed whose mass and shape both levelled off after c/a or b/a rose ({})",
        determined::NOT_LEVELLED,
        per_speed.join("; ")
    );
    let saturated_c_over_a = det(&|l| l.saturated_c_over_a, &saturated);
    let saturated_b_over_a = det(&|l| l.saturated_b_over_a, &saturated);
    ScalingRecord {
        vc_over_vf: v_c.ratio(&v_f),
        v_c,
        v_c_at_bound: laws.critical.map(|c| c.at_bound),
        v_c_bracket: laws.critical.map(|c| c.bracket),
        v_c_amplitude: laws.critical.map(|c| c.a),
        vc_plateau_over_vf: plateau_v_c.ratio(&v_f),
        v_f,
        v_c_plateau: plateau_v_c,
        plateau: laws.plateau.as_ref().map(|p| PlateauOut {
            late_loss: p.late_loss.iter().map(|&(v, l)| [v, l]).collect(),
            levelled_up_to: p.levelled_up_to,
            first_not_levelled: p.first_not_levelled,
            threshold: crate::analysis::scaling::PLATEAU_LOSS,
        }),
        alpha,
        alpha_lifetime,
        beta,
        gamma,
        gamma_pca,
        gamma_at_alpha: laws.gamma_at_alpha,
        gamma_at_alpha_ratio,
        m_r_asymptotic,
        gamma_speeds: laws.gamma_speeds.clone(),
        saturated_speeds: laws.saturated_speeds.clone(),
        speeds_left_out,
        saturated_c_over_a,
        saturated_b_over_a,
        collapse_dispersion: Dispersions {
            alpha: pair(laws.alpha),
            gamma: pair(laws.gamma),
            gamma_pca: pair(laws.gamma_pca),
        },
        abrasion_speeds: laws.abrasion.clone(),
        n_max: laws.n_max,
        sequences: groups.iter().map(|g| g.sequences.len()).sum(),
        bootstrap: p.bootstrap,
        partial: a.partial,
        paper: Paper {
            vc_over_vf: [VC_OVER_VF, VC_OVER_VF_ERR],
            alpha: [ALPHA, ALPHA_ERR],
            beta: [BETA, BETA_ERR],
            gamma: [GAMMA, GAMMA_ERR],
            saturated_c_over_a: SATURATED_C_OVER_A,
            saturated_b_over_a: SATURATED_B_OVER_A,
        },
    }
}

fn fmt(e: &Determined) -> String {
    e.display(3)
}

/// [`fmt`] with the unit after a value (none after a reason).
fn with_unit(e: &Determined, unit: &str) -> String {
    if e.is_determined() {
        format!("{} {unit}", e.display(3))
    } else {
        e.display(3)
    }
}

impl ScalingRecord {
    /// Reads the record `analyze` wrote into `dir` (`dir/scaling.json`).
    pub fn read(dir: &Path) -> Result<Self, crate::io::OutputError> {
        crate::io::read_json(&dir.join("scaling.json"))
    }

    /// The report `analyze` prints of this record written into `out`: a line per speed, then
    /// the laws beside the paper's values (each line ends in a newline).
    pub fn report(&self, out: &Path) -> String {
        report(self, out)
    }
}

fn report(j: &ScalingRecord, out: &Path) -> String {
    let mut r = String::new();
    for s in &j.m_r_asymptotic {
        let m_a = match (s.value, s.err, &s.reason) {
            (Some(v), Some(e), _) => format!("{v:.4} ± {e:.4}"),
            (_, _, r) => format!(
                "not determined ({}; after the last impact {:.4}, the fit's asymptote {:.4})",
                r.as_deref().unwrap_or(""),
                s.m_r_last,
                s.fit_m_a
            ),
        };
        let n_c = match s.n_c.estimate() {
            Some(e) => format!("{:.1} ± {:.1}", e.value, e.err),
            None => s.n_c.display(1),
        };
        let _ = writeln!(
            r,
            "v0 = {:>7.2} m/s: m_r^a = {m_a}, N_c = {n_c}{} ({} sequences, {} destroyed); late c/a = {}, b/a = {}",
            s.v0,
            if s.reached { "" } else { " (the fit's plateau not reached)" },
            s.sequences,
            s.destroyed,
            s.late_c_over_a.map_or("-".into(), |v| format!("{v:.3}")),
            s.late_b_over_a.map_or("-".into(), |v| format!("{v:.3}"))
        );
    }
    let _ = writeln!(r, "abrasion-phase speeds: {:?} m/s", j.abrasion_speeds);
    let _ = writeln!(
        r,
        "speeds whose shape rises (gamma): {:?} m/s; whose mass and shape levelled (saturation): {:?} m/s",
        j.gamma_speeds, j.saturated_speeds
    );
    let _ = writeln!(
        r,
        "v_c = {}, v_c/v_f = {} (paper {VC_OVER_VF} ± {VC_OVER_VF_ERR})",
        with_unit(&j.v_c, "m/s"),
        fmt(&j.vc_over_vf)
    );
    if let Some(p) = &j.plateau {
        let bracket = match (p.levelled_up_to, p.first_not_levelled) {
            (Some(lo), Some(hi)) => format!(
                "{}, v_c/v_f = {} (between {lo:.2} m/s, the fastest below which every residue levelled off, and {hi:.2} m/s, which did not)",
                with_unit(&j.v_c_plateau, "m/s"),
                fmt(&j.vc_plateau_over_vf)
            ),
            (None, _) => "not located: the slowest speed's residue did not level off".into(),
            (Some(_), None) => {
                "not located: every speed's residue levelled off (a bound: above the fastest)"
                    .into()
            }
        };
        let _ = writeln!(
            r,
            "v_c by the plateau (loss < {} of the residue over the last quarter) = {bracket}",
            p.threshold
        );
    }
    let _ = writeln!(r, "beta = {} (paper {BETA} ± {BETA_ERR})", fmt(&j.beta));
    let _ = writeln!(
        r,
        "alpha = {} by collapse, {} by lifetimes (paper {ALPHA} ± {ALPHA_ERR})",
        fmt(&j.alpha),
        fmt(&j.alpha_lifetime)
    );
    let _ = writeln!(
        r,
        "gamma = {} (bounding box), {} (principal axes) (paper {GAMMA:.1} ± {GAMMA_ERR})",
        fmt(&j.gamma),
        fmt(&j.gamma_pca)
    );
    if let Some(g) = j.gamma_at_alpha {
        let _ = writeln!(
            r,
            "c/a, b/a collapse with gamma := alpha = {:.2}: dispersion {:.3e}, {} x the best gamma's {:.3e} (unscaled {:.3e}; 1 = alpha collapses the shapes as well)",
            g.alpha,
            g.dispersion_at_alpha,
            fmt(&j.gamma_at_alpha_ratio),
            g.dispersion_at_gamma,
            g.dispersion_unscaled
        );
    }
    let _ = writeln!(
        r,
        "saturated c/a = {}, b/a = {} (paper {SATURATED_C_OVER_A}, {SATURATED_B_OVER_A}); wrote {}",
        fmt(&j.saturated_c_over_a),
        fmt(&j.saturated_b_over_a),
        out.display()
    );
    r
}
