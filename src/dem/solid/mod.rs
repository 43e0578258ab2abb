//! The body at rest (layer 1 of [`crate::dem`]): what a sample is, how it is packed and
//! bonded, and the beams' constitutive law. Imports only [`crate::dem::params`],
//! [`crate::dem::pool`] and the crate's shared modules (`math`, `shape`, `error`).
//!
//! * [`sample`]: the packed and bonded body (input contract, validation, the sample file);
//! * [`pack`]: random packing; [`measure`]: packing statistics (solid fraction, overlaps);
//! * [`delaunay`]: the beam network; [`lattice`]: deterministic lattice samples for tests and
//!   benches;
//! * [`particle`], [`bond`]: the owning sets (structure of arrays) and the breaking
//!   bookkeeping; [`beam_law`]: the beam law and its breaking rule (pure functions);
//!   [`beam_chunk`]: the same law on [`beam_law::LANES`] beams at once (SIMD);
//!   [`beam_law_mixed`]: the chunk law in mixed precision;
//! * [`cells`]: the cell list; [`morton`]: the Morton (Z-order) code and the orders it gives;
//!   [`csr`]: compressed-row tables (the per-particle adjacencies).

pub mod beam_chunk;
pub mod beam_law;
pub mod beam_law_mixed;
pub mod bond;
pub mod cells;
pub mod csr;
pub mod delaunay;
pub mod lattice;
pub mod measure;
pub mod morton;
pub mod pack;
pub mod particle;
pub mod sample;
