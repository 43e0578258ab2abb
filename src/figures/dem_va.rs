//! The onset study of the DEM (validation/dem/va, written by `examples/dem_va.rs`):
//! `dem_va_onsets.png`, broken beams and mass loss against `v0 / v_f` per orientation, drawn
//! from `va_summary.json` and each set's `onsets_SET.csv` and `scan_SET.csv`.

use crate::analysis::phase_diagram::Estimate;
use crate::io::plot::{Figure, Mark, Panel, Series};
use crate::io::read_csv;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The parameter sets of the study: name, title.
pub const SETS: [(&str, &str); 3] = [
    ("default", "Table 1 beams, N = 2,000"),
    ("tension", "tension-only breaking, N = 2,000"),
    ("calibrated", "calibrated beams, N = 2,000"),
];

/// One impact of the scan.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ScanRow {
    pub sample: u32,
    pub v0: f64,
    pub broken_beams: u32,
    pub loss: f64,
    pub m_1st: f64,
    pub m_2nd: f64,
    pub n_fragments: u32,
    pub steps: u64,
    pub cpu_s: f64,
    /// Broken beams whose axial term `(ε/ε_th)²` exceeded the bending term `Θ/Θ_th` at the
    /// step they broke, with `ε < 0` (compression) and `ε > 0` (tension); the rest bending.
    #[serde(default)]
    pub broke_compression: u32,
    #[serde(default)]
    pub broke_tension: u32,
    #[serde(default)]
    pub broke_bending: u32,
}

/// One orientation of the onset bisection (`onsets_SET.csv`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct OnsetRow {
    pub sample: u32,
    pub tilt_deg: f64,
    pub face_axis: u32,
    pub near_0p1d: u32,
    pub near_0p5d: u32,
    pub va_lo: f64,
    pub va_hi: f64,
    pub vml_lo: f64,
    pub vml_hi: f64,
    /// Speeds above `vml_hi` in the scan that lost no mass (non-monotone response).
    pub ml_nonmonotone: u32,
    pub break_strain: f64,
    pub break_theta_deg: f64,
    pub break_height_d: f64,
    pub break_wall_contacts: u32,
    pub break_max_wall_contacts: u32,
    pub break_step: u64,
    /// Largest wall overlap over the sphere radius, `δ/r`, at the first break.
    #[serde(default)]
    pub break_wall_overlap_r: f64,
    /// Total elastic (Hertz) wall force at the first break \[N\].
    #[serde(default)]
    pub break_wall_force: f64,
    #[serde(default)]
    pub break_degree: u32,
    #[serde(default)]
    pub lowest_degree: u32,
    pub impacts: u32,
}

/// The onsets of one parameter set (`va_summary.json`: one per set).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SetSummary {
    pub set: String,
    pub particles: usize,
    pub orientations_onset: usize,
    pub v_a: Estimate,
    pub v_a_mass_loss: Estimate,
    pub v_loss_1pct: Option<Estimate>,
    pub v_loss_1pct_mean_curve: Option<f64>,
    pub v_f: Estimate,
    pub v_f_orientations_at_peak: usize,
    pub va_over_vf: Estimate,
    pub va_mass_loss_over_vf: Estimate,
    pub v_loss_1pct_over_vf: Option<Estimate>,
    pub paper_va_over_vf: f64,
}

/// Draws `dem_va_onsets.png` from `DIR/../va_summary.json` and, for every set there,
/// `DIR/onsets_SET.csv` and `DIR/scan_SET.csv`.
pub fn draw(dir: &Path, png: &Path) -> super::Drawn {
    let summaries: Vec<SetSummary> = crate::io::read_json(&dir.join("../va_summary.json"))?;
    let mut panels = Vec::new();
    for s in &summaries {
        let name = s.set.as_str();
        let title = SETS.iter().find(|x| x.0 == name).map_or(name, |x| x.1);
        let n = s.particles;
        let on: Vec<OnsetRow> = read_csv(&dir.join(format!("onsets_{name}.csv")))?;
        let scan: Vec<ScanRow> = read_csv(&dir.join(format!("scan_{name}.csv")))?;
        let v_f = s.v_f;
        // Panels: broken beams and mass loss against v0/v_f, one line per orientation.
        let vf = v_f.value;
        let mut sb = Vec::new();
        let mut sl = Vec::new();
        for (idx, o) in on.iter().enumerate() {
            let mut rows: Vec<&ScanRow> = scan.iter().filter(|r| r.sample == o.sample).collect();
            rows.sort_by(|x, y| x.v0.total_cmp(&y.v0));
            let lab = format!("s={} tilt {:.0}°", o.sample, o.tilt_deg);
            sb.push(
                Series::line(
                    lab.clone(),
                    rows.iter()
                        .map(|r| (r.v0 / vf, (r.broken_beams as f64).max(0.5)))
                        .collect(),
                    idx,
                )
                .with_mark(Mark::LinePoints),
            );
            sl.push(
                Series::line(
                    lab,
                    rows.iter()
                        .map(|r| (r.v0 / vf, r.loss.max(0.5 / n as f64 / 4.0)))
                        .collect(),
                    idx,
                )
                .with_mark(Mark::LinePoints),
            );
        }
        sl.push(
            Series::line(
                "one particle",
                vec![(0.008, 1.0 / n as f64), (0.6, 1.0 / n as f64)],
                20,
            )
            .with_mark(Mark::Dashed),
        );
        let mut vlines = vec![
            (s.va_over_vf.value, "v_a".to_string()),
            (crate::paper::VA_OVER_VF, "paper v_a".to_string()),
        ];
        if let Some(r) = s.v_loss_1pct_over_vf {
            vlines.push((r.value, "v(1 %)".to_string()));
        }
        sl.push(
            Series::line("1 % of the mass", vec![(0.008, 0.01), (0.6, 0.01)], 21)
                .with_mark(Mark::Dashed),
        );
        let xr = Some((0.008, 0.6));
        panels.push(Panel {
            title: format!("{title}: broken beams (0 drawn at 0.5), v_f = {vf:.0} m/s"),
            x_label: "v0 / v_f".into(),
            y_label: "broken beams".into(),
            series: sb,
            x_range: xr,
            y_range: Some((0.3, 2000.0)),
            log_x: true,
            log_y: true,
            vlines: vlines.clone(),
            ..Panel::default()
        });
        panels.push(Panel {
            title: format!("{title}: mass lost 1 − m_1st (0 drawn at 1/(8N))"),
            x_label: "v0 / v_f".into(),
            y_label: "1 − m_1st".into(),
            series: sl,
            x_range: xr,
            y_range: Some((0.1 / n as f64, 0.2)),
            log_x: true,
            log_y: true,
            vlines,
            ..Panel::default()
        });
    }
    let mut f = Figure::new(panels, 2);
    f.panel_size = (760, 520);
    f.write_png(png)?;
    Ok(vec![png.to_path_buf()])
}
