//! The recorded row of a curve-shortening-flow run and the descriptors it carries
//! (docs/shape.md, 2D column): `μ = 1 − A/A0`, `R = 4πA/P²` of the curve itself, `b/a` of the
//! body-frame (x, y) extents, and the flat fraction of the initial sides within `δ`.

use crate::math::Vec2;
use crate::series::{ShapeRow, ShapeSeries};
use crate::shape::descriptors::PLANE;
use crate::shape::intact::{flat_fraction, Side};
use crate::shape::{polygon_area, polygon_perimeter, Descriptors, Extents2};
use serde::ser::SerializeStruct;
use serde::{Deserialize, Serialize, Serializer};

/// One row of `csf.csv`: columns `t,mu,area,perimeter,R,b_over_a,flat_fraction` (the
/// descriptors in the [`PLANE`] columns).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct CsfRow {
    /// Time (flow units, `[length]²`).
    pub t: f64,
    /// Relative abraded area `1 − A/A0`.
    pub mu: f64,
    /// Enclosed area `A`.
    pub area: f64,
    /// Perimeter `P`.
    pub perimeter: f64,
    /// The descriptors: `R = 4πA/P²` of the curve, `b/a` of the body-frame (x, y) extents
    /// (smaller over larger) and, as `S/S0`, the length of the initial sides still within `δ`
    /// of their line over the initial perimeter (the column `flat_fraction`); no `c/a`.
    #[serde(flatten)]
    pub shape: Descriptors,
}

impl Serialize for CsfRow {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut row = s.serialize_struct("CsfRow", 4 + PLANE.len())?;
        row.serialize_field("t", &self.t)?;
        row.serialize_field("mu", &self.mu)?;
        row.serialize_field("area", &self.area)?;
        row.serialize_field("perimeter", &self.perimeter)?;
        self.shape.serialize_columns(&mut row, PLANE)?;
        row.end()
    }
}

/// What a row is measured against: the initial sides, their perimeter, `A0` and `δ`.
#[derive(Debug, Clone)]
pub struct Reference {
    /// The initial sides (corner to corner).
    pub sides: Vec<Side>,
    /// Their total length.
    pub p0: f64,
    /// Initial area of the discrete curve.
    pub a0: f64,
    /// Flat tolerance.
    pub delta: f64,
}

impl Reference {
    /// The reference of the initial polygon `corners`, with `a0` the discrete initial area.
    pub fn new(corners: &[Vec2], a0: f64, delta: f64) -> Self {
        let n = corners.len();
        let sides = (0..n)
            .map(|i| Side {
                p: corners[i],
                q: corners[(i + 1) % n],
            })
            .collect();
        Self {
            sides,
            p0: polygon_perimeter(corners),
            a0,
            delta,
        }
    }

    /// Measures `curve` at time `t`.
    pub fn row(&self, t: f64, curve: &[Vec2]) -> CsfRow {
        let area = polygon_area(curve);
        let perimeter = polygon_perimeter(curve);
        CsfRow {
            t,
            mu: 1.0 - area / self.a0,
            area,
            perimeter,
            shape: Descriptors::of_curve(
                area,
                perimeter,
                Extents2::of_points(curve).b_over_a(),
                flat_fraction(curve, &self.sides, self.delta, self.p0),
            ),
        }
    }
}

impl From<&CsfRow> for ShapeRow {
    fn from(s: &CsfRow) -> Self {
        Self {
            mu: s.mu,
            shape: s.shape,
            s_pairs: None,
        }
    }
}

impl ShapeSeries {
    /// The series of the rows of a curve-shortening-flow run (model `csf`).
    pub fn from_csf(variant: impl Into<String>, rows: &[CsfRow]) -> Self {
        Self {
            model: "csf".into(),
            variant: variant.into(),
            rows: rows.iter().map(ShapeRow::from).collect(),
        }
    }
}
