//! Atomic file writes: the content goes to a hidden temporary file in the target's directory,
//! is flushed and synced, then renamed over the target. A killed run leaves either the old
//! file or the new one, never half of one.

use super::OutputError;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The temporary path used for `path` (same directory, hidden, same extension).
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp{ext}", std::process::id()))
}

/// Creates the parent directory of `path` if needed.
pub fn ensure_parent(path: &Path) -> Result<(), OutputError> {
    if let Some(parent) = path.parent() {
        if !parent.as_os_str().is_empty() {
            fs::create_dir_all(parent).map_err(|source| match super::file_in_the_way(parent) {
                Some(file) => OutputError::NotADirectory {
                    path: path.to_path_buf(),
                    file,
                },
                None => OutputError::Io {
                    path: parent.to_path_buf(),
                    source,
                },
            })?;
        }
    }
    Ok(())
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    ensure_parent(path)?;
    let tmp = temp_path(path);
    let io_err = |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    };
    let result = (|| {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.map_err(io_err)
}

/// Renames a finished temporary file (made by `temp_path`) onto `path`.
pub fn commit_temp(tmp: &Path, path: &Path) -> Result<(), OutputError> {
    fs::rename(tmp, path).map_err(|source| {
        let _ = fs::remove_file(tmp);
        OutputError::Io {
            path: path.to_path_buf(),
            source,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("sub").join("x.csv");
        write_atomic(&p, b"a,b\n1,2\n").unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "a,b\n1,2\n");
        let n = fs::read_dir(p.parent().unwrap()).unwrap().count();
        assert_eq!(n, 1);
    }

    #[test]
    fn a_file_in_place_of_the_directory_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("f");
        fs::write(&f, b"x").unwrap();
        let e = write_atomic(&f.join("sub").join("x.csv"), b"1\n").unwrap_err();
        let t = e.to_string();
        assert!(
            t.ends_with(&format!("{} is a file, not a directory", f.display())),
            "{t}"
        );
        assert!(!t.contains("os error"), "{t}");
    }
}
