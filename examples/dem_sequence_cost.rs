//! Where the time of one impact of a sequence goes (validation/dem/sequences/RESULTS.md, speed):
//!
//! ```text
//! cargo run --release --example dem_sequence_cost -- SAMPLE V0 IMPACTS
//! ```
//!
//! Runs a sequence of `IMPACTS` impacts at `V0` (seed 1) on `SAMPLE` and, for every impact,
//! times apart: the set-up (the residue's world built at rest, rotated and lifted:
//! `impact_world`), the whole impact (`impact_outcome`, set-up included) and the residue cut
//! with its descriptors (`fragments_of`, `Sample::residue`, `describe`). Prints the totals and
//! each part's share. Ratios in one run; the absolute times depend on the load.

use attrition::dem::fragments::fragments_of;
use attrition::dem::impact::{impact_outcome, impact_world, uniform_rotation, ImpactParams};
use attrition::dem::params::DemParams;
use attrition::dem::residue::{describe, Reference};
use attrition::dem::sample::Sample;
use attrition::dem::specimen::Specimen;
use rand::SeedableRng;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 4 {
        eprintln!("usage: dem_sequence_cost SAMPLE V0 IMPACTS");
        std::process::exit(2);
    }
    let sample = Sample::read(std::path::Path::new(&args[1])).expect("a sample file");
    let v0: f64 = args[2].parse().expect("V0 in m/s");
    let impacts: u64 = args[3].parse().expect("a number of impacts");
    let dem = DemParams::default();
    let t = Instant::now();
    let spec = Specimen::new(&sample, &dem).expect("a valid sample");
    let t_spec = t.elapsed().as_secs_f64();
    let ip = ImpactParams {
        v0,
        ..ImpactParams::default()
    };
    let reference = Reference::of(&sample);
    let mut residue = sample.clone();
    let (mut setup, mut total, mut cut, mut steps, mut psteps) = (0.0, 0.0, 0.0, 0u64, 0u64);
    for k in 1..=impacts {
        let part = spec.part(&residue);
        let seed = attrition::sweep::task_seed(1, k);
        let t = Instant::now();
        let rot = uniform_rotation(&mut rand_chacha::ChaCha8Rng::seed_from_u64(seed));
        let _w = impact_world(&part, &ip, &rot).expect("a world");
        setup += t.elapsed().as_secs_f64();
        let t = Instant::now();
        let (r, w) = impact_outcome(&part, &ip, seed, |_| {}).expect("an impact");
        total += t.elapsed().as_secs_f64();
        steps += r.steps;
        psteps += r.particle_steps;
        let t = Instant::now();
        let next = if r.broken_beams > 0 {
            residue.residue(&fragments_of(&w).largest(), &w.bonds.broken)
        } else {
            residue.clone()
        };
        let _d = describe(&next, &reference);
        cut += t.elapsed().as_secs_f64();
        residue = next;
        if residue.len() <= 1 {
            break;
        }
    }
    let all = total + cut;
    println!(
        "{} particles, v0 = {v0} m/s, {impacts} impacts: critical step once {:.3} s; per impact: \
         {:.4} s in all, set-up {:.4} s ({:.1} %), stepping and checks {:.4} s ({:.1} %), \
         residue cut + descriptors {:.5} s ({:.2} %); {:.0} steps/impact, {:.3e} particle-steps/s \
         of stepping; final residue {} particles",
        sample.len(),
        t_spec,
        all / impacts as f64,
        setup / impacts as f64,
        100.0 * setup / all,
        (total - setup) / impacts as f64,
        100.0 * (total - setup) / all,
        cut / impacts as f64,
        100.0 * cut / all,
        steps as f64 / impacts as f64,
        psteps as f64 / (total - setup),
        residue.len()
    );
}
