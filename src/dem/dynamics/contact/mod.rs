//! The contact-law seam of the DEM (like the CSF schemes' [`crate::flow::csf::CsfScheme`]):
//! what the world needs from a law between two unbonded spheres and between a sphere and the
//! wall — the force with its dissipative parts ([`ContactForce`]), the elastic energy at an
//! overlap, and the critical step of the stiffest contact an impact can make.
//!
//! The world holds a [`ContactModel`], one variant per law, chosen from the parameters
//! ([`ContactModel::from_params`]). Today there is one law, Hertz with damping and Coulomb-capped
//! friction ([`crate::dem::dynamics::contact::hertz::Hertz`]). A second law is one new file implementing
//! [`ContactLaw`] and one variant here; the world, the energy account, the dissipation
//! bookkeeping and the step control call the law only through this trait.

pub mod hertz;
pub mod tangential;

use crate::dem::params::DemParams;
use crate::math::Vec3;
use hertz::Hertz;

/// One body of a contact: centre, velocity, angular velocity, radius, mass.
#[derive(Debug, Clone, Copy)]
pub struct Body {
    /// Centre \[m\].
    pub position: Vec3,
    /// Velocity \[m/s\].
    pub velocity: Vec3,
    /// Angular velocity \[rad/s\].
    pub omega: Vec3,
    /// Radius \[m\].
    pub radius: f64,
    /// Mass \[kg\].
    pub mass: f64,
}

/// Forces of an active contact.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactForce {
    /// Force on body `j` (sphere–sphere; body `i` feels the opposite) or on the sphere
    /// (sphere–wall) \[N\].
    pub force: Vec3,
    /// Torque on body `i` (or on the sphere) \[N m\].
    pub torque_i: Vec3,
    /// Torque on body `j` (zero for the wall) \[N m\].
    pub torque_j: Vec3,
    /// Overlap `δ` \[m\].
    pub overlap: f64,
    /// The dissipative part of the normal force on `j` (or on the sphere), `(f_n − f_e) n`
    /// (the damping term, or `−f_e n` when the clamp is active) \[N\].
    pub damping_force: Vec3,
    /// The tangential (friction) force on `j` (or on the sphere), `f_t`; its torques are
    /// `torque_i`, `torque_j` \[N\]. With `damping_force` it gives the rates of energy loss
    /// at the velocities the force was computed from (`D_n = −damping_force · (v_j − v_i)`,
    /// `D_t = −(friction_force · (v_j − v_i) + torque_i · ω_i + torque_j · ω_j)`; see
    /// [`crate::dem::dynamics::contact::hertz`]) and the work on a discrete trajectory
    /// ([`crate::dem::dynamics::world::Dissipation`]).
    pub friction_force: Vec3,
}

/// A contact law between spheres and with the wall `z = 0`.
pub trait ContactLaw {
    /// Short name (for records).
    fn name(&self) -> &'static str;
    /// The source of the law.
    fn citation(&self) -> &'static str;
    /// The contact of spheres `bi` and `bj` whose overlap is measured from `reach`
    /// (`r_i + r_j`, or `min(r_i + r_j, l0)` for a formerly bonded pair); `None` without
    /// overlap. The force is the one on `j`; `i` gets its opposite. `spring` is the
    /// contact's tangential history (a law without history leaves it alone; reset to zero
    /// without overlap), advanced by `dt > 0` (the step) or only read with `dt = 0` (the
    /// forces evaluated again within a step).
    fn sphere_sphere(
        &self,
        bi: &Body,
        bj: &Body,
        reach: f64,
        spring: &mut Vec3,
        dt: f64,
    ) -> Option<ContactForce>;
    /// Force of the wall on sphere `b` (history `spring`, advanced by `dt` as in
    /// [`ContactLaw::sphere_sphere`]); `None` without overlap.
    fn sphere_wall(&self, b: &Body, spring: &mut Vec3, dt: f64) -> Option<ContactForce>;
    /// Elastic energy of a pair of reduced radius `r_star` at overlap `delta` \[J\].
    fn pair_energy(&self, r_star: f64, delta: f64) -> f64;
    /// Elastic energy of a sphere of radius `r` on the wall at overlap `delta` \[J\].
    fn wall_energy(&self, r: f64, delta: f64) -> f64;
    /// Critical step of the stiffest contact an impact at `v0` can make for a sphere of mass
    /// `mass` and radius `radius`, on top of the overlap `overlap0` the body already holds
    /// \[s\] (see [`crate::dem::dynamics::timestep::contact_critical_dt`] for Hertz).
    fn critical_dt(&self, mass: f64, radius: f64, v0: f64, overlap0: f64) -> f64;
}

/// The contact law of a world, one variant per law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactModel {
    /// Hertz with normal damping and Coulomb-capped viscous friction.
    Hertz(Hertz),
}

impl ContactModel {
    /// The law of the parameters (Hertz, the only one so far).
    pub fn from_params(p: &DemParams) -> Self {
        ContactModel::Hertz(Hertz::from_params(p))
    }

    fn law(&self) -> &dyn ContactLaw {
        match self {
            ContactModel::Hertz(h) => h,
        }
    }
}

impl ContactLaw for ContactModel {
    fn name(&self) -> &'static str {
        self.law().name()
    }
    fn citation(&self) -> &'static str {
        self.law().citation()
    }
    #[inline]
    fn sphere_sphere(
        &self,
        bi: &Body,
        bj: &Body,
        reach: f64,
        spring: &mut Vec3,
        dt: f64,
    ) -> Option<ContactForce> {
        match self {
            ContactModel::Hertz(h) => h.sphere_sphere(bi, bj, reach, spring, dt),
        }
    }
    #[inline]
    fn sphere_wall(&self, b: &Body, spring: &mut Vec3, dt: f64) -> Option<ContactForce> {
        match self {
            ContactModel::Hertz(h) => h.sphere_wall(b, spring, dt),
        }
    }
    fn pair_energy(&self, r_star: f64, delta: f64) -> f64 {
        self.law().pair_energy(r_star, delta)
    }
    fn wall_energy(&self, r: f64, delta: f64) -> f64 {
        self.law().wall_energy(r, delta)
    }
    fn critical_dt(&self, mass: f64, radius: f64, v0: f64, overlap0: f64) -> f64 {
        self.law().critical_dt(mass, radius, v0, overlap0)
    }
}
