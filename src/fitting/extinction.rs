//! Where a vanishing quantity reaches zero: the power-law extinction fit
//!
//! `y(x) = C (x_e − x)^p`  for `x < x_e`
//!
//! (docs/gcf.md §3: a face's area near extinction falls like a power of `μ_e − μ`, so a straight
//! line extrapolates early unless `p = 1`). For a fixed `x_e` the model is linear in
//! `(ln C, p)` after taking logarithms and is solved in closed form; `x_e` minimises the
//! residual sum of squares of `ln y`, found by a logarithmic scan of `x_e − max x` followed by
//! golden-section refinement. The fit uses the points whose `y / y_ref` lies in a window
//! `[lo, hi]` (see [`window`]), above the floor where the discretisation stops resolving `y`.

use serde::Serialize;

/// Result of [`fit_power_law`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PowerLawFit {
    /// The extinction abscissa `x_e`.
    pub x_e: f64,
    /// The exponent `p`.
    pub exponent: f64,
    /// The prefactor `C`.
    pub prefactor: f64,
    /// Root-mean-square residual of `ln y`.
    pub rms_log: f64,
    /// Number of points used.
    pub n: usize,
}

fn fit_at(x: &[f64], y: &[f64], xe: f64) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let (mut su, mut suu, mut sv, mut suv) = (0.0, 0.0, 0.0, 0.0);
    for (&xi, &yi) in x.iter().zip(y) {
        let u = (xe - xi).ln();
        let v = yi.ln();
        su += u;
        suu += u * u;
        sv += v;
        suv += u * v;
    }
    let det = n * suu - su * su;
    if det.abs() < 1e-300 {
        return (sv / n, 0.0, f64::INFINITY);
    }
    let p = (n * suv - su * sv) / det;
    let lc = (sv - p * su) / n;
    let rss = x
        .iter()
        .zip(y)
        .map(|(&xi, &yi)| {
            let r = yi.ln() - lc - p * (xe - xi).ln();
            r * r
        })
        .sum();
    (lc, p, rss)
}

/// Fits `y = C (x_e − x)^p` to points with `y > 0`, `x` increasing. `None` for fewer than four
/// points or no finite optimum.
pub fn fit_power_law(x: &[f64], y: &[f64]) -> Option<PowerLawFit> {
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite() && **b > 0.0)
        .map(|(a, b)| (*a, *b))
        .collect();
    if pts.len() < 4 {
        return None;
    }
    let (x, y): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
    let xmax = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let xmin = x.iter().copied().fold(f64::INFINITY, f64::min);
    let span = (xmax - xmin).max(1e-12);
    // Scan log10(x_e − x_max) over [−6, 1] spans.
    let rss = |l: f64| fit_at(&x, &y, xmax + span * 10f64.powf(l)).2;
    let m = 141;
    let (mut best, mut bl) = (f64::INFINITY, 0.0);
    for k in 0..m {
        let l = -6.0 + 7.0 * k as f64 / (m - 1) as f64;
        let r = rss(l);
        if r < best {
            best = r;
            bl = l;
        }
    }
    let step = 7.0 / (m - 1) as f64;
    let l = super::golden::golden_section(rss, bl - step, bl + step, 60);
    let xe = xmax + span * 10f64.powf(l);
    let (lc, p, r) = fit_at(&x, &y, xe);
    if !(xe.is_finite() && p.is_finite() && r.is_finite()) {
        return None;
    }
    Some(PowerLawFit {
        x_e: xe,
        exponent: p,
        prefactor: lc.exp(),
        rms_log: (r / x.len() as f64).sqrt(),
        n: x.len(),
    })
}

/// Indices of the points where `y / y_ref ∈ [lo, hi]`, from the first point at or below `hi`
/// up to the first point below `lo` (the final approach, not later noise at the floor).
pub fn window(y: &[f64], y_ref: f64, lo: f64, hi: f64) -> Vec<usize> {
    let mut out = Vec::new();
    for (i, &v) in y.iter().enumerate() {
        let r = v / y_ref;
        if r < lo {
            break;
        }
        if r <= hi {
            out.push(i);
        }
    }
    out
}

/// The first `x` at which `y` falls to `level` (linear interpolation between samples), if any.
pub fn crossing(x: &[f64], y: &[f64], level: f64) -> Option<f64> {
    for i in 1..x.len().min(y.len()) {
        if y[i - 1] > level && y[i] <= level {
            let s = (y[i - 1] - level) / (y[i - 1] - y[i]);
            return Some(x[i - 1] + s * (x[i] - x[i - 1]));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_an_exact_power_law() {
        let x: Vec<f64> = (0..60).map(|i| 0.2 + 0.3 * i as f64 / 59.0).collect();
        let y: Vec<f64> = x.iter().map(|&m| 2.5 * (0.61f64 - m).powf(1.7)).collect();
        let f = fit_power_law(&x, &y).unwrap();
        assert!((f.x_e - 0.61).abs() < 1e-6, "{f:?}");
        assert!((f.exponent - 1.7).abs() < 1e-5, "{f:?}");
        assert!((f.prefactor - 2.5).abs() < 1e-4, "{f:?}");
    }

    #[test]
    fn window_and_crossing() {
        let y = [1.0, 0.8, 0.5, 0.2, 0.05, 0.01, 0.02];
        assert_eq!(window(&y, 1.0, 0.04, 0.6), vec![2, 3, 4]);
        let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        assert!((crossing(&x, &y, 0.35).unwrap() - 2.5).abs() < 1e-12);
    }
}
