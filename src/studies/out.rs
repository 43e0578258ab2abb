//! The output directories of studies: the file that marks each command's ([`STUDY_MARKERS`]),
//! the refusal to write one study over another's ([`refuse_other_study`]) and to resume with
//! other parameters ([`check_resume`]).

use super::error::{Because, Result, StudyError};
use crate::error::InputError;
use std::path::Path;

/// The file that marks the output directory of each study-writing command (its main output).
pub const STUDY_MARKERS: [(&str, &str); 10] = [
    ("dem sweep", "sweep_summary.json"),
    ("dem phases", "phases.csv"),
    ("dem sequence", "sequence.csv"),
    ("dem impact", "impact.json"),
    ("dem compress", "compress.csv"),
    ("dem pack", "sample.json"),
    ("compare", "compare.csv"),
    ("csf", "csf.csv"),
    ("gcf", "gcf.csv"),
    ("run", "summary.md"),
];

/// Refuses an `--out` that holds another command's study (its marker file): writing there
/// would overwrite that study's `params.toml`, after which it can no longer be resumed or
/// merged (issue 24). `command` is this command's name in [`STUDY_MARKERS`].
pub fn refuse_other_study(out: &Path, command: &str) -> Result<(), InputError> {
    let resumable = ["dem sweep", "dem phases"];
    if !resumable.contains(&command) && out.join("tasks").is_dir() {
        return Err(InputError::new(
            "--out",
            out.display(),
            format!(
                "holds the task files of a `dem sweep` or `dem phases` study (tasks/); writing \
                 a `{command}` there would overwrite its params.toml. Choose another --out"
            ),
        ));
    }
    for (other, marker) in STUDY_MARKERS {
        if other != command && out.join(marker).is_file() {
            return Err(InputError::new(
                "--out",
                out.display(),
                format!(
                    "holds a `{other}` study ({marker}); writing a `{command}` there would \
                     overwrite its params.toml. Choose another --out"
                ),
            ));
        }
    }
    Ok(())
}

/// Refuses to resume into `out` when its `params.toml` was written with other resolved
/// parameters than `resolved`, naming every setting that differs (with both values); a
/// directory without one is new. `what` names what the directory holds ("sweep").
pub fn check_resume<T: serde::Serialize>(out: &Path, what: &str, resolved: &T) -> Result<()> {
    let path = out.join("params.toml");
    if !path.exists() {
        return Ok(());
    }
    let text =
        std::fs::read_to_string(&path).because(|| format!("cannot read {}", path.display()))?;
    let old: toml::Value = toml::from_str(&text)
        .because(|| format!("{} is not a parameter record", path.display()))?;
    let new = toml::Value::try_from(resolved).because(|| "cannot record the parameters".into())?;
    let diffs = crate::sweep::param_diff(&old, &new);
    if diffs.is_empty() {
        return Ok(());
    }
    Err(StudyError::Invalid(format!(
        "invalid --out {}: it holds a {what} made with other parameters ({} differs: {}); \
         use another --out, or the same flags and sample to resume",
        out.display(),
        path.display(),
        diffs.join("; ")
    )))
}
