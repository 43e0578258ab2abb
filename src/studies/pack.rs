//! Making a sample, `attrition dem pack` (docs/dem.md): [`PackStudy`] → [`run`] →
//! [`PackRecord`] (`write`, `report`). The packing and bonding are
//! [`crate::dem::solid::pack`]'s.
//!
//! Writes into `out`: `sample.json` (the sample), `sample_summary.json` ([`PackRecord`]: the
//! sample's summary, the target solid fraction, the packing and bonding statistics, the file
//! size and the times), `params.toml` (the resolved [`PackParams`]) and with `vtk`
//! `particles.vtk`, `beams.vtk` for ParaView.

use super::error::{Because, Result};
use crate::dem::solid::pack::{beams::BeamStats, pack_sample, PackInfo, PackParams};
use crate::dem::solid::sample::SampleSummary;
use crate::io::vtk::{write_vtk_beams, write_vtk_particles, VtkBeams, VtkParticles};
use crate::io::{read_json, write_atomic, write_json, write_toml, OutLock, OutputError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One sample to make and where it goes.
#[derive(Debug, Clone)]
pub struct PackStudy {
    /// The packing's parameters.
    pub params: PackParams,
    /// Also write `particles.vtk` and `beams.vtk`.
    pub vtk: bool,
    /// Worker threads (0 = one per core).
    pub threads: usize,
    /// Output directory.
    pub out: PathBuf,
}

/// The record of a packing, `sample_summary.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PackRecord {
    /// The sample's summary.
    #[serde(flatten)]
    pub sample: SampleSummary,
    /// Target solid fraction.
    pub target_solid_fraction: f64,
    /// The packing's statistics.
    pub pack: PackInfo,
    /// The bonding's statistics.
    pub bonding: BeamStats,
    /// Size of `sample.json` \[bytes\].
    pub sample_file_bytes: usize,
    /// Packing time \[s\].
    pub pack_seconds: f64,
    /// Delaunay time \[s\].
    pub delaunay_seconds: f64,
    /// Serialising and writing sample.json \[s\].
    pub sample_write_seconds: f64,
    /// Worker threads.
    pub threads: usize,
}

/// Makes the sample of `a` and writes its files (the module's doc). A packing whose net solid
/// fraction misses the target by more than 0.01, or whose relaxation did not converge, is
/// written with a warning on standard error.
pub fn run(a: &PackStudy) -> Result<PackRecord> {
    let params = &a.params;
    params.validate()?;
    super::threads::configure_threads(a.threads)?;
    super::out::refuse_other_study(&a.out, "dem pack")?;
    let _lock = OutLock::acquire(&a.out)?;
    let (sample, report) = pack_sample(params).because(|| "cannot make the sample".into())?;
    let t_write = std::time::Instant::now();
    let bytes = sample.to_json()?;
    write_atomic(&a.out.join("sample.json"), &bytes)?;
    let sample_write_seconds = t_write.elapsed().as_secs_f64();
    let record = PackRecord {
        sample: sample.summary(),
        target_solid_fraction: params.solid_fraction,
        pack: report.pack,
        bonding: report.beams,
        sample_file_bytes: bytes.len(),
        pack_seconds: report.pack_seconds,
        delaunay_seconds: report.delaunay_seconds,
        sample_write_seconds,
        threads: rayon::current_num_threads(),
    };
    record.write(&a.out)?;
    write_toml(&a.out.join("params.toml"), params)?;
    if a.vtk {
        let n = sample.len();
        write_vtk_particles(
            &a.out.join("particles.vtk"),
            &VtkParticles {
                positions: &sample.positions,
                radii: &sample.radii,
                velocities: &vec![[0.0; 3]; n],
                fragment_id: &vec![0; n],
                outer_layer: &sample.outer,
            },
        )?;
        write_vtk_beams(
            &a.out.join("beams.vtk"),
            &VtkBeams {
                positions: &sample.positions,
                beams: &sample.beams,
                load_ratio: &vec![0.0; sample.beams.len()],
            },
        )?;
    }
    let s = &record.sample;
    if (s.solid_fraction_net - params.solid_fraction).abs() > 0.01 || !record.pack.converged {
        eprintln!(
            "warning: net solid fraction {:.4} (target {}), relaxation converged: {}; overlaps mean {:.4} max {:.4} of <d> — the box is too small or too thin for this solid fraction",
            s.solid_fraction_net, params.solid_fraction, record.pack.converged, s.overlap_mean_rel, s.overlap_max_rel
        );
    }
    Ok(record)
}

impl PackRecord {
    /// Writes `dir/sample_summary.json`.
    pub fn write(&self, dir: &Path) -> Result<(), OutputError> {
        write_json(&dir.join("sample_summary.json"), self)
    }

    /// Reads the record `dem pack` wrote into `dir` (`sample_summary.json`).
    pub fn read(dir: &Path) -> Result<Self, OutputError> {
        read_json(&dir.join("sample_summary.json"))
    }

    /// The line `dem pack` prints of this sample written into `out`.
    pub fn report(&self, out: &Path) -> String {
        let s = &self.sample;
        let summary = self;
        format!(
        "{} particles, box {:.4e} x {:.4e} x {:.4e} m, solid fraction {:.4} (net {:.4}), overlap mean {:.4} max {:.4} of <d>, {} beams ({:.3} per particle), {} outer-layer particles; pack {:.1} s, Delaunay {:.2} s -> {}",
        s.particles,
        s.box_sides_m[0],
        s.box_sides_m[1],
        s.box_sides_m[2],
        s.solid_fraction,
        s.solid_fraction_net,
        s.overlap_mean_rel,
        s.overlap_max_rel,
        s.beams,
        s.beams_per_particle,
        s.outer_layer_particles,
        summary.pack_seconds,
        summary.delaunay_seconds,
            out.display()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `dem pack` writes reads back as the record it returned.
    #[test]
    fn the_record_reads_back_as_written() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let ran = run(&PackStudy {
            params: PackParams {
                particles: 200,
                ..PackParams::default()
            },
            vtk: false,
            // The global pool, shared with the other tests of this process (a count builds it).
            threads: 0,
            out: dir.path().to_path_buf(),
        })
        .expect("a small packing");
        let read = PackRecord::read(dir.path()).expect("its record reads back");
        assert_eq!(read.sample, ran.sample);
        assert_eq!(read.pack, ran.pack);
        assert_eq!(read.bonding, ran.bonding);
        assert_eq!(read.sample_file_bytes, ran.sample_file_bytes);
        assert_eq!(read.threads, ran.threads);
    }
}
