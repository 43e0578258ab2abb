//! What the comparison needs to know: [`CompareParams`] with the defaults and checks of
//! `attrition compare`'s flags, the lists the flags take ([`parse_levels`], [`parse_powers`])
//! and why a comparison could not be made ([`CompareError`]).

use crate::dem::sequence::SequenceRow;
use crate::error::InputError;
use crate::io::{read_csv, OutputError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// What the comparison needs to know. Every field has the default of `attrition compare`; the
/// errors of [`CompareParams::validate`] name the flag of the field (`--grid-step`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CompareParams {
    /// A `csf` run directory (its `csf.csv`); `None`: the default CSF scene, which the caller
    /// runs into `OUT/csf` ([`CompareParams::flow_dir`]). Default `None`.
    pub csf: Option<PathBuf>,
    /// A `gcf` run directory (its `gcf.csv`, and `gcf_summary.json` for the face extinctions);
    /// `None`: the default GCF scene into `OUT/gcf`. Default `None`.
    pub gcf: Option<PathBuf>,
    /// A `dem sweep` directory (its `sequences.csv`). Required; default empty.
    pub dem: PathBuf,
    /// Read the sequences finished so far from `dem/tasks` (a sweep still running) instead of
    /// its `sequences.csv`; a speed with fewer than two finished sequences is left out (no
    /// bootstrap error). Read by the runner, [`crate::studies::compare::run`]. Default false.
    pub partial: bool,
    /// Step `d` of the common μ grid `0, d, 2d, … ≤ 1` [-]. Default 0.01; in `[1e-4, 0.1]`
    /// (at most 10,001 grid points: finer than any model resolves).
    pub grid_step: f64,
    /// Upper end `hi` of the window `0 ≤ μ ≤ hi` of the bilinear fit of `b/a(μ)` (`μ*` (B))
    /// [-]; its error includes the change of the break when `hi` moves by ± [`WINDOW_MOVE`].
    /// Default 0.5; in `(0.1, 1)`.
    pub window: f64,
    /// `μ*` (A) at levels: the μ where `S/S0` first falls to each level, for every model; 0 is
    /// `mu_star.<model>.intact`. Default `[0, 0.01, 0.05]`; each in `[0, 1)`, no repeats, at
    /// least one.
    pub intact_levels: Vec<f64>,
    /// `μ*` (B) by the onset: where `b/a` first exceeds its value at `μ = 0` by this much
    /// (absolute) [-]. Default 0.01 (about 1 % of the initial 0.857: far above the scatter of
    /// the DEM's pooled `b/a` before it rises, a standard error below 1e-4 per grid point on
    /// the 2,000-particle sweep of validation/dem/sequences; small against the rise that
    /// follows); in `(0, 0.5)`.
    pub onset_threshold: f64,
    /// Fit the power `P` of `V = K^P` (polytope scheme) to the DEM's pooled descriptors
    /// ([`fit`](super::flow_fit::fit)). Default false.
    pub fit: bool,
    /// The powers at which the fit runs the flow; between them the descriptors are
    /// interpolated linearly in P. Default `[0.5, 0.75, 1, 1.25, 1.5, 2, 2.5, 3]`; increasing,
    /// each in `[0.1, 5]`, at least two.
    pub fit_powers: Vec<f64>,
    /// Error floor of the fit, added in quadrature to every DEM standard error (absolute) [-]:
    /// the flows' resolution and the DEM's particle granularity. Default 0.005; in `[0, 0.1]`.
    pub fit_floor: f64,
    /// Base normals of the fit's flow runs (the polytope's `normals`; with the default caps
    /// 250 gives about 1,900). Default 250; in `[26, 1000000]`.
    pub fit_normals: usize,
    /// Bootstrap resamplings of the DEM sequences. Default 200; 2 to 100,000.
    pub bootstrap: usize,
    /// Seed of the bootstrap (ChaCha8). Default 1.
    pub seed: u64,
}

impl Default for CompareParams {
    fn default() -> Self {
        Self {
            csf: None,
            gcf: None,
            dem: PathBuf::new(),
            partial: false,
            grid_step: 0.01,
            window: 0.5,
            intact_levels: vec![0.0, 0.01, 0.05],
            onset_threshold: 0.01,
            fit: false,
            fit_powers: vec![0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0],
            fit_floor: 0.005,
            fit_normals: 250,
            bootstrap: 200,
            seed: crate::DEFAULT_SEED,
        }
    }
}

/// How far the window end moves for the window's share of the bilinear error.
pub const WINDOW_MOVE: f64 = 0.1;

/// Why the comparison could not be made.
#[derive(Debug, Error)]
pub enum CompareError {
    /// A parameter or an input directory is not usable.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A file could not be read or written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A flow run of the fit failed.
    #[error("the --fit flow at P = {p} failed: {cause}")]
    FitFlow {
        /// The power.
        p: f64,
        /// The flow's error.
        cause: crate::flow::gcf::GcfError,
    },
}

/// A comma-separated list of numbers as the flags take it (`0,0.01,0.05`): each number in its
/// shortest decimal form, so that `list_text(&CompareParams::default().intact_levels)` is the
/// flag's default.
pub fn list_text(v: &[f64]) -> String {
    v.iter().map(f64::to_string).collect::<Vec<_>>().join(",")
}

/// The `--intact-levels` list: each in [0, 1), at least one, no repeats.
pub fn parse_levels(s: &str) -> Result<Vec<f64>, InputError> {
    let mut v: Vec<f64> = Vec::new();
    for part in s.split(',').map(str::trim) {
        let x: f64 = part.parse().map_err(|_| {
            InputError::new(
                "--intact-levels",
                s,
                format!("'{part}' is not a number: give comma-separated levels in [0, 1), e.g. 0,0.01,0.05"),
            )
        })?;
        if !(0.0..1.0).contains(&x) {
            return Err(InputError::new(
                "--intact-levels",
                s,
                format!("level {part} is outside [0, 1): every level is a value of S/S0 below its start 1"),
            ));
        }
        if v.contains(&x) {
            return Err(InputError::new(
                "--intact-levels",
                s,
                format!("level {part} is given twice"),
            ));
        }
        v.push(x);
    }
    Ok(v)
}

fn check_levels(v: &[f64], text: &str) -> Result<(), InputError> {
    if v.is_empty() {
        return Err(InputError::new(
            "--intact-levels",
            text,
            "give at least one level in [0, 1), e.g. 0,0.01,0.05",
        ));
    }
    for (k, &x) in v.iter().enumerate() {
        if !(0.0..1.0).contains(&x) {
            return Err(InputError::new(
                "--intact-levels",
                text,
                format!(
                    "level {x} is outside [0, 1): every level is a value of S/S0 below its start 1"
                ),
            ));
        }
        if v[..k].contains(&x) {
            return Err(InputError::new(
                "--intact-levels",
                text,
                format!("level {x} is given twice"),
            ));
        }
    }
    Ok(())
}

/// The `--fit-powers` list: increasing, each in the range of `gcf --power`, at least two.
pub fn parse_powers(s: &str) -> Result<Vec<f64>, InputError> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| {
            x.trim().parse::<f64>().map_err(|_| {
                InputError::new("--fit-powers", s, format!("'{}' is not a number", x.trim()))
            })
        })
        .collect::<Result<_, _>>()?;
    check_powers(&v, s)?;
    Ok(v)
}

fn check_powers(v: &[f64], text: &str) -> Result<(), InputError> {
    let bad = |why: String| InputError::new("--fit-powers", text, why);
    if v.len() < 2 {
        return Err(bad("needs at least two powers".into()));
    }
    let (lo, hi) = (crate::flow::gcf::MIN_POWER, crate::flow::gcf::MAX_POWER);
    if let Some(x) = v.iter().find(|x| !(**x >= lo && **x <= hi)) {
        return Err(bad(format!("power {x} is outside [{lo}, {hi}]")));
    }
    if v.windows(2).any(|w| w[1] <= w[0]) {
        return Err(bad("the powers must increase".into()));
    }
    Ok(())
}

impl CompareParams {
    /// Checks every field; the error names its flag, the value and what is allowed.
    pub fn validate(&self) -> Result<(), InputError> {
        if !(self.grid_step >= 1e-4 && self.grid_step <= 0.1) {
            return Err(InputError::new(
                "--grid-step",
                self.grid_step,
                "must be in [1e-4, 0.1] (a finer grid than 1e-4 in mu resolves nothing more and \
                 its memory grows as 1/step)",
            ));
        }
        if !(self.window > 0.1 && self.window < 1.0) {
            return Err(InputError::new(
                "--window",
                self.window,
                "must be in (0.1, 1)",
            ));
        }
        check_levels(&self.intact_levels, &list_text(&self.intact_levels))?;
        if self.fit {
            check_powers(&self.fit_powers, &list_text(&self.fit_powers))?;
            if !(self.fit_floor >= 0.0 && self.fit_floor <= 0.1) {
                return Err(InputError::new(
                    "--fit-floor",
                    self.fit_floor,
                    "must be in [0, 0.1] (an absolute error of the descriptors)",
                ));
            }
            let (lo, hi) = (crate::flow::gcf::MIN_NORMALS, crate::flow::gcf::MAX_NORMALS);
            if !(lo..=hi).contains(&self.fit_normals) {
                return Err(InputError::new(
                    "--fit-normals",
                    self.fit_normals,
                    format!("must be in [{lo}, {hi}]"),
                ));
            }
        }
        if !(self.onset_threshold > 0.0 && self.onset_threshold < 0.5) {
            return Err(InputError::new(
                "--onset-threshold",
                self.onset_threshold,
                "must be in (0, 0.5): a rise of b/a above its initial value",
            ));
        }
        if !(2..=100_000).contains(&self.bootstrap) {
            return Err(InputError::new(
                "--bootstrap",
                self.bootstrap,
                "must be 2 to 100,000 resamplings",
            ));
        }
        if self.partial {
            if !self.dem.join("tasks").is_dir() {
                return Err(InputError::new(
                    "--dem",
                    self.dem.display(),
                    "no tasks/ directory (--partial reads a running `attrition dem sweep`'s \
                     finished task files)",
                ));
            }
        } else if !self.dem.join("sequences.csv").exists() {
            return Err(InputError::new(
                "--dem",
                self.dem.display(),
                "no sequences.csv (a finished `attrition dem sweep` directory; --partial reads \
                 a running one's finished task files)",
            ));
        }
        Ok(())
    }

    /// The run directory of flow `which` (`csf` or `gcf`): the given one, or `OUT/<which>`
    /// where the caller runs the default scene; `true` when it must run.
    pub fn flow_dir(&self, which: &str, out: &Path) -> (PathBuf, bool) {
        let given = if which == "csf" { &self.csf } else { &self.gcf };
        match given {
            Some(d) => (d.clone(), false),
            None => (out.join(which), true),
        }
    }

    /// The rows of the DEM sweep (`sequences.csv` of `dem`), checked as `analyze` checks them
    /// ([`crate::dem::sequence::check_rows`]).
    pub fn read_sweep(&self) -> Result<Vec<SequenceRow>, OutputError> {
        let path = self.dem.join("sequences.csv");
        let rows: Vec<SequenceRow> = read_csv(&path)?;
        let impacts = crate::dem::sequence::recorded_impacts(&self.dem.join("params.toml"));
        crate::dem::sequence::check_rows(&rows, impacts).map_err(|why| OutputError::Read {
            path,
            message: format!(
                "{why} (the file is damaged: rerun the `dem sweep` that wrote it, with the same \
                 flags and --out, to merge its finished tasks into it again)"
            ),
        })?;
        Ok(rows)
    }
}
