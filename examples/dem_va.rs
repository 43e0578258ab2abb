//! Onsets of damage per orientation (validation/dem/va/RESULTS.md):
//!
//! ```text
//! cargo run --release --example dem_va -- onsets SAMPLE PARAMS|- S0 S1 TOL OUT_ONSETS.csv OUT_SCAN.csv
//! cargo run --release --example dem_va -- grid   SAMPLE PARAMS|- S0 S1 V1,V2,.. OUT.csv
//! ```
//!
//! Orientation `s` is the one `attrition dem phases --seed 1` uses for sample `s`
//! (`orientation_seed(1, s)`), so `s = 0…3` repeat the onsets of validation/dem/phases.
//!
//! `onsets`: for each orientation, a scan in `v0` (×1.5 from 4 m/s; down for the first broken
//! beam, up until the body has lost ≥ 1 % of its mass), then two geometric bisections to
//! `hi/lo ≤ 1 + TOL`: the first broken beam (`broken_beams > 0`) and the first mass loss
//! (`1 − m_1st ≥ 0.5/N`: a fragment of at least about one particle detached). Recorded per
//! orientation: the tilt of the body (angle between the wall normal and the nearest body axis;
//! 0° = flat face, 54.7° = symmetric corner), the particles whose bottom lies within 0.1 and
//! 0.5 mean diameters of the lowest point at set-up, and, at the lowest speed that broke a
//! beam, the first broken beam's strain, bending angle and height above the wall.
//! `grid`: every orientation at every speed, rows in the `phases.csv` format (and
//! `*_modes.csv`: how each broken beam broke — axial term in compression, in tension, or
//! bending — classified at the step it broke).
//! `analyse DIR`: tables on stdout, `DIR/../va_summary.json`, `figures/dem_va_onsets.png`.
//!
//! `VA_RULE=tension` runs the impacts with this example's own step loop (the steps of
//! `DemWorld::step`, no fast-forward) and the breaking rule `(max(ε, 0)/ε_th)² + Θ/Θ_th`
//! (compression does not break beams); `VA_RULE=signed` runs the same loop with the rule as
//! written (checked: identical broken beams, masses and steps to `impact_with`).
use attrition::dem::impact::row::ImpactRow;

use attrition::dem::dynamics::world::DemWorld;
use attrition::dem::impact::phase_sweep::orientation_seed;
use attrition::dem::impact::{impact_with, uniform_rotation, ImpactParams};
use attrition::dem::params::DemParams;
use attrition::dem::solid::sample::Sample;
use attrition::figures::dem_va::{OnsetRow, ScanRow, SetSummary};
use attrition::io::write_csv;
use rand::SeedableRng;
use rayon::prelude::*;
use std::path::Path;

/// State of the first broken beam(s) of an impact.
#[derive(Debug, Clone, Copy, Default)]
struct FirstBreak {
    strain: f64,
    theta_deg: f64,
    /// Height of the lower particle's bottom above the wall, in mean diameters.
    height_d: f64,
    wall_contacts: usize,
    max_wall_contacts: usize,
    step: u64,
    /// Beams of the sample at the less bonded end of the first broken beam.
    degree: u32,
    /// Largest wall overlap `δ/r` at the break.
    wall_overlap_r: f64,
    /// Elastic Hertz wall force summed over the wall contacts at the break \[N\].
    wall_force: f64,
}

fn cpu_time() -> f64 {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").unwrap_or_default();
    let after = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = after.split_whitespace().collect();
    let tick = |k: usize| f.get(k).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

struct Ctx {
    sample: Sample,
    dem: DemParams,
    ip: ImpactParams,
    mean_d: f64,
}

/// Outcome of an impact (either driver).
struct Outcome {
    m_1st: f64,
    m_2nd: f64,
    n_fragments: usize,
    broken_beams: usize,
    steps: u64,
}

/// Which breaking rule the impact uses: the world's (`DemWorld::step`, as written, compression
/// counts), or this example's own step loop with the axial term `(max(ε, 0)/ε_th)²` (tension
/// only) or with the signed `ε` (a check of the loop against the world's).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Rule {
    World,
    TensionOnly,
    SignedLoop,
}

fn rule() -> Rule {
    match std::env::var("VA_RULE").as_deref() {
        Ok("tension") => Rule::TensionOnly,
        Ok("signed") => Rule::SignedLoop,
        _ => Rule::World,
    }
}

/// One impact with the example's own step loop: the steps of `DemWorld::step` (half kick and
/// drift, neighbour rebuild, forces, half kick), then the load ratios computed here from
/// [`strain_of`] with the axial term of `rule`, and `BondSet::process_broken`. The stop
/// criterion is `impact_with`'s ([`stop_check`], rigid look-ahead every `lookahead_every`
/// steps); there is no fast-forward.
fn impact_loop(
    c: &Ctx,
    p: &ImpactParams,
    seed: u64,
    rule: Rule,
    mut observe: impl FnMut(&DemWorld),
) -> Outcome {
    use attrition::dem::dynamics::verlet::{half_kick, half_kick_drift, Kicks};
    use attrition::dem::impact::fragments::fragments_of;
    use attrition::dem::impact::impact_world;
    use attrition::dem::impact::stop::stop_check;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let rot = uniform_rotation(&mut rng);
    let mut w = impact_world(
        &attrition::dem::impact::specimen::Specimen::new(&c.sample, &c.dem).unwrap(),
        p,
        &rot,
    )
    .unwrap();
    let eth = c.dem.beam.strain_threshold;
    let tth = c.dem.beam.bending_threshold();
    let mean_r = w.particles.radius.iter().sum::<f64>() / w.particles.len() as f64;
    let margin = p.lookahead_margin * mean_r;
    let mut frag = fragments_of(&w);
    let mut frag_broken = 0usize;
    let dt = w.dt();
    let kicks = Kicks::new(&w.particles, dt);
    loop {
        half_kick_drift(&mut w.particles, &kicks);
        if w.neighbors.needs_rebuild(&w.particles.position) {
            let (x, r, b) = (&w.particles.position, &w.particles.radius, &w.bonds);
            w.neighbors.rebuild(x, r, b);
        }
        w.compute_forces();
        half_kick(&mut w.particles, &kicks);
        w.step += 1;
        w.time += dt;
        let ratios: Vec<f64> = (0..w.bonds.len())
            .into_par_iter()
            .map(|b| {
                if w.bonds.broken[b] {
                    return 0.0;
                }
                let st = w.beam_strain(b);
                let e = if rule == Rule::TensionOnly {
                    st.strain.max(0.0)
                } else {
                    st.strain
                } / eth;
                let th = st.theta_i.norm().max(st.theta_j.norm());
                e * e + th / tth
            })
            .collect();
        if ratios.iter().any(|&r| r >= 1.0) {
            let step = w.step;
            for (b, &r) in ratios.iter().enumerate() {
                if r >= 1.0 {
                    w.bonds
                        .break_bond(attrition::dem::solid::bond::BondId(b as u32), step);
                }
            }
        }
        observe(&w);
        if w.step % p.check_every == 0 {
            let nb = w.bonds.broken_count();
            if nb != frag_broken {
                frag = fragments_of(&w);
                frag_broken = nb;
            }
            let pp = &w.particles;
            let wall = (0..pp.len())
                .filter(|&i| pp.position[i].z < pp.radius[i])
                .count();
            let contacts = w
                .neighbors
                .pairs
                .iter()
                .filter(|&&[i, j]| {
                    let (i, j) = (i as usize, j as usize);
                    let bonded = w
                        .bonds
                        .find(i, j)
                        .is_some_and(|b| !w.bonds.broken[b.0 as usize]);
                    !bonded
                        && (pp.position[i] - pp.position[j]).norm() < pp.radius[i] + pp.radius[j]
                })
                .count();
            let look = (w.step % p.lookahead_every == 0).then_some(margin);
            if stop_check(&w, &frag, wall, contacts, look)
                .reason()
                .is_some()
            {
                break;
            }
            assert!(w.step < p.max_steps, "step cap at v0 = {}", p.v0);
        }
    }
    let frag = fragments_of(&w);
    Outcome {
        m_1st: frag.m_1st(),
        m_2nd: frag.m_2nd(),
        n_fragments: frag.count(),
        broken_beams: w.bonds.broken_count(),
        steps: w.step,
    }
}

fn run_one(c: &Ctx, s: usize, v0: f64) -> (ScanRow, Option<FirstBreak>) {
    let p = ImpactParams { v0, ..c.ip.clone() };
    let mut first: Option<FirstBreak> = None;
    let mut max_wall = 0usize;
    let mut seen = 0usize;
    let mut modes = [0u32; 3];
    let eth = c.dem.beam.strain_threshold;
    let tth = c.dem.beam.bending_threshold_deg;
    let t0 = cpu_time();
    let obs = |w: &DemWorld| {
        let pp = &w.particles;
        if w.bonds.broken_count() != seen {
            seen = w.bonds.broken_count();
            for b in
                (0..w.bonds.len()).filter(|&b| w.bonds.broken[b] && w.bonds.broken_at[b] == w.step)
            {
                let st = w.beam_strain(b);
                let th = st.theta_i.norm().max(st.theta_j.norm()).to_degrees();
                let ax = (st.strain / eth).powi(2);
                let k = if ax > th / tth {
                    usize::from(st.strain > 0.0)
                } else {
                    2
                };
                modes[k] += 1;
            }
        }
        if first.is_some() {
            return;
        }
        let wall = (0..pp.len())
            .filter(|&i| pp.position[i].z < pp.radius[i])
            .count();
        max_wall = max_wall.max(wall);
        if w.bonds.broken_count() == 0 {
            return;
        }
        let e_star = w.params.wall_effective_modulus();
        let (mut ov, mut force) = (0.0f64, 0.0);
        for i in 0..pp.len() {
            let (r, d) = (pp.radius[i], pp.radius[i] - pp.position[i].z);
            if d > 0.0 {
                ov = ov.max(d / r);
                force += 4.0 / 3.0 * e_star * (r * d).sqrt() * d;
            }
        }
        let mut fb = FirstBreak {
            wall_overlap_r: ov,
            wall_force: force,
            wall_contacts: wall,
            max_wall_contacts: max_wall,
            step: w.step,
            height_d: f64::INFINITY,
            ..Default::default()
        };
        for b in (0..w.bonds.len()).filter(|&b| w.bonds.broken[b]) {
            let [i, j] = w.bonds.pairs[b];
            let st = w.beam_strain(b);
            let th = st.theta_i.norm().max(st.theta_j.norm()).to_degrees();
            if th > fb.theta_deg || fb.height_d.is_infinite() {
                fb.strain = st.strain;
                fb.theta_deg = th;
            }
            let h = [i, j]
                .iter()
                .map(|&k| pp.position[k as usize].z - pp.radius[k as usize])
                .fold(f64::INFINITY, f64::min)
                / c.mean_d;
            fb.height_d = fb.height_d.min(h);
            let deg = |k: u32| w.bonds.links(k as usize).len() as u32;
            fb.degree = if fb.degree == 0 {
                deg(i).min(deg(j))
            } else {
                fb.degree.min(deg(i)).min(deg(j))
            };
        }
        first = Some(fb);
    };
    let seed = orientation_seed(1, s);
    let r = match rule() {
        Rule::World => {
            let r = impact_with(
                &attrition::dem::impact::specimen::Specimen::new(&c.sample, &c.dem).unwrap(),
                &p,
                seed,
                obs,
            )
            .unwrap_or_else(|e| panic!("impact s={s} v0={v0}: {e}"));
            Outcome {
                m_1st: r.m_1st,
                m_2nd: r.m_2nd,
                n_fragments: r.n_fragments,
                broken_beams: r.broken_beams,
                steps: r.steps,
            }
        }
        rl => impact_loop(c, &p, seed, rl, obs),
    };
    let cpu = cpu_time() - t0;
    (
        ScanRow {
            sample: s as u32,
            v0,
            broken_beams: r.broken_beams as u32,
            loss: 1.0 - r.m_1st,
            m_1st: r.m_1st,
            m_2nd: r.m_2nd,
            n_fragments: r.n_fragments as u32,
            steps: r.steps,
            cpu_s: cpu,
            broke_compression: modes[0],
            broke_tension: modes[1],
            broke_bending: modes[2],
        },
        first,
    )
}

fn geometry(c: &Ctx, s: usize) -> (f64, u32, u32, u32, u32) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(orientation_seed(1, s));
    let rot = uniform_rotation(&mut rng);
    // Wall normal in the body frame (box sides along x, y, z before the rotation).
    let nb = rot.inverse() * attrition::math::Vec3::z();
    let (k, m) = (0..3)
        .map(|k| (k, nb[k].abs()))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let tilt = m.min(1.0).acos().to_degrees();
    let w = attrition::dem::impact::impact_world(
        &attrition::dem::impact::specimen::Specimen::new(&c.sample, &c.dem).unwrap(),
        &c.ip,
        &rot,
    )
    .unwrap();
    let pp = &w.particles;
    let bottoms: Vec<f64> = (0..pp.len())
        .map(|i| pp.position[i].z - pp.radius[i])
        .collect();
    let low = bottoms.iter().copied().fold(f64::INFINITY, f64::min);
    let near = |d: f64| bottoms.iter().filter(|&&b| b - low < d * c.mean_d).count() as u32;
    let lowest = (0..pp.len())
        .min_by(|&i, &j| bottoms[i].total_cmp(&bottoms[j]))
        .unwrap();
    (
        tilt,
        k as u32,
        near(0.1),
        near(0.5),
        w.bonds.links(lowest).len() as u32,
    )
}

fn onsets(c: &Ctx, s: usize, tol: f64) -> (OnsetRow, Vec<ScanRow>) {
    let n = c.sample.len() as f64;
    let lost = |r: &ScanRow| r.loss >= 0.5 / n;
    let mut rows: Vec<ScanRow> = Vec::new();
    let mut first_at: Vec<(f64, FirstBreak)> = Vec::new();
    let mut eval = |v: f64, rows: &mut Vec<ScanRow>| {
        let (r, fb) = run_one(c, s, v);
        if let Some(fb) = fb {
            first_at.push((v, fb));
        }
        eprintln!(
            "s={s} v0={v:.3}: broken {} loss {:.2e} steps {} cpu {:.1}",
            r.broken_beams, r.loss, r.steps, r.cpu_s
        );
        rows.push(r.clone());
        r
    };
    // Scan down for the first broken beam.
    let mut v = 4.0;
    while eval(v, &mut rows).broken_beams > 0 && v > 0.3 {
        v /= 1.5;
    }
    // Scan up until >= 1 % mass loss.
    v = rows.iter().map(|r| r.v0).fold(0.0, f64::max);
    while !rows.iter().any(|r| r.loss >= 0.01) && v < 500.0 {
        v *= 1.5;
        eval(v, &mut rows);
    }
    let bracket = |rows: &[ScanRow], pred: &dyn Fn(&ScanRow) -> bool| {
        let hi = rows
            .iter()
            .filter(|r| pred(r))
            .map(|r| r.v0)
            .fold(f64::INFINITY, f64::min);
        let lo = rows
            .iter()
            .filter(|r| r.v0 < hi && !pred(r))
            .map(|r| r.v0)
            .fold(0.0, f64::max);
        (lo, hi)
    };
    let broke = |r: &ScanRow| r.broken_beams > 0;
    for pred in [&broke as &dyn Fn(&ScanRow) -> bool, &lost] {
        loop {
            let (lo, hi) = bracket(&rows, pred);
            if !(hi.is_finite() && lo > 0.0) || hi / lo <= 1.0 + tol {
                break;
            }
            eval((lo * hi).sqrt(), &mut rows);
        }
    }
    let (va_lo, va_hi) = bracket(&rows, &broke);
    let (vml_lo, vml_hi) = bracket(&rows, &lost);
    let fb = first_at
        .iter()
        .filter(|(v, _)| *v == va_hi)
        .map(|x| x.1)
        .next()
        .unwrap_or_default();
    let (tilt, face, n1, n5, low_deg) = geometry(c, s);
    let row = OnsetRow {
        sample: s as u32,
        tilt_deg: tilt,
        face_axis: face,
        near_0p1d: n1,
        near_0p5d: n5,
        va_lo,
        va_hi,
        vml_lo,
        vml_hi,
        ml_nonmonotone: rows.iter().filter(|r| r.v0 > vml_hi && !lost(r)).count() as u32,
        break_strain: fb.strain,
        break_theta_deg: fb.theta_deg,
        break_height_d: fb.height_d,
        break_wall_contacts: fb.wall_contacts as u32,
        break_max_wall_contacts: fb.max_wall_contacts as u32,
        break_step: fb.step,
        break_wall_overlap_r: fb.wall_overlap_r,
        break_wall_force: fb.wall_force,
        break_degree: fb.degree,
        lowest_degree: low_deg,
        impacts: rows.len() as u32,
    };
    rows.sort_by(|a, b| a.v0.total_cmp(&b.v0));
    (row, rows)
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    if a.first().map(String::as_str) == Some("analyse") {
        analyse(Path::new(&a[1]));
        return;
    }
    let usage = "usage: dem_va onsets SAMPLE PARAMS|- S0 S1 TOL ONSETS.csv SCAN.csv | grid SAMPLE PARAMS|- S0 S1 V1,V2,.. OUT.csv";
    if a.len() < 7 {
        panic!("{usage}");
    }
    let bytes = std::fs::read(&a[1]).expect("read sample");
    let sample = Sample::from_json(&bytes, Path::new(&a[1])).expect("sample");
    let dem = if a[2] == "-" {
        DemParams::default()
    } else {
        DemParams::from_toml_str(&std::fs::read_to_string(&a[2]).expect("read params"))
            .expect("params")
    };
    let mean_d = 2.0 * sample.radii.iter().sum::<f64>() / sample.len() as f64;
    let c = Ctx {
        sample,
        dem,
        ip: ImpactParams::default(),
        mean_d,
    };
    let s0: usize = a[3].parse().unwrap();
    let s1: usize = a[4].parse().unwrap();
    match a[0].as_str() {
        "onsets" => {
            let tol: f64 = a[5].parse().unwrap();
            let out: Vec<(OnsetRow, Vec<ScanRow>)> = (s0..s1)
                .into_par_iter()
                .map(|s| onsets(&c, s, tol))
                .collect();
            let on: Vec<OnsetRow> = out.iter().map(|o| o.0.clone()).collect();
            let scan: Vec<ScanRow> = out.into_iter().flat_map(|o| o.1).collect();
            write_csv(Path::new(&a[6]), &on).expect("write onsets");
            write_csv(Path::new(&a[7]), &scan).expect("write scan");
        }
        "grid" => {
            let vs: Vec<f64> = a[5].split(',').map(|x| x.parse().unwrap()).collect();
            let tasks: Vec<(usize, f64)> = (s0..s1)
                .flat_map(|s| vs.iter().map(move |&v| (s, v)))
                .collect();
            let both: Vec<(ImpactRow, ScanRow)> = tasks
                .par_iter()
                .map(|&(s, v)| {
                    let (r, _) = run_one(&c, s, v);
                    eprintln!(
                        "s={s} v0={v:.3}: m_1st {:.4} m_2nd {:.4} steps {} cpu {:.1} modes c/t/b {}/{}/{}",
                        r.m_1st, r.m_2nd, r.steps, r.cpu_s, r.broke_compression, r.broke_tension, r.broke_bending
                    );
                    (ImpactRow {
                        v0: v,
                        sample: s as u32,
                        m_1st: r.m_1st,
                        m_2nd: r.m_2nd,
                        n_fragments: r.n_fragments,
                        broken_beams: r.broken_beams,
                        steps: r.steps,
                    }, r)
                })
                .collect();
            let rows: Vec<ImpactRow> = both.iter().map(|x| x.0).collect();
            let scan: Vec<ScanRow> = both.into_iter().map(|x| x.1).collect();
            write_csv(Path::new(&a[6]), &rows).expect("write grid");
            write_csv(Path::new(&a[6].replace(".csv", "_modes.csv")), &scan).expect("write modes");
        }
        _ => panic!("{usage}"),
    }
}

/// First crossing of `loss ≥ level` in the scan of one orientation, interpolated in
/// `ln loss` against `ln v0` (geometric midpoint of the bracket when the lower loss is 0).
fn crossing(rows: &[&ScanRow], level: f64) -> Option<f64> {
    let k = rows.iter().position(|r| r.loss >= level)?;
    if k == 0 {
        return None;
    }
    let (a, b) = (rows[k - 1], rows[k]);
    if a.loss <= 0.0 {
        return Some((a.v0 * b.v0).sqrt());
    }
    let t = (level.ln() - a.loss.ln()) / (b.loss.ln() - a.loss.ln());
    Some((a.v0.ln() + t * (b.v0.ln() - a.v0.ln())).exp())
}

use attrition::analysis::phase_diagram::{
    fragmentation_velocity, mean_curve, mean_with_error, ratio_with_error,
};
use attrition::io::{read_csv, write_json};

fn analyse(dir: &Path) {
    let mut summaries = Vec::new();
    for (name, title) in attrition::figures::dem_va::SETS {
        let n = 2000usize;
        let on_p = dir.join(format!("onsets_{name}.csv"));
        let grid_p = dir.join(format!("grid_{name}.csv"));
        if !on_p.exists() || !grid_p.exists() {
            eprintln!(
                "skipping {name}: no {} or {}",
                on_p.display(),
                grid_p.display()
            );
            continue;
        }
        let on: Vec<OnsetRow> = read_csv(&on_p).unwrap();
        let scan: Vec<ScanRow> = read_csv(&dir.join(format!("scan_{name}.csv"))).unwrap();
        let mut grid: Vec<ImpactRow> = read_csv(&grid_p).unwrap();
        if name == "default" {
            grid.extend(
                read_csv::<ImpactRow>(Path::new("validation/dem/phases/phases.csv")).unwrap(),
            );
        }
        let v_f = fragmentation_velocity(&grid, 400, 1).unwrap();
        let c = mean_curve(&grid);
        let k = (0..c.v0.len())
            .max_by(|&i, &j| c.m_2nd[i].total_cmp(&c.m_2nd[j]))
            .unwrap();
        // ⟨1 − m_1st⟩ = 1 % on the mean curve (log-log interpolation).
        let mean_loss: Vec<f64> = c.m_1st.iter().map(|m| 1.0 - m).collect();
        let v_mean = (1..c.v0.len())
            .find(|&i| mean_loss[i] >= 0.01)
            .and_then(|i| {
                let (l1, l2) = (mean_loss[i - 1], mean_loss[i]);
                (l1 > 0.0).then(|| {
                    let t = (0.01f64.ln() - l1.ln()) / (l2.ln() - l1.ln());
                    (c.v0[i - 1].ln() + t * (c.v0[i].ln() - c.v0[i - 1].ln())).exp()
                })
            });
        let va: Vec<f64> = on.iter().map(|o| (o.va_lo * o.va_hi).sqrt()).collect();
        let vml: Vec<f64> = on.iter().map(|o| (o.vml_lo * o.vml_hi).sqrt()).collect();
        let mut l1pct = Vec::new();
        println!("\n### {title}\n");
        println!("s | tilt [°] | near 0.1d / 0.5d | v_a [m/s] | v_ml [m/s] | v(1 % loss) [m/s] | first break: ε, Θ [°], height [d], deg | impacts");
        println!("---|---|---|---|---|---|---|---");
        for (o, (&a, &m)) in on.iter().zip(va.iter().zip(&vml)) {
            let mut rows: Vec<&ScanRow> = scan.iter().filter(|r| r.sample == o.sample).collect();
            rows.sort_by(|x, y| x.v0.total_cmp(&y.v0));
            let v1 = crossing(&rows, 0.01);
            if let Some(v) = v1 {
                l1pct.push(v);
            }
            println!(
                "{} | {:.1} | {} / {} | {:.2} | {:.2} | {} | {:+.4}, {:.2}, {:.2}, {} | {}",
                o.sample,
                o.tilt_deg,
                o.near_0p1d,
                o.near_0p5d,
                a,
                m,
                v1.map(|v| format!("{v:.1}")).unwrap_or("—".into()),
                o.break_strain,
                o.break_theta_deg,
                o.break_height_d,
                o.break_degree,
                o.impacts
            );
        }
        println!("\nloss level L | orientations | <v(L)> [m/s] | <v(L)>/v_f");
        println!("---|---|---|---");
        for level in [0.5 / n as f64, 1e-3, 3e-3, 1e-2] {
            let vs: Vec<f64> = on
                .iter()
                .filter_map(|o| {
                    let mut rows: Vec<&ScanRow> =
                        scan.iter().filter(|r| r.sample == o.sample).collect();
                    rows.sort_by(|x, y| x.v0.total_cmp(&y.v0));
                    crossing(&rows, level)
                })
                .collect();
            if let Some(e) = mean_with_error(&vs) {
                let r = ratio_with_error(e, v_f);
                println!(
                    "{level:.1e} | {} | {:.1} ± {:.1} | {:.3} ± {:.3}",
                    vs.len(),
                    e.value,
                    e.err,
                    r.value,
                    r.err
                );
            }
        }
        let e_va = mean_with_error(&va).unwrap();
        let e_ml = mean_with_error(&vml).unwrap();
        let e_1 = mean_with_error(&l1pct);
        let s = SetSummary {
            set: name.into(),
            particles: n,
            orientations_onset: on.len(),
            v_a: e_va,
            v_a_mass_loss: e_ml,
            v_loss_1pct: e_1,
            v_loss_1pct_mean_curve: v_mean,
            v_f,
            v_f_orientations_at_peak: c.count[k],
            va_over_vf: ratio_with_error(e_va, v_f),
            va_mass_loss_over_vf: ratio_with_error(e_ml, v_f),
            v_loss_1pct_over_vf: e_1.map(|e| ratio_with_error(e, v_f)),
            paper_va_over_vf: attrition::paper::VA_OVER_VF,
        };
        println!("\n{s:#?}");
        println!("mean curve: v0, count, <m_1st>, <m_2nd>");
        for i in 0..c.v0.len() {
            println!(
                "{:.2} {} {:.4} {:.4}",
                c.v0[i], c.count[i], c.m_1st[i], c.m_2nd[i]
            );
        }
        summaries.push(s);
    }
    write_json(&dir.join("../va_summary.json"), &summaries).unwrap();
    let files = attrition::figures::dem_va::draw(dir, Path::new("figures/dem_va_onsets.png"))
        .unwrap_or_else(|e| panic!("{e}"));
    println!("wrote {files:?}");
}
