//! The bilinear ("constant, then rising") fit of docs/analysis.md §4 (B):
//!
//! `y(μ) = y0` for `μ ≤ μ*`, `y(μ) = y0 + s (μ − μ*)` for `μ > μ*`,
//!
//! continuous at the break. For a fixed `μ*` the model is linear in `(y0, s)` and is solved in
//! closed form; `μ*` minimises the residual sum of squares, found by a scan over the data
//! abscissae followed by golden-section refinement in the bracketing interval.
//!
//! The fit always returns a break, even for data without one (a constant series, or one that
//! rises from the start). [`resolved_break`] reports a break only where the data have the
//! shape of the model, by three stated criteria ([`NoBreak`] says which one failed):
//!
//! 1. **a rise**: `y` rises above its first value by more than [`MIN_RISE`] somewhere in the
//!    window (a constant series — `b/a ≡ 1` of a square, to round-off — has no break);
//! 2. **a plateau and a rise**: the break lies more than [`EDGE`] (a fraction of the window)
//!    from either end, and the slope after it is positive (`b/a` rising from the start — a
//!    regular hexagon — has no plateau, and a break at the end has no rise);
//! 3. **a significant rise**: the rise the fit claims after the break, `slope · (hi − μ*)`,
//!    is at least [`MIN_SIGNIFICANCE`] times the fit's RMS residual (a rise within the noise is
//!    not a break).

use serde::{Deserialize, Serialize};
use std::fmt;

/// Smallest rise of `y` above its first value for a break to be reported (criterion 1).
pub const MIN_RISE: f64 = 1e-6;
/// A break closer than this fraction of the window to either end is not reported
/// (criterion 2).
pub const EDGE: f64 = 0.02;
/// The fitted rise after the break must be at least this many RMS residuals (criterion 3).
pub const MIN_SIGNIFICANCE: f64 = 10.0;

/// Why [`resolved_break`] reports no break.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NoBreak {
    /// Fewer than four finite points, or an empty window.
    TooFewPoints,
    /// `y` never rises above its first value by more than [`MIN_RISE`].
    NoRise {
        /// The first value.
        start: f64,
        /// The largest rise above it in the window.
        rise: f64,
    },
    /// The fitted break lies within [`EDGE`] of the window's ends.
    AtEdge {
        /// The fitted break.
        mu_star: f64,
        /// The window.
        window: [f64; 2],
    },
    /// The slope after the fitted break is not positive.
    NotRising {
        /// The fitted slope.
        slope: f64,
    },
    /// The fitted rise is below [`MIN_SIGNIFICANCE`] RMS residuals.
    NotSignificant {
        /// `slope · (hi − μ*)`.
        rise: f64,
        /// The RMS residual.
        rms: f64,
    },
}

impl fmt::Display for NoBreak {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            NoBreak::TooFewPoints => write!(f, "fewer than 4 points to fit"),
            NoBreak::NoRise { start, rise } => write!(
                f,
                "b/a never rises above its initial value {start:.6} by more than {MIN_RISE:e} \
                 (largest rise {rise:.1e}): no plateau-then-rise, no break"
            ),
            NoBreak::AtEdge { mu_star, window } => write!(
                f,
                "the fitted break mu = {mu_star:.4} lies at an end of the fit window \
                 [{:.4}, {:.4}] (within {}% of its width): b/a has no initial plateau (or no \
                 rise after it)",
                window[0],
                window[1],
                EDGE * 100.0
            ),
            NoBreak::NotRising { slope } => write!(
                f,
                "b/a does not rise after the fitted break (slope {slope:.3e})"
            ),
            NoBreak::NotSignificant { rise, rms } => write!(
                f,
                "the fitted rise {rise:.2e} is below {MIN_SIGNIFICANCE} RMS residuals \
                 ({rms:.2e}): no significant break"
            ),
        }
    }
}

/// Result of [`fit_bilinear`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BilinearFit {
    /// The break `μ*`.
    pub mu_star: f64,
    /// The plateau value `y0`.
    pub plateau: f64,
    /// The slope after the break.
    pub slope: f64,
    /// Root-mean-square residual.
    pub rms: f64,
}

fn fit_at(x: &[f64], y: &[f64], brk: f64) -> (f64, f64, f64) {
    // Least squares for y = p + s·max(0, x − brk).
    let n = x.len() as f64;
    let (mut su, mut suu, mut sy, mut suy) = (0.0, 0.0, 0.0, 0.0);
    for (&xi, &yi) in x.iter().zip(y) {
        let u = (xi - brk).max(0.0);
        su += u;
        suu += u * u;
        sy += yi;
        suy += u * yi;
    }
    let det = n * suu - su * su;
    let (p, s) = if det.abs() < 1e-300 {
        (sy / n, 0.0)
    } else {
        ((suu * sy - su * suy) / det, (n * suy - su * sy) / det)
    };
    let rss: f64 = x
        .iter()
        .zip(y)
        .map(|(&xi, &yi)| {
            let r = yi - p - s * (xi - brk).max(0.0);
            r * r
        })
        .sum();
    (p, s, rss)
}

/// Fits the bilinear model to points `(x, y)` with the break restricted to `[lo, hi]`
/// (typically the data range). Returns `None` for fewer than four finite points.
pub fn fit_bilinear(x: &[f64], y: &[f64], lo: f64, hi: f64) -> Option<BilinearFit> {
    let (x, y): (Vec<f64>, Vec<f64>) = x
        .iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| (*a, *b))
        .unzip();
    if x.len() < 4 || hi <= lo {
        return None;
    }
    let mut cands: Vec<f64> = x.iter().copied().filter(|&v| v >= lo && v <= hi).collect();
    cands.push(lo);
    cands.push(hi);
    cands.sort_by(f64::total_cmp);
    cands.dedup();
    let rss = |b: f64| fit_at(&x, &y, b).2;
    let (mut best_i, mut best) = (0, f64::INFINITY);
    for (i, &c) in cands.iter().enumerate() {
        let r = rss(c);
        if r < best {
            best = r;
            best_i = i;
        }
    }
    let a = cands[best_i.saturating_sub(1)];
    let b = cands[(best_i + 1).min(cands.len() - 1)];
    let mut brk = super::golden::golden_section(rss, a, b, 80);
    if rss(cands[best_i]) < rss(brk) {
        brk = cands[best_i];
    }
    let (p, s, r) = fit_at(&x, &y, brk);
    Some(BilinearFit {
        mu_star: brk,
        plateau: p,
        slope: s,
        rms: (r / x.len() as f64).sqrt(),
    })
}

/// Criterion 1: `y` rises above `y[0]` by more than [`MIN_RISE`] at some `x ≤ hi`.
pub fn check_rise(x: &[f64], y: &[f64], hi: f64) -> Result<(), NoBreak> {
    let start = *y.first().ok_or(NoBreak::TooFewPoints)?;
    let rise = x
        .iter()
        .zip(y)
        .filter(|(&xi, _)| xi <= hi)
        .map(|(_, &yi)| yi - start)
        .fold(0.0, f64::max);
    if rise > MIN_RISE {
        Ok(())
    } else {
        Err(NoBreak::NoRise { start, rise })
    }
}

/// Criteria 2 and 3 for a fit over the window `[lo, hi]`.
pub fn check_break(fit: &BilinearFit, lo: f64, hi: f64) -> Result<(), NoBreak> {
    let edge = EDGE * (hi - lo);
    if !(fit.mu_star > lo + edge && fit.mu_star < hi - edge) {
        return Err(NoBreak::AtEdge {
            mu_star: fit.mu_star,
            window: [lo, hi],
        });
    }
    // NaN fails both tests below, as it should.
    let rising = fit.slope > 0.0;
    if !rising {
        return Err(NoBreak::NotRising { slope: fit.slope });
    }
    let rise = fit.slope * (hi - fit.mu_star);
    let significant = rise >= MIN_SIGNIFICANCE * fit.rms;
    if !significant {
        return Err(NoBreak::NotSignificant { rise, rms: fit.rms });
    }
    Ok(())
}

/// The bilinear fit of `(x, y)` over `[lo, hi]` if the data have a resolved break by the three
/// criteria of the module doc, otherwise why not.
pub fn resolved_break(x: &[f64], y: &[f64], lo: f64, hi: f64) -> Result<BilinearFit, NoBreak> {
    check_rise(x, y, hi)?;
    let fit = fit_bilinear(x, y, lo, hi).ok_or(NoBreak::TooFewPoints)?;
    check_break(&fit, lo, hi)?;
    Ok(fit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_break_is_resolved_only_for_a_plateau_then_a_significant_rise() {
        let x: Vec<f64> = (0..=200).map(|i| i as f64 / 200.0).collect();
        let hinge: Vec<f64> = x
            .iter()
            .map(|&m| 0.8 + 0.5 * (m - 0.3f64).max(0.0))
            .collect();
        let f = resolved_break(&x, &hinge, 0.0, 1.0).unwrap();
        assert!((f.mu_star - 0.3).abs() < 1e-6, "{f:?}");
        // Constant to round-off (a square's b/a): no rise.
        let flat: Vec<f64> = x.iter().map(|&m| 1.0 - 1e-12 * (50.0 * m).sin()).collect();
        assert!(matches!(
            resolved_break(&x, &flat, 0.0, 1.0),
            Err(NoBreak::NoRise { .. })
        ));
        // Rising from the start (a hexagon's b/a): no plateau.
        let rise: Vec<f64> = x.iter().map(|&m| 1.0 - 0.13 * (1.0 - m).powi(3)).collect();
        assert!(matches!(
            resolved_break(&x, &rise, 0.0, 1.0),
            Err(NoBreak::AtEdge { .. })
        ));
        // A rise of 1e-5 buried in noise of 1e-4: not significant.
        let noisy: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(i, &m)| {
                0.9 + 1e-5 * (m - 0.5f64).max(0.0) + 1e-4 * ((i * 7919 % 13) as f64 / 6.0 - 1.0)
            })
            .collect();
        let e = resolved_break(&x, &noisy, 0.0, 1.0).unwrap_err();
        assert!(
            matches!(
                e,
                NoBreak::NotSignificant { .. } | NoBreak::AtEdge { .. } | NoBreak::NotRising { .. }
            ),
            "{e:?}"
        );
        assert!(!e.to_string().is_empty());
    }

    #[test]
    fn recovers_an_exact_hinge() {
        let x: Vec<f64> = (0..200).map(|i| i as f64 / 199.0 * 0.9).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|&m| 0.857 + 0.4 * (m - 0.34f64).max(0.0))
            .collect();
        let f = fit_bilinear(&x, &y, 0.0, 0.9).unwrap();
        assert!((f.mu_star - 0.34).abs() < 1e-6, "{f:?}");
        assert!((f.plateau - 0.857).abs() < 1e-9);
        assert!((f.slope - 0.4).abs() < 1e-6);
        assert!(f.rms < 1e-6);
    }

    #[test]
    fn too_few_points() {
        assert!(fit_bilinear(&[0.0, 1.0], &[0.0, 1.0], 0.0, 1.0).is_none());
    }
}
