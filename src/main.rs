//! The `attrition` command line. Thin: parse, run, map errors to an exit code.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    // A closed pipe (`attrition figures --list | head`) ends the program quietly, as it ends
    // every Unix tool, instead of a panic with a backtrace from `println!`.
    #[cfg(unix)]
    // SAFETY: restores the default action of one signal before any thread is started; no
    // handler of ours is replaced.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    match cli::run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", cli::error_chain(&e));
            ExitCode::from(2)
        }
    }
}
