//! The alignment and the readings of `μ*` (docs/shape.md, docs/analysis.md §4, docs/contracts.md): every model's recorded
//! series on one axis, the relative abraded mass `μ`, and the transition `μ*` of each by both
//! definitions of §5.
//!
//! * **Alignment.** A series is read at the points of a common `μ` grid by linear
//!   interpolation in `μ` between its rows ([`value_at`]); a grid point outside the series'
//!   range of `μ` has no value (nothing is extrapolated). A DEM variant is an ensemble of
//!   sequences: at every grid point, the mean over the sequences that reach it and its standard
//!   error ([`ensemble`]); a flow is one series, its error 0 (its resolution error is measured
//!   in the flows' validation, not here).
//! * **`μ*` (A), intact surface** ([`mu_star_intact`]): the `μ` of the first row with
//!   `S/S0 = 0` (DEM: no particle of the initial outer layer left; GCF: the last face pair
//!   gone). A series whose intact surface never vanishes has none.
//! * **`μ*` (B), bilinear** ([`mu_star_bilinear`]): the break of the constant-then-rising fit
//!   of `b/a(μ)` ([`crate::fitting::bilinear`]) on the window `0 ≤ μ ≤ hi`, reported only
//!   where the data have the shape of the model ([`resolved_break`]); for an ensemble, the fit
//!   of the mean curve on the grid.

use crate::analysis::phase_diagram::{mean_with_error, Estimate};
use crate::fitting::bilinear::{resolved_break, BilinearFit, NoBreak};
use crate::series::{ShapeRow, ShapeSeries};
use crate::shape::Descriptor;
use serde::{Deserialize, Serialize};

/// A descriptor the comparison reads (the `quantity` column of `compare.csv`): every
/// [`Descriptor`] of the one record.
pub type Quantity = Descriptor;

/// Its value in a row, if the model defines it.
fn value_of(q: Quantity, r: &ShapeRow) -> Option<f64> {
    q.of(&r.shape)
}

/// The value of `q` of `s` at `mu`, linearly interpolated between the rows that bracket it;
/// `None` outside the series' range of `μ` or where `q` is undefined. Rows with the same `μ`
/// (DEM impacts that removed nothing) count as one: the last of them.
pub fn value_at(s: &ShapeSeries, q: Quantity, mu: f64) -> Option<f64> {
    let rows = &s.rows;
    let (first, last) = (rows.first()?, rows.last()?);
    if mu < first.mu || mu > last.mu {
        return None;
    }
    // First row with μ > mu: the bracket is the row before it (the last with μ ≤ mu) and it.
    let k = rows.partition_point(|r| r.mu <= mu);
    let lo = &rows[k - 1];
    let Some(hi) = rows.get(k) else {
        return value_of(q, lo);
    };
    let (a, b) = (value_of(q, lo)?, value_of(q, hi)?);
    Some(a + (b - a) * (mu - lo.mu) / (hi.mu - lo.mu))
}

/// A uniform grid `0, d, 2d, … ≤ mu_max`.
pub fn grid(d: f64, mu_max: f64) -> Vec<f64> {
    let n = (mu_max / d + 1e-9).floor() as usize;
    (0..=n).map(|k| k as f64 * d).collect()
}

/// One value of the comparison: a row of `compare.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// `csf`, `gcf` or `dem`.
    pub model: String,
    /// Scheme, speed or pooled set.
    pub variant: String,
    /// Grid `μ`.
    pub mu: f64,
    /// The descriptor.
    pub quantity: Quantity,
    /// Its value (DEM: the mean over sequences).
    pub value: f64,
    /// Standard error (DEM: over sequences; flows: 0).
    pub err: f64,
    /// Sequences that reach this `μ` (1 for a flow).
    pub n: usize,
}

/// The `μ` where `S/S0` of `s` first falls to `level` (linear interpolation between the two
/// rows that bracket the fall; at `level = 0` the first row with `S/S0 = 0`, as
/// [`mu_star_intact`]), and the `μ` step between those rows (the reading's resolution).
/// `None` if it never falls that far (or starts there).
pub fn level_crossing(s: &ShapeSeries, level: f64) -> Option<(f64, f64)> {
    let r = &s.rows;
    (1..r.len())
        .find(|&i| r[i - 1].shape.s_over_s0 > level && r[i].shape.s_over_s0 <= level)
        .map(|i| {
            let (a, b) = (&r[i - 1], &r[i]);
            let f = (a.shape.s_over_s0 - level) / (a.shape.s_over_s0 - b.shape.s_over_s0);
            (a.mu + f * (b.mu - a.mu), b.mu - a.mu)
        })
}

/// The `μ` where the points `(μ, y)` first exceed their first value `y_0` by `threshold`
/// (`y ≥ y_0 + threshold`, linear interpolation between the bracketing points), and the `μ`
/// step between those points; `None` if they never do.
pub fn first_rise(points: &[(f64, f64)], threshold: f64) -> Option<(f64, f64)> {
    let y0 = points.first()?.1 + threshold;
    (1..points.len())
        .find(|&i| points[i - 1].1 < y0 && points[i].1 >= y0)
        .map(|i| {
            let ((x0, a), (x1, b)) = (points[i - 1], points[i]);
            let f = (y0 - a) / (b - a);
            (x0 + f * (x1 - x0), x1 - x0)
        })
}

/// `μ*` (A) at `level` of an ensemble: the mean ± standard error of [`level_crossing`] over
/// the series that fall that far, and how many do not (`None` if none does).
pub fn ensemble_level_crossing(series: &[ShapeSeries], level: f64) -> (Option<MuStar>, usize) {
    let v: Vec<f64> = series
        .iter()
        .filter_map(|s| level_crossing(s, level).map(|c| c.0))
        .collect();
    let missing = series.len() - v.len();
    let Some(Estimate { value, err }) = mean_with_error(&v) else {
        return (None, missing);
    };
    let mut err_is = if v.len() == 1 {
        "a single sequence fell that far: no spread to measure (err 0)".to_string()
    } else {
        format!("standard error over {} sequences", v.len())
    };
    if missing > 0 {
        err_is = format!("{err_is} ({missing} sequences never fell to S/S0 = {level})");
    }
    (Some(MuStar { value, err, err_is }), missing)
}

/// `μ*` (B) by the onset of an ensemble: where the mean `b/a` curve on `grid` (the points
/// reached by half the series) first exceeds its value at `μ = 0` by `threshold`
/// ([`first_rise`]); the error is the bootstrap over the series (`b` resamplings, ChaCha8
/// from `seed`) and half the grid step, in quadrature.
pub fn ensemble_onset(
    series: &[ShapeSeries],
    grid: &[f64],
    threshold: f64,
    b: usize,
    seed: u64,
) -> Result<MuStar, String> {
    use rand::{RngExt, SeedableRng};
    let min_n = (series.len() / 2).max(1);
    let mean = mean_b_over_a(series, grid, min_n);
    let (value, step) = first_rise(&mean, threshold).ok_or_else(|| {
        format!(
            "the mean b/a never exceeds its value at μ = 0 by {threshold} (up to μ = {:.3})",
            mean.last().map_or(0.0, |p| p.0)
        )
    })?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let reps: Vec<f64> = (0..b)
        .filter_map(|_| {
            let pick: Vec<ShapeSeries> = (0..series.len())
                .map(|_| series[rng.random_range(0..series.len())].clone())
                .collect();
            first_rise(&mean_b_over_a(&pick, grid, min_n), threshold).map(|c| c.0)
        })
        .collect();
    let boot = crate::analysis::scaling::bootstrap_err(&reps);
    let half = 0.5 * step;
    Ok(MuStar {
        value,
        err: (boot * boot + half * half).sqrt(),
        err_is: format!(
            "bootstrap over {} sequences ({} of {b} resamplings rose by {threshold}, sd {boot:.4}) and half the grid step ({half:.4}), in quadrature",
            series.len(),
            reps.len()
        ),
    })
}

/// Mean ± standard error of `q` over the series of an ensemble at every grid point reached by
/// at least `min_n` of them. `model` and `variant` label the points.
pub fn ensemble(
    model: &str,
    variant: &str,
    series: &[ShapeSeries],
    q: Quantity,
    grid: &[f64],
    min_n: usize,
) -> Vec<Point> {
    grid.iter()
        .filter_map(|&mu| {
            let v: Vec<f64> = series.iter().filter_map(|s| value_at(s, q, mu)).collect();
            if v.len() < min_n.max(1) {
                return None;
            }
            let Estimate { value: mean, err } = mean_with_error(&v)?;
            Some(Point {
                model: model.into(),
                variant: variant.into(),
                mu,
                quantity: q,
                value: mean,
                err,
                n: v.len(),
            })
        })
        .collect()
}

/// `μ*` (A): `μ` of the first row with `S/S0 = 0`.
pub fn mu_star_intact(s: &ShapeSeries) -> Option<f64> {
    s.rows
        .iter()
        .find(|r| r.shape.s_over_s0 <= 0.0)
        .map(|r| r.mu)
}

/// `μ*` (B): the resolved bilinear break of the `(μ, b/a)` points with `μ ≤ hi` (the fit sees
/// the window's points only; [`resolved_break`] restricts the break, not the data).
pub fn mu_star_bilinear(points: &[(f64, f64)], hi: f64) -> Result<BilinearFit, NoBreak> {
    let (x, y): (Vec<f64>, Vec<f64>) = points.iter().filter(|p| p.0 <= hi).copied().unzip();
    resolved_break(&x, &y, 0.0, hi)
}

/// A `μ*` with its error and what the error covers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MuStar {
    /// The value.
    pub value: f64,
    /// Its error (one standard deviation, or the stated resolution).
    pub err: f64,
    /// What `err` is.
    pub err_is: String,
}

/// `b/a` of `series` on `grid` (mean over the series that reach each point, all of them at
/// least `min_n`).
pub fn mean_b_over_a(series: &[ShapeSeries], grid: &[f64], min_n: usize) -> Vec<(f64, f64)> {
    ensemble("", "", series, Quantity::BOverA, grid, min_n)
        .into_iter()
        .map(|p| (p.mu, p.value))
        .collect()
}

/// `μ*` (B) on `[0, hi]` and the window's share of its error: the largest change of the break
/// when the window's end moves to `hi ± dw` (ends where no break resolves are skipped).
pub fn bilinear_with_window(
    points: &[(f64, f64)],
    hi: f64,
    dw: f64,
) -> Result<(f64, f64), NoBreak> {
    let at = mu_star_bilinear(points, hi)?.mu_star;
    let moved = [hi - dw, hi + dw]
        .iter()
        .filter_map(|&h| mu_star_bilinear(points, h).ok())
        .map(|f| (f.mu_star - at).abs())
        .fold(0.0, f64::max);
    Ok((at, moved))
}

/// `μ*` (A) of an ensemble: the mean ± standard error over the series whose intact surface
/// vanishes, and how many do not (`None` if none does).
pub fn ensemble_mu_star_intact(series: &[ShapeSeries]) -> (Option<MuStar>, usize) {
    let v: Vec<f64> = series.iter().filter_map(mu_star_intact).collect();
    let missing = series.len() - v.len();
    let Some(Estimate { value, err }) = mean_with_error(&v) else {
        return (None, missing);
    };
    let m = MuStar {
        value,
        err,
        err_is: format!("standard error over {} sequences", v.len()),
    };
    (Some(m), missing)
}

/// `μ*` (B) of an ensemble on `grid`: the break of the mean `b/a` curve on `[0, hi]` (none
/// when the mean curve — the points reached by half the series — stops short of `hi`); the
/// error combines the bootstrap over the series (`b` resamplings, ChaCha8 from `seed`) and
/// the window's share ([`bilinear_with_window`]) in quadrature.
pub fn ensemble_mu_star_bilinear(
    series: &[ShapeSeries],
    grid: &[f64],
    hi: f64,
    dw: f64,
    b: usize,
    seed: u64,
) -> Result<MuStar, String> {
    use rand::{RngExt, SeedableRng};
    let min_n = (series.len() / 2).max(1);
    let mean = mean_b_over_a(series, grid, min_n);
    let reach = mean.last().map_or(0.0, |p| p.0);
    if reach < hi {
        return Err(format!(
            "the sequences reach μ = {reach:.3} only (half of them at least), short of the window end {hi}: no break on it"
        ));
    }
    let (value, window) = bilinear_with_window(&mean, hi, dw).map_err(|e| e.to_string())?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let reps: Vec<f64> = (0..b)
        .filter_map(|_| {
            let pick: Vec<ShapeSeries> = (0..series.len())
                .map(|_| series[rng.random_range(0..series.len())].clone())
                .collect();
            mu_star_bilinear(&mean_b_over_a(&pick, grid, min_n), hi)
                .ok()
                .map(|f| f.mu_star)
        })
        .collect();
    let boot = crate::analysis::scaling::bootstrap_err(&reps);
    Ok(MuStar {
        value,
        err: (boot * boot + window * window).sqrt(),
        err_is: format!(
            "bootstrap over {} sequences ({} of {b} resamplings resolved a break, sd {boot:.4}) and the window end {hi} ± {dw} ({window:.4}), in quadrature",
            series.len(),
            reps.len()
        ),
    })
}

/// How far per-speed mean curves lie from the pooled one, over the grid points where a speed
/// has at least two sequences.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Root-mean-square of `y_v(μ) − ȳ(μ)`.
    pub rms_deviation: f64,
    /// Largest `|y_v(μ) − ȳ(μ)|`.
    pub max_deviation: f64,
    /// `μ` of the largest deviation.
    pub max_at_mu: f64,
    /// Mean standard error of the per-speed means, for scale.
    pub mean_err: f64,
    /// Points compared.
    pub points: usize,
}

/// The [`Spread`] of `per_speed` curves around `pooled`; `None` with nothing to compare.
pub fn speed_independence(per_speed: &[Vec<Point>], pooled: &[Point]) -> Option<Spread> {
    let (mut ss, mut max, mut at, mut err, mut n) = (0.0, 0.0f64, 0.0, 0.0, 0usize);
    for curve in per_speed {
        for p in curve.iter().filter(|p| p.n >= 2) {
            if let Some(q) = pooled.iter().find(|q| q.mu == p.mu) {
                let d = p.value - q.value;
                ss += d * d;
                if d.abs() > max {
                    max = d.abs();
                    at = p.mu;
                }
                err += p.err;
                n += 1;
            }
        }
    }
    (n > 0).then(|| Spread {
        rms_deviation: (ss / n as f64).sqrt(),
        max_deviation: max,
        max_at_mu: at,
        mean_err: err / n as f64,
        points: n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(rows: &[(f64, f64, f64)]) -> ShapeSeries {
        ShapeSeries {
            model: "dem".into(),
            variant: "t".into(),
            rows: rows
                .iter()
                .map(|&(mu, b, s)| ShapeRow {
                    mu,
                    shape: crate::shape::Descriptors::new_solid(0.7, b, 0.8, s),
                    s_pairs: None,
                })
                .collect(),
        }
    }

    #[test]
    fn values_are_interpolated_within_the_range_only() {
        let s = series(&[
            (0.0, 0.8, 1.0),
            (0.1, 0.8, 0.5),
            (0.1, 0.8, 0.4),
            (0.3, 1.0, 0.0),
        ]);
        assert_eq!(value_at(&s, Quantity::BOverA, 0.2), Some(0.9));
        // Repeated μ: the last row at it.
        assert_eq!(value_at(&s, Quantity::SOverS0, 0.1), Some(0.4));
        assert!((value_at(&s, Quantity::SOverS0, 0.2).unwrap() - 0.2).abs() < 1e-12);
        assert_eq!(value_at(&s, Quantity::BOverA, 0.31), None);
        assert_eq!(value_at(&s, Quantity::BOverA, 0.3), Some(1.0));
        assert_eq!(mu_star_intact(&s), Some(0.3));
        // Levels: S/S0 = 0.45 between the rows at 0.1 (0.5) and the repeat (0.4); 0 is
        // the first zero row, as mu_star_intact.
        let (m, step) = level_crossing(&s, 0.45).unwrap();
        assert!((m - 0.1).abs() < 1e-12 && step == 0.0);
        let (m, step) = level_crossing(&s, 0.2).unwrap();
        assert!(
            (m - 0.2).abs() < 1e-12 && (step - 0.2).abs() < 1e-12,
            "{m} {step}"
        );
        assert_eq!(level_crossing(&s, 0.0).map(|c| c.0), mu_star_intact(&s));
        assert_eq!(level_crossing(&s, 1.0), None);
    }

    #[test]
    fn the_onset_is_the_first_rise_above_the_start() {
        let pts = [
            (0.0, 0.8),
            (0.1, 0.805),
            (0.2, 0.8),
            (0.3, 0.82),
            (0.4, 0.9),
        ];
        // 0.81 is first reached between 0.2 (0.80) and 0.3 (0.82): at 0.25.
        let (m, step) = first_rise(&pts, 0.01).unwrap();
        assert!(
            (m - 0.25).abs() < 1e-12 && (step - 0.1).abs() < 1e-12,
            "{m}"
        );
        assert_eq!(first_rise(&pts, 0.2), None);
    }

    #[test]
    fn the_bilinear_fit_sees_the_window_only() {
        // Flat to 0.3, then rising with slope 1 to 0.5, then with slope 0.1: on [0, 0.5] the
        // break is 0.3; points beyond the window must not pull it.
        let pts: Vec<(f64, f64)> = (0..=100)
            .map(|k| k as f64 * 0.01)
            .map(|m| {
                (
                    m,
                    0.8 + (m - 0.3).clamp(0.0, 0.2) + 0.1 * (m - 0.5).max(0.0),
                )
            })
            .collect();
        let f = mu_star_bilinear(&pts, 0.5).unwrap();
        assert!((f.mu_star - 0.3).abs() < 1e-6, "{}", f.mu_star);
    }

    #[test]
    fn an_ensemble_averages_the_sequences_that_reach_each_point() {
        let a = series(&[(0.0, 0.8, 1.0), (0.4, 0.8, 0.0)]);
        let b = series(&[(0.0, 0.9, 1.0), (0.2, 0.9, 0.5)]);
        let p = ensemble("dem", "v", &[a, b], Quantity::BOverA, &grid(0.1, 0.4), 1);
        assert_eq!(p.len(), 5);
        assert!((p[1].value - 0.85).abs() < 1e-12 && p[1].n == 2);
        assert!((p[1].err - 0.05).abs() < 1e-12);
        assert_eq!((p[4].value, p[4].n, p[4].err), (0.8, 1, 0.0));
    }
}
