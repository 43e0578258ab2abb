//! `attrition gcf`: the Gauss curvature flow `V = K` of a cuboid (docs/gcf.md, docs/contracts.md).
//!
//! Flags → validated [`GcfParams`] → the library's study ([`attrition::studies::gcf`]:
//! `gcf.csv`, `gcf_summary.json`, `params.toml`, `gcf.png` in `--out`) → its report line.
//! Everything is validated before anything is written; a flag that would be silently ignored
//! is refused (`--cuboid` with `--polytope`, a flag of one scheme with the other, e.g. `--normals`
//! or `--rounding` with `--scheme mesh`, `--mesh-cfl` with `--scheme polytope`).

use anyhow::{Context, Result};
use attrition::flow::gcf::{FaceShare, GcfParams, Scheme};
use attrition::studies::gcf::{self as gcf_study, GcfStudy};
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};

/// Default `--mu-max` of the mesh scheme: the default mesh (12 subdivisions, `--mesh-cfl
/// 0.02`) is valid to μ = 0.146 (validation/gcf/stability.csv).
pub const MESH_MU_MAX: f64 = 0.1;

/// The library defaults: the one source of every default below.
fn defaults() -> GcfParams {
    GcfParams::default()
}

/// `text` followed by the default, as clap shows it for `default_value_t`: for the flags that
/// stay `Option` so that a flag given with the other scheme can be refused.
fn with_default(text: &str, default: impl std::fmt::Display) -> String {
    format!("{text} [default: {default}]")
}

/// Scheme names on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum SchemeArg {
    /// Fixed-normal polytope, linearly implicit Euler (primary).
    Polytope,
    /// Vertex mesh with angle-defect curvature, explicit Euler.
    Mesh,
}

impl From<Scheme> for SchemeArg {
    fn from(s: Scheme) -> Self {
        match s {
            Scheme::Polytope => SchemeArg::Polytope,
            Scheme::Mesh => SchemeArg::Mesh,
        }
    }
}

impl From<SchemeArg> for Scheme {
    fn from(s: SchemeArg) -> Self {
        match s {
            SchemeArg::Polytope => Scheme::Polytope,
            SchemeArg::Mesh => Scheme::Mesh,
        }
    }
}

/// Face-share names on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum FaceShareArg {
    /// Flat faces get no Gauss-image share (K = 0 on a flat face): they stay in their planes.
    Zero,
    /// Flat faces get their Voronoi share like every other normal.
    Voronoi,
}

impl From<FaceShare> for FaceShareArg {
    fn from(s: FaceShare) -> Self {
        match s {
            FaceShare::Zero => FaceShareArg::Zero,
            FaceShare::Voronoi => FaceShareArg::Voronoi,
        }
    }
}

impl From<FaceShareArg> for FaceShare {
    fn from(s: FaceShareArg) -> Self {
        match s {
            FaceShareArg::Zero => FaceShare::Zero,
            FaceShareArg::Voronoi => FaceShare::Voronoi,
        }
    }
}

impl std::fmt::Display for FaceShareArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.to_possible_value().expect("no value is skipped");
        f.write_str(v.get_name())
    }
}

/// What `--help` says about the results that may be missing.
const AFTER_HELP: &str = "Results that do not exist are not reported (- in the printout, null \
in gcf_summary.json, the reason under not_reported). A face extinction lies within the run: \
with events (polytope, --face-share zero) the event; otherwise the power-law fit of the pair's \
area if its mu_e is at most mu_final and not after the first sample where that area is zero, \
else that observed zero crossing (face_extinction_methods says which), else none. mu* intact \
needs all three pairs. The bilinear mu* of b/a(mu) needs a plateau followed by a significant \
rise (same criteria as csf --help).";

/// Options of `attrition gcf`. Lengths are dimensionless (units of the body); time is in the
/// matching unit of V = K. Every default is `GcfParams::default()`'s. The flags of one scheme
/// (polytope: `--normals`, `--face-share`, `--cap-density`, `--cap-deg`, `--rounding`,
/// `--tol`; mesh: `--mesh-subdivisions`, `--mesh-cfl`) are `Option`s, so that giving one with
/// the other scheme is refused rather than ignored.
#[derive(Debug, Args)]
#[command(after_help = AFTER_HELP)]
#[command(mut_arg("out", |a| super::args::out_arg(a, "out/gcf", "Output directory (created if missing, before the run: an unusable one is refused at once)")))]
pub struct GcfArgs {
    #[command(flatten)]
    pub out: super::args::Out,
    /// Sides of the initial cuboid along x, y, z (dimensionless lengths, each finite > 0; the
    /// time unit follows: V = K with unit constant, lifetime V0/(4π)). Default 1.4,1.2,1.0
    /// when --polytope is not given; refused together with --polytope (one initial body).
    #[arg(long, value_name = "A,B,C", allow_hyphen_values = true)]
    pub cuboid: Option<String>,
    /// Polytope scheme: start from the convex polytope whose vertices are in this CSV file
    /// (rows x,y,z; an optional header; dimensionless, |coordinate| ≤ 1e50, extent ≥ 1e-50,
    /// no repeated vertex) instead of the cuboid. Refused together with --cuboid.
    #[arg(long, value_name = "FILE")]
    pub polytope: Option<PathBuf>,
    /// Discretisation.
    #[arg(long, value_enum, default_value_t = SchemeArg::from(defaults().scheme))]
    pub scheme: SchemeArg,
    // Polytope: the base normal set (`PolytopeParams::normals`).
    #[arg(long, allow_hyphen_values = true, help = with_default(
        "Polytope: Fibonacci normals added to the six axis normals, in [26, 1000000]; with \
         the default caps this is the coarse base set outside them (the default gives 3717 \
         normals in all). Refused with --scheme mesh, which has no normal set (its \
         resolution is --mesh-subdivisions).",
        defaults().polytope.normals,
    ))]
    pub normals: Option<usize>,
    // Polytope: `PolytopeParams::face_share`.
    #[arg(long, value_enum, help = with_default(
        "Polytope: Gauss-image share of the six face normals. Refused with --scheme mesh.",
        FaceShareArg::from(defaults().polytope.face_share),
    ))]
    pub face_share: Option<FaceShareArg>,
    // Polytope: `PolytopeParams::cap_density`.
    #[arg(long, allow_hyphen_values = true, help = with_default(
        "Polytope: normal density within --cap-deg of the six axis normals (where the \
         flat-face boundaries move), relative to the rest; 1 = uniform, in [1, 64]. Refused \
         with --scheme mesh.",
        defaults().polytope.cap_density,
    ))]
    pub cap_density: Option<f64>,
    // Polytope: `PolytopeParams::cap_deg`.
    #[arg(long, allow_hyphen_values = true, help = with_default(
        "Polytope: angular radius of the refined caps [degrees], in (0, 45]. Refused with \
         --scheme mesh.",
        defaults().polytope.cap_deg,
    ))]
    pub cap_deg: Option<f64>,
    // Polytope: `PolytopeParams::rounding`.
    #[arg(long, allow_hyphen_values = true, help = with_default(
        "Polytope: edge-rounding radius of the initial body, as a fraction of its smallest \
         extent (dimensionless), in (0, 0.1). Refused with --scheme mesh (the mesh starts \
         from the sharp cuboid).",
        defaults().polytope.rounding,
    ))]
    pub rounding: Option<f64>,
    // `GcfParams::mu_max` for the polytope, `MESH_MU_MAX` for the mesh.
    #[arg(long, allow_hyphen_values = true, help = format!(
        "Stop at this relative abraded mass μ = 1 − V/V0 (dimensionless), in (0, 1). \
         Default {} for the polytope scheme, {MESH_MU_MAX} for the mesh (the default mesh \
         tangles near the corners at μ ≈ 0.15 whatever the step).",
        defaults().mu_max,
    ))]
    pub mu_max: Option<f64>,
    // Polytope: `PolytopeParams::tol`.
    #[arg(long, allow_hyphen_values = true, help = with_default(
        "Polytope: local error tolerance of the adaptive step, relative to V^(1/3) \
         (dimensionless), > 0; 2.5e-5 … 4e-4 change the face-extinction μ by < 2e-4. Refused \
         with --scheme mesh (its step is set by --mesh-cfl).",
        defaults().polytope.tol,
    ))]
    pub tol: Option<f64>,
    // `PolytopeParams::power`.
    #[arg(long, allow_hyphen_values = true, help = with_default(
        "Run V = K^P, the normal speed a power P of the Gauss curvature (dimensionless), in \
         [0.1, 5]; 1 is the Gauss curvature flow. Polytope scheme only (facet speeds \
         (omega_i/A_i)^P); refused with --scheme mesh. A sphere obeys r^(2P+1) = \
         r0^(2P+1) - (2P+1) t.",
        defaults().polytope.power,
    ))]
    pub power: Option<f64>,
    // Mesh: `MeshParams::subdivisions`.
    #[arg(long, help = with_default(
        "Mesh: subdivisions of the smallest side (at least 2; 12 → 1222 vertices). Refused \
         with --scheme polytope (its resolution is --normals).",
        defaults().mesh.subdivisions,
    ))]
    pub mesh_subdivisions: Option<usize>,
    // Mesh: `MeshParams::cfl`.
    #[arg(long, allow_hyphen_values = true, help = with_default(
        "Mesh: step Δt = cfl · min_v ℓ_v/|K_v| (largest vertex move per step, in units of \
         its shortest incident edge), in (0, 10); above ~0.05 the default mesh tangles \
         early. Refused with --scheme polytope (its step is set by --tol).",
        defaults().mesh.cfl,
    ))]
    pub mesh_cfl: Option<f64>,
}

/// The flags' defaults: what `attrition gcf` does with no flag given (the scheme from
/// `GcfParams::default()`, every scheme-specific setting unset, so its own default applies).
impl Default for GcfArgs {
    fn default() -> Self {
        Self {
            out: super::args::Out {
                dir: PathBuf::from("out/gcf"),
            },
            cuboid: None,
            polytope: None,
            scheme: SchemeArg::from(defaults().scheme),
            normals: None,
            face_share: None,
            cap_density: None,
            cap_deg: None,
            rounding: None,
            mu_max: None,
            tol: None,
            power: None,
            mesh_subdivisions: None,
            mesh_cfl: None,
        }
    }
}

fn parse_cuboid(s: &str) -> Result<[f64; 3]> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let bad = || {
        anyhow::anyhow!(
            "invalid --cuboid = {s}: expected three numbers A,B,C separated by commas, each > 0"
        )
    };
    if parts.len() != 3 {
        return Err(bad());
    }
    let mut v = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        v[k] = p.parse::<f64>().map_err(|_| bad())?;
        if !(v[k].is_finite() && v[k] > 0.0) {
            let name = ["A", "B", "C"][k];
            anyhow::bail!(
                "invalid --cuboid side {name} = {}: each side must be a finite number > 0",
                p
            );
        }
    }
    Ok(v)
}

fn read_vertices(path: &Path) -> Result<Vec<[f64; 3]>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read --polytope = {}", path.display()))?;
    let mut v = Vec::new();
    for (row, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let nums: Option<Vec<f64>> = f.iter().map(|x| x.parse::<f64>().ok()).collect();
        match nums {
            Some(n) if n.len() == 3 => v.push([n[0], n[1], n[2]]),
            None if row == 0 => continue, // header
            _ => anyhow::bail!(
                "invalid --polytope = {}: line {} is '{line}', expected three numbers x,y,z",
                path.display(),
                row + 1
            ),
        }
    }
    Ok(v)
}

/// Refuses flag combinations where one flag would be silently ignored: `--cuboid` with
/// `--polytope` (two initial bodies), and a flag of one scheme with the other
/// ([`scheme_only_flags`]).
fn refuse_ignored_flags(a: &GcfArgs) -> Result<()> {
    if let (Some(c), Some(path)) = (&a.cuboid, &a.polytope) {
        anyhow::bail!(
            "invalid --cuboid = {c}: cannot be combined with --polytope {}; give one initial \
             body, either --cuboid A,B,C or --polytope FILE",
            path.display()
        );
    }
    let (other, why) = match a.scheme {
        SchemeArg::Mesh => ("polytope", "the mesh scheme"),
        SchemeArg::Polytope => ("mesh", "the polytope scheme"),
    };
    for (flag, value, reason) in scheme_only_flags(a) {
        if let Some(v) = value {
            anyhow::bail!(
                "invalid {flag} = {v}: {why} {reason}; {flag} is allowed with --scheme \
                 {other} only"
            );
        }
    }
    Ok(())
}

/// The flags that only the other scheme reads, as given (flag, value if given, why the chosen
/// scheme does not read it).
fn scheme_only_flags(a: &GcfArgs) -> Vec<(&'static str, Option<String>, &'static str)> {
    match a.scheme {
        SchemeArg::Mesh => vec![
            (
                "--normals",
                a.normals.map(|v| v.to_string()),
                "has no normal set (its resolution is --mesh-subdivisions)",
            ),
            (
                "--face-share",
                a.face_share.map(|v| v.to_string()),
                "has no normal set, so no Gauss-image shares",
            ),
            (
                "--cap-density",
                a.cap_density.map(|v| v.to_string()),
                "has no normal set to refine",
            ),
            (
                "--cap-deg",
                a.cap_deg.map(|v| v.to_string()),
                "has no normal set to refine",
            ),
            (
                "--rounding",
                a.rounding.map(|v| v.to_string()),
                "starts from the sharp cuboid",
            ),
            (
                "--tol",
                a.tol.map(|v| v.to_string()),
                "has no adaptive step (its step is set by --mesh-cfl)",
            ),
            ("--power", a.power.map(|v| v.to_string()), "runs V = K only"),
        ],
        SchemeArg::Polytope => vec![
            (
                "--mesh-subdivisions",
                a.mesh_subdivisions.map(|v| v.to_string()),
                "has no vertex mesh (its resolution is --normals)",
            ),
            (
                "--mesh-cfl",
                a.mesh_cfl.map(|v| v.to_string()),
                "has no vertex mesh (its step is set by --tol)",
            ),
        ],
    }
}

/// The validated parameters of the command line. A flag not given takes the value of
/// `GcfParams::default()` (the `--mu-max` of the mesh: [`MESH_MU_MAX`]).
pub fn params(a: &GcfArgs) -> Result<GcfParams> {
    refuse_ignored_flags(a)?;
    let polytope = match &a.polytope {
        Some(path) => Some(read_vertices(path)?),
        None => None,
    };
    let d = defaults();
    let scheme = Scheme::from(a.scheme);
    let p = GcfParams {
        cuboid: match &a.cuboid {
            Some(c) => parse_cuboid(c)?,
            None => d.cuboid,
        },
        scheme,
        mu_max: a.mu_max.unwrap_or(match scheme {
            Scheme::Polytope => d.mu_max,
            Scheme::Mesh => MESH_MU_MAX,
        }),
        polytope: attrition::flow::gcf::PolytopeParams {
            vertices: polytope,
            normals: a.normals.unwrap_or(d.polytope.normals),
            face_share: a.face_share.map_or(d.polytope.face_share, FaceShare::from),
            cap_density: a.cap_density.unwrap_or(d.polytope.cap_density),
            cap_deg: a.cap_deg.unwrap_or(d.polytope.cap_deg),
            rounding: a.rounding.unwrap_or(d.polytope.rounding),
            tol: a.tol.unwrap_or(d.polytope.tol),
            power: a.power.unwrap_or(d.polytope.power),
            ..Default::default()
        },
        mesh: attrition::flow::gcf::MeshParams {
            subdivisions: a.mesh_subdivisions.unwrap_or(d.mesh.subdivisions),
            cfl: a.mesh_cfl.unwrap_or(d.mesh.cfl),
        },
        ..d
    };
    p.validate().map_err(super::flag_error::<GcfArgs>)?;
    Ok(p)
}

/// Runs `attrition gcf`.
pub fn run(args: &GcfArgs) -> Result<()> {
    let p = params(args)?;
    let record = gcf_study::run(&GcfStudy {
        params: p,
        out: args.out.dir.clone(),
    })
    .map_err(super::study_error::<GcfArgs>)?;
    println!("{}", record.report(&args.out.dir));
    Ok(())
}
