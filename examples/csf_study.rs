//! The curve-shortening-flow study of validation/csf (run by validation/csf/run.sh):
//!
//! * `mu_star.csv` — bilinear break μ* of b/a(μ) for the 1.4 × 1.2 rectangle, per scheme and M;
//! * `b_over_a.csv` — b/a(μ) at M = 400 for every scheme;
//! * `flat_delta.csv` — flat fraction against δ at fixed μ, and the μ where it reaches zero;
//! * `work_precision.csv` — relative area-law error |Ȧ+2π|/2π against wall time;
//! * `stability.csv` — the explicit scheme without its guard over (dt/h², M): stable or not.
//!
//! Figures (drawn from the CSVs alone by [`attrition::figures::csf`], also by `attrition
//! figures`; `--plot-only` skips the runs): figures/csf_b_over_a.png, csf_flat_delta.png,
//! csf_work_precision.png, csf_stability.png, csf_mu_star.png.
//!
//! Usage: `cargo run --release --example csf_study -- [--plot-only] [VALIDATION_DIR] [FIGURES_DIR]`

use attrition::figures::csf::{BoaRow, FlatRow, MuStarRow, StabRow, WpRow};
use attrition::flow::csf::{run, CsfError, CsfParams, InitialShape, RunOptions, Scheme};
use attrition::io::write_csv;
use attrition::shape::intact::{flat_fraction, Side};
use std::path::{Path, PathBuf};

fn label(scheme: Scheme, order: u8) -> String {
    match (scheme, order) {
        (Scheme::Bgn, 2) => "bgn (BDF2)".into(),
        (Scheme::Bgn, _) => "bgn (order 1)".into(),
        (s, _) => s.name().into(),
    }
}

fn params(scheme: Scheme, order: u8, m: usize, dt_max: f64) -> CsfParams {
    CsfParams {
        scheme,
        bgn_order: order,
        vertices: m,
        dt_max,
        ..Default::default()
    }
}

fn mu_star_study(dir: &Path) {
    let mut rows = Vec::new();
    let mut boa = Vec::new();
    let cases: &[(Scheme, u8, &[usize])] = &[
        (Scheme::Bgn, 2, &[50, 100, 200, 400, 800, 1600]),
        (Scheme::Bgn, 1, &[50, 100, 200, 400, 800]),
        (Scheme::Explicit, 1, &[50, 100, 200, 400]),
        (Scheme::Crystalline, 1, &[48, 100, 200, 400, 800, 1600]),
    ];
    for &(scheme, order, ms) in cases {
        for &m in ms {
            let dt_max = 2.5e-4;
            let r = run(
                &InitialShape::default(),
                &params(scheme, order, m, dt_max),
                RunOptions::default(),
            )
            .unwrap();
            let s = &r.summary;
            let b = s.bilinear.unwrap();
            eprintln!(
                "mu*: {} M={m}: mu* = {:.4}, rel. area-law error {:.2e}, {:.3} s",
                label(scheme, order),
                b.mu_star,
                rate_error(s),
                s.wall_time_s
            );
            rows.push(MuStarRow {
                scheme: label(scheme, order),
                m: s.vertices,
                dt_max,
                mu_star: b.mu_star,
                plateau: b.plateau,
                slope: b.slope,
                rms: b.rms,
                area_rate_rel_error: rate_error(s),
                mu_flat_zero: s.mu_flat_zero.unwrap_or(-1.0),
                steps: s.steps,
                wall_s: s.wall_time_s,
            });
            if m == 400 && order == if scheme == Scheme::Bgn { 2 } else { 1 } {
                boa.extend(r.samples.iter().map(|x| BoaRow {
                    scheme: label(scheme, order),
                    mu: x.mu,
                    b_over_a: x.shape.b_over_a,
                    flat_fraction: x.shape.s_over_s0,
                }));
            }
        }
    }
    write_csv(&dir.join("mu_star.csv"), &rows).unwrap();
    write_csv(&dir.join("b_over_a.csv"), &boa).unwrap();
}

fn flat_study(dir: &Path) {
    let deltas = [1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 1e-6];
    let mut rows = Vec::new();
    for (scheme, m) in [(Scheme::Bgn, 800), (Scheme::Crystalline, 800)] {
        let p = CsfParams {
            mu_max: 0.3,
            sample_dmu: 0.0025,
            ..params(scheme, 2, m, 2.5e-4)
        };
        let opts = RunOptions {
            record_curves: true,
            ..Default::default()
        };
        let r = run(&InitialShape::default(), &p, opts).unwrap();
        let n = r.corners.len();
        let sides: Vec<Side> = (0..n)
            .map(|i| Side {
                p: r.corners[i],
                q: r.corners[(i + 1) % n],
            })
            .collect();
        for &d in &deltas {
            for (k, c) in r.curves.iter().enumerate() {
                rows.push(FlatRow {
                    scheme: scheme.name().into(),
                    delta: d,
                    mu: r.samples[k].mu,
                    flat_fraction: flat_fraction(c, &sides, d, r.summary.perimeter0),
                });
            }
        }
    }
    write_csv(&dir.join("flat_delta.csv"), &rows).unwrap();
}

/// The relative area-rate error of a run to μ = 0.95 (long enough to measure a rate).
fn rate_error(s: &attrition::flow::csf::CsfSummary) -> f64 {
    s.area_rate_rel_error
        .expect("a run to mu = 0.95 measures its area rate")
}

fn best_of(n: usize, f: impl Fn() -> attrition::flow::csf::CsfRun) -> attrition::flow::csf::CsfRun {
    let mut best = f();
    // Repeat only the short runs (their timings are the noisiest).
    let n = if best.summary.wall_time_s < 0.3 { n } else { 1 };
    for _ in 1..n {
        let r = f();
        if r.summary.wall_time_s < best.summary.wall_time_s {
            best = r;
        }
    }
    best
}

fn work_precision(dir: &Path) {
    let mut rows = Vec::new();
    // (scheme, order, [(M, dt_max)]): each resolution pairs M with a step that balances the
    // scheme's time error against its spatial error.
    type Case = (Scheme, u8, Vec<(usize, f64)>);
    let cases: Vec<Case> = vec![
        (
            Scheme::Bgn,
            2,
            vec![
                (50, 4e-3),
                (100, 2e-3),
                (200, 1e-3),
                (300, 1e-3),
                (400, 1e-3),
                (800, 5e-4),
                (1600, 2.5e-4),
            ],
        ),
        (
            Scheme::Bgn,
            1,
            vec![
                (50, 1e-3),
                (100, 2.5e-4),
                (200, 6e-5),
                (400, 1.5e-5),
                (800, 4e-6),
            ],
        ),
        (
            Scheme::Explicit,
            1,
            vec![(25, 1.0), (50, 1.0), (100, 1.0), (200, 1.0), (400, 1.0)],
        ),
        (
            Scheme::Crystalline,
            1,
            vec![
                (48, 1e-3),
                (100, 2.5e-4),
                (200, 6e-5),
                (400, 1.5e-5),
                (800, 4e-6),
            ],
        ),
    ];
    for (scheme, order, res) in cases {
        for (m, dt_max) in res {
            let p = params(scheme, order, m, dt_max);
            let r = best_of(3, || {
                run(&InitialShape::default(), &p, RunOptions::default()).unwrap()
            });
            let s = &r.summary;
            eprintln!(
                "work-precision: {} M={m} dt_max={dt_max:e}: error {:.2e} in {:.4} s ({} steps)",
                label(scheme, order),
                rate_error(s),
                s.wall_time_s,
                s.steps
            );
            rows.push(WpRow {
                scheme: label(scheme, order),
                m,
                dt_max,
                steps: s.steps,
                wall_s: s.wall_time_s,
                area_rate_rel_error: rate_error(s),
            });
        }
    }
    write_csv(&dir.join("work_precision.csv"), &rows).unwrap();
}

fn stability(dir: &Path) {
    let mut rows = Vec::new();
    for m in [25usize, 50, 100, 200, 300] {
        for r in [
            0.30, 0.40, 0.45, 0.48, 0.49, 0.50, 0.51, 0.52, 0.55, 0.60, 0.70,
        ] {
            // Each step is r·h² of the current curve (explicit_cfl = 2r), no guard.
            // Every other cap off (dt_ratio, dt_life), so the step really is r·h².
            let p = CsfParams {
                scheme: Scheme::Explicit,
                vertices: m,
                explicit_cfl: 2.0 * r,
                dt_max: 1.0,
                dt_ratio: 1e9,
                dt_life: 1e9,
                mu_max: 0.95,
                ..Default::default()
            };
            let opts = RunOptions {
                check_stability: false,
                ..Default::default()
            };
            let (stable, steps, err, rf, detail) = match run(&InitialShape::default(), &p, opts) {
                Ok(x) => (
                    1,
                    x.summary.steps,
                    rate_error(&x.summary),
                    x.summary.r_final,
                    "ok".to_string(),
                ),
                Err(CsfError::Unstable { step, reason, .. }) => (0, step, -1.0, -1.0, reason),
                Err(e) => (0, 0, -1.0, -1.0, e.to_string()),
            };
            eprintln!("stability M={m} dt/h²={r}: stable={stable} ({detail})");
            rows.push(StabRow {
                m,
                dt_over_h2: r,
                stable,
                steps_or_failure_step: steps,
                area_rate_rel_error: err,
                r_final: rf,
                detail: detail.chars().take(80).collect(),
            });
        }
    }
    write_csv(&dir.join("stability.csv"), &rows).unwrap();
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let plot_only = args.iter().any(|a| a == "--plot-only");
    args.retain(|a| a != "--plot-only");
    let only_stability = args.iter().any(|a| a == "--stability");
    args.retain(|a| a != "--stability");
    let dir = PathBuf::from(args.first().cloned().unwrap_or("validation/csf".into()));
    let fig = PathBuf::from(args.get(1).cloned().unwrap_or("figures".into()));
    if only_stability {
        stability(&dir);
    } else if !plot_only {
        stability(&dir);
        mu_star_study(&dir);
        flat_study(&dir);
        work_precision(&dir);
    }
    if let Err(e) = attrition::figures::csf::draw(&dir, &fig) {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
