//! The fit of a family of mean-field flows to the DEM (issue 23, item 5): which power `P` of
//! the flow `V = K^P` do the DEM's shapes follow?
//!
//! * **Target.** The pooled DEM sequences on the comparator's `μ` grid: for each descriptor
//!   `c/a`, `b/a`, `R`, `S/S0`, the mean over the sequences that reach a grid point (at least
//!   `min_n` of them) and its standard error `s` ([`crate::compare::ensemble`]).
//! * **Family.** Flow runs at a few powers `P_1 < … < P_m` (`members`); a descriptor at any
//!   `P` in `[P_1, P_m]` is the linear interpolation in `P` between the two bracketing runs,
//!   each read at the grid point ([`crate::compare::value_at`]).
//! * **χ²** of a `P`: `Σ (y_DEM − y_P)² / (s² + floor²)` over every descriptor and grid point
//!   that the target has and every member covers. The `floor` (an absolute error added in
//!   quadrature) stands for what the standard error does not hold: the flows' own resolution and
//!   the DEM's particle granularity (its `b/a` has a standard error below 1e-4 before it rises,
//!   which alone would let those points decide the fit). `χ²/dof` with `dof = points − 1`.
//! * **Best `P`**: the minimum of `χ²` on 400 points of `[P_1, P_m]`, refined by golden
//!   section; `at_bound` if it lies at an end (then it is only a bound). Its error: the
//!   bootstrap over sequences (the target recomputed from resampled sequences, the fit
//!   repeated), ChaCha8 from `seed`.
//! * **What the data do not determine** ([`crate::analysis::determined`], the rules `analyze`
//!   uses too): `P` at an end of the range, `P` where the members do not differ on the `μ` the
//!   DEM covers (a flat `χ²`: e.g. DEM data at `μ = 0` only, where every flow starts from the
//!   same body), and a bootstrap error that vanishes are undetermined, with the reason;
//!   `best_on_range` keeps the `χ²` minimum the figure draws.
//! * **Residuals** per descriptor: the root-mean-square of `y_DEM − y_P` at the best `P` and its
//!   share of `χ²`.

use super::{ensemble, value_at, Quantity};
use crate::analysis::determined::Determined;
use crate::fitting::golden::golden_section;
use crate::series::ShapeSeries;
use serde::Serialize;
use std::collections::BTreeMap;

/// The descriptors the fit weighs.
pub const FIT_QUANTITIES: [Quantity; 4] = [
    Quantity::COverA,
    Quantity::BOverA,
    Quantity::R,
    Quantity::SOverS0,
];

/// One target point: descriptor, grid `μ`, DEM mean and standard error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetPoint {
    /// The descriptor.
    pub q: Quantity,
    /// Grid `μ`.
    pub mu: f64,
    /// Mean over the sequences.
    pub value: f64,
    /// Its standard error.
    pub err: f64,
}

/// The shape descriptors alone (without the intact surface, whose DEM reading depends on what
/// "intact" means).
pub const SHAPE_QUANTITIES: [Quantity; 3] = [Quantity::COverA, Quantity::BOverA, Quantity::R];

/// The pooled DEM on `grid` for the descriptors `qs`, every point reached by at least `min_n`
/// sequences.
pub fn target(
    series: &[ShapeSeries],
    qs: &[Quantity],
    grid: &[f64],
    min_n: usize,
) -> Vec<TargetPoint> {
    qs.iter()
        .flat_map(|&q| {
            ensemble("dem", "fit", series, q, grid, min_n)
                .into_iter()
                .map(move |p| TargetPoint {
                    q,
                    mu: p.mu,
                    value: p.value,
                    err: p.err,
                })
        })
        .collect()
}

/// One run of the family: its parameter and its series.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    /// The family parameter (the power `P`).
    pub p: f64,
    /// The run's series.
    pub series: ShapeSeries,
}

/// The family's `q` at `μ` for parameter `p` (members sorted by `p`): linear in `p` between
/// the bracketing members; `None` outside `[p_1, p_m]` or where a member has no value.
pub fn family_value(members: &[Member], q: Quantity, mu: f64, p: f64) -> Option<f64> {
    let (first, last) = (members.first()?, members.last()?);
    if !(p >= first.p && p <= last.p) {
        return None;
    }
    let k = members
        .partition_point(|m| m.p <= p)
        .clamp(1, members.len());
    if k == members.len() {
        return value_at(&last.series, q, mu);
    }
    let (a, b) = (&members[k - 1], &members[k]);
    let (ya, yb) = (value_at(&a.series, q, mu)?, value_at(&b.series, q, mu)?);
    Some(ya + (yb - ya) * (p - a.p) / (b.p - a.p))
}

/// The residual of one descriptor at a `P`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Residual {
    /// Root-mean-square of `y_DEM − y_P` over its points.
    pub rms: f64,
    /// Mean of `y_DEM − y_P` (its sign: DEM above the flow when positive).
    pub mean: f64,
    /// Its part of `χ²`.
    pub chi2: f64,
    /// Its points.
    pub points: usize,
}

/// `χ²` of the family at `p` against `target`, with every point's variance `err² + floor²`,
/// over the points every member covers; and the residual per descriptor.
pub fn chi2(
    target: &[TargetPoint],
    members: &[Member],
    p: f64,
    floor: f64,
) -> Option<(f64, usize, BTreeMap<&'static str, Residual>)> {
    let mut total = 0.0;
    let mut n = 0usize;
    let mut acc: BTreeMap<&'static str, (f64, f64, f64, usize)> = BTreeMap::new();
    for t in target {
        // The same points for every p: those all members cover.
        if members
            .iter()
            .any(|m| value_at(&m.series, t.q, t.mu).is_none())
        {
            continue;
        }
        let y = family_value(members, t.q, t.mu, p)?;
        let d = t.value - y;
        let c = d * d / (t.err * t.err + floor * floor);
        total += c;
        n += 1;
        let e = acc.entry(t.q.name()).or_default();
        e.0 += d * d;
        e.1 += d;
        e.2 += c;
        e.3 += 1;
    }
    if n < 2 || !total.is_finite() {
        return None;
    }
    let residual = acc
        .into_iter()
        .map(|(k, (ss, s, c, m))| {
            (
                k,
                Residual {
                    rms: (ss / m as f64).sqrt(),
                    mean: s / m as f64,
                    chi2: c,
                    points: m,
                },
            )
        })
        .collect();
    Some((total, n, residual))
}

/// The `p` in `[p_1, p_m]` that minimises [`chi2`] (400 scan points, then golden section).
pub fn best_p(target: &[TargetPoint], members: &[Member], floor: f64) -> Option<f64> {
    let (lo, hi) = (members.first()?.p, members.last()?.p);
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let f = |p: f64| chi2(target, members, p, floor).map_or(f64::INFINITY, |c| c.0);
    let k = 400;
    let grid: Vec<(f64, f64)> = (0..=k)
        .map(|i| lo + (hi - lo) * i as f64 / k as f64)
        .map(|p| (p, f(p)))
        .collect();
    let i = (0..=k)
        .filter(|&i| grid[i].1.is_finite())
        .min_by(|&a, &b| grid[a].1.total_cmp(&grid[b].1))?;
    let (a, b) = (grid[i.saturating_sub(1)].0, grid[(i + 1).min(k)].0);
    let p = golden_section(f, a, b, 60);
    // The scan point wins over the refinement where the refinement is worse (a kink).
    Some(if f(p) <= grid[i].1 { p } else { grid[i].0 })
}

/// Whether the family's `χ²` against `target` is the same at every member's parameter and at
/// the midpoints between them (within 1e-9 relative): the members do not differ on the
/// target's points, so no `P` is preferred.
pub fn flat_chi2(target: &[TargetPoint], members: &[Member], floor: f64) -> bool {
    let mut ps: Vec<f64> = members.iter().map(|m| m.p).collect();
    ps.extend(members.windows(2).map(|w| 0.5 * (w[0].p + w[1].p)));
    let c: Vec<f64> = ps
        .iter()
        .filter_map(|&p| chi2(target, members, p, floor).map(|c| c.0))
        .collect();
    let (mn, mx) = c
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    c.len() >= 2 && mx - mn <= 1e-9 * mx.abs().max(f64::MIN_POSITIVE)
}

/// The result of a fit (`fit.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitResult {
    /// The family (`gcf_power`: `V = K^P` on the polytope scheme).
    pub family: String,
    /// The best `P` and its bootstrap error over sequences, or why the data do not determine
    /// it ([`crate::analysis::determined`]: at an end of the range, a family the data do not
    /// distinguish, a vanishing error).
    pub p: Determined,
    /// The `χ²` minimum on the family's range (what `compare_fit.png` draws); a measurement
    /// only where `p` is determined.
    pub best_on_range: f64,
    /// Whether the best `P` lies within 1 % of the family's range end (only a bound then).
    pub at_bound: bool,
    /// The family's range `[P_1, P_m]` and its members.
    pub powers: Vec<f64>,
    /// `χ²/dof` at the best `P`.
    pub chi2_per_dof: f64,
    /// Points fitted.
    pub points: usize,
    /// The error floor added in quadrature to every standard error.
    pub floor: f64,
    /// Per descriptor at the best `P`.
    pub residual: BTreeMap<&'static str, Residual>,
    /// Bootstrap resamplings that gave a best `P` (of `bootstrap`).
    pub bootstrap_resolved: usize,
    /// Bootstrap resamplings.
    pub bootstrap: usize,
}

/// Fits the family `members` (sorted by `p`, at least two) to the pooled `series` on `grid`
/// in the descriptors `qs`, with the error `floor`, the bootstrap over the series (`b`
/// resamplings from `seed`).
#[allow(clippy::too_many_arguments)]
pub fn fit(
    family: &str,
    qs: &[Quantity],
    series: &[ShapeSeries],
    members: &[Member],
    grid: &[f64],
    floor: f64,
    b: usize,
    seed: u64,
) -> Result<FitResult, String> {
    use rand::{RngExt, SeedableRng};
    if members.len() < 2 {
        return Err(format!(
            "the family needs at least two members, has {}",
            members.len()
        ));
    }
    let min_n = (series.len() / 2).max(1);
    let t = target(series, qs, grid, min_n);
    let p = best_p(&t, members, floor).ok_or("no point of the DEM is covered by the family")?;
    let (c, n, residual) = chi2(&t, members, p, floor).ok_or("no χ² at the best P")?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let reps: Vec<f64> = (0..b)
        .filter_map(|_| {
            let pick: Vec<ShapeSeries> = (0..series.len())
                .map(|_| series[rng.random_range(0..series.len())].clone())
                .collect();
            best_p(&target(&pick, qs, grid, min_n), members, floor)
        })
        .collect();
    let (lo, hi) = (members[0].p, members[members.len() - 1].p);
    let at_bound = p <= lo + 0.01 * (hi - lo) || p >= hi - 0.01 * (hi - lo);
    let mus: Vec<f64> = t.iter().map(|t| t.mu).collect();
    let (mu_lo, mu_hi) = mus
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let determined = if flat_chi2(&t, members, floor) {
        Determined::undetermined(format!(
            "the family is not distinguished on the μ the data cover (μ = {mu_lo:.3} to \
             {mu_hi:.3}: every member gives the same χ²)"
        ))
    } else {
        Determined::from_bootstrap(p, &reps)
            .at_bound(
                at_bound,
                &if p < 0.5 * (lo + hi) {
                    format!("P <= {lo} (the low end of the family's range [{lo}, {hi}])")
                } else {
                    format!("P >= {hi} (the high end of the family's range [{lo}, {hi}])")
                },
            )
            .with_dof(n - 1)
    };
    Ok(FitResult {
        family: family.into(),
        p: determined,
        best_on_range: p,
        at_bound,
        powers: members.iter().map(|m| m.p).collect(),
        chi2_per_dof: c / (n - 1).max(1) as f64,
        points: n,
        floor,
        residual,
        bootstrap_resolved: reps.len(),
        bootstrap: b,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::series::ShapeRow;
    use rand::{RngExt, SeedableRng};

    /// A normal deviate of standard deviation `sd` (Box–Muller).
    fn normal(rng: &mut rand_chacha::ChaCha8Rng, sd: f64) -> f64 {
        let (u1, u2): (f64, f64) = (rng.random(), rng.random());
        sd * (-2.0 * (1.0 - u1).ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }

    /// A synthetic family: the descriptors of "power p" as smooth functions of μ.
    fn curve(p: f64, mu: f64) -> ShapeRow {
        let rise = (mu - 0.2 * p).max(0.0);
        ShapeRow {
            mu,
            shape: crate::shape::Descriptors::new_solid(
                0.71 + 0.3 * rise * rise / p,
                0.857 + 0.2 * rise,
                0.78 + 0.2 * (1.0 - (-mu * 3.0 / p).exp()),
                (1.0 - mu / (0.3 + 0.3 * p)).max(0.0),
            ),
            s_pairs: None,
        }
    }

    fn member(p: f64) -> Member {
        Member {
            p,
            series: ShapeSeries {
                model: "flow".into(),
                variant: format!("{p}"),
                rows: (0..=200).map(|k| curve(p, k as f64 * 0.005)).collect(),
            },
        }
    }

    #[test]
    fn the_fit_recovers_a_known_power_from_noisy_copies_of_its_flow() {
        let members: Vec<Member> = [0.5, 1.0, 1.5, 2.0, 3.0].map(member).to_vec();
        let p_true = 1.37;
        // 24 "sequences": the family at p_true (interpolated, as the fit reads it) plus
        // independent noise of 0.01 per point.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let grid = crate::compare::grid(0.01, 0.8);
        let series: Vec<ShapeSeries> = (0..24)
            .map(|_| ShapeSeries {
                model: "dem".into(),
                variant: "synthetic".into(),
                rows: grid
                    .iter()
                    .map(|&mu| {
                        let f = |q| family_value(&members, q, mu, p_true).unwrap();
                        ShapeRow {
                            mu,
                            shape: crate::shape::Descriptors::new_solid(
                                f(Quantity::COverA) + normal(&mut rng, 0.01),
                                f(Quantity::BOverA) + normal(&mut rng, 0.01),
                                f(Quantity::R) + normal(&mut rng, 0.01),
                                f(Quantity::SOverS0) + normal(&mut rng, 0.01),
                            ),
                            s_pairs: None,
                        }
                    })
                    .collect(),
            })
            .collect();
        let r = fit(
            "synthetic",
            &FIT_QUANTITIES,
            &series,
            &members,
            &grid,
            0.0,
            50,
            1,
        )
        .unwrap();
        let e = r.p.estimate().unwrap();
        assert!(
            (e.value - p_true).abs() < 3.0 * e.err.max(1e-3),
            "{:?}",
            r.p
        );
        assert!(e.err < 0.02, "{:?}", r.p);
        // The weights are the standard errors of the means: χ²/dof ≈ 1 for pure noise.
        assert!(
            r.chi2_per_dof > 0.7 && r.chi2_per_dof < 1.4,
            "{}",
            r.chi2_per_dof
        );
        assert!(!r.at_bound);
        assert_eq!(r.residual.len(), 4);
        for res in r.residual.values() {
            assert!(res.rms < 0.01, "{res:?}");
        }
        // A target outside the family's range is reported at its bound.
        let far: Vec<ShapeSeries> = (0..4)
            .map(|_| ShapeSeries {
                model: "dem".into(),
                variant: "far".into(),
                rows: grid.iter().map(|&mu| curve(3.0, mu)).collect(),
            })
            .collect();
        let r = fit(
            "synthetic",
            &SHAPE_QUANTITIES,
            &far,
            &members[..3],
            &grid,
            0.005,
            10,
            1,
        )
        .unwrap();
        assert_eq!(r.residual.len(), 3);
        assert!(
            r.at_bound && (r.best_on_range - 1.5).abs() < 0.01,
            "{:?}",
            r.p
        );
        assert!(
            r.p.reason()
                .unwrap()
                .starts_with(crate::analysis::determined::AT_BOUND),
            "{:?}",
            r.p
        );
    }
}
