//! The size a scene needs (issue 32 item 5; validation/dem/sequences/size/RESULTS.md): the
//! residue's mass m_r(n) after n impacts at the same speeds on bodies of different N.
//!
//! ```text
//! cargo run --release --example size_study -- OUT_DIR V1,V2 N1=SWEEP_DIR1 N2=SWEEP_DIR2 …
//! ```
//!
//! Each `SWEEP_DIR` is a finished `dem sweep` output (its `sequences.csv`); only the speeds
//! `V1,V2` [m/s] are read (matched to 1e-6 relative). A sequence that ended early (a single
//! particle left) keeps its last mass, as `analyze` does. Writes
//!
//! * `OUT_DIR/size_mass.csv` — per N, speed and impact n: the sequences, mean m_r and its
//!   standard error over sequences;
//! * `OUT_DIR/size_late.csv` — per N and speed: mean m_r at 100, 200, 400 (± SE) and the late
//!   loss, the fraction of itself the residue lost over the last 100 impacts (± SE);
//! * `OUT_DIR/size_mass.png` — m_r(n) per speed, one curve per N (± SE band as error bars every
//!   40 impacts), and the late loss and m_r(400) against N.
//!
//! ```text
//! cargo run --release --example size_study -- lost SAMPLE.json LOST.csv OUT.png TITLE
//! ```
//!
//! draws where the lost particles sat (`LOST.csv` from `validation/dem/sequences/size/lost.py`):
//! the sample's three projections: the body's outline and the lost particles, coloured by when they left
//! (first 10 impacts, 10–100, after 100).

use attrition::dem::solid::sample::Sample;
use attrition::io::plot::{Figure, LegendAt, Mark, Panel, Series};
use std::collections::BTreeMap;
use std::path::Path;

/// Which particles a group of the `lost` figure holds, by the impact each left at.
type Pick = fn(Option<usize>) -> bool;

/// m_r(n) of every sequence of one speed: sequence index → masses indexed by impact.
type Curves = BTreeMap<usize, Vec<f64>>;

fn read_sweep(dir: &Path, speeds: &[f64]) -> Vec<Curves> {
    let path = dir.join("sequences.csv");
    let mut rd = csv::Reader::from_path(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (a finished dem sweep?)", path.display()));
    let head = rd.headers().expect("a header").clone();
    let col = |name: &str| {
        head.iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{}: no column {name}", path.display()))
    };
    let (cv, cs, cn, cm) = (col("v0"), col("sample"), col("impact"), col("m_r"));
    let mut out = vec![Curves::new(); speeds.len()];
    for r in rd.records() {
        let r = r.expect("a row");
        let v0: f64 = r[cv].parse().expect("v0");
        let Some(k) = speeds.iter().position(|v| ((v - v0) / v).abs() < 1e-6) else {
            continue;
        };
        let s: usize = r[cs].parse().expect("sample");
        let n: usize = r[cn].parse().expect("impact");
        let m: f64 = r[cm].parse().expect("m_r");
        let c = out[k].entry(s).or_default();
        if c.len() <= n {
            c.resize(n + 1, f64::NAN);
        }
        c[n] = m;
    }
    out
}

/// Mean and standard error over the sequences at impact n (a finished sequence keeps its last).
fn mean_se(c: &Curves, n: usize) -> (f64, f64) {
    let v: Vec<f64> = c
        .values()
        .map(|x| x[n.min(x.len() - 1)])
        .filter(|x| x.is_finite())
        .collect();
    let k = v.len() as f64;
    let m = v.iter().sum::<f64>() / k;
    let se = if v.len() > 1 {
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (k - 1.0) / k).sqrt()
    } else {
        f64::NAN
    };
    (m, se)
}

/// Late loss of each sequence, (m(n−100) − m(n)) / m(n−100) at its last impact n, as mean ± SE.
fn late_loss(c: &Curves) -> (f64, f64) {
    let v: Vec<f64> = c
        .values()
        .filter(|x| x.len() > 100)
        .map(|x| {
            let n = x.len() - 1;
            (x[n - 100] - x[n]) / x[n - 100]
        })
        .collect();
    let k = v.len() as f64;
    let m = v.iter().sum::<f64>() / k;
    let se = (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (k - 1.0).max(1.0) / k).sqrt();
    (m, se)
}

/// The `lost` mode: the sample's projections with its lost particles marked.
fn draw_lost(a: &[String]) {
    let sample = Sample::read(Path::new(&a[2])).expect("a sample file");
    let mut rd = csv::Reader::from_path(&a[3]).expect("LOST.csv");
    let mut when = vec![None; sample.positions.len()];
    for r in rd.records() {
        let r = r.expect("a row");
        let i: usize = r[0].parse().expect("particle");
        let k: usize = r[1].parse().expect("impact_lost");
        when[i] = Some(k);
    }
    let groups: [(&str, Pick, usize); 3] = [
        ("lost in impacts 1-10", |w| w.is_some_and(|k| k <= 10), 0),
        (
            "lost in 11-100",
            |w| w.is_some_and(|k| (11..=100).contains(&k)),
            3,
        ),
        ("lost after 100", |w| w.is_some_and(|k| k > 100), 1),
    ];
    let kept = when.iter().filter(|w| w.is_none()).count();
    let (lo, hi) = sample.positions.iter().fold(
        ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]),
        |(mut lo, mut hi), p| {
            for k in 0..3 {
                lo[k] = lo[k].min(1e3 * p[k]);
                hi[k] = hi[k].max(1e3 * p[k]);
            }
            (lo, hi)
        },
    );
    let mut panels = Vec::new();
    for (ax, ay, name) in [(0, 1, "x-y"), (0, 2, "x-z"), (1, 2, "y-z")] {
        // The outline of the packed body's particle centres, with room above for the legend.
        let outline = vec![
            (lo[ax], lo[ay]),
            (hi[ax], lo[ay]),
            (hi[ax], hi[ay]),
            (lo[ax], hi[ay]),
            (lo[ax], lo[ay]),
        ];
        let mut series = vec![Series::line(
            format!("body outline ({kept} particles kept)"),
            outline,
            7,
        )];
        series.extend(groups.iter().map(|(label, pick, color)| {
            let pts: Vec<(f64, f64)> = sample
                .positions
                .iter()
                .zip(&when)
                .filter(|(_, w)| pick(**w))
                .map(|(p, _)| (1e3 * p[ax], 1e3 * p[ay]))
                .collect();
            let n = pts.len();
            Series::points(format!("{label} ({n})"), pts, *color)
        }));
        let pad = 0.05 * (hi[ax] - lo[ax]);
        panels.push(Panel {
            title: format!("{}: {name} projection", a[5]),
            x_label: format!("{} [mm]", ["x", "y", "z"][ax]),
            y_label: format!("{} [mm]", ["x", "y", "z"][ay]),
            series,
            x_range: Some((lo[ax] - pad, hi[ax] + pad)),
            y_range: Some((lo[ay] - pad, hi[ay] + 0.6 * (hi[ay] - lo[ay]))),
            legend: LegendAt::UpperLeft,
            ..Panel::default()
        });
    }
    Figure::new(panels, 3)
        .write_png(Path::new(&a[4]))
        .expect("the PNG");
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    if a.get(1).map(String::as_str) == Some("lost") {
        if a.len() < 6 {
            eprintln!("usage: size_study lost SAMPLE.json LOST.csv OUT.png TITLE");
            std::process::exit(2);
        }
        draw_lost(&a);
        return;
    }
    if a.len() < 4 {
        eprintln!("usage: size_study OUT_DIR V1,V2 N1=SWEEP_DIR1 N2=SWEEP_DIR2 …");
        std::process::exit(2);
    }
    let out = Path::new(&a[1]);
    let speeds: Vec<f64> = a[2]
        .split(',')
        .map(|s| s.parse().expect("a speed in m/s"))
        .collect();
    let sizes: Vec<(usize, Vec<Curves>)> = a[3..]
        .iter()
        .map(|arg| {
            let (n, d) = arg.split_once('=').expect("N=SWEEP_DIR");
            (n.parse().expect("N"), read_sweep(Path::new(d), &speeds))
        })
        .collect();
    std::fs::create_dir_all(out).expect("OUT_DIR");
    let mut mass = csv::Writer::from_path(out.join("size_mass.csv")).expect("size_mass.csv");
    mass.write_record(["N", "v0", "impact", "sequences", "m_r", "m_r_se"])
        .unwrap();
    let mut late = csv::Writer::from_path(out.join("size_late.csv")).expect("size_late.csv");
    late.write_record([
        "N",
        "v0",
        "sequences",
        "m_r_100",
        "se_100",
        "m_r_200",
        "se_200",
        "m_r_400",
        "se_400",
        "late_loss",
        "late_loss_se",
    ])
    .unwrap();
    let mut panels = Vec::new();
    let mut late_pts = vec![Vec::new(); speeds.len()];
    let mut m400_pts = vec![Vec::new(); speeds.len()];
    for (k, v0) in speeds.iter().enumerate() {
        let mut series = Vec::new();
        for (j, (n_p, curves)) in sizes.iter().enumerate() {
            let color = [0, 1, 3, 5, 4, 6][j % 6];
            let c = &curves[k];
            if c.is_empty() {
                eprintln!("N = {n_p}: no sequences at {v0} m/s");
                continue;
            }
            let last = c.values().map(|x| x.len() - 1).max().unwrap();
            let mut pts = Vec::new();
            let (mut bars, mut bar_err) = (Vec::new(), Vec::new());
            for n in 0..=last {
                let (m, se) = mean_se(c, n);
                mass.write_record([
                    n_p.to_string(),
                    v0.to_string(),
                    n.to_string(),
                    c.len().to_string(),
                    m.to_string(),
                    if se.is_finite() {
                        se.to_string()
                    } else {
                        String::new()
                    },
                ])
                .unwrap();
                pts.push((n as f64, m));
                if n % 40 == 20 {
                    bars.push((n as f64, m));
                    bar_err.push(se);
                }
            }
            let label = format!("N = {n_p} ({} seq.)", c.len());
            series.push(Series::line(label, pts, color));
            series.push(
                Series::points("", bars, color)
                    .with_errors(bar_err)
                    .with_mark(Mark::Points),
            );
            let at = |n: usize| mean_se(c, n.min(last));
            let ((m1, s1), (m2, s2), (m4, s4)) = (at(100), at(200), at(400));
            let (ll, lls) = late_loss(c);
            let f = |x: f64| {
                if x.is_finite() {
                    x.to_string()
                } else {
                    String::new()
                }
            };
            late.write_record([
                n_p.to_string(),
                v0.to_string(),
                c.len().to_string(),
                f(m1),
                f(s1),
                f(m2),
                f(s2),
                f(m4),
                f(s4),
                f(ll),
                f(lls),
            ])
            .unwrap();
            println!(
                "N = {n_p:>6}, v0 = {v0:.2} m/s, {} seq.: m_r(100) {m1:.4} ± {s1:.4}, m_r(200) {m2:.4} ± {s2:.4}, m_r(400) {m4:.4} ± {s4:.4}, late loss {:.2} % ± {:.2} % per 100 impacts",
                c.len(),
                100.0 * ll,
                100.0 * lls
            );
            late_pts[k].push(((*n_p as f64), 100.0 * ll, 100.0 * lls));
            m400_pts[k].push(((*n_p as f64), m4, s4));
        }
        panels.push(Panel {
            title: format!("v0 = {v0:.2} m/s: residue mass against impacts"),
            x_label: "impacts n".into(),
            y_label: "m_r (mean over sequences)".into(),
            series,
            legend: LegendAt::LowerLeft,
            ..Panel::default()
        });
    }
    let against_n = |pts: &[Vec<(f64, f64, f64)>], title: &str, y: &str, legend| Panel {
        title: title.into(),
        x_label: "particles N".into(),
        y_label: y.into(),
        series: pts
            .iter()
            .enumerate()
            .map(|(k, p)| {
                Series::line(
                    format!("v0 = {:.2} m/s", speeds[k]),
                    p.iter().map(|q| (q.0, q.1)).collect(),
                    k,
                )
                .with_mark(Mark::LinePoints)
                .with_errors(p.iter().map(|q| q.2).collect())
            })
            .collect(),
        legend,
        ..Panel::default()
    };
    panels.push(against_n(
        &late_pts,
        "late loss: % of the residue lost over the last 100 impacts",
        "late loss [% per 100 impacts]",
        LegendAt::UpperLeft,
    ));
    panels.push(against_n(
        &m400_pts,
        "residue after 400 impacts",
        "m_r(400)",
        LegendAt::LowerLeft,
    ));
    mass.flush().unwrap();
    late.flush().unwrap();
    Figure::new(panels, 2)
        .write_png(&out.join("size_mass.png"))
        .expect("size_mass.png");
}
