//! The summary of a run (`gcf_summary.json`): volume rate and lifetime against Gauss–Bonnet,
//! face-pair extinctions, and the two `μ*` of DESIGN.md §5.
//!
//! * `volume_rate`: least-squares slope of `V(t)` (exact: `−4π`); `lifetime = V0 / |rate|`
//!   (exact: `V0/(4π)`).
//! * Face extinction per pair: the recorded event where the scheme has one (face share
//!   `zero`: the face leaves the polytope; the pair's value is the *later* of its two faces,
//!   when its intact area reaches zero; both faces are in `face_extinction_mu_faces`, located
//!   to `±EVENT_DMU/2` = `±5e-6`, see [`super::run`]), otherwise the power-law fit
//!   `S_pair = C (μ_e − μ)^p` (see [`crate::analysis::extinction`]) over `S_pair/S_pair(0)` in
//!   `[FIT_LO, FIT_HI]`. The exponent of that fit is reported in both cases.
//! * `mu_star_intact`: where `S/S0` reaches 0, i.e. the last pair's extinction;
//!   `mu_star_bilinear`: the break of the bilinear fit of `b/a(μ)` resampled on a uniform
//!   `μ` grid (so that the dense early steps do not dominate the fit) over the window
//!   `mu_star_bilinear_window = [0, μ_final]`. The break depends on that window (the rise of
//!   `b/a` after the a faces vanish is concave: 0.325 for `[0, 0.5]`, 0.285 for `[0, 0.95]`,
//!   validation/gcf/RESULTS.md), so the window is written beside it. `None` when `b/a` never
//!   rises above its plateau (by more than `BILINEAR_MIN_RISE`) or the break lies within
//!   `BILINEAR_EDGE` (fraction of the window) of either end: no break was resolved.

use super::run::GcfRun;
use super::stepper::RejectionCounts;
use super::{GcfParams, GcfSample, Scheme};
use crate::analysis::extinction::{crossing, fit_power_law, window};
use crate::analysis::fit_bilinear;
use crate::shape::FacePair;
use serde::Serialize;
use std::f64::consts::PI;

/// Lower end of the power-law fit window, as a fraction of the pair's initial area.
pub const FIT_LO: f64 = 0.02;
/// Upper end of the fit window.
pub const FIT_HI: f64 = 0.3;

/// Smallest rise of `b/a` above its initial value for a bilinear break to be reported.
pub const BILINEAR_MIN_RISE: f64 = 1e-6;
/// A bilinear break closer than this fraction of the window to its ends is not reported.
pub const BILINEAR_EDGE: f64 = 0.02;

/// The bilinear break of `y(x)` on `[x_lo, x_hi]` (`x` increasing), resampled on 401 uniform
/// points; `None` if `y` never rises by `BILINEAR_MIN_RISE` or the break is at an edge.
pub fn bilinear_break(x: &[f64], y: &[f64], x_lo: f64, x_hi: f64) -> Option<f64> {
    if x.len() < 4 || x_hi <= x_lo {
        return None;
    }
    let y0 = y[0];
    let rises = x
        .iter()
        .zip(y)
        .any(|(&xi, &yi)| xi <= x_hi && yi - y0 > BILINEAR_MIN_RISE);
    if !rises {
        return None;
    }
    let grid: Vec<f64> = (0..=400)
        .map(|k| x_lo + (x_hi - x_lo) * k as f64 / 400.0)
        .collect();
    let yg: Vec<f64> = grid.iter().map(|&m| interp(x, y, m)).collect();
    let m = fit_bilinear(&grid, &yg, x_lo, x_hi)?.mu_star;
    let edge = BILINEAR_EDGE * (x_hi - x_lo);
    (m > x_lo + edge && m < x_hi - edge).then_some(m)
}

/// One value per face pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct PairValues {
    /// The `a` faces (smallest, `b0 × c0`).
    pub a: Option<f64>,
    /// The `b` faces.
    pub b: Option<f64>,
    /// The `c` faces (largest, `a0 × b0`).
    pub c: Option<f64>,
}

impl PairValues {
    /// The value of `pair`.
    pub fn get(&self, pair: FacePair) -> Option<f64> {
        match pair {
            FacePair::A => self.a,
            FacePair::B => self.b,
            FacePair::C => self.c,
        }
    }

    fn set(&mut self, pair: FacePair, v: Option<f64>) {
        match pair {
            FacePair::A => self.a = v,
            FacePair::B => self.b = v,
            FacePair::C => self.c = v,
        }
    }
}

/// Two values per face pair: the faces on the `+` and `−` side of the pair's axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct PairFaces {
    /// The `a` faces.
    pub a: [Option<f64>; 2],
    /// The `b` faces.
    pub b: [Option<f64>; 2],
    /// The `c` faces.
    pub c: [Option<f64>; 2],
}

/// The `μ` at which a series falls below `level`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Crossing {
    /// The level.
    pub level: f64,
    /// Where it is first reached (linear interpolation between samples); `None` if never.
    pub mu: Option<f64>,
}

/// Levels of [`GcfSummary::intact_crossings`].
pub const INTACT_LEVELS: [f64; 4] = [0.1, 0.05, 0.02, 0.01];

/// The content of `gcf_summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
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
    /// Least-squares `dV/dt` over the run.
    pub volume_rate: f64,
    /// Gauss–Bonnet: `−4π`.
    pub volume_rate_exact: f64,
    /// Extrapolated lifetime `V0 / |volume_rate|`.
    pub lifetime: f64,
    /// Exact lifetime `V0 / (4π)`.
    pub lifetime_exact: f64,
    /// `μ` at which each face pair vanishes: the later of its two faces (events), or the
    /// power-law fit of the pair's area.
    pub face_extinction_mu: PairValues,
    /// Events only: `μ` at which each face vanishes, `[+, −]` side of the pair's axis (the two
    /// faces of a pair vanish at different `μ` on a discrete normal set).
    pub face_extinction_mu_faces: PairFaces,
    /// Time at which each face pair vanishes.
    pub face_extinction_t: PairValues,
    /// Exponent `p` of `S_pair ∝ (μ_e − μ)^p` fitted on the approach.
    pub face_extinction_exponent: PairValues,
    /// How `face_extinction_mu` was obtained: `event` or `power-law fit`.
    pub face_extinction_method: String,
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
}

/// Linear interpolation of `y(x)` at `xq` (x increasing).
fn interp(x: &[f64], y: &[f64], xq: f64) -> f64 {
    let k = x.partition_point(|&v| v < xq).clamp(1, x.len() - 1);
    let (x0, x1) = (x[k - 1], x[k]);
    let s = if x1 > x0 { (xq - x0) / (x1 - x0) } else { 0.0 };
    y[k - 1] + s * (y[k] - y[k - 1])
}

/// Pair area ratio column of a sample.
pub fn pair_column(s: &GcfSample, pair: FacePair) -> f64 {
    match pair {
        FacePair::A => s.s_a,
        FacePair::B => s.s_b,
        FacePair::C => s.s_c,
    }
}

/// Power-law fit of the extinction of `pair` on `μ`.
pub fn fit_pair(samples: &[GcfSample], pair: FacePair) -> Option<(f64, f64)> {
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

/// Builds the summary of `run` made with `p`.
pub fn summarize(p: &GcfParams, run: &GcfRun) -> GcfSummary {
    let s = &run.samples;
    let v0 = s[0].volume;
    // Least-squares slope of V(t).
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
    let rate = if stt > 0.0 { stv / stt } else { 0.0 };
    let mut mu_e = PairValues::default();
    let mut t_e = PairValues::default();
    let mut expo = PairValues::default();
    let by_event = run.extinction.iter().any(|e| e.is_some());
    let mus: Vec<f64> = s.iter().map(|x| x.mu).collect();
    let ts: Vec<f64> = s.iter().map(|x| x.t).collect();
    for pair in FacePair::ALL {
        let fit = fit_pair(s, pair);
        expo.set(pair, fit.map(|f| f.1));
        if by_event {
            let ev = run.extinction[pair as usize];
            mu_e.set(pair, ev.map(|e| e.mu));
            t_e.set(pair, ev.map(|e| e.t));
        } else if let Some((m, _)) = fit {
            mu_e.set(pair, Some(m));
            // Time at μ_e: V = V0 (1 − μ), with the measured rate beyond the last sample.
            let t = if m <= *mus.last().unwrap() {
                interp(&mus, &ts, m)
            } else {
                ts.last().unwrap() + (m - mus.last().unwrap()) * v0 / (-rate)
            };
            t_e.set(pair, Some(t));
        }
    }
    let mut faces = PairFaces::default();
    let axes0 = super::sample::initial_axes(p.initial_sides());
    for (i, e) in run.face_extinction.iter().enumerate() {
        let pair = super::sample::pair_of_axis_normal(i, axes0);
        let slot = match pair {
            FacePair::A => &mut faces.a,
            FacePair::B => &mut faces.b,
            FacePair::C => &mut faces.c,
        };
        slot[i % 2] = e.map(|e| e.mu);
    }
    let mu_star_intact = match (mu_e.a, mu_e.b, mu_e.c) {
        (Some(a), Some(b), Some(c)) => Some(a.max(b).max(c)),
        _ => None,
    };
    let mu_last = *mus.last().unwrap();
    let ba: Vec<f64> = s.iter().map(|x| x.b_over_a).collect();
    let mu_star_bilinear = bilinear_break(&mus, &ba, 0.0, mu_last);
    let intact: Vec<f64> = s.iter().map(|x| x.s_over_s0).collect();
    let intact_crossings = INTACT_LEVELS
        .iter()
        .map(|&level| Crossing {
            level,
            mu: crossing(&mus, &intact, level),
        })
        .collect();
    let polytope = p.scheme == Scheme::Polytope;
    GcfSummary {
        scheme: p.scheme.name().into(),
        citation: run.citation.into(),
        face_share: polytope.then(|| format!("{:?}", p.face_share).to_lowercase()),
        resolution: run.resolution,
        normals_requested: polytope.then_some(p.normals),
        volume_rate: rate,
        volume_rate_exact: -4.0 * PI,
        lifetime: if rate < 0.0 { v0 / -rate } else { 0.0 },
        lifetime_exact: v0 / (4.0 * PI),
        face_extinction_mu: mu_e,
        face_extinction_mu_faces: faces,
        face_extinction_t: t_e,
        face_extinction_exponent: expo,
        face_extinction_method: if by_event { "event" } else { "power-law fit" }.into(),
        mu_star_bilinear,
        mu_star_bilinear_window: [0.0, mu_last],
        mu_star_intact,
        intact_crossings,
        mu_final: mu_last,
        steps: run.stats.accepted,
        rejected: polytope.then_some(run.stats.rejected),
        rejected_by: polytope.then_some(run.stats.rejected_by),
        hull_rebuilds: polytope.then_some(run.stats.rebuilds),
        hull_flips: polytope.then_some(run.stats.flips),
        symbolic_factorisations: polytope.then_some(run.stats.symbolic),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
