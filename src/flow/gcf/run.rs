//! Running a scheme: [`run`] picks the scheme of the parameters and drives it with
//! [`super::scheme::drive`] from the initial body to `μ = mu_max`, one [`GcfRow`](super::GcfRow) per
//! accepted step.
//!
//! * Polytope ([`PolytopeScheme`]): the rounded cuboid (or rounded polytope) of
//!   [`initial_flow`], adaptive steps with flat-face extinction events (see
//!   [`super::polytope_scheme`] for the step control and the event resolution [`EVENT_DMU`]).
//! * Mesh ([`super::mesh::MeshScheme`]): the triangulated cuboid, explicit steps; a mesh
//!   failure is an error here ([`super::mesh::run_mesh_partial`] keeps the valid part).

use super::mesh;
use super::normals::NormalSet;
use super::polytope::{rounded_cuboid_support, rounded_polytope_support};
use super::scheme::drive;
use super::stepper::{InitError, PolytopeFlow};
use super::{GcfError, GcfParams, Scheme};

pub use super::polytope_scheme::{PolytopeScheme, EVENT_DMU};
pub use super::row::{initial_axes, measure_row, pair_of_axis_normal, Body};
pub use super::scheme::{Extinction, GcfRun};

/// Runs the flow described by `p`.
pub fn run(p: &GcfParams) -> Result<GcfRun, GcfError> {
    p.validate()?;
    match p.scheme {
        Scheme::Polytope => run_flow(initial_flow(p)?, p),
        Scheme::Mesh => mesh::run_mesh(p),
    }
}

/// The initial polytope of `p`: normals and the rounded-cuboid support numbers.
pub fn initial_flow(p: &GcfParams) -> Result<PolytopeFlow, GcfError> {
    let normals = NormalSet::refined(
        p.polytope.normals,
        p.polytope.cap_density,
        p.polytope.cap_deg,
        p.polytope.face_share,
    )
    .map_err(|e| GcfError::Init(format!("normal set: {e}")))?;
    let sides = p.initial_sides();
    let r = p.polytope.rounding * sides.iter().copied().fold(f64::INFINITY, f64::min);
    let h = match &p.polytope.vertices {
        Some(v) => rounded_polytope_support(&normals.n, v, r),
        None => rounded_cuboid_support(&normals.n, p.cuboid, r),
    };
    PolytopeFlow::new(normals, h).map_err(|e| match e {
        InitError::Inactive { count } => GcfError::Init(format!(
            "{count} normals are not facets of the rounded {} (rounding {} too small)",
            if p.polytope.vertices.is_some() {
                "polytope"
            } else {
                "cuboid"
            },
            p.polytope.rounding
        )),
        InitError::Hull(s) => GcfError::Init(s),
    })
}

/// Runs a given polytope flow (any convex initial polytope with the origin inside) with the
/// stepping parameters of `p` (`mu_max`, `tol`, `dmu_max`, `fixed_dt`, `explicit`); the face
/// pairs are named after the initial extents of `p`.
pub fn run_flow(flow: PolytopeFlow, p: &GcfParams) -> Result<GcfRun, GcfError> {
    p.validate()?;
    let mut scheme = PolytopeScheme::new(flow, p);
    let (mut run, failure) = drive(&mut scheme, p.mu_max, initial_axes(p.initial_sides()));
    if let Some(e) = failure {
        return Err(e);
    }
    run.final_flow = Some(Box::new(scheme.flow));
    Ok(run)
}
