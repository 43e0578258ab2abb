//! A DEM sample: the packed spheres of the initial cuboid and the beams that glue them.
//!
//! The sample is the contract between packing/bonding (which make it) and the mechanics (which
//! consume it). Frame: the cuboid `[0, a0] × [0, b0] × [0, c0]` with `a0 ≥ b0 ≥ c0` along
//! x, y, z (docs/shape.md).
//!
//! **Sample file** (`sample.json`, written by `attrition dem pack`, read by [`Sample::read`]):
//! one compact JSON object with the fields of [`Sample`] —
//!
//! ```text
//! {"format_version":1, "seed":1, "box_sides":[a0,b0,c0], "density":3000.0,
//!  "positions":[[x,y,z],…], "radii":[r,…], "beams":[[i,j],…], "outer":[true,false,…]}
//! ```
//!
//! SI units (m, kg/m³); floats in their shortest round-trip form, parsed back exactly
//! (serde_json `float_roundtrip`), so a sample read back is bitwise the one written. About
//! 190 bytes per particle (9.4 MB at N = 50,000, written in 0.04 s). Reading checks, in
//! this order: that the file is JSON with a `format_version` equal to
//! [`SAMPLE_FORMAT_VERSION`] (else [`SampleError::Version`]), that every field is present
//! with the right type ([`SampleError::Parse`], naming the line and column and the field
//! there, e.g. `positions[5][1]` for a NaN, which JSON does not have),
//! then [`Sample::validate`]: lengths consistent, finite positive sizes, centres inside the
//! box, beams `i < j < N`, sorted and without repeats ([`SampleError::Invalid`], naming the
//! field with its index).

use crate::dem::solid::cells::CellList;
use crate::error::InputError;
use crate::math::Vec3;
use serde::{Deserialize, Serialize};

/// Version of the on-disk sample format; a file of another version is refused.
pub const SAMPLE_FORMAT_VERSION: u32 = 1;

/// The packed and bonded body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// On-disk format version ([`SAMPLE_FORMAT_VERSION`]).
    pub format_version: u32,
    /// Seed the packing was made from.
    pub seed: u64,
    /// Box sides `[a0, b0, c0]` along x, y, z \[m\].
    pub box_sides: [f64; 3],
    /// Particle density \[kg/m³\].
    pub density: f64,
    /// Sphere centres \[m\], inside the box.
    pub positions: Vec<[f64; 3]>,
    /// Sphere radii \[m\].
    pub radii: Vec<f64>,
    /// Beams as particle index pairs `i < j`, sorted.
    pub beams: Vec<[u32; 2]>,
    /// Whether each particle belongs to the initial outer layer (centre within one mean
    /// diameter of a face), for the intact surface `S0`.
    pub outer: Vec<bool>,
    /// Indices into `beams` of the beams already broken (sorted, no repeats): a residue cut
    /// out of a body hit before ([`Sample::residue`]) keeps its formerly bonded pairs, whose
    /// contact overlap is measured from `min(r_i + r_j, l0)` (docs/dem.md §4), so the residue
    /// at its reference positions holds no elastic energy. Empty for a packed sample (and
    /// left out of its file).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub broken: Vec<u32>,
}

impl Sample {
    /// The residue of this body (docs/dem.md §7): the particles `keep` (indices, ascending)
    /// at their reference positions, with the beams between two kept particles, and of those
    /// the ones broken in `broken` (one flag per beam of `self`, e.g. the state after an
    /// impact) marked broken. Beams with an end outside `keep` are dropped; the outer-layer
    /// flags travel with their particles. The order of particles and beams is kept, so the
    /// beams stay sorted.
    pub fn residue(&self, keep: &[u32], broken: &[bool]) -> Sample {
        debug_assert!(keep.windows(2).all(|w| w[0] < w[1]));
        debug_assert_eq!(broken.len(), self.beams.len());
        let mut new_index = vec![u32::MAX; self.len()];
        for (k, &i) in keep.iter().enumerate() {
            new_index[i as usize] = k as u32;
        }
        let mut beams = Vec::new();
        let mut now_broken = Vec::new();
        for (b, &[i, j]) in self.beams.iter().enumerate() {
            let (ni, nj) = (new_index[i as usize], new_index[j as usize]);
            if ni != u32::MAX && nj != u32::MAX {
                if broken[b] {
                    now_broken.push(beams.len() as u32);
                }
                beams.push([ni, nj]);
            }
        }
        let pick = |k: &u32| *k as usize;
        Sample {
            format_version: self.format_version,
            seed: self.seed,
            box_sides: self.box_sides,
            density: self.density,
            positions: keep.iter().map(|k| self.positions[pick(k)]).collect(),
            radii: keep.iter().map(|k| self.radii[pick(k)]).collect(),
            beams,
            outer: keep.iter().map(|k| self.outer[pick(k)]).collect(),
            broken: now_broken,
        }
    }

    /// A 64-bit fingerprint of the body (every field, bit for bit: FNV-1a over the
    /// little-endian bytes), as 16 hex digits: two runs made on different samples are told
    /// apart even when their files have the same name.
    pub fn fingerprint(&self) -> String {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |bytes: &[u8]| {
            for &x in bytes {
                h = (h ^ x as u64).wrapping_mul(0x0000_0100_0000_01b3);
            }
        };
        eat(&self.format_version.to_le_bytes());
        eat(&self.seed.to_le_bytes());
        eat(&self.density.to_le_bytes());
        for v in self.box_sides.iter().chain(self.positions.iter().flatten()) {
            eat(&v.to_le_bytes());
        }
        for v in &self.radii {
            eat(&v.to_le_bytes());
        }
        for v in self.beams.iter().flatten().chain(&self.broken) {
            eat(&v.to_le_bytes());
        }
        for &o in &self.outer {
            eat(&[o as u8]);
        }
        format!("{h:016x}")
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether the sample has no particles.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Centre of particle `i` as a vector \[m\].
    pub fn position(&self, i: usize) -> Vec3 {
        Vec3::from(self.positions[i])
    }

    /// Mass of particle `i` \[kg\].
    pub fn mass(&self, i: usize) -> f64 {
        let r = self.radii[i];
        self.density * 4.0 / 3.0 * std::f64::consts::PI * r * r * r
    }
}

/// Why a sample file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum SampleError {
    /// The file could not be read.
    #[error("cannot read sample file {path}: {source}")]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not a sample (not JSON, a missing field, a value of the wrong type).
    #[error("sample file {path} is corrupt: {message}")]
    Parse {
        /// The file.
        path: std::path::PathBuf,
        /// What the parser found, with the line and column.
        message: String,
    },
    /// The file was written by another format version.
    #[error("sample file {path} has format_version = {found}; this build reads format_version {expected} only (re-create the sample with `attrition dem pack`)")]
    Version {
        /// The file.
        path: std::path::PathBuf,
        /// The version in the file, as written.
        found: String,
        /// The version this build reads.
        expected: u32,
    },
    /// A field holds an inconsistent or out-of-range value.
    #[error("sample file {path}: invalid {field} = {value}: {allowed}")]
    Invalid {
        /// The file.
        path: std::path::PathBuf,
        /// The field (with the element index, e.g. `radii[17]`).
        field: String,
        /// The offending value.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// The sample could not be serialised.
    #[error("cannot serialise the sample: {0}")]
    Serialize(String),
}

fn invalid(field: impl Into<String>, value: impl std::fmt::Debug, allowed: &str) -> InputError {
    InputError::new(field, format!("{value:?}"), allowed)
}

/// Largest overlap two spheres of a sample may have, as a fraction of the sum of their radii.
/// The packer leaves at most 3.6 % ([`crate::dem::solid::pack`]); Hertz's law holds for small overlaps
/// only, and two (nearly) coincident spheres would store more energy than the impact brings
/// or stall the contact search. Bonded pairs are held to it too.
pub const MAX_OVERLAP: f64 = 0.25;

/// What `sample_summary.json` reports about a sample (computed from the sample alone).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleSummary {
    /// Sample format version.
    pub format_version: u32,
    /// Seed.
    pub seed: u64,
    /// Number of particles `N`.
    pub particles: usize,
    /// Box sides `[a0, b0, c0]` \[m\].
    pub box_sides_m: [f64; 3],
    /// Mean diameter of the sample `⟨d⟩ = mean(2 r_i)` \[m\].
    pub mean_diameter_m: f64,
    /// Nominal solid fraction `Σ V_i / (a0 b0 c0)` (spheres confined by the walls).
    pub solid_fraction: f64,
    /// Solid fraction net of pair lenses and wall caps (volume of the union inside the box).
    pub solid_fraction_net: f64,
    /// Solid fraction of the core, the region at least `2⟨d⟩` from every wall (union of the
    /// spheres counted on a grid of spacing `⟨d⟩/8`, error ≈ 1e-3); `None` if the box is too
    /// small to have a core. The walls thin the packing next to them, so the core is denser
    /// than the whole box.
    pub solid_fraction_core: Option<f64>,
    /// Overlapping pairs per particle (`2 · contacts / N`).
    pub contacts_per_particle: f64,
    /// Mean overlap of the overlapping pairs / ⟨d⟩.
    pub overlap_mean_rel: f64,
    /// Largest overlap / ⟨d⟩.
    pub overlap_max_rel: f64,
    /// Largest wall penetration / ⟨d⟩.
    pub wall_penetration_max_rel: f64,
    /// Number of beams.
    pub beams: usize,
    /// Beams per particle.
    pub beams_per_particle: f64,
    /// Particles of the initial outer layer (`S0` of the intact surface).
    pub outer_layer_particles: usize,
    /// Total mass \[kg\].
    pub mass_kg: f64,
}

impl Sample {
    /// Checks that the fields are consistent: lengths, finite positive sizes, centres inside the
    /// box, beam indices in range with `i < j`, sorted without repeats.
    pub fn validate(&self) -> Result<(), InputError> {
        if self.format_version != SAMPLE_FORMAT_VERSION {
            return Err(invalid(
                "format_version",
                self.format_version,
                &format!("must be {SAMPLE_FORMAT_VERSION}"),
            ));
        }
        for (k, s) in self.box_sides.iter().enumerate() {
            if !(s.is_finite() && *s > 0.0) {
                return Err(invalid(
                    format!("box_sides[{k}]"),
                    s,
                    "must be a finite length > 0 [m]",
                ));
            }
        }
        let n = self.positions.len();
        if n == 0 || n > u32::MAX as usize {
            return Err(invalid("positions", n, "must hold 1 to 2^32 - 1 particles"));
        }
        for (i, p) in self.positions.iter().enumerate().take(self.radii.len()) {
            for k in 0..3 {
                if !(p[k].is_finite() && p[k] >= 0.0 && p[k] <= self.box_sides[k]) {
                    return Err(invalid(
                        format!("positions[{i}]"),
                        p,
                        "every centre must be finite and inside the box [0, box_sides]",
                    ));
                }
            }
        }
        self.validate_bodies()
    }

    /// The checks every use of a sample needs, in files or in memory (a rotated body, a
    /// residue, a test's hand-made spheres; [`Sample::validate`] adds the file contract on top):
    /// one radius per particle, finite centres, radii and density `> 0`, beams `i < j < N`
    /// sorted, without repeats and between distinct centres, and no two spheres overlapping
    /// by more than [`MAX_OVERLAP`] of the sum of their radii (the error names the pair and
    /// its distance).
    pub fn validate_bodies(&self) -> Result<(), InputError> {
        let n = self.positions.len();
        if self.radii.len() != n {
            return Err(invalid(
                "radii",
                self.radii.len(),
                &format!("must have one entry per particle ({n} positions)"),
            ));
        }
        if self.outer.len() != n {
            return Err(invalid(
                "outer",
                self.outer.len(),
                &format!("must have one entry per particle ({n} positions)"),
            ));
        }
        if !(self.density.is_finite() && self.density > 0.0) {
            return Err(invalid(
                "density",
                self.density,
                "must be finite and > 0 [kg/m³]",
            ));
        }
        for (i, p) in self.positions.iter().enumerate() {
            if !p.iter().all(|v| v.is_finite()) {
                return Err(invalid(
                    format!("positions[{i}]"),
                    p,
                    "every coordinate must be finite [m]",
                ));
            }
        }
        for (i, r) in self.radii.iter().enumerate() {
            if !(r.is_finite() && *r > 0.0) {
                return Err(invalid(
                    format!("radii[{i}]"),
                    r,
                    "must be a finite radius > 0 [m]",
                ));
            }
        }
        let mut prev: Option<[u32; 2]> = None;
        for (b, e) in self.beams.iter().enumerate() {
            if !(e[0] < e[1] && (e[1] as usize) < n) {
                return Err(invalid(
                    format!("beams[{b}]"),
                    e,
                    &format!("must be a particle pair [i, j] with i < j < {n}"),
                ));
            }
            if let Some(p) = prev {
                if p >= *e {
                    return Err(invalid(
                        format!("beams[{b}]"),
                        e,
                        "beams must be sorted and without repeats",
                    ));
                }
            }
            prev = Some(*e);
        }
        let nb = self.beams.len();
        for (k, w) in self.broken.windows(2).enumerate() {
            if w[0] >= w[1] {
                return Err(invalid(
                    format!("broken[{}]", k + 1),
                    w[1],
                    "broken beams must be sorted and without repeats",
                ));
            }
        }
        if let Some(&last) = self.broken.last() {
            if last as usize >= nb {
                return Err(invalid(
                    format!("broken[{}]", self.broken.len() - 1),
                    last,
                    &format!("must be a beam index < {nb}"),
                ));
            }
        }
        self.check_overlaps()?;
        for (b, &[i, j]) in self.beams.iter().enumerate() {
            let d = (self.position(j as usize) - self.position(i as usize)).norm();
            if d.is_nan() || d <= 0.0 {
                return Err(invalid(
                    format!("beams[{b}]"),
                    [i, j],
                    &format!("a beam must join distinct centres (length {d})"),
                ));
            }
        }
        Ok(())
    }

    /// No two spheres overlap by more than [`MAX_OVERLAP`] of the sum of their radii.
    fn check_overlaps(&self) -> Result<(), InputError> {
        let x: Vec<Vec3> = (0..self.len()).map(|i| self.position(i)).collect();
        let r_max = self.radii.iter().cloned().fold(0.0, f64::max);
        let cells = CellList::build_around(&x, 2.0 * r_max, 2 * x.len() + 64);
        for i in 0..x.len() {
            let mut bad: Option<(usize, f64)> = None;
            cells.for_each_near(&x[i], |j| {
                if j > i && bad.is_none() {
                    let d = (x[j] - x[i]).norm();
                    if d < (1.0 - MAX_OVERLAP) * (self.radii[i] + self.radii[j]) {
                        bad = Some((j, d));
                    }
                }
            });
            if let Some((j, d)) = bad {
                return Err(InputError::new(
                    format!("positions[{i}], positions[{j}]"),
                    format!(
                        "centres {d:e} m apart (radii {:e}, {:e} m)",
                        self.radii[i], self.radii[j]
                    ),
                    format!(
                        "two spheres may overlap by at most {MAX_OVERLAP} of the sum of their \
                         radii (coincident or nearly coincident particles: remove one, or \
                         re-pack with `attrition dem pack`)"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The sample as compact JSON (the sample file format; floats are written in their
    /// shortest round-trip form, so reading gives back the same bits). Refuses an invalid sample.
    pub fn to_json(&self) -> Result<Vec<u8>, SampleError> {
        self.validate().map_err(|e| {
            SampleError::Serialize(format!("invalid {} = {}: {}", e.field, e.value, e.allowed))
        })?;
        let mut v = serde_json::to_vec(self).map_err(|e| SampleError::Serialize(e.to_string()))?;
        v.push(b'\n');
        Ok(v)
    }

    /// Parses and checks a sample file's content; `path` only names the file in errors.
    pub fn from_json(bytes: &[u8], path: &std::path::Path) -> Result<Sample, SampleError> {
        #[derive(Deserialize)]
        struct Probe {
            #[serde(default)]
            format_version: Option<serde_json::Value>,
        }
        let parse = |e: serde_json::Error| SampleError::Parse {
            path: path.to_path_buf(),
            message: json_error_message(bytes, &e),
        };
        let probe: Probe = serde_json::from_slice(bytes).map_err(parse)?;
        match probe.format_version {
            None => {
                return Err(SampleError::Parse {
                    path: path.to_path_buf(),
                    message: "missing field `format_version`".into(),
                })
            }
            Some(v) if v.as_u64() != Some(SAMPLE_FORMAT_VERSION as u64) => {
                return Err(SampleError::Version {
                    path: path.to_path_buf(),
                    found: v.to_string(),
                    expected: SAMPLE_FORMAT_VERSION,
                })
            }
            Some(_) => {}
        }
        let s: Sample = serde_json::from_slice(bytes).map_err(parse)?;
        s.validate().map_err(|e| SampleError::Invalid {
            path: path.to_path_buf(),
            field: e.field,
            value: e.value,
            allowed: e.allowed,
        })?;
        Ok(s)
    }

    /// Reads and checks a sample file.
    pub fn read(path: &std::path::Path) -> Result<Sample, SampleError> {
        let bytes = std::fs::read(path).map_err(|source| SampleError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_json(&bytes, path)
    }

    /// Rest length of beam `k`: the distance of its two centres in the sample \[m\].
    pub fn beam_length(&self, k: usize) -> f64 {
        let [i, j] = self.beams[k];
        (self.position(i as usize) - self.position(j as usize)).norm()
    }

    /// Number of beams of every particle.
    pub fn beams_per_particle(&self) -> Vec<u32> {
        let mut deg = vec![0u32; self.len()];
        for e in &self.beams {
            deg[e[0] as usize] += 1;
            deg[e[1] as usize] += 1;
        }
        deg
    }

    /// Total mass \[kg\].
    pub fn total_mass(&self) -> f64 {
        (0..self.len()).map(|i| self.mass(i)).sum()
    }

    /// Mean diameter `mean(2 r_i)` \[m\].
    pub fn mean_diameter(&self) -> f64 {
        2.0 * self.radii.iter().sum::<f64>() / self.radii.len().max(1) as f64
    }

    /// Volume of the box \[m³\].
    pub fn box_volume(&self) -> f64 {
        self.box_sides.iter().product()
    }

    /// Nominal solid fraction `Σ V_i / V_box`.
    pub fn solid_fraction(&self) -> f64 {
        let v: f64 = self
            .radii
            .iter()
            .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r * r * r)
            .sum();
        v / self.box_volume()
    }

    /// The summary of `sample_summary.json`.
    pub fn summary(&self) -> SampleSummary {
        let d = self.mean_diameter();
        let xs: Vec<Vec3> = self.positions.iter().map(|p| Vec3::from(*p)).collect();
        let st = crate::dem::solid::measure::packing_stats(&xs, &self.radii, self.box_sides, d);
        let n = self.len();
        let b = self.box_sides;
        let core = if b.iter().all(|&l| l > 5.0 * d) {
            let lo = Vec3::repeat(2.0 * d);
            let hi = Vec3::new(b[0], b[1], b[2]) - lo;
            Some(crate::dem::solid::measure::solid_fraction_grid(
                &xs,
                &self.radii,
                b,
                lo,
                hi,
                d / 8.0,
            ))
        } else {
            None
        };
        SampleSummary {
            format_version: self.format_version,
            seed: self.seed,
            particles: n,
            box_sides_m: self.box_sides,
            mean_diameter_m: d,
            solid_fraction: st.solid_fraction,
            solid_fraction_net: st.solid_fraction_net,
            solid_fraction_core: core,
            contacts_per_particle: st.coordination,
            overlap_mean_rel: st.overlap_mean,
            overlap_max_rel: st.overlap_max,
            wall_penetration_max_rel: st.wall_penetration_max,
            beams: self.beams.len(),
            beams_per_particle: self.beams.len() as f64 / n.max(1) as f64,
            outer_layer_particles: self.outer.iter().filter(|&&o| o).count(),
            mass_kg: self.total_mass(),
        }
    }
}

/// serde_json's message with the field it is in (`positions[5][1]`) and, for a syntax error,
/// the text found there: serde_json names only the line and column, which in a one-line
/// sample file of megabytes does not say where to look, and it reports a NaN (which JSON
/// does not have) as "expected value".
fn json_error_message(bytes: &[u8], e: &serde_json::Error) -> String {
    let mut msg = e.to_string();
    if e.line() == 0 {
        return msg;
    }
    // serde_json counts lines and columns (bytes) from 1; the column is the offending byte.
    let line_start = if e.line() == 1 {
        0
    } else {
        bytes
            .iter()
            .enumerate()
            .filter(|(_, &b)| b == b'\n')
            .nth(e.line() - 2)
            .map_or(bytes.len(), |(i, _)| i + 1)
    };
    let offset = (line_start + e.column().saturating_sub(1)).min(bytes.len());
    let field = json_path_at(bytes, offset);
    if !field.is_empty() {
        msg.push_str(&format!(", in {field}"));
    }
    match e.classify() {
        serde_json::error::Category::Syntax => {
            let token: String = String::from_utf8_lossy(&bytes[offset..])
                .chars()
                .take_while(|c| !matches!(c, ',' | ']' | '}' | ':') && !c.is_whitespace())
                .take(24)
                .collect();
            if !token.is_empty() {
                let bare = token.trim_start_matches(['+', '-']).to_ascii_lowercase();
                if matches!(bare.as_str(), "nan" | "inf" | "infinity") {
                    msg.push_str(&format!(
                        " (found `{token}`: JSON has no NaN or Infinity; every number must be finite)"
                    ));
                } else {
                    msg.push_str(&format!(" (found `{token}`)"));
                }
            }
        }
        serde_json::error::Category::Eof => {
            msg.push_str(" (the file ends there: is it truncated?)")
        }
        _ => {}
    }
    msg
}

/// The field of the JSON document `bytes` that byte `offset` lies in, as a path such as
/// `positions[5][1]` (empty at the top level). Scans the text before `offset` for brackets,
/// commas and object keys; the document need not be valid after `offset`.
fn json_path_at(bytes: &[u8], offset: usize) -> String {
    enum Frame {
        Object { key: Option<String>, want_key: bool },
        Array(usize),
    }
    let end = offset.min(bytes.len());
    let mut stack: Vec<Frame> = Vec::new();
    let mut i = 0;
    while i < end {
        match bytes[i] {
            b'"' => {
                let start = i + 1;
                i += 1;
                while i < end && bytes[i] != b'"' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
                if i >= end {
                    break;
                }
                if let Some(Frame::Object { key, want_key }) = stack.last_mut() {
                    if *want_key {
                        *key = Some(String::from_utf8_lossy(&bytes[start..i]).into_owned());
                        *want_key = false;
                    }
                }
            }
            b'{' => stack.push(Frame::Object {
                key: None,
                want_key: true,
            }),
            b'[' => stack.push(Frame::Array(0)),
            b'}' | b']' => {
                stack.pop();
            }
            b',' => match stack.last_mut() {
                Some(Frame::Array(n)) => *n += 1,
                Some(Frame::Object { want_key, .. }) => *want_key = true,
                None => {}
            },
            _ => {}
        }
        i += 1;
    }
    let mut path = String::new();
    for f in &stack {
        match f {
            Frame::Object { key: Some(k), .. } => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
            }
            Frame::Object { key: None, .. } => {}
            Frame::Array(n) => path.push_str(&format!("[{n}]")),
        }
    }
    path
}

#[cfg(test)]
mod parse_tests {
    use super::*;

    #[test]
    fn the_field_of_a_json_error_is_named() {
        let text = br#"{"a":1,"positions":[[0,1,2],[3,NaN,5]],"b":{"c":[7,8]}}"#;
        let at = |pat: &[u8]| text.windows(pat.len()).position(|w| w == pat).unwrap();
        assert_eq!(json_path_at(text, at(b"NaN")), "positions[1][1]");
        assert_eq!(json_path_at(text, at(b"8]")), "b.c[1]");
        assert_eq!(json_path_at(text, at(b"1,\"pos")), "a");
        assert_eq!(json_path_at(text, 0), "");
        let e = serde_json::from_slice::<serde_json::Value>(text).unwrap_err();
        let m = json_error_message(text, &e);
        assert!(m.contains("line 1 column"), "{m}");
        assert!(
            m.contains("in positions[1][1] (found `NaN`: JSON has no NaN"),
            "{m}"
        );
        let cut = &text[..at(b"NaN") + 1];
        let e = serde_json::from_slice::<serde_json::Value>(cut).unwrap_err();
        assert!(json_error_message(cut, &e).contains("positions[1][1]"));
    }
}
