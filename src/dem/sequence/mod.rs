//! Impact sequences (docs/dem.md §7; Pál, Domokos, Kun 2021): a body hit again and again at
//! the same speed, its largest fragment carried on.
//!
//! Impact `k = 1, 2, …` hits the current residue (impact 1: the whole sample) at `v0` in an
//! orientation drawn uniformly on SO(3) from the seed [`crate::tasks::task_seed`]`(seed, k)`
//! ([`crate::dem::impact`]). Its largest fragment (by mass; ties to the smallest particle index)
//! becomes the next residue, **replaced by its undeformed counterpart**
//! ([`Sample::residue`]): its particles at their reference positions in the initial sample,
//! at rest, with exactly the beams among them still intact; the beams broken in this or an
//! earlier impact stay broken (as formerly bonded pairs, so the residue at rest holds no
//! elastic energy). The sequence ends after `impacts` impacts ([`SequenceEnd::Completed`]) or
//! when the residue is a single particle ([`SequenceEnd::Destroyed`]). There is no early end:
//! a residue that no longer loses mass is hit to the end, so `m_r^a` is read from the whole
//! sequence.
//!
//! After every impact (and once for the initial body, impact 0) one [`SequenceRow`] records
//! the residue's descriptors ([`crate::dem::sequence::residue`], in the reference frame), the fragments and
//! broken beams of that impact and its steps. The wall time of every impact is kept apart
//! ([`ImpactCost`]) so that the rows depend on the seed only, never on the machine.
//!
//! The critical step is estimated once, for the initial sample ([`Specimen::part`] bounds
//! every residue by it); each impact decides its step from it and from its contacts at `v0`
//! ([`Specimen::impact_step`]) and records it ([`ImpactCost::dt`]).

pub mod residue;
pub mod sweep;

use crate::dem::impact::fragments::fragments_of;
use crate::dem::impact::specimen::Specimen;
use crate::dem::impact::{impact_outcome, ImpactError, ImpactParams};
use crate::dem::params::ResidueBeams;
use crate::dem::sequence::residue::{describe, IntactReadings, Reference, ResidueShape};
use crate::dem::solid::sample::Sample;
use crate::error::InputError;
use crate::series::{ShapeRow, ShapeSeries};
use crate::shape::descriptors::SOLID;
use crate::shape::Descriptors;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Largest number of impacts per sequence: 2,500 times the paper's 400 (a sequence that long
/// on a 12,000-particle body would take weeks of one core; a larger value is a typing error
/// that would never finish).
pub const MAX_IMPACTS: usize = 1_000_000;

/// What `--impacts` allows.
pub const IMPACTS_ALLOWED: &str =
    "must be 1 to 1,000,000 impacts per sequence (N_max; the paper's is 400)";

/// Settings of a sequence (the impact itself is [`ImpactParams`], its `v0` the speed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SequenceParams {
    /// Largest number of impacts `N_max`. Default 400 (the paper's). Range: 1 to
    /// [`MAX_IMPACTS`].
    pub impacts: usize,
}

impl Default for SequenceParams {
    fn default() -> Self {
        Self {
            impacts: crate::paper::MAX_IMPACTS,
        }
    }
}

impl SequenceParams {
    /// Checks every field; the error names the flag.
    pub fn validate(&self) -> Result<(), InputError> {
        if !(1..=MAX_IMPACTS).contains(&self.impacts) {
            return Err(InputError::new("--impacts", self.impacts, IMPACTS_ALLOWED));
        }
        Ok(())
    }
}

/// One row of `sequence.csv` / `sequences.csv`: the residue after impact `impact` (docs/contracts.md
/// columns first, then more).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct SequenceRow {
    /// Impact speed \[m/s\].
    pub v0: f64,
    /// Sequence index (sample / orientation stream) within its speed.
    pub sample: u32,
    /// Impacts so far (0 = the initial body).
    pub impact: u32,
    /// Residual mass fraction `M_residue / M_0`.
    pub m_r: f64,
    /// `1 − m_r`.
    pub mu: f64,
    /// The descriptors ([`SOLID`] columns): `c/a` and `b/a` of the body-axis bounding box of
    /// the union of spheres, the circularity of the hull of the centres projected along the
    /// shortest axis, and the initial outer-layer particles still in the residue over their
    /// initial number (`S/S0`).
    #[serde(flatten, deserialize_with = "crate::shape::descriptors::solid")]
    pub shape: Descriptors,
    /// Fragments this impact made of the residue it hit (1 = it stayed whole; 1 at impact 0).
    pub n_fragments: u32,
    /// Beams broken in this impact.
    pub broken_beams: u32,
    /// Sorted body-axis extents \[m\].
    pub a: f64,
    /// See `a` \[m\].
    pub b: f64,
    /// See `a` \[m\].
    pub c: f64,
    /// `c/a` along the principal axes (the other reading of `a, b, c`).
    pub c_over_a_pca: f64,
    /// `b/a` along the principal axes.
    pub b_over_a_pca: f64,
    /// Particles of the residue.
    pub particles: u32,
    /// Intact beams of the residue.
    pub beams_intact: u32,
    /// The largest fragment's share of the body this impact hit (`m_1st` of the impact).
    pub m_1st: f64,
    /// Time steps of this impact.
    pub steps: u64,
    /// `S/S0` by the `undamaged` reading: outer-layer particles with every initial beam intact
    /// over the initial outer layer ([`residue::IntactReadings`]). Empty in files
    /// written before it existed.
    #[serde(rename = "S_over_S0_undamaged", default)]
    pub s_over_s0_undamaged: Option<f64>,
    /// `S/S0` by the `first_layer` reading: particles whose sphere touched a face plane of the
    /// initial box (gap ≤ `FIRST_LAYER_TOL` mean diameters) still in the residue, over their
    /// initial number. Empty in files written before it existed.
    #[serde(rename = "S_over_S0_first_layer", default)]
    pub s_over_s0_first_layer: Option<f64>,
}

impl Serialize for SequenceRow {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut row = s.serialize_struct("SequenceRow", 19 + SOLID.len())?;
        row.serialize_field("v0", &self.v0)?;
        row.serialize_field("sample", &self.sample)?;
        row.serialize_field("impact", &self.impact)?;
        row.serialize_field("m_r", &self.m_r)?;
        row.serialize_field("mu", &self.mu)?;
        self.shape.serialize_columns(&mut row, SOLID)?;
        row.serialize_field("n_fragments", &self.n_fragments)?;
        row.serialize_field("broken_beams", &self.broken_beams)?;
        row.serialize_field("a", &self.a)?;
        row.serialize_field("b", &self.b)?;
        row.serialize_field("c", &self.c)?;
        row.serialize_field("c_over_a_pca", &self.c_over_a_pca)?;
        row.serialize_field("b_over_a_pca", &self.b_over_a_pca)?;
        row.serialize_field("particles", &self.particles)?;
        row.serialize_field("beams_intact", &self.beams_intact)?;
        row.serialize_field("m_1st", &self.m_1st)?;
        row.serialize_field("steps", &self.steps)?;
        row.serialize_field("S_over_S0_undamaged", &self.s_over_s0_undamaged)?;
        row.serialize_field("S_over_S0_first_layer", &self.s_over_s0_first_layer)?;
        row.end()
    }
}

impl SequenceRow {
    /// `c/a` of the residue: every row carries it (a sequence measures it, and a file's row
    /// without it is refused when read).
    pub fn c_over_a(&self) -> f64 {
        self.shape.solid_c_over_a()
    }

    /// `b/a` of the residue.
    pub fn b_over_a(&self) -> f64 {
        self.shape.b_over_a
    }

    /// The first of its numbers that is not finite (NaN or infinite), by column name.
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        let own = [
            ("v0", Some(self.v0)),
            ("m_r", Some(self.m_r)),
            ("mu", Some(self.mu)),
            ("a", Some(self.a)),
            ("b", Some(self.b)),
            ("c", Some(self.c)),
            ("c_over_a_pca", Some(self.c_over_a_pca)),
            ("b_over_a_pca", Some(self.b_over_a_pca)),
            ("m_1st", Some(self.m_1st)),
            ("S_over_S0_undamaged", self.s_over_s0_undamaged),
            ("S_over_S0_first_layer", self.s_over_s0_first_layer),
        ];
        let shape = SOLID.iter().map(|&(d, name)| (name, d.of(&self.shape)));
        own.into_iter()
            .chain(shape)
            .find_map(|(name, v)| v.filter(|x| !x.is_finite()).map(|x| (name, x)))
    }

    fn new(v0: f64, sample: u32, impact: u32, residue: &Sample, shape: &ResidueShape) -> Self {
        Self {
            v0,
            sample,
            impact,
            m_r: shape.m_r,
            mu: shape.mu,
            shape: shape.shape,
            n_fragments: 1,
            broken_beams: 0,
            a: shape.a,
            b: shape.b,
            c: shape.c,
            c_over_a_pca: shape.c_over_a_pca,
            b_over_a_pca: shape.b_over_a_pca,
            particles: residue.len() as u32,
            beams_intact: (residue.beams.len() - residue.broken.len()) as u32,
            m_1st: 1.0,
            steps: 0,
            s_over_s0_undamaged: None,
            s_over_s0_first_layer: None,
        }
    }

    /// Sets the other readings of `S/S0` of `residue` (particle `k` = initial `orig[k]`).
    fn with_readings(mut self, ir: &IntactReadings, residue: &Sample, orig: &[u32]) -> Self {
        let (u, f) = ir.of_residue(residue, orig);
        self.s_over_s0_undamaged = Some(u);
        self.s_over_s0_first_layer = Some(f);
        self
    }
}

/// Checks the rows of a sweep's `sequences.csv` as read (a damaged or hand-edited file is
/// refused before it is analysed): every number finite; every sequence (`v0`, `sample`) in
/// one block of consecutive impacts from 0; with `impacts` (the sweep's `params.toml`), every
/// sequence either made all of them or ended destroyed (one particle left). The message names
/// the row (1-based, after the header), the sequence and the column.
pub fn check_rows(rows: &[SequenceRow], impacts: Option<u32>) -> Result<(), String> {
    let end_ok = |r: &SequenceRow| impacts.is_none_or(|n| r.impact == n || r.particles <= 1);
    let cut_short = |p: &SequenceRow| {
        format!(
            "the sequence v0 = {}, sample {} ends at impact {} with {} particles left, but the \
             sweep made {} impacts per sequence: the file is cut short",
            p.v0,
            p.sample,
            p.impact,
            p.particles,
            impacts.unwrap_or_default()
        )
    };
    let mut seen = std::collections::BTreeSet::new();
    for (k, r) in rows.iter().enumerate() {
        let row = k + 1;
        let who = format!(
            "row {row} (v0 = {}, sample {}, impact {})",
            r.v0, r.sample, r.impact
        );
        if let Some((col, v)) = r.first_non_finite() {
            return Err(format!("{who} has {col} = {v}: every value must be finite"));
        }
        let prev = k.checked_sub(1).map(|j| &rows[j]);
        let continues = prev.is_some_and(|p| p.v0 == r.v0 && p.sample == r.sample);
        if continues {
            let p = prev.unwrap();
            if r.impact != p.impact + 1 {
                return Err(format!(
                    "{who} follows impact {} of its sequence: impacts must run 0, 1, 2, … \
                     without a gap",
                    p.impact
                ));
            }
        } else {
            if let Some(p) = prev.filter(|p| !end_ok(p)) {
                return Err(cut_short(p));
            }
            if r.impact != 0 {
                return Err(format!("{who} starts a sequence: it must be impact 0"));
            }
            if !seen.insert((r.v0.to_bits(), r.sample)) {
                return Err(format!(
                    "{who} starts the sequence v0 = {}, sample {} a second time",
                    r.v0, r.sample
                ));
            }
        }
    }
    match rows.last() {
        Some(p) if !end_ok(p) => Err(cut_short(p)),
        _ => Ok(()),
    }
}

/// The impacts per sequence a sweep's `params.toml` records (`[sequence] impacts`), if it
/// can be read.
pub fn recorded_impacts(params_toml: &std::path::Path) -> Option<u32> {
    let text = std::fs::read_to_string(params_toml).ok()?;
    let t: toml::Value = toml::from_str(&text).ok()?;
    u32::try_from(t.get("sequence")?.get("impacts")?.as_integer()?).ok()
}

/// What an impact of a sequence cost (kept apart from the rows: it depends on the machine).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ImpactCost {
    /// Impact number (1-based).
    pub impact: u32,
    /// Particles of the residue it hit.
    pub particles: u32,
    /// Time steps.
    pub steps: u64,
    /// The step it ran with \[s\] (`step.dt` of its impact: the beam network's, or shorter
    /// when its contacts at `v0` are stiffer; a residue's smallest and largest sphere set the
    /// contacts' limit, so it may change along the sequence). Absent in task files written
    /// before it was recorded.
    #[serde(default)]
    pub dt: Option<f64>,
    /// Particle-steps simulated.
    pub particle_steps: u64,
    /// Simulated time skipped by rigid fast-forward \[s\].
    pub fast_forward_time: f64,
    /// Wall time of the impact, set-up and residue cut included \[s\].
    pub wall_s: f64,
    /// The last step at which a beam broke (0: none broke; absent in task files written
    /// before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub last_break_step: Option<u64>,
    /// Which rule ended the impact (absent in task files written before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop: Option<crate::dem::impact::StopReason>,
}

/// The shortest and the longest step the impacts of `costs` ran with \[s\] ([`ImpactCost::dt`];
/// `None` without an impact, or when none recorded its step).
pub fn dt_range<'a>(costs: impl IntoIterator<Item = &'a ImpactCost>) -> Option<(f64, f64)> {
    let mut dts = costs.into_iter().filter_map(|c| c.dt);
    let first = dts.next()?;
    Some(dts.fold((first, first), |(lo, hi), dt| (lo.min(dt), hi.max(dt))))
}

/// Why a sequence ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SequenceEnd {
    /// All `impacts` impacts were made.
    Completed,
    /// The residue is a single particle (the body is destroyed).
    Destroyed,
}

/// A finished sequence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SequenceResult {
    /// Impact speed \[m/s\].
    pub v0: f64,
    /// Sequence index within its speed.
    pub sample: u32,
    /// The sequence's seed (impact `k` uses `task_seed(seed, k)`).
    pub seed: u64,
    /// Why it ended.
    pub end: SequenceEnd,
    /// The rows, impact 0 first.
    pub rows: Vec<SequenceRow>,
    /// The cost of every impact.
    pub costs: Vec<ImpactCost>,
}

/// Why a sequence failed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum SequenceError {
    /// A setting is out of range.
    #[error(transparent)]
    Input(#[from] InputError),
    /// An impact failed (unstable, step cap, …); the sequence is not written.
    #[error("impact {impact} of the sequence (v0 = {v0} m/s) failed: {source}")]
    Impact {
        /// The impact number (1-based).
        impact: u32,
        /// Its speed \[m/s\].
        v0: f64,
        /// Why.
        source: ImpactError,
    },
}

/// A sequence interrupted after some impacts: everything the next impact needs (the
/// residue, the initial index of its particles) and what was recorded so far. Written by a
/// long sweep as its checkpoint ([`run_sequence_from`]); resuming from it gives the bytes of
/// the uninterrupted sequence (every impact's orientation comes from `(seed, k)` only).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SequenceState {
    /// Impact speed \[m/s\] (checked on resume).
    pub v0: f64,
    /// Sequence index within its speed (checked on resume).
    pub sample: u32,
    /// The sequence's seed (checked on resume).
    pub seed: u64,
    /// The residue after the last recorded impact.
    pub residue: Sample,
    /// The initial index of every residue particle.
    pub orig: Vec<u32>,
    /// The rows so far, impact 0 first.
    pub rows: Vec<SequenceRow>,
    /// The cost of every impact so far.
    pub costs: Vec<ImpactCost>,
}

/// Runs the sequence of `spec` (the initial body) at `ip.v0` with `seed`, labelled `sample`.
/// `on_impact(row, residue)` is called for the initial body and after every impact, with the
/// new residue (for progress and ParaView frames).
pub fn run_sequence(
    spec: &Specimen,
    ip: &ImpactParams,
    sp: &SequenceParams,
    sample: u32,
    seed: u64,
    on_impact: impl FnMut(&SequenceRow, &Sample),
) -> Result<SequenceResult, SequenceError> {
    run_sequence_from(spec, ip, sp, sample, seed, None, on_impact, |_| {})
}

/// A borrowed [`SequenceState`]: what [`run_sequence_from`] hands its checkpoint callback after
/// every impact, serialised as a `SequenceState` (the same fields) without copying the residue.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SequenceView<'a> {
    /// See [`SequenceState::v0`].
    pub v0: f64,
    /// See [`SequenceState::sample`].
    pub sample: u32,
    /// See [`SequenceState::seed`].
    pub seed: u64,
    /// See [`SequenceState::residue`].
    pub residue: &'a Sample,
    /// See [`SequenceState::orig`].
    pub orig: &'a [u32],
    /// See [`SequenceState::rows`].
    pub rows: &'a [SequenceRow],
    /// See [`SequenceState::costs`].
    pub costs: &'a [ImpactCost],
}

impl SequenceView<'_> {
    /// The owned state.
    pub fn to_state(&self) -> SequenceState {
        SequenceState {
            v0: self.v0,
            sample: self.sample,
            seed: self.seed,
            residue: self.residue.clone(),
            orig: self.orig.to_vec(),
            rows: self.rows.to_vec(),
            costs: self.costs.to_vec(),
        }
    }
}

/// [`run_sequence`] resumed from `state` (a checkpoint of the same sequence; `None`: from
/// the initial body), calling `checkpoint(view)` after every impact but the last with the state
/// the next impact would start from (the caller decides how often to write it). A state of another
/// speed, sample or seed is refused.
#[allow(clippy::too_many_arguments)]
pub fn run_sequence_from(
    spec: &Specimen,
    ip: &ImpactParams,
    sp: &SequenceParams,
    sample: u32,
    seed: u64,
    state: Option<SequenceState>,
    mut on_impact: impl FnMut(&SequenceRow, &Sample),
    mut checkpoint: impl FnMut(SequenceView<'_>),
) -> Result<SequenceResult, SequenceError> {
    sp.validate()?;
    ip.validate()?;
    let reference = Reference::of(spec.sample);
    let readings = IntactReadings::of(spec.sample);
    let (mut residue, mut orig, mut rows, mut costs) = match state {
        Some(st) => {
            if st.v0 != ip.v0 || st.sample != sample || st.seed != seed || st.rows.is_empty() {
                return Err(SequenceError::Input(InputError::new(
                    "sequence checkpoint",
                    format!("v0 {} sample {} seed {}", st.v0, st.sample, st.seed),
                    format!(
                        "must be a checkpoint of this sequence (v0 {}, sample {sample}, seed \
                         {seed}) with its initial row: delete it to start the sequence again",
                        ip.v0
                    ),
                )));
            }
            (st.residue, st.orig, st.rows, st.costs)
        }
        None => {
            let residue = spec.sample.clone();
            let orig: Vec<u32> = (0..residue.len() as u32).collect();
            let first =
                SequenceRow::new(ip.v0, sample, 0, &residue, &describe(&residue, &reference))
                    .with_readings(&readings, &residue, &orig);
            on_impact(&first, &residue);
            (residue, orig, vec![first], Vec::new())
        }
    };
    let mut end = SequenceEnd::Completed;
    if residue.len() <= 1 {
        end = SequenceEnd::Destroyed;
    }
    let done = rows.len() as u32 - 1;
    for k in done + 1..=sp.impacts as u32 {
        if end == SequenceEnd::Destroyed {
            break;
        }
        let t0 = Instant::now();
        let part = spec.part(&residue);
        let (r, w) = impact_outcome(&part, ip, crate::tasks::task_seed(seed, k as u64), |_| {})
            .map_err(|source| SequenceError::Impact {
                impact: k,
                v0: ip.v0,
                source,
            })?;
        let hit = residue.len() as u32;
        if r.broken_beams > 0 {
            let keep = fragments_of(&w).largest();
            residue = match spec.dem.sequence.residue {
                ResidueBeams::Damaged => residue.residue(&keep, &w.bonds.broken),
                ResidueBeams::Healed => residue.residue(&keep, &vec![false; w.bonds.broken.len()]),
            };
            orig = keep.iter().map(|&i| orig[i as usize]).collect();
        }
        let mut row = SequenceRow::new(ip.v0, sample, k, &residue, &describe(&residue, &reference))
            .with_readings(&readings, &residue, &orig);
        row.n_fragments = r.n_fragments as u32;
        row.broken_beams = r.broken_beams as u32;
        row.m_1st = r.m_1st;
        row.steps = r.steps;
        costs.push(ImpactCost {
            impact: k,
            particles: hit,
            steps: r.steps,
            dt: Some(r.step.dt),
            particle_steps: r.particle_steps,
            fast_forward_time: r.fast_forward_time,
            wall_s: t0.elapsed().as_secs_f64(),
            last_break_step: Some(r.last_break_step),
            stop: Some(r.stop),
        });
        on_impact(&row, &residue);
        rows.push(row);
        if residue.len() <= 1 {
            end = SequenceEnd::Destroyed;
        }
        if k < sp.impacts as u32 && end != SequenceEnd::Destroyed {
            checkpoint(SequenceView {
                v0: ip.v0,
                sample,
                seed,
                residue: &residue,
                orig: &orig,
                rows: &rows,
                costs: &costs,
            });
        }
    }
    Ok(SequenceResult {
        v0: ip.v0,
        sample,
        seed,
        end,
        rows,
        costs,
    })
}

impl From<&SequenceRow> for ShapeRow {
    fn from(s: &SequenceRow) -> Self {
        Self {
            mu: s.mu,
            shape: s.shape,
            s_pairs: None,
        }
    }
}

impl ShapeSeries {
    /// The series of one impact sequence (model `dem`), rows in impact order.
    pub fn from_sequence(variant: impl Into<String>, rows: &[SequenceRow]) -> Self {
        Self {
            model: "dem".into(),
            variant: variant.into(),
            rows: rows.iter().map(ShapeRow::from).collect(),
        }
    }
}
