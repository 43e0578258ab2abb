//! Bad input to `attrition csf`: each case exits non-zero with a message naming the field and
//! the value, and leaves no output file (not even a half-written one).

mod util;

use std::fs;
use std::path::Path;
use util::assert_refused;

fn refuse_polygon(text: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("p.csv"), text).unwrap();
    let out = dir.path().join("o");
    assert_refused(
        dir.path(),
        &["csf", "--polygon", "p.csv", "--out", "o"],
        needles,
        Some(&out),
    );
    assert!(!out.exists());
}

fn refuse(args: &[&str], needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let mut a = vec!["csf", "--out", "o"];
    a.extend_from_slice(args);
    assert_refused(dir.path(), &a, needles, Some(&dir.path().join("o")));
    assert!(!Path::new(&dir.path().join("o")).exists());
}

#[test]
fn self_intersecting_polygon() {
    refuse_polygon(
        "x,y\n0,0\n1,1\n1,0\n0,1\n",
        &["--polygon", "intersects", "simple"],
    );
}

#[test]
fn fewer_than_three_vertices() {
    refuse_polygon("0,0\n1,0\n", &["--polygon", "2 vertices", "at least 3"]);
}

#[test]
fn repeated_vertices() {
    refuse_polygon(
        "0,0\n1,0\n1,0\n0,1\n",
        &["--polygon", "vertices 1 and 2 coincide", "(1, 0)"],
    );
}

#[test]
fn nan_in_the_csv() {
    refuse_polygon(
        "0,0\n1,NaN\n0,1\n",
        &["--polygon", "line 2", "y = NaN", "not finite"],
    );
}

#[test]
fn text_in_the_csv() {
    refuse_polygon(
        "0,0\n1,zero\n0,1\n",
        &["--polygon", "line 2", "'zero'", "not a number"],
    );
    refuse_polygon("0,0,0\n1,0\n0,1\n", &["--polygon", "line 1", "3 fields"]);
}

#[test]
fn zero_area() {
    refuse_polygon("0,0\n1,0\n2,0\n", &["--polygon", "area 0", "enclose"]);
}

#[test]
fn negative_or_zero_sizes() {
    refuse(&["--rect", "-1,1.2"], &["--rect A", "-1", "> 0"]);
    refuse(&["--rect", "1.4,0"], &["--rect B", "0", "> 0"]);
    refuse(&["--rect", "1.4"], &["--rect", "'1.4'", "two numbers"]);
    refuse(&["--ngon", "2"], &["--ngon", "2", "≥ 3"]);
    refuse(
        &["--ngon", "6", "--radius", "-1"],
        &["--radius", "-1", "> 0"],
    );
    refuse(&["--vertices", "0"], &["--vertices", "0", "≥ 3"]);
    refuse(&["--delta", "0"], &["--delta", "0", "> 0"]);
    refuse(&["--dt", "-1e-4"], &["--dt", "-0.0001", "> 0"]);
    refuse(&["--dt-max", "0"], &["--dt-max", "0", "> 0"]);
}

#[test]
fn unknown_scheme() {
    refuse(&["--scheme", "rk4"], &["--scheme", "rk4", "bgn"]);
}

#[test]
fn mu_max_outside_the_open_unit_interval() {
    for v in ["0", "1", "1.5", "-0.2"] {
        refuse(&["--mu-max", v], &["--mu-max", v, "between 0 and 1"]);
    }
}

#[test]
fn vertices_fewer_than_corners() {
    refuse(
        &["--ngon", "12", "--vertices", "8"],
        &["--vertices", "8", "corners (12)"],
    );
}

#[test]
fn crystalline_needs_a_convex_polygon() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("l.csv"), "0,0\n2,0\n2,1\n1,1\n1,2\n0,2\n").unwrap();
    assert_refused(
        dir.path(),
        &[
            "csf",
            "--polygon",
            "l.csv",
            "--scheme",
            "crystalline",
            "--out",
            "o",
        ],
        &["scheme = crystalline", "non-convex"],
        Some(&dir.path().join("o")),
    );
}

#[test]
fn explicit_above_its_stability_bound() {
    refuse(
        &[
            "--scheme",
            "explicit",
            "--explicit-cfl",
            "1.05",
            "--vertices",
            "50",
        ],
        &["dt = ", "exceeds the stability bound h²/2 = ", "h = "],
    );
    refuse(
        &["--scheme", "explicit", "--dt", "0.01", "--vertices", "50"],
        &["dt = 1.000000e-2", "h²/2 = "],
    );
}

/// The unit square scaled by `s` (as text in the CSV).
fn square(s: &str) -> String {
    format!("0,0\n{s},0\n{s},{s}\n0,{s}\n")
}

#[test]
fn a_polygon_too_large_to_represent_is_named_as_such() {
    // Was "area inf is zero (perimeter inf)".
    refuse_polygon(
        &square("1e300"),
        &[
            "--polygon",
            "too large to be represented",
            "1e300",
            "overflows",
            "rescale",
        ],
    );
}

#[test]
fn a_polygon_too_small_to_represent_is_named_as_such() {
    // Was "area 0 is zero (perimeter 0)".
    refuse_polygon(
        &square("1e-300"),
        &[
            "--polygon",
            "too small to be represented",
            "1e-300",
            "rescale",
        ],
    );
}

#[test]
fn collinear_points_are_zero_area_not_a_self_intersection() {
    // Was "edge 1 (vertices 1-2) intersects edge 3 (vertices 3-0)".
    refuse_polygon(
        "0,0\n1,0\n2,0\n3,0\n",
        &[
            "--polygon",
            "all 4 vertices lie on one straight line",
            "zero area",
        ],
    );
}
