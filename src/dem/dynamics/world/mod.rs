//! The DEM world: particles, beams, contacts and the wall, advanced by one velocity-Verlet
//! step at a time (docs/dem.md §3–5).
//!
//! One [`DemWorld::step`]:
//! 1. [`verlet::half_kick_drift`] (kick, drift, rotate);
//! 2. rebuild the neighbour list if some particle moved more than half the skin;
//! 3. forces: every beam ([`crate::dem::solid::beam_chunk::beam_forces_chunk`], 8 beams per SIMD chunk,
//!    which also returns the load ratios; broken beams are masked lanes), every candidate
//!    pair without an intact beam (the contact law, [`crate::dem::dynamics::contact`]; Hertz, overlap from
//!    `min(r_i + r_j, l0)` for a formerly bonded pair), the wall `z = 0`
//!    (the same law);
//! 4. [`verlet::half_kick`];
//! 5. breaking at `t_n`: every intact beam whose ratio at step 3 reached 1 is marked broken
//!    ([`BondSet::break_bond`]) and the forces are summed again without it. Its force acted in
//!    the half-kick that ends at `t_n` and not in the one that starts there, so the energy
//!    account `kinetic + elastic + energy held by the beams when they broke` closes to
//!    Verlet's O(dt²) bound (tests/dem_breaking_energy.rs), not to O(dt) as when a broken
//!    beam still pulls for one more half-kick (or is dropped one half-kick early).
//!
//! Data layout (validation/dem/RESULTS.md §4): particles get a Morton (Z-order) rank at
//! build; the beams' static data (body-frame direction, `l0`, stiffnesses) is kept in chunks
//! of 8 lanes sorted by the ranks of their ends, built once; each particle's position and
//! quaternion are one 64-byte [`Frame`], copied into rank order before the beam law reads
//! them; the law writes one record `(F_j, T_i, T_j)` per beam, contiguously; the beam sum of
//! each particle is formed in rank order (its records lie close together) and read once by
//! the per-particle loop (its pairs, the wall, and the wall contacts' dissipative forces).
//!
//! Determinism: each beam and each pair has its own record / slot; each particle sums its own
//! ones in a fixed order (its beams sorted by the other particle, its pairs in list order,
//! then the wall). No atomics and no thread-dependent reduction: the same input gives the
//! same bytes on any number of threads.

use crate::dem::dynamics::contact::tangential::Tangential;
use crate::dem::dynamics::contact::{Body, ContactForce};
use crate::dem::dynamics::contact::{ContactLaw, ContactModel};
use crate::dem::dynamics::neighbor::{NeighborList, NO_BOND};
use crate::dem::dynamics::step::{ContactLimit, StepError, TimeStep};
use crate::dem::dynamics::timestep::{
    critical_dt, CriticalDtError, CriticalDtInfo, CriticalDtParams,
};
use crate::dem::dynamics::verlet;
use crate::dem::params::DemParams;
use crate::dem::solid::beam_chunk::{beam_forces_chunk, BeamChunk, ChunkLoads, EndLanes};
use crate::dem::solid::beam_law::{
    beam_energy, beam_forces_with, beam_strain, BeamEnd, BeamLoad, BeamMaterial, BeamRest,
    BeamStiffness, BeamStrain, Lanes, LANES,
};
use crate::dem::solid::bond::{BondId, BondSet};
use crate::dem::solid::particle::{Frame, ParticleSet};
use crate::dem::solid::sample::Sample;
use crate::error::InputError;
use crate::math::{Quat, Vec3};
use rayon::prelude::*;
use std::time::Instant;
use thiserror::Error;

mod beams;
mod contacts;
mod dissipation;
mod energy;

pub use dissipation::Dissipation;
pub use energy::Energies;

/// Why a world could not be built.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DemError {
    /// A parameter or the sample is out of range.
    #[error(transparent)]
    Input(#[from] InputError),
    /// No step could be decided ([`TimeStep::decide`]: a given `time.dt` above a critical
    /// step, no beam and no `time.dt`, an impact too fast for the step).
    #[error(transparent)]
    Step(#[from] StepError),
    /// The critical-step estimate of the beam network failed.
    #[error(transparent)]
    CriticalDt(#[from] CriticalDtError),
}

/// Diagnostics of one step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepInfo {
    /// Steps done so far.
    pub step: u64,
    /// Simulated time \[s\].
    pub time: f64,
    /// Beams that broke in this step.
    pub newly_broken: Vec<BondId>,
    /// Broken beams in total.
    pub broken_total: usize,
    /// Active particle–particle Hertz contacts.
    pub contacts: usize,
    /// Particles touching the wall.
    pub wall_contacts: usize,
    /// Whether the neighbour list was rebuilt.
    pub rebuilt: bool,
    /// Largest load ratio of an intact beam (before breaking).
    pub max_load_ratio: f64,
}

/// Wall-clock time spent in each part of [`DemWorld::step`] since the world was made
/// (timing sections, for "where the time goes") \[s\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepTimings {
    /// Both Verlet halves.
    pub integrate: f64,
    /// Neighbour-list check and rebuilds.
    pub neighbors: f64,
    /// Beam law over all beams.
    pub beams: f64,
    /// Hertz pairs.
    pub pairs: f64,
    /// Per-particle gather of beam and pair forces, plus the wall.
    pub gather: f64,
    /// Breaking bookkeeping.
    pub breaking: f64,
    /// Whole steps ([`DemWorld::step`] from entry to return: the parts above and the rest).
    pub total: f64,
}

/// Terms of a fixed-size chunk are summed in index order, chunk sums in chunk order: the same
/// bytes on any number of threads.
const SUM_CHUNK: usize = 4096;

/// Everything the mechanics owns (rapier's `PhysicsWorld`: pub sets plus `step()`).
#[derive(Debug, Clone)]
pub struct DemWorld {
    /// Resolved parameters.
    pub params: DemParams,
    /// The spheres.
    pub particles: ParticleSet,
    /// The beams.
    pub bonds: BondSet,
    /// Candidate contact pairs.
    pub neighbors: NeighborList,
    /// Steps done.
    pub step: u64,
    /// Simulated time \[s\].
    pub time: f64,
    /// The step \[s\]: `time_step.dt`, unless [`DemWorld::set_dt_unchecked`] changed it.
    dt: f64,
    /// The decision the world was built with.
    time_step: TimeStep,
    critical: Option<CriticalDtInfo>,
    beam_mat: BeamMaterial,
    /// The contact law between unbonded spheres and with the wall.
    contact: ContactModel,
    beam_k: Vec<BeamStiffness>,
    /// The beam network laid out for the chunk law ([`beams::BeamChunks`]).
    chunked: beams::BeamChunks,
    /// The contacts' state: active pairs, their forces and springs, the wall's
    /// ([`contacts::ContactState`]).
    contact_state: contacts::ContactState,
    max_ratio: f64,
    /// Axial damping force on `j` of every beam at the last force evaluation (if damped).
    beam_damp: Vec<Vec3>,
    /// Energy dissipated by the steps so far \[J\].
    dissipated: Dissipation,
    /// Half-kick factors `(dt/2)/m`, `(dt/2)/I` (particle masses and radii are fixed once the
    /// world is built).
    kicks: verlet::Kicks,
    /// Time spent per part of the step.
    pub timings: StepTimings,
}

const MIN_LEN: usize = 256;

impl DemWorld {
    /// Particles touching the wall at the last force evaluation.
    pub fn wall_contacts(&self) -> usize {
        self.contact_state.wall_contacts
    }

    /// Largest load ratio `(ε/ε_th)² + max(Θ_i, Θ_j)/Θ_th` of an intact beam at the last force
    /// evaluation (before that step's breaking; 0 without beams).
    pub fn max_load_ratio(&self) -> f64 {
        self.max_ratio
    }

    /// A world at rest in the sample's configuration (which is the beams' rest state), with
    /// identity orientations. Validates the parameters and the sample, estimates the critical
    /// step and decides the step from it ([`TimeStep::decide`], no contact limit): refuses
    /// `time.dt` above it.
    pub fn from_sample(sample: &Sample, params: &DemParams) -> Result<Self, DemError> {
        Self::build(sample, params, None, None)
    }

    /// Like [`DemWorld::from_sample`], but takes the critical-step estimate of a sample this
    /// one was cut from (e.g. the residue of an impact, made of the same particles with a
    /// subset of the beams) instead of estimating it again. Removing beams subtracts a
    /// positive semi-definite term from `K`, so `λ_max` cannot grow (Weyl): the parent's
    /// `dt_crit` is a safe bound for the residue, for the same parameters.
    pub fn from_sample_with_critical(
        sample: &Sample,
        params: &DemParams,
        critical: CriticalDtInfo,
    ) -> Result<Self, DemError> {
        Self::build(sample, params, Some(critical), None)
    }

    /// The world of an impact at `v0`: like [`DemWorld::from_sample`] (with the estimate
    /// `critical` when given, else estimated), its step decided with the limit of the Hertz
    /// contacts an impact at `v0` can make on top of the largest overlap `overlap0` the body
    /// holds at rest \[m\] ([`ContactLimit::of`] of its particles). The world is at rest: the
    /// impact sets the motion ([`crate::dem::impact::impact_world`]).
    pub fn for_impact(
        sample: &Sample,
        params: &DemParams,
        critical: Option<CriticalDtInfo>,
        v0: f64,
        overlap0: f64,
    ) -> Result<Self, DemError> {
        Self::build(sample, params, critical, Some((v0, overlap0)))
    }

    /// The step an impact at `v0` of `sample` runs with (what [`DemWorld::for_impact`] builds
    /// its world with), without building the world: `critical` is the sample's estimate
    /// (`None` without an intact beam).
    pub fn impact_step(
        sample: &Sample,
        params: &DemParams,
        critical: Option<CriticalDtInfo>,
        v0: f64,
        overlap0: f64,
    ) -> Result<TimeStep, DemError> {
        let pos: Vec<Vec3> = (0..sample.len()).map(|i| sample.position(i)).collect();
        let particles = ParticleSet::new(&pos, &sample.radii, sample.density);
        Self::decide(&particles, params, critical, Some((v0, overlap0)))
    }

    /// [`TimeStep::decide`] for `particles` under `params`, with the contact limit of an
    /// impact `(v0, overlap0)` if given.
    fn decide(
        particles: &ParticleSet,
        params: &DemParams,
        critical: Option<CriticalDtInfo>,
        impact: Option<(f64, f64)>,
    ) -> Result<TimeStep, DemError> {
        let law = ContactModel::from_params(params);
        let contacts = impact.map(|(v0, overlap0)| ContactLimit::of(&law, particles, v0, overlap0));
        Ok(TimeStep::decide(
            critical.as_ref(),
            params.beam.damping_ratio,
            contacts,
            &params.time,
        )?)
    }

    fn build(
        sample: &Sample,
        params: &DemParams,
        known: Option<CriticalDtInfo>,
        impact: Option<(f64, f64)>,
    ) -> Result<Self, DemError> {
        params.validate()?;
        sample.validate_bodies().map_err(|e| InputError {
            field: format!("sample.{}", e.field),
            ..e
        })?;
        let pos: Vec<Vec3> = (0..sample.len()).map(|i| sample.position(i)).collect();
        let particles = ParticleSet::new(&pos, &sample.radii, sample.density);
        let mut bonds = BondSet::new(&sample.beams, &particles, &params.beam);
        for &b in &sample.broken {
            bonds.break_bond(BondId(b), 0);
        }
        let beam_mat = BeamMaterial::new(&params.beam);
        let critical = if known.is_some() {
            known
        } else if bonds.intact_count() > 0 {
            Some(critical_dt(
                &particles,
                &bonds,
                beam_mat,
                &CriticalDtParams::default(),
            )?)
        } else {
            None
        };
        let step = Self::decide(&particles, params, critical, impact)?;
        let mut w = Self::assemble(params, particles, bonds, step, critical);
        w.compute_forces();
        Ok(w)
    }

    /// The world of `particles` and `bonds` (their state as given) at the step `step.dt`:
    /// builds the neighbour list, the beam stiffnesses and chunks, but evaluates no force.
    fn assemble(
        params: &DemParams,
        particles: ParticleSet,
        bonds: BondSet,
        step: TimeStep,
        critical: Option<CriticalDtInfo>,
    ) -> Self {
        let beam_mat = BeamMaterial::new(&params.beam);
        let mean_r = particles.radius.iter().sum::<f64>() / particles.len().max(1) as f64;
        let neighbors = NeighborList::build(
            &particles.position,
            &particles.radius,
            params.time.skin_factor * mean_r,
            &bonds,
        );
        let contact = ContactModel::from_params(params);
        let nb = bonds.len();
        let np = particles.len();
        let mut w = Self {
            params: params.clone(),
            particles,
            bonds,
            neighbors,
            step: 0,
            time: 0.0,
            dt: step.dt,
            time_step: step,
            critical,
            beam_mat,
            contact,
            beam_k: Vec::new(),
            chunked: beams::BeamChunks::default(),
            contact_state: contacts::ContactState {
                active: Vec::new(),
                active_out: Vec::new(),
                active_pairs: Default::default(),
                active_key: (u64::MAX, usize::MAX),
                springs: params.contact.tangential == Tangential::Spring,
                active_ij: Vec::new(),
                pair_spring: Vec::new(),
                carried: Default::default(),
                wall_spring: Vec::new(),
                advance: 0.0,
                contacts: 0,
                wall_contacts: 0,
                wall_out: Vec::new(),
            },
            max_ratio: 0.0,
            beam_damp: Vec::new(),
            dissipated: Dissipation::default(),
            timings: StepTimings::default(),
            kicks: verlet::Kicks::default(),
        };
        w.contact_state.wall_spring = vec![Vec3::zeros(); np];
        w.beam_k = (0..nb)
            .map(|b| BeamStiffness::new(&Self::rest(&w.bonds, b), &w.beam_mat))
            .collect();
        w.build_chunks();
        w
    }

    /// The world restricted to the particles with `keep[i]` (in their order) and the beams
    /// between them, at the same step, time and time step: every particle keeps its state,
    /// every beam its rest state and breaking record. Returns the world and the old index of
    /// every kept particle and beam.
    ///
    /// Meant for dropping fragments that no longer interact with the rest (an impact
    /// retires the fragments that have flown off, see [`crate::dem::impact`]): the kept
    /// particles' forces are evaluated again at the half-step velocities
    /// `v − (dt/2) F/m` they were evaluated at in [`DemWorld::step`], so they and their
    /// dissipative parts are this world's to rounding if no dropped particle touches a kept
    /// one. The new world's `dissipated()` starts at zero; the next step adds the second
    /// half-kick of these forces, so the two worlds' dissipations add up.
    pub fn subset(&self, keep: &[bool]) -> (Self, Vec<u32>, Vec<u32>) {
        let old: Vec<u32> = (0..self.particles.len() as u32)
            .filter(|&i| keep[i as usize])
            .collect();
        let mut new_index = vec![u32::MAX; self.particles.len()];
        for (k, &i) in old.iter().enumerate() {
            new_index[i as usize] = k as u32;
        }
        let particles = self.particles.subset(&old);
        let (bonds, old_beams) = self.bonds.subset(&new_index, old.len());
        let mut w = Self::assemble(
            &self.params,
            particles,
            bonds,
            self.time_step,
            self.critical,
        );
        w.dt = self.dt;
        if self.contact_state.springs {
            for (k, &i) in old.iter().enumerate() {
                w.contact_state.wall_spring[k] = self.contact_state.wall_spring[i as usize];
            }
            for (slot, &[i, j]) in self.contact_state.active_ij.iter().enumerate() {
                let (ni, nj) = (new_index[i as usize], new_index[j as usize]);
                let xi = self.contact_state.pair_spring[slot];
                if ni != u32::MAX && nj != u32::MAX && xi != Vec3::zeros() {
                    w.contact_state.carried.insert([ni, nj], xi);
                }
            }
        }
        w.step = self.step;
        w.time = self.time;
        let half = 0.5 * self.dt;
        let p = &mut w.particles;
        let saved = (p.velocity.clone(), p.omega.clone());
        for i in 0..p.len() {
            if !p.driven[i] {
                let inertia = p.inertia(i);
                p.velocity[i] -= p.force[i] * (half / p.mass[i]);
                p.omega[i] -= p.torque[i] * (half / inertia);
            }
        }
        w.compute_forces();
        (w.particles.velocity, w.particles.omega) = saved;
        (w, old, old_beams)
    }

    /// The contact law of the world.
    pub fn contact_law(&self) -> &ContactModel {
        &self.contact
    }

    /// The time step \[s\].
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The critical-step estimate of the initial beam network (`None` without beams).
    pub fn critical(&self) -> Option<CriticalDtInfo> {
        self.critical
    }

    /// The decision the world was built with ([`TimeStep::decide`]): its `dt` is the step
    /// the world runs at, unless [`DemWorld::set_dt_unchecked`] changed it.
    pub fn time_step(&self) -> TimeStep {
        self.time_step
    }

    /// Sets the step without checking it against the critical step, for stability and cost
    /// studies only (tests/dem_critical_dt.rs, examples/dem_stability.rs, perf_fixed.rs step
    /// at chosen multiples of the limit): [`DemWorld::time_step`] keeps the decision the world
    /// was built with, which then no longer describes its step. No command and no impact
    /// calls it.
    pub fn set_dt_unchecked(&mut self, dt: f64) {
        self.dt = dt;
    }

    /// Rebuilds the neighbour list and recomputes the forces after an outside change of the
    /// state (e.g. a rigid rotation of the body before an impact).
    pub fn refresh(&mut self) {
        self.particles.refresh_frames();
        self.neighbors.rebuild(
            &self.particles.position,
            &self.particles.radius,
            &self.bonds,
        );
        self.compute_forces();
    }

    /// Advances by one step.
    pub fn step(&mut self) -> StepInfo {
        let dt = self.dt;
        let t0 = Instant::now();
        // Second half-kick of the last forces: mean velocity v + (h/2) a.
        let w = self.kick_work(0.5 * dt, 1.0);
        self.dissipated += w;
        if !self.kicks.matches(self.particles.len(), dt) {
            self.kicks = verlet::Kicks::new(&self.particles, dt);
        }
        verlet::half_kick_drift(&mut self.particles, &self.kicks);
        let t1 = Instant::now();
        let rebuilt = self.neighbors.needs_rebuild(&self.particles.position);
        if rebuilt {
            self.neighbors.rebuild(
                &self.particles.position,
                &self.particles.radius,
                &self.bonds,
            );
        }
        let t2 = Instant::now();
        self.contact_state.advance = dt;
        self.compute_forces();
        self.contact_state.advance = 0.0;
        let t3 = Instant::now();
        verlet::half_kick(&mut self.particles, &self.kicks);
        // First half-kick of the new forces: mean velocity v_{n+1} − (h/2) a.
        let w = self.kick_work(0.5 * dt, -1.0);
        self.dissipated += w;
        let t4 = Instant::now();
        self.step += 1;
        self.time += dt;
        let max_ratio = self.max_ratio;
        // Breaking at t_n: the beam acted in the half-kick that ends at t_n (its force at
        // x_n is the end of a smooth pull) and is gone from the one that starts there, so
        // the forces are summed again without it (and with the Hertz contact it may leave).
        let newly_broken = if max_ratio >= 1.0 {
            let t5 = Instant::now();
            let newly = self.break_beams(self.step);
            self.timings.breaking += t5.elapsed().as_secs_f64();
            if !newly.is_empty() {
                self.contacts_and_sums();
            }
            newly
        } else {
            Vec::new()
        };
        let tm = &mut self.timings;
        tm.integrate += (t1 - t0).as_secs_f64() + (t4 - t3).as_secs_f64();
        tm.neighbors += (t2 - t1).as_secs_f64();
        tm.total += t0.elapsed().as_secs_f64();
        StepInfo {
            step: self.step,
            time: self.time,
            newly_broken,
            broken_total: self.bonds.broken_count(),
            contacts: self.contact_state.contacts,
            wall_contacts: self.contact_state.wall_contacts,
            rebuilt,
            max_load_ratio: max_ratio,
        }
    }

    /// Runs `n` steps; returns the number of beams broken meanwhile.
    pub fn run(&mut self, n: u64) -> usize {
        let before = self.bonds.broken_count();
        crate::dem::pool::on_pool(|| {
            for _ in 0..n {
                self.step();
            }
        });
        self.bonds.broken_count() - before
    }

    #[inline(always)]
    fn rest(bonds: &BondSet, b: usize) -> BeamRest {
        BeamRest {
            length: bonds.rest_length[b],
            radius: bonds.radius[b],
            dir_i: bonds.dir_i[b],
            dir_j: bonds.dir_j[b],
            rel0: bonds.rel0[b],
        }
    }

    #[inline(always)]
    fn end(p: &ParticleSet, i: usize) -> BeamEnd<'_> {
        BeamEnd {
            position: p.position[i],
            velocity: p.velocity[i],
            orientation: &p.orientation[i],
            rotation: *p.orientation[i].to_rotation_matrix().matrix(),
            mass: p.mass[i],
        }
    }

    #[inline(always)]
    fn body(p: &ParticleSet, i: usize) -> Body {
        Body {
            position: p.position[i],
            velocity: p.velocity[i],
            omega: p.omega[i],
            radius: p.radius[i],
            mass: p.mass[i],
        }
    }

    /// Reach `r_i + r_j`, or `min(r_i + r_j, l0)` for a (formerly) bonded pair; `None` while an
    /// intact beam joins the pair, unless `bonded_hertz` ([`crate::dem::params::ContactParams::bonded_hertz`]).
    #[inline(always)]
    fn reach(
        bonds: &BondSet,
        p: &ParticleSet,
        i: usize,
        j: usize,
        bond: u32,
        bonded_hertz: bool,
    ) -> Option<f64> {
        let rs = p.radius[i] + p.radius[j];
        if bond == NO_BOND {
            Some(rs)
        } else if bonded_hertz || bonds.broken[bond as usize] {
            Some(rs.min(bonds.rest_length[bond as usize]))
        } else {
            None
        }
    }

    /// Computes all forces and torques into the particle set (beams are broken only by
    /// [`DemWorld::step`]).
    pub fn compute_forces(&mut self) {
        self.sync_masks();
        let ta = Instant::now();
        self.max_ratio = self.beam_forces();
        let tb = Instant::now();
        self.timings.beams += (tb - ta).as_secs_f64();
        self.contacts_and_sums();
    }
}
