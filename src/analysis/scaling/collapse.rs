//! Collapse exponents: the exponent that makes the curves of all speeds one curve of
//! `N (v0/v_ref)^α` (the module docs of [`super`]).

use super::Curve;
use crate::analysis::golden::golden_section;
use serde::{Deserialize, Serialize};

/// The interpolation of `c` (ascending in `x`) at `x`, if `x` lies in its range.
fn interp(c: &[(f64, f64)], x: f64) -> Option<f64> {
    let (first, last) = (c.first()?, c.last()?);
    if x < first.0 || x > last.0 {
        return None;
    }
    let k = c.partition_point(|p| p.0 < x);
    if k == 0 {
        return Some(c[0].1);
    }
    let (a, b) = (c[k - 1], c[k]);
    Some(if b.0 > a.0 {
        a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0)
    } else {
        b.1
    })
}

/// Dispersion `D` of the curves `(v0, [(N, y)])` against `ln x = ln N + α ln(v0/v_ref)`, and
/// the number of overlapping point pairs it was measured on (points with `N ≥ 1` only).
pub fn collapse_dispersion(curves: &[(f64, Curve)], alpha: f64, v_ref: f64) -> (f64, usize) {
    let moved: Vec<Curve> = curves
        .iter()
        .map(|(v0, c)| {
            let s = alpha * (v0 / v_ref).ln();
            c.iter()
                .filter(|p| p.0 >= 1.0)
                .map(|p| (p.0.ln() + s, p.1))
                .collect()
        })
        .collect();
    let (mut sum, mut count) = (0.0, 0usize);
    for (i, ci) in moved.iter().enumerate() {
        for (j, cj) in moved.iter().enumerate() {
            if i == j {
                continue;
            }
            for &(x, y) in ci {
                if let Some(yj) = interp(cj, x) {
                    sum += (y - yj).powi(2);
                    count += 1;
                }
            }
        }
    }
    (
        if count > 0 {
            sum / count as f64
        } else {
            f64::INFINITY
        },
        count,
    )
}

/// A collapse exponent and its dispersion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Collapse {
    /// The exponent.
    pub exponent: f64,
    /// `D` at it.
    pub dispersion: f64,
    /// `D` without rescaling (exponent 0), for scale.
    pub dispersion_unscaled: f64,
}

/// One quantity's curves, one per speed.
type Family = Vec<(f64, Curve)>;

/// The families with at least two curves and the reference speed of a collapse: the geometric
/// mean of their speeds; `None` with no such family.
fn with_reference(families: &[Family]) -> Option<(Vec<&Family>, f64)> {
    let families: Vec<&Family> = families.iter().filter(|f| f.len() >= 2).collect();
    if families.is_empty() {
        return None;
    }
    let all: Vec<f64> = families
        .iter()
        .flat_map(|f| f.iter().map(|c| c.0.ln()))
        .collect();
    let v_ref = (all.iter().sum::<f64>() / all.len() as f64).exp();
    Some((families, v_ref))
}

/// The summed [`collapse_dispersion`] of the `families` at `exponent` (each family with at
/// least two curves; the reference speed as in [`best_collapse`]); `None` with no such family
/// or where the curves overlap on less than a quarter of the points they share unscaled.
pub fn dispersion_at(families: &[Vec<(f64, Curve)>], exponent: f64) -> Option<f64> {
    let (families, v_ref) = with_reference(families)?;
    let mut sum = 0.0;
    for f in &families {
        let n0 = collapse_dispersion(f, 0.0, v_ref).1;
        let (d, n) = collapse_dispersion(f, exponent, v_ref);
        if 4 * n < n0 {
            return None;
        }
        sum += d;
    }
    Some(sum)
}

/// The μ-universality check (issue 23): if every shape descriptor is a function of `μ` alone
/// and the mass curves collapse on `N v0^α`, the shape curves collapse on `N v0^α` too, so
/// `γ = α`. The dispersion of `c/a`, `b/a` of the abrasion speeds with `γ := α`, beside the
/// best `γ`'s and the unscaled one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GammaAtAlpha {
    /// `α` of the mass collapse, used as `γ`.
    pub alpha: f64,
    /// `D` of the shape curves at `γ = α`.
    pub dispersion_at_alpha: f64,
    /// `D` at the best `γ`.
    pub dispersion_at_gamma: f64,
    /// `D` unscaled (`γ = 0`).
    pub dispersion_unscaled: f64,
    /// `dispersion_at_alpha / dispersion_at_gamma` (1: `α` collapses the shapes as well as
    /// the best `γ`).
    pub ratio: f64,
}

/// The exponent in `[lo, hi]` that minimises the summed [`collapse_dispersion`] of the
/// `families` (each a set of curves of one quantity, one per speed); `None` with fewer than
/// two curves in every family, or when `D` varies by less than 5 % over the admissible range.
pub fn best_collapse(families: &[Vec<(f64, Curve)>], lo: f64, hi: f64) -> Option<Collapse> {
    let (families, v_ref) = with_reference(families)?;
    let base: Vec<usize> = families
        .iter()
        .map(|f| collapse_dispersion(f, 0.0, v_ref).1)
        .collect();
    let d = |a: f64| {
        let mut sum = 0.0;
        for (f, &n0) in families.iter().zip(&base) {
            let (d, n) = collapse_dispersion(f, a, v_ref);
            if 4 * n < n0 {
                return f64::INFINITY;
            }
            sum += d;
        }
        sum
    };
    let d0 = d(0.0);
    let k = 60;
    let grid: Vec<(f64, f64)> = (0..=k)
        .map(|i| lo + (hi - lo) * i as f64 / k as f64)
        .map(|a| (a, d(a)))
        .collect();
    let finite: Vec<f64> = grid.iter().map(|g| g.1).filter(|v| v.is_finite()).collect();
    let (mn, mx) = finite
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    if finite.len() < 3 || mx - mn < 0.05 * mn.max(1e-300) {
        return None;
    }
    let i = (0..=k).min_by(|&a, &b| grid[a].1.total_cmp(&grid[b].1))?;
    // The best exponent at an end of the range: at the upper end the dispersion still falls
    // there, so the data give only a bound (e.g. shapes that barely change); at the lower end
    // (0) scaling the curves makes them no closer, so there is no exponent either.
    if i == 0 || i == k {
        return None;
    }
    let a = golden_section(d, grid[i.saturating_sub(1)].0, grid[(i + 1).min(k)].0, 50);
    Some(Collapse {
        exponent: a,
        dispersion: d(a),
        dispersion_unscaled: d0,
    })
}
