//! Any series of serde rows → CSV, header from the field names. Every number is checked to be
//! finite before anything touches the disk.

use super::{write_atomic, OutputError};
use serde::{de::DeserializeOwned, Serialize};
use std::path::Path;

/// Writes `rows` as CSV to `path` (atomically). Fails without writing if any field is NaN or
/// infinite.
pub fn write_csv<T: Serialize>(path: &Path, rows: &[T]) -> Result<(), OutputError> {
    let ser = |message: String| OutputError::Serialize {
        path: path.to_path_buf(),
        message,
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| ser(e.to_string()))?;
    }
    let bytes = w.into_inner().map_err(|e| ser(e.to_string()))?;
    check_finite(path, &bytes)?;
    write_atomic(path, &bytes)
}

fn check_finite(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut r = csv::ReaderBuilder::new().from_reader(bytes);
    let header: Vec<String> = r
        .headers()
        .map(|h| h.iter().map(str::to_owned).collect())
        .unwrap_or_default();
    for (row, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| OutputError::Serialize {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        for (k, field) in rec.iter().enumerate() {
            let lower = field.to_ascii_lowercase();
            if lower == "nan" || lower.ends_with("inf") || lower.ends_with("infinity") {
                return Err(OutputError::NonFinite {
                    path: path.to_path_buf(),
                    row,
                    column: header.get(k).cloned().unwrap_or_else(|| k.to_string()),
                    value: field.to_string(),
                });
            }
        }
    }
    Ok(())
}

/// Reads a CSV written by [`write_csv`] back into rows (used by plot commands, which draw from
/// CSV alone). A missing file is [`OutputError::Missing`] (which names the command that writes
/// it), a bad row [`OutputError::Read`] with its line.
pub fn read_csv<T: DeserializeOwned>(path: &Path) -> Result<Vec<T>, OutputError> {
    let file = std::fs::File::open(path).map_err(|e| super::read_error(path, &e))?;
    let mut r = csv::Reader::from_reader(std::io::BufReader::new(file));
    r.deserialize()
        .map(|x| {
            x.map_err(|e| OutputError::Read {
                path: path.to_path_buf(),
                message: e.to_string(),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Serialize, Deserialize, PartialEq, Debug)]
    struct Row {
        t: f64,
        mu: f64,
    }

    #[test]
    fn round_trip_and_nan_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.csv");
        let rows = vec![Row { t: 0.0, mu: 0.0 }, Row { t: 1.5, mu: 0.25 }];
        write_csv(&p, &rows).unwrap();
        assert_eq!(
            std::fs::read_to_string(&p).unwrap().lines().next(),
            Some("t,mu")
        );
        let back: Vec<Row> = read_csv(&p).unwrap();
        assert_eq!(back, rows);

        let q = dir.path().join("bad.csv");
        let bad = vec![Row {
            t: 0.0,
            mu: f64::NAN,
        }];
        let e = write_csv(&q, &bad).unwrap_err();
        assert!(e.to_string().contains("'mu'"), "{e}");
        assert!(!q.exists());
        let inf = vec![Row {
            t: f64::NEG_INFINITY,
            mu: 0.0,
        }];
        assert!(write_csv(&q, &inf).is_err());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_missing_csv_is_named_missing() {
        let dir = tempfile::tempdir().unwrap();
        let e = read_csv::<Row>(&dir.path().join("phases.csv")).unwrap_err();
        assert!(matches!(e, OutputError::Missing { .. }), "{e}");
        let t = e.to_string();
        assert!(
            t.contains("no such file") && t.contains("dem phases"),
            "{t}"
        );
        assert!(!t.contains("serialise"), "{t}");
    }
}
