//! Output: CSV, JSON, TOML and PNG, always written atomically (temporary file in the same
//! directory, then rename), and never with a NaN or infinity in it.
//!
//! Models never call this module; the CLI hands it their series. [`OutLock`] keeps two runs
//! from writing one output directory at once.

pub mod atomic;
pub mod csv_out;
pub mod json;
pub mod lock;
pub mod plot;
pub mod vtk;

pub use atomic::write_atomic;
pub use csv_out::{read_csv, write_csv};
pub use json::{read_json, write_json, write_toml};
pub use lock::OutLock;

use std::path::{Path, PathBuf};
use thiserror::Error;

/// What can go wrong while writing an output file (or reading one back).
#[derive(Debug, Error)]
pub enum OutputError {
    /// The file system refused.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A value to be written is NaN or infinite; nothing was written.
    #[error("refusing to write {path}: column '{column}' of row {row} is {value} (every value must be finite)")]
    NonFinite {
        /// The file.
        path: PathBuf,
        /// Zero-based data row.
        row: usize,
        /// Column name.
        column: String,
        /// The value as text.
        value: String,
    },
    /// Serialisation failed.
    #[error("cannot serialise {path}: {message}")]
    Serialize {
        /// The file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
    /// Plotting failed.
    #[error("cannot draw {path}: {message}")]
    Plot {
        /// The file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
    /// A file cannot be written because a directory on its path is a file.
    #[error("cannot write {path}: {file} is a file, not a directory")]
    NotADirectory {
        /// The file to write.
        path: PathBuf,
        /// The file that stands where a directory is needed.
        file: PathBuf,
    },
    /// The output directory given by `flag` is (or lies under) a file.
    #[error("{}", out_is_file(flag, dir, file))]
    OutIsFile {
        /// The flag, e.g. `--out`.
        flag: String,
        /// The directory asked for.
        dir: PathBuf,
        /// The file that stands where a directory is needed (`dir` itself or an ancestor).
        file: PathBuf,
    },
    /// Another run holds the lock of the output directory ([`OutLock`]).
    #[error(
        "{flag} {dir} is in use by another attrition run ({holder}); wait for it to end or use \
         another {flag}{hint}"
    )]
    Locked {
        /// The flag, e.g. `--out`.
        flag: String,
        /// The directory.
        dir: PathBuf,
        /// Who holds it: pid, host, age and command.
        holder: String,
        /// What to do if that run is gone (empty, or "; …").
        hint: String,
    },
    /// A file to read does not exist.
    #[error("cannot read {path}: no such file{}", made_by(path))]
    Missing {
        /// The file.
        path: PathBuf,
    },
    /// A file to read exists but cannot be read or parsed.
    #[error("cannot read {path}: {message}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause, with the line if known.
        message: String,
    },
}

fn out_is_file(flag: &str, dir: &Path, file: &Path) -> String {
    if dir == file {
        format!("{flag} {} is a file, not a directory", dir.display())
    } else {
        format!(
            "{flag} {}: {} is a file, not a directory",
            dir.display(),
            file.display()
        )
    }
}

/// The command that writes an output file of this name (`(command, directory flag, note)`),
/// so that a reader can say how to make a missing one.
fn producer(name: &str) -> Option<(&'static str, &'static str, &'static str)> {
    const PHASES: &str = " once its sweep is complete";
    Some(match name {
        "csf.csv" | "csf_summary.json" => ("attrition csf", "--out", ""),
        "gcf.csv" | "gcf_summary.json" => ("attrition gcf", "--out", ""),
        "sample.json" | "sample_summary.json" => ("attrition dem pack", "--out", ""),
        "sample_profile.csv" | "sample_beams.csv" => {
            ("attrition dem check --sample FILE", "--figures", "")
        }
        "compress.csv" | "compress_summary.json" => ("attrition dem compress", "--out", ""),
        "impact.json" => ("attrition dem impact", "--out", ""),
        "phases.csv" | "phases_summary.json" | "fragment_histogram.csv" | "fragments.csv" => {
            ("attrition dem phases", "--out", PHASES)
        }
        "phases_pooled.json" => ("attrition dem pool", "--out", ""),
        _ => return None,
    })
}

/// "; it is written by `attrition … --out DIR`" for a file attrition writes, else "".
fn made_by(path: &Path) -> String {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    match producer(name) {
        Some((cmd, flag, note)) => {
            let dir = match path.parent() {
                Some(d) if !d.as_os_str().is_empty() => d.display().to_string(),
                _ => ".".into(),
            };
            format!("; it is written by `{cmd} {flag} {dir}`{note}")
        }
        None => String::new(),
    }
}

/// The error for a failed read of `path`: [`OutputError::Missing`] if it does not exist,
/// else [`OutputError::Read`] with the cause.
pub fn read_error(path: &Path, e: &std::io::Error) -> OutputError {
    if e.kind() == std::io::ErrorKind::NotFound {
        OutputError::Missing {
            path: path.to_path_buf(),
        }
    } else {
        OutputError::Read {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    }
}

/// Reads a whole text file that attrition wrote; a missing file is
/// [`OutputError::Missing`], which says which command writes it.
pub fn read_text(path: &Path) -> Result<String, OutputError> {
    std::fs::read_to_string(path).map_err(|e| read_error(path, &e))
}

/// The first existing ancestor of `dir` (or `dir` itself) that is not a directory.
pub(crate) fn file_in_the_way(dir: &Path) -> Option<PathBuf> {
    dir.ancestors()
        .filter(|a| !a.as_os_str().is_empty())
        .find(|a| a.exists() && !a.is_dir())
        .map(Path::to_path_buf)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_output_file_names_its_command() {
        let e = OutputError::Missing {
            path: PathBuf::from("runs/a/phases.csv"),
        };
        let t = e.to_string();
        assert!(t.contains("no such file"), "{t}");
        assert!(t.contains("`attrition dem phases --out runs/a`"), "{t}");
        let e = OutputError::Missing {
            path: PathBuf::from("notes.txt"),
        };
        assert_eq!(e.to_string(), "cannot read notes.txt: no such file");
    }

    #[test]
    fn a_file_in_the_way_is_found() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("f");
        std::fs::write(&f, b"").unwrap();
        assert_eq!(file_in_the_way(&f.join("a/b")), Some(f.clone()));
        assert_eq!(file_in_the_way(&f), Some(f));
        assert_eq!(file_in_the_way(&dir.path().join("x/y")), None);
    }
}
