//! The figures of `analyze`, drawn from the analysis just made or from its record alone
//! (`--replot`, `attrition figures`).

use crate::analysis::scaling::{group, mean_curve, SpeedGroup};
use crate::dem::sequence::SequenceRow;
use crate::io::plot::{Figure, Mark, Panel, Series};
use std::path::{Path, PathBuf};

use super::record::ScalingRecord;
use super::{read_checked, AnalyzeError, Because, Result};
use crate::error::InputError;

/// The three figures of `analyze` and where they go.
pub struct ScalingPngs {
    /// `m_r` against `N`, raw and collapsed.
    pub mass: PathBuf,
    /// `c/a`, `b/a` against `N`, raw and collapsed.
    pub shape: PathBuf,
    /// `m_r^a` against `v0` with the power law, and its log–log inset.
    pub asymptote: PathBuf,
    /// `c/a`, `b/a`, `R`, `S/S0` against `N` and against `μ`, every speed.
    pub shape_mu: PathBuf,
}

impl ScalingPngs {
    /// `scaling_mass.png`, `scaling_shape.png`, `scaling_asymptote.png`,
    /// `scaling_shape_mu.png` in `dir`.
    pub fn in_dir(dir: &Path) -> Self {
        Self {
            mass: dir.join("scaling_mass.png"),
            shape: dir.join("scaling_shape.png"),
            asymptote: dir.join("scaling_asymptote.png"),
            shape_mu: dir.join("scaling_shape_mu.png"),
        }
    }
}

/// What the figures draw beside the rows: the laws' point estimates, from the analysis just
/// made ([`Drawn::of`]) or from its record `scaling.json` ([`Drawn::read`]), the same
/// numbers either way (JSON keeps every bit of an f64).
pub(super) struct Drawn {
    n_max: usize,
    /// Sequences analysed.
    sequences: usize,
    /// Per speed ascending: `v0`, `m_r^a` from the reached plateau (`None` where the residue
    /// did not level off), the level its mass curve is normalised by in the collapse (that
    /// plateau, else the fit's asymptote but never above the data), the mean residue after
    /// the last impact.
    asymptotes: Vec<DrawnSpeed>,
    alpha: Option<f64>,
    gamma: Option<f64>,
    abrasion: Vec<f64>,
    /// `(v_c, β, A)`.
    critical: Option<(f64, f64, f64)>,
}

/// One speed of [`Drawn`].
#[derive(Debug, Clone, Copy)]
struct DrawnSpeed {
    v0: f64,
    plateau: Option<f64>,
    norm: f64,
    /// The mean residue after the last impact (an upper bound of `m_r^a` where the residue
    /// is still falling).
    last: f64,
}

impl Drawn {
    /// What the record `json` (written, or to be written, at `path`) draws: the same
    /// numbers as the record read back from the file ([`Self::read`]).
    pub(super) fn of(json: &ScalingRecord, path: &Path) -> Result<Self> {
        let critical = match (json.v_c.value(), json.beta.value(), json.v_c_amplitude) {
            (Some(c), Some(b), Some(a)) => Some((c, b, a)),
            (Some(_), _, None) => {
                return Err(AnalyzeError::Invalid(format!(
                    "{} has v_c but no v_c_amplitude (written before 2026-12-24): run \
                     `attrition analyze` on its sweep again to record it",
                    path.display()
                )))
            }
            _ => None,
        };
        Ok(Self {
            n_max: json.n_max,
            sequences: json.sequences,
            asymptotes: json
                .m_r_asymptotic
                .iter()
                .map(|s| DrawnSpeed {
                    v0: s.v0,
                    plateau: s.value,
                    norm: s.value.unwrap_or(s.fit_m_a.min(s.m_r_last)),
                    last: s.m_r_last,
                })
                .collect(),
            alpha: json.alpha.value(),
            gamma: json.gamma.value(),
            abrasion: json.abrasion_speeds.clone(),
            critical,
        })
    }

    /// What the record at `path` draws: the file read as the [`ScalingRecord`] it is (a
    /// record of an older format, without `fit_m_a` and `m_r_last` per speed, is refused).
    fn read(path: &Path) -> Result<Self> {
        let text = crate::io::read_text(path)?;
        let r: ScalingRecord = serde_json::from_str(&text).because(|| {
            format!(
                "{} is not a scaling.json of `attrition analyze` (or one written before \
                 fit_m_a and m_r_last were recorded: run `attrition analyze` on its sweep again)",
                path.display()
            )
        })?;
        Self::of(&r, path)
    }

    pub(super) fn plots(&self, groups: &[SpeedGroup], png: &ScalingPngs) -> Result<()> {
        let laws = self;
        let n_max = laws.n_max;
        let v_ref = (groups.iter().map(|g| g.v0.ln()).sum::<f64>() / groups.len() as f64).exp();
        let seqs = |g: &SpeedGroup| -> Vec<Vec<SequenceRow>> { g.sequences.clone() };
        let curve = |g: &SpeedGroup, get: fn(&SequenceRow) -> f64, carry: bool| {
            let s = seqs(g);
            let refs: Vec<&[SequenceRow]> = s.iter().map(|x| x.as_slice()).collect();
            mean_curve(&refs, n_max, get, carry)
        };
        let series = |gs: &[&SpeedGroup],
                      get: fn(&SequenceRow) -> f64,
                      carry: bool,
                      expo: Option<f64>,
                      norm: bool| {
            gs.iter()
                .enumerate()
                .map(|(k, g)| {
                    let m_a = laws
                        .asymptotes
                        .iter()
                        .find(|p| p.v0 == g.v0)
                        .map_or(0.0, |p| p.norm);
                    let pts = curve(g, get, carry)
                        .into_iter()
                        .filter(|p| expo.is_none() || p.0 >= 1.0)
                        .map(|(n, y)| {
                            let x = expo.map_or(n, |e| n * (g.v0 / v_ref).powf(e));
                            let y = if norm {
                                (y - m_a) / (1.0 - m_a).max(1e-12)
                            } else {
                                y
                            };
                            (x, y)
                        })
                        .collect();
                    Series::line(format!("v0 = {:.1} m/s", g.v0), pts, k).with_mark(Mark::Line)
                })
                .collect::<Vec<_>>()
        };
        let all: Vec<&SpeedGroup> = groups.iter().collect();
        let alpha = laws.alpha;
        let mut panels = vec![Panel {
            title: "mean residual mass against impacts".into(),
            x_label: "impact number N".into(),
            y_label: "<m_r>".into(),
            series: series(&all, |r| r.m_r, true, None, false),
            y_range: Some((0.0, 1.05)),
            ..Panel::default()
        }];
        if let Some(e) = alpha {
            panels.push(Panel {
                title: format!("collapsed: alpha = {e:.2}"),
                x_label: format!("N (v0/{v_ref:.1} m/s)^alpha"),
                y_label: "(<m_r> - m_r^a)/(1 - m_r^a)".into(),
                series: series(&all, |r| r.m_r, true, Some(e), true),
                log_x: true,
                y_range: Some((-0.05, 1.05)),
                ..Panel::default()
            });
        }
        Figure::new(panels, 2).write_png(&png.mass)?;
        laws.plot_asymptote(&png.asymptote)?;
        let ab: Vec<&SpeedGroup> = groups
            .iter()
            .filter(|g| laws.abrasion.contains(&g.v0))
            .collect();
        let gamma = laws.gamma;
        let mut panels = Vec::new();
        for (name, get) in [
            (
                "c/a",
                (|r: &SequenceRow| r.c_over_a()) as fn(&SequenceRow) -> f64,
            ),
            ("b/a", |r| r.b_over_a()),
        ] {
            panels.push(Panel {
                title: format!("{name} against impacts (abrasion phase)"),
                x_label: "impact number N".into(),
                y_label: name.into(),
                series: series(&ab, get, false, None, false),
                y_range: Some((0.6, 1.0)),
                ..Panel::default()
            });
            panels.push(Panel {
                title: gamma.map_or(format!("{name}: gamma not determined"), |e| {
                    format!("{name} collapsed: gamma = {e:.2}")
                }),
                x_label: format!("N (v0/{v_ref:.1} m/s)^gamma"),
                y_label: name.into(),
                series: series(&ab, get, false, Some(gamma.unwrap_or(0.0)), false),
                log_x: true,
                y_range: Some((0.6, 1.0)),
                ..Panel::default()
            });
        }
        Figure::new(panels, 2).write_png(&png.shape)?;
        plot_shape_mu(groups, n_max, &png.shape_mu)
    }

    /// `m_r^a` against `v0` with the power law, and the paper's inset: `m_r^a` against
    /// `v_c − v0` on log–log axes, where the law is a line of slope `β`.
    fn plot_asymptote(&self, path: &Path) -> Result<()> {
        let laws = self;
        let plateau: Vec<(f64, f64)> = laws
            .asymptotes
            .iter()
            .filter_map(|s| s.plateau.map(|m| (s.v0, m)))
            .collect();
        let falling: Vec<(f64, f64)> = laws
            .asymptotes
            .iter()
            .filter(|s| s.plateau.is_none())
            .map(|s| (s.v0, s.last))
            .collect();
        let mut series = Vec::new();
        if !falling.is_empty() {
            series.push(Series::points(
                "not levelled: m_r after the last impact (an upper bound)",
                falling,
                2,
            ));
        }
        series.push(Series::points(
            "m_r^a (reached plateau)",
            plateau.clone(),
            0,
        ));
        let mut vlines = Vec::new();
        let mut panels = Vec::new();
        if let Some((v_c, beta, a)) = laws.critical {
            let lo = laws.asymptotes.first().map_or(0.0, |p| p.v0);
            let line: Vec<(f64, f64)> = (0..=100)
                .map(|k| lo + (v_c - lo) * k as f64 / 100.0)
                .map(|v| (v, a * (v_c - v).max(0.0).powf(beta)))
                .collect();
            series.push(Series::line(
                format!("A (v_c - v0)^beta, beta = {beta:.2}"),
                line,
                1,
            ));
            vlines.push((v_c, format!("v_c = {v_c:.1}")));
            let below: Vec<(f64, f64)> = plateau
                .iter()
                .filter(|p| p.0 < v_c && p.1 > crate::analysis::scaling::M_FLOOR)
                .map(|p| (v_c - p.0, p.1))
                .collect();
            let (x_lo, x_hi) = below.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
                (a.min(p.0), b.max(p.0))
            });
            let law: Vec<(f64, f64)> = (0..=50)
                .map(|k| x_lo * (x_hi / x_lo).powf(k as f64 / 50.0))
                .map(|x| (x, a * x.powf(beta)))
                .collect();
            panels.push(Panel {
                title: "inset: log-log, slope beta".into(),
                x_label: "v_c - v0 [m/s]".into(),
                y_label: "m_r^a".into(),
                series: vec![
                    Series::points("m_r^a (reached plateau)", below, 0),
                    Series::line(format!("beta = {beta:.2}"), law, 1),
                ],
                log_x: true,
                log_y: true,
                ..Panel::default()
            });
        }
        let (v_lo, v_hi) = laws
            .asymptotes
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), p| {
                (a.min(p.v0), b.max(p.v0))
            });
        let v_hi = laws.critical.map_or(v_hi, |c| v_hi.max(c.0));
        panels.insert(
            0,
            Panel {
                title: "asymptotic residual mass".into(),
                x_label: "impact speed v0 [m/s]".into(),
                y_label: "m_r^a".into(),
                series,
                vlines,
                x_range: (v_lo < v_hi).then_some((0.0, 1.05 * v_hi)),
                y_range: Some((-0.02, 1.05)),
                legend: crate::io::plot::LegendAt::LowerLeft,
                ..Panel::default()
            },
        );
        let columns = panels.len();
        Figure::new(panels, columns).write_png(path)?;
        Ok(())
    }
}

/// The four descriptors of every speed against `N` (left) and against `μ = 1 − m_r` (right):
/// means over the sequences alive at each impact (a destroyed body has no shape).
fn plot_shape_mu(groups: &[SpeedGroup], n_max: usize, path: &Path) -> Result<()> {
    type Descriptor = (&'static str, fn(&SequenceRow) -> f64, (f64, f64));
    let descriptors: [Descriptor; 4] = [
        ("c/a", |r| r.c_over_a(), (0.5, 1.0)),
        ("b/a", |r| r.b_over_a(), (0.6, 1.0)),
        ("R = 4 pi A / P^2", |r| r.shape.r, (0.6, 1.0)),
        ("S/S0", |r| r.shape.s_over_s0, (0.0, 1.05)),
    ];
    let mut panels = Vec::new();
    for (name, get, y_range) in descriptors {
        let mut by_n = Vec::new();
        let mut by_mu = Vec::new();
        for (k, g) in groups.iter().enumerate() {
            let refs: Vec<&[SequenceRow]> = g.sequences.iter().map(|x| x.as_slice()).collect();
            let y = mean_curve(&refs, n_max, get, false);
            let mu = mean_curve(&refs, n_max, |r| r.mu, false);
            let label = format!("v0 = {:.1} m/s", g.v0);
            by_mu.push(
                Series::line(
                    label.clone(),
                    mu.iter().zip(&y).map(|(m, y)| (m.1, y.1)).collect(),
                    k,
                )
                .with_mark(Mark::Line),
            );
            by_n.push(Series::line(label, y, k).with_mark(Mark::Line));
        }
        panels.push(Panel {
            title: format!("{name} against impacts"),
            x_label: "impact number N".into(),
            y_label: name.into(),
            series: by_n,
            y_range: Some(y_range),
            ..Panel::default()
        });
        panels.push(Panel {
            title: format!("{name} against abraded mass"),
            x_label: "mu = 1 - m_r".into(),
            y_label: name.into(),
            series: by_mu,
            x_range: Some((0.0, 1.0)),
            y_range: Some(y_range),
            vlines: vec![(crate::paper::MU_STAR, "paper's mu*".into())],
            ..Panel::default()
        });
    }
    Figure::new(panels, 2).write_png(path)?;
    Ok(())
}

/// Draws the figures of the analysed sweep `sweep` from its records (its `sequences.csv` and
/// the `scaling.json` that `attrition analyze` wrote), without analysing it again.
pub fn draw_recorded(sweep: &Path, scaling: &Path, png: &ScalingPngs) -> Result<()> {
    let csv = sweep.join("sequences.csv");
    if !csv.exists() {
        return Err(InputError::new(
            "SWEEP_DIR",
            sweep.display(),
            "has no sequences.csv: --replot draws a finished, analysed sweep",
        )
        .into());
    }
    let rows = read_checked(sweep, &csv)?;
    let drawn = Drawn::read(scaling)?;
    let groups = group(&rows);
    // The record must be the analysis of these rows: the same speeds and sequences (rows
    // merged again after the analysis would be drawn against stale laws).
    let speeds: Vec<f64> = groups.iter().map(|g| g.v0).collect();
    let recorded: Vec<f64> = drawn.asymptotes.iter().map(|p| p.v0).collect();
    let sequences: usize = groups.iter().map(|g| g.sequences.len()).sum();
    if speeds != recorded || sequences != drawn.sequences {
        return Err(InputError::new(
            "--replot",
            scaling.display(),
            format!(
                "is not the analysis of {}: it records the speeds {recorded:?} and {} \
                 sequences, the file has {speeds:?} and {sequences}; run `attrition analyze` \
                 again",
                csv.display(),
                drawn.sequences
            ),
        )
        .into());
    }
    drawn.plots(&groups, png)
}
