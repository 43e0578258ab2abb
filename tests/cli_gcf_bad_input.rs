//! Bad input to `attrition gcf` from the hostile-user campaign (issue 11): flags that would be
//! silently ignored are refused, degenerate polytopes are named for what is wrong with them,
//! and every refusal exits non-zero, names the flag, the value and what is allowed, and leaves
//! no file in `--out`.

mod util;

use std::fs;
use util::assert_refused;

/// A regular tetrahedron (any convex body runs).
const TET: &str = "1,1,1\n1,-1,-1\n-1,1,-1\n-1,-1,1\n";

#[test]
fn cuboid_together_with_polytope_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("tet.csv"), TET).unwrap();
    let out = dir.path().join("o");
    assert_refused(
        dir.path(),
        &[
            "gcf",
            "--cuboid",
            "1,1,1",
            "--polytope",
            "tet.csv",
            "--out",
            "o",
        ],
        &[
            "--cuboid",
            "1,1,1",
            "--polytope",
            "tet.csv",
            "one initial body",
        ],
        Some(&out),
    );
    assert!(!out.exists());
}

#[test]
fn normals_with_the_mesh_scheme_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    assert_refused(
        dir.path(),
        &["gcf", "--scheme", "mesh", "--normals", "100", "--out", "o"],
        &["--normals", "100", "mesh", "--scheme polytope"],
        Some(&out),
    );
    assert!(!out.exists());
}
