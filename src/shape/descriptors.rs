//! The one descriptor record (docs/shape.md): [`Descriptors`] holds `c/a`, `b/a`, `R` and `S/S0`
//! of one recorded state, and every model's row carries it (`CsfRow`, `GcfRow`,
//! `SequenceRow`, and the comparison's `ShapeRow`), so the models are compared on the same
//! record and a new descriptor is added here:
//!
//! 1. its field in [`Descriptors`] and its [`Descriptor`] (name, value, [`Descriptor::ALL`]);
//! 2. its column in [`PLANE`] and [`SOLID`] (where it goes in `csf.csv`, and in `gcf.csv` and
//!    `sequence.csv`);
//! 3. its measurement in [`Descriptors::of_curve`] and [`Descriptors::of_solid`], from its own
//!    file in `shape/` (as `R` comes from [`super::projection`]).
//!
//! The rows write their descriptor columns through [`Descriptors::serialize_columns`] (the
//! csv crate cannot write a nested or flattened struct) and read them back by
//! `#[serde(flatten)]`; the comparison reads every [`Descriptor`] in [`Descriptor::ALL`]. No
//! row, model or comparison file changes.
//!
//! The columns keep the order and names the files always had (`csf.csv`: `R,b_over_a,
//! flat_fraction`; the 3D files: `c_over_a,b_over_a,R,S_over_S0`), so every committed file
//! reads and regenerates byte for byte.

use super::extents::Extents3;
use super::polygon::circularity;
use super::projection::{hull_circularity, project_along_axis};
use crate::math::Vec3;
use serde::de::{self, Deserializer, Visitor};
use serde::ser::SerializeStruct;
use serde::{Deserialize, Serialize};
use std::fmt;

/// The shape descriptors of one recorded state (docs/shape.md), whatever model produced it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Descriptors {
    /// Axis ratio `c/a` of the body-frame extents sorted `a ≥ b ≥ c` (DEM: of the union of
    /// spheres). `None` in 2D, which has no third axis.
    #[serde(default, deserialize_with = "optional_f64")]
    pub c_over_a: Option<f64>,
    /// Axis ratio `b/a` of the body-frame extents sorted `a ≥ b ≥ c` (2D: smaller over larger
    /// of the two extents).
    #[serde(deserialize_with = "column_b_over_a")]
    pub b_over_a: f64,
    /// Circularity `R = 4πA/P²`: of the curve itself (2D); of the convex hull of the body
    /// projected along the axis of its smallest extent (3D; DEM: of the particle centres).
    #[serde(rename = "R", deserialize_with = "column_r")]
    pub r: f64,
    /// Intact surface ratio `S/S0`. Mesh/polytope: area of the facets that carry the six
    /// initial face normals over the initial total area. DEM: particles of the initial outer
    /// layer still in the residue over their initial number. 2D: length of the initial sides
    /// still within `δ` of their original line over `P0` (the column `flat_fraction`).
    #[serde(
        rename = "S_over_S0",
        alias = "flat_fraction",
        deserialize_with = "column_s_over_s0"
    )]
    pub s_over_s0: f64,
}

/// One descriptor of the record (the `quantity` column of `compare.csv`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Descriptor {
    /// `c/a` (3D models only).
    #[serde(rename = "c_over_a")]
    COverA,
    /// `b/a`.
    #[serde(rename = "b_over_a")]
    BOverA,
    /// Circularity `R`.
    #[serde(rename = "R")]
    R,
    /// Intact surface ratio `S/S0`.
    #[serde(rename = "S_over_S0")]
    SOverS0,
}

impl Descriptor {
    /// Every descriptor, in the order of `compare.csv`.
    pub const ALL: [Descriptor; 4] = [
        Descriptor::COverA,
        Descriptor::BOverA,
        Descriptor::R,
        Descriptor::SOverS0,
    ];

    /// Its name (the column of the 3D files and the `quantity` of `compare.csv`).
    pub fn name(self) -> &'static str {
        match self {
            Descriptor::COverA => "c_over_a",
            Descriptor::BOverA => "b_over_a",
            Descriptor::R => "R",
            Descriptor::SOverS0 => "S_over_S0",
        }
    }

    /// Its value in `d`, if the model defines it.
    pub fn of(self, d: &Descriptors) -> Option<f64> {
        match self {
            Descriptor::COverA => d.c_over_a,
            Descriptor::BOverA => Some(d.b_over_a),
            Descriptor::R => Some(d.r),
            Descriptor::SOverS0 => Some(d.s_over_s0),
        }
    }
}

/// Which descriptors a file holds, in which order, under which column names.
pub type Columns = &'static [(Descriptor, &'static str)];

/// The descriptor columns of the 2D rows (`csf.csv`): no `c/a`; `S/S0` is the flat fraction.
pub const PLANE: Columns = &[
    (Descriptor::R, "R"),
    (Descriptor::BOverA, "b_over_a"),
    (Descriptor::SOverS0, "flat_fraction"),
];

/// The descriptor columns of the 3D rows (`gcf.csv`, `sequence.csv`, `sequences.csv`).
pub const SOLID: Columns = &[
    (Descriptor::COverA, "c_over_a"),
    (Descriptor::BOverA, "b_over_a"),
    (Descriptor::R, "R"),
    (Descriptor::SOverS0, "S_over_S0"),
];

impl Descriptors {
    /// The record of a solid from its four descriptors of docs/shape.md, `c/a`, `b/a`, `R`,
    /// `S/S0` (synthetic rows; a measured one comes from [`Descriptors::of_solid`]).
    pub fn new_solid(c_over_a: f64, b_over_a: f64, r: f64, s_over_s0: f64) -> Self {
        Self {
            c_over_a: Some(c_over_a),
            b_over_a,
            r,
            s_over_s0,
        }
    }

    /// The descriptors of a closed plane curve with area `area`, perimeter `perimeter`, the
    /// ratio `b_over_a` of its body-frame extents and flat fraction `flat_fraction`.
    pub fn of_curve(area: f64, perimeter: f64, b_over_a: f64, flat_fraction: f64) -> Self {
        Self {
            c_over_a: None,
            b_over_a,
            r: circularity(area, perimeter),
            s_over_s0: flat_fraction,
        }
    }

    /// The descriptors of a solid with body-frame extents `ext`, whose projected outline is
    /// the convex hull of `points` seen along the axis of its smallest extent, and intact
    /// surface ratio `s_over_s0`. The polytope and the mesh pass their vertices and
    /// `Extents3::of_points`; the DEM its particle centres and `Extents3::of_spheres`.
    pub fn of_solid(points: &[Vec3], ext: &Extents3, s_over_s0: f64) -> Self {
        Self {
            c_over_a: Some(ext.c_over_a()),
            b_over_a: ext.b_over_a(),
            r: hull_circularity(&project_along_axis(points, ext.smallest_axis())),
            s_over_s0,
        }
    }

    /// `c/a` of a solid: a 3D row always has it ([`Descriptors::of_solid`] measures it, and
    /// [`solid`] refuses a row read without it); 0 for a plane curve.
    pub fn solid_c_over_a(&self) -> f64 {
        self.c_over_a.unwrap_or_default()
    }

    /// Writes the columns `cols` of this record as fields of the row being serialised (an
    /// undefined descriptor as an empty field).
    pub fn serialize_columns<S: SerializeStruct>(
        &self,
        s: &mut S,
        cols: Columns,
    ) -> Result<(), S::Error> {
        for &(d, name) in cols {
            s.serialize_field(name, &d.of(self))?;
        }
        Ok(())
    }
}

/// Reads the descriptors of a 3D row ([`SOLID`]): as [`Descriptors`], but `c/a` is required
/// (`#[serde(flatten, deserialize_with = "solid")]`).
pub fn solid<'de, D: Deserializer<'de>>(d: D) -> Result<Descriptors, D::Error> {
    let shape = Descriptors::deserialize(d)?;
    if shape.c_over_a.is_none() {
        return Err(de::Error::custom(
            "column c_over_a is empty: a 3D row needs its c/a",
        ));
    }
    Ok(shape)
}

/// A number of the column `column`, or with `optional` an empty field as `None`. Inside a
/// flattened record the csv crate hands every field on as a string or a number it guessed,
/// and serde's own messages then lose the column: these name it.
fn number<'de, D: Deserializer<'de>>(
    d: D,
    column: &'static str,
    optional: bool,
) -> Result<Option<f64>, D::Error> {
    struct V {
        column: &'static str,
        optional: bool,
    }
    impl<'de> Visitor<'de> for V {
        type Value = Option<f64>;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            write!(f, "a number in column {}", self.column)
        }
        fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
            Ok(Some(v))
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
            Ok(Some(v as f64))
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
            Ok(Some(v as f64))
        }
        fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
            if v.is_empty() {
                return if self.optional {
                    Ok(None)
                } else {
                    Err(E::custom(format!(
                        "column {} is empty: it needs a number",
                        self.column
                    )))
                };
            }
            v.parse()
                .map(Some)
                .map_err(|_| E::custom(format!("column {}: '{v}' is not a number", self.column)))
        }
        fn visit_none<E: de::Error>(self) -> Result<Self::Value, E> {
            self.visit_str("")
        }
        fn visit_unit<E: de::Error>(self) -> Result<Self::Value, E> {
            self.visit_str("")
        }
        fn visit_some<D2: Deserializer<'de>>(self, d: D2) -> Result<Self::Value, D2::Error> {
            d.deserialize_any(self)
        }
    }
    d.deserialize_any(V { column, optional })
}

fn required<'de, D: Deserializer<'de>>(d: D, column: &'static str) -> Result<f64, D::Error> {
    Ok(number(d, column, false)?.unwrap_or_default())
}

/// `c_over_a`: empty in a 2D row (read as `None`).
fn optional_f64<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    number(d, "c_over_a", true)
}

fn column_b_over_a<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    required(d, "b_over_a")
}

fn column_r<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    required(d, "R")
}

fn column_s_over_s0<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    required(d, "S_over_S0 (flat_fraction in csf.csv)")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, Deserialize)]
    struct Row {
        t: f64,
        #[serde(flatten)]
        shape: Descriptors,
        n: u32,
    }

    #[derive(Debug, PartialEq, Deserialize)]
    struct SolidRow {
        t: f64,
        #[serde(flatten, deserialize_with = "solid")]
        shape: Descriptors,
        n: u32,
    }

    #[test]
    fn a_solid_row_needs_its_c_over_a() {
        let text = "t,c_over_a,b_over_a,R,S_over_S0,n\n0.5,,1.0,0.7,1.0,3\n";
        let err = csv::Reader::from_reader(text.as_bytes())
            .deserialize::<SolidRow>()
            .next()
            .unwrap()
            .unwrap_err()
            .to_string();
        assert!(err.contains("c_over_a is empty"), "{err}");
        let text = "t,c_over_a,b_over_a,R,S_over_S0,n\n0.5,0.5,1.0,0.7,1.0,3\n";
        let row: SolidRow = csv::Reader::from_reader(text.as_bytes())
            .deserialize()
            .next()
            .unwrap()
            .unwrap();
        assert_eq!((row.t, row.shape.c_over_a, row.n), (0.5, Some(0.5), 3));
    }

    impl Serialize for Row {
        fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut st = s.serialize_struct("Row", 2 + SOLID.len())?;
            st.serialize_field("t", &self.t)?;
            self.shape.serialize_columns(&mut st, SOLID)?;
            st.serialize_field("n", &self.n)?;
            st.end()
        }
    }

    #[test]
    fn a_row_writes_and_reads_its_descriptor_columns_in_place() {
        let rows = [
            Row {
                t: 0.5,
                shape: Descriptors {
                    c_over_a: Some(0.25),
                    b_over_a: 1.0,
                    r: 0.7,
                    s_over_s0: 1.0,
                },
                n: 3,
            },
            Row {
                t: 1e-3,
                shape: Descriptors {
                    c_over_a: None,
                    b_over_a: 2.0,
                    r: 0.1,
                    s_over_s0: 0.0,
                },
                n: 4,
            },
        ];
        let mut w = csv::Writer::from_writer(vec![]);
        for r in &rows {
            w.serialize(r).unwrap();
        }
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        assert_eq!(
            text,
            "t,c_over_a,b_over_a,R,S_over_S0,n\n0.5,0.25,1.0,0.7,1.0,3\n0.001,,2.0,0.1,0.0,4\n"
        );
        let back: Vec<Row> = csv::Reader::from_reader(text.as_bytes())
            .deserialize()
            .collect::<Result<_, _>>()
            .unwrap();
        assert_eq!(back, rows);
    }

    #[test]
    fn a_bad_or_missing_number_is_refused_by_its_column() {
        let read = |line: &str| {
            let text = format!("t,c_over_a,b_over_a,R,S_over_S0,n\n{line}\n");
            csv::Reader::from_reader(text.as_bytes())
                .deserialize::<Row>()
                .next()
                .unwrap()
                .unwrap_err()
                .to_string()
        };
        let err = read("0.5,abc,1.0,0.7,1.0,3");
        assert!(
            err.contains("column c_over_a: 'abc' is not a number"),
            "{err}"
        );
        let err = read("0.5,0.2,1.0,,1.0,3");
        assert!(err.contains("column R is empty"), "{err}");
        let err = read("0.5,0.2,x,0.7,1.0,3");
        assert!(
            err.contains("column b_over_a: 'x' is not a number"),
            "{err}"
        );
    }
}
