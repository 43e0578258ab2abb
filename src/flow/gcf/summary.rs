//! The summary of a run (`gcf_summary.json`): volume rate and lifetime against Gauss–Bonnet,
//! face-pair extinctions, and the two `μ*` of docs/analysis.md §4.
//!
//! * `volume_rate`: least-squares slope of `V(t)` (exact: `−4π`); `lifetime = V0 / |rate|`
//!   (exact: `V0/(4π)`).
//! * Face extinction per pair: the recorded event where the scheme has one (face share
//!   `zero`: the face leaves the polytope; the pair's value is the *later* of its two faces,
//!   when its intact area reaches zero; both faces are in `face_extinction_mu_faces`, located
//!   to `±EVENT_DMU/2` = `±5e-6`, see [`super::polytope_scheme`]), otherwise from the series:
//!   the power-law fit `S_pair = C (μ_e − μ)^p` (see [`crate::fitting::extinction`]) over
//!   `S_pair/S_pair(0)` in `[FIT_LO, FIT_HI]` — but a face extinction must lie within the run:
//!   the fit's `μ_e` is reported only if it is `≤ μ_final` and not after the first sample at
//!   which `S_pair` is observed to be zero; otherwise that observed zero crossing is reported
//!   (a mesh face is gone when its last intact triangle leaves its plane), otherwise none.
//!   `face_extinction_methods` says which, per pair. The exponent of the fit is reported
//!   with events and with a fitted `μ_e`, not with an observed crossing.
//! * `mu_star_intact`: where `S/S0` reaches 0, i.e. the last pair's extinction;
//!   `mu_star_bilinear`: the break of the bilinear fit of `b/a(μ)` resampled on a uniform
//!   `μ` grid (so that the dense early steps do not dominate the fit) over the window
//!   `mu_star_bilinear_window = [0, μ_final]`. The break depends on that window (the rise of
//!   `b/a` after the a faces vanish is concave: 0.325 for `[0, 0.5]`, 0.285 for `[0, 0.95]`,
//!   validation/gcf/RESULTS.md), so the window is written beside it. `None` when no break is
//!   resolved by the criteria of [`crate::fitting::bilinear`]: `b/a` never rises above its
//!   plateau (by more than `BILINEAR_MIN_RISE`), the break lies within `BILINEAR_EDGE`
//!   (fraction of the window) of either end or has no rise after it, or the fitted rise is
//!   within the noise.
//! * `not_reported`: for every `null` result above, why it does not exist.

use super::row::{initial_axes, pair_of_axis_normal};
use super::scheme::GcfRun;
use super::stepper::RejectionCounts;
use super::{GcfParams, GcfRow};
use crate::fitting::bilinear::{self, NoBreak};
use crate::fitting::extinction::{crossing, fit_power_law, window};
use crate::fitting::fit_bilinear;
use crate::shape::FacePair;
use serde::{Deserialize, Deserializer, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// Lower end of the power-law fit window, as a fraction of the pair's initial area.
pub const FIT_LO: f64 = 0.02;
/// Upper end of the fit window.
pub const FIT_HI: f64 = 0.3;

/// Smallest rise of `b/a` above its initial value for a bilinear break to be reported.
pub const BILINEAR_MIN_RISE: f64 = bilinear::MIN_RISE;
/// A bilinear break closer than this fraction of the window to its ends is not reported.
pub const BILINEAR_EDGE: f64 = bilinear::EDGE;

/// The bilinear break of `y(x)` on `[x_lo, x_hi]` (`x` increasing), resampled on 401 uniform
/// points; `None` if no break is resolved ([`bilinear_break_or_why`]).
pub fn bilinear_break(x: &[f64], y: &[f64], x_lo: f64, x_hi: f64) -> Option<f64> {
    bilinear_break_or_why(x, y, x_lo, x_hi).ok()
}

/// The bilinear break of `y(x)` on `[x_lo, x_hi]`, fitted on 401 uniform points, or why no
/// break is resolved: the criteria of [`crate::fitting::bilinear`] (a rise above the first
/// value by more than `BILINEAR_MIN_RISE`, a break more than `BILINEAR_EDGE` of the window
/// from its ends with a positive slope after it, and a fitted rise of at least
/// `bilinear::MIN_SIGNIFICANCE` RMS residuals).
pub fn bilinear_break_or_why(x: &[f64], y: &[f64], x_lo: f64, x_hi: f64) -> Result<f64, NoBreak> {
    if x.len() < 4 || x_hi <= x_lo {
        return Err(NoBreak::TooFewPoints);
    }
    bilinear::check_rise(x, y, x_hi)?;
    let grid: Vec<f64> = (0..=400)
        .map(|k| x_lo + (x_hi - x_lo) * k as f64 / 400.0)
        .collect();
    let yg: Vec<f64> = grid.iter().map(|&m| interp(x, y, m)).collect();
    let fit = fit_bilinear(&grid, &yg, x_lo, x_hi).ok_or(NoBreak::TooFewPoints)?;
    bilinear::check_break(&fit, x_lo, x_hi)?;
    Ok(fit.mu_star)
}

/// One value per face pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct PairValues<T = f64> {
    /// The `a` faces (smallest, `b0 × c0`).
    pub a: Option<T>,
    /// The `b` faces.
    pub b: Option<T>,
    /// The `c` faces (largest, `a0 × b0`).
    pub c: Option<T>,
}

impl<T: Copy> PairValues<T> {
    /// The value of `pair`.
    pub fn get(&self, pair: FacePair) -> Option<T> {
        match pair {
            FacePair::A => self.a,
            FacePair::B => self.b,
            FacePair::C => self.c,
        }
    }

    fn set(&mut self, pair: FacePair, v: Option<T>) {
        match pair {
            FacePair::A => self.a = v,
            FacePair::B => self.b = v,
            FacePair::C => self.c = v,
        }
    }
}

/// Two values per face pair: the faces on the `+` and `−` side of the pair's axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct PairFaces {
    /// The `a` faces.
    pub a: [Option<f64>; 2],
    /// The `b` faces.
    pub b: [Option<f64>; 2],
    /// The `c` faces.
    pub c: [Option<f64>; 2],
}

/// The `μ` at which a series falls below `level`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Crossing {
    /// The level.
    pub level: f64,
    /// Where it is first reached (linear interpolation between samples); `None` if never.
    pub mu: Option<f64>,
}

/// Levels of [`GcfSummary::intact_crossings`].
pub const INTACT_LEVELS: [f64; 4] = [0.1, 0.05, 0.02, 0.01];

/// The content of `gcf_summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GcfSummary {
    /// `polytope` or `mesh`.
    pub scheme: String,
    /// The scheme's reference (time stepping included).
    pub citation: String,
    /// Polytope: Gauss-image share of the face normals (`zero` or `voronoi`).
    pub face_share: Option<String>,
    /// Number of normals (polytope) or vertices (mesh) actually used.
    pub resolution: usize,
    /// Polytope: Fibonacci normals requested (`--normals`).
    pub normals_requested: Option<usize>,
    /// The power `P` of the flow `V = K^P` (1: the Gauss curvature flow).
    pub power: f64,
    /// Least-squares `dV/dt` over the run.
    pub volume_rate: f64,
    /// Gauss–Bonnet: `−4π` (`P = 1`; `None` for `P ≠ 1`, where `dV/dt` is not constant).
    pub volume_rate_exact: Option<f64>,
    /// Extrapolated lifetime `V0 / |volume_rate|`.
    pub lifetime: f64,
    /// Exact lifetime `V0 / (4π)` (`P = 1`; `None` otherwise).
    pub lifetime_exact: Option<f64>,
    /// `μ` at which each face pair vanishes, always within the run (`≤ mu_final`): the later
    /// of its two faces (events), or the power-law fit of the pair's area, or where the area
    /// is observed to reach zero (see `face_extinction_methods`); `None` if the pair does not
    /// vanish within the run.
    pub face_extinction_mu: PairValues,
    /// Events only: `μ` at which each face vanishes, `[+, −]` side of the pair's axis (the two
    /// faces of a pair vanish at different `μ` on a discrete normal set).
    pub face_extinction_mu_faces: PairFaces,
    /// Time at which each face pair vanishes.
    pub face_extinction_t: PairValues,
    /// Exponent `p` of `S_pair ∝ (μ_e − μ)^p` fitted on the approach.
    pub face_extinction_exponent: PairValues,
    /// How `face_extinction_mu` was obtained: `event`, or the methods of
    /// `face_extinction_methods` that were used (`power-law fit` when no pair vanished).
    pub face_extinction_method: String,
    /// How each pair's `face_extinction_mu` was obtained: `event`, `power-law fit` (its `μ_e`
    /// lies within the run and before any observed zero), or `observed zero crossing` (the
    /// first sample at which the pair's intact area is zero, where the fit lies beyond it or
    /// beyond the run).
    #[serde(deserialize_with = "extinction_methods")]
    pub face_extinction_methods: PairValues<&'static str>,
    /// `μ*` from the bilinear fit of `b/a(μ)` over `mu_star_bilinear_window`; `None` if no
    /// break is resolved (b/a never rises, or the break is at the window's edge).
    pub mu_star_bilinear: Option<f64>,
    /// The `μ` window `[lo, hi]` of the bilinear fit (the break depends on it).
    pub mu_star_bilinear_window: [f64; 2],
    /// `μ*` where `S/S0` reaches zero (the last face pair).
    pub mu_star_intact: Option<f64>,
    /// Where `S/S0` falls below 0.1, 0.05, 0.02 and 0.01 (for comparison with a model whose
    /// intact surface has a noise floor, like the DEM's particle layer).
    pub intact_crossings: Vec<Crossing>,
    /// Final `μ`.
    pub mu_final: f64,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected trial steps (polytope; `None` for the mesh).
    pub rejected: Option<usize>,
    /// Rejected trial steps by reason (polytope).
    pub rejected_by: Option<RejectionCounts>,
    /// Hull rebuilds from scratch (flip repair stuck: a flat face left the polytope);
    /// polytope only.
    pub hull_rebuilds: Option<usize>,
    /// Edge flips done by the hull repairs over the run; polytope only.
    pub hull_flips: Option<usize>,
    /// Symbolic Cholesky factorisations (the sparsity pattern changed); polytope only.
    pub symbolic_factorisations: Option<usize>,
    /// Why a result above is `null`, keyed by its name (e.g. `mu_star_bilinear`,
    /// `face_extinction_mu.b`): a result that does not exist is not reported.
    pub not_reported: BTreeMap<String, String>,
}

/// The ways a pair's extinction is found (the values of `face_extinction_methods`).
pub const EXTINCTION_METHODS: [&str; 3] = ["event", "power-law fit", "observed zero crossing"];

/// Reads `face_extinction_methods` back: each value one of [`EXTINCTION_METHODS`].
fn extinction_methods<'de, D: Deserializer<'de>>(
    d: D,
) -> Result<PairValues<&'static str>, D::Error> {
    let named = |m: Option<String>| {
        m.map(|m| crate::error::recorded_name("face_extinction_methods", &m, &EXTINCTION_METHODS))
            .transpose()
    };
    let p = PairValues::<String>::deserialize(d)?;
    Ok(PairValues {
        a: named(p.a)?,
        b: named(p.b)?,
        c: named(p.c)?,
    })
}

/// Linear interpolation of `y(x)` at `xq` (x increasing).
fn interp(x: &[f64], y: &[f64], xq: f64) -> f64 {
    let k = x.partition_point(|&v| v < xq).clamp(1, x.len() - 1);
    let (x0, x1) = (x[k - 1], x[k]);
    let s = if x1 > x0 { (xq - x0) / (x1 - x0) } else { 0.0 };
    y[k - 1] + s * (y[k] - y[k - 1])
}

/// Pair area ratio column of a sample.
pub fn pair_column(s: &GcfRow, pair: FacePair) -> f64 {
    match pair {
        FacePair::A => s.s_a,
        FacePair::B => s.s_b,
        FacePair::C => s.s_c,
    }
}

/// Power-law fit of the extinction of `pair` on `μ`.
pub fn fit_pair(samples: &[GcfRow], pair: FacePair) -> Option<(f64, f64)> {
    let y: Vec<f64> = samples.iter().map(|s| pair_column(s, pair)).collect();
    let y0 = *y.first()?;
    if y0 <= 0.0 {
        return None;
    }
    let idx = window(&y, y0, FIT_LO, FIT_HI);
    let xs: Vec<f64> = idx.iter().map(|&i| samples[i].mu).collect();
    let ys: Vec<f64> = idx.iter().map(|&i| y[i]).collect();
    // The window must end near the floor: the fit needs the approach, not only the top.
    if y.last().copied().unwrap_or(1.0) / y0 > FIT_LO {
        return None;
    }
    fit_power_law(&xs, &ys).map(|f| (f.x_e, f.exponent))
}

/// Least-squares slope of `V(t)`.
fn volume_slope(s: &[GcfRow]) -> f64 {
    let n = s.len() as f64;
    let (mt, mv) = (
        s.iter().map(|x| x.t).sum::<f64>() / n,
        s.iter().map(|x| x.volume).sum::<f64>() / n,
    );
    let (mut stv, mut stt) = (0.0, 0.0);
    for x in s {
        stv += (x.t - mt) * (x.volume - mv);
        stt += (x.t - mt) * (x.t - mt);
    }
    if stt > 0.0 {
        stv / stt
    } else {
        0.0
    }
}

/// The extinction of one face pair.
struct PairExtinction {
    mu: Option<f64>,
    t: Option<f64>,
    exponent: Option<f64>,
    method: Option<&'static str>,
    why_not: Option<String>,
}

/// Face extinctions per pair, by event (`by_event`) or from the series: the power-law fit if
/// its `μ_e` lies within the run and not after the first sample at which the pair's area is
/// zero, otherwise that observed zero crossing, otherwise none.
fn pair_extinction(run: &GcfRun, pair: FacePair, by_event: bool) -> PairExtinction {
    let s = &run.samples;
    let mus: Vec<f64> = s.iter().map(|x| x.mu).collect();
    let ts: Vec<f64> = s.iter().map(|x| x.t).collect();
    let mu_last = mus[mus.len() - 1];
    let fit = fit_pair(s, pair);
    let name = pair.name();
    if by_event {
        let ev = run.extinction[pair as usize];
        return PairExtinction {
            mu: ev.map(|e| e.mu),
            t: ev.map(|e| e.t),
            exponent: fit.map(|f| f.1),
            method: ev.map(|_| "event"),
            why_not: ev.is_none().then(|| {
                format!("the {name} faces do not vanish within the run (mu_final = {mu_last:.4})")
            }),
        };
    }
    let area: Vec<f64> = s.iter().map(|x| pair_column(x, pair)).collect();
    let observed = crossing(&mus, &area, 0.0);
    let bound = observed.unwrap_or(mu_last).min(mu_last);
    let found = match (fit, observed) {
        (Some((m, p)), _) if m <= bound => Some((m, Some(p), "power-law fit")),
        (_, Some(m)) => Some((m, None, "observed zero crossing")),
        _ => None,
    };
    let why_not = found.is_none().then(|| match fit {
        Some((m, _)) => format!(
            "the power-law fit of the {name} faces' area vanishes at mu = {m:.4}, beyond the \
             end of the run (mu_final = {mu_last:.4}), and their area never reaches 0 within it"
        ),
        None => format!(
            "the {name} faces' area neither reaches 0 nor falls below {FIT_LO} of its initial \
             value (the power-law fit window) within the run (mu_final = {mu_last:.4})"
        ),
    });
    PairExtinction {
        mu: found.map(|f| f.0),
        t: found.map(|f| interp(&mus, &ts, f.0)),
        exponent: found.and_then(|f| f.1),
        method: found.map(|f| f.2),
        why_not,
    }
}

/// The faces' extinctions `[+, −]` per pair (events only).
fn face_values(p: &GcfParams, run: &GcfRun) -> PairFaces {
    let mut faces = PairFaces::default();
    let axes0 = initial_axes(p.initial_sides());
    for (i, e) in run.face_extinction.iter().enumerate() {
        let slot = match pair_of_axis_normal(i, axes0) {
            FacePair::A => &mut faces.a,
            FacePair::B => &mut faces.b,
            FacePair::C => &mut faces.c,
        };
        slot[i % 2] = e.map(|e| e.mu);
    }
    faces
}

/// The distinct methods used, in pair order (`power-law fit` if none).
fn method_summary(methods: &PairValues<&'static str>) -> String {
    let mut used: Vec<&str> = Vec::new();
    for m in FacePair::ALL.iter().filter_map(|&p| methods.get(p)) {
        if !used.contains(&m) {
            used.push(m);
        }
    }
    if used.is_empty() {
        "power-law fit".into()
    } else {
        used.join(", ")
    }
}

/// Builds the summary of `run` made with `p`.
pub fn summarize(p: &GcfParams, run: &GcfRun) -> GcfSummary {
    let s = &run.samples;
    let v0 = s[0].volume;
    let rate = volume_slope(s);
    let mut not_reported = BTreeMap::new();
    let mut mu_e: PairValues = PairValues::default();
    let mut t_e: PairValues = PairValues::default();
    let mut expo: PairValues = PairValues::default();
    let mut methods = PairValues::default();
    let by_event = run.extinction.iter().any(|e| e.is_some());
    for pair in FacePair::ALL {
        let e = pair_extinction(run, pair, by_event);
        mu_e.set(pair, e.mu);
        t_e.set(pair, e.t);
        expo.set(pair, e.exponent);
        methods.set(pair, e.method);
        if let Some(why) = e.why_not {
            not_reported.insert(format!("face_extinction_mu.{}", pair.name()), why);
        }
    }
    let mu_star_intact = match (mu_e.a, mu_e.b, mu_e.c) {
        (Some(a), Some(b), Some(c)) => Some(a.max(b).max(c)),
        _ => {
            not_reported.insert(
                "mu_star_intact".into(),
                "not every face pair vanishes within the run".into(),
            );
            None
        }
    };
    let mus: Vec<f64> = s.iter().map(|x| x.mu).collect();
    let mu_last = mus[mus.len() - 1];
    let ba: Vec<f64> = s.iter().map(|x| x.shape.b_over_a).collect();
    let mu_star_bilinear = match bilinear_break_or_why(&mus, &ba, 0.0, mu_last) {
        Ok(m) => Some(m),
        Err(why) => {
            not_reported.insert("mu_star_bilinear".into(), why.to_string());
            None
        }
    };
    let intact: Vec<f64> = s.iter().map(|x| x.shape.s_over_s0).collect();
    let intact_crossings = INTACT_LEVELS
        .iter()
        .map(|&level| Crossing {
            level,
            mu: crossing(&mus, &intact, level),
        })
        .collect();
    let polytope = p.polytope_knobs();
    let gauss_bonnet = p.power() == 1.0;
    if !gauss_bonnet {
        for key in ["volume_rate_exact", "lifetime_exact"] {
            not_reported.insert(
                key.into(),
                format!(
                    "V = K^P with P = {}: dV/dt = -integral of K^P dA is not a constant \
                     (Gauss-Bonnet gives -4 pi for P = 1 only)",
                    p.power()
                ),
            );
        }
    }
    GcfSummary {
        scheme: p.scheme.name().into(),
        citation: run.citation.into(),
        face_share: polytope.map(|t| format!("{:?}", t.face_share).to_lowercase()),
        resolution: run.resolution,
        normals_requested: polytope.map(|t| t.normals),
        power: p.power(),
        volume_rate: rate,
        volume_rate_exact: gauss_bonnet.then_some(-4.0 * PI),
        lifetime: if rate < 0.0 { v0 / -rate } else { 0.0 },
        lifetime_exact: gauss_bonnet.then_some(v0 / (4.0 * PI)),
        face_extinction_mu: mu_e,
        face_extinction_mu_faces: face_values(p, run),
        face_extinction_t: t_e,
        face_extinction_exponent: expo,
        face_extinction_method: if by_event {
            "event".into()
        } else {
            method_summary(&methods)
        },
        face_extinction_methods: methods,
        mu_star_bilinear,
        mu_star_bilinear_window: [0.0, mu_last],
        mu_star_intact,
        intact_crossings,
        mu_final: mu_last,
        steps: run.stats.accepted,
        rejected: polytope.map(|_| run.stats.rejected),
        rejected_by: polytope.map(|_| run.stats.rejected_by),
        hull_rebuilds: polytope.map(|_| run.stats.rebuilds),
        hull_flips: polytope.map(|_| run.stats.flips),
        symbolic_factorisations: polytope.map(|_| run.stats.symbolic),
        not_reported,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flow::gcf::stepper::StepStats;

    /// A synthetic run to `mu_end` whose a faces shrink as `S_a = 0.1 (μ_e − μ)²/μ_e²`, set to
    /// zero from `zero_from` on.
    fn shrinking_a(mu_e: f64, mu_end: f64, zero_from: f64) -> GcfRun {
        let samples = (0..=400)
            .map(|k| {
                let mu = mu_end * k as f64 / 400.0;
                let s_a = if mu >= zero_from {
                    0.0
                } else {
                    0.1 * ((mu_e - mu) / mu_e).powi(2)
                };
                GcfRow {
                    t: mu,
                    mu,
                    volume: 1.0 - mu,
                    area: 1.0,
                    a: 1.4,
                    b: 1.2,
                    c: 1.0,
                    shape: crate::shape::Descriptors::new_solid(
                        1.0 / 1.4,
                        1.2 / 1.4,
                        0.8,
                        0.9 + s_a,
                    ),
                    s_a,
                    s_b: 0.3,
                    s_c: 0.6,
                }
            })
            .collect();
        GcfRun {
            scheme: "test",
            citation: "",
            samples,
            extinction: [None; 3],
            face_extinction: [None; 6],
            resolution: 1,
            stats: StepStats::default(),
            volume_rate: Vec::new(),
            final_flow: None,
        }
    }

    #[test]
    fn a_face_extinction_lies_within_the_run() {
        // The fit's μ_e = 0.12 lies beyond the end of the run (0.105) and the area never
        // reaches zero: nothing is reported.
        let e = pair_extinction(&shrinking_a(0.12, 0.105, 1.0), FacePair::A, false);
        assert_eq!(e.mu, None);
        assert!(e.why_not.unwrap().contains("beyond the end of the run"));
        // The same, but the area is observed at zero from μ = 0.104: that crossing.
        let e = pair_extinction(&shrinking_a(0.12, 0.105, 0.104), FacePair::A, false);
        let m = e.mu.unwrap();
        assert!((0.104..0.1045).contains(&m), "{m}");
        assert_eq!(e.method, Some("observed zero crossing"));
        assert_eq!(e.exponent, None);
        // μ_e = 0.1 within the run and before the observed zero (at 0.1005): the fit.
        let e = pair_extinction(&shrinking_a(0.1, 0.12, 0.1005), FacePair::A, false);
        let m = e.mu.unwrap();
        assert!((m - 0.1).abs() < 1e-6, "{m}");
        assert_eq!(e.method, Some("power-law fit"));
        assert!((e.exponent.unwrap() - 2.0).abs() < 1e-3);
    }

    #[test]
    fn bilinear_break_is_found_inside_and_refused_at_the_edge_or_without_rise() {
        let x: Vec<f64> = (0..=200).map(|k| k as f64 / 200.0).collect();
        let y: Vec<f64> = x.iter().map(|&m| 0.8 + 0.5 * (m - 0.3).max(0.0)).collect();
        let m = bilinear_break(&x, &y, 0.0, 1.0).unwrap();
        assert!((m - 0.3).abs() < 1e-3, "{m}");
        // A plateau only (a run stopping before the first face pair vanishes): no break.
        let flat = vec![6.0 / 7.0; x.len()];
        assert_eq!(bilinear_break(&x, &flat, 0.0, 1.0), None);
        // The window ends before the rise: no break.
        assert_eq!(bilinear_break(&x, &y, 0.0, 0.3), None);
        // A straight rise from the start: the break sits at the window's edge.
        let line: Vec<f64> = x.iter().map(|&m| 0.8 + 0.5 * m).collect();
        assert_eq!(bilinear_break(&x, &line, 0.0, 1.0), None);
    }
}
