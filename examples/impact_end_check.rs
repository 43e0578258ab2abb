//! Does `end = "partition"` end a fragmenting impact before its fragments are final?
//! (issue 32 items 1–2; validation/dem/sequences/n12000_paper/RESULTS.md.)
//!
//! ```text
//! cargo run --release --example impact_end_check -- SAMPLE V0 MASTER_SEED S1,S2,… [PARAMS.toml]
//! ```
//!
//! For each orientation `s` of a `dem phases` study with master seed `MASTER_SEED` (the seed
//! `orientation_seed(MASTER_SEED, s)`), runs the impact at `V0` with the rebound rule and with the
//! partition rule on the same parameters (the same trajectory up to the partition's end) and
//! prints one CSV row each: m_1st, m_2nd, fragments, broken beams, steps, the last break, the
//! stop and the wall time.

use attrition::dem::impact::phase_sweep::orientation_seed;
use attrition::dem::impact::specimen::Specimen;
use attrition::dem::impact::{impact_specimen, ImpactEnd, ImpactParams};
use attrition::dem::params::DemParams;
use attrition::dem::solid::sample::Sample;
use std::time::Instant;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 5 {
        eprintln!("usage: impact_end_check SAMPLE V0 MASTER_SEED S1,S2,… [PARAMS.toml]");
        std::process::exit(2);
    }
    let sample = Sample::read(std::path::Path::new(&a[1])).expect("a sample file");
    let v0: f64 = a[2].parse().expect("V0 in m/s");
    let master: u64 = a[3].parse().expect("a seed");
    let list: Vec<usize> = a[4]
        .split(',')
        .map(|s| s.parse().expect("an index"))
        .collect();
    let dem = match a.get(5) {
        Some(p) => DemParams::from_toml_str(&std::fs::read_to_string(p).expect("params"))
            .expect("valid params"),
        None => DemParams::default(),
    };
    let spec = Specimen::new(&sample, &dem).expect("a valid sample");
    println!("v0,s,end,m_1st,m_2nd,n_fragments,broken,steps,last_break,stop,wall_s");
    for s in list {
        for end in [ImpactEnd::Partition, ImpactEnd::Rebound] {
            let ip = ImpactParams {
                v0,
                end,
                ..ImpactParams::default()
            };
            let t = Instant::now();
            let r = impact_specimen(&spec, &ip, orientation_seed(master, s)).expect("an impact");
            println!(
                "{v0},{s},{end:?},{:.6},{:.6},{},{},{},{},{:?},{:.1}",
                r.m_1st,
                r.m_2nd,
                r.n_fragments,
                r.broken_beams,
                r.steps,
                r.last_break_step,
                r.stop,
                t.elapsed().as_secs_f64()
            );
        }
    }
}
