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

#[test]
fn a_flag_of_the_other_scheme_is_refused() {
    // Polytope-only flags with the mesh, mesh-only flags with the polytope: each would be
    // silently ignored, so each is refused by name, with its value and the scheme it needs.
    let cases: [(&str, &str, &str, &str); 8] = [
        ("mesh", "--face-share", "voronoi", "polytope"),
        ("mesh", "--cap-density", "8", "polytope"),
        ("mesh", "--cap-deg", "10", "polytope"),
        ("mesh", "--rounding", "0.01", "polytope"),
        ("mesh", "--tol", "0.001", "polytope"),
        ("polytope", "--mesh-subdivisions", "6", "mesh"),
        ("polytope", "--mesh-cfl", "0.01", "mesh"),
        ("mesh", "--normals", "200", "polytope"),
    ];
    for (scheme, flag, value, allowed) in cases {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("o");
        let needs = format!("--scheme {allowed}");
        assert_refused(
            dir.path(),
            &["gcf", "--scheme", scheme, flag, value, "--out", "o"],
            &[flag, value, scheme, &needs],
            Some(&out),
        );
        assert!(!out.exists(), "{flag} with --scheme {scheme}");
    }
}

fn refuse_polytope(text: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("p.csv"), text).unwrap();
    let out = dir.path().join("o");
    assert_refused(
        dir.path(),
        &["gcf", "--polytope", "p.csv", "--out", "o"],
        needles,
        Some(&out),
    );
    assert!(!out.exists());
}

#[test]
fn a_repeated_polytope_vertex_is_named_as_such() {
    // Was "vertex 3 … lies inside (or on a face of) the convex hull … not convex".
    refuse_polytope(
        &format!("{TET}1,-1,-1\n"),
        &[
            "--polytope",
            "vertex 4 = [1.0, -1.0, -1.0]",
            "repeats vertex 1",
            "once",
        ],
    );
    // −0 and +0 are the same coordinate.
    refuse_polytope(
        "0,0,0\n1,0,0\n0,1,0\n0,0,1\n-0,0,1\n",
        &["vertex 4", "repeats vertex 3"],
    );
}

#[test]
fn a_tiny_polytope_is_too_small_not_coplanar() {
    // A 1e-300 tetrahedron was reported as "coplanar".
    let tiny: String = TET
        .lines()
        .map(|l| {
            let v: Vec<String> = l.split(',').map(|x| format!("{x}e-300")).collect();
            v.join(",") + "\n"
        })
        .collect();
    refuse_polytope(
        &tiny,
        &[
            "--polytope",
            "extent 2e-300",
            "too small",
            "1e-50",
            "rescale",
        ],
    );
}

#[test]
fn a_tetrahedron_at_both_ends_of_the_accepted_scale_runs() {
    // Exponents appended to the ±1 coordinates: 1e-40 and 1e40 tetrahedra.
    for scale in ["e-40", "e40"] {
        let dir = tempfile::tempdir().unwrap();
        let text: String = TET
            .lines()
            .map(|l| {
                let v: Vec<String> = l.split(',').map(|x| format!("{x}{scale}")).collect();
                v.join(",") + "\n"
            })
            .collect();
        fs::write(dir.path().join("t.csv"), text).unwrap();
        let o = util::run_in(
            dir.path(),
            &[
                "gcf",
                "--polytope",
                "t.csv",
                "--normals",
                "100",
                "--cap-density",
                "1",
                "--mu-max",
                "0.2",
                "--out",
                "o",
            ],
        );
        assert!(o.status.success(), "{scale}: {}", util::stderr(&o));
    }
}
