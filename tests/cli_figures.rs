//! `attrition figures`: every PNG under figures/ is redrawn from the committed data alone, and
//! the redrawn files are the committed ones, byte for byte (the gallery cannot drift from the
//! data it claims to show).

mod util;

use std::path::Path;
use util::{run_in, stderr};

#[test]
fn every_committed_figure_is_redrawn_identically_from_the_committed_data() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = tempfile::tempdir().unwrap();
    let o = run_in(
        out.path(),
        &[
            "figures",
            "--gallery",
            "--root",
            root.to_str().unwrap(),
            "--out",
            ".",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let mut committed: Vec<String> = std::fs::read_dir(root.join("figures"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".png"))
        .collect();
    committed.sort();
    // Every figure `attrition figures --list` names is committed, and nothing else: all 32
    // (the README's gallery).
    let l = run_in(
        out.path(),
        &["figures", "--list", "--root", root.to_str().unwrap()],
    );
    assert!(l.status.success(), "{}", stderr(&l));
    let mut listed: Vec<String> = String::from_utf8(l.stdout)
        .unwrap()
        .lines()
        .filter(|line| !line.starts_with(' '))
        .flat_map(|line| line.split(", ").map(str::to_string))
        .collect::<Vec<_>>();
    listed.sort();
    assert_eq!(
        committed, listed,
        "figures/ against `attrition figures --list`"
    );
    assert_eq!(committed.len(), 32, "{committed:?}");
    let mut differ = Vec::new();
    for name in &committed {
        let new = out.path().join(name);
        assert!(
            new.exists(),
            "attrition figures does not draw figures/{name}"
        );
        if std::fs::read(&new).unwrap() != std::fs::read(root.join("figures").join(name)).unwrap() {
            differ.push(name.clone());
        }
    }
    assert!(
        differ.is_empty(),
        "redrawn from validation/, these differ from the committed figures: {differ:?} \
         (rerun `attrition figures` and commit, or find what changed the data)"
    );
    // Nothing but the figures and the gallery is left behind (no temporary directory).
    let written = std::fs::read_dir(out.path()).unwrap().count();
    assert_eq!(written, committed.len() + 1);
    let gallery = std::fs::read_to_string(out.path().join("GALLERY.md")).unwrap();
    for name in &committed {
        assert!(
            gallery.contains(&format!("]({name})")),
            "{name} not in GALLERY.md"
        );
    }
}

#[test]
fn an_unknown_figure_is_refused_with_the_list_of_figures() {
    let d = tempfile::tempdir().unwrap();
    let o = run_in(d.path(), &["figures", "--only", "no_such_figure", "--list"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("--only no_such_figure") && e.contains("compare_n2000.png"),
        "{e}"
    );
}

#[test]
fn a_root_without_validation_data_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let o = run_in(d.path(), &["figures", "--root", "."]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("--root") && e.contains("validation"), "{e}");
}
