//! Parameters of the bonded-particle DEM (docs/dem.md, Table 1 of Pál, Domokos, Kun,
//! *Sci. Rep.* 11, 2021), nested by concern: particle material, beams, contacts, wall, time.
//!
//! Every field documents its meaning, unit, default and allowed range; derived quantities
//! (effective moduli, beam section properties, the bending threshold in radians) are methods,
//! never stored. [`DemParams::validate`] names the first offending field. A TOML file with
//! an unknown key is refused by serde (`deny_unknown_fields`).
//!
//! **Defaults** (today's model, since issue 22; docs/dem.md): the `paper` preset, Table 1
//! with calibrated beams (`radius_factor` 0.62, `E^b` = 10.8 GPa: the virtual compression test
//! on a tall sample reproduces Table 1's E and ν, validation/dem/RESULTS.md §7; the paper does
//! not give the beam section); the `offset` breaking rule ([`CompressedBending::Offset`]): the
//! paper's `(ε/ε_th)² + max(Θ_i,Θ_j)/Θ_th ≥ 1` while a beam is stretched, and
//! `max(0, Θ/Θ_th + ε/ε_th) ≥ 1` while it is shortened (axial compression offsets the bending
//! fibre tension); and the `healed` residue ([`ResidueBeams::Healed`]: every beam of the
//! initial sample between the residue's particles is restored before the next impact). The
//! model before issue 22 (the bending term counted whatever the strain, `breaks`, and a
//! `damaged` residue) is `validation/dem/variants/stock.toml`. **Presets** ([`Preset`]):
//! `paper` ([`DemParams::default`]) and `table1-beams` (beam section = particle section,
//! `E^b` = 6 GPa). The literal signed rule is `[beam] compression_breaks = true`. A parameter
//! file overrides the fields it names on top of the preset ([`DemParams::resolve`]); the
//! resolved set records the preset it started from.
//!
//! Effective Hertz modulus of two bodies (Johnson, *Contact Mechanics*, 1985, eq. 4.22):
//! `1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂`.

use crate::error::{require_non_negative, require_poisson, require_positive, InputError};
use crate::paper::table1;
use serde::{Deserialize, Serialize};

mod file;

/// A named starting set of DEM parameters (`--preset`, or `preset = "…"` in a parameter file).
///
/// The presets differ only in the beams' section and modulus; both break beams by today's
/// rule, [`BeamParams::compressed_bending`] = `offset` (with
/// [`BeamParams::compression_breaks`] = `false`), and both heal the residue.
/// Measured with the compression test (`attrition dem compress`, strain rate 20 s⁻¹, beam
/// damping 0.1, glued platens, seed 1 unless said; `validation/dem/calibration/run.sh presets
/// presetsbig`, validation/dem/RESULTS.md §7.6) against
/// Table 1's E = 7.4 ± 0.5 GPa, ν = 0.2, strength 110 MPa.
///
/// Earlier names, still read (old parameter files and `params.toml` records name them):
/// `calibrated` is `paper`, `table1` is `table1-beams`. A resolved `params.toml` lists every
/// field, the rule included, so an old record reproduces its run exactly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Preset {
    /// The default: Table 1 with calibrated beams, `beam.radius_factor` = 0.62,
    /// `beam.modulus` = 10.8 GPa (the paper does not give the beam section;
    /// `E ≈ E^b (1.59 rf² + 0.85 rf⁴)` fixes E, the transverse/axial stiffness ratio ∝ rf² fixes
    /// ν), so that the
    /// model solid has Table 1's macroscopic properties. `attrition dem compress --preset
    /// paper --particles 2000` (tall 1:1:2 sample) gave, with the literal rule,
    /// E = 7.45 GPa, ν = 0.199, strength 104 MPa (`--seed 2`: 7.51, 0.199, 109);
    /// `--particles 12000` 7.11 GPa, 0.192, 105 MPa; the stretching-only rule is in
    /// validation/dem/RESULTS.md §7.7; under the default `offset` rule E = 7.414 GPa, ν = 0.199,
    /// and no failure within 5 % strain (σ_c > 369 MPa; validation/dem/variants/RESULTS.md,
    /// "Calibration under the new rules"). Critical step ≈ 1.9e-7 s (the paper ran 1e-7 s).
    #[default]
    #[serde(rename = "paper", alias = "calibrated")]
    Paper,
    /// Table 1's beams taken literally (docs/dem.md §3): beam section = the particle section
    /// (`radius_factor` 1), `E^b` = 6 GPa. It gives a solid about twice as stiff and strong as
    /// Table 1's: `attrition dem compress --preset table1-beams --particles 2000` (tall 1:1:2
    /// sample, literal rule) E = 13.8 GPa, ν = 0.091, strength 207 MPa (N = 12,000: 13.3 GPa,
    /// 0.087, 206 MPa); on the squat impact sample (`--sample-shape impact`) 14.7 GPa, 0.053,
    /// 228 MPa. Critical step ≈ 9.8e-8 s (below the paper's 1e-7 s).
    #[serde(rename = "table1-beams", alias = "table1")]
    Table1Beams,
}

impl Preset {
    /// Every preset, in the order of the help text.
    pub const ALL: [Preset; 2] = [Preset::Paper, Preset::Table1Beams];

    /// The name used on the command line and in parameter files.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::Table1Beams => "table1-beams",
        }
    }

    /// Earlier names still accepted: (alias, preset).
    const ALIASES: [(&'static str, Preset); 2] = [
        ("calibrated", Preset::Paper),
        ("table1", Preset::Table1Beams),
    ];

    /// The preset called `name` (or an earlier name of it); the error names `field`, the value
    /// and the allowed names.
    pub fn from_name(field: &str, name: &str) -> Result<Self, InputError> {
        Self::ALL
            .into_iter()
            .find(|p| p.name() == name)
            .or_else(|| {
                Self::ALIASES
                    .into_iter()
                    .find(|(a, _)| *a == name)
                    .map(|(_, p)| p)
            })
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|p| p.name()).collect();
                InputError::new(
                    field,
                    name,
                    format!(
                        "must be one of the presets {} (earlier names: calibrated = paper, table1 = table1-beams)",
                        names.join(", ")
                    ),
                )
            })
    }

    /// The parameters of the preset (valid by construction).
    pub fn params(self) -> DemParams {
        match self {
            Preset::Paper => DemParams::default(),
            Preset::Table1Beams => DemParams {
                preset: Preset::Table1Beams,
                beam: BeamParams {
                    radius_factor: 1.0,
                    modulus: table1::BEAM_MODULUS,
                    ..BeamParams::default()
                },
                ..DemParams::default()
            },
        }
    }
}

impl std::fmt::Display for Preset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// All parameters of a DEM run.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DemParams {
    /// The preset the values started from (a record: the values below are what runs).
    /// Default `paper`. In a parameter file read by [`DemParams::resolve`] it selects the
    /// starting values that the file's other fields override.
    pub preset: Preset,
    /// Particle material (Hertz contacts between particles).
    pub material: MaterialParams,
    /// Cohesive beams along bonded pairs.
    pub beam: BeamParams,
    /// Contacts between particles without an intact beam.
    pub contact: ContactParams,
    /// The wall `z = 0`.
    pub wall: WallParams,
    /// Time stepping and neighbour search.
    pub time: TimeParams,
    /// How an impact sequence forms the next body from a residue.
    pub sequence: SequenceRules,
}

/// How an impact sequence forms the next body ([`crate::dem::sequence`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SequenceRules {
    /// The residue's beams (docs/dem.md §7; the paper: the residue "is replaced by its
    /// counterpart cut out of the initial sample, to ensure an undeformed, relaxed initial
    /// state", which allows both): `healed` (default since issue 22) restores every beam of
    /// the initial sample between the residue's particles before the next impact; `damaged`
    /// (the default before) keeps only the beams that survived every impact so far. With the
    /// `offset` break rule the healed residue levels off below `v_c` and the damaged one keeps
    /// abrading (validation/dem/variants/RESULTS.md).
    pub residue: ResidueBeams,
}

/// The residue's beams ([`SequenceRules::residue`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ResidueBeams {
    /// Broken beams stay broken.
    Damaged,
    /// Every beam of the initial sample between the residue's particles is restored (default).
    #[default]
    Healed,
}

/// Elastic constants of the particles (the density is carried by the sample).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MaterialParams {
    /// Young's modulus of the particles `E^p` in Hertz contacts \[Pa\]. Default 3e9
    /// (Table 1). Range: > 0.
    pub modulus: f64,
    /// Poisson ratio of the particles `ν^p`, used only in the effective Hertz modulus `E*`.
    /// The paper is silent; default 0.25 (a typical rock-forming mineral value; it changes
    /// `E*` by `1/(1 − ν²)` = 6.7 % against ν = 0). Range: (−1, 0.5).
    pub poisson: f64,
}

impl Default for MaterialParams {
    fn default() -> Self {
        Self {
            modulus: table1::PARTICLE_MODULUS,
            poisson: 0.25,
        }
    }
}

/// Euler–Bernoulli beams glueing bonded particles, and their breaking rule: by default
/// `(ε/ε_th)² + max(Θ_i, Θ_j)/Θ_th ≥ 1` while stretched and `Θ/Θ_th + ε/ε_th ≥ 1` while
/// shortened (see [`BeamParams::compressed_bending`], [`BeamParams::compression_breaks`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BeamParams {
    /// Young's modulus of the beam material `E^b` \[Pa\]. Default 10.8e9, calibrated with
    /// `radius_factor` so that the solid has Table 1's E, ν, strength (the `paper` preset;
    /// Table 1's own 6e9 with `radius_factor` 1 is the `table1-beams` preset). Range: > 0.
    pub modulus: f64,
    /// Poisson ratio of the beam material `ν^b`; gives the shear modulus
    /// `G = E^b / (2(1 + ν^b))` of the torsional stiffness `GJ/l0`. The paper is silent;
    /// default 0.3 (as in the LAMMPS/YADE peer runs). Range: (−1, 0.5).
    pub poisson: f64,
    /// Beam cross-section radius as a multiple of the pair's mean particle radius
    /// `r_b = radius_factor · (r_i + r_j)/2`; the section is the circle of radius `r_b`
    /// (area `π r_b²`, second moment `π r_b⁴/4`, polar moment `π r_b⁴/2`). Default
    /// 0.62 (the `paper` preset; 1, beam section = particle section, is `table1-beams`).
    /// Range: > 0.
    pub radius_factor: f64,
    /// Breaking strain `ε_th` (dimensionless). Default 0.02 (Table 1). Range: > 0.
    pub strain_threshold: f64,
    /// Breaking bending angle `Θ_th` \[degrees\]. Default 3 (Table 1). Range: > 0.
    pub bending_threshold_deg: f64,
    /// Axial viscous damping of the beams as a fraction of critical damping of the axial
    /// spring with the pair's reduced mass, `c = 2 ζ √(m* EA/l0)`, acting on the relative
    /// velocity along the chord only (so it conserves linear and angular momentum). The paper
    /// is silent; default 0 (no beam damping). Range: ≥ 0.
    pub damping_ratio: f64,
    /// Whether a compressive strain counts in the axial term of the breaking rule. `false`
    /// (default, docs/dem.md §3): the axial term counts elongation only, `(max(ε, 0)/ε_th)²`,
    /// as the paper says ("the breaking condition takes into account the stretching and
    /// shearing of particle contacts"); how a shortened beam breaks by bending is then
    /// [`BeamParams::compressed_bending`] (default `offset`). `true`: the literal signed
    /// reading, `(ε/ε_th)² + max(Θ_i, Θ_j)/Θ_th`, so a beam shortened by `ε_th` breaks too (the
    /// default before issue 10; validation/dem/va/RESULTS.md: it is what made `v_a/v_f` four
    /// times smaller than the paper's); it allows only the `breaks` bending rule.
    pub compression_breaks: bool,
    /// How a compressed beam (`ε < 0`) can break by bending (issue 22: with `breaks` the
    /// beams under the contact break compressed, by bending, at every impact):
    /// * `breaks` (the default before issue 22): the bending term counts whatever the strain,
    ///   `ρ = (max(ε,0)/ε_th)² + Θ/Θ_th` (the paper's rule read literally for the bending term);
    /// * `never`: a compressed beam never breaks (`ρ = 0` while `ε < 0`);
    /// * `offset` (default): axial compression offsets bending tension, as in a real beam whose
    ///   extreme fibre strain is `ε + r κ` (Potyondy & Cundall 2004's parallel bond; LAMMPS
    ///   `bpm/rotational`'s signed axial term), written in the paper's thresholds:
    ///   `ρ = max(0, Θ/Θ_th + ε/ε_th)` while `ε < 0`, the paper's rule for `ε ≥ 0` (so it is
    ///   continuous at `ε = 0`, and pure stretching and pure bending break at `ε_th`, `Θ_th`).
    ///   A beam shortened by `|ε|` breaks at `Θ ≥ Θ_th (1 + |ε|/ε_th)`.
    ///
    /// * `threshold`: a compressed beam breaks by bending at its own, larger threshold,
    ///   `ρ = Θ / (f Θ_th)` while `ε < 0`, `f` = `compressed_threshold_factor` (a separate
    ///   compressive threshold, as rock is several times stronger in compression).
    ///
    /// `never`, `offset` and `threshold` need `compression_breaks = false`.
    pub compressed_bending: CompressedBending,
    /// `f`, the factor on `Θ_th` for a compressed beam under `compressed_bending =
    /// "threshold"` (dimensionless; unused by the other rules). Default 3. Range: ≥ 1.
    pub compressed_threshold_factor: f64,
}

/// How a compressed beam can break by bending ([`BeamParams::compressed_bending`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CompressedBending {
    /// The bending term counts whatever the strain (the rule before issue 22).
    Breaks,
    /// A compressed beam never breaks.
    Never,
    /// Axial compression offsets bending: `max(0, Θ/Θ_th + ε/ε_th)` while `ε < 0` (default).
    #[default]
    Offset,
    /// A compressed beam breaks by bending at `f Θ_th`.
    Threshold,
}

impl CompressedBending {
    /// The name in parameter files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Breaks => "breaks",
            Self::Never => "never",
            Self::Offset => "offset",
            Self::Threshold => "threshold",
        }
    }
}

impl Default for BeamParams {
    fn default() -> Self {
        Self {
            modulus: 10.8e9,
            poisson: 0.3,
            radius_factor: 0.62,
            strain_threshold: table1::STRAIN_THRESHOLD,
            bending_threshold_deg: table1::BENDING_THRESHOLD_DEG,
            damping_ratio: 0.0,
            compression_breaks: false,
            compressed_bending: CompressedBending::Offset,
            compressed_threshold_factor: 3.0,
        }
    }
}

impl BeamParams {
    /// Shear modulus `G = E / (2(1 + ν))` \[Pa\].
    pub fn shear_modulus(&self) -> f64 {
        self.modulus / (2.0 * (1.0 + self.poisson))
    }

    /// Bending threshold `Θ_th` in radians.
    pub fn bending_threshold(&self) -> f64 {
        self.bending_threshold_deg.to_radians()
    }

    /// Beam radius for particles of radii `ri`, `rj` \[m\].
    pub fn beam_radius(&self, ri: f64, rj: f64) -> f64 {
        self.radius_factor * 0.5 * (ri + rj)
    }
}

/// Hertz contacts between particles that are not held by an intact beam.
///
/// Damping model (the paper prints `γ_n = 0.25`, `γ_t = 0.05` with unit "s⁻¹"; a rate of
/// 0.25 s⁻¹ would do nothing in a contact lasting microseconds, so we read them as
/// dimensionless damping ratios, as YADE's Hertz–Mindlin `betan`/`betas` do): the normal
/// dashpot is `c_n = 2 γ_n √(m* k_n)` with the current tangent stiffness
/// `k_n = dF/dδ = 2 E* √(R* δ)` and the reduced mass `m*`. Because `c_n ∝ δ^{1/4}`, the
/// coefficient of restitution depends on `γ_n` only, not on the impact velocity
/// (Tsuji et al., *Powder Technol.* 71, 1992). The normal force is clamped at zero (no
/// attraction). Tangentially there is no spring: a viscous force `c_t v_t` with
/// `c_t = 2 γ_t √(m* k_n)` capped by Coulomb's `μ F_n`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ContactParams {
    /// Coulomb friction coefficient `μ` (particle–particle and particle–wall). Default 1
    /// (Table 1). Range: ≥ 0.
    pub friction: f64,
    /// Normal damping ratio `γ_n` (dimensionless, fraction of critical damping). Default 0.25
    /// (Table 1). Range: [0, 1).
    pub damping_normal: f64,
    /// Tangential damping ratio `γ_t` (dimensionless). Default 0.05 (Table 1). Range: ≥ 0.
    pub damping_tangential: f64,
    /// How `γ_n`, `γ_t` are read: `ratio` (default: fractions of critical damping,
    /// `c = 2γ√(m* k_n)`) or `rate` (Table 1's unit s⁻¹ taken literally: `c = γ m*`, the
    /// LAMMPS `pair gran` convention, `F = −γ m* v`; at 0.25 s⁻¹ practically no damping).
    pub damping: ContactDamping,
    /// The tangential law ([`crate::dem::dynamics::contact::tangential`]): `viscous`
    /// (default: `c_t v_t` capped by `μ F_n`, no spring, so μ hardly ever acts) or
    /// `spring` (Cundall–Strack spring `k_t` with the Coulomb cap, history per contact).
    pub tangential: Tangential,
    /// `k_t/k_n` of the tangential spring, `k_n = 2E*√(R*δ)` the tangent normal stiffness.
    /// Absent (default): Mindlin's ratio for like spheres, `2(1 − ν^p)/(2 − ν^p)` (0.857 for
    /// ν^p = 0.25; Johnson §7.2). Range: > 0.
    pub tangential_stiffness_ratio: Option<f64>,
    /// Whether the contact law also acts between two spheres still joined by an intact beam
    /// when they overlap (`r_i + r_j`, or the rest length if shorter, as for a formerly
    /// bonded pair): `false` (default) leaves a bonded pair to its beam alone (Carmona et al.,
    /// Phys. Rev. E 77, 051302 (2008): beams between bonded neighbours, Hertz between the
    /// others); `true` adds the Hertz repulsion (with its damping and tangential law) on top
    /// of the beam, so a compressed beam is helped by the spheres' own elasticity.
    pub bonded_hertz: bool,
}

/// The tangential law of the contacts (`[contact] tangential`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Tangential {
    /// Viscous friction without a spring, capped by Coulomb.
    #[default]
    Viscous,
    /// Cundall–Strack spring with the Coulomb cap (history per contact).
    Spring,
}

impl Tangential {
    /// The name in parameter files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Viscous => "viscous",
            Self::Spring => "spring",
        }
    }
}

/// How the contact damping constants are read ([`ContactParams::damping`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactDamping {
    /// Damping ratios (fractions of critical).
    #[default]
    Ratio,
    /// Rates \[1/s\], `c = γ m*`.
    Rate,
}

impl Default for ContactParams {
    fn default() -> Self {
        Self {
            friction: table1::FRICTION,
            damping_normal: table1::DAMPING_NORMAL,
            damping_tangential: table1::DAMPING_TANGENTIAL,
            damping: ContactDamping::Ratio,
            tangential: Default::default(),
            tangential_stiffness_ratio: None,
            bonded_hertz: false,
        }
    }
}

/// The rigid wall `z = 0` (particles live in `z > 0`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WallParams {
    /// Whether the wall exists. Default true.
    pub enabled: bool,
    /// Young's modulus of the wall `E^w` \[Pa\]. Default 7e10 (Table 1). Range: > 0.
    pub modulus: f64,
    /// Poisson ratio of the wall. The paper is silent; default 0.22 (soda-lime glass, whose
    /// modulus is the 70 GPa of Table 1). Range: (−1, 0.5).
    pub poisson: f64,
    /// The modulus of the sphere–wall Hertz law: `combined` (default: `E*` of the particle and
    /// the wall, Johnson eq. 4.22) or `wall` (Table 1's `E^w` alone, as if the wall's modulus
    /// were the contact's).
    pub hertz_modulus: WallModulus,
}

/// The modulus of the sphere–wall contact ([`WallParams::hertz_modulus`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WallModulus {
    /// `E*` of particle and wall.
    #[default]
    Combined,
    /// `E^w` alone.
    Wall,
}

impl Default for WallParams {
    fn default() -> Self {
        Self {
            enabled: true,
            modulus: table1::WALL_MODULUS,
            poisson: 0.22,
            hertz_modulus: WallModulus::Combined,
        }
    }
}

/// Time stepping and neighbour search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TimeParams {
    /// Time step \[s\]. Absent (default): `dt_fraction` × the critical step estimated from
    /// the sample's beam network. A step above the estimate is refused. Range: > 0.
    pub dt: Option<f64>,
    /// Fraction of the critical step used when `dt` is absent. Default 0.5 (the estimate
    /// covers the beam network only; Hertz contacts and damping lower the real limit a
    /// little, see validation/dem/RESULTS.md). Range: (0, 1].
    pub dt_fraction: f64,
    /// Neighbour-list skin as a multiple of the mean particle radius; the list is rebuilt
    /// when some particle has moved by more than half the skin relative to a common
    /// translation of all particles ([`crate::dem::dynamics::neighbor::NeighborList::needs_rebuild`]).
    /// Default 1.0: a tumbling body after an impact otherwise rebuilds every few steps
    /// (2,000-particle impact, 1 thread, CPU time: 50 m/s 4.47 / 3.53 / 3.31 s and, 2 threads,
    /// 280 m/s 30.1 / 17.9 / 16.7 s for skins 0.3 / 0.6 / 1.0; the same fragments). Does not
    /// change the physics, only which candidate pairs are tested. Range: > 0.
    pub skin_factor: f64,
    /// Arithmetic of the beam law: `"f64"` (default) or `"mixed"` (the law in f32 on
    /// departures from the rest state formed in f64, eight beams per AVX2 instruction;
    /// positions, velocities and sums stay f64: [`crate::dem::solid::beam_law_mixed`], its
    /// tolerance stated there and in validation/perf/RESULTS.md). Only the SIMD chunk law
    /// has a mixed form: beams the scalar law handles (large angles, beam damping) stay f64.
    pub precision: Precision,
}

/// The arithmetic of the beam law ([`TimeParams::precision`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// Every quantity in f64 (default).
    #[default]
    F64,
    /// The chunk law in f32 on relative quantities formed in f64.
    Mixed,
}

impl Default for TimeParams {
    fn default() -> Self {
        Self {
            dt: None,
            dt_fraction: 0.5,
            skin_factor: 1.0,
            precision: Precision::F64,
        }
    }
}

/// Effective modulus `E*` of two elastic bodies \[Pa\].
pub fn effective_modulus(e1: f64, nu1: f64, e2: f64, nu2: f64) -> f64 {
    1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2)
}

impl DemParams {
    /// Checks every field; the error names the first one out of range and its value.
    pub fn validate(&self) -> Result<(), InputError> {
        let m = &self.material;
        require_positive("material.modulus", m.modulus)?;
        require_poisson("material.poisson", m.poisson)?;
        let b = &self.beam;
        require_positive("beam.modulus", b.modulus)?;
        require_poisson("beam.poisson", b.poisson)?;
        require_positive("beam.radius_factor", b.radius_factor)?;
        require_positive("beam.strain_threshold", b.strain_threshold)?;
        require_positive("beam.bending_threshold_deg", b.bending_threshold_deg)?;
        require_non_negative("beam.damping_ratio", b.damping_ratio)?;
        if b.compression_breaks && b.compressed_bending != CompressedBending::Breaks {
            return Err(InputError::new(
                "beam.compressed_bending",
                b.compressed_bending.name(),
                "must be \"breaks\" when beam.compression_breaks = true (the signed axial term \
                 already breaks a compressed beam); set compression_breaks = false to use \
                 \"never\", \"offset\" or \"threshold\"",
            ));
        }
        if !(b.compressed_threshold_factor.is_finite() && b.compressed_threshold_factor >= 1.0) {
            return Err(InputError::new(
                "beam.compressed_threshold_factor",
                b.compressed_threshold_factor,
                "must be a finite factor >= 1 on the bending threshold of a compressed beam",
            ));
        }
        let c = &self.contact;
        require_non_negative("contact.friction", c.friction)?;
        require_non_negative("contact.damping_normal", c.damping_normal)?;
        if c.damping_normal >= 1.0 && c.damping == ContactDamping::Ratio {
            return Err(InputError::new(
                "contact.damping_normal",
                c.damping_normal,
                "a damping ratio must lie in [0, 1) (1 is critical: no rebound)",
            ));
        }
        require_non_negative("contact.damping_tangential", c.damping_tangential)?;
        if let Some(k) = c.tangential_stiffness_ratio {
            require_positive("contact.tangential_stiffness_ratio", k)?;
            // Read only by the spring law: with the viscous one it was ignored without a word.
            if c.tangential != Tangential::Spring {
                return Err(InputError::new(
                    "contact.tangential_stiffness_ratio",
                    k,
                    format!(
                        "is read only by the tangential = \"spring\" law, and contact.tangential \
                         = \"{}\": set tangential = \"spring\", or drop the ratio",
                        c.tangential.name()
                    ),
                ));
            }
        }
        let w = &self.wall;
        require_positive("wall.modulus", w.modulus)?;
        require_poisson("wall.poisson", w.poisson)?;
        let t = &self.time;
        if let Some(dt) = t.dt {
            require_positive("time.dt", dt)?;
        }
        crate::error::require_fraction("time.dt_fraction", t.dt_fraction)?;
        require_positive("time.skin_factor", t.skin_factor)?;
        Ok(())
    }

    /// Effective Hertz modulus of two particles `E*` \[Pa\].
    pub fn particle_effective_modulus(&self) -> f64 {
        let m = &self.material;
        effective_modulus(m.modulus, m.poisson, m.modulus, m.poisson)
    }

    /// Effective Hertz modulus of a particle on the wall `E*` \[Pa\] (the combined one, or
    /// the wall's `E^w` alone: [`WallParams::hertz_modulus`]).
    pub fn wall_effective_modulus(&self) -> f64 {
        let m = &self.material;
        match self.wall.hertz_modulus {
            WallModulus::Combined => {
                effective_modulus(m.modulus, m.poisson, self.wall.modulus, self.wall.poisson)
            }
            WallModulus::Wall => self.wall.modulus,
        }
    }

    /// `k_t/k_n` of the tangential spring ([`ContactParams::tangential_stiffness_ratio`]).
    pub fn tangential_stiffness_ratio(&self) -> f64 {
        let nu = self.material.poisson;
        self.contact
            .tangential_stiffness_ratio
            .unwrap_or(2.0 * (1.0 - nu) / (2.0 - nu))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_paper_solid_offset_rule_healed_residue_and_valid() {
        let p = DemParams::default();
        p.validate().unwrap();
        assert_eq!(p.preset, Preset::Paper);
        assert_eq!(p.beam.modulus, 10.8e9);
        assert_eq!(p.beam.radius_factor, 0.62);
        assert!(!p.beam.compression_breaks);
        assert_eq!(p.beam.compressed_bending, CompressedBending::Offset);
        assert_eq!(p.sequence.residue, ResidueBeams::Healed);
        assert_eq!(p.beam.strain_threshold, 0.02);
        assert_eq!(p.beam.bending_threshold_deg, 3.0);
        assert_eq!(p.material.modulus, 3e9);
        assert_eq!(p.wall.modulus, 70e9);
        // E* of two equal spheres = E / (2 (1 - ν²)).
        let e = p.particle_effective_modulus();
        assert!((e - 3e9 / (2.0 * (1.0 - 0.0625))).abs() < 1e-3);
    }

    #[test]
    fn presets_differ_only_in_the_documented_beam_fields() {
        assert_eq!(DemParams::preset("paper").unwrap(), DemParams::default());
        let t = DemParams::preset("table1-beams").unwrap();
        t.validate().unwrap();
        assert_eq!(t.beam.radius_factor, 1.0);
        assert_eq!(t.beam.modulus, 6e9);
        assert!(!t.beam.compression_breaks);
        let mut back = t.clone();
        back.preset = Preset::Paper;
        back.beam.radius_factor = 0.62;
        back.beam.modulus = 10.8e9;
        assert_eq!(back, DemParams::default());
        // The earlier names still read, as the presets they became.
        assert_eq!(
            DemParams::preset("calibrated").unwrap(),
            DemParams::default()
        );
        assert_eq!(DemParams::preset("table1").unwrap(), t);
        let old: DemParams = toml::from_str("preset = \"table1\"\n").unwrap();
        assert_eq!(old.preset, Preset::Table1Beams);
        let e = DemParams::preset("table2").unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("preset") && text.contains("table2") && text.contains("table1-beams"),
            "{text}"
        );
    }

    #[test]
    fn a_file_overrides_only_the_fields_it_names_over_the_preset() {
        let text = "[beam]\nmodulus = 7e9\n";
        let p = DemParams::resolve(Some(Preset::Table1Beams), Some(text)).unwrap();
        assert_eq!(p.preset, Preset::Table1Beams);
        assert_eq!(p.beam.modulus, 7e9);
        assert_eq!(p.beam.radius_factor, 1.0);
        let q = DemParams::from_toml_str("preset = \"table1-beams\"\n").unwrap();
        assert_eq!(q, Preset::Table1Beams.params());
        let e = DemParams::resolve(Some(Preset::Paper), Some("preset = \"table1-beams\"\n"))
            .unwrap_err();
        assert!(e.to_string().contains("paper"), "{e}");
        // A resolved set written out reads back to itself whatever the preset argument.
        let written = toml::to_string(&p).unwrap();
        assert_eq!(DemParams::from_toml_str(&written).unwrap(), p);
    }

    #[test]
    fn toml_roundtrip_and_unknown_field() {
        let p = DemParams::default();
        let text = toml::to_string(&p).unwrap();
        assert_eq!(DemParams::from_toml_str(&text).unwrap(), p);
        let e = DemParams::from_toml_str("[beam]\nmodulus = 6e9\nstiffnes = 1\n").unwrap_err();
        assert!(e.value.contains("stiffnes"), "{e}");
    }
}
