//! Same input ⇒ identical bytes, whatever the thread count: a bonded block hits the wall (160 m/s) hard
//! enough to break beams and make contacts; final positions, velocities, orientations and the
//! broken flags are bit-identical on 1 and 2 threads. The block (2,016 particles, ~14,000
//! beams, ~5,000 candidate pairs) is larger than every parallel split size (1,024 items), so
//! each parallel loop really runs on both threads.

mod dem_common;

use attrition::dem::params::DemParams;
use dem_common::{falling_block, state_bits, with_threads};

fn run() -> (Vec<u64>, Vec<bool>, usize) {
    let w = falling_block(&DemParams::default());
    (
        state_bits(&w),
        w.bonds.broken.clone(),
        w.bonds.broken_count(),
    )
}

#[test]
fn same_input_gives_identical_bytes_on_one_and_two_threads() {
    let a = with_threads(1, run);
    let b = with_threads(2, run);
    assert!(a.2 > 0, "the impact should break beams");
    assert!(a.0 == b.0, "state differs between 1 and 2 threads");
    assert_eq!(a.1, b.1);
}
