//! The study of one Gauss curvature flow, `attrition gcf` (docs/gcf.md, docs/contracts.md):
//! [`GcfStudy`] → [`run`] → [`GcfRecord`] (`write`, `draw`, `report`). The flow itself is
//! [`crate::flow::gcf`]'s.
//!
//! Writes into `out`, once the run has finished (an unusable `out` is refused before it
//! starts):
//!
//! * `gcf.csv` — columns `t,mu,volume,area,a,b,c,c_over_a,b_over_a,R,S_over_S0,S_a,S_b,S_c`;
//! * `gcf_summary.json` — the run's [`GcfSummary`] and its wall time `wall_s`; results that
//!   do not exist are `null`, explained under `not_reported`;
//! * `params.toml` — the resolved [`GcfParams`];
//! * `gcf.png` — `c/a`, `b/a`, `R` and `S/S0` (with `S_a`, `S_b`, `S_c`) against `μ`, the
//!   face-pair extinctions marked ([`plot`]).

use super::error::{Because, Result};
use crate::flow::gcf::{self, GcfParams, GcfRow, GcfSummary};
use crate::io::plot::{Figure, Mark, Panel, Series};
use crate::io::{read_csv, read_json, write_csv, write_json, write_toml, OutLock, OutputError};
use crate::shape::FacePair;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One flow: its parameters (the initial body among them) and where it goes.
#[derive(Debug, Clone)]
pub struct GcfStudy {
    /// The flow's parameters.
    pub params: GcfParams,
    /// Output directory.
    pub out: PathBuf,
}

/// The record of a run: `gcf_summary.json` (and the rows of `gcf.csv`, not in the JSON).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct GcfRecord {
    /// The run's summary.
    #[serde(flatten)]
    pub summary: GcfSummary,
    /// Wall time of the run \[s\] (not deterministic; everything else is).
    pub wall_s: f64,
    /// The rows of `gcf.csv`.
    #[serde(skip)]
    pub samples: Vec<GcfRow>,
}

/// Runs the flow `a` and writes its files (the module's doc).
pub fn run(a: &GcfStudy) -> Result<GcfRecord> {
    let p = &a.params;
    p.validate()?;
    let out = &a.out;
    super::out::refuse_other_study(out, "gcf")?;
    // Refuse an unusable --out before a run of many seconds, not after it.
    std::fs::create_dir_all(out).because(|| {
        format!(
            "invalid --out = {}: cannot create the directory",
            out.display()
        )
    })?;
    let probe = out.join(".gcf_write_probe");
    std::fs::write(&probe, b"").because(|| {
        format!(
            "invalid --out = {}: the directory is not writable",
            out.display()
        )
    })?;
    let _ = std::fs::remove_file(&probe);
    let _lock = OutLock::acquire(out)?;
    // The sparse systems are small: a sequential factorisation keeps the output bitwise
    // identical whatever the number of cores.
    faer::set_global_parallelism(faer::Par::Seq);
    let start = Instant::now();
    let result =
        gcf::run(p).because(|| "Gauss curvature flow failed; nothing was written".into())?;
    let wall = start.elapsed().as_secs_f64();
    let record = GcfRecord {
        summary: gcf::summarize(p, &result),
        wall_s: wall,
        samples: result.samples,
    };
    record.write(out)?;
    write_toml(&out.join("params.toml"), p)?;
    record.draw(&out.join("gcf.png"))?;
    Ok(record)
}

/// Runs the default scene (`attrition gcf` without flags: `GcfParams::default()`) into `out`.
pub fn run_default(out: &Path) -> Result<GcfRecord> {
    run(&GcfStudy {
        params: GcfParams::default(),
        out: out.to_path_buf(),
    })
}

impl GcfRecord {
    /// Writes `dir/gcf.csv` and `dir/gcf_summary.json`.
    pub fn write(&self, dir: &Path) -> Result<(), OutputError> {
        write_csv(&dir.join("gcf.csv"), &self.samples)?;
        write_json(&dir.join("gcf_summary.json"), self)
    }

    /// Reads the record a run wrote into `dir` (`gcf_summary.json`, `gcf.csv`).
    pub fn read(dir: &Path) -> Result<Self, OutputError> {
        let mut r: Self = read_json(&dir.join("gcf_summary.json"))?;
        r.samples = read_csv(&dir.join("gcf.csv"))?;
        Ok(r)
    }

    /// Draws `gcf.png` into `path` ([`plot`]).
    pub fn draw(&self, path: &Path) -> Result<(), OutputError> {
        plot(path, &self.samples, &self.summary)
    }

    /// The line `attrition gcf` prints of this run written into `out`.
    pub fn report(&self, out: &Path) -> String {
        let summary = &self.summary;
        format!(
            "gcf {}{}: {} steps, mu = {:.4}, volume rate {:.6} (exact {}), face extinction mu \
             a/b/c = {}/{}/{}, mu* intact {}, bilinear {} ({:.1} s) -> {}",
            summary.scheme,
            if summary.power == 1.0 {
                String::new()
            } else {
                format!(" V = K^{}", summary.power)
            },
            summary.steps,
            summary.mu_final,
            summary.volume_rate,
            summary
                .volume_rate_exact
                .map_or_else(|| "none: P != 1".into(), |v| format!("{v:.6}")),
            fmt(summary.face_extinction_mu.a),
            fmt(summary.face_extinction_mu.b),
            fmt(summary.face_extinction_mu.c),
            fmt(summary.mu_star_intact),
            fmt(summary.mu_star_bilinear),
            self.wall_s,
            out.display()
        )
    }
}

fn fmt(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.4}")).unwrap_or_else(|| "-".into())
}

/// `gcf.png`: c/a, b/a, R and S/S0 (with S_a, S_b, S_c) against μ, with the face-pair
/// extinctions marked.
pub fn plot(path: &Path, s: &[GcfRow], summary: &GcfSummary) -> Result<(), OutputError> {
    let col = |f: fn(&GcfRow) -> f64| s.iter().map(|x| (x.mu, f(x))).collect::<Vec<_>>();
    let mut vlines: Vec<(f64, String)> = Vec::new();
    for pair in FacePair::ALL {
        if let Some(m) = summary.face_extinction_mu.get(pair) {
            vlines.push((m, format!("{} faces", pair.name())));
        }
    }
    // The polytope runs to μ → 1; a mesh run stops early: follow its data.
    let x_range = if summary.scheme == "mesh" {
        Some((0.0, summary.mu_final.max(1e-6)))
    } else {
        Some((0.0, 1.0))
    };
    // A fitted extinction beyond the data (a short mesh run) is not drawn.
    let x_hi = x_range.map_or(1.0, |r| r.1);
    vlines.retain(|(m, _)| *m <= x_hi);
    let mut ratio_lines = vlines.clone();
    if let Some(m) = summary.mu_star_bilinear {
        ratio_lines.push((m, "μ* bilinear".into()));
    }
    let ratios = Panel {
        title: "axis ratios".into(),
        x_label: "μ".into(),
        y_label: "ratio".into(),
        series: vec![
            Series::line("c/a", col(|x| x.shape.solid_c_over_a()), 0),
            Series::line("b/a", col(|x| x.shape.b_over_a), 1),
        ],
        x_range,
        vlines: ratio_lines,
        ..Default::default()
    };
    let r = Panel {
        title: "projected circularity".into(),
        x_label: "μ".into(),
        y_label: "R".into(),
        series: vec![Series::line("R", col(|x| x.shape.r), 2)],
        x_range,
        vlines: vlines.clone(),
        ..Default::default()
    };
    let intact = Panel {
        title: "intact surface".into(),
        x_label: "μ".into(),
        y_label: "S/S0".into(),
        series: vec![
            Series::line("S/S0", col(|x| x.shape.s_over_s0), 3),
            Series::line("S_a/S0", col(|x| x.s_a), 4).with_mark(Mark::Dashed),
            Series::line("S_b/S0", col(|x| x.s_b), 5).with_mark(Mark::Dashed),
            Series::line("S_c/S0", col(|x| x.s_c), 6).with_mark(Mark::Dashed),
        ],
        x_range,
        y_range: Some((0.0, 1.05)),
        vlines,
        ..Default::default()
    };
    Figure::new(vec![ratios, r, intact], 3).write_png(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What a run writes reads back as the record it returned.
    #[test]
    fn the_record_reads_back_as_written() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let params = GcfParams {
            mu_max: 0.2,
            ..GcfParams::default()
        };
        let ran = run(&GcfStudy {
            params,
            out: dir.path().to_path_buf(),
        })
        .expect("the default scene runs");
        let read = GcfRecord::read(dir.path()).expect("its record reads back");
        assert_eq!(read.summary, ran.summary);
        assert_eq!(read.samples, ran.samples);
        assert_eq!(read.wall_s, ran.wall_s);
        assert!(dir.path().join("gcf.png").is_file());
        // The committed flow run the comparisons read (validation/compare/run.sh).
        let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("validation/compare/n2000/gcf");
        let c = GcfRecord::read(&committed).expect("the committed gcf run reads back");
        assert_eq!(
            c.summary.mu_star_intact.map(|m| (m * 1e4).round()),
            Some(5054.0)
        );
    }
}
