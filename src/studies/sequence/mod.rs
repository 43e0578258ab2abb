//! The study of one impact sequence, `attrition dem sequence` (docs/dem.md §7): the body hit
//! again and again at `v0`, its largest fragment carried on as the residue
//! ([`crate::dem::sequence`]): [`SequenceStudy`] → [`run`] → [`SequenceSummary`] (`write`,
//! `read`, `report`); the
//! figure of its rows, `sequence.png` ([`plot_sequences`], also `dem sweep`'s); the
//! parameter record [`Resolved`] a sweep extends.
//!
//! Writes, once the sequence has ended:
//!
//! * `DIR/sequence.csv` — one row per impact (impact 0 = the initial body), columns
//!   `v0,sample,impact,m_r,mu,c_over_a,b_over_a,R,S_over_S0,n_fragments,broken_beams` then
//!   `a,b,c` \[m\], `c_over_a_pca,b_over_a_pca` (principal-axis reading), `particles`,
//!   `beams_intact`, `m_1st` (the impact's largest fragment over the body it hit), `steps`;
//! * `DIR/timing.csv` — `impact,particles,steps,dt,particle_steps,fast_forward_time,wall_s`
//!   (kept apart: it depends on the machine, the rows do not; `dt` is the step the impact ran
//!   with);
//! * `DIR/sequence_summary.json` — why it ended, the final descriptors, `μ*` by the intact
//!   surface (the first `μ` with `S/S0 = 0`), the beam network's step `dt` and the shortest
//!   and longest step an impact ran with (`dt_min`, `dt_max`: shorter than `dt` where the
//!   contacts at `v0` are stiffer than the beams), wall time and impacts per hour;
//! * `DIR/sequence.png` — `m_r`, `c/a`, `b/a`, `R`, `S/S0` against impact number and against `μ`;
//! * `DIR/params.toml` — the resolved parameters, seed, sample fingerprint and, in `[step]`,
//!   the beam network's step (every impact's unless its contacts need a shorter one: then
//!   `timing.csv` holds the one it ran with);
//! * with `vtk`, the residue after every impact in its reference configuration
//!   (`DIR/vtk/residue_NNNN.vtk`, `DIR/vtk/residue_beams_NNNN.vtk`, intact beams only).

use super::error::{Because, Result};
use super::source::SampleSpec;
use crate::clock::cpu_seconds;
use crate::dem::dynamics::step::TimeStep;
use crate::dem::impact::specimen::Specimen;
use crate::dem::impact::ImpactParams;
use crate::dem::params::DemParams;
use crate::dem::sequence::{dt_range, run_sequence, SequenceEnd, SequenceParams, SequenceRow};
use crate::dem::solid::sample::Sample;
use crate::io::vtk::{write_vtk_beams, write_vtk_particles, VtkBeams, VtkParticles};
use crate::io::{read_json, write_csv, write_json, write_toml, OutLock, OutputError};
use crate::series::ShapeSeries;
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

mod plot;

pub use plot::plot_sequences;

/// One sequence: the body, its impacts and where it goes.
#[derive(Debug, Clone)]
pub struct SequenceStudy {
    /// The body and its DEM parameters.
    pub source: SampleSpec,
    /// The impacts: `v0`, the step cap.
    pub impact: ImpactParams,
    /// The sequence settings (`N_max`).
    pub sequence: SequenceParams,
    /// Seed of the orientations (impact k is drawn from a seed derived from it and k).
    pub seed: u64,
    /// Write the residue after every impact as ParaView files in `out/vtk/`.
    pub vtk: bool,
    /// Worker threads (0 = one per core).
    pub threads: usize,
    /// Output directory.
    pub out: PathBuf,
}

/// The resolved parameters of a sequence or a sweep of them (`params.toml`).
#[derive(Debug, Serialize, Deserialize, PartialEq)]
pub struct Resolved {
    /// Master seed.
    pub seed: u64,
    /// Where the sample came from.
    pub sample: String,
    /// Its fingerprint ([`Sample::fingerprint`]).
    pub sample_fingerprint: String,
    /// Particles of the sample.
    pub particles: usize,
    /// The sequence settings.
    pub sequence: SequenceParams,
    /// The impact settings (`v0` is the sequence's; a sweep lists its speeds apart).
    pub impact: ImpactParams,
    /// The DEM parameters.
    pub dem: DemParams,
    /// The step of the sample's beam network: every impact's unless its contacts at `v0`
    /// need a shorter one (the `dt` of `timing.csv` is the one each impact ran with).
    pub step: TimeStep,
}

impl Resolved {
    /// The record of sequences of `spec` with master `seed` (`desc`: where the sample came from).
    pub fn new(
        seed: u64,
        desc: &str,
        spec: &Specimen,
        sequence: &SequenceParams,
        impact: &ImpactParams,
    ) -> Self {
        Self {
            seed,
            sample: desc.to_string(),
            sample_fingerprint: spec.sample.fingerprint(),
            particles: spec.sample.len(),
            sequence: sequence.clone(),
            impact: impact.clone(),
            dem: spec.dem.clone(),
            step: spec.step,
        }
    }
}

/// The record of a sequence, `sequence_summary.json` ([`SequenceSummary::write`],
/// [`SequenceSummary::read`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SequenceSummary {
    v0: f64,
    seed: u64,
    end: SequenceEnd,
    impacts: usize,
    impacts_planned: usize,
    particles_initial: usize,
    final_row: SequenceRow,
    /// `μ` of the first row with `S/S0 = 0` (μ* by the intact surface), if reached.
    mu_star_intact: Option<f64>,
    mean_steps_per_impact: f64,
    /// The beam network's step \[s\] (`[step] dt` of `params.toml`).
    dt: f64,
    /// The shortest and the longest step an impact ran with \[s\] (`dt` of `timing.csv`;
    /// below `dt` where the contacts at `v0` are stiffer than the beams).
    dt_min: Option<f64>,
    /// See `dt_min` \[s\].
    dt_max: Option<f64>,
    wall_seconds: f64,
    cpu_seconds: Option<f64>,
    impacts_per_hour: f64,
    threads: usize,
    sample: String,
}

/// A progress bar of `n` impacts (`what` before it), the one of `dem sequence` and `dem sweep`.
pub fn impact_bar(n: u64, what: &str) -> ProgressBar {
    let pb = ProgressBar::new(n);
    pb.set_style(
        ProgressStyle::with_template(&format!(
            "{what} [{{bar:30}}] {{pos}}/{{len}} impacts, elapsed {{elapsed}} ETA {{eta}}"
        ))
        .expect("a valid template")
        .progress_chars("=> "),
    );
    pb
}

/// Runs the sequence `a` and writes its files (the module's doc); returns its summary, whose
/// [`SequenceSummary::report`] is the line `dem sequence` prints.
pub fn run(a: &SequenceStudy) -> Result<SequenceSummary> {
    let sp = a.sequence.clone();
    sp.validate()?;
    let ip = a.impact.clone();
    ip.validate()?;
    let dem = a.source.dem_params()?;
    a.source.check()?;
    super::threads::configure_threads(a.threads)?;
    super::out::refuse_other_study(&a.out, "dem sequence")?;
    let _lock = OutLock::acquire(&a.out)?;
    let (sample, desc) = a.source.load()?;
    let spec = Specimen::new(&sample, &dem)?;
    let resolved = Resolved::new(a.seed, &desc, &spec, &sp, &ip);
    let t0 = std::time::Instant::now();
    let c0 = cpu_seconds();
    let pb = impact_bar(sp.impacts as u64, &format!("v0 = {:.2} m/s", ip.v0));
    let vtk_dir = a.out.join("vtk");
    let mut vtk_err: Option<OutputError> = None;
    let result = run_sequence(&spec, &ip, &sp, 0, a.seed, |row, residue| {
        if row.impact > 0 {
            pb.inc(1);
            if pb.is_hidden() && row.impact % (sp.impacts as u32 / 10).max(1) == 0 {
                // No terminal (a batch job's log): a line every tenth of the sequence.
                eprintln!(
                    "impact {}/{}: m_r = {:.4}, S/S0 = {:.3}, {:.0} s elapsed",
                    row.impact,
                    sp.impacts,
                    row.m_r,
                    row.shape.s_over_s0,
                    t0.elapsed().as_secs_f64()
                );
            }
        }
        if a.vtk && vtk_err.is_none() {
            vtk_err = write_residue(&vtk_dir, row.impact, residue).err();
        }
    })
    .because(|| "the sequence failed; nothing was written but the VTK frames so far".into())?;
    pb.finish_and_clear();
    if let Some(e) = vtk_err {
        return Err(e.into());
    }
    let wall = t0.elapsed().as_secs_f64();
    let rows = &result.rows;
    let n = result.costs.len();
    let summary = SequenceSummary {
        v0: ip.v0,
        seed: a.seed,
        end: result.end,
        impacts: n,
        impacts_planned: sp.impacts,
        particles_initial: sample.len(),
        final_row: *rows.last().expect("impact 0 is always recorded"),
        mu_star_intact: crate::compare::mu_star_intact(&ShapeSeries::from_sequence("", rows)),
        mean_steps_per_impact: result.costs.iter().map(|c| c.steps as f64).sum::<f64>()
            / n.max(1) as f64,
        dt: spec.step.dt,
        dt_min: dt_range(&result.costs).map(|r| r.0),
        dt_max: dt_range(&result.costs).map(|r| r.1),
        wall_seconds: wall,
        cpu_seconds: cpu_seconds().zip(c0).map(|(b, a)| b - a),
        impacts_per_hour: n as f64 * 3600.0 / wall.max(1e-9),
        threads: rayon::current_num_threads(),
        sample: desc,
    };
    write_csv(&a.out.join("sequence.csv"), rows)?;
    write_csv(&a.out.join("timing.csv"), &result.costs)?;
    summary.write(&a.out)?;
    write_toml(&a.out.join("params.toml"), &resolved)?;
    plot_sequences(
        rows,
        &format!("N = {}, v0 = {:.2} m/s", sample.len(), ip.v0),
        &a.out.join("sequence.png"),
    )?;
    Ok(summary)
}

impl SequenceSummary {
    /// Writes `dir/sequence_summary.json`.
    pub fn write(&self, dir: &Path) -> Result<(), OutputError> {
        write_json(&dir.join("sequence_summary.json"), self)
    }

    /// Reads the record [`Self::write`] wrote into `dir`.
    pub fn read(dir: &Path) -> Result<Self, OutputError> {
        read_json(&dir.join("sequence_summary.json"))
    }

    /// The line `dem sequence` prints of this sequence written into `out`.
    pub fn report(&self, out: &Path) -> String {
        let f = &self.final_row;
        format!(
            "{} impacts at v0 = {:.2} m/s ({:?}): m_r = {:.4}, c/a = {:.3}, b/a = {:.3}, \
             R = {:.3}, S/S0 = {:.3}; μ* (S/S0 = 0) = {}; {:.1} s, {:.0} impacts/h; wrote {}",
            self.impacts,
            self.v0,
            self.end,
            f.m_r,
            f.c_over_a(),
            f.b_over_a(),
            f.shape.r,
            f.shape.s_over_s0,
            self.mu_star_intact
                .map_or("not reached".into(), |m| format!("{m:.3}")),
            self.wall_seconds,
            self.impacts_per_hour,
            out.display()
        )
    }
}

/// The residue in its reference configuration as ParaView files.
fn write_residue(dir: &Path, impact: u32, s: &Sample) -> Result<(), OutputError> {
    let zeros = vec![[0.0; 3]; s.len()];
    let ids = vec![0u32; s.len()];
    write_vtk_particles(
        &dir.join(format!("residue_{impact:04}.vtk")),
        &VtkParticles {
            positions: &s.positions,
            radii: &s.radii,
            velocities: &zeros,
            fragment_id: &ids,
            outer_layer: &s.outer,
        },
    )?;
    let mut broken = vec![false; s.beams.len()];
    for &b in &s.broken {
        broken[b as usize] = true;
    }
    let intact: Vec<[u32; 2]> = s
        .beams
        .iter()
        .zip(&broken)
        .filter(|(_, b)| !**b)
        .map(|(p, _)| *p)
        .collect();
    write_vtk_beams(
        &dir.join(format!("residue_beams_{impact:04}.vtk")),
        &VtkBeams {
            positions: &s.positions,
            beams: &intact,
            load_ratio: &vec![0.0; intact.len()],
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `dem sequence` writes reads back as the record it returned.
    #[test]
    fn the_record_reads_back_as_written() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let ran = run(&SequenceStudy {
            source: SampleSpec {
                particles: Some(150),
                ..SampleSpec::default()
            },
            impact: ImpactParams {
                v0: 40.0,
                ..ImpactParams::default()
            },
            sequence: SequenceParams { impacts: 3 },
            seed: 4,
            vtk: false,
            // The global pool, shared with the other tests of this process (a count builds it).
            threads: 0,
            out: dir.path().to_path_buf(),
        })
        .expect("a short sequence");
        let read = SequenceSummary::read(dir.path()).expect("its record reads back");
        assert_eq!(read, ran);
        assert_eq!(read.impacts, 3);
    }
}
