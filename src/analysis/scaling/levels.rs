//! What a speed's mean curves reached: whether its residue and its shape levelled off, the
//! plateau of the residue (`m_r^a`), whether its shape rose; and the plateau reading of `v_c`
//! (the module docs of [`super`]).

use super::Curve;
use super::M_FLOOR;
use crate::analysis::phase_diagram::Estimate;
use serde::{Deserialize, Serialize};

/// A residue has levelled off when its mean mass lost less than this fraction of itself over
/// the last quarter of the sequences (at this rate it would take more than 10⁴ impacts of a
/// 400-impact study's quarter length to lose half of itself).
pub const PLATEAU_LOSS: f64 = 0.01;

/// A speed's shape *rises* when `⟨c/a⟩` or `⟨b/a⟩` over the last tenth of its sequences exceeds
/// its initial value by at least this: the abrasion phase's rounding (the paper's rise is
/// 0.716 → 0.865 in `c/a` from this project's initial body, 0.15). A shape that rose less
/// determines neither `γ` nor a saturation value (issue 32 item 3).
pub const SHAPE_RISE: f64 = 0.02;

/// A speed's shape has *levelled off* when `⟨c/a⟩` and `⟨b/a⟩` over the last tenth of its
/// sequences differ from their means over the tenth before `3N/4` by less than this.
pub const SHAPE_LEVEL: f64 = 0.01;

/// What one speed's mean curves reached ([`levels`]): whether its residue and its shape
/// levelled off, the plateau of the residue, whether its shape rose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Levels {
    /// Impact speed \[m/s\].
    pub v0: f64,
    /// The mean residue after the last impact, `⟨m_r⟩(N_max)`.
    pub m_last: f64,
    /// `(m(3N/4) − m(N)) / m(3N/4)` of the mean residue ([`plateau_reading`]); `None` for
    /// sequences shorter than 4 impacts.
    pub late_loss: Option<f64>,
    /// `late_loss < PLATEAU_LOSS`: the residue levelled off.
    pub mass_levelled: bool,
    /// `m_r^a` from the reached plateau: `⟨m_r⟩(N_max)` where the residue levelled off (it is
    /// then within [`PLATEAU_LOSS`] of its level), `None` where it did not. Never above the
    /// data, unlike an extrapolated asymptote.
    pub m_plateau: Option<f64>,
    /// `⟨c/a⟩` and `⟨b/a⟩` over the last tenth minus their initial values (the sequences
    /// alive there); `None` where no sequence is.
    pub rise: Option<[f64; 2]>,
    /// Whether `c/a` or `b/a` rose by at least [`SHAPE_RISE`].
    pub shape_rises: bool,
    /// The larger change of `⟨c/a⟩`, `⟨b/a⟩` between the tenth before `3N/4` and the last
    /// tenth.
    pub shape_change: Option<f64>,
    /// `shape_change < SHAPE_LEVEL`.
    pub shape_levelled: bool,
}

impl Levels {
    /// Mass and shape both levelled off, after a shape that rose, on a residue that is a body
    /// (`m_r^a > M_FLOOR`): the speeds whose late ratios are saturation values.
    pub fn saturated(&self) -> bool {
        self.mass_levelled
            && self.shape_rises
            && self.shape_levelled
            && self.m_plateau.is_some_and(|m| m > M_FLOOR)
    }
}

/// The mean of the points of `c` with `lo ≤ N ≤ hi`.
fn window_mean(c: &[(f64, f64)], lo: f64, hi: f64) -> Option<f64> {
    let v: Vec<f64> = c
        .iter()
        .filter(|p| p.0 >= lo && p.0 <= hi)
        .map(|p| p.1)
        .collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// The [`Levels`] of one speed from its mean mass curve `mass` (carried past destruction) and
/// its mean shape curves `c_over_a`, `b_over_a` (sequences alive), `N = 0 … n_max`.
pub fn levels(
    v0: f64,
    mass: &[(f64, f64)],
    c_over_a: &[(f64, f64)],
    b_over_a: &[(f64, f64)],
    n_max: usize,
) -> Levels {
    let n = n_max as f64;
    let m_last = mass.last().map_or(1.0, |p| p.1);
    let late_loss = (n_max >= 4)
        .then(|| {
            let m_q = mass.get((3 * n_max) / 4)?.1;
            (m_q > 0.0).then(|| (m_q - m_last) / m_q)
        })
        .flatten();
    let mass_levelled = late_loss.is_some_and(|l| l < PLATEAU_LOSS);
    let late = |c: &[(f64, f64)]| window_mean(c, (0.9 * n).ceil(), n);
    let before = |c: &[(f64, f64)]| window_mean(c, (0.65 * n).floor(), 0.75 * n);
    let first = |c: &[(f64, f64)]| c.first().map(|p| p.1);
    let (late_c, late_b) = (late(c_over_a), late(b_over_a));
    let rise = match (late_c, first(c_over_a), late_b, first(b_over_a)) {
        (Some(lc), Some(fc), Some(lb), Some(fb)) => Some([lc - fc, lb - fb]),
        _ => None,
    };
    let shape_change = match (late_c, before(c_over_a), late_b, before(b_over_a)) {
        (Some(lc), Some(bc), Some(lb), Some(bb)) => Some((lc - bc).abs().max((lb - bb).abs())),
        _ => None,
    };
    Levels {
        v0,
        m_last,
        late_loss,
        mass_levelled,
        m_plateau: mass_levelled.then_some(m_last),
        rise,
        shape_rises: rise.is_some_and(|r| r[0] >= SHAPE_RISE || r[1] >= SHAPE_RISE),
        shape_change,
        shape_levelled: shape_change.is_some_and(|d| d < SHAPE_LEVEL),
    }
}

/// The plateau reading of `v_c` ([`plateau_reading`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plateau {
    /// Every speed (ascending) with the relative loss of its mean residue over the last
    /// quarter of the sequences, `(m(3N/4) − m(N)) / m(3N/4)`.
    pub late_loss: Vec<(f64, f64)>,
    /// The fastest speed below which (and at which) every speed levelled off \[m/s\]; `None`
    /// when the slowest did not.
    pub levelled_up_to: Option<f64>,
    /// The next speed, which did not level off \[m/s\]; `None` when every speed did.
    pub first_not_levelled: Option<f64>,
    /// `√(v_lo v_hi)` with half the bracket in `ln v0` (as a relative error) when both ends
    /// exist.
    pub v_c: Option<Estimate>,
}

/// `v_c` by the plateau ([`PLATEAU_LOSS`]) from the mean mass curves `(v0, curve)`, ascending
/// in `v0`. `None` when the sequences are too short (fewer than 4 impacts).
pub fn plateau_reading(mass: &[(f64, Curve)]) -> Option<Plateau> {
    let late_loss: Vec<(f64, f64)> = mass
        .iter()
        .filter_map(|(v, c)| {
            let n = c.len().checked_sub(1)?;
            if n < 4 {
                return None;
            }
            let m_q = c[(3 * n) / 4].1;
            let m_n = c[n].1;
            (m_q > 0.0).then(|| (*v, (m_q - m_n) / m_q))
        })
        .collect();
    if late_loss.is_empty() {
        return None;
    }
    let k = late_loss
        .iter()
        .position(|p| p.1 >= PLATEAU_LOSS)
        .unwrap_or(late_loss.len());
    let levelled_up_to = k.checked_sub(1).map(|i| late_loss[i].0);
    let first_not_levelled = late_loss.get(k).map(|p| p.0);
    let v_c = levelled_up_to.zip(first_not_levelled).map(|(lo, hi)| {
        let value = (lo * hi).sqrt();
        Estimate {
            value,
            err: value * 0.5 * (hi / lo).ln(),
        }
    });
    Some(Plateau {
        late_loss,
        levelled_up_to,
        first_not_levelled,
        v_c,
    })
}
