//! From a body to its [`GcfRow`] row: what every scheme measures the same way (extents,
//! axis ratios, projected circularity, intact surface per face pair). Shared by the schemes and
//! the run loop, so neither imports the other.

use super::GcfRow;
use crate::math::Vec3;
use crate::shape::{Descriptors, Extents3, FacePair, IntactSurface};

/// Initial sorted axes of the cuboid (body axes of `a0, b0, c0`).
pub fn initial_axes(sides: [f64; 3]) -> [usize; 3] {
    Extents3::from_xyz(Vec3::new(sides[0], sides[1], sides[2])).axes
}

/// The face pair of axis normal `i` (0..6).
pub fn pair_of_axis_normal(i: usize, axes0: [usize; 3]) -> FacePair {
    FacePair::normal_to_axis(i / 2, axes0)
}

/// What a row is measured from.
#[derive(Debug, Clone, Copy)]
pub struct Body<'a> {
    /// Time.
    pub t: f64,
    /// Vertices.
    pub vertices: &'a [Vec3],
    /// Volume.
    pub volume: f64,
    /// Surface area.
    pub area: f64,
    /// Intact area on each of the six axis normals (`+x, −x, +y, −y, +z, −z`).
    pub face_areas: [f64; 6],
}

/// The recorded row of `body`, with the initial volume `v0`, initial area `s0` and initial axes.
pub fn measure_row(body: Body<'_>, v0: f64, s0: f64, axes0: [usize; 3]) -> GcfRow {
    let Body {
        t,
        vertices,
        volume,
        area,
        face_areas,
    } = body;
    let e = Extents3::of_points(vertices);
    let mut s = IntactSurface {
        s0,
        ..Default::default()
    };
    for (i, &fa) in face_areas.iter().enumerate() {
        s.add(pair_of_axis_normal(i, axes0), fa);
    }
    let [sa, sb, sc] = s.pair_ratios();
    GcfRow {
        t,
        mu: 1.0 - volume / v0,
        volume,
        area,
        a: e.a,
        b: e.b,
        c: e.c,
        shape: Descriptors::of_solid(vertices, &e, s.ratio()),
        s_a: sa,
        s_b: sb,
        s_c: sc,
    }
}
