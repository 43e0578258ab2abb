//! Shape descriptors — one definition for every model (docs/shape.md).
//!
//! * [`descriptors`]: the one descriptor record every model's row carries ([`Descriptors`]);
//! * [`extents`]: body-frame extents sorted `a ≥ b ≥ c` (polygons, polyhedra, clouds of spheres);
//! * [`hull`]: the 2D convex hull (exact orientation predicates);
//! * [`polygon`]: area, perimeter, circularity `R = 4πA/P²`, simplicity checks;
//! * [`projection`]: projection of 3D points along the axis of smallest extent and the
//!   circularity of its hull;
//! * [`intact`]: intact-surface bookkeeping (face pairs `a`, `b`, `c`, `S/S0`, the 2D flat
//!   fraction, the DEM outer layer).
//!
//! The body frame is fixed: the initial cuboid has edges `a0 ≥ b0 ≥ c0` along the body axes
//! `x, y, z`. Face pairs are named by the axis they are normal to.

pub mod descriptors;
pub mod extents;
pub mod hull;
pub mod intact;
pub mod polygon;
pub mod projection;

pub use descriptors::{Descriptor, Descriptors};
pub use extents::{Extents2, Extents3};
pub use hull::convex_hull_2d;
pub use intact::{FacePair, IntactSurface};
pub use polygon::{circularity, polygon_area, polygon_perimeter, PolygonError};
pub use projection::projected_circularity;
