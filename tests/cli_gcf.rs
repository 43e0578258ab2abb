//! `attrition gcf`: the files of docs/contracts.md with their exact columns and keys, and a clear
//! refusal (field and value named, nothing written) of every bad input.

mod util;

use util::{assert_refused, run_in, stderr};

#[test]
fn writes_csv_summary_params_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(
        dir.path(),
        &["gcf", "--normals", "200", "--mu-max", "0.6", "--out", "o"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("o");
    let csv = std::fs::read_to_string(out.join("gcf.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "t,mu,volume,area,a,b,c,c_over_a,b_over_a,R,S_over_S0,S_a,S_b,S_c"
    );
    assert!(csv.lines().count() > 50);
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(last[1] >= 0.6 && last[1] < 0.601, "final mu {}", last[1]);
    let js: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("gcf_summary.json")).unwrap())
            .unwrap();
    for key in [
        "volume_rate",
        "lifetime",
        "face_extinction_mu",
        "mu_star_bilinear",
        "mu_star_intact",
        "scheme",
        "resolution",
    ] {
        assert!(js.get(key).is_some(), "summary lacks {key}: {js}");
    }
    for pair in ["a", "b", "c"] {
        assert!(js["face_extinction_mu"][pair].as_f64().unwrap() > 0.2);
    }
    let rate = js["volume_rate"].as_f64().unwrap();
    assert!((rate + 4.0 * std::f64::consts::PI).abs() < 0.03, "{rate}");
    let params = std::fs::read_to_string(out.join("params.toml")).unwrap();
    assert!(params.contains("normals = 200") && params.contains("mu_max = 0.6"));
    let png = std::fs::read(out.join("gcf.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn bad_input_is_refused_naming_field_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    assert_refused(
        dir.path(),
        &["gcf", "--cuboid", "1.4,0,1", "--out", o],
        &["--cuboid", "B", "0"],
        Some(&out),
    );
    assert_refused(
        dir.path(),
        &["gcf", "--cuboid", "1.4,-1.2,1", "--out", o],
        &["--cuboid", "-1.2"],
        Some(&out),
    );
    assert_refused(
        dir.path(),
        &["gcf", "--cuboid", "1.4,1.2", "--out", o],
        &["--cuboid", "1.4,1.2", "three numbers"],
        Some(&out),
    );
    assert_refused(
        dir.path(),
        &["gcf", "--normals", "10", "--out", o],
        &["--normals", "10", "at least 26"],
        Some(&out),
    );
    for bad in ["0", "1", "1.5", "-0.2", "NaN"] {
        assert_refused(
            dir.path(),
            &["gcf", "--mu-max", bad, "--out", o],
            &["--mu-max", bad],
            Some(&out),
        );
    }
    assert_refused(
        dir.path(),
        &["gcf", "--rounding", "0", "--out", o],
        &["--rounding", "0"],
        Some(&out),
    );
}

#[test]
fn a_tangled_mesh_is_reported_and_not_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    assert_refused(
        dir.path(),
        &[
            "gcf",
            "--scheme",
            "mesh",
            "--mesh-subdivisions",
            "24",
            "--out",
            out.to_str().unwrap(),
        ],
        &["vertex mesh failed", "tangled", "nothing was written"],
        Some(&out),
    );
}

#[test]
fn a_non_convex_polytope_is_refused_and_a_convex_one_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    // A cube with one vertex pushed inside: not convex.
    let mut cube = String::from("x,y,z\n");
    for (i, (x, y, z)) in [
        (0.0, 0.0, 0.0),
        (1.0, 0.0, 0.0),
        (0.0, 1.0, 0.0),
        (1.0, 1.0, 0.0),
        (0.0, 0.0, 1.0),
        (1.0, 0.0, 1.0),
        (0.0, 1.0, 1.0),
        (1.0, 1.0, 1.0),
    ]
    .iter()
    .enumerate()
    {
        let (x, y, z) = if i == 7 {
            (0.6, 0.6, 0.6)
        } else {
            (*x, *y, *z)
        };
        cube += &format!("{x},{y},{z}\n");
    }
    std::fs::write(dir.path().join("dent.csv"), &cube).unwrap();
    assert_refused(
        dir.path(),
        &[
            "gcf",
            "--polytope",
            "dent.csv",
            "--out",
            out.to_str().unwrap(),
        ],
        &["polytope", "vertex 7", "not convex"],
        Some(&out),
    );
    std::fs::write(dir.path().join("flat.csv"), "0,0,0\n1,0,0\n0,1,0\n1,1,0\n").unwrap();
    assert_refused(
        dir.path(),
        &[
            "gcf",
            "--polytope",
            "flat.csv",
            "--out",
            out.to_str().unwrap(),
        ],
        &["polytope", "coplanar"],
        Some(&out),
    );
    // A regular tetrahedron runs (every convex body: lifetime V0/(4π)).
    std::fs::write(
        dir.path().join("tet.csv"),
        "1,1,1\n1,-1,-1\n-1,1,-1\n-1,-1,1\n",
    )
    .unwrap();
    let o = run_in(
        dir.path(),
        &[
            "gcf",
            "--polytope",
            "tet.csv",
            "--normals",
            "200",
            "--mu-max",
            "0.5",
            "--out",
            "t",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn output_is_identical_whatever_the_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let mut csvs = Vec::new();
    for threads in ["1", "2"] {
        let out = format!("o{threads}");
        let o = std::process::Command::new(util::bin())
            .args(["gcf", "--normals", "100", "--mu-max", "0.4", "--out", &out])
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        csvs.push(std::fs::read(dir.path().join(&out).join("gcf.csv")).unwrap());
    }
    assert_eq!(csvs[0], csvs[1]);
}

#[test]
fn mesh_scheme_with_default_flags_completes() {
    // The defaults (--mesh-cfl 0.02, --mu-max 0.1 for the mesh) stay below the μ ≈ 0.146
    // where the default 12-subdivision mesh tangles; polytope-only counters are null.
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(dir.path(), &["gcf", "--scheme", "mesh", "--out", "o"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let js: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("o/gcf_summary.json")).unwrap(),
    )
    .unwrap();
    let mu = js["mu_final"].as_f64().unwrap();
    assert!((0.1..0.11).contains(&mu), "{mu}");
    for key in [
        "rejected",
        "rejected_by",
        "hull_rebuilds",
        "hull_flips",
        "symbolic_factorisations",
        "mu_star_bilinear",
    ] {
        assert!(js[key].is_null(), "{key}: {}", js[key]);
    }
}

#[test]
fn huge_normal_counts_coordinates_and_unusable_out_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    // Used to panic with a capacity overflow.
    assert_refused(
        dir.path(),
        &["gcf", "--normals", "18446744073709551615", "--out", o],
        &["--normals", "18446744073709551615", "1000000"],
        Some(&out),
    );
    // Coordinates whose cubes overflow were reported as "not convex".
    let f = dir.path().join("big.csv");
    let mut rows = String::new();
    for x in [-1e300, 1e300] {
        for y in [-1e300, 1e300] {
            for z in [-1e300, 1e300] {
                rows.push_str(&format!("{x},{y},{z}\n"));
            }
        }
    }
    std::fs::write(&f, rows).unwrap();
    assert_refused(
        dir.path(),
        &["gcf", "--polytope", f.to_str().unwrap(), "--out", o],
        &["--polytope", "1e50", "rescale"],
        Some(&out),
    );
    // --out is an existing file: refused at once, before the run.
    let file = dir.path().join("file");
    std::fs::write(&file, "x").unwrap();
    let t = std::time::Instant::now();
    assert_refused(
        dir.path(),
        &["gcf", "--out", file.to_str().unwrap()],
        &["--out", "cannot create"],
        None,
    );
    assert!(t.elapsed().as_secs_f64() < 2.0, "the run went ahead");
}
