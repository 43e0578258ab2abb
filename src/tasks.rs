//! What a task of a sweep is before anything runs: its seed ([`task_seed`]), the speed grid
//! ([`log_speeds`]), the key a speed gives its task file ([`speed_key`]) and the limits on
//! their number ([`check_task_count`], [`check_distinct_speeds`]). Pure functions, a leaf: the
//! models draw their orientations' seeds from here; the runner that writes the task files,
//! shards and resumes them is [`crate::sweep`], above the models.

use crate::error::InputError;

/// Largest number of tasks of one sweep or phase diagram: every task is a file in `tasks/` and
/// an entry of the lists that run, resume, merge and report them. Counts each allowed on their
/// own (10,000 speeds × 100,000 sequences) made a billion and aborted on allocation, leaving the
/// lock behind (issue 34 defect 3).
pub const MAX_TASKS: usize = 1_000_000;

/// Refuses `count × per` tasks (`what`, e.g. "sequences") above [`MAX_TASKS`], naming the
/// `flags` and the numbers; before anything is written or locked.
pub fn check_task_count(
    flags: &str,
    count: usize,
    per: usize,
    what: &str,
) -> Result<(), InputError> {
    let total = count.saturating_mul(per);
    if total > MAX_TASKS {
        return Err(InputError::new(
            flags,
            format!("{count} x {per} = {total} {what}"),
            format!(
                "a study runs at most {MAX_TASKS} {what} (each is a task file); use fewer, or \
                 split the study into several --out directories"
            ),
        ));
    }
    Ok(())
}

/// The task-file name of a speed (`v0_<this>_sNNN.json`): 7 significant digits.
pub fn speed_key(v0: f64) -> String {
    format!("{v0:.6e}")
}

/// The task key of orientation or sequence `s` at speed `v0` (`v0_<speed_key>_sNNN`), the one
/// key of a `dem phases` grid impact and of a `dem sweep` sequence.
pub fn speed_task_key(v0: f64, s: usize) -> String {
    format!("v0_{}_s{s:03}", speed_key(v0))
}

/// `n ≥ 2` log-spaced speeds from `lo` to `hi`, ascending: `lo · (hi/lo)^(k/(n−1))`, the last
/// one `hi` exactly (the one grid of `dem phases` and `dem sweep`). `n = 1` gives `[lo]`.
pub fn log_speeds(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let r = hi / lo;
    (0..n)
        .map(|k| {
            if k + 1 == n && n > 1 {
                hi
            } else if k == 0 {
                lo
            } else {
                lo * r.powf(k as f64 / (n - 1) as f64)
            }
        })
        .collect()
}

/// Refuses speeds that share a task-file name ([`speed_key`]: equal to 7 significant digits),
/// which would make two speeds' tasks one file (one speed's results lost, the other's written
/// twice); the error names `field` and the two speeds.
pub fn check_distinct_speeds(field: &str, speeds: &[f64]) -> Result<(), InputError> {
    let mut keyed: Vec<(String, f64)> = speeds.iter().map(|&v| (speed_key(v), v)).collect();
    keyed.sort_by(|a, b| a.0.cmp(&b.0));
    if let Some(w) = keyed.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(InputError::new(
            field,
            format!("{} and {}", w[0].1, w[1].1),
            "speeds must differ in their first 7 significant digits (the task files are named \
             by them); give distinct speeds or a wider range",
        ));
    }
    Ok(())
}

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective mix of 64 bits.
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of task `index` of a sweep with master seed `master`.
pub fn task_seed(master: u64, index: u64) -> u64 {
    splitmix64(splitmix64(master) ^ index.wrapping_mul(0xD6E8_FEB8_6659_FD93))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed studies' task files are named by this key: it must not change.
    #[test]
    fn the_speed_task_key_is_the_committed_file_stem() {
        assert_eq!(
            speed_task_key(22.43635875231176, 1),
            "v0_2.243636e1_s001",
            "validation/dem/sequences/n12000_offset_healed/run/tasks"
        );
        assert_eq!(speed_task_key(150.0, 23), "v0_1.500000e2_s023");
        assert_eq!(speed_task_key(119.0551, 0), "v0_1.190551e2_s000");
    }
}
