//! The run loop: build the initial curve, step it on the time grid until `μ ≥ μ_max` (or
//! `t ≥ t_max`), record samples every `Δμ`, and summarise.
//!
//! Every step checks that the area did not grow (the flow shrinks it at the rate 2π; a growth
//! beyond `1e-3 A0` in one step is a blow-up) and is finite; every sample checks that the curve is still embedded
//! (`shape::polygon::first_self_intersection`). A failed check stops the run with an error,
//! so no caller ever gets a series of garbage.
//!
//! The measured area rate is the slope of the least-squares line through `A(t)` over the whole
//! run, in the continuous `L²` sense (`A` piecewise linear between steps, integrals exact), so
//! the many small steps near `t = 0` do not weigh more than the rest.

use super::bgn::Bgn;
use super::crystalline::Crystalline;
use super::curve::{initial_polygon, min_edge, resample_keep_corners};
use super::explicit::Explicit;
use super::params::{CsfParams, InitialShape, Scheme};
use super::row::{CsfRow, Reference};
use super::time_grid::TimeGrid;
use super::{CsfError, CsfScheme};
use crate::error::InputError;
use crate::fitting::{resolved_break, BilinearFit, NoBreak};
use crate::math::Vec2;
use crate::shape::polygon::first_self_intersection;
use crate::shape::polygon_area;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::time::Instant;

/// Library-only switches (not part of the physics parameters).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// Refuse explicit steps above the stability bound `h²/2` (default true). Off: the run is
    /// forced and the blow-up is detected instead.
    pub check_stability: bool,
    /// Keep the curve of every sample (for tests and figures). Default false.
    pub record_curves: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            check_stability: true,
            record_curves: false,
        }
    }
}

/// What a run reports besides its samples (`csf_summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CsfSummary {
    /// Scheme name.
    pub scheme: String,
    /// Its reference.
    pub citation: String,
    /// Vertices of the discrete curve (the resolution `M`; for crystalline the number of
    /// normals actually used).
    pub vertices: usize,
    /// Number of fixed normals (crystalline only).
    pub normals: Option<usize>,
    /// Time order of BGN (1 or 2; growing steps near t = 0 always use 1).
    pub time_order: Option<u8>,
    /// Initial area of the discrete curve.
    pub area0: f64,
    /// Initial perimeter of the input polygon.
    pub perimeter0: f64,
    /// Measured `dA/dt`: slope of the least-squares line through `A(t)` over the run; `None`
    /// when the run abrades less than [`AREA_RATE_MIN_MU`] by the exact law (too short to
    /// measure a rate).
    pub area_rate: Option<f64>,
    /// The power `P` of `V = κ^P` (1: the curve-shortening flow).
    pub power: f64,
    /// The exact rate, `−2π` (`None` for `P ≠ 1`: `dA/dt = −∫κ^P ds` is not constant).
    pub area_rate_exact: Option<f64>,
    /// `|area_rate + 2π| / 2π` (`None` with `area_rate`).
    pub area_rate_rel_error: Option<f64>,
    /// `max_t |A(t) − (A0 − 2πt)| / A0` over every step (`None` for `P ≠ 1`).
    pub area_law_max_rel_dev: Option<f64>,
    /// Final time.
    pub t_end: f64,
    /// Final `μ`.
    pub mu_end: f64,
    /// Time steps taken.
    pub steps: usize,
    /// Smallest and largest step.
    pub dt_smallest: f64,
    /// Largest step taken.
    pub dt_largest: f64,
    /// Minimum edge length of the initial discrete curve.
    pub h0: f64,
    /// Flat tolerance used for `flat_fraction`.
    pub delta: f64,
    /// `μ*` of the bilinear fit of `b/a(μ)` over `[0, μ_end]` (fitting::fit_bilinear), if
    /// the series has a break by the criteria of [`crate::fitting::bilinear`] (`b/a` rises
    /// above its initial value, from a plateau, significantly); `None` otherwise (a square:
    /// `b/a ≡ 1`; a regular hexagon: `b/a` rises from the start).
    pub mu_star_bilinear: Option<f64>,
    /// The whole bilinear fit (`None` with `mu_star_bilinear`).
    pub bilinear: Option<BilinearFit>,
    /// First sampled `μ` at which the flat fraction is zero.
    pub mu_flat_zero: Option<f64>,
    /// Initial and final circularity.
    pub r_initial: f64,
    /// Final circularity.
    pub r_final: f64,
    /// Wall time of the run loop \[s\] (not deterministic; everything else is).
    pub wall_time_s: f64,
    /// Why a result above is `None` (`area_rate`, `mu_star_bilinear`), keyed by its name: a
    /// result that does not exist is not reported.
    pub not_reported: BTreeMap<String, String>,
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct CsfRun {
    /// Samples, `t = 0` first.
    pub samples: Vec<CsfRow>,
    /// The summary.
    pub summary: CsfSummary,
    /// The initial polygon (corners, counter-clockwise).
    pub corners: Vec<Vec2>,
    /// The curve of every sample, if asked for.
    pub curves: Vec<Vec<Vec2>>,
}

/// Builds the scheme for `params` on the validated polygon `corners`.
pub fn build_scheme(
    corners: &[Vec2],
    params: &CsfParams,
    options: RunOptions,
) -> Result<Box<dyn CsfScheme>, CsfError> {
    Ok(match params.scheme {
        Scheme::Bgn => Box::new(Bgn::new(
            resample_keep_corners(corners, params.vertices)?,
            params.bgn_order,
        )?),
        Scheme::Explicit => Box::new(Explicit::new(
            resample_keep_corners(corners, params.vertices)?,
            options.check_stability,
        )),
        Scheme::Crystalline => Box::new(Crystalline::with_power(
            corners,
            params.vertices,
            params.power,
        )?),
    })
}

#[derive(Default)]
struct LineFit {
    s1: f64,
    st: f64,
    stt: f64,
    sa: f64,
    sta: f64,
}

impl LineFit {
    /// Adds the segment of the piecewise-linear `A(t)` from `(t0, a0)` to `(t1, a1)`.
    fn add(&mut self, t0: f64, a0: f64, t1: f64, a1: f64) {
        let d = t1 - t0;
        self.s1 += d;
        self.st += 0.5 * (t1 * t1 - t0 * t0);
        self.stt += (t1 * t1 * t1 - t0 * t0 * t0) / 3.0;
        self.sa += 0.5 * d * (a0 + a1);
        self.sta += d / 6.0 * (t0 * (2.0 * a0 + a1) + t1 * (a0 + 2.0 * a1));
    }

    fn slope(&self) -> f64 {
        (self.s1 * self.sta - self.st * self.sa) / (self.s1 * self.stt - self.st * self.st)
    }
}

/// Smallest abraded area, by the exact law `μ = 2π t_end / A0`, over which an area rate is
/// measured. Below it `area_rate` is not reported: the measured `ΔA` is then of the order of
/// the schemes' first-step area defects (BGN's tangential redistribution moves up to
/// `2e-5 A0` in its first step, measured on a comb polygon), which this threshold keeps below
/// 2 % of the rate. A run with `--t-max 1e-12` gave `dA/dt = +10626` before.
pub const AREA_RATE_MIN_MU: f64 = 1e-3;

/// The lifetime `A0/(2π)` of a curve of area `a0` under `V = κ`.
pub fn lifetime(a0: f64) -> f64 {
    a0 / (2.0 * PI)
}

/// Refuses a fixed step `dt` that is not shorter than the curve's lifetime `A0/(2π)` (the area
/// falls at the rate 2π for every simple closed curve, so one such step outlives the curve).
pub fn check_dt_against_lifetime(corners: &[Vec2], params: &CsfParams) -> Result<(), CsfError> {
    let Some(dt) = params.dt else {
        return Ok(());
    };
    if params.power != 1.0 {
        // V = κ^P: no closed-form lifetime; a step that outlives the curve fails on its area.
        return Ok(());
    }
    let a0 = polygon_area(corners);
    let life = lifetime(a0);
    if dt >= life {
        return Err(InputError::new(
            "dt",
            dt,
            format!(
                "must be shorter than the curve's lifetime A0/(2π) = {life:.6} (A0 = {a0:.6}: \
                 V = κ removes area at the rate 2π, so one step of this length outlives the \
                 curve); use a step well below it, or the default geometric grid"
            ),
        )
        .into());
    }
    Ok(())
}

/// The time grid of `params`.
fn time_grid(params: &CsfParams) -> TimeGrid {
    match params.dt {
        Some(dt) => TimeGrid::Fixed { dt },
        None => TimeGrid::Geometric {
            min: params.dt_min,
            ratio: params.dt_ratio,
            max: params.dt_max,
        },
    }
}

/// Refuses, up front, an explicit step above the stability bound: the step the run would take
/// once the grid reaches the bound.
fn check_stability(
    scheme: &dyn CsfScheme,
    grid: TimeGrid,
    params: &CsfParams,
    options: RunOptions,
    h0: f64,
) -> Result<(), CsfError> {
    if let (Some(bound), true) = (scheme.stable_dt(), options.check_stability) {
        let dt = match grid {
            TimeGrid::Fixed { dt } => dt,
            TimeGrid::Geometric { .. } => params.explicit_cfl * bound,
        };
        if dt > bound {
            return Err(CsfError::StabilityBound {
                dt,
                bound,
                h: h0,
                t: 0.0,
            });
        }
    }
    Ok(())
}

/// The state of the time loop.
struct March<'a> {
    scheme: &'a mut dyn CsfScheme,
    params: &'a CsfParams,
    grid: TimeGrid,
    explicit_cap: bool,
    reference: &'a Reference,
    record_curves: bool,
    a0: f64,
    a_target: f64,
    t: f64,
    area: f64,
    steps: usize,
    fit: LineFit,
    max_dev: f64,
    dt_lo: f64,
    dt_hi: f64,
    next_mu: f64,
    samples: Vec<CsfRow>,
    curves: Vec<Vec<Vec2>>,
}

impl March<'_> {
    /// The next step at time `t`, and whether it lands on `t_max`.
    fn next_dt(&self) -> (f64, bool) {
        let (t, p) = (self.t, self.params);
        let mut dt = self.grid.dt(t);
        if self.explicit_cap {
            if let Some(bound) = self.scheme.stable_dt() {
                dt = dt.min(p.explicit_cfl * bound);
            }
        }
        if !self.grid.is_fixed() {
            // V = κ removes area at the rate 2π; V = κ^P at the scheme's current rate.
            let rate = self.scheme.area_rate().map_or(2.0 * PI, f64::abs);
            dt = dt.min(p.dt_life * self.area / rate);
            // Land on μ_max.
            let remaining = (self.area - self.a_target) / rate;
            dt = dt.min(1.05 * remaining);
        }
        if let Some(tm) = p.t_max {
            if t + dt >= tm * (1.0 - 1e-12) {
                return (tm - t, true);
            }
        }
        (dt, false)
    }

    /// One step; `Ok(true)` when the run is done.
    fn step(&mut self) -> Result<bool, CsfError> {
        let (dt, last_by_time) = self.next_dt();
        self.scheme.step(dt)?;
        self.steps += 1;
        let (t, area, a0) = (self.t, self.area, self.a0);
        let t_new = if last_by_time {
            self.params.t_max.unwrap_or(t + dt)
        } else {
            t + dt
        };
        let a_new = polygon_area(self.scheme.curve());
        // The flow removes area at the rate 2π. BGN may add an O(h·δs) sliver while it
        // redistributes the vertices tangentially in its first step (its curves equidistribute
        // at once; measured 2e-5 A0 on a comb polygon), so only a growth beyond 1e-3 A0 in one
        // step counts as a blow-up here (the explicit scheme checks strictly).
        if !a_new.is_finite() || a_new > area + 1e-3 * a0 {
            return Err(CsfError::Unstable {
                t: t_new,
                step: self.steps,
                reason: format!("the area went from {area} to {a_new} (it must fall at rate 2π)"),
            });
        }
        if a_new <= 0.0 {
            return Err(CsfError::Degenerate {
                reason: format!("the area became {a_new} at t = {t_new}"),
            });
        }
        self.fit.add(t, area, t_new, a_new);
        self.max_dev = self
            .max_dev
            .max((a_new - (a0 - 2.0 * PI * t_new)).abs() / a0);
        self.dt_lo = self.dt_lo.min(dt);
        self.dt_hi = self.dt_hi.max(dt);
        self.t = t_new;
        self.area = a_new;
        let mu = 1.0 - a_new / a0;
        let done = mu >= self.params.mu_max - 1e-12 || last_by_time;
        if mu >= self.next_mu || done {
            self.record(mu)?;
        }
        if !done && self.steps > 100_000_000 {
            return Err(CsfError::Degenerate {
                reason: "more than 1e8 steps; increase dt_max".into(),
            });
        }
        Ok(done)
    }

    /// Records a sample at the current state (after checking that the curve is embedded).
    fn record(&mut self, mu: f64) -> Result<(), CsfError> {
        let curve = self.scheme.curve();
        if let Some((e1, e2)) = first_self_intersection(curve) {
            return Err(CsfError::LostEmbedding { t: self.t, e1, e2 });
        }
        self.samples.push(self.reference.row(self.t, curve));
        if self.record_curves {
            self.curves.push(curve.to_vec());
        }
        while self.next_mu <= mu {
            self.next_mu += self.params.sample_dmu;
        }
        Ok(())
    }
}

/// Runs the flow of `shape` with `params`.
pub fn run(
    shape: &InitialShape,
    params: &CsfParams,
    options: RunOptions,
) -> Result<CsfRun, CsfError> {
    params.validate()?;
    let corners = initial_polygon(shape)?;
    check_dt_against_lifetime(&corners, params)?;
    let mut scheme = build_scheme(&corners, params, options)?;
    let start = Instant::now();
    let grid = time_grid(params);
    let h0 = min_edge(scheme.curve());
    check_stability(scheme.as_ref(), grid, params, options, h0)?;
    let a0 = polygon_area(scheme.curve());
    let reference = Reference::new(&corners, a0, params.delta);
    let samples = vec![reference.row(0.0, scheme.curve())];
    let mut curves = Vec::new();
    if options.record_curves {
        curves.push(scheme.curve().to_vec());
    }
    let mut m = March {
        explicit_cap: scheme.stable_dt().is_some() && !grid.is_fixed(),
        scheme: scheme.as_mut(),
        params,
        grid,
        reference: &reference,
        record_curves: options.record_curves,
        a0,
        a_target: (1.0 - params.mu_max) * a0,
        t: 0.0,
        area: a0,
        steps: 0,
        fit: LineFit::default(),
        max_dev: 0.0,
        dt_lo: f64::INFINITY,
        dt_hi: 0.0,
        next_mu: params.sample_dmu,
        samples,
        curves,
    };
    while !m.step()? {}
    let wall_time_s = start.elapsed().as_secs_f64();
    let summary = summarize(&m, h0, wall_time_s);
    Ok(CsfRun {
        samples: m.samples,
        summary,
        corners,
        curves: m.curves,
    })
}

/// The measured area rate, or why it is not reported.
fn area_rate(m: &March<'_>) -> Result<f64, String> {
    let mu_law = 2.0 * PI * m.t / m.a0;
    if m.params.power == 1.0 && mu_law < AREA_RATE_MIN_MU {
        return Err(format!(
            "the run ends at t = {:.3e}, where the exact law has abraded only mu = {mu_law:.1e} \
             of the area (< {AREA_RATE_MIN_MU:e}): too little to measure a rate",
            m.t
        ));
    }
    Ok(m.fit.slope())
}

/// The bilinear fit of `b/a(μ)` over `[0, μ_end]` if a break is resolved, or why not.
fn bilinear_of(samples: &[CsfRow]) -> Result<BilinearFit, NoBreak> {
    let mus: Vec<f64> = samples.iter().map(|s| s.mu).collect();
    let boa: Vec<f64> = samples.iter().map(|s| s.shape.b_over_a).collect();
    let mu_end = samples.last().map(|s| s.mu).unwrap_or(0.0);
    resolved_break(&mus, &boa, 0.0, mu_end)
}

fn summarize(m: &March<'_>, h0: f64, wall_time_s: f64) -> CsfSummary {
    let samples = &m.samples;
    let mut not_reported = BTreeMap::new();
    let area_rate = match area_rate(m) {
        Ok(r) => Some(r),
        Err(why) => {
            not_reported.insert("area_rate".to_string(), why);
            None
        }
    };
    let exact = m.params.power == 1.0;
    if !exact {
        for key in [
            "area_rate_exact",
            "area_rate_rel_error",
            "area_law_max_rel_dev",
        ] {
            not_reported.insert(
                key.to_string(),
                format!(
                    "V = κ^P with P = {}: dA/dt = -integral of κ^P ds is not a constant \
                     (-2π for P = 1 only)",
                    m.params.power
                ),
            );
        }
    }
    let bilinear = match bilinear_of(samples) {
        Ok(b) => Some(b),
        Err(why) => {
            not_reported.insert("mu_star_bilinear".to_string(), why.to_string());
            None
        }
    };
    CsfSummary {
        scheme: m.scheme.name().into(),
        citation: m.scheme.citation().into(),
        vertices: m.scheme.curve().len(),
        normals: m.scheme.normals(),
        time_order: m.scheme.time_order(),
        area0: m.a0,
        perimeter0: m.reference.p0,
        area_rate,
        power: m.params.power,
        area_rate_exact: exact.then_some(-2.0 * PI),
        area_rate_rel_error: area_rate
            .filter(|_| exact)
            .map(|r| (r + 2.0 * PI).abs() / (2.0 * PI)),
        area_law_max_rel_dev: exact.then_some(m.max_dev),
        t_end: m.t,
        mu_end: samples.last().map(|s| s.mu).unwrap_or(0.0),
        steps: m.steps,
        dt_smallest: m.dt_lo,
        dt_largest: m.dt_hi,
        h0,
        delta: m.params.delta,
        mu_star_bilinear: bilinear.map(|b| b.mu_star),
        bilinear,
        mu_flat_zero: samples
            .iter()
            .find(|s| s.shape.s_over_s0 <= 0.0)
            .map(|s| s.mu),
        r_initial: samples[0].shape.r,
        r_final: samples
            .last()
            .map(|s| s.shape.r)
            .unwrap_or(samples[0].shape.r),
        wall_time_s,
        not_reported,
    }
}
