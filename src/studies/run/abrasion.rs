//! The abrasion phase of `attrition run`'s own body (issue 22 item 7): `v_a < v0 < v_c`.
//!
//! `v_a` (the first broken beam, the reading validation/dem/onset/RESULTS.md argues is the
//! paper's) and `v_f` come from a phase diagram of that body: the committed one of the
//! default body (2,000 particles, pack seed 1, default DEM parameters:
//! `validation/dem/onset/offset/phases/n2000`, 8 orientations × 10 speeds 2–400 m/s) when the
//! body's fingerprint and DEM parameters are the ones it was made with, else a quick one run
//! into `OUT/phases` (4 orientations × 10 speeds, bisection to 5 %). The end of the abrasion
//! phase is not a property of single impacts: `v_c = V_C_OVER_V_F · v_f`, the ratio measured
//! by the sequences of validation/dem/sequences/n2000_offset_healed (8 speeds × 8 sequences ×
//! 400 impacts on the default model).

use crate::analysis::phase_diagram::Estimate;
use crate::dem::impact::phase_sweep::{PhasesParams, PhasesStudy};
use crate::dem::solid::sample::Sample;
use crate::studies::error::{Because, Result, StudyError};
use crate::studies::phases::{self, PhasesRun, PhasesSummary};
use crate::studies::source::SampleSpec;
use std::path::Path;

/// `v_c / v_f` of the default model: `analyze` of validation/dem/sequences/n2000_offset_healed
/// (`scaling.json` `vc_plateau_over_vf` = 0.190 ± 0.055: v_c = 32.9 ± 4.2 m/s, between 29.0
/// m/s, the fastest speed below which every residue levelled off, and 37.4 m/s, which kept
/// losing 1.9 % per hundred impacts; over the v_f = 173.7 m/s of
/// validation/dem/onset/offset/phases/n2000). The power-law fit of m_r^a places v_c at its
/// bracket's end (0.60 v_f: only a bound), so the plateau reading is the one used.
pub const V_C_OVER_V_F: f64 = 0.19;

/// The committed phase diagram of the default body and the record it was made with.
const COMMITTED_SUMMARY: &str =
    include_str!("../../../validation/dem/onset/offset/phases/n2000/phases_summary.json");
const COMMITTED_PARAMS: &str =
    include_str!("../../../validation/dem/onset/offset/phases/n2000/params.toml");
/// Where it lives in the repository (for the summary).
pub const COMMITTED_DIR: &str = "validation/dem/onset/offset/phases/n2000";

/// The body's phases as `run` uses them.
#[derive(Debug, Clone)]
pub struct BodyPhases {
    /// First broken beam [m/s].
    pub v_a: Estimate,
    /// Fragmentation speed [m/s].
    pub v_f: Estimate,
    /// `V_C_OVER_V_F · v_f` [m/s].
    pub v_c: f64,
    /// Where the phase diagram came from (a sentence for summary.md).
    pub source: String,
}

impl BodyPhases {
    fn from_summary(s: &PhasesSummary, source: String) -> Result<Self> {
        let v_a = s.v_a.ok_or_else(|| {
            StudyError::Invalid(format!(
                "the phase diagram ({source}) found no first broken beam: no v_a"
            ))
        })?;
        Ok(Self {
            v_a,
            v_f: s.v_f,
            v_c: V_C_OVER_V_F * s.v_f.value,
            source,
        })
    }

    /// Where `v0` lies: below `v_a`, in the abrasion phase, or above `v_c`.
    pub fn phase_of(&self, v0: f64) -> &'static str {
        match (v0 <= self.v_a.value, v0 >= self.v_c) {
            (true, true) => "below v_a and above v_c: the body has no abrasion phase",
            (true, false) => "below v_a",
            (false, false) => "abrasion phase",
            (false, true) => "above v_c",
        }
    }
}

/// `k` speeds log-spaced strictly inside `(v_a, v_c)`: `v_a (v_c/v_a)^{i/(k+1)}`, i = 1..k;
/// none when `v_c <= v_a` (the body has no abrasion phase by these estimates).
pub fn abrasion_speeds(v_a: f64, v_c: f64, k: usize) -> Vec<f64> {
    if !(v_c > v_a && v_a > 0.0) {
        return Vec::new();
    }
    let r = (v_c / v_a).ln();
    (1..=k)
        .map(|i| v_a * (r * i as f64 / (k + 1) as f64).exp())
        .collect()
}

/// Whether the committed phase diagram was made on this body with these DEM parameters
/// (the sample's fingerprint and every `[dem]` field but `sequence`, which single impacts
/// do not use); `Err` names what differs.
fn committed_matches(fingerprint: &str, dem: &toml::Value) -> Result<(), String> {
    let rec: toml::Value = toml::from_str(COMMITTED_PARAMS).map_err(|e| e.to_string())?;
    let fp = rec.get("sample_fingerprint").and_then(toml::Value::as_str);
    if fp != Some(fingerprint) {
        return Err(format!(
            "sample_fingerprint {} there, {fingerprint} here",
            fp.unwrap_or("(none)")
        ));
    }
    let there = rec
        .get("dem")
        .cloned()
        .unwrap_or(toml::Value::Boolean(false));
    let diffs = crate::sweep::impact_dem_diff(&there, dem);
    if diffs.is_empty() {
        Ok(())
    } else {
        Err(format!("dem.{}", diffs.join("; dem.")))
    }
}

/// The phases of the body `source` describes (`sample`, loaded from it): the committed diagram
/// when it matches, else a quick `dem phases` into `out/phases` (resumable like any phase
/// diagram), whose report goes to `report`.
pub fn body_phases(
    source: &SampleSpec,
    sample: &Sample,
    threads: usize,
    out: &Path,
    report: &mut dyn FnMut(&str),
) -> Result<BodyPhases> {
    let dem = source.dem_params()?;
    let dem_toml =
        toml::Value::try_from(&dem).because(|| "cannot record the DEM parameters".to_string())?;
    match committed_matches(&sample.fingerprint(), &dem_toml) {
        Ok(()) => {
            let s: PhasesSummary = serde_json::from_str(COMMITTED_SUMMARY)
                .because(|| "the committed phase diagram is corrupt".to_string())?;
            BodyPhases::from_summary(
                &s,
                format!(
                    "the committed phase diagram of this body ({COMMITTED_DIR}: 8 orientations × \
                     10 speeds 2–400 m/s; same sample fingerprint and DEM parameters), not rerun"
                ),
            )
        }
        Err(why) => {
            let dir = out.join("phases");
            eprintln!(
                "the committed phase diagram ({COMMITTED_DIR}) is not this body's ({why}): a \
                 quick one into {} …",
                dir.display()
            );
            let study = PhasesStudy {
                grid: PhasesParams {
                    v0_min: 2.0,
                    v0_max: 400.0,
                    velocities: 10,
                    samples: 4,
                    va_tolerance: 0.05,
                },
                ..PhasesStudy::default()
            };
            let outcome = phases::run(&PhasesRun {
                source: source.clone(),
                study,
                threads,
                shard: "0/1".into(),
                out: dir.clone(),
            })
            .because(|| "the quick phase diagram of `attrition run` failed".to_string())?;
            if let Some(line) = outcome.report(&dir) {
                report(&format!("{line}\n"));
            }
            let s = PhasesSummary::read(&dir)?;
            BodyPhases::from_summary(
                &s,
                format!(
                    "a quick phase diagram of this body run here (`{}`: 4 orientations × 10 \
                     speeds 2–400 m/s; the committed one differs: {why})",
                    dir.display()
                ),
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_lie_strictly_inside_and_log_spaced() {
        let v = abrasion_speeds(24.0, 36.0, 2);
        assert_eq!(v.len(), 2);
        assert!(v[0] > 24.0 && v[1] < 36.0);
        let r = (36.0f64 / 24.0).powf(1.0 / 3.0);
        assert!((v[0] / 24.0 - r).abs() < 1e-12 && (v[1] / v[0] - r).abs() < 1e-12);
        assert!(abrasion_speeds(36.0, 24.0, 2).is_empty());
    }

    #[test]
    fn the_committed_diagram_is_the_default_bodys() {
        // The recorded DEM parameters are today's defaults but for [sequence].
        let rec: toml::Value = toml::from_str(COMMITTED_PARAMS).unwrap();
        let fp = rec["sample_fingerprint"].as_str().unwrap();
        let dem = toml::Value::try_from(crate::dem::params::DemParams::default()).unwrap();
        assert_eq!(committed_matches(fp, &dem), Ok(()));
        assert!(committed_matches("0000", &dem).is_err());
        let mut other = crate::dem::params::DemParams::default();
        other.contact.friction *= 0.5;
        let e = committed_matches(fp, &toml::Value::try_from(other).unwrap()).unwrap_err();
        assert!(e.contains("friction"), "{e}");
        let s: PhasesSummary = serde_json::from_str(COMMITTED_SUMMARY).unwrap();
        assert!(s.v_a.is_some() && s.v_f.value > 0.0);
    }
}
