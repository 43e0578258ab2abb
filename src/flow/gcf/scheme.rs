//! The seam between the run loop and the discretisations of `V = K`: the [`GcfScheme`] trait
//! (the 3D twin of [`crate::flow::csf::CsfScheme`]) and the loop [`drive`] that steps any
//! scheme to `μ = mu_max`, records one [`GcfRow`] per accepted step and turns the flat-face
//! extinctions a scheme reports into [`Extinction`] events.
//!
//! A new scheme is one file: a type implementing [`GcfScheme`] (its own step control inside
//! [`GcfScheme::step`]), driven by [`drive`].

use super::row::{measure_row, pair_of_axis_normal, Body};
use super::stepper::{PolytopeFlow, StepStats};
use super::{GcfError, GcfRow};
use serde::Serialize;

/// A discretisation of the Gauss curvature flow, stepped by [`drive`].
pub trait GcfScheme {
    /// Short name (`polytope`, `mesh`), as in `gcf_summary.json`.
    fn name(&self) -> &'static str;
    /// Literature reference of the scheme and its time stepping.
    fn citation(&self) -> &'static str;
    /// The current state, as measured for a [`GcfRow`].
    fn body(&self) -> Body<'_>;
    /// The instantaneous volume rate `dV/dt` of the current state (`−4π` up to rounding for
    /// both schemes: Gauss–Bonnet holds discretely).
    fn volume_rate(&self) -> f64;
    /// Number of normals (polytope) or vertices (mesh).
    fn resolution(&self) -> usize;
    /// Stepping counters so far.
    fn stats(&self) -> StepStats;
    /// Advances by one accepted step, towards `μ = mu_max` (a scheme may land on it or step
    /// past it by one step). Returns the axis faces (`0..6`: `+x, −x, +y, −y, +z, −z`) that
    /// left the body during the step; an error stops the run at the last accepted state.
    fn step(&mut self, mu_max: f64) -> Result<Vec<usize>, GcfError>;
}

/// The extinction of a face pair: where its intact area reached zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Extinction {
    /// Time.
    pub t: f64,
    /// Relative abraded mass.
    pub mu: f64,
}

/// The result of a run.
#[derive(Debug, Clone)]
pub struct GcfRun {
    /// The scheme's name ([`GcfScheme::name`]).
    pub scheme: &'static str,
    /// The scheme's reference ([`GcfScheme::citation`]).
    pub citation: &'static str,
    /// One sample per accepted step (the first at `t = 0`).
    pub samples: Vec<GcfRow>,
    /// Face-pair extinction events `a, b, c`, recorded exactly when the scheme has them (face
    /// share `zero`: the later of the two faces of the pair); `None` otherwise.
    pub extinction: [Option<Extinction>; 3],
    /// Extinction of each of the six faces (`+x, −x, +y, −y, +z, −z`), where recorded.
    pub face_extinction: [Option<Extinction>; 6],
    /// Number of normals (polytope) or vertices (mesh).
    pub resolution: usize,
    /// Stepping counters.
    pub stats: StepStats,
    /// Instantaneous volume rate (see [`GcfScheme::volume_rate`]) at every sample.
    pub volume_rate: Vec<f64>,
    /// The final state (polytope).
    pub final_flow: Option<Box<PolytopeFlow>>,
}

/// Steps `scheme` until the last sample has `μ ≥ mu_max`, naming the face pairs after the
/// initial axes `axes0`. Returns the series up to the last accepted step and the error that
/// stopped it, if any. A face that leaves during a step is placed at the midpoint (in `t` and
/// in `μ`) of that step; a pair is gone with its later face.
pub fn drive(
    scheme: &mut dyn GcfScheme,
    mu_max: f64,
    axes0: [usize; 3],
) -> (GcfRun, Option<GcfError>) {
    let b0 = scheme.body();
    let (v0, s0) = (b0.volume, b0.area);
    let mut samples = vec![measure_row(b0, v0, s0, axes0)];
    let mut rates = vec![scheme.volume_rate()];
    let mut extinction = [None; 3];
    let mut face_extinction: [Option<Extinction>; 6] = [None; 6];
    let mut failure = None;
    while samples.last().is_some_and(|s| s.mu < mu_max) {
        let extinct = match scheme.step(mu_max) {
            Ok(e) => e,
            Err(e) => {
                failure = Some(e);
                break;
            }
        };
        let before = samples[samples.len() - 1];
        let after = measure_row(scheme.body(), v0, s0, axes0);
        let ev = Extinction {
            t: 0.5 * (before.t + after.t),
            // As `before.mu + after.mu`, summed in the order of the original loop (bitwise
            // identical event values).
            mu: 0.5 * (before.mu + 1.0 - after.volume / v0),
        };
        for i in extinct {
            face_extinction[i] = Some(ev);
            if face_extinction[i ^ 1].is_some() {
                extinction[pair_of_axis_normal(i, axes0) as usize] = Some(ev);
            }
        }
        samples.push(after);
        rates.push(scheme.volume_rate());
    }
    let run = GcfRun {
        scheme: scheme.name(),
        citation: scheme.citation(),
        samples,
        extinction,
        face_extinction,
        resolution: scheme.resolution(),
        stats: scheme.stats(),
        volume_rate: rates,
        final_flow: None,
    };
    (run, failure)
}
