//! The energy phase diagram of single impacts (docs/analysis.md §1; the paper's "three energy phases"):
//!
//! * `v_f`, the fragmentation velocity: the maximum of the mean second-largest fragment mass
//!   `⟨m_2nd⟩(v0)` over samples and orientations. The discrete maximum is refined by a parabola
//!   through it and its two neighbours in `ln v0`; its uncertainty is the standard deviation of
//!   the same estimate over bootstrap resamples of the samples at each velocity.
//! * `v_a`, the onset of damage: the smallest `v0` at which a first beam breaks, found by
//!   bisection per sample ([`bisect_threshold`]); mean and standard error over samples.
//! * `v(1 %)`, a second onset definition: the speed at which one impact abrades 1 % of the
//!   mass, `1 − m_1st = 0.01`, interpolated per orientation on the grid ([`loss_onset`]).
//! * Pooling independent packings ([`pool`]): the packings' estimates as draws of one
//!   random effect, so the error covers the spread between packings.
//! * The fragment mass distribution ([`log_histogram`]).

use crate::dem::impact::row::ImpactRow;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// A value with its uncertainty (one standard deviation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// The value.
    pub value: f64,
    /// Its standard uncertainty.
    pub err: f64,
}

/// Mean of `m_2nd` (and `m_1st`) per distinct `v0`, ascending in `v0`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeanCurve {
    /// The velocities.
    pub v0: Vec<f64>,
    /// `⟨m_1st⟩` at each.
    pub m_1st: Vec<f64>,
    /// `⟨m_2nd⟩` at each.
    pub m_2nd: Vec<f64>,
    /// Number of impacts at each.
    pub count: Vec<usize>,
}

/// Groups `rows` by `v0` and averages.
pub fn mean_curve(rows: &[ImpactRow]) -> MeanCurve {
    let groups = group_by_v0(rows);
    let mean =
        |g: &[ImpactRow], f: fn(&ImpactRow) -> f64| g.iter().map(f).sum::<f64>() / g.len() as f64;
    MeanCurve {
        v0: groups.iter().map(|g| g[0].v0).collect(),
        m_1st: groups.iter().map(|g| mean(g, |r| r.m_1st)).collect(),
        m_2nd: groups.iter().map(|g| mean(g, |r| r.m_2nd)).collect(),
        count: groups.iter().map(|g| g.len()).collect(),
    }
}

fn group_by_v0(rows: &[ImpactRow]) -> Vec<Vec<ImpactRow>> {
    let mut sorted: Vec<ImpactRow> = rows.to_vec();
    sorted.sort_by(|a, b| a.v0.total_cmp(&b.v0).then(a.sample.cmp(&b.sample)));
    let mut out: Vec<Vec<ImpactRow>> = Vec::new();
    for r in sorted {
        match out.last_mut() {
            Some(g) if g[0].v0 == r.v0 => g.push(r),
            _ => out.push(vec![r]),
        }
    }
    out
}

/// The location of the maximum of `y(x)`, refined by a parabola in `ln x` through the largest
/// point and its neighbours (the discrete maximum at either end is returned as it is).
pub fn peak_location(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.is_empty() || x.len() != y.len() {
        return None;
    }
    let k = (0..y.len()).max_by(|&i, &j| y[i].total_cmp(&y[j]))?;
    if k == 0 || k + 1 == x.len() || x[k - 1] <= 0.0 {
        return Some(x[k]);
    }
    let (u0, u1, u2) = (x[k - 1].ln(), x[k].ln(), x[k + 1].ln());
    let (y0, y1, y2) = (y[k - 1], y[k], y[k + 1]);
    // Vertex of the parabola through three points.
    let d01 = (y1 - y0) / (u1 - u0);
    let d12 = (y2 - y1) / (u2 - u1);
    let curv = (d12 - d01) / (u2 - u0);
    if curv >= 0.0 {
        return Some(x[k]);
    }
    let u = 0.5 * (u0 + u1) - d01 / (2.0 * curv);
    Some(u.clamp(u0, u2).exp())
}

/// `v_f` from single impacts: the refined maximum of `⟨m_2nd⟩(v0)`, with a bootstrap
/// uncertainty from `resamples` resamplings (seeded, so the result is reproducible).
pub fn fragmentation_velocity(rows: &[ImpactRow], resamples: usize, seed: u64) -> Option<Estimate> {
    let groups = group_by_v0(rows);
    let x: Vec<f64> = groups.iter().map(|g| g[0].v0).collect();
    let y: Vec<f64> = groups
        .iter()
        .map(|g| g.iter().map(|r| r.m_2nd).sum::<f64>() / g.len() as f64)
        .collect();
    let value = peak_location(&x, &y)?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut boot = Vec::with_capacity(resamples);
    for _ in 0..resamples {
        let yb: Vec<f64> = groups
            .iter()
            .map(|g| {
                (0..g.len())
                    .map(|_| g[rng.random_range(0..g.len())].m_2nd)
                    .sum::<f64>()
                    / g.len() as f64
            })
            .collect();
        if let Some(p) = peak_location(&x, &yb) {
            boot.push(p);
        }
    }
    Some(Estimate {
        value,
        err: std_dev(&boot),
    })
}

/// Mean and standard error of per-sample thresholds.
pub fn mean_with_error(values: &[f64]) -> Option<Estimate> {
    if values.is_empty() {
        return None;
    }
    let n = values.len() as f64;
    Some(Estimate {
        value: values.iter().sum::<f64>() / n,
        err: std_dev(values) / n.sqrt(),
    })
}

/// The ratio `a/b` of two independent estimates, with first-order error propagation
/// `σ(a/b) = |a/b| √((σ_a/a)² + (σ_b/b)²)`.
pub fn ratio_with_error(a: Estimate, b: Estimate) -> Estimate {
    let r = a.value / b.value;
    Estimate {
        value: r,
        err: r.abs() * ((a.err / a.value).powi(2) + (b.err / b.value).powi(2)).sqrt(),
    }
}

/// The onset of mass loss of one orientation: the smallest `v0` at which one impact removes
/// the fraction `loss` of the body from its largest fragment, `1 − m_1st ≥ loss`, linearly
/// interpolated in `(ln v0, 1 − m_1st)` between the last grid speed below and the first at or
/// above it. `None` if the grid never reaches `loss` or starts above it.
pub fn loss_onset_of(rows: &[ImpactRow], s: u32, loss: f64) -> Option<f64> {
    let mut r: Vec<&ImpactRow> = rows.iter().filter(|r| r.sample == s).collect();
    r.sort_by(|a, b| a.v0.total_cmp(&b.v0));
    let k = r.iter().position(|r| 1.0 - r.m_1st >= loss)?;
    if k == 0 {
        return None;
    }
    let (a, b) = (r[k - 1], r[k]);
    let (la, lb) = (1.0 - a.m_1st, 1.0 - b.m_1st);
    let t = ((loss - la) / (lb - la)).clamp(0.0, 1.0);
    Some((a.v0.ln() + t * (b.v0.ln() - a.v0.ln())).exp())
}

/// `v(loss)` over orientations: mean and standard error of [`loss_onset_of`] over the
/// orientations whose grid brackets it, and the indices of those whose grid does not.
pub fn loss_onset(rows: &[ImpactRow], loss: f64) -> (Option<Estimate>, Vec<u32>) {
    let mut samples: Vec<u32> = rows.iter().map(|r| r.sample).collect();
    samples.sort_unstable();
    samples.dedup();
    let mut v = Vec::new();
    let mut missed = Vec::new();
    for s in samples {
        match loss_onset_of(rows, s, loss) {
            Some(x) => v.push(x),
            None => missed.push(s),
        }
    }
    (mean_with_error(&v), missed)
}

/// An estimate pooled over independent packings of the same statistics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pooled {
    /// Mean over the packings.
    pub value: f64,
    /// Its uncertainty: `√(max(s², ⟨σ_i²⟩)/P)`, the random-effects error of the mean of `P`
    /// packing estimates with sample variance `s²` between them and stated errors `σ_i`
    /// (the spread between packings estimates both sources together; with few packings it is
    /// itself uncertain, so it is never taken below what the stated errors alone give).
    pub err: f64,
    /// `s/√P`, the error from the spread between packings alone.
    pub err_between: f64,
    /// `√(⟨σ_i²⟩/P)`, the error from the packings' stated errors alone.
    pub err_within: f64,
    /// `s`, the standard deviation between the packings' values.
    pub spread: f64,
    /// Number of packings `P`.
    pub packings: usize,
}

/// Pools the estimates of independent packings ([`Pooled`]). `None` for an empty list.
pub fn pool(e: &[Estimate]) -> Option<Pooled> {
    if e.is_empty() {
        return None;
    }
    let p = e.len() as f64;
    let values: Vec<f64> = e.iter().map(|x| x.value).collect();
    let s = std_dev(&values);
    let within2 = e.iter().map(|x| x.err * x.err).sum::<f64>() / p;
    Some(Pooled {
        value: values.iter().sum::<f64>() / p,
        err: ((s * s).max(within2) / p).sqrt(),
        err_between: s / p.sqrt(),
        err_within: (within2 / p).sqrt(),
        spread: s,
        packings: e.len(),
    })
}

/// A histogram with logarithmic bins: `edges` (ascending, `counts.len() + 1` of them) and the
/// number of values in `[edges[k], edges[k+1])` (the last bin closed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogHistogram {
    /// Bin edges.
    pub edges: Vec<f64>,
    /// Values per bin.
    pub counts: Vec<usize>,
}

/// Histogram of the positive `values` in `bins_per_decade` log bins from `lo` to `hi`
/// (values outside are not counted).
pub fn log_histogram(values: &[f64], lo: f64, hi: f64, bins_per_decade: usize) -> LogHistogram {
    let decades = (hi / lo).log10();
    let n = ((decades * bins_per_decade as f64).ceil() as usize).max(1);
    let edges: Vec<f64> = (0..=n)
        .map(|k| lo * 10f64.powf(decades * k as f64 / n as f64))
        .collect();
    let mut counts = vec![0; n];
    for &v in values {
        if !(v >= lo && v <= hi) {
            continue;
        }
        let k = ((v / lo).log10() / decades * n as f64).floor() as usize;
        counts[k.min(n - 1)] += 1;
    }
    LogHistogram { edges, counts }
}

/// Sample standard deviation (0 for fewer than two values).
pub fn std_dev(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0)).sqrt()
}

/// Bisection for the threshold of a monotone predicate: `lo` must give `false`, `hi` `true`;
/// returns the bracket `(lo, hi)` once `hi − lo ≤ tol·hi`, or an error with the failing end.
pub fn bisect_threshold<E>(
    mut lo: f64,
    mut hi: f64,
    tol: f64,
    mut above: impl FnMut(f64) -> Result<bool, E>,
) -> Result<Result<(f64, f64), BracketError>, E> {
    if above(lo)? {
        return Ok(Err(BracketError::LowAlreadyAbove { lo }));
    }
    if !above(hi)? {
        return Ok(Err(BracketError::HighNotAbove { hi }));
    }
    while hi - lo > tol * hi {
        let mid = 0.5 * (lo + hi);
        if above(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(Ok((lo, hi)))
}

/// Why a bisection could not start.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum BracketError {
    /// The lower end is already above the threshold.
    #[error("the lower end v0 = {lo} is already above the threshold; lower it")]
    LowAlreadyAbove {
        /// The lower end.
        lo: f64,
    },
    /// The upper end is not above the threshold.
    #[error("the upper end v0 = {hi} is not above the threshold; raise it")]
    HighNotAbove {
        /// The upper end.
        hi: f64,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(v0: f64, sample: u32, m_2nd: f64) -> ImpactRow {
        ImpactRow {
            v0,
            sample,
            m_1st: 1.0 - m_2nd,
            m_2nd,
            n_fragments: 2,
            broken_beams: 1,
            steps: 1,
        }
    }

    #[test]
    fn peak_of_a_lognormal_bump_is_found() {
        // m_2nd = exp(−(ln v − ln 30)²): the peak is at v = 30 exactly, and a parabola in ln v
        // through three samples of a Gaussian in ln v is close to it.
        let v: Vec<f64> = (0..15).map(|k| 10.0 * 1.15f64.powi(k)).collect();
        let rows: Vec<ImpactRow> = v
            .iter()
            .flat_map(|&x| {
                let m = (-(x.ln() - 30f64.ln()).powi(2)).exp() * 0.3;
                (0..4).map(move |s| row(x, s, m))
            })
            .collect();
        let e = fragmentation_velocity(&rows, 50, 1).unwrap();
        assert!((e.value - 30.0).abs() < 0.5, "{e:?}");
        assert!(e.err < 1e-12, "identical samples have no spread: {e:?}");
        let c = mean_curve(&rows);
        assert_eq!(c.v0.len(), 15);
        assert!(c.count.iter().all(|&n| n == 4));
    }

    #[test]
    fn bisection_brackets_the_threshold() {
        let r: Result<_, ()> = bisect_threshold(1.0, 10.0, 1e-6, |v| Ok(v >= std::f64::consts::E));
        let (lo, hi) = r.unwrap().unwrap();
        assert!(lo < std::f64::consts::E && hi >= std::f64::consts::E && hi - lo < 1e-5);
        let bad: Result<_, ()> = bisect_threshold(5.0, 10.0, 1e-3, |v| Ok(v > 1.0));
        assert_eq!(bad.unwrap(), Err(BracketError::LowAlreadyAbove { lo: 5.0 }));
    }

    #[test]
    fn ratio_propagates_relative_errors() {
        let r = ratio_with_error(
            Estimate {
                value: 3.0,
                err: 0.3,
            },
            Estimate {
                value: 4.0,
                err: 0.4,
            },
        );
        assert!((r.value - 0.75).abs() < 1e-15);
        assert!((r.err - 0.75 * 0.02f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn loss_onset_interpolates_in_log_speed() {
        let mk = |v0: f64, s: u32, loss: f64| ImpactRow {
            m_1st: 1.0 - loss,
            ..row(v0, s, 0.0)
        };
        let rows = vec![
            mk(1.0, 0, 0.0),
            mk(10.0, 0, 0.005),
            mk(100.0, 0, 0.015),
            mk(1.0, 1, 0.02),
            mk(10.0, 1, 0.03),
        ];
        // Orientation 0: halfway from 0.005 to 0.015 is 0.01, at √(10·100) in log speed.
        let v = loss_onset_of(&rows, 0, 0.01).unwrap();
        assert!((v - 1000f64.sqrt()).abs() < 1e-9, "{v}");
        let (e, missed) = loss_onset(&rows, 0.01);
        assert_eq!(missed, vec![1]);
        assert!((e.unwrap().value - v).abs() < 1e-12);
    }

    #[test]
    fn pooling_covers_the_spread_between_packings() {
        let e = |value, err| Estimate { value, err };
        // Three packings that disagree by much more than their stated errors.
        let p = pool(&[e(200.0, 5.0), e(290.0, 5.0), e(260.0, 5.0)]).unwrap();
        assert!((p.value - 250.0).abs() < 1e-12);
        let s = std_dev(&[200.0, 290.0, 260.0]);
        assert!((p.err - s / 3f64.sqrt()).abs() < 1e-12 && p.err > 5.0);
        // Three that agree: the stated errors remain.
        let q = pool(&[e(1.0, 0.3), e(1.0, 0.3), e(1.0, 0.3)]).unwrap();
        assert!((q.err - 0.3 / 3f64.sqrt()).abs() < 1e-12 && q.err_between == 0.0);
    }

    #[test]
    fn log_histogram_counts_each_value_once() {
        let h = log_histogram(&[1e-4, 2e-4, 1e-2, 0.5, 1.0, 2.0], 1e-4, 1.0, 2);
        assert_eq!(h.counts.len(), 8);
        assert_eq!(h.counts.iter().sum::<usize>(), 5);
        assert_eq!(h.counts[0], 2);
        assert_eq!(h.counts[7], 2);
    }

    #[test]
    fn mean_and_error() {
        let e = mean_with_error(&[1.0, 2.0, 3.0]).unwrap();
        assert_eq!(e.value, 2.0);
        assert!((e.err - 1.0 / 3f64.sqrt()).abs() < 1e-15);
    }
}
