//! The scaling laws of impact sequences (docs/analysis.md §2–3; Pál, Domokos, Kun 2021,
//! `paper.toml [scaling]`), from the rows of a sweep of sequences ([`SequenceRow`]).
//!
//! * **Mean curves.** `⟨m_r⟩(N)` per speed: the mean over its sequences at every impact
//!   number `N = 0 … N_max`; a destroyed sequence keeps its last residual mass (one particle)
//!   from then on. The shape curves `⟨c/a⟩(N)`, `⟨b/a⟩(N)` average the sequences still alive.
//! * **Asymptotic residual mass** ([`fit_asymptote`]): least squares of
//!   `m_r = m_a + (1 − m_a) e^{−N/N_c}` on `⟨m_r⟩(N)`; for a fixed `N_c` the best `m_a ∈ [0, 1]`
//!   is linear, so only `ln N_c` is searched (a scan of 200 values in `[ln 0.1, ln 10⁵]`, then
//!   golden section). `m_a` is an extrapolation unless the sequence is several `N_c` long:
//!   [`Asymptote::reached`] says whether `N_max ≥ 3 N_c`.
//!   The fit is kept for the lifetimes `N_c`; `m_r^a` itself is read only from a *reached
//!   plateau* ([`levels`], [`Levels::m_plateau`]): `⟨m_r⟩(N_max)` of a speed whose mean residue
//!   lost less than [`PLATEAU_LOSS`] of itself over the last quarter, never an asymptote above
//!   the data (issue 32 item 3: the fit's `m_a` lay above the measured `m_r(400)` at 7 of 11
//!   speeds, all flagged `reached`).
//! * **`v_c`, `β`** ([`fit_critical`]): `m_r^a = A (v_c − v0)^β` on the levelled speeds with
//!   `m_r^a > M_FLOOR`, at least [`CRITICAL_MIN_POINTS`] of them (three parameters and one
//!   degree of freedom); for a fixed `v_c`, `ln m_a` is linear in `ln(v_c − v0)`, so only `v_c` is
//!   searched, between the fastest speed used and the first slower-than-floor speed above it
//!   (else three times the fastest).
//! * **Shape**: a speed's `c/a`, `b/a` *rise* when their late mean exceeds the initial value
//!   by [`SHAPE_RISE`], and have *levelled off* when their late mean moved by less than
//!   [`SHAPE_LEVEL`] since `3N/4` ([`Levels`]). `γ` is measured only on abrasion-phase speeds
//!   whose shape rises; saturation values only on speeds whose mass and shape both levelled
//!   off after a rise ([`Levels::saturated`]).
//! * **`v_c` by the plateau** ([`plateau_reading`]), beside the fit: a speed's residue has
//!   levelled off when its mean mass lost less than [`PLATEAU_LOSS`] of itself over the last
//!   quarter of the sequences; `v_c` lies between the fastest speed below which every speed
//!   levelled off and the next speed, which did not (their geometric mean, half the bracket in
//!   `ln v0` as its error). It needs no model of the approach, which the exponential of
//!   [`fit_asymptote`] may misread: a residue still losing several per cent per hundred
//!   impacts can be fitted a plateau it never reaches.
//! * **Collapse exponents** ([`best_collapse`]): the exponent `α` that makes the curves
//!   `y(N, v0)` of all speeds one curve of `x = N (v0/v_ref)^α`. The dispersion `D(α)` is the
//!   mean square difference between every point of every curve and every other curve
//!   interpolated (linearly in `ln x`) at its `x`, over the overlapping ranges only; an `α` at
//!   which the curves overlap on less than a quarter of the points they share at `α = 0` is
//!   not considered (curves pushed apart have no dispersion to measure). `D` is scanned on a
//!   grid and refined by golden section; a `D` that varies by less than 5 % over the range
//!   determines nothing (`None`). For the mass, the curves are the normalised
//!   `(⟨m_r⟩ − m_a)/(1 − m_a)` (so that the abrasion phase's plateau does not hide the
//!   collapse); `α` also follows from the lifetimes, `N_c ∝ v0^{−α}` ([`lifetime_exponent`]).
//!   For the shape (`γ`), the curves are `⟨c/a⟩` and `⟨b/a⟩` of the abrasion-phase speeds,
//!   both in one dispersion.
//! * **Errors**: bootstrap over sequences (resampled with replacement within every speed).

mod collapse;
mod fits;
mod levels;

pub use collapse::{best_collapse, collapse_dispersion, dispersion_at, Collapse, GammaAtAlpha};
pub use fits::{
    fit_asymptote, fit_critical, lifetime_exponent, Asymptote, Critical, CRITICAL_MIN_POINTS,
    N_C_BRACKET,
};
pub use levels::{levels, plateau_reading, Levels, Plateau, PLATEAU_LOSS, SHAPE_LEVEL, SHAPE_RISE};

use super::phase_diagram::{mean_with_error, std_dev, Estimate};
use crate::dem::sequence::SequenceRow;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// Without a located `v_c`, a speed belongs to the abrasion phase when its mean residual mass
/// after the last impact is at least this (the residue is still a body, not debris).
pub const M_ABRASION: f64 = 0.1;

/// Asymptotic residual masses at or below this are too close to destruction to enter the
/// power-law fit of `v_c` (their logarithm would dominate it).
pub const M_FLOOR: f64 = 0.02;

/// An asymptotic residual mass at or below this is a destroyed body (a 2,000-particle body's
/// single particle is 5e-4): `v_c` is at or below the slowest speed that gives it.
pub const M_ZERO: f64 = 1e-3;

/// The sequences of one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedGroup {
    /// Impact speed \[m/s\].
    pub v0: f64,
    /// Its sequences, each in impact order (impact 0 first).
    pub sequences: Vec<Vec<SequenceRow>>,
}

/// Groups rows by speed (ascending) and sequence (ascending sample index).
pub fn group(rows: &[SequenceRow]) -> Vec<SpeedGroup> {
    let mut speeds: Vec<f64> = rows.iter().map(|r| r.v0).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    speeds
        .into_iter()
        .map(|v0| {
            let mut samples: Vec<u32> = rows
                .iter()
                .filter(|r| r.v0 == v0)
                .map(|r| r.sample)
                .collect();
            samples.sort_unstable();
            samples.dedup();
            let sequences = samples
                .iter()
                .map(|&s| {
                    let mut seq: Vec<SequenceRow> = rows
                        .iter()
                        .filter(|r| r.v0 == v0 && r.sample == s)
                        .copied()
                        .collect();
                    seq.sort_by_key(|r| r.impact);
                    seq
                })
                .collect();
            SpeedGroup { v0, sequences }
        })
        .collect()
}

/// A curve `(N, y)` of one speed.
pub type Curve = Vec<(f64, f64)>;

/// The mean over `sequences` of `get(row)` at every impact `0 ..= n_max`. With `carry`, a
/// sequence that ended keeps its last value; without, it leaves the mean (an impact number no
/// sequence reaches has no point).
pub fn mean_curve(
    sequences: &[&[SequenceRow]],
    n_max: usize,
    get: fn(&SequenceRow) -> f64,
    carry: bool,
) -> Curve {
    (0..=n_max)
        .filter_map(|n| {
            let vals: Vec<f64> = sequences
                .iter()
                .filter_map(|s| match s.get(n) {
                    Some(r) => Some(get(r)),
                    None if carry => s.last().map(get),
                    None => None,
                })
                .collect();
            (!vals.is_empty()).then(|| (n as f64, vals.iter().sum::<f64>() / vals.len() as f64))
        })
        .collect()
}

/// Every law of a sweep at once (point estimates; [`scaling_laws_with_errors`] adds the
/// bootstrap).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Laws {
    /// Impacts per sequence `N_max` (the longest sequence).
    pub n_max: usize,
    /// The exponential fit of every speed, ascending (its `m_a` an extrapolation; `m_r^a` is
    /// [`Levels::m_plateau`]).
    pub asymptotes: Vec<(f64, Asymptote)>,
    /// What every speed's curves reached, ascending.
    #[serde(default)]
    pub levels: Vec<Levels>,
    /// `v_c`, `β` from the reached plateaus `m_r^a` ([`Levels::m_plateau`]; at least
    /// [`CRITICAL_MIN_POINTS`] above [`M_FLOOR`]).
    pub critical: Option<Critical>,
    /// How many speeds' plateaus entered (or would enter) the fit of `v_c`: levelled, with
    /// `m_r^a > M_FLOOR`.
    #[serde(default)]
    pub critical_points: usize,
    /// `v_c` by the plateau of the residue ([`plateau_reading`]).
    pub plateau: Option<Plateau>,
    /// The speeds of the abrasion phase: below `v_c` when the fit locates it (not
    /// [`Critical::at_bound`]); else those whose mean residual mass after the last impact is at
    /// least [`M_ABRASION`].
    pub abrasion: Vec<f64>,
    /// `⟨c/a⟩`, `⟨b/a⟩` over the last tenth of the sequences of every speed (ascending), for
    /// the sequences still alive there: the mean over sequences of each one's mean, with its
    /// standard error.
    pub late_ratios: Vec<(f64, Option<Estimate>, Option<Estimate>)>,
    /// `α` by the collapse of the normalised mass curves of every speed.
    pub alpha: Option<Collapse>,
    /// `α` by the lifetimes `N_c ∝ v0^{−α}` of the speeds whose mean residual mass fell to 0.9
    /// or below (at least two).
    pub alpha_lifetime: Option<f64>,
    /// The abrasion-phase speeds whose shape rises ([`Levels::shape_rises`]): the only ones `γ`
    /// is measured on (a ratio that never rose collapses at any `γ`).
    #[serde(default)]
    pub gamma_speeds: Vec<f64>,
    /// `γ` by the collapse of `c/a` and `b/a` of the `gamma_speeds` (body-axis bounding box).
    pub gamma: Option<Collapse>,
    /// `γ` from the principal-axis ratios.
    pub gamma_pca: Option<Collapse>,
    /// The shape collapse with `γ := α` ([`GammaAtAlpha`]); `None` without `α` or `γ`.
    pub gamma_at_alpha: Option<GammaAtAlpha>,
    /// The speeds whose mass and shape both levelled off after a shape that rose
    /// ([`Levels::saturated`]): the only ones whose late ratios are saturation values.
    #[serde(default)]
    pub saturated_speeds: Vec<f64>,
    /// `⟨c/a⟩` over the last tenth of the sequences of the `saturated_speeds`.
    pub saturated_c_over_a: Option<f64>,
    /// `⟨b/a⟩` likewise.
    pub saturated_b_over_a: Option<f64>,
}

fn seqs(g: &SpeedGroup) -> Vec<&[SequenceRow]> {
    g.sequences.iter().map(|s| s.as_slice()).collect()
}

/// The point estimates of every law from grouped sequences.
pub fn scaling_laws(groups: &[SpeedGroup]) -> Laws {
    let n_max = groups
        .iter()
        .flat_map(|g| g.sequences.iter().map(|s| s.len().saturating_sub(1)))
        .max()
        .unwrap_or(0);

    let mass: Vec<(f64, Curve)> = groups
        .iter()
        .map(|g| (g.v0, mean_curve(&seqs(g), n_max, |r| r.m_r, true)))
        .collect();
    let asymptotes: Vec<(f64, Asymptote)> =
        mass.iter().map(|(v, c)| (*v, fit_asymptote(c))).collect();
    let shape_of =
        |g: &SpeedGroup, get: fn(&SequenceRow) -> f64| mean_curve(&seqs(g), n_max, get, false);
    // Every speed's mean c/a and b/a curves (sequences alive), built once: for its levels and,
    // at the rising abrasion speeds, for γ.
    let shapes: Vec<[Curve; 2]> = groups
        .iter()
        .map(|g| [shape_of(g, |r| r.c_over_a()), shape_of(g, |r| r.b_over_a())])
        .collect();
    let levels: Vec<Levels> = mass
        .iter()
        .zip(&shapes)
        .map(|((v, c), [ca, ba])| levels(*v, c, ca, ba, n_max))
        .collect();
    // m_r^a from the reached plateaus only: a residue still falling has no m_r^a yet.
    let plateaus: Vec<(f64, f64)> = levels
        .iter()
        .filter_map(|l| l.m_plateau.map(|m| (l.v0, m)))
        .collect();
    let critical_points = plateaus.iter().filter(|p| p.1 > M_FLOOR).count();
    let critical = fit_critical(&plateaus);
    let plateau = plateau_reading(&mass);
    let abrasion: Vec<f64> = mass
        .iter()
        .filter(|(v, c)| match critical {
            Some(cr) if !cr.at_bound => *v < cr.v_c,
            _ => c.last().is_some_and(|p| p.1 >= M_ABRASION),
        })
        .map(|p| p.0)
        .collect();
    // The level each mass curve is normalised by: its plateau where it levelled off, else the
    // fit's asymptote but never above the data.
    let normalised: Vec<(f64, Curve)> = mass
        .iter()
        .zip(&asymptotes)
        .zip(&levels)
        .map(|(((v, c), (_, a)), l)| {
            let m_a = l.m_plateau.unwrap_or(a.m_a.min(l.m_last));
            let s = (1.0 - m_a).max(1e-12);
            (*v, c.iter().map(|&(n, m)| (n, (m - m_a) / s)).collect())
        })
        .collect();
    let alpha = best_collapse(&[normalised], 0.0, 8.0);
    // Lifetimes only of the speeds whose mass has decayed (by 10 % at least): a curve that
    // has barely moved fits any N_c beyond its end.
    let alpha_lifetime = lifetime_exponent(
        &asymptotes
            .iter()
            .zip(&mass)
            .filter(|(_, (_, c))| c.last().is_some_and(|p| p.1 <= 0.9))
            .map(|((v, a), _)| (*v, a.n_c))
            .collect::<Vec<_>>(),
    );
    let rises = |v0: f64| levels.iter().any(|l| l.v0 == v0 && l.shape_rises);
    let ab: Vec<usize> = (0..groups.len())
        .filter(|&i| abrasion.contains(&groups[i].v0) && rises(groups[i].v0))
        .collect();
    let gamma_speeds: Vec<f64> = ab.iter().map(|&i| groups[i].v0).collect();
    let shape_families = [0, 1].map(|k| -> Vec<(f64, Curve)> {
        ab.iter()
            .map(|&i| (groups[i].v0, shapes[i][k].clone()))
            .collect()
    });
    let shape = |get: fn(&SequenceRow) -> f64| -> Vec<(f64, Curve)> {
        ab.iter()
            .map(|&i| (groups[i].v0, shape_of(&groups[i], get)))
            .collect()
    };
    let gamma = best_collapse(&shape_families, 0.0, 8.0);
    let gamma_at_alpha = match (alpha, gamma) {
        // The ratio needs a best γ that leaves a dispersion to compare with (a perfect
        // collapse, D = 0, made it 1e300 times D at α, whose bootstrap spread overflowed:
        // issue 34 defect 1).
        (Some(a), Some(g)) if g.dispersion > 0.0 => dispersion_at(&shape_families, a.exponent)
            .filter(|d| d.is_finite() && (d / g.dispersion).is_finite())
            .map(|d| GammaAtAlpha {
                alpha: a.exponent,
                dispersion_at_alpha: d,
                dispersion_at_gamma: g.dispersion,
                dispersion_unscaled: g.dispersion_unscaled,
                ratio: d / g.dispersion,
            }),
        _ => None,
    };
    let gamma_pca = best_collapse(
        &[shape(|r| r.c_over_a_pca), shape(|r| r.b_over_a_pca)],
        0.0,
        8.0,
    );
    let from = (0.9 * n_max as f64).ceil() as u32;
    let late_of = |gs: &[&SpeedGroup], get: fn(&SequenceRow) -> f64| -> Option<Estimate> {
        let per: Vec<f64> = gs
            .iter()
            .flat_map(|g| g.sequences.iter())
            .filter_map(|s| {
                let v: Vec<f64> = s.iter().filter(|r| r.impact >= from).map(get).collect();
                (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
            })
            .collect();
        mean_with_error(&per)
    };
    let saturated_speeds: Vec<f64> = levels
        .iter()
        .filter(|l| l.saturated())
        .map(|l| l.v0)
        .collect();
    let sat: Vec<&SpeedGroup> = groups
        .iter()
        .filter(|g| saturated_speeds.contains(&g.v0))
        .collect();
    let late = |get: fn(&SequenceRow) -> f64| late_of(&sat, get).map(|e| e.value);
    let late_ratios = groups
        .iter()
        .map(|g| {
            (
                g.v0,
                late_of(&[g], |r| r.c_over_a()),
                late_of(&[g], |r| r.b_over_a()),
            )
        })
        .collect();
    Laws {
        n_max,
        asymptotes,
        levels,
        critical,
        critical_points,
        plateau,
        abrasion,
        late_ratios,
        alpha,
        alpha_lifetime,
        gamma_speeds,
        gamma,
        gamma_pca,
        gamma_at_alpha,
        saturated_speeds,
        saturated_c_over_a: late(|r| r.c_over_a()),
        saturated_b_over_a: late(|r| r.b_over_a()),
    }
}

/// What `attrition analyze` computes beyond the data: the bootstrap of its errors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AnalyzeParams {
    /// Bootstrap resamplings of the sequences (within every speed) for the errors. Default
    /// 200. Range: 2 to 100,000.
    pub bootstrap: usize,
    /// Seed of the bootstrap (ChaCha8). Default 1.
    pub seed: u64,
}

impl Default for AnalyzeParams {
    fn default() -> Self {
        Self {
            bootstrap: 200,
            seed: crate::DEFAULT_SEED,
        }
    }
}

impl AnalyzeParams {
    /// Checks every field; the error names the flag.
    pub fn validate(&self) -> Result<(), crate::error::InputError> {
        if !(2..=100_000).contains(&self.bootstrap) {
            return Err(crate::error::InputError::new(
                "--bootstrap",
                self.bootstrap,
                "must be 2 to 100,000 resamplings",
            ));
        }
        Ok(())
    }

    /// [`scaling_laws_with_errors`] with these parameters.
    pub fn laws(&self, groups: &[SpeedGroup]) -> (Laws, Vec<Laws>) {
        scaling_laws_with_errors(groups, self.bootstrap, self.seed)
    }
}

/// The laws and their bootstrap replicates (`b` resamplings of the sequences within every
/// speed, ChaCha8 from `seed`), in parallel; the replicates depend on the seed only.
pub fn scaling_laws_with_errors(groups: &[SpeedGroup], b: usize, seed: u64) -> (Laws, Vec<Laws>) {
    use rayon::prelude::*;
    let laws = scaling_laws(groups);
    let reps = (0..b)
        .into_par_iter()
        .map(|k| scaling_laws(&resample(groups, crate::tasks::task_seed(seed, k as u64))))
        .collect();
    (laws, reps)
}

/// Standard deviation of the finite replicates of a bootstrap (0 with fewer than two).
pub fn bootstrap_err(values: &[f64]) -> f64 {
    let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    std_dev(&v)
}

/// Resamples the sequences of every speed with replacement (ChaCha8 from `seed`).
pub fn resample(groups: &[SpeedGroup], seed: u64) -> Vec<SpeedGroup> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    groups
        .iter()
        .map(|g| SpeedGroup {
            v0: g.v0,
            sequences: (0..g.sequences.len())
                .map(|_| g.sequences[rng.random_range(0..g.sequences.len())].clone())
                .collect(),
        })
        .collect()
}

/// `value ± err` of a point estimate and its bootstrap replicates.
pub fn estimate(value: f64, replicates: &[f64]) -> Estimate {
    Estimate {
        value,
        err: bootstrap_err(replicates),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_asymptote_of_an_exact_curve_is_found() {
        let c: Curve = (0..=400)
            .map(|n| (n as f64, 0.3 + 0.7 * (-(n as f64) / 40.0).exp()))
            .collect();
        let f = fit_asymptote(&c);
        assert!(
            (f.m_a - 0.3).abs() < 1e-6 && (f.n_c - 40.0).abs() < 1e-3,
            "{f:?}"
        );
        assert!(f.reached);
    }

    #[test]
    fn the_critical_speed_and_exponent_of_an_exact_law_are_found() {
        let pts: Vec<(f64, f64)> = [10.0, 15.0, 20.0, 25.0, 30.0, 45.0]
            .iter()
            .map(|&v: &f64| {
                (
                    v,
                    if v < 35.0 {
                        2e-6 * (35.0 - v).powf(4.2)
                    } else {
                        0.0
                    },
                )
            })
            .collect();
        let c = fit_critical(&pts).unwrap();
        assert!(
            (c.v_c - 35.0).abs() < 1e-3 && (c.beta - 4.2).abs() < 1e-3,
            "{c:?}"
        );
    }

    #[test]
    fn curves_of_one_law_collapse_at_its_exponent() {
        // y = exp(−N v0^2.1 / 5000): lifetimes N_c = 5000 v0^−2.1.
        let curves: Vec<(f64, Curve)> = [20.0, 30.0, 45.0]
            .iter()
            .map(|&v: &f64| {
                (
                    v,
                    (0..=400)
                        .map(|n| (n as f64, (-(n as f64) * v.powf(2.1) / 5000.0).exp()))
                        .collect(),
                )
            })
            .collect();
        let c = best_collapse(std::slice::from_ref(&curves), 0.0, 5.0).unwrap();
        assert!((c.exponent - 2.1).abs() < 0.02, "{c:?}");
        assert!(c.dispersion < 1e-3 * c.dispersion_unscaled);
        let lifetimes: Vec<(f64, f64)> = curves
            .iter()
            .map(|(v, c)| (*v, fit_asymptote(c).n_c))
            .collect();
        assert!((lifetime_exponent(&lifetimes).unwrap() - 2.1).abs() < 1e-3);
        // Flat curves determine nothing.
        let flat: Vec<(f64, Curve)> = [20.0, 30.0]
            .iter()
            .map(|&v| (v, vec![(1.0, 0.7), (400.0, 0.7)]))
            .collect();
        assert!(best_collapse(&[flat], 0.0, 5.0).is_none());
    }

    /// Sequences whose mass follows `m_r = 0.3 + 0.7 exp(−N v0^2.1 / 5000)` and whose shape is
    /// `shape(μ, N v0^3)`.
    fn synthetic(shape: fn(f64, f64) -> (f64, f64)) -> Vec<SpeedGroup> {
        [20.0f64, 30.0, 45.0]
            .iter()
            .map(|&v0| SpeedGroup {
                v0,
                sequences: vec![(0..=400u32)
                    .map(|n| {
                        let m_r = 0.3 + 0.7 * (-(n as f64) * v0.powf(2.1) / 5000.0).exp();
                        let (c_over_a, b_over_a) = shape(1.0 - m_r, n as f64 * v0.powi(3));
                        SequenceRow {
                            v0,
                            sample: 0,
                            impact: n,
                            m_r,
                            mu: 1.0 - m_r,
                            shape: crate::shape::Descriptors::new_solid(
                                c_over_a, b_over_a, 0.8, m_r,
                            ),
                            n_fragments: 1,
                            broken_beams: 1,
                            a: 1.0,
                            b: b_over_a,
                            c: c_over_a,
                            c_over_a_pca: c_over_a,
                            b_over_a_pca: b_over_a,
                            particles: 100,
                            beams_intact: 100,
                            m_1st: 1.0,
                            steps: 1,
                            s_over_s0_undamaged: None,
                            s_over_s0_first_layer: None,
                        }
                    })
                    .collect()],
            })
            .collect()
    }

    #[test]
    fn shapes_that_are_functions_of_mu_collapse_at_alpha() {
        // μ-universality: c/a, b/a functions of μ alone collapse with γ = α.
        let laws = scaling_laws(&synthetic(|mu, _| (0.7 + 0.2 * mu, 0.86 + 0.1 * mu * mu)));
        let (alpha, gamma) = (laws.alpha.unwrap(), laws.gamma.unwrap());
        assert!((alpha.exponent - 2.1).abs() < 0.02, "{alpha:?}");
        assert!((gamma.exponent - 2.1).abs() < 0.05, "{gamma:?}");
        let g = laws.gamma_at_alpha.unwrap();
        assert!(g.ratio < 1.1, "{g:?}");
        assert!(
            g.dispersion_at_alpha < 1e-3 * g.dispersion_unscaled,
            "{g:?}"
        );
        // A shape that follows N v0^3 instead: γ = 3, and α does not collapse it.
        let laws = scaling_laws(&synthetic(|_, x| {
            let e = (-x / 2e5).exp();
            (0.9 - 0.2 * e, 0.95 - 0.1 * e)
        }));
        let gamma = laws.gamma.unwrap();
        assert!((gamma.exponent - 3.0).abs() < 0.05, "{gamma:?}");
        let g = laws.gamma_at_alpha.unwrap();
        assert!(g.ratio > 10.0, "{g:?}");
    }

    #[test]
    fn the_plateau_reading_brackets_v_c_between_levelled_and_falling_residues() {
        // Residues that level off at 10, 20 m/s (loss below 1 % in the last quarter), one
        // still falling at 40 m/s, and a small fragment that stops again at 80 m/s.
        let curve = |f: &dyn Fn(f64) -> f64| -> Curve {
            (0..=400).map(|n| (n as f64, f(n as f64))).collect()
        };
        let mass = vec![
            (10.0, curve(&|n| 0.99 + 0.01 * (-n / 20.0).exp())),
            (20.0, curve(&|n| 0.9 + 0.1 * (-n / 40.0).exp())),
            (40.0, curve(&|n| 1.0 - n / 800.0)),
            (80.0, curve(&|n| 0.01 + 0.99 * (-n / 10.0).exp())),
        ];
        let p = plateau_reading(&mass).unwrap();
        assert_eq!(p.levelled_up_to, Some(20.0));
        assert_eq!(p.first_not_levelled, Some(40.0));
        let v = p.v_c.unwrap();
        assert!((v.value - 800f64.sqrt()).abs() < 1e-12);
        assert!((v.err / v.value - 0.5 * 2f64.ln()).abs() < 1e-12);
        // (m(300) − m(400)) / m(300) of the straight line: 0.125 / 0.625.
        assert!((p.late_loss[2].1 - 0.2).abs() < 1e-12);
        // Every speed levelled: no upper end, no v_c.
        let p = plateau_reading(&mass[..2]).unwrap();
        assert_eq!((p.first_not_levelled, p.v_c), (None, None));
    }

    /// Sequences of one speed each whose mean mass follows `mass(v0, N)` and shape
    /// `shape(v0, N)`, `N = 0 … 400`.
    fn groups_of(
        speeds: &[f64],
        mass: &dyn Fn(f64, f64) -> f64,
        shape: &dyn Fn(f64, f64) -> (f64, f64),
    ) -> Vec<SpeedGroup> {
        let mut gs = synthetic(|_, _| (0.7, 0.86));
        let template = gs.remove(0).sequences.remove(0)[0];
        speeds
            .iter()
            .map(|&v0| SpeedGroup {
                v0,
                sequences: vec![(0..=400u32)
                    .map(|n| {
                        let m_r = mass(v0, n as f64);
                        let (c, b) = shape(v0, n as f64);
                        SequenceRow {
                            v0,
                            impact: n,
                            m_r,
                            mu: 1.0 - m_r,
                            shape: crate::shape::Descriptors::new_solid(c, b, 0.8, m_r),
                            b,
                            c,
                            c_over_a_pca: c,
                            b_over_a_pca: b,
                            ..template
                        }
                    })
                    .collect()],
            })
            .collect()
    }

    /// `m_r^a` is the level a residue reached, never an asymptote above the data: a residue
    /// still falling at the end has none, whatever its exponential fit says.
    #[test]
    fn m_r_a_is_read_from_a_reached_plateau_only() {
        let gs = groups_of(
            &[10.0, 20.0],
            &|v0, n| {
                if v0 < 15.0 {
                    0.6 + 0.4 * (-n / 30.0).exp()
                } else {
                    // Falls by 3 % per hundred impacts to the end: its fit's m_a (~0) is an
                    // extrapolation, and the mean after the last impact only a bound.
                    1.0 - 0.03 * n / 100.0
                }
            },
            &|_, _| (0.7, 0.86),
        );
        let laws = scaling_laws(&gs);
        let (slow, fast) = (laws.levels[0], laws.levels[1]);
        assert!(slow.mass_levelled && (slow.m_plateau.unwrap() - 0.6).abs() < 1e-4);
        assert!(!fast.mass_levelled && fast.m_plateau.is_none(), "{fast:?}");
        assert!((fast.late_loss.unwrap() - 0.03 / 0.91).abs() < 1e-12);
        // Neither shape rose: no γ, no saturation value.
        assert!(laws.gamma_speeds.is_empty() && laws.gamma.is_none());
        assert!(laws.saturated_speeds.is_empty() && laws.saturated_c_over_a.is_none());
    }

    /// `v_c`, `β` need four levelled speeds above the floor (one degree of freedom): with
    /// three there is no fit; with four the exact law is found.
    #[test]
    fn the_critical_fit_needs_a_degree_of_freedom() {
        let law = |v0: f64| 2e-6 * (35.0f64 - v0).max(0.0).powf(4.2);
        let mass = move |v0: f64, n: f64| {
            let m_a = law(v0);
            m_a + (1.0 - m_a) * (-n / 20.0).exp()
        };
        let flat = |_: f64, _: f64| (0.7, 0.86);
        let laws = scaling_laws(&groups_of(&[10.0, 15.0, 20.0, 45.0], &mass, &flat));
        assert_eq!(laws.critical_points, 3);
        assert!(laws.critical.is_none());
        // 30 m/s keeps m_r^a = 1.7e-3, below the floor: four points, one degree of freedom.
        let laws = scaling_laws(&groups_of(
            &[10.0, 15.0, 20.0, 25.0, 30.0, 45.0],
            &mass,
            &flat,
        ));
        assert_eq!(laws.critical_points, 4);
        let c = laws.critical.unwrap();
        assert!(
            (c.v_c - 35.0).abs() < 1e-3 && (c.beta - 4.2).abs() < 1e-3,
            "{c:?}"
        );
        assert_eq!(laws.abrasion, [10.0, 15.0, 20.0, 25.0, 30.0]);
    }

    /// `γ` only from speeds whose ratios rise; saturation values only where mass and shape
    /// both levelled off after the rise.
    #[test]
    fn gamma_and_saturation_only_where_the_shape_rose_and_levelled() {
        let mass = |v0: f64, n: f64| 0.4 + 0.6 * (-n * v0 * v0 / 4e4).exp();
        // 10 m/s: flat; 20, 30, 40 m/s: c/a, b/a rise as one curve of N v0^3 towards 0.86 /
        // 0.93, still rising at 20 m/s (lifetime 400 impacts), levelled at 30 and 40.
        let shape = |v0: f64, n: f64| {
            if v0 < 15.0 {
                (0.7, 0.86)
            } else {
                let e = (-n * v0.powi(3) / 3.2e6).exp();
                (0.86 - 0.16 * e, 0.93 - 0.07 * e)
            }
        };
        let laws = scaling_laws(&groups_of(&[10.0, 20.0, 30.0, 40.0], &mass, &shape));
        assert_eq!(laws.gamma_speeds, [20.0, 30.0, 40.0]);
        let g = laws.gamma.unwrap().exponent;
        assert!((g - 3.0).abs() < 0.05, "{g}");
        assert_eq!(laws.saturated_speeds, [30.0, 40.0]);
        // The mean over the two speeds' last tenths (30 m/s is 0.006 below its level there).
        let late = |v0: f64, f: fn((f64, f64)) -> f64| {
            (360..=400).map(|n| f(shape(v0, n as f64))).sum::<f64>() / 41.0
        };
        let want_c = (late(30.0, |s| s.0) + late(40.0, |s| s.0)) / 2.0;
        let c = laws.saturated_c_over_a.unwrap();
        assert!(
            (c - want_c).abs() < 1e-12 && (c - 0.86).abs() < 0.01,
            "{c} {want_c}"
        );
        let l = laws.levels[1];
        assert!(
            l.shape_rises && !l.shape_levelled && !l.saturated(),
            "{l:?}"
        );
        let l = laws.levels[0];
        assert!(!l.shape_rises && !l.saturated(), "{l:?}");
    }

    #[test]
    fn an_exponent_beyond_the_range_is_not_determined() {
        // exp(−N/τ(v0)) with τ ∝ v0^−10 collapses at α = 10: on [0, 8] the dispersion still
        // falls at the range's end, a bound, not an exponent; on [0, 12] it is found.
        let c = |tau: f64| -> Curve {
            (0..=400)
                .map(|n| (n as f64, (-(n as f64) / tau).exp()))
                .collect()
        };
        let fam = vec![vec![
            (20.0, c(100.0)),
            (30.0, c(100.0 * (20.0f64 / 30.0).powi(10))),
        ]];
        assert_eq!(best_collapse(&fam, 0.0, 8.0), None);
        let a = best_collapse(&fam, 0.0, 12.0).unwrap().exponent;
        assert!((a - 10.0).abs() < 0.05, "{a}");
    }
}
