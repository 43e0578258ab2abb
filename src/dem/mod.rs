//! Bonded-particle discrete element model (DESIGN.md §4): spheres glued by breakable
//! Euler–Bernoulli beams along Delaunay edges, Hertz contacts, a hard wall `z = 0`.
//!
//! SI units throughout (m, kg, s, Pa, J).
//!
//! * [`sample`]: the packed and bonded body (input contract);
//! * [`params`]: `DemParams` (material, beam, contact, wall, time), validation, TOML;
//! * [`particle`], [`bond`]: the owning sets (structure of arrays), breaking bookkeeping;
//! * [`beam_law`], [`hertz`]: the pair laws (pure functions);
//! * [`neighbor`]: cell list with skin; [`verlet`]: the two integration halves;
//! * [`world`]: `DemWorld::step()`; [`timestep`]: the critical step estimate;
//! * [`compress`]: the virtual uniaxial compression test (calibration);
//! * [`lattice`]: a deterministic lattice sample for tests, benches and calibration until
//!   the random packing is available.

pub mod beam_law;
pub mod bond;
pub mod compress;
pub mod delaunay;
pub mod flight;
pub mod fragments;
pub mod hertz;
pub mod impact;
pub mod lattice;
pub mod neighbor;
pub mod pack;
pub mod params;
pub mod particle;
pub mod phases;
pub mod retire;
pub mod sample;
pub mod specimen;
pub mod timestep;
pub mod verlet;
pub mod world;
