//! The body in motion (layer 2 of [`crate::dem`]): the world and its step. Imports
//! [`crate::dem::solid`], [`crate::dem::params`], [`crate::dem::pool`]; never the impact or
//! sequence layers.
//!
//! * [`world`]: `DemWorld::step()`, energies and the measured dissipation;
//! * [`verlet`]: the two integration halves;
//! * [`contact`]: the contact seam (`Body`, `ContactForce`, the `ContactLaw` trait) and its
//!   laws, one file each ([`contact::hertz`]);
//! * [`neighbor`]: contact candidates with a skin;
//! * [`timestep`]: the critical step estimates (beam network, contacts);
//! * [`step`]: the step a world runs with, decided once from them and recorded
//!   ([`step::TimeStep`]).

pub mod contact;
pub mod neighbor;
pub mod step;
pub mod timestep;
pub mod verlet;
pub mod world;
