//! Bonded-particle discrete element model (docs/dem.md): spheres glued by breakable
//! Euler–Bernoulli beams along Delaunay edges, Hertz contacts, a hard wall `z = 0`.
//!
//! SI units throughout (m, kg, s, Pa, J).
//!
//! The folders are the layers, from the bottom up; a layer imports from the layers below it
//! and from its own, never from a layer above (`sequence → impact → dynamics → solid`):
//!
//! * [`params`], [`pool`] — the parameter record of every layer (`DemParams`: material,
//!   beam, contact, wall, time, presets) and the one way a stepping loop enters the thread
//!   pool; they import nothing of `dem`;
//! * [`solid`] — the body at rest: particles, packing, the Delaunay beam network, beams and
//!   their law, the sample file;
//! * [`dynamics`] — the body in motion: the world and its step, integration, the contact
//!   seam and its laws, neighbour search, the critical time step;
//! * [`impact`] — one impact: the specimen, the stop criterion, fragments, rigid flight,
//!   retirement, and the single-impact phase diagram sweep;
//! * [`sequence`] — the residue hit again and again, and its shape descriptors;
//! * [`calibration`] — the virtual uniaxial compression test (E, ν, strength).

pub mod calibration;
pub mod dynamics;
pub mod impact;
pub mod params;
pub mod pool;
pub mod sequence;
pub mod solid;
