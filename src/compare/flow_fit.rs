//! The comparison's fit of `V = K^P` to the DEM ([`super::fit`](mod@super::fit)): the flow runs at every
//! power, [`FitOutcome`] and its record `fit.json`, its figure `compare_fit.png`
//! ([`super::figure::plot_fit`]) and its text.

use super::figure;
use super::fit::{FitResult, Member};
use super::{CompareError, CompareParams, Comparison, Quantity};
use crate::io::{write_json, OutputError};
use crate::series::ShapeSeries;
use serde::Serialize;
use std::path::Path;

/// `fit.json`: the fit and what the family does not carry.
#[derive(Debug, Serialize)]
struct FitFile<'a> {
    #[serde(flatten)]
    fit: &'a FitResult,
    /// The same fit on the shape descriptors alone (c/a, b/a, R), without S/S0.
    shape_only: Option<&'a FitResult>,
    /// The normals of the flow runs.
    normals: usize,
    /// Bloore's `V = 1 + 2bH + cK` is not fitted: why.
    bloore: &'static str,
}

const BLOORE: &str = "not fitted: neither scheme carries V = 1 + 2bH + cK. The polytope scheme \
moves fixed normals by a function of the facet's Gauss-image share over its area (K); a mean \
curvature term needs the facet's crystalline mean curvature (sum over its edges of length times \
dihedral angle, over its area) and a constant term moves every facet alike, both feasible on \
fixed normals but not implemented; the mesh scheme has the angle-defect K only and would need a \
cotangent-Laplacian H, and it tangles at mu ~ 0.15.";

/// The flow runs of the fit: `V = K^P` at every power.
fn fit_members(p: &CompareParams) -> Result<Vec<Member>, CompareError> {
    faer::set_global_parallelism(faer::Par::Seq);
    p.fit_powers
        .iter()
        .map(|&power| {
            let params = crate::flow::gcf::GcfParams {
                polytope: crate::flow::gcf::PolytopeParams {
                    power,
                    normals: p.fit_normals,
                    ..Default::default()
                },
                ..Default::default()
            };
            let r = crate::flow::gcf::run(&params)
                .map_err(|cause| CompareError::FitFlow { p: power, cause })?;
            Ok(Member {
                p: power,
                series: ShapeSeries::from_gcf(format!("P={power}"), &r.samples),
            })
        })
        .collect()
}

/// What the fit of `V = K^P` to the DEM gave.
#[derive(Debug, Clone)]
pub enum FitOutcome {
    /// The fit on all four descriptors, and on the shape descriptors alone where it resolves.
    Fitted {
        /// The flow runs, one per power.
        members: Vec<Member>,
        /// On c/a, b/a, R, S/S0.
        all: Box<FitResult>,
        /// On c/a, b/a, R.
        shape_only: Option<Box<FitResult>>,
    },
    /// No fit (e.g. the DEM has not abraded): why. Not a failure; `fit.json` says so.
    None(String),
}

/// Fits the power `P` of `V = K^P` (polytope scheme, at every `p.fit_powers`) to the pooled
/// DEM descriptors of `c` ([`crate::compare::fit::fit`]).
pub fn fit(p: &CompareParams, c: &Comparison) -> Result<FitOutcome, CompareError> {
    let members = fit_members(p)?;
    let run = |qs: &[Quantity]| {
        crate::compare::fit::fit(
            "gcf_power",
            qs,
            &c.pooled,
            &members,
            &c.grid,
            p.fit_floor,
            p.bootstrap,
            p.seed,
        )
    };
    let shape_only = run(&crate::compare::fit::SHAPE_QUANTITIES)
        .ok()
        .map(Box::new);
    Ok(match run(&crate::compare::fit::FIT_QUANTITIES) {
        Ok(all) => FitOutcome::Fitted {
            members,
            all: Box::new(all),
            shape_only,
        },
        Err(why) => FitOutcome::None(why),
    })
}

impl FitOutcome {
    /// Writes `fit.json` into `out` (the flow runs' `normals` are recorded with it).
    pub fn write(&self, out: &Path, normals: usize) -> Result<(), OutputError> {
        match self {
            FitOutcome::Fitted {
                all, shape_only, ..
            } => write_json(
                &out.join("fit.json"),
                &FitFile {
                    fit: all,
                    shape_only: shape_only.as_deref(),
                    normals,
                    bloore: BLOORE,
                },
            ),
            FitOutcome::None(why) => write_json(
                &out.join("fit.json"),
                &serde_json::json!({
                    "family": "gcf_power",
                    "p": crate::analysis::determined::Determined::undetermined(why.clone()),
                    "none": why
                }),
            ),
        }
    }

    /// Draws `compare_fit.png` into `out` ([`figure::plot_fit`]); nothing without a fit.
    pub fn draw(&self, out: &Path, c: &Comparison) -> Result<(), OutputError> {
        match self {
            FitOutcome::Fitted { members, all, .. } => figure::plot_fit(
                &out.join("compare_fit.png"),
                &c.points,
                members,
                all,
                &c.grid,
            ),
            FitOutcome::None(_) => Ok(()),
        }
    }

    /// The fit as text (empty without a fit).
    pub fn report(&self) -> String {
        let FitOutcome::Fitted {
            all: r, shape_only, ..
        } = self
        else {
            return String::new();
        };
        let mut text = format!(
            "fit of V = K^P to the DEM (c/a, b/a, R, S/S0; floor {}): P = {} (χ² least at {:.3} on the range), chi2/dof = {:.1} over {} points; rms residuals: {}",
            r.floor,
            r.p.display(3),
            r.best_on_range,
            r.chi2_per_dof,
            r.points,
            r.residual
                .iter()
                .map(|(k, v)| format!("{k} {:.4} (mean {:+.4})", v.rms, v.mean))
                .collect::<Vec<_>>()
                .join(", ")
        );
        if let Some(s) = shape_only {
            text.push_str(&format!(
                "\nthe same on c/a, b/a, R alone: P = {} (χ² least at {:.3}), chi2/dof = {:.1}",
                s.p.display(3),
                s.best_on_range,
                s.chi2_per_dof
            ));
        }
        text
    }
}
