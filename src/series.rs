//! The one recorded-series type every model hands to the comparison (docs/layers.md, docs/shape.md, docs/contracts.md):
//! a [`ShapeSeries`] of [`ShapeRow`]s, the shape descriptors of §1 against the relative
//! abraded mass `μ`, whatever produced them.
//!
//! * `csf` (2D): [`ShapeSeries::from_csf`] from the [`CsfRow`](crate::flow::csf::CsfRow)s of a run; there is no third
//!   axis, so `c_over_a` is `None`, and the intact surface is the flat fraction of the sides.
//! * `gcf` (3D): [`ShapeSeries::from_gcf`] from the [`GcfRow`](crate::flow::gcf::GcfRow)s of a run.
//! * `dem`: [`ShapeSeries::from_sequence`] from the [`SequenceRow`](crate::dem::sequence::SequenceRow)s of one impact sequence
//!   (docs/dem.md §7): one row per impact, the residue's descriptors in its reference frame,
//!   `μ = 1 − M_residue/M_0`; no face pairs (the outer layer is counted as one). So `compare`
//!   reads all three models alike and aligns them on `μ`.
//!
//! The model-specific rows stay the columns of `csf.csv`, `gcf.csv` and `sequence.csv`; this
//! type is what they have in common. Each row's conversion lives beside its row
//! (`flow/csf/row.rs`, `flow/gcf/mod.rs`, `dem/sequence/mod.rs`), so this module is a leaf: it
//! imports only `shape`.

use crate::shape::Descriptors;

/// One recorded state in the descriptors of docs/shape.md, shared by all models.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShapeRow {
    /// Relative abraded mass `μ = 1 − m_r`, with the residual mass fraction `m_r` = `A/A0`
    /// (2D), `V/V0` (3D), `M_residue/M_0` (DEM).
    pub mu: f64,
    /// The descriptors, as the model's row carries them.
    pub shape: Descriptors,
    /// The intact surface per face pair `[S_a, S_b, S_c]` over `S0` (the `a` faces are the two
    /// smallest ends, the `c` faces the two largest), where the model resolves them (3D);
    /// `None` in 2D.
    pub s_pairs: Option<[f64; 3]>,
}

/// A recorded series: which model and variant produced it, and its rows in recording order
/// (`μ` non-decreasing).
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeSeries {
    /// The model: `csf`, `gcf` or `dem` (the `model` column of `compare.csv`).
    pub model: String,
    /// The variant within the model, e.g. the scheme (`bgn`, `polytope`, `mesh`) or a
    /// parameter set (the `variant` column of `compare.csv`).
    pub variant: String,
    /// The rows, first recorded first.
    pub rows: Vec<ShapeRow>,
}

impl ShapeSeries {
    /// The `(μ, value)` pairs of one descriptor, skipping rows where it is not defined.
    pub fn column(&self, f: impl Fn(&ShapeRow) -> Option<f64>) -> Vec<(f64, f64)> {
        self.rows
            .iter()
            .filter_map(|r| f(r).map(|v| (r.mu, v)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flow::csf::{self, CsfParams, InitialShape, RunOptions};
    use crate::flow::gcf::{self, GcfParams};

    #[test]
    fn csf_conversion_keeps_mu_and_descriptors() {
        let p = CsfParams {
            vertices: 64,
            mu_max: 0.2,
            ..Default::default()
        };
        let run = csf::run(&InitialShape::default(), &p, RunOptions::default()).unwrap();
        assert!(run.samples.len() > 2);
        let s = ShapeSeries::from_csf(p.scheme.name(), &run.samples);
        assert_eq!(s.model, "csf");
        assert_eq!(s.variant, p.scheme.name());
        assert_eq!(s.rows.len(), run.samples.len());
        for (row, c) in s.rows.iter().zip(&run.samples) {
            assert_eq!(row.mu, c.mu);
            assert_eq!(row.shape, c.shape);
            assert_eq!(row.shape.c_over_a, None);
            assert_eq!(row.s_pairs, None);
        }
        assert_eq!(s.column(|r| r.shape.c_over_a), vec![]);
        assert_eq!(s.column(|r| Some(r.mu)).len(), s.rows.len());
    }

    #[test]
    fn gcf_conversion_keeps_mu_and_descriptors() {
        let p = GcfParams {
            mu_max: 0.1,
            polytope: crate::flow::gcf::PolytopeParams {
                normals: 100,
                cap_density: 1.0,
                ..Default::default()
            },
            ..Default::default()
        };
        let run = gcf::run(&p).unwrap();
        assert!(run.samples.len() > 2);
        let s = ShapeSeries::from_gcf(p.scheme.name(), &run.samples);
        assert_eq!((s.model.as_str(), s.variant.as_str()), ("gcf", "polytope"));
        assert_eq!(s.rows.len(), run.samples.len());
        for (row, g) in s.rows.iter().zip(&run.samples) {
            assert_eq!(row.mu, g.mu);
            assert_eq!(row.shape, g.shape);
            assert!(row.shape.c_over_a.is_some());
            assert_eq!(row.s_pairs, Some([g.s_a, g.s_b, g.s_c]));
        }
        assert_eq!(s.column(|r| r.shape.c_over_a).len(), s.rows.len());
    }
}
