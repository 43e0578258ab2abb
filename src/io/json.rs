//! Summary JSON and resolved-parameter TOML, atomically, refusing non-finite numbers.

use super::{read_text, write_atomic, OutputError};
use serde::{de::DeserializeOwned, Serialize};
use std::path::Path;

/// Reads a JSON file that attrition wrote (a `serde_json::Value` where versions of a summary
/// differ in their keys); a missing file names the command that writes it.
pub fn read_json<T: DeserializeOwned>(path: &Path) -> Result<T, OutputError> {
    serde_json::from_str(&read_text(path)?).map_err(|e| OutputError::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Writes `value` as pretty JSON. Absent values must be `Option::None` (written as `null`);
/// a NaN or infinite float is refused, naming its key, and nothing is written.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), OutputError> {
    // serde_json silently turns NaN into null, so look for non-finite floats first, through
    // a lossless TOML value tree.
    if let Ok(tree) = toml::Value::try_from(value) {
        if let Some(key) = first_non_finite(&tree, "") {
            return Err(OutputError::NonFinite {
                path: path.to_path_buf(),
                row: 0,
                column: key,
                value: "NaN or infinite".into(),
            });
        }
    }
    let mut s = serde_json::to_string_pretty(value).map_err(|e| OutputError::Serialize {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    s.push('\n');
    write_atomic(path, s.as_bytes())
}

/// Writes `value` as TOML (the resolved parameters of a run).
pub fn write_toml<T: Serialize>(path: &Path, value: &T) -> Result<(), OutputError> {
    let s = toml::to_string_pretty(value).map_err(|e| OutputError::Serialize {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    write_atomic(path, s.as_bytes())
}

fn first_non_finite(v: &toml::Value, key: &str) -> Option<String> {
    match v {
        toml::Value::Float(f) if !f.is_finite() => Some(key.to_string()),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| first_non_finite(x, &format!("{key}[{i}]"))),
        toml::Value::Table(t) => t.iter().find_map(|(k, x)| {
            let path = if key.is_empty() {
                k.clone()
            } else {
                format!("{key}.{k}")
            };
            first_non_finite(x, &path)
        }),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Inner {
        rate: f64,
        maybe: Option<f64>,
    }
    #[derive(Serialize)]
    struct Summary {
        scheme: String,
        inner: Inner,
        list: Vec<f64>,
    }

    #[test]
    fn nan_is_refused_with_its_key() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.json");
        let good = Summary {
            scheme: "bgn".into(),
            inner: Inner {
                rate: -2.5,
                maybe: None,
            },
            list: vec![1.0],
        };
        write_json(&p, &good).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.contains("\"maybe\": null"));
        let bad = Summary {
            scheme: "bgn".into(),
            inner: Inner {
                rate: -2.5,
                maybe: Some(f64::NAN),
            },
            list: vec![1.0],
        };
        let e = write_json(&p, &bad).unwrap_err();
        assert!(e.to_string().contains("inner.maybe"), "{e}");
        // The good file is still there, untouched.
        assert_eq!(std::fs::read_to_string(&p).unwrap(), text);
    }
}
