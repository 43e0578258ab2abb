//! `attrition dem impact`: one impact of the bonded body on the wall (docs/dem.md §6, docs/contracts.md).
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
//! record of the step) and with `--vtk` ParaView frames `DIR/vtk/particles_NNNNNN.vtk`,
//! `DIR/vtk/beams_NNNNNN.vtk` every `--vtk-every` steps
//! (step 0, the set-up, included). Everything is
//! validated before anything is written.

use super::args::SampleSource;
use anyhow::Result;
use attrition::clock::cpu_seconds;
use attrition::dem::dynamics::step::TimeStep;
use attrition::dem::dynamics::world::DemWorld;
use attrition::dem::impact::fragments::fragments_of;
use attrition::dem::impact::specimen::Specimen;
use attrition::dem::impact::{impact_with, ImpactParams, ImpactResult};
use attrition::dem::params::DemParams;
use attrition::error::InputError;
use attrition::io::vtk::{write_vtk_beams, write_vtk_particles, VtkBeams, VtkParticles};
use attrition::io::{write_json, write_toml, OutputError};
use clap::Args;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Options of `attrition dem impact`.
#[derive(Debug, Args)]
pub struct ImpactArgs {
    #[command(flatten)]
    pub source: SampleSource,
    /// Impact speed toward the wall [m/s], > 0.
    #[arg(long, allow_hyphen_values = true)]
    pub v0: f64,
    /// Seed of the orientation (uniform on SO(3); ChaCha8).
    #[arg(long, default_value_t = attrition::DEFAULT_SEED, allow_hyphen_values = true, value_parser = super::parse_seed)]
    pub seed: u64,
    /// Safety cap on the number of steps (reaching it is an error, never a silent stop).
    #[arg(long, allow_hyphen_values = true, default_value_t = ImpactParams::default().max_steps)]
    pub max_steps: u64,
    /// Simulate every step of the free flight between contacts instead of fast-forwarding the
    /// fragments rigidly to the next contact that can start.
    #[arg(long)]
    pub no_fast_forward: bool,
    /// Keep simulating the fragments that have flown off (by default they are retired once
    /// the body has stopped cracking, and the run goes on with the rest; see impact.json
    /// `retirements`, `retired_encounters`).
    #[arg(long)]
    pub no_retire: bool,
    /// Write ParaView frames (legacy VTK) to DIR/vtk/ every --vtk-every steps (from step 0).
    /// Implies --no-retire, so that every frame holds every particle.
    #[arg(long)]
    pub vtk: bool,
    /// Steps between two VTK frames (with --vtk), >= 1.
    #[arg(long, allow_hyphen_values = true, default_value_t = 200)]
    pub vtk_every: u64,
    #[command(flatten)]
    pub threads: super::args::Threads,
    /// Output directory (created if missing).
    #[arg(long, default_value = "out/dem_impact")]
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

#[derive(Serialize)]
struct ImpactJson<'a> {
    #[serde(flatten)]
    result: &'a ImpactResult,
    /// The step that ran \[s\] (`step.dt`; docs/contracts.md's `dt`, kept for readers of it).
    dt: f64,
    wall_seconds: f64,
    cpu_seconds: Option<f64>,
    threads: usize,
    sample: String,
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

/// Runs `attrition dem impact`.
pub fn run(a: &ImpactArgs) -> Result<()> {
    let ip = ImpactParams {
        v0: a.v0,
        max_steps: a.max_steps,
        fast_forward: !a.no_fast_forward,
        retire: !(a.no_retire || a.vtk),
        ..ImpactParams::default()
    };
    ip.validate().map_err(super::flag_error::<ImpactArgs>)?;
    if a.vtk_every == 0 {
        return Err(InputError::new("--vtk-every", 0, "must be >= 1 step").into());
    }
    let dem = a.source.dem_params()?;
    a.source.check()?;
    super::configure_threads(a.threads.n)?;
    super::refuse_other_study(&a.out, "dem impact")?;
    let _lock = attrition::io::OutLock::acquire(&a.out)?;
    let (sample, kind) = a.source.load()?;
    let t0 = std::time::Instant::now();
    let c0 = cpu_seconds();
    let vtk_dir = a.out.join("vtk");
    let mut frame_err: Option<OutputError> = None;
    let every = a.vtk_every;
    let spec = Specimen::new(&sample, &dem)?;
    // No run goes silent: a line on stderr every PROGRESS_SECONDS of wall time.
    let mut last_report = std::time::Instant::now();
    let r = impact_with(&spec, &ip, a.seed, |w| {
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
    let out = &a.out;
    write_json(
        &out.join("impact.json"),
        &ImpactJson {
            result: &r,
            dt: r.step.dt,
            wall_seconds,
            cpu_seconds: cpu,
            threads: rayon::current_num_threads(),
            sample: kind.clone(),
        },
    )?;
    write_toml(
        &out.join("params.toml"),
        &Resolved {
            seed: a.seed,
            sample: kind,
            impact: &ip,
            dem: &dem,
            step: r.step,
        },
    )?;
    let e = &r.energies;
    println!(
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
        wall_seconds,
        cpu.map(|c| format!(", {c:.2} s CPU")).unwrap_or_default(),
        out.display()
    );
    Ok(())
}
