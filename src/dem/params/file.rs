//! A run's parameters from a preset and a TOML parameter file ([`DemParams::resolve`]): the
//! file overrides exactly the fields it names, and a refused file's error names the field,
//! its value and what it allows.

use super::{CompressedBending, DemParams, Preset};
use crate::error::InputError;
use serde::Deserialize;

fn file_error(message: &str) -> InputError {
    InputError::new(
        "parameter file",
        message.replace('\n', " "),
        "a TOML table with the fields of DemParams (preset, material, beam, contact, wall, time)",
    )
}

/// The dotted path of the first key of `t` whose value is the string `value`.
fn find_string(t: &toml::Table, value: &str, prefix: &str) -> Option<String> {
    t.iter().find_map(|(k, v)| match v {
        toml::Value::String(s) if s == value => Some(format!("{prefix}{k}")),
        toml::Value::Table(sub) => find_string(sub, value, &format!("{prefix}{k}.")),
        _ => None,
    })
}

/// The first key of `over` whose value has another TOML type than the same key of `base`
/// (an integer where a float is expected is fine), as a dotted path with the bad value.
fn find_type_mismatch(
    base: &toml::Table,
    over: &toml::Table,
    prefix: &str,
) -> Option<(String, String)> {
    over.iter().find_map(|(k, v)| {
        let b = base.get(k)?;
        match (b, v) {
            (toml::Value::Table(bt), toml::Value::Table(ot)) => {
                find_type_mismatch(bt, ot, &format!("{prefix}{k}."))
            }
            (toml::Value::Float(_), toml::Value::Integer(_)) => None,
            (b, v) if b.type_str() != v.type_str() => Some((format!("{prefix}{k}"), v.to_string())),
            _ => None,
        }
    })
}

/// The names an enum field `field` (dotted) of the merged `table` allows, as serde lists them
/// for an unknown name (`expected one of `a`, `b`, `c``, `expected `a` or `b``): found by
/// trying one.
fn allowed_names(table: &toml::Table, field: &str) -> Option<String> {
    let mut t = table.clone();
    let mut cur = &mut t;
    let parts: Vec<&str> = field.split('.').collect();
    for k in &parts[..parts.len() - 1] {
        cur = cur.get_mut(*k)?.as_table_mut()?;
    }
    cur.insert(
        parts[parts.len() - 1].to_string(),
        toml::Value::String("\u{1}".into()),
    );
    let e = DemParams::deserialize(t).err()?;
    let m = e.message().to_string();
    // Only a field that takes a name refuses the probe as an unknown variant (a number field
    // says "invalid type: string, expected f64": not a list of names).
    if !m.starts_with("unknown variant") {
        return None;
    }
    let i = m.find("expected")?;
    Some(m[i..].replace('\n', " "))
}

/// Overwrites in `base` every key that `over` names, descending into tables.
fn merge(base: &mut toml::Table, over: toml::Table) {
    for (k, v) in over {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

impl DemParams {
    /// The parameters of the preset called `name` (`paper`, `table1-beams`); an unknown name
    /// is an error naming `preset`, the value and the allowed names.
    pub fn preset(name: &str) -> Result<Self, InputError> {
        Ok(Preset::from_name("preset", name)?.params())
    }

    /// Parses a TOML parameter file (unknown keys are refused) over the preset it names
    /// (`preset = "…"`, default `paper`) and validates it. Same as
    /// [`resolve`](Self::resolve)`(None, Some(text))`.
    pub fn from_toml_str(text: &str) -> Result<Self, InputError> {
        Self::resolve(None, Some(text))
    }

    /// The run's parameters from a preset and a parameter file, both optional:
    /// the starting values are those of the preset (`preset`, else the file's
    /// `preset = "…"`, else `paper`); the file then overrides exactly the fields it names
    /// (any depth: `[beam] modulus = 7e9` changes only `beam.modulus`). Naming two different
    /// presets (argument and file) is refused. The result records the preset and is
    /// validated.
    pub fn resolve(preset: Option<Preset>, text: Option<&str>) -> Result<Self, InputError> {
        let Some(text) = text else {
            let p = preset.unwrap_or_default().params();
            p.validate()?;
            return Ok(p);
        };
        let mut over: toml::Table = toml::from_str(text).map_err(|e| file_error(e.message()))?;
        let in_file = match over.remove("preset") {
            None => None,
            Some(toml::Value::String(s)) => Some(Preset::from_name("preset", &s)?),
            Some(v) => {
                return Err(InputError::new(
                    "preset",
                    v.to_string(),
                    "must be a string naming a preset: paper, table1-beams",
                ))
            }
        };
        let base = match (preset, in_file) {
            (Some(a), Some(b)) if a != b => {
                return Err(InputError::new(
                    "preset",
                    format!("{a} (--preset) and {b} (parameter file)"),
                    "name one preset, or the same in both places",
                ))
            }
            (a, b) => a.or(b).unwrap_or_default(),
        };
        let mut table =
            toml::Table::try_from(base.params()).map_err(|e| file_error(&e.to_string()))?;
        let named = over.clone();
        let base_table = table.clone();
        merge(&mut table, over);
        let p: Self = table.clone().try_into().map_err(|e| {
            let m = e.message();
            if m.starts_with("invalid type") {
                if let Some((field, value)) = find_type_mismatch(&base_table, &named, "") {
                    // A number or bool where a name belongs: the names allowed, as a misspelt
                    // name gets them (serde says only "invalid type: unit variant").
                    if let Some(names) = allowed_names(&table, &field) {
                        return InputError::new(field, value, format!("must be a name: {names}"));
                    }
                    return InputError::new(
                        field,
                        value,
                        format!("{} in the parameter file", m.replace('\n', " ")),
                    );
                }
            }
            // serde names the bad value of an enum but not its field: find it in the file.
            let bad = m
                .strip_prefix("unknown variant `")
                .and_then(|r| r.split('`').next());
            match bad.and_then(|b| find_string(&named, b, "")) {
                Some(field) => {
                    InputError::new(field, bad.unwrap_or_default(), m.replace('\n', " "))
                }
                None => file_error(m),
            }
        })?;
        let mut p = p;
        let names_rule = named
            .get("beam")
            .and_then(|b| b.as_table())
            .is_some_and(|b| b.contains_key("compressed_bending"));
        if p.beam.compression_breaks && !names_rule {
            // The literal signed rule breaks a compressed beam by its axial term already;
            // it goes with the old bending rule (the only one it allows), so files written for
            // it before `offset` became the default keep their meaning.
            p.beam.compressed_bending = CompressedBending::Breaks;
        }
        p.validate()?;
        Ok(p)
    }
}
