//! The study of one impact, `attrition dem impact` (docs/dem.md §6, docs/contracts.md):
//! [`ImpactStudy`] → [`run`] → [`ImpactRecord`] (`write`, `read`, `report`). The impact
//! itself is [`crate::dem::impact`]'s.
//!
//! Writes `DIR/impact.json` (`v0`, `m_1st`, `m_2nd`, `fragments`, `n_fragments`,
//! `broken_beams`, `energies`, `steps`, `step`, …; `energies` holds `initial_total`,
//! `initial_kinetic`, `final_kinetic`, `final_kinetic_fragments`, `elastic_left`,
//! `broken_beams`, `contact_at_break` (Hertz energy of formerly bonded pairs at the break, a
//! source), the measured `dissipated_damping` (normal), `dissipated_friction`
//! (tangential), `dissipated_beam_damping` (only if nonzero), `fast_forward_change`, and the
//! check `balance_error` = initial + contact at break − (kinetic + elastic + broken +
//! dissipated) with
//! `balance_error_relative`, all in J), the cost `particle_steps` and what retirement did
//! (`retirements`, `retired_particles`, `retired_encounters`, `retired_unwatched`; see
//! `attrition::dem::impact::retire`) and `step`, the step that ran
//! (`attrition::dem::dynamics::step::TimeStep`: `dt`, the beam network's `dt_critical`, the
//! contacts' `dt_critical_contacts` at `v0` and `limited_by`, the one that set `dt`),
//! `DIR/params.toml` (the resolved parameters, seeds included, and in `[step]` the same
//! record of the step) and with `vtk` ParaView frames `DIR/vtk/particles_NNNNNN.vtk`,
//! `DIR/vtk/beams_NNNNNN.vtk` every `vtk_every` steps
//! (step 0, the set-up, included). Everything is
//! validated before anything is written.

use super::error::Result;
use super::source::SampleSpec;
use crate::clock::cpu_seconds;
use crate::dem::dynamics::step::TimeStep;
use crate::dem::dynamics::world::DemWorld;
use crate::dem::impact::fragments::fragments_of;
use crate::dem::impact::specimen::Specimen;
use crate::dem::impact::{impact_with, ImpactParams, ImpactResult};
use crate::dem::params::DemParams;
use crate::error::InputError;
use crate::io::vtk::{write_vtk_beams, write_vtk_particles, VtkBeams, VtkParticles};
use crate::io::{read_json, write_json, write_toml, OutLock, OutputError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One impact: the body, the impact and where it goes.
#[derive(Debug, Clone)]
pub struct ImpactStudy {
    /// The body and its DEM parameters.
    pub source: SampleSpec,
    /// The impact: `v0`, the step cap, fast-forward, retirement.
    pub impact: ImpactParams,
    /// Seed of the orientation (uniform on SO(3); ChaCha8).
    pub seed: u64,
    /// Write ParaView frames into `out/vtk/` every `vtk_every` steps (from step 0).
    pub vtk: bool,
    /// Steps between two VTK frames, >= 1.
    pub vtk_every: u64,
    /// Worker threads (0 = one per core).
    pub threads: usize,
    /// Output directory.
    pub out: PathBuf,
}

#[derive(Serialize)]
struct Resolved<'a> {
    seed: u64,
    sample: String,
    impact: &'a ImpactParams,
    dem: &'a DemParams,
    /// The step that ran (the `step` of `impact.json`).
    step: TimeStep,
}

/// The record of an impact, `impact.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ImpactRecord {
    /// The impact's result.
    #[serde(flatten)]
    pub result: ImpactResult,
    /// The step that ran \[s\] (`step.dt`; docs/contracts.md's `dt`, kept for readers of it).
    pub dt: f64,
    /// Wall time \[s\].
    pub wall_seconds: f64,
    /// CPU time \[s\], where the platform tells it.
    pub cpu_seconds: Option<f64>,
    /// Worker threads.
    pub threads: usize,
    /// Where the sample came from.
    pub sample: String,
}

fn write_frame(dir: &Path, w: &DemWorld) -> Result<(), OutputError> {
    let p = &w.particles;
    let pos: Vec<[f64; 3]> = p.position.iter().map(|x| [x.x, x.y, x.z]).collect();
    let vel: Vec<[f64; 3]> = p.velocity.iter().map(|x| [x.x, x.y, x.z]).collect();
    let frag = fragments_of(w);
    let outer = vec![false; p.len()];
    write_vtk_particles(
        &dir.join(format!("particles_{:06}.vtk", w.step)),
        &VtkParticles {
            positions: &pos,
            radii: &p.radius,
            velocities: &vel,
            fragment_id: &frag.label,
            outer_layer: &outer,
        },
    )?;
    let intact: Vec<[u32; 2]> = w
        .bonds
        .pairs
        .iter()
        .zip(&w.bonds.broken)
        .filter(|(_, b)| !**b)
        .map(|(p, _)| *p)
        .collect();
    let ratios: Vec<f64> = w
        .load_ratios()
        .into_iter()
        .zip(&w.bonds.broken)
        .filter(|(_, b)| !**b)
        .map(|(r, _)| r)
        .collect();
    write_vtk_beams(
        &dir.join(format!("beams_{:06}.vtk", w.step)),
        &VtkBeams {
            positions: &pos,
            beams: &intact,
            load_ratio: &ratios,
        },
    )
}

/// Seconds of wall time between two progress lines of a long impact.
const PROGRESS_SECONDS: f64 = 10.0;

/// Runs the impact `a` and writes its files (the module's doc); returns its record, whose
/// [`ImpactRecord::report`] is the line `dem impact` prints.
pub fn run(a: &ImpactStudy) -> Result<ImpactRecord> {
    let ip = &a.impact;
    ip.validate()?;
    if a.vtk_every == 0 {
        return Err(InputError::new("--vtk-every", 0, "must be >= 1 step").into());
    }
    let dem = a.source.dem_params()?;
    a.source.check()?;
    super::threads::configure_threads(a.threads)?;
    super::out::refuse_other_study(&a.out, "dem impact")?;
    let _lock = OutLock::acquire(&a.out)?;
    let (sample, kind) = a.source.load()?;
    let t0 = std::time::Instant::now();
    let c0 = cpu_seconds();
    let vtk_dir = a.out.join("vtk");
    let mut frame_err: Option<OutputError> = None;
    let every = a.vtk_every;
    let spec = Specimen::new(&sample, &dem)?;
    // No run goes silent: a line on stderr every PROGRESS_SECONDS of wall time.
    let mut last_report = std::time::Instant::now();
    let r = impact_with(&spec, ip, a.seed, |w| {
        if a.vtk && frame_err.is_none() && w.step % every == 0 {
            if let Err(e) = write_frame(&vtk_dir, w) {
                frame_err = Some(e);
            }
        }
        if w.step % 64 == 0 && last_report.elapsed().as_secs_f64() >= PROGRESS_SECONDS {
            last_report = std::time::Instant::now();
            eprintln!(
                "dem impact: step {} of at most {}, t = {:.4e} s, {} beams broken, {} particles \
                 simulated, {:.0} s wall",
                w.step,
                ip.max_steps,
                w.time,
                w.bonds.broken_count(),
                w.particles.len(),
                t0.elapsed().as_secs_f64()
            );
        }
    })?;
    let wall_seconds = t0.elapsed().as_secs_f64();
    let cpu = cpu_seconds().zip(c0).map(|(b, a)| b - a);
    if let Some(e) = frame_err {
        return Err(e.into());
    }
    let record = ImpactRecord {
        dt: r.step.dt,
        wall_seconds,
        cpu_seconds: cpu,
        threads: rayon::current_num_threads(),
        sample: kind.clone(),
        result: r,
    };
    record.write(&a.out)?;
    write_toml(
        &a.out.join("params.toml"),
        &Resolved {
            seed: a.seed,
            sample: kind,
            impact: ip,
            dem: &dem,
            step: record.result.step,
        },
    )?;
    Ok(record)
}

impl ImpactRecord {
    /// Writes `dir/impact.json`.
    pub fn write(&self, dir: &Path) -> Result<(), OutputError> {
        write_json(&dir.join("impact.json"), self)
    }

    /// Reads the record an impact wrote into `dir`.
    pub fn read(dir: &Path) -> Result<Self, OutputError> {
        read_json(&dir.join("impact.json"))
    }

    /// The line `dem impact` prints of this impact written into `out`.
    pub fn report(&self, out: &Path) -> String {
        let r = &self.result;
        let e = &r.energies;
        format!(
            "v0 = {} m/s: m_1st = {:.4}, m_2nd = {:.4}, {} fragments, {} of {} beams broken, \
             restitution {:.3}; energy [J]: initial {:.4e}, kinetic left {:.4e}, elastic left {:.4e}, \
             broken beams {:.4e}, damping {:.4e}, friction {:.4e}{}, balance error {:.2e} ({:.2e} \
             of initial); {} steps of {:.3e} s ({:?}; {:.3e} particle-steps, {} particles retired \
             in {} retirements, {} possible encounters) in {:.2} s wall{} -> {}",
            r.v0,
            r.m_1st,
            r.m_2nd,
            r.n_fragments,
            r.broken_beams,
            r.beams,
            r.restitution,
            e.initial_total,
            e.final_kinetic,
            e.elastic_left,
            e.broken_beams,
            e.dissipated_damping,
            e.dissipated_friction,
            if e.dissipated_beam_damping != 0.0 {
                format!(", beam damping {:.4e}", e.dissipated_beam_damping)
            } else {
                String::new()
            },
            e.balance_error,
            e.balance_error_relative,
            r.steps,
            r.step.dt,
            r.stop,
            r.particle_steps as f64,
            r.retired_particles,
            r.retirements,
            r.retired_encounters,
            self.wall_seconds,
            self.cpu_seconds.map(|c| format!(", {c:.2} s CPU")).unwrap_or_default(),
            out.display()
        )
    }
}
