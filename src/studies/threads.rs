//! The rule of every `--threads`: how many worker threads a study may ask for
//! ([`max_threads`]) and the one global pool they run on ([`configure_threads`]). Results never
//! depend on the count.

use crate::error::InputError;
use thiserror::Error;

/// Why the worker threads could not be configured.
#[derive(Debug, Error)]
pub enum ThreadsError {
    /// A count above [`max_threads`], or another count than the pool already runs.
    #[error(transparent)]
    Input(#[from] InputError),
    /// rayon refused to build the pool.
    #[error("cannot configure the thread pool (--threads)")]
    Pool(#[from] rayon::ThreadPoolBuildError),
}

/// How many worker threads `--threads` may ask for: 4 × the cores available to this process
/// (`std::thread::available_parallelism`, which follows CPU affinity and cgroup quotas), at
/// least 4. More threads than cores never makes a run faster (results never depend on the
/// count), and an unbounded count (`--threads 100000`) stalls the whole machine.
pub fn max_threads() -> usize {
    4 * available_cores()
}

fn available_cores() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

/// Checks a thread count against [`max_threads`]; `what` names where it came from
/// (`--threads` or `RAYON_NUM_THREADS`).
pub fn check_threads(what: &str, threads: usize) -> Result<(), InputError> {
    let max = max_threads();
    if threads > max {
        return Err(InputError::new(
            what,
            threads,
            format!(
                "must be at most {max} (4 x the {} cores available; 0 = one thread per core): \
                 more threads than cores only slow the run down and load the machine",
                available_cores()
            ),
        ));
    }
    Ok(())
}

/// Sets the number of worker threads (0 = one per core, or `RAYON_NUM_THREADS`). Results never
/// depend on it. Refuses more than [`max_threads`], from the flag or from `RAYON_NUM_THREADS`.
pub fn configure_threads(threads: usize) -> Result<(), ThreadsError> {
    check_threads("--threads", threads)?;
    if threads == 0 {
        if let Some(n) = std::env::var("RAYON_NUM_THREADS")
            .ok()
            .and_then(|v| v.trim().parse::<usize>().ok())
        {
            check_threads("RAYON_NUM_THREADS", n)?;
        }
    }
    if threads > 0 {
        // The global pool can be built once per process; `attrition run` calls several
        // commands with the same --threads, so a second call with the same count is a no-op.
        static CONFIGURED: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
        if let Some(&n) = CONFIGURED.get() {
            if n != threads {
                return Err(InputError::new(
                    "--threads",
                    threads,
                    format!("the thread pool of this process already runs {n} threads"),
                )
                .into());
            }
            return Ok(());
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build_global()?;
        let _ = CONFIGURED.set(threads);
    }
    Ok(())
}
