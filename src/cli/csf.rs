//! `attrition csf`: the curve-shortening flow `V = κ` of a polygon (docs/csf.md, docs/contracts.md).
//!
//! Flags → validated [`CsfParams`] + [`InitialShape`] → the library's study
//! ([`attrition::studies::csf`]: `csf.csv`, `csf_summary.json`, `params.toml`, `csf.png` in
//! `--out`) → its report. Everything is validated and the whole run finishes before the first
//! file is written, so a refused or failed run leaves no file behind. Results that do not exist (an area rate of a too short run, a bilinear μ*
//! of a `b/a` without plateau-then-rise) are printed as `n/a`, written as `null` and
//! explained under `not_reported` (see `AFTER_HELP`).

use anyhow::{anyhow, bail, Context, Result};
use attrition::error::InputError;
use attrition::flow::csf::{CsfParams, InitialShape, Scheme};
use attrition::studies::csf::{self as csf_study, CsfStudy};
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::{Path, PathBuf};

/// What `--help` says about the results that may be `n/a`.
const AFTER_HELP: &str = "Results that do not exist are not reported (n/a in the printout, null \
in csf_summary.json, the reason under not_reported): the area rate dA/dt when the run abrades \
less than mu = 1e-3 by the exact law (a too short --t-max); the bilinear mu* of b/a(mu) when \
b/a has no plateau followed by a rise: b/a never rises above its initial value by more than \
1e-6 (a square, a regular octagon: b/a = 1), or the fitted break lies within 2 % of the \
window [0, mu_end] of its ends or has no rise after it (a regular hexagon: b/a rises from the \
start), or the fitted rise is below 10 RMS residuals of the fit.";

fn defaults() -> CsfParams {
    CsfParams::default()
}

/// The scheme, as a flag value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SchemeArg {
    /// Barrett–Garcke–Nürnberg semi-implicit parametric FEM (one sparse SPD solve per step).
    Bgn,
    /// Forward-Euler vertex scheme X_t = X_ss; stable only for dt ≤ h²/2 (refused above).
    Explicit,
    /// Crystalline fixed-normal scheme dh_i/dt = −Δθ_i/L_i (convex polygons only).
    Crystalline,
}

impl From<SchemeArg> for Scheme {
    fn from(s: SchemeArg) -> Self {
        match s {
            SchemeArg::Bgn => Scheme::Bgn,
            SchemeArg::Explicit => Scheme::Explicit,
            SchemeArg::Crystalline => Scheme::Crystalline,
        }
    }
}

/// Options of `attrition csf`. Lengths are in the unit of the input coordinates, time in the
/// flow unit [length²] (V = κ). The initial curve is one of --rect (default), --ngon, --polygon.
#[derive(Debug, Args)]
#[command(after_help = AFTER_HELP)]
#[command(mut_arg("out", |a| super::args::out_arg(a, "out/csf", "Output directory (created if missing)")))]
pub struct CsfArgs {
    /// Initial rectangle: side A along x, side B along y [length], both > 0. This is the default
    /// curve (1.4,1.2) when neither --ngon nor --polygon is given.
    #[arg(long, value_name = "A,B", allow_hyphen_values = true, conflicts_with_all = ["ngon", "polygon"])]
    pub rect: Option<String>,
    /// Initial regular N-gon (N ≥ 3) with circumradius --radius, one vertex on the +x axis.
    #[arg(
        long,
        value_name = "N",
        allow_hyphen_values = true,
        conflicts_with = "polygon"
    )]
    pub ngon: Option<i64>,
    /// Circumradius of --ngon [length], > 0.
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub radius: f64,
    /// Initial polygon from a CSV file: one vertex `x,y` per row, in order (either
    /// orientation), header row `x,y` optional, blank lines and lines starting with `#`
    /// ignored. It must be simple (no self-intersection), with ≥ 3 vertices, no repeated
    /// consecutive vertex and non-zero area. Every vertex is kept as a corner.
    #[arg(long, value_name = "FILE")]
    pub polygon: Option<PathBuf>,
    /// Time-stepping scheme.
    #[arg(long, value_enum, default_value = "bgn")]
    pub scheme: SchemeArg,
    /// Resolution M: vertices of the resampled curve (corners kept as vertices), or the number
    /// of fixed normals for crystalline. ≥ 3 and ≥ the number of corners.
    #[arg(long, value_name = "M", default_value_t = defaults().vertices as i64, allow_hyphen_values = true)]
    pub vertices: i64,
    /// Stop when the relative abraded area μ = 1 − A/A0 reaches this; in (0, 1).
    #[arg(long, default_value_t = defaults().mu_max, allow_hyphen_values = true)]
    pub mu_max: f64,
    /// Also stop at this time [length²], > 0 (default: no time limit). A run that ends before
    /// the exact law has abraded μ = 2π·t/A0 = 1e-3 reports no area rate (dA/dt = n/a, null
    /// in csf_summary.json): the area change is then of the order of the schemes' first-step
    /// area defects.
    #[arg(long, allow_hyphen_values = true)]
    pub t_max: Option<f64>,
    /// Flat tolerance δ [length], > 0: a point counts as still on an initial side while it is
    /// within δ of that side's line (flat_fraction column).
    #[arg(long, default_value_t = defaults().delta, allow_hyphen_values = true)]
    pub delta: f64,
    /// Fixed time step [length²], > 0; replaces the geometric grid (--dt-min/--dt-ratio/--dt-max).
    /// It must be shorter than the curve's lifetime A0/(2π) (V = κ removes area at the rate 2π),
    /// and for --scheme explicit satisfy dt ≤ h²/2 (h = minimum edge length), or the run is
    /// refused.
    #[arg(long, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// First step of the geometric time grid [length²], > 0.
    #[arg(long, default_value_t = defaults().dt_min, allow_hyphen_values = true)]
    pub dt_min: f64,
    /// Geometric grid: dt = dt_ratio · t near t = 0 (resolves the corners), > 0.
    #[arg(long, default_value_t = defaults().dt_ratio, allow_hyphen_values = true)]
    pub dt_ratio: f64,
    /// Largest time step [length²], > 0.
    #[arg(long, default_value_t = defaults().dt_max, allow_hyphen_values = true)]
    pub dt_max: f64,
    /// Cap each step at dt_life · A/(2π), a fraction of the curve's remaining lifetime
    /// (geometric grid towards extinction), > 0.
    #[arg(long, default_value_t = defaults().dt_life, allow_hyphen_values = true)]
    pub dt_life: f64,
    /// BGN time order: 1 = backward-Euler-type (BGN 2007), 2 = BDF2 with extrapolated
    /// geometry (Jiang–Su–Zhang 2024).
    #[arg(long, default_value_t = defaults().bgn_order, value_parser = clap::value_parser!(u8).range(1..=2))]
    pub bgn_order: u8,
    /// Explicit scheme: cap each step at explicit_cfl · h²/2; in (0, 1] (above 1 the run is
    /// refused as unstable).
    #[arg(long, default_value_t = defaults().explicit_cfl, allow_hyphen_values = true)]
    pub explicit_cfl: f64,
    /// Record a CSV row each time μ has grown by this much; in (0, 1).
    #[arg(long, default_value_t = defaults().sample_dmu, allow_hyphen_values = true)]
    pub sample_dmu: f64,
    /// Run V = κ^P, the normal speed a power P of the curvature (dimensionless), in [0.1, 5];
    /// 1 is the curve-shortening flow. Crystalline scheme only (side speeds (Δθ_i/L_i)^P);
    /// refused with bgn and explicit, whose steps are linear in κ. A circle obeys
    /// r^(P+1) = r0^(P+1) − (P+1) t.
    #[arg(long, default_value_t = defaults().power, allow_hyphen_values = true)]
    pub power: f64,
    #[command(flatten)]
    pub out: super::args::Out,
}

impl Default for CsfArgs {
    fn default() -> Self {
        let d = defaults();
        Self {
            rect: None,
            ngon: None,
            radius: 1.0,
            polygon: None,
            scheme: SchemeArg::Bgn,
            vertices: d.vertices as i64,
            mu_max: d.mu_max,
            t_max: None,
            delta: d.delta,
            dt: None,
            dt_min: d.dt_min,
            dt_ratio: d.dt_ratio,
            dt_max: d.dt_max,
            dt_life: d.dt_life,
            bgn_order: d.bgn_order,
            explicit_cfl: d.explicit_cfl,
            sample_dmu: d.sample_dmu,
            power: d.power,
            out: super::args::Out {
                dir: PathBuf::from("out/csf"),
            },
        }
    }
}

fn parse_rect(s: &str) -> Result<(f64, f64)> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let bad = || {
        anyhow!(InputError::new(
            "--rect",
            format!("'{s}'"),
            "expected two numbers A,B > 0, e.g. --rect 1.4,1.2",
        ))
    };
    if parts.len() != 2 {
        return Err(bad());
    }
    let a: f64 = parts[0].parse().map_err(|_| bad())?;
    let b: f64 = parts[1].parse().map_err(|_| bad())?;
    for (name, v) in [("A", a), ("B", b)] {
        if !(v.is_finite() && v > 0.0) {
            bail!(InputError::new(
                format!("--rect {name}"),
                v,
                "must be a finite number > 0"
            ));
        }
    }
    Ok((a, b))
}

/// Reads `x,y` rows (header optional, `#` comments and blank lines ignored).
pub fn read_polygon_csv(path: &Path) -> Result<Vec<[f64; 2]>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("invalid --polygon {}: cannot read the file", path.display()))?;
    let mut out = Vec::new();
    let mut first = true;
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let is_header = first
            && fields.len() == 2
            && fields[0].eq_ignore_ascii_case("x")
            && fields[1].eq_ignore_ascii_case("y");
        first = false;
        if is_header {
            continue;
        }
        let at = |what: String| {
            anyhow!(
                "invalid --polygon {} line {}: {what}",
                path.display(),
                k + 1
            )
        };
        if fields.len() != 2 {
            return Err(at(format!(
                "'{line}' has {} fields, expected two numbers x,y",
                fields.len()
            )));
        }
        let mut xy = [0.0; 2];
        for (c, (name, f)) in ["x", "y"].iter().zip(&fields).enumerate() {
            let v: f64 = f
                .parse()
                .map_err(|_| at(format!("{name} = '{f}' is not a number")))?;
            if !v.is_finite() {
                return Err(at(format!("{name} = {f} is not finite")));
            }
            xy[c] = v;
        }
        out.push(xy);
    }
    Ok(out)
}

/// Turns the flags into a validated shape and parameters.
fn plan(args: &CsfArgs) -> Result<(InitialShape, CsfParams)> {
    let shape = if let Some(path) = &args.polygon {
        InitialShape::Polygon {
            vertices: read_polygon_csv(path)?,
        }
    } else if let Some(n) = args.ngon {
        if n < 3 {
            bail!(InputError::new("--ngon", n, "must be an integer ≥ 3"));
        }
        if !(args.radius.is_finite() && args.radius > 0.0) {
            bail!(InputError::new(
                "--radius",
                args.radius,
                "must be a finite number > 0"
            ));
        }
        InitialShape::Ngon {
            n: n as usize,
            radius: args.radius,
        }
    } else {
        let (a, b) = match &args.rect {
            Some(s) => parse_rect(s)?,
            None => (1.4, 1.2),
        };
        InitialShape::Rect { a, b }
    };
    if args.vertices < 3 {
        bail!(InputError::new(
            "--vertices",
            args.vertices,
            "must be an integer ≥ 3"
        ));
    }
    let params = CsfParams {
        scheme: args.scheme.into(),
        vertices: args.vertices as usize,
        mu_max: args.mu_max,
        delta: args.delta,
        dt: args.dt,
        dt_min: args.dt_min,
        dt_ratio: args.dt_ratio,
        dt_max: args.dt_max,
        dt_life: args.dt_life,
        bgn_order: args.bgn_order,
        explicit_cfl: args.explicit_cfl,
        t_max: args.t_max,
        sample_dmu: args.sample_dmu,
        power: args.power,
    };
    params.validate().map_err(super::flag_error::<CsfArgs>)?;
    Ok((shape, params))
}

/// Runs `attrition csf`.
pub fn run(args: &CsfArgs) -> Result<()> {
    let (shape, params) = plan(args)?;
    let record = csf_study::run(&CsfStudy {
        shape,
        params,
        polygon_file: args.polygon.clone(),
        out: args.out.dir.clone(),
    })
    .map_err(super::study_error::<CsfArgs>)?;
    // A closed stdout (e.g. `| head -1`) must not turn a finished run into a panic.
    let _ = write!(std::io::stdout(), "{}", record.report(&args.out.dir));
    Ok(())
}
