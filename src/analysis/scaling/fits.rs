//! The fits of the mass law: the exponential `m_r = m_a + (1 − m_a) e^{−N/N_c}` of one speed,
//! the power law `m_r^a = A (v_c − v0)^β` over speeds, and `α` from the lifetimes (the module
//! docs of [`super`]).

use super::{M_FLOOR, M_ZERO};
use crate::analysis::golden::golden_section;
use serde::{Deserialize, Serialize};

/// The fit `m_r = m_a + (1 − m_a) e^{−N/N_c}` of one speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Asymptote {
    /// Asymptotic residual mass `m_a`.
    pub m_a: f64,
    /// Lifetime `N_c` (impacts).
    pub n_c: f64,
    /// Root-mean-square residual of the fit.
    pub rms: f64,
    /// Whether the data reach the plateau: `N_max ≥ 3 N_c`, on a curve that left its initial
    /// value.
    pub reached: bool,
    /// Whether `N_c` lies at an end of its search bracket [`N_C_BRACKET`] (then the data do
    /// not determine it: `analyze` records it as undetermined).
    #[serde(default)]
    pub at_bound: bool,
    /// Whether the curve never leaves its initial value
    /// ([`crate::analysis::determined::never_leaves_initial`]): then neither `m_a` nor `N_c` is
    /// determined by it.
    #[serde(default)]
    pub flat: bool,
}

/// The search bracket of `N_c` in [`fit_asymptote`] (impacts).
pub const N_C_BRACKET: (f64, f64) = (0.1, 1e5);

fn best_m_a(curve: &[(f64, f64)], n_c: f64) -> (f64, f64) {
    let (mut num, mut den) = (0.0, 0.0);
    for &(n, m) in curve {
        let e = (-n / n_c).exp();
        num += (1.0 - e) * (m - e);
        den += (1.0 - e) * (1.0 - e);
    }
    let m_a = if den > 0.0 {
        (num / den).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let sse = curve
        .iter()
        .map(|&(n, m)| {
            let e = (-n / n_c).exp();
            (m - m_a - (1.0 - m_a) * e).powi(2)
        })
        .sum();
    (m_a, sse)
}

/// Least-squares fit of the asymptotic residual mass to a mean mass curve.
pub fn fit_asymptote(curve: &[(f64, f64)]) -> Asymptote {
    let (lo, hi) = (N_C_BRACKET.0.ln(), N_C_BRACKET.1.ln());
    let sse = |l: f64| best_m_a(curve, l.exp()).1;
    let k = 200;
    let grid: Vec<f64> = (0..=k)
        .map(|i| lo + (hi - lo) * i as f64 / k as f64)
        .collect();
    let i = (0..=k)
        .min_by(|&a, &b| sse(grid[a]).total_cmp(&sse(grid[b])))
        .unwrap_or(0);
    let l = golden_section(sse, grid[i.saturating_sub(1)], grid[(i + 1).min(k)], 60);
    let n_c = l.exp();
    let (m_a, s) = best_m_a(curve, n_c);
    let n_max = curve.last().map_or(0.0, |p| p.0);
    let flat = crate::analysis::determined::never_leaves_initial(
        &curve.iter().map(|p| p.1).collect::<Vec<_>>(),
    );
    let tol = 1e-3 * (hi - lo);
    Asymptote {
        m_a,
        n_c,
        rms: (s / curve.len().max(1) as f64).sqrt(),
        reached: n_max >= 3.0 * n_c && !flat,
        at_bound: l - lo < tol || hi - l < tol,
        flat,
    }
}

/// The fit `m_a = A (v_c − v0)^β`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Critical {
    /// `v_c` \[m/s\].
    pub v_c: f64,
    /// `β`.
    pub beta: f64,
    /// `A`.
    pub a: f64,
    /// Speeds used.
    pub points: usize,
    /// The search bracket of `v_c` \[m/s\].
    pub bracket: [f64; 2],
    /// Whether the best `v_c` lies at an end of its bracket (within 0.1 % of its width): then
    /// the data do not locate it, and it is only a bound.
    pub at_bound: bool,
}

fn regress(x: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let slope = sxy / sxx;
    let icpt = my - slope * mx;
    let sse = x
        .iter()
        .zip(y)
        .map(|(a, b)| (b - icpt - slope * a).powi(2))
        .sum();
    (slope, icpt, sse)
}

/// Speeds the fit of `v_c`, `β` needs: three parameters (`v_c`, `β`, `A`) and at least one
/// degree of freedom (issue 32 item 3; the paper's β = 4.2 ± 0.2 is fitted on more).
pub const CRITICAL_MIN_POINTS: usize = 4;

/// Fits `v_c` and `β` to `(v0, m_a)` pairs (ascending `v0`) on the speeds with
/// `m_a > M_FLOOR`; `v_c` lies above the fastest speed that kept a residue (`m_a > M_ZERO`)
/// and, if a faster speed destroyed it (`m_a ≤ M_ZERO`), at or below the first such speed
/// (else below three times the fastest kept). `None` with fewer than
/// [`CRITICAL_MIN_POINTS`] speeds to fit (zero degrees of freedom).
pub fn fit_critical(points: &[(f64, f64)]) -> Option<Critical> {
    let used: Vec<(f64, f64)> = points.iter().copied().filter(|p| p.1 > M_FLOOR).collect();
    if used.len() < CRITICAL_MIN_POINTS {
        return None;
    }
    let v_kept = points
        .iter()
        .filter(|p| p.1 > M_ZERO)
        .map(|p| p.0)
        .fold(0.0, f64::max);
    let upper = points
        .iter()
        .filter(|p| p.0 > v_kept && p.1 <= M_ZERO)
        .map(|p| p.0)
        .fold(f64::INFINITY, f64::min);
    let upper = if upper.is_finite() {
        upper
    } else {
        3.0 * v_kept
    };
    let y: Vec<f64> = used.iter().map(|p| p.1.ln()).collect();
    let sse = |v_c: f64| {
        let x: Vec<f64> = used.iter().map(|p| (v_c - p.0).ln()).collect();
        regress(&x, &y).2
    };
    let lo = v_kept * (1.0 + 1e-6);
    let v_c = golden_section(sse, lo, upper, 80);
    let x: Vec<f64> = used.iter().map(|p| (v_c - p.0).ln()).collect();
    let (beta, icpt, _) = regress(&x, &y);
    let tol = 1e-3 * (upper - lo);
    Some(Critical {
        v_c,
        beta,
        a: icpt.exp(),
        points: used.len(),
        bracket: [v_kept, upper],
        at_bound: v_c - lo < tol || upper - v_c < tol,
    })
}

/// `α` from the lifetimes: the slope of `ln N_c` against `ln v0`, negated.
pub fn lifetime_exponent(points: &[(f64, f64)]) -> Option<f64> {
    (points.len() >= 2).then(|| {
        let x: Vec<f64> = points.iter().map(|p| p.0.ln()).collect();
        let y: Vec<f64> = points.iter().map(|p| p.1.ln()).collect();
        -regress(&x, &y).0
    })
}
