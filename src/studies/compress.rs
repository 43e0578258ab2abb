//! The virtual uniaxial compression test of the DEM solid, `attrition dem compress`
//! (calibration against Table 1: E = 7.4 ± 0.5 GPa, ν = 0.2, strength 110 MPa):
//! [`CompressStudy`] → [`run`] → [`CompressRecord`] (`write`, `read`, `draw`, `report`). The test itself is
//! [`crate::dem::calibration::compress`]'s.
//!
//! Writes into `out`: `compress.csv` (`time_s,strain,stress_pa,lateral_strain,broken_beams`),
//! `compress_summary.json` ([`CompressRecord`]: E, ν, strength, beside Table 1's values; the
//! preset; the sample's height/width), `compress.png` ([`draw_compress`]: stress–strain and
//! lateral–axial strain) and `params.toml` (the resolved parameters, the preset name
//! included). Everything is validated before anything is written.

use super::error::{Because, Result, StudyError};
use crate::dem::calibration::compress::{
    compress, compression_sample, CompressParams, CompressSample, SampleShape,
};
use crate::dem::dynamics::world::DemError;
use crate::dem::params::DemParams;
use crate::dem::solid::lattice::{lattice_sample, LatticeParams};
use crate::dem::solid::sample::Sample;
use crate::io::plot::{Figure, Mark, Panel, Series};
use crate::io::{read_csv, read_json, write_csv, write_json, write_toml, OutLock, OutputError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where the sample to compress comes from, as the flags give it (checked by [`run`] before
/// anything is packed).
#[derive(Debug, Clone)]
pub enum CompressSource {
    /// A sample file written by `dem pack` (loaded along z as it lies).
    File(PathBuf),
    /// A jittered simple-cubic lattice of NX,NY,NZ particles (three counts, each >= 3).
    Lattice(Vec<usize>),
    /// A random packing made on the fly (`dem pack` defaults).
    Packed {
        /// The shape's name (`tall` or `impact`).
        shape: String,
        /// Spheres of the packing.
        particles: i64,
    },
}

/// One compression test and where it goes.
#[derive(Debug, Clone)]
pub struct CompressStudy {
    /// The DEM parameters (resolved, the preset named).
    pub dem: DemParams,
    /// The test's parameters.
    pub params: CompressParams,
    /// The sample.
    pub source: CompressSource,
    /// Seed of the packing (or of the lattice jitter and radii).
    pub seed: u64,
    /// Worker threads (0 = one per core).
    pub threads: usize,
    /// Output directory.
    pub out: PathBuf,
}

/// `params.toml` of a compression test.
#[derive(Serialize)]
struct Resolved<'a> {
    seed: u64,
    sample: String,
    compress: &'a CompressParams,
    dem: &'a DemParams,
}

/// The record of a compression test, `compress_summary.json` (and the rows of
/// `compress.csv`, not in the JSON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CompressRecord {
    /// Young's modulus \[GPa\].
    pub youngs_modulus_gpa: f64,
    /// Table 1's Young's modulus \[GPa\].
    pub paper_youngs_modulus_gpa: f64,
    /// Table 1's uncertainty of the Young's modulus \[GPa\].
    pub paper_youngs_modulus_err_gpa: f64,
    /// Whether E lies within Table 1's band.
    pub youngs_modulus_in_paper_band: bool,
    /// Poisson ratio of the middle third.
    pub poisson_ratio: f64,
    /// Table 1's Poisson ratio.
    pub paper_poisson_ratio: f64,
    /// Peak stress \[MPa\].
    pub strength_mpa: f64,
    /// Table 1's strength \[MPa\].
    pub paper_strength_mpa: f64,
    /// Axial strain at the peak stress.
    pub strain_at_peak: f64,
    /// Whether the stress still rose at the test's largest strain (`max_strain`): the sample
    /// did not fail, and `strength_mpa` is only a lower bound.
    pub strength_is_lower_bound: bool,
    /// Axial strain rate \[1/s\].
    pub strain_rate: f64,
    /// Time step \[s\].
    pub dt: f64,
    /// Critical time step \[s\].
    pub dt_critical: f64,
    /// Steps run.
    pub steps: u64,
    /// Particles of the sample.
    pub particles: usize,
    /// Beams of the sample.
    pub beams: usize,
    /// Beams per particle.
    pub beams_per_particle: f64,
    /// Sample height \[m\].
    pub height_m: f64,
    /// Sample cross-section \[m²\].
    pub area_m2: f64,
    /// Height / width of the sample.
    pub height_over_width: f64,
    /// The preset's name.
    pub preset: String,
    /// Where the sample came from, in words.
    pub sample: String,
    /// The recorded curve, `compress.csv` (not in the summary).
    #[serde(skip)]
    pub series: Vec<CompressSample>,
}

/// The sample to compress, its flags checked (nothing is packed before every flag is checked).
enum Source {
    File(PathBuf),
    Lattice([usize; 3]),
    Packed(SampleShape, usize),
}

fn source(a: &CompressStudy) -> Result<Source> {
    match &a.source {
        CompressSource::File(p) => Ok(Source::File(p.clone())),
        CompressSource::Lattice(l) => {
            if l.len() != 3 || l.iter().any(|&n| n < 3) {
                return Err(StudyError::Invalid(format!(
                    "invalid --lattice = {l:?}: need three counts NX,NY,NZ, each >= 3"
                )));
            }
            Ok(Source::Lattice([l[0], l[1], l[2]]))
        }
        CompressSource::Packed { shape, particles } => {
            let shape = SampleShape::from_name("--sample-shape", shape)?;
            let particles = crate::dem::solid::pack::check_particles(*particles)?;
            shape.pack_params(particles, a.seed).validate()?;
            Ok(Source::Packed(shape, particles))
        }
    }
}

/// Runs the compression test of `a` and writes its files (the module's doc).
pub fn run(a: &CompressStudy) -> Result<CompressRecord> {
    let dem = &a.dem;
    let cp = &a.params;
    cp.validate()?;
    let src = source(a)?;
    super::threads::configure_threads(a.threads)?;
    super::out::refuse_other_study(&a.out, "dem compress")?;
    let _lock = OutLock::acquire(&a.out)?;
    let (sample, kind): (Sample, String) = match src {
        Source::File(p) => (Sample::read(&p)?, format!("file {}", p.display())),
        Source::Lattice(l) => (
            lattice_sample(&LatticeParams::new(l[0], l[1], l[2], a.seed)),
            format!("jittered simple-cubic lattice {}x{}x{}", l[0], l[1], l[2]),
        ),
        Source::Packed(shape, n) => {
            let s = shape.sides();
            (
                compression_sample(shape, n, a.seed)
                    .because(|| "cannot pack the sample".into())?,
                format!(
                    "packed on the fly: {n} particles, {} box {}:{}:{} (x:y:z), dem pack defaults, seed {}",
                    shape.name(),
                    s[0],
                    s[1],
                    s[2],
                    a.seed
                ),
            )
        }
    };
    let r = compress(&sample, dem, cp).map_err(|e| match e {
        DemError::Input(i) => StudyError::Input(i),
        e => e.into(),
    })?;
    use crate::paper::table1;
    let record = CompressRecord {
        youngs_modulus_gpa: r.youngs_modulus / 1e9,
        paper_youngs_modulus_gpa: table1::YOUNGS_MODULUS / 1e9,
        paper_youngs_modulus_err_gpa: table1::YOUNGS_MODULUS_ERR / 1e9,
        youngs_modulus_in_paper_band: (r.youngs_modulus / 1e9 - table1::YOUNGS_MODULUS / 1e9).abs()
            <= table1::YOUNGS_MODULUS_ERR / 1e9,
        poisson_ratio: r.poisson_ratio,
        paper_poisson_ratio: table1::POISSON_RATIO,
        strength_mpa: r.strength / 1e6,
        paper_strength_mpa: table1::STRENGTH / 1e6,
        strain_at_peak: r.strain_at_peak,
        strength_is_lower_bound: r.strain_at_peak >= 0.98 * cp.max_strain,
        strain_rate: cp.strain_rate,
        dt: r.dt,
        dt_critical: r.dt_critical,
        steps: r.steps,
        particles: r.particles,
        beams: r.beams,
        beams_per_particle: r.beams as f64 / r.particles as f64,
        height_m: r.height,
        area_m2: r.area,
        height_over_width: sample.box_sides[2] / (sample.box_sides[0] * sample.box_sides[1]).sqrt(),
        preset: dem.preset.name().into(),
        sample: kind.clone(),
        series: r.series,
    };
    let out = &a.out;
    record.write(out)?;
    write_toml(
        &out.join("params.toml"),
        &Resolved {
            seed: a.seed,
            sample: kind,
            compress: cp,
            dem,
        },
    )?;
    record.draw(&out.join("compress.png"))?;
    Ok(record)
}

impl CompressRecord {
    /// Writes `dir/compress.csv` and `dir/compress_summary.json`.
    pub fn write(&self, dir: &Path) -> Result<(), OutputError> {
        write_csv(&dir.join("compress.csv"), &self.series)?;
        write_json(&dir.join("compress_summary.json"), self)
    }

    /// Reads the record [`Self::write`] wrote into `dir`.
    pub fn read(dir: &Path) -> Result<Self, OutputError> {
        let mut r: Self = read_json(&dir.join("compress_summary.json"))?;
        r.series = read_csv(&dir.join("compress.csv"))?;
        Ok(r)
    }

    /// Draws `png` ([`draw_compress`]): the axial stress and the lateral strain of the middle
    /// third against the axial strain, Table 1's lines dashed.
    pub fn draw(&self, png: &Path) -> Result<Vec<PathBuf>, OutputError> {
        let curve: Vec<CurvePoint> = self
            .series
            .iter()
            .map(|s| CurvePoint {
                strain: s.strain,
                stress_pa: s.stress_pa,
                lateral_strain: s.lateral_strain,
            })
            .collect();
        let label = CompressLabel {
            preset: Some(self.preset.clone()),
            youngs_modulus_gpa: self.youngs_modulus_gpa,
            strength_mpa: self.strength_mpa,
            poisson_ratio: self.poisson_ratio,
            particles: self.particles,
            height_over_width: Some(self.height_over_width),
        };
        draw_compress(&curve, &label, png)
    }

    /// The line `dem compress` prints of this test written into `out`.
    pub fn report(&self, out: &Path) -> String {
        format!(
            "preset {}: E = {:.3} GPa (paper 7.4 ± 0.5), nu = {:.3} (paper 0.2), strength {} {:.1} MPa (paper 110) \
             at strain {:.4}{}; H/W = {:.2}, {} particles, {} beams, dt = {:.3e} s (critical {:.3e} s), {} steps; wrote {}",
            self.preset,
            self.youngs_modulus_gpa,
            self.poisson_ratio,
            if self.strength_is_lower_bound { ">" } else { "=" },
            self.strength_mpa,
            self.strain_at_peak,
            if self.strength_is_lower_bound {
                " (no failure within the test's largest strain: a lower bound)"
            } else {
                ""
            },
            self.height_over_width,
            self.particles,
            self.beams,
            self.dt,
            self.dt_critical,
            self.steps,
            out.display()
        )
    }
}

/// One row of `dem compress`'s `compress.csv` (the other columns are not drawn).
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct CurvePoint {
    /// Axial strain.
    pub strain: f64,
    /// Axial stress [Pa].
    pub stress_pa: f64,
    /// Lateral strain of the middle third.
    pub lateral_strain: f64,
}

/// What the title of a compression figure says (from `compress_summary.json`).
#[derive(Debug, Clone)]
pub struct CompressLabel {
    /// The preset, if the summary names one.
    pub preset: Option<String>,
    /// Young's modulus [GPa].
    pub youngs_modulus_gpa: f64,
    /// Peak stress [MPa].
    pub strength_mpa: f64,
    /// Poisson ratio of the middle third.
    pub poisson_ratio: f64,
    /// Particles of the sample.
    pub particles: usize,
    /// Height / width of the sample, if known.
    pub height_over_width: Option<f64>,
}

/// `dem compress`'s figure: the axial stress and the lateral strain of the middle third
/// against the axial strain, Table 1's lines dashed.
pub fn draw_compress(
    curve: &[CurvePoint],
    label: &CompressLabel,
    png: &Path,
) -> Result<Vec<PathBuf>, OutputError> {
    let pts: Vec<(f64, f64)> = curve
        .iter()
        .map(|s| (100.0 * s.strain, s.stress_pa / 1e6))
        .collect();
    let lat: Vec<(f64, f64)> = curve
        .iter()
        .map(|s| (100.0 * s.strain, 100.0 * s.lateral_strain))
        .collect();
    let eps_max = pts.iter().map(|p| p.0).fold(0.0, f64::max);
    use crate::paper::table1::{STRENGTH, YOUNGS_MODULUS};
    let paper_line = vec![
        (0.0, 0.0),
        (100.0 * STRENGTH / YOUNGS_MODULUS, STRENGTH / 1e6),
    ];
    let preset = label
        .preset
        .as_ref()
        .map(|p| format!("preset {p}: "))
        .unwrap_or_default();
    let p1 = Panel {
        title: format!(
            "{preset}E = {:.2} GPa, σ_max = {:.0} MPa",
            label.youngs_modulus_gpa, label.strength_mpa
        ),
        x_label: "axial strain [%]".into(),
        y_label: "axial stress [MPa]".into(),
        series: vec![
            Series::line("DEM (this run)", pts, 0),
            Series::line(
                format!(
                    "paper: E = {} GPa up to {} MPa",
                    YOUNGS_MODULUS / 1e9,
                    STRENGTH / 1e6
                ),
                paper_line,
                1,
            )
            .with_mark(Mark::Dashed),
        ],
        ..Default::default()
    };
    let shape = label
        .height_over_width
        .map(|h| format!(", H/W = {h:.2}"))
        .unwrap_or_default();
    let p2 = Panel {
        title: format!(
            "middle third: ν = {:.3} (N = {}{shape})",
            label.poisson_ratio, label.particles
        ),
        x_label: "axial strain [%]".into(),
        y_label: "lateral strain [%]".into(),
        series: vec![
            Series::line("DEM (this run)", lat, 0),
            Series::line(
                "paper: ν = 0.2",
                vec![(0.0, 0.0), (eps_max, 0.2 * eps_max)],
                1,
            )
            .with_mark(Mark::Dashed),
        ],
        ..Default::default()
    };
    Figure::new(vec![p1, p2], 2).write_png(png)?;
    Ok(vec![png.to_path_buf()])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `dem compress` writes reads back as the record it returned.
    #[test]
    fn the_record_reads_back_as_written() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let ran = run(&CompressStudy {
            dem: DemParams::resolve(None, None).expect("the default parameters"),
            params: CompressParams {
                strain_rate: 400.0,
                ..CompressParams::default()
            },
            source: CompressSource::Lattice(vec![5, 5, 10]),
            seed: crate::DEFAULT_SEED,
            // The global pool, shared with the other tests of this process (a count builds it).
            threads: 0,
            out: dir.path().to_path_buf(),
        })
        .expect("a small compression test");
        let read = CompressRecord::read(dir.path()).expect("its record reads back");
        assert_eq!(read, ran);
        assert!(!read.series.is_empty());
    }

    /// The committed records read; those written before `strength_is_lower_bound` (and
    /// `preset`, `height_over_width`) existed do not.
    #[test]
    fn the_committed_records_read() {
        let v = Path::new(env!("CARGO_MANIFEST_DIR")).join("validation/dem");
        for d in [
            "variants/compress/offset",
            "variants/compress/bonded_hertz",
            "variants/compress/never",
            "variants/compress/threshold",
            "calibration/stretching/n2000_s1",
            "calibration/stretching/n2000_s1_literal",
            "calibration/stretching/n2000_s2",
        ] {
            let r = CompressRecord::read(&v.join(d)).expect("a committed record reads");
            assert!(!r.series.is_empty(), "{d}");
        }
        for (d, field) in [
            ("compress_rate20", "strength_is_lower_bound"),
            ("compress_rate40", "strength_is_lower_bound"),
            ("compress_random2000", "youngs_modulus_in_paper_band"),
        ] {
            let e = CompressRecord::read(&v.join(d)).expect_err("an older record");
            assert!(e.to_string().contains(field), "{d}: {e}");
        }
    }
}
