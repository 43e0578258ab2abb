//! Bonded-particle discrete element model (DESIGN.md §4): spheres glued by breakable
//! Euler–Bernoulli beams along Delaunay edges, Hertz contacts, a hard wall `z = 0`.
//!
//! SI units throughout (m, kg, s, Pa, J).
//!
//! The modules by layer (each imports only from its own layer or those below it):
//!
//! * **solid** — [`sample`]: the packed and bonded body (input contract, validation);
//!   [`pack`]: random packing; [`delaunay`]: the beam network; [`lattice`]: deterministic
//!   lattice samples for tests and benches; [`params`]: `DemParams` (material, beam, contact,
//!   wall, time, presets), validation, TOML;
//!   [`morton`]: the one Morton (Z-order) code and the orders it gives;
//!   [`csr`]: compressed-row tables (the per-particle adjacencies);
//! * **dynamics** — [`particle`], [`bond`]: the owning sets (structure of arrays), breaking
//!   bookkeeping; [`cells`]: the cell list; [`beam_law`], [`hertz`]: the pair laws (pure
//!   functions); [`contact`]: the contact-law seam; [`neighbor`]: contact candidates with skin; [`verlet`]: the two integration halves; [`world`]: `DemWorld::step()`,
//!   energies and the measured dissipation; [`timestep`]: the critical step estimate;
//! * **one impact** — [`specimen`]: a sample with its critical step, estimated once;
//!   [`fragments`]: connected components and their rigid-body kinematics; [`stop`]: the stop
//!   criterion; [`flight`]: rigid free flight (look-ahead, fast-forward); [`retire`]: retiring
//!   the fragments that have flown off; [`impact`]: the impact itself;
//! * **sequences** — [`residue`]: the shape descriptors of a residue in its reference frame;
//!   [`sequence`]: the residue hit again and again;
//! * **studies** — [`phase_sweep`]: the single-impact phase diagram sweep; [`compress`]: the virtual
//!   uniaxial compression test (calibration).

pub mod beam_law;
pub mod bond;
pub mod cells;
pub mod compress;
pub mod contact;
pub mod csr;
pub mod delaunay;
pub mod flight;
pub mod fragments;
pub mod hertz;
pub mod impact;
pub mod lattice;
pub mod morton;
pub mod neighbor;
pub mod pack;
pub mod params;
pub mod particle;
pub mod phase_sweep;
pub mod residue;
pub mod retire;
pub mod sample;
pub mod sequence;
pub mod specimen;
pub mod stop;
pub mod timestep;
pub mod verlet;
pub mod world;
