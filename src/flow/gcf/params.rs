//! The parameters of a Gauss-curvature-flow run, by scheme: what every run needs
//! ([`GcfParams`]: the body, the scheme, where to stop, a fixed step), what only the polytope
//! scheme reads ([`PolytopeParams`]: its normal set, its start, its adaptive step, the power
//! `P` of `V = K^P`) and what only the mesh reads ([`MeshParams`]). Each scheme reads the
//! common fields and its own struct (`p.polytope`, `p.mesh`), never the other's; a new scheme
//! adds its struct here and its keys to the file record.
//!
//! The file (`params.toml` of `attrition gcf`) stays flat, in the
//! order it always had (`cuboid, polytope, scheme, normals, …, mesh_subdivisions, mesh_cfl`), so
//! every committed run reads and regenerates byte for byte; an unknown key is refused.
//! Lengths are dimensionless (units of the body), time in the matching unit (`V = K` with unit
//! constant).

use super::normals::FaceShare;
use super::polytope;
use crate::error::{require_open_interval, require_positive, InputError};
use serde::{Deserialize, Serialize};

/// Which discretisation of `V = K`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Scheme {
    /// Fixed-normal polytope, linearly implicit (the default).
    #[default]
    Polytope,
    /// Vertex mesh with the angle-defect curvature, explicit.
    Mesh,
}

impl Scheme {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Polytope => "polytope",
            Scheme::Mesh => "mesh",
        }
    }
}

/// Parameters of a Gauss-curvature-flow run (file keys in brackets where they differ).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "File", into = "File")]
pub struct GcfParams {
    /// Sides of the initial cuboid along x, y, z. Default `[1.4, 1.2, 1.0]`; each `> 0`.
    pub cuboid: [f64; 3],
    /// Discretisation. Default `polytope`.
    pub scheme: Scheme,
    /// Stop at this relative abraded mass `μ = 1 − V/V0`. Default 0.95; in `(0, 1)`.
    pub mu_max: f64,
    /// Fixed step size (no adaptivity; any rejection is an error). Default none. For
    /// stability studies.
    pub fixed_dt: Option<f64>,
    /// What only the polytope scheme reads.
    pub polytope: PolytopeParams,
    /// What only the mesh scheme reads.
    pub mesh: MeshParams,
}

/// What only the polytope scheme reads.
#[derive(Debug, Clone, PartialEq)]
pub struct PolytopeParams {
    /// Start from the convex polytope with these vertices instead of the cuboid (rounded by
    /// `rounding` times its smallest extent: `P + rB`, so its extents grow by `2r`). Every
    /// vertex must be a vertex of the convex hull. Default none. (`polytope`)
    pub vertices: Option<Vec<[f64; 3]>>,
    /// Number of Fibonacci normals added to the six axis normals (a few near the axis normals
    /// are dropped); the base set outside the refined caps. Default 500; in
    /// `[26, 1_000_000]`.
    pub normals: usize,
    /// The Gauss-image share of the six face normals. Default `zero`.
    pub face_share: FaceShare,
    /// Normal density within `cap_deg` of the six axis normals, relative to the rest (1 =
    /// uniform). Default 64 (with the defaults: 3717 normals, face extinction μ within 0.002
    /// of the N → ∞ value, validation/gcf/RESULTS.md); in `[1, 64]`.
    pub cap_density: f64,
    /// Angular radius of the refined caps, in degrees. Default 15; in `(0, 45]`.
    pub cap_deg: f64,
    /// Edge-rounding radius of the initial cuboid, as a fraction of its smallest side, so
    /// every normal starts as a facet. Default `1e-3`; in `(0, 0.1)`.
    pub rounding: f64,
    /// Local error tolerance of the adaptive step, relative to `V^{1/3}`. Default `1e-4`;
    /// `> 0`.
    pub tol: f64,
    /// Largest step, as the abraded-mass increment `4π Δt / V0`. Default 0.002; `> 0`.
    pub dmu_max: f64,
    /// Integrate explicitly (only with `fixed_dt`; for stability studies). Default false.
    pub explicit: bool,
    /// The power `P` of the flow `V = K^P` (1: the Gauss curvature flow): facet speeds
    /// `(ω_i/A_i)^P`. A sphere obeys `r^(2P+1) = r0^(2P+1) − (2P+1) t`. Default 1; in
    /// `[MIN_POWER, MAX_POWER]` = `[0.1, 5]`. The mesh runs `P = 1` only.
    pub power: f64,
}

/// What only the mesh scheme reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshParams {
    /// Subdivisions of the smallest side (the others in proportion). Default 12; ≥ 2.
    /// (`mesh_subdivisions`)
    pub subdivisions: usize,
    /// The step `Δt = cfl · min_v ℓ_v / |K_v|`, i.e. the largest vertex move per step in
    /// units of its shortest incident edge (see [`super::mesh`]). Default 0.02 (0.2 tangles
    /// the default 12-subdivision mesh at μ = 0.046; 0.02 runs to μ = 0.146,
    /// validation/gcf/stability.csv); in `(0, 10)`. (`mesh_cfl`)
    pub cfl: f64,
}

impl Default for GcfParams {
    fn default() -> Self {
        Self {
            cuboid: [1.4, 1.2, 1.0],
            scheme: Scheme::Polytope,
            mu_max: 0.95,
            fixed_dt: None,
            polytope: PolytopeParams::default(),
            mesh: MeshParams::default(),
        }
    }
}

impl Default for PolytopeParams {
    fn default() -> Self {
        Self {
            vertices: None,
            normals: 500,
            face_share: FaceShare::Zero,
            cap_density: 64.0,
            cap_deg: 15.0,
            rounding: 1e-3,
            tol: 1e-4,
            dmu_max: 0.002,
            explicit: false,
            power: 1.0,
        }
    }
}

impl Default for MeshParams {
    fn default() -> Self {
        Self {
            subdivisions: 12,
            cfl: 0.02,
        }
    }
}

/// Smallest accepted power `P` of `V = K^P`.
pub const MIN_POWER: f64 = 0.1;
/// Largest accepted power `P` of `V = K^P` (the facet speeds of the rounded edges grow like
/// `rounding^(−2P)`: beyond 5 the first steps underflow the step floor).
pub const MAX_POWER: f64 = 5.0;

/// Smallest accepted number of Fibonacci normals.
pub const MIN_NORMALS: usize = 26;
/// Largest accepted number of Fibonacci normals (with the densest caps ~7.5× as many normals
/// in all; a uniform N = 8000 run takes ~12 CPU s, so this bound is far beyond practical runs
/// and keeps every allocation finite).
pub const MAX_NORMALS: usize = 1_000_000;

/// Largest number of normals in all (the base set and its refined caps): what a run
/// allocates grows with it, about [`BYTES_PER_NORMAL`] each (a 148,796-normal run peaked at
/// 254 MB). `--normals 1000000` with the default caps made 7.4 million and aborted on
/// allocation (issue 34 defect 3); this bound keeps a run within about 3.6 GB.
pub const MAX_TOTAL_NORMALS: f64 = 2.0e6;

/// Peak memory per normal of a polytope run \[bytes\] (measured: 254 MB at 148,796 normals,
/// 72 MB at 37,000).
pub const BYTES_PER_NORMAL: f64 = 1800.0;

impl GcfParams {
    /// Initial extents along x, y, z: the cuboid's sides or the polytope's extents.
    pub fn initial_sides(&self) -> [f64; 3] {
        match &self.polytope.vertices {
            Some(v) => {
                let mut lo = [f64::INFINITY; 3];
                let mut hi = [f64::NEG_INFINITY; 3];
                for p in v {
                    for k in 0..3 {
                        lo[k] = lo[k].min(p[k]);
                        hi[k] = hi[k].max(p[k]);
                    }
                }
                std::array::from_fn(|k| hi[k] - lo[k])
            }
            None => self.cuboid,
        }
    }

    /// The polytope scheme's knobs, if this run uses that scheme (what a summary reports of
    /// them).
    pub fn polytope_knobs(&self) -> Option<&PolytopeParams> {
        (self.scheme == Scheme::Polytope).then_some(&self.polytope)
    }

    /// The power `P` of the flow this run integrates (the mesh: 1).
    pub fn power(&self) -> f64 {
        match self.scheme {
            Scheme::Polytope => self.polytope.power,
            Scheme::Mesh => 1.0,
        }
    }

    /// Checks every field; the error names the field (its file key), its value and what is
    /// allowed. Both schemes' knobs are checked, so a file is valid whatever its scheme.
    pub fn validate(&self) -> Result<(), InputError> {
        for (k, name) in ["cuboid[0] (A)", "cuboid[1] (B)", "cuboid[2] (C)"]
            .iter()
            .enumerate()
        {
            require_positive(name, self.cuboid[k])?;
        }
        require_open_interval("mu_max", self.mu_max, 0.0, 1.0)?;
        if let Some(dt) = self.fixed_dt {
            require_positive("fixed_dt", dt)?;
        }
        self.polytope.validate(self.fixed_dt.is_some())?;
        self.mesh.validate()?;
        if self.scheme == Scheme::Mesh {
            if self.polytope.vertices.is_some() {
                return Err(InputError::new(
                    "polytope",
                    "given",
                    "the mesh scheme starts from the cuboid only; use the polytope scheme",
                ));
            }
            if self.polytope.power != 1.0 {
                return Err(InputError::new(
                    "power",
                    self.polytope.power,
                    "the mesh scheme runs V = K only (power 1); use the polytope scheme for V = K^P",
                ));
            }
        }
        Ok(())
    }
}

impl PolytopeParams {
    /// About how many normals the run has in all: the base set, `cap_density` times denser
    /// within the six caps of `cap_deg` (a fraction `3 (1 − cos cap_deg)` of the sphere).
    pub fn estimated_normals(&self) -> f64 {
        let f = (3.0 * (1.0 - self.cap_deg.to_radians().cos())).min(1.0);
        self.normals as f64 * (1.0 - f + f * self.cap_density) + 6.0
    }

    /// Checks the polytope scheme's knobs (`fixed_step`: whether the run has `fixed_dt`).
    pub fn validate(&self, fixed_step: bool) -> Result<(), InputError> {
        if let Some(v) = &self.vertices {
            polytope::validate_convex(v)?;
        }
        if !(self.power >= MIN_POWER && self.power <= MAX_POWER) {
            return Err(InputError::new(
                "power",
                self.power,
                format!("must be a number in [{MIN_POWER}, {MAX_POWER}] (V = K^P; 1 is the Gauss curvature flow)"),
            ));
        }
        if !(MIN_NORMALS..=MAX_NORMALS).contains(&self.normals) {
            return Err(InputError::new(
                "normals",
                self.normals,
                format!("must be at least {MIN_NORMALS} and at most {MAX_NORMALS}"),
            ));
        }
        if !(self.cap_density >= 1.0 && self.cap_density <= 64.0) {
            return Err(InputError::new(
                "cap_density",
                self.cap_density,
                "must lie in [1, 64]",
            ));
        }
        if !(self.cap_deg > 0.0 && self.cap_deg <= 45.0) {
            return Err(InputError::new(
                "cap_deg",
                self.cap_deg,
                "must lie in (0, 45] degrees",
            ));
        }
        let total = self.estimated_normals();
        if total > MAX_TOTAL_NORMALS {
            let gb = |n: f64| n * BYTES_PER_NORMAL / 1e9;
            return Err(InputError::new(
                "normals",
                self.normals,
                format!(
                    "with cap_density = {} within cap_deg = {} degrees makes about {total:.3e} \
                     normals in all, about {:.1} GB of memory; at most {MAX_TOTAL_NORMALS:.0} in \
                     all (about {:.1} GB): use fewer normals or a lower cap_density",
                    self.cap_density,
                    self.cap_deg,
                    gb(total),
                    gb(MAX_TOTAL_NORMALS)
                ),
            ));
        }
        require_open_interval("rounding", self.rounding, 0.0, 0.1)?;
        require_positive("tol", self.tol)?;
        require_positive("dmu_max", self.dmu_max)?;
        if self.explicit && !fixed_step {
            return Err(InputError::new(
                "explicit",
                true,
                "explicit stepping needs fixed_dt",
            ));
        }
        Ok(())
    }
}

impl MeshParams {
    /// Checks the mesh scheme's knobs.
    pub fn validate(&self) -> Result<(), InputError> {
        if self.subdivisions < 2 {
            return Err(InputError::new(
                "mesh_subdivisions",
                self.subdivisions,
                "must be at least 2",
            ));
        }
        require_open_interval("mesh_cfl", self.cfl, 0.0, 10.0)
    }
}

/// The file record: the flat keys in their order, unknown keys refused, every key defaulted
/// from [`GcfParams::default`].
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct File {
    cuboid: [f64; 3],
    polytope: Option<Vec<[f64; 3]>>,
    scheme: Scheme,
    normals: usize,
    face_share: FaceShare,
    cap_density: f64,
    cap_deg: f64,
    rounding: f64,
    mu_max: f64,
    tol: f64,
    dmu_max: f64,
    fixed_dt: Option<f64>,
    explicit: bool,
    power: f64,
    mesh_subdivisions: usize,
    mesh_cfl: f64,
}

impl Default for File {
    fn default() -> Self {
        GcfParams::default().into()
    }
}

impl From<GcfParams> for File {
    fn from(p: GcfParams) -> Self {
        let (t, m) = (p.polytope, p.mesh);
        Self {
            cuboid: p.cuboid,
            polytope: t.vertices,
            scheme: p.scheme,
            normals: t.normals,
            face_share: t.face_share,
            cap_density: t.cap_density,
            cap_deg: t.cap_deg,
            rounding: t.rounding,
            mu_max: p.mu_max,
            tol: t.tol,
            dmu_max: t.dmu_max,
            fixed_dt: p.fixed_dt,
            explicit: t.explicit,
            power: t.power,
            mesh_subdivisions: m.subdivisions,
            mesh_cfl: m.cfl,
        }
    }
}

impl From<File> for GcfParams {
    fn from(f: File) -> Self {
        Self {
            cuboid: f.cuboid,
            scheme: f.scheme,
            mu_max: f.mu_max,
            fixed_dt: f.fixed_dt,
            polytope: PolytopeParams {
                vertices: f.polytope,
                normals: f.normals,
                face_share: f.face_share,
                cap_density: f.cap_density,
                cap_deg: f.cap_deg,
                rounding: f.rounding,
                tol: f.tol,
                dmu_max: f.dmu_max,
                explicit: f.explicit,
                power: f.power,
            },
            mesh: MeshParams {
                subdivisions: f.mesh_subdivisions,
                cfl: f.mesh_cfl,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_file_stays_flat_in_its_order_and_reads_back() {
        let p = GcfParams {
            scheme: Scheme::Mesh,
            mesh: MeshParams {
                subdivisions: 8,
                cfl: 0.05,
            },
            ..Default::default()
        };
        let text = toml::to_string(&p).unwrap();
        let keys: Vec<&str> = text
            .lines()
            .filter_map(|l| l.split(" = ").next())
            .filter(|k| !k.is_empty())
            .collect();
        assert_eq!(
            keys,
            [
                "cuboid",
                "scheme",
                "normals",
                "face_share",
                "cap_density",
                "cap_deg",
                "rounding",
                "mu_max",
                "tol",
                "dmu_max",
                "explicit",
                "power",
                "mesh_subdivisions",
                "mesh_cfl"
            ]
        );
        let back: GcfParams = toml::from_str(&text).unwrap();
        assert_eq!(back, p);
        let partial: GcfParams = toml::from_str("normals = 100\nmesh_cfl = 0.1\n").unwrap();
        assert_eq!(partial.polytope.normals, 100);
        assert_eq!(partial.mesh.cfl, 0.1);
        assert_eq!(partial.cuboid, GcfParams::default().cuboid);
    }

    #[test]
    fn an_unknown_key_is_refused_by_name() {
        let e = toml::from_str::<GcfParams>("normal = 100\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field `normal`"), "{e}");
    }

    #[test]
    fn the_mesh_refuses_the_polytopes_start_and_power() {
        let p = GcfParams {
            scheme: Scheme::Mesh,
            polytope: PolytopeParams {
                power: 2.0,
                ..Default::default()
            },
            ..Default::default()
        };
        assert_eq!(p.validate().unwrap_err().field, "power");
        assert_eq!(p.power(), 1.0);
    }
}
