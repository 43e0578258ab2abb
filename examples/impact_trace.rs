//! Where the steps of an abrasion-phase impact go (validation/perf/RESULTS.md §7, issue 32
//! item 1): the timeline of every impact of a sequence, step by step.
//!
//! ```text
//! cargo run --release --example impact_trace -- SAMPLE V0 SEED IMPACTS [PARAMS.toml] > trace.csv
//! ```
//!
//! Runs the sequence of `SAMPLE` at `V0` with the sequence seed `SEED` (impact `k` drawn from
//! `task_seed(SEED, k)`, as `dem sweep` does: a task file's `seed`) on the default model (or
//! `PARAMS.toml`'s `[dem]` tables), with today's stop rule, and prints one CSV row per impact:
//! the first step with a wall contact, the last one, the step of the largest load ratio, the
//! last beam break, the last step whose largest load ratio of an intact beam was at or above
//! 0.3, 0.5 and 0.7, the steps at the end, and the wall time.

use attrition::dem::dynamics::world::DemWorld;
use attrition::dem::impact::fragments::fragments_of;
use attrition::dem::impact::specimen::Specimen;
use attrition::dem::impact::{impact_outcome, ImpactParams};
use attrition::dem::params::{DemParams, ResidueBeams};
use attrition::dem::solid::sample::Sample;
use std::time::Instant;

#[derive(Default, Clone, Copy)]
struct Line {
    first_wall: Option<u64>,
    last_wall: u64,
    peak_step: u64,
    peak: f64,
    last_break: u64,
    last_above: [u64; 3],
    broken: usize,
}

/// A candidate end rule "partition final" (the library's `end = "partition"` with other
/// settings): the whole body's momentum has turned (`p_z > 0`), no beam broke and every intact
/// beam stayed below `ratio` for `quiet` steps, and at every check (every 10 steps) no particle
/// of a fragment of at least 10 particles moved toward the wall faster than `approach · v0`.
#[derive(Clone, Copy)]
struct Candidate {
    ratio: f64,
    quiet: u64,
    approach: f64,
    since: Option<u64>,
    /// The step it fired, the broken beams and m_1st, m_2nd then.
    fired: Option<(u64, usize, f64, f64)>,
}

const RATIO: f64 = 0.7;
const QUIETS: [u64; 2] = [30, 100];
const APPROACHES: [f64; 4] = [0.05, 0.2, 0.5, 1e9];

const LEVELS: [f64; 3] = [0.3, 0.5, 0.7];

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 5 {
        eprintln!("usage: impact_trace SAMPLE V0 SEED IMPACTS [PARAMS.toml]");
        std::process::exit(2);
    }
    let sample = Sample::read(std::path::Path::new(&args[1])).expect("a sample file");
    let v0: f64 = args[2].parse().expect("V0 in m/s");
    let seed: u64 = args[3].parse().expect("a seed");
    let impacts: u64 = args[4].parse().expect("a number of impacts");
    let dem = match args.get(5) {
        Some(p) => DemParams::from_toml_str(&std::fs::read_to_string(p).expect("params"))
            .expect("valid params"),
        None => DemParams::default(),
    };
    let spec = Specimen::new(&sample, &dem).expect("a valid sample");
    // Without retirement, so that the world the observer sees is the whole body and the
    // candidates' fragments at their firing step compare with the end's.
    let ip = ImpactParams {
        v0,
        retire: false,
        ..ImpactParams::default()
    };
    println!(
        "impact,particles,steps,first_wall,last_wall,peak_step,peak_ratio,last_break,\
         last_above_0.3,last_above_0.5,last_above_0.7,broken,n_fragments,m_1st,wall_s{}",
        APPROACHES
            .iter()
            .flat_map(|a| QUIETS
                .iter()
                .map(move |q| format!(",fire_{a}_{q},late_breaks_{a}_{q},dm1_{a}_{q},dm2_{a}_{q}")))
            .collect::<String>()
    );
    let mut residue = sample.clone();
    for k in 1..=impacts {
        let part = spec.part(&residue);
        let mut line = Line::default();
        let mut cands: Vec<Candidate> = APPROACHES
            .iter()
            .flat_map(|&approach| {
                QUIETS.iter().map(move |&quiet| Candidate {
                    ratio: RATIO,
                    quiet,
                    approach,
                    since: None,
                    fired: None,
                })
            })
            .collect();
        let mut frag = fragments_of(&spec.part(&residue).impact_world(v0).expect("a world"));
        let mut frag_broken = 0usize;
        let observe = |w: &DemWorld| {
            let s = w.step;
            let b_now = w.bonds.broken_count();
            let broke = b_now > line.broken && s > 0;
            if s % 10 == 0 && b_now != frag_broken {
                frag = fragments_of(w);
                frag_broken = b_now;
            }
            let check = s % 10 == 0 && frag.label.len() == w.particles.len();
            let (mut pz, mut fastest) = (0.0, 0.0f64);
            if check {
                let mut size = vec![0usize; frag.count()];
                for &l in &frag.label {
                    size[l as usize] += 1;
                }
                let p = &w.particles;
                for i in 0..p.len() {
                    pz += p.mass[i] * p.velocity[i].z;
                    if size[frag.label[i] as usize] >= 10 {
                        fastest = fastest.max(-p.velocity[i].z);
                    }
                }
            }
            for c in cands.iter_mut().filter(|c| c.fired.is_none()) {
                if broke || w.max_load_ratio() >= c.ratio {
                    c.since = None;
                }
                if check {
                    if pz > 0.0 && fastest < c.approach * v0 && w.max_load_ratio() < c.ratio {
                        let since = *c.since.get_or_insert(s);
                        if s - since >= c.quiet {
                            let f = fragments_of(w);
                            c.fired = Some((s, b_now, f.m_1st(), f.m_2nd()));
                        }
                    } else {
                        c.since = None;
                    }
                }
            }
            if w.wall_contacts() > 0 {
                line.first_wall.get_or_insert(s);
                line.last_wall = s;
            }
            let r = w.max_load_ratio();
            if r > line.peak {
                line.peak = r;
                line.peak_step = s;
            }
            for (j, &l) in LEVELS.iter().enumerate() {
                if r >= l {
                    line.last_above[j] = s;
                }
            }
            // A retirement makes a smaller world with fewer broken beams: a break is a rise.
            let b = w.bonds.broken_count();
            if b > line.broken && s > 0 {
                line.last_break = s;
            }
            line.broken = b;
        };
        let t = Instant::now();
        let (r, w) = impact_outcome(&part, &ip, attrition::sweep::task_seed(seed, k), observe)
            .expect("an impact");
        let wall = t.elapsed().as_secs_f64();
        let total_broken = w.bonds.broken_count();
        let extra: String = cands
            .iter()
            .map(|c| match c.fired {
                Some((s, b, m, m2)) => format!(
                    ",{s},{},{:.3e},{:.3e}",
                    total_broken - b,
                    m - r.m_1st,
                    m2 - r.m_2nd
                ),
                None => format!(",{},0,0,0", r.steps),
            })
            .collect();
        println!(
            "{k},{},{},{},{},{},{:.4},{},{},{},{},{},{},{:.6},{:.3}{extra}",
            residue.len(),
            r.steps,
            line.first_wall.unwrap_or(0),
            line.last_wall,
            line.peak_step,
            line.peak,
            line.last_break,
            line.last_above[0],
            line.last_above[1],
            line.last_above[2],
            r.broken_beams,
            r.n_fragments,
            r.m_1st,
            wall
        );
        if r.broken_beams > 0 {
            let keep = fragments_of(&w).largest();
            residue = match dem.sequence.residue {
                ResidueBeams::Damaged => residue.residue(&keep, &w.bonds.broken),
                ResidueBeams::Healed => residue.residue(&keep, &vec![false; w.bonds.broken.len()]),
            };
        }
        if residue.len() <= 1 {
            break;
        }
    }
}
