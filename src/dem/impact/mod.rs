//! A single impact of the bonded body on the wall `z = 0` (docs/dem.md §6).
//!
//! Set-up: the sample is rotated about its centre of mass by a rotation drawn uniformly on
//! SO(3) (a uniform unit quaternion, Shoemake, *Graphics Gems III*, 1992:
//! `q = (√(1−u₁) sin 2πu₂, √(1−u₁) cos 2πu₂, √u₁ sin 2πu₃, √u₁ cos 2πu₃)` with `u₁,₂,₃`
//! uniform in [0, 1)), the particles' orientations turn with it (so the beams stay at rest),
//! the body is lifted so that its lowest sphere is `gap · v0 dt` above the wall (it touches the
//! wall during the first step: the free flight before contact carries no physics), and every
//! particle gets the velocity `−v0 ẑ` (no spin).
//!
//! Stop criterion (checked every `check_every` steps): the rebound is complete when **no
//! particle touches the wall** and either
//! * (`Rebound`) every fragment's centre-of-mass velocity points away from the wall
//!   (`v_z > 0`) and its bounding sphere (about its centre of mass, holding all its particles)
//!   is off the wall — or a rigid free-flight look-ahead of the fragment
//!   ([`crate::dem::impact::flight::clears_wall_rigidly`]: constant centre-of-mass velocity, torque-free rotation with its
//!   angular momentum) shows it rising clear without any sphere coming back within a margin of
//!   the wall, or
//! * (`Separated`) there is no Hertz contact left at all (fragments out of contact range of
//!   each other and of the wall) and every fragment has `v_z ≥ 0` and its bounding sphere off
//!   the wall.
//!
//! Single-particle fragments off the wall count as done whatever their velocity: they have
//! nothing left to break, and waiting for a slow one to fly back to the wall (there is no
//! gravity) could take millions of steps without changing the fragment masses.
//!
//! Fragments are the connected components of the intact beams ([`crate::dem::impact::fragments::Fragments::find`]). The
//! bounding-sphere clause matters: an oblique hit sets the body spinning (friction μ = 1), and a
//! body whose centre of mass already rises can still swing a corner back onto the wall; once
//! the sphere about the centre of mass that holds it is off the wall and rising, no rotation
//! can bring the (near-rigid) fragment back. A fragment moving toward the wall will hit it
//! again, so the run goes on; there is no gravity, so a fragment at rest off the wall stays
//! there (`Separated`). What the criterion does not foresee: two rising fragments that collide
//! later (the faster one below). A safety cap on the number of steps
//! ends a run that does not meet the criterion with [`ImpactError::StepCap`], never silently.
//!
//! Fast-forward ([`crate::dem::impact::flight`]): an oblique hit sets the body spinning, and a body that
//! is still whole often swings a corner back onto the wall after a long free flight (a
//! millisecond at a few m/s, tens of thousands of steps); a dimer chipped off may skim along
//! the wall at 45 m/s with `v_z = −0.4 m/s`. When nothing touches the wall and there are at
//! most [`crate::dem::impact::flight::MAX_CLUSTERS`] clusters (fragments joined by the contacts between
//! them), [`crate::dem::impact::flight::flight_horizon`] bounds the time before any contact can start,
//! and every cluster is moved along its rigid free flight to `fast_forward_lead` steps before
//! it (torque-free rotation with its angular momentum; each particle keeps its motion
//! relative to the rotating frame, so internal vibrations are carried along frozen in phase);
//! the full simulation resumes for the contact. Free flight conserves momentum and angular
//! momentum exactly; the rigid step conserves both and the kinetic energy of the rigid motion
//! to the rotation steps' error. Switch it off with `fast_forward = false`.
//!
//! Retirement ([`crate::dem::impact::retire`]): once the body has stopped cracking, fragments that have
//! flown off (done in the sense of the stop criterion, rising, their beams below
//! `retire_load_ratio`) are dropped from the simulation with the fragments within
//! `retire_gap` of them, and the run goes on with the rest. Their masses, centre-of-mass
//! velocities and energies at retirement enter the result. Switch it off with
//! `retire = false`.
//!
//! Energy bookkeeping: the world reports kinetic and elastic energies of the current state and
//! the energy its dissipative forces removed, measured step by step
//! ([`DemWorld::dissipated`]: normal damping, friction, beam damping); the elastic energy a
//! beam held when it broke is summed here at the step it broke (the beam's energy at the
//! positions of the breaking check), and so is the Hertz energy the formerly bonded pair holds
//! then (a beam broken in compression leaves an overlap: `contact_at_break`, a source). Every
//! term is measured, so the balance
//! `E_0 + E_contact at break − (E_kin + E_elastic + E_broken + W_damping + W_friction +
//! W_beam damping)` is a check: the integration error of velocity Verlet for the conservative
//! forces (the dissipated work is exact on the discrete trajectory, see
//! [`crate::dem::dynamics::world::Dissipation`]) plus the energy a rigid fast-forward changes (reported on its
//! own as `fast_forward_change`; the rigid step is exact for the centre of mass, first order
//! for the rotation). Tested in `tests/dem_impact_energy.rs` and `tests/dem_impact_balance.rs`.

pub mod flight;
pub mod fragments;
pub mod params;
pub mod phase_sweep;
pub mod retire;
pub mod row;
pub mod specimen;
pub mod stop;

use crate::dem::dynamics::contact::ContactLaw;
use crate::dem::dynamics::world::{DemError, DemWorld};
use crate::dem::impact::flight::fast_forward;
use crate::dem::impact::fragments::{fragment_motions, fragments_of};
use crate::dem::impact::retire::RetireRule;
use crate::dem::impact::retire::Retired;
use crate::dem::impact::specimen::Specimen;
use crate::dem::impact::stop::stop_check_flags;
pub use crate::dem::impact::stop::StopReason;
use crate::dem::params::DemParams;
use crate::dem::solid::sample::Sample;
use crate::error::InputError;
use crate::math::{Quat, Vec3};
pub use params::{check_v0, ImpactEnd, ImpactParams, V0_MIN};
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why an impact failed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ImpactError {
    /// A parameter is out of range.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The world could not be built.
    #[error(transparent)]
    World(#[from] DemError),
    /// The integration went unstable: the kinetic energy exceeded what the impact put in, or
    /// the energy balance did not close within its bound. Nothing is written.
    #[error(
        "the impact at v0 = {v0} m/s went unstable at step {step}: {what}; the result is not \
         written. Lower time.dt_fraction (or time.dt), or check the stiffness and damping \
         parameters (beam.damping_ratio, material.modulus, wall.modulus)"
    )]
    Unstable {
        /// Impact speed \[m/s\].
        v0: f64,
        /// Step at which it was seen.
        step: u64,
        /// What was seen.
        what: String,
    },
    /// The safety cap on steps was reached before the rebound was complete.
    #[error(
        "the impact at v0 = {v0} m/s did not complete its rebound within max_steps = {steps} \
         steps ({wall_contacts} particles still on the wall, {approaching} of {fragments} \
         fragments moving toward it{detail}); raise max_steps (--max-steps: a study resumes \
         with a larger cap)"
    )]
    StepCap {
        /// Impact speed \[m/s\].
        v0: f64,
        /// Steps done.
        steps: u64,
        /// Particles touching the wall at the end.
        wall_contacts: usize,
        /// Fragments whose centre of mass still moved toward the wall.
        approaching: usize,
        /// Fragments at the end.
        fragments: usize,
        /// What keeps the run going: the fragments not yet receding (size, height, velocity)
        /// and the state of the fast-forward ([`stop::step_cap_detail`]), `"; …"`.
        detail: String,
    },
}

/// Energy account of an impact \[J\].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ImpactEnergies {
    /// Total energy at the start: `½ M v0²` plus the (small) Hertz energy of the sample's
    /// packing overlaps between unbonded neighbours.
    pub initial_total: f64,
    /// Kinetic energy at the start, `½ M v0²`.
    pub initial_kinetic: f64,
    /// Kinetic energy at the end (translation + rotation).
    pub final_kinetic: f64,
    /// Translational kinetic energy of the fragments' centres of mass at the end.
    pub final_kinetic_fragments: f64,
    /// Elastic energy left at the end (intact beams + Hertz contacts + wall).
    pub elastic_left: f64,
    /// Elastic energy the beams held when they broke.
    pub broken_beams: f64,
    /// Hertz energy the formerly bonded pairs held at the step their beam broke: a beam that
    /// breaks in compression (the load ratio counts compression) leaves its spheres closer than
    /// `min(r_i + r_j, l0)`, and the Hertz contact that replaces it starts with this energy. A
    /// source in the balance (the model swaps one potential for another at the break).
    pub contact_at_break: f64,
    /// Dissipated by the normal damping of Hertz contacts (particle–particle and wall),
    /// measured ([`DemWorld::dissipated`]).
    pub dissipated_damping: f64,
    /// Dissipated by friction (the tangential force) of Hertz contacts, measured.
    pub dissipated_friction: f64,
    /// Dissipated by the axial beam damping, measured (written only when nonzero, i.e. with
    /// `beam.damping_ratio > 0`).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub dissipated_beam_damping: f64,
    /// Kinetic energy changed by the rigid fast-forwards of free flight (after − before,
    /// summed; 0 without a fast-forward). Part of `balance_error`, shown on its own.
    pub fast_forward_change: f64,
    /// The balance check `initial_total + contact_at_break − (final_kinetic + elastic_left +
    /// broken_beams + dissipated_damping + dissipated_friction + dissipated_beam_damping)`:
    /// the integration error (plus `fast_forward_change`), not a physical term.
    pub balance_error: f64,
    /// `balance_error / initial_total`.
    pub balance_error_relative: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// Result of one impact (the content of `impact.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImpactResult {
    /// Impact speed \[m/s\].
    pub v0: f64,
    /// Largest fragment's mass fraction.
    pub m_1st: f64,
    /// Second largest fragment's mass fraction (0 if the body is whole).
    pub m_2nd: f64,
    /// Fragment masses as fractions of the body, largest first.
    pub fragments: Vec<f64>,
    /// Number of fragments.
    pub n_fragments: usize,
    /// Beams broken in the impact.
    pub broken_beams: usize,
    /// Beams of the sample.
    pub beams: usize,
    /// Particles of the sample.
    pub particles: usize,
    /// Energy account.
    pub energies: ImpactEnergies,
    /// Coefficient of restitution of the whole body, `v_z(centre of mass, end) / v0`.
    pub restitution: f64,
    /// Steps done.
    pub steps: u64,
    /// The step that ran and where it came from ([`Specimen::impact_step`]: the beam
    /// network's critical step, the contacts' at `v0`, and which one set it).
    pub step: crate::dem::dynamics::step::TimeStep,
    /// Simulated time \[s\].
    pub time: f64,
    /// Which branch of the stop criterion ended the run.
    pub stop: StopReason,
    /// Simulated time covered by rigid fast-forwards of the whole body's free flight \[s\]
    /// (included in `time`, not in `steps`).
    pub fast_forward_time: f64,
    /// Particle-steps simulated (`Σ` over steps of the particles still simulated): the cost
    /// of the run; `steps × particles` without retirement.
    #[serde(default)]
    pub particle_steps: u64,
    /// The last step at which a beam broke (0: none broke).
    #[serde(default)]
    pub last_break_step: u64,
    /// Retirements done (each drops the fragments that have flown off).
    #[serde(default)]
    pub retirements: usize,
    /// Particles retired before the stop.
    #[serde(default)]
    pub retired_particles: usize,
    /// Retired fragments whose bounding sphere (moving with the retirement's centre-of-mass
    /// velocity) a particle still simulated entered later: an upper bound on the collisions
    /// retirement may have missed. Fragments whose bounding sphere already held a simulated
    /// particle at their retirement are not watched (`retired_unwatched`).
    #[serde(default)]
    pub retired_encounters: usize,
    /// Retired fragments not watched for encounters (see `retired_encounters`).
    #[serde(default)]
    pub retired_unwatched: usize,
    /// The orientation drawn (unit quaternion `[w, x, y, z]`).
    pub orientation: [f64; 4],
    /// Seed of the orientation.
    pub seed: u64,
}

/// A rotation drawn uniformly on SO(3) from `rng` (Shoemake's uniform unit quaternion).
pub fn uniform_rotation<R: RngExt + ?Sized>(rng: &mut R) -> Quat {
    let u1: f64 = rng.random();
    let u2: f64 = rng.random();
    let u3: f64 = rng.random();
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = nalgebra::Quaternion::new(
        b * (tau * u3).cos(),
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
    );
    Quat::new_normalize(q)
}

/// Builds the world of an impact at the step [`Specimen::impact_step`] decides for `ip.v0`
/// (refusing a given `time.dt` above the beams' or the contacts' limit and an impact too fast
/// for the step): sample rotated by `rot` about its centre of mass, lowest sphere
/// `gap · v0 dt` above the wall, every particle at `−v0 ẑ`.
pub fn impact_world(
    spec: &Specimen,
    ip: &ImpactParams,
    rot: &Quat,
) -> Result<DemWorld, ImpactError> {
    ip.validate()?;
    let mut w = spec.impact_world(ip.v0)?;
    let com = w.particles.centre_of_mass();
    w.particles.rotate_about(com, rot);
    let p = &mut w.particles;
    let lowest = (0..p.len())
        .map(|i| p.position[i].z - p.radius[i])
        .fold(f64::INFINITY, f64::min);
    let lift = ip.gap * ip.v0 * w.dt() - lowest;
    let p = &mut w.particles;
    for i in 0..p.len() {
        p.position[i].z += lift;
        p.velocity[i] = Vec3::new(0.0, 0.0, -ip.v0);
        p.omega[i] = Vec3::zeros();
    }
    w.refresh();
    Ok(w)
}

/// Contact energy of the formerly bonded pair of beam `b` in the world's current state, overlap
/// from `min(r_i + r_j, l0)` (0 if the spheres do not overlap) \[J\].
fn contact_energy_of(w: &DemWorld, b: usize) -> f64 {
    if w.params.contact.bonded_hertz {
        // The pair's contact acted (and was counted) while the beam held: no new source.
        return 0.0;
    }
    let p = &w.particles;
    let [i, j] = w.bonds.pairs[b];
    let (i, j) = (i as usize, j as usize);
    let (ri, rj) = (p.radius[i], p.radius[j]);
    let reach = (ri + rj).min(w.bonds.rest_length[b]);
    let d = (p.position[j] - p.position[i]).norm();
    if d < reach {
        w.contact_law().pair_energy(ri * rj / (ri + rj), reach - d)
    } else {
        0.0
    }
}

/// Runs one impact of the specimen at `ip.v0` with the orientation drawn from `seed`
/// (ChaCha8). `observe(world)` is called after set-up and after every step (for VTK frames),
/// on the worker of the thread pool that runs the impact ([`crate::dem::pool::on_pool`]), hence
/// `Send`.
pub fn impact_with(
    spec: &Specimen,
    ip: &ImpactParams,
    seed: u64,
    observe: impl FnMut(&DemWorld) + Send,
) -> Result<ImpactResult, ImpactError> {
    impact_outcome(spec, ip, seed, observe).map(|(r, _)| r)
}

/// [`impact_with`], also returning the whole body's world at the end (every particle of the
/// specimen in its order, every beam with its breaking record): what a sequence cuts the next
/// residue from ([`crate::dem::sequence`]).
pub fn impact_outcome(
    spec: &Specimen,
    ip: &ImpactParams,
    seed: u64,
    observe: impl FnMut(&DemWorld) + Send,
) -> Result<(ImpactResult, DemWorld), ImpactError> {
    crate::dem::pool::on_pool(|| impact_on_pool(spec, ip, seed, observe))
}

/// [`impact_outcome`] on a worker of the pool.
fn impact_on_pool(
    spec: &Specimen,
    ip: &ImpactParams,
    seed: u64,
    mut observe: impl FnMut(&DemWorld),
) -> Result<(ImpactResult, DemWorld), ImpactError> {
    // An impact is the body hitting the wall: without it the body falls for max_steps steps
    // and the run ends in a step-cap message that named no parameter (issue 34).
    if !spec.dem.wall.enabled {
        return Err(ImpactError::Input(InputError::new(
            "wall.enabled",
            false,
            "must be true for an impact (the body hits the wall z = 0; without it nothing is \
             hit and the impact never ends)",
        )));
    }
    // `impact_world` validates `ip`.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let rot = uniform_rotation(&mut rng);
    let mut w = impact_world(spec, ip, &rot)?;
    let e0 = w.energies();
    let initial_kinetic = e0.kinetic_translational + e0.kinetic_rotational;
    let initial_total = e0.total();
    observe(&w);
    let mut broken_energy = 0.0;
    let mut frag = fragments_of(&w);
    let mut frag_broken = 0usize;
    let mean_r = w.particles.radius.iter().sum::<f64>() / w.particles.len() as f64;
    let margin = ip.lookahead_margin * mean_r;
    let mut skipped = 0.0;
    let mut ff_change = 0.0;
    let mut contact_at_break = 0.0;
    let mut ret: Option<Retired> = None;
    let mut particle_steps = 0u64;
    let mut last_break = 0u64;
    let rule = RetireRule {
        fraction: ip.retire_fraction,
        gap: ip.retire_gap * mean_r,
        load_ratio: ip.retire_load_ratio,
    };
    let mut last = (0usize, 0usize);
    // `end = "partition"`: the first step of the current run of quiet steps.
    let mut quiet_since: Option<u64> = None;
    let partition = ip.end == ImpactEnd::Partition;
    let reason = loop {
        if w.step >= ip.max_steps {
            let m = fragment_motions(&w, &frag);
            let (c, done) = stop_check_flags(&w, &frag, &m, last.0, last.1, None);
            return Err(ImpactError::StepCap {
                v0: ip.v0,
                steps: w.step,
                wall_contacts: c.wall_contacts,
                approaching: c.not_receding,
                fragments: c.fragments,
                detail: crate::dem::impact::stop::step_cap_detail(&w, &frag, &m, &done, margin),
            });
        }
        let info = w.step();
        last = (info.wall_contacts, info.contacts);
        particle_steps += w.particles.len() as u64;
        if !info.newly_broken.is_empty() {
            last_break = w.step;
        }
        if partition
            && (!info.newly_broken.is_empty() || w.max_load_ratio() >= ip.partition_load_ratio)
        {
            quiet_since = None;
        }
        for b in &info.newly_broken {
            broken_energy += w.beam_energy(b.0 as usize);
            contact_at_break += contact_energy_of(&w, b.0 as usize);
        }
        observe(&w);
        if w.step % ip.check_every == 0 {
            kinetic_guard(&w, ip, initial_total + contact_at_break)?;
            if info.broken_total != frag_broken {
                frag = fragments_of(&w);
                frag_broken = info.broken_total;
            }
            // The rigid look-ahead costs a few steps' worth: run it every
            // `lookahead_every` steps only.
            let look = (w.step % ip.lookahead_every == 0).then_some(margin);
            let m = fragment_motions(&w, &frag);
            let (c, done) =
                stop_check_flags(&w, &frag, &m, info.wall_contacts, info.contacts, look);
            if let Some(r) = c.reason() {
                break r;
            }
            if partition {
                if partition_quiet(&w, &frag, &m, ip) {
                    let since = *quiet_since.get_or_insert(w.step);
                    if w.step - since >= ip.partition_quiet_steps {
                        break StopReason::Partition;
                    }
                } else {
                    quiet_since = None;
                }
            }
            if let Some(r) = ret.as_mut() {
                if look.is_some() {
                    r.watch(&w);
                }
            }
            // Retire the fragments that have flown off, once the body has stopped cracking:
            // no beam broke since the last look-ahead ([`crate::dem::impact::retire::choose`]).
            let quiet = last_break + ip.lookahead_every <= w.step;
            if ip.retire && quiet && look.is_some() {
                if let Some(go) = crate::dem::impact::retire::choose(&w, &frag, &m, &done, &rule) {
                    ret.get_or_insert_with(|| Retired::new(&w))
                        .retire(&mut w, &frag, &m, &go);
                    frag = fragments_of(&w);
                    frag_broken = w.bonds.broken_count();
                    observe(&w);
                    continue;
                }
            }
            // Free flight toward a later contact ([`fast_forward`]).
            if ip.fast_forward && look.is_some() && c.wall_contacts == 0 {
                let lead = ip.fast_forward_lead as f64 * w.dt();
                if let Some((t, de)) = fast_forward(&mut w, &frag, margin, lead) {
                    skipped += t;
                    ff_change += de;
                    observe(&w);
                }
            }
        }
    };
    let tally = Tally {
        initial_total,
        initial_kinetic,
        broken_energy,
        contact_at_break,
        skipped,
        ff_change,
        particle_steps,
        last_break,
        broken_before: spec.sample.broken.len(),
    };
    finish(w, ret, &tally, ip, reason, &rot, seed)
}

/// The state conditions of `end = "partition"` at a check ([`ImpactEnd::Partition`]): the whole
/// body's momentum points away from the wall, every intact beam is below
/// `partition_load_ratio` (at the last force evaluation), and no particle moves toward the
/// wall faster than `partition_approach · v0` among the fragments `f` of at least
/// `partition_min_particles` particles (their sizes from the check's motions `m`).
fn partition_quiet(
    w: &DemWorld,
    f: &crate::dem::impact::fragments::Fragments,
    m: &[crate::dem::impact::fragments::FragmentMotion],
    ip: &ImpactParams,
) -> bool {
    if w.max_load_ratio() >= ip.partition_load_ratio {
        return false;
    }
    let p = &w.particles;
    let limit = -ip.partition_approach * ip.v0;
    let mut pz = 0.0;
    for i in 0..p.len() {
        let vz = p.velocity[i].z;
        if vz < limit && m[f.label[i] as usize].particles >= ip.partition_min_particles {
            return false;
        }
        pz += p.mass[i] * vz;
    }
    pz > 0.0
}

/// What an impact has summed along the way (energies \[J\], time \[s\], cost).
struct Tally {
    initial_total: f64,
    initial_kinetic: f64,
    broken_energy: f64,
    contact_at_break: f64,
    skipped: f64,
    ff_change: f64,
    particle_steps: u64,
    /// The last step a beam broke at (0: none).
    last_break: u64,
    /// Beams of the specimen broken before the impact (a residue's).
    broken_before: usize,
}

/// Refuses a run whose kinetic energy exceeds twice the energy it holds (`held`) \[J\].
fn kinetic_guard(w: &DemWorld, ip: &ImpactParams, held: f64) -> Result<(), ImpactError> {
    let (kt, kr) = w.particles.kinetic_energy();
    let ke = kt + kr;
    if ke.is_nan() || ke > 2.0 * held {
        return Err(ImpactError::Unstable {
            v0: ip.v0,
            step: w.step,
            what: format!(
                "kinetic energy {ke:.3e} J exceeds twice the {held:.3e} J the impact holds"
            ),
        });
    }
    Ok(())
}

/// The end of an impact: the whole body (the simulated world and what was retired), its
/// fragments and energy account, refused if the balance is outside `max_balance_error`.
fn finish(
    mut w: DemWorld,
    mut ret: Option<Retired>,
    t: &Tally,
    ip: &ImpactParams,
    reason: StopReason,
    rot: &Quat,
    seed: u64,
) -> Result<(ImpactResult, DemWorld), ImpactError> {
    // The whole body: the simulated world, and what was retired from it.
    let (e, d, retirements, retired_particles, retired_encounters, retired_unwatched) =
        match ret.take() {
            Some(r) => {
                let f = r.finish(&w);
                w = f.full;
                let c = (f.retirements, f.particles, f.encounters, f.unwatched);
                (f.energies, f.dissipated, c.0, c.1, c.2, c.3)
            }
            None => (w.energies(), w.dissipated(), 0, 0, 0, 0),
        };
    let frag = fragments_of(&w);
    let final_kinetic = e.kinetic_translational + e.kinetic_rotational;
    let elastic_left = e.beam + e.contact + e.wall;
    let fv = fragment_motions(&w, &frag);
    let final_kinetic_fragments = fv
        .iter()
        .map(|m| 0.5 * m.mass * m.velocity.norm_squared())
        .sum();
    let total_mass: f64 = fv.iter().map(|m| m.mass).sum();
    let vz_com = fv.iter().map(|m| m.mass * m.velocity.z).sum::<f64>() / total_mass;
    let q = rot.into_inner();
    let balance_error = t.initial_total + t.contact_at_break
        - (final_kinetic + elastic_left + t.broken_energy + d.total());
    let relative = balance_error / t.initial_total;
    if relative.is_nan() || relative.abs() > ip.max_balance_error {
        return Err(ImpactError::Unstable {
            v0: ip.v0,
            step: w.step,
            what: format!(
                "the energy balance error is {relative:.3e} of the initial energy, above \
                 max_balance_error = {}",
                ip.max_balance_error
            ),
        });
    }
    let result = ImpactResult {
        v0: ip.v0,
        m_1st: frag.m_1st(),
        m_2nd: frag.m_2nd(),
        n_fragments: frag.count(),
        fragments: frag.mass_fractions,
        broken_beams: w.bonds.broken_count() - t.broken_before,
        beams: w.bonds.len(),
        particles: w.particles.len(),
        energies: ImpactEnergies {
            initial_total: t.initial_total,
            initial_kinetic: t.initial_kinetic,
            final_kinetic,
            final_kinetic_fragments,
            elastic_left,
            broken_beams: t.broken_energy,
            contact_at_break: t.contact_at_break,
            dissipated_damping: d.normal,
            dissipated_friction: d.friction,
            dissipated_beam_damping: d.beam_damping,
            fast_forward_change: t.ff_change,
            balance_error,
            balance_error_relative: relative,
        },
        restitution: vz_com / ip.v0,
        steps: w.step,
        step: w.time_step(),
        time: w.time,
        stop: reason,
        fast_forward_time: t.skipped,
        particle_steps: t.particle_steps,
        last_break_step: t.last_break,
        retirements,
        retired_particles,
        retired_encounters,
        retired_unwatched,
        orientation: [q.w, q.i, q.j, q.k],
        seed,
    };
    Ok((result, w))
}

/// [`impact_with`] without an observer.
pub fn impact_specimen(
    spec: &Specimen,
    ip: &ImpactParams,
    seed: u64,
) -> Result<ImpactResult, ImpactError> {
    impact_with(spec, ip, seed, |_| {})
}

/// One impact of `sample` (its critical step estimated for this impact alone; a sweep makes
/// one [`Specimen`] and calls [`impact_specimen`]).
pub fn impact(
    sample: &Sample,
    dem: &DemParams,
    ip: &ImpactParams,
    seed: u64,
) -> Result<ImpactResult, ImpactError> {
    impact_specimen(&Specimen::new(sample, dem)?, ip, seed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_rotation_is_unit_and_isotropic() {
        // The image of ẑ under a uniform rotation is uniform on the sphere: ⟨z⟩ = 0,
        // ⟨z²⟩ = 1/3, each with standard error ~ 0.3/√n.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let n = 20_000;
        let (mut m1, mut m2) = (0.0, 0.0);
        for _ in 0..n {
            let q = uniform_rotation(&mut rng);
            assert!((q.into_inner().norm() - 1.0).abs() < 1e-12);
            let z = (q * Vec3::z()).z;
            m1 += z;
            m2 += z * z;
        }
        let (m1, m2) = (m1 / n as f64, m2 / n as f64);
        assert!(m1.abs() < 0.01, "{m1}");
        assert!((m2 - 1.0 / 3.0).abs() < 0.01, "{m2}");
    }
}
