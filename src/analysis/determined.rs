//! A quantity the data determine, or not, and why (issue 34, defects 1, 4, 5; the study issue
//! 32's analysis item): one representation and one set of rules for `analyze`
//! (`scaling.json`), `compare --fit` (`fit.json`) and `run`'s `summary.md`.
//!
//! A [`Determined`] is either an [`Estimate`] (a value with its standard error) or
//! `Undetermined` with its reason. In JSON an estimate is `{"value": v, "err": e}` as before,
//! and an undetermined quantity is `{"value": null, "err": null, "reason": "…"}`; a record
//! written before this representation (`null`, or `{value, err}`) reads back as what it held
//! ([`Determined::NOT_RECORDED`] for `null`), so older `scaling.json` and `fit.json` files stay
//! readable.
//!
//! The rules ([`Determined::from_bootstrap`], [`Determined::of`], [`Determined::at_bound`],
//! [`Determined::with_dof`], [`never_leaves_initial`]):
//!
//! * a fit parameter at its bracket or bound is undetermined ([`AT_BOUND`]: the data give a
//!   bound, not a value);
//! * an error below [`VANISHING_ERROR`] relative to the value (a fit or bootstrap on data that
//!   do not vary) is undetermined ([`DATA_DO_NOT_VARY`]);
//! * a non-finite value or error, or fewer than two bootstrap replicates that determine the
//!   quantity, is undetermined ([`NOT_FINITE`], [`TOO_FEW_REPLICATES`]);
//! * zero degrees of freedom is undetermined ([`NO_DEGREES_OF_FREEDOM`]);
//! * a curve that never leaves its initial value gives no saturation value and no collapse
//!   exponent ([`NEVER_LEAVES_INITIAL`]); a shape that does not rise gives no `γ`
//!   ([`DOES_NOT_RISE`]); a level is read only where the curve levelled off
//!   ([`NOT_LEVELLED`]).
//!
//! Reasons are plain text that starts with one of these constants (details may follow after a
//! colon), so a reader can match on the constant.

use super::phase_diagram::{std_dev, Estimate};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The reason of a fit parameter at an end of its bracket or bound.
pub const AT_BOUND: &str = "at the fit's bound";
/// The reason of an error that vanishes: the data (or every bootstrap replicate) do not vary.
pub const DATA_DO_NOT_VARY: &str = "the data do not vary";
/// The reason of a value or an error that is not a finite number.
pub const NOT_FINITE: &str = "not finite";
/// The reason of a bootstrap in which fewer than two replicates determine the quantity.
pub const TOO_FEW_REPLICATES: &str = "fewer than two bootstrap replicates determine it";
/// The reason of a fit with zero degrees of freedom.
pub const NO_DEGREES_OF_FREEDOM: &str = "zero degrees of freedom";
/// The reason of a curve that never leaves its initial value.
pub const NEVER_LEAVES_INITIAL: &str = "the curve never leaves its initial value";
/// The reason of a level read where the curve has not levelled off (a residue or a shape
/// still changing at the end of the sequences).
pub const NOT_LEVELLED: &str = "not levelled off";
/// The reason of a shape law where the shape ratios did not rise (by `SHAPE_RISE` of
/// `analysis::scaling`): flat curves collapse at any exponent.
pub const DOES_NOT_RISE: &str = "the shape does not rise";

/// An error at or below this fraction of its value (or absolute, for a value of 0) is no
/// measurement: a bootstrap or fit on data that do not vary gives a few ulps (issue 34 found
/// 1.8e-15 and 3.3e-15 reported as errors).
pub const VANISHING_ERROR: f64 = 1e-12;

/// A quantity with its error, or the reason the data do not determine it.
#[derive(Debug, Clone, PartialEq)]
pub enum Determined {
    /// Determined: value and standard error.
    Estimate(Estimate),
    /// Not determined, and why (text starting with one of this module's reasons).
    Undetermined {
        /// Why.
        reason: String,
    },
}

impl Default for Determined {
    fn default() -> Self {
        Self::undetermined(Self::NOT_RECORDED)
    }
}

impl From<Estimate> for Determined {
    fn from(e: Estimate) -> Self {
        Self::Estimate(e)
    }
}

impl Determined {
    /// What a record that holds `null` (or lacks the key) says: nothing determined there.
    pub const NOT_RECORDED: &'static str = "not determined (recorded as null)";

    /// Not determined, for `reason`.
    pub fn undetermined(reason: impl Into<String>) -> Self {
        Self::Undetermined {
            reason: reason.into(),
        }
    }

    /// `value ± err` under the rules: undetermined when either is not finite ([`NOT_FINITE`])
    /// or the error vanishes ([`DATA_DO_NOT_VARY`], [`VANISHING_ERROR`]).
    pub fn of(value: f64, err: f64) -> Self {
        if !value.is_finite() {
            return Self::undetermined(format!("{NOT_FINITE}: the value is {value}"));
        }
        if !err.is_finite() {
            return Self::undetermined(format!("{NOT_FINITE}: the error is {err}"));
        }
        if err.abs() <= VANISHING_ERROR * value.abs().max(f64::MIN_POSITIVE) {
            return Self::undetermined(format!("{DATA_DO_NOT_VARY} (error {err:e})"));
        }
        Self::Estimate(Estimate { value, err })
    }

    /// `value` with the standard deviation of its bootstrap `replicates` as its error, under
    /// [`Self::of`]'s rules; undetermined with fewer than two finite replicates
    /// ([`TOO_FEW_REPLICATES`]) or a spread that is not finite (replicates near the largest
    /// float).
    pub fn from_bootstrap(value: f64, replicates: &[f64]) -> Self {
        if !value.is_finite() {
            return Self::undetermined(format!("{NOT_FINITE}: the value is {value}"));
        }
        let finite: Vec<f64> = replicates
            .iter()
            .copied()
            .filter(|x| x.is_finite())
            .collect();
        if finite.len() < 2 {
            return Self::undetermined(format!(
                "{TOO_FEW_REPLICATES} ({} of {})",
                finite.len(),
                replicates.len()
            ));
        }
        let err = std_dev(&finite);
        if !err.is_finite() {
            return Self::undetermined(format!(
                "{NOT_FINITE}: the spread of the bootstrap replicates overflows"
            ));
        }
        Self::of(value, err)
    }

    /// Undetermined at its bound when `at_bound` ([`AT_BOUND`], then `detail`, e.g. which end),
    /// else `self`.
    pub fn at_bound(self, at_bound: bool, detail: &str) -> Self {
        if at_bound {
            Self::undetermined(if detail.is_empty() {
                AT_BOUND.to_string()
            } else {
                format!("{AT_BOUND}: {detail}")
            })
        } else {
            self
        }
    }

    /// Undetermined with zero degrees of freedom ([`NO_DEGREES_OF_FREEDOM`]), else `self`.
    pub fn with_dof(self, dof: usize) -> Self {
        if dof == 0 {
            Self::undetermined(NO_DEGREES_OF_FREEDOM)
        } else {
            self
        }
    }

    /// Undetermined for `reason` when `cond`, else `self`.
    pub fn unless(self, cond: bool, reason: impl Into<String>) -> Self {
        if cond {
            Self::undetermined(reason)
        } else {
            self
        }
    }

    /// Undetermined for `reason` where `None`, else [`Self::of`] or the bootstrap given.
    pub fn or_reason(e: Option<Self>, reason: impl Into<String>) -> Self {
        e.unwrap_or_else(|| Self::undetermined(reason))
    }

    /// The estimate, if determined.
    pub fn estimate(&self) -> Option<Estimate> {
        match self {
            Self::Estimate(e) => Some(*e),
            Self::Undetermined { .. } => None,
        }
    }

    /// The value, if determined.
    pub fn value(&self) -> Option<f64> {
        self.estimate().map(|e| e.value)
    }

    /// Why it is not determined (`None` when it is).
    pub fn reason(&self) -> Option<&str> {
        match self {
            Self::Estimate(_) => None,
            Self::Undetermined { reason } => Some(reason),
        }
    }

    /// Whether determined.
    pub fn is_determined(&self) -> bool {
        matches!(self, Self::Estimate(_))
    }

    /// `value ± err` with `digits` decimals, or `not determined (reason)`.
    pub fn display(&self, digits: usize) -> String {
        match self {
            Self::Estimate(e) => format!("{:.digits$} ± {:.digits$}", e.value, e.err),
            Self::Undetermined { reason } => format!("not determined ({reason})"),
        }
    }

    /// The ratio `self / other` ([`super::phase_diagram::ratio_with_error`]) when both are
    /// determined, else the first reason.
    pub fn ratio(&self, other: &Self) -> Self {
        match (self, other) {
            (Self::Estimate(a), Self::Estimate(b)) => {
                let r = super::phase_diagram::ratio_with_error(*a, *b);
                Self::of(r.value, r.err)
            }
            (Self::Undetermined { reason }, _) | (_, Self::Undetermined { reason }) => {
                Self::undetermined(reason.clone())
            }
        }
    }
}

/// The record of a [`Determined`]: `{value, err}`, or `{value: null, err: null, reason}`.
#[derive(Serialize, Deserialize)]
struct Raw {
    value: Option<f64>,
    #[serde(default)]
    err: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    reason: Option<String>,
}

impl Serialize for Determined {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Estimate(e) => Raw {
                value: Some(e.value),
                err: Some(e.err),
                reason: None,
            },
            Self::Undetermined { reason } => Raw {
                value: None,
                err: None,
                reason: Some(reason.clone()),
            },
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for Determined {
    /// Reads what was recorded, without applying the rules again (a record's numbers are
    /// drawn as they are): `null` (older records) is [`Determined::NOT_RECORDED`].
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(match Option::<Raw>::deserialize(d)? {
            None => Self::default(),
            Some(Raw {
                value: Some(value),
                err,
                ..
            }) => Self::Estimate(Estimate {
                value,
                err: err.unwrap_or(f64::NAN),
            }),
            Some(Raw {
                value: None,
                reason,
                ..
            }) => Self::undetermined(reason.unwrap_or_else(|| Self::NOT_RECORDED.into())),
        })
    }
}

/// Whether every value of `curve` equals its first within [`VANISHING_ERROR`] (relative): a
/// curve that never leaves its initial value has no saturation value and no collapse.
pub fn never_leaves_initial(curve: &[f64]) -> bool {
    let Some(&first) = curve.first() else {
        return true;
    };
    curve
        .iter()
        .all(|&y| (y - first).abs() <= VANISHING_ERROR * first.abs().max(f64::MIN_POSITIVE))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rules_hold() {
        assert!(Determined::of(1.0, 0.1).is_determined());
        let flat = Determined::of(0.9, 3.3e-15);
        assert!(
            flat.reason().unwrap().starts_with(DATA_DO_NOT_VARY),
            "{flat:?}"
        );
        assert!(Determined::of(f64::NAN, 0.1)
            .reason()
            .unwrap()
            .starts_with(NOT_FINITE));
        assert!(Determined::of(1.0, f64::INFINITY)
            .reason()
            .unwrap()
            .starts_with(NOT_FINITE));
        let b = Determined::from_bootstrap(1.0, &[1e300, -1e300, 1e300]);
        assert!(b.reason().unwrap().starts_with(NOT_FINITE), "{b:?}");
        let b = Determined::from_bootstrap(1.0, &[1.0, f64::NAN]);
        assert!(b.reason().unwrap().starts_with(TOO_FEW_REPLICATES), "{b:?}");
        let b = Determined::from_bootstrap(0.5, &[0.5; 20]);
        assert!(b.reason().unwrap().starts_with(DATA_DO_NOT_VARY), "{b:?}");
        let e = Determined::of(3.0, 0.1).at_bound(true, "P >= 3");
        assert_eq!(e.reason(), Some("at the fit's bound: P >= 3"));
        assert_eq!(
            Determined::of(3.0, 0.1).with_dof(0).reason(),
            Some(NO_DEGREES_OF_FREEDOM)
        );
        assert!(never_leaves_initial(&[0.8, 0.8, 0.8]));
        assert!(!never_leaves_initial(&[0.8, 0.8, 0.79]));
    }

    #[test]
    fn records_old_and_new_read_back() {
        let e = Determined::of(2.0, 0.5);
        let u = Determined::undetermined(AT_BOUND);
        for d in [&e, &u] {
            let text = serde_json::to_string(d).unwrap();
            assert_eq!(&serde_json::from_str::<Determined>(&text).unwrap(), d);
        }
        assert_eq!(
            serde_json::to_string(&u).unwrap(),
            r#"{"value":null,"err":null,"reason":"at the fit's bound"}"#
        );
        assert_eq!(
            serde_json::to_string(&e).unwrap(),
            r#"{"value":2.0,"err":0.5}"#
        );
        // Older records: null, or {value, err} with a vanishing error (read as recorded).
        let old: Determined = serde_json::from_str("null").unwrap();
        assert_eq!(old.reason(), Some(Determined::NOT_RECORDED));
        let old: Determined = serde_json::from_str(r#"{"value":3.0,"err":1e-15}"#).unwrap();
        assert_eq!(old.value(), Some(3.0));
        // The TOML tree the NaN guard of write_json walks holds it too.
        #[derive(Serialize)]
        struct W {
            u: Determined,
        }
        assert!(toml::Value::try_from(W { u }).is_ok());
    }
}
