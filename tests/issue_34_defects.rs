//! Issue 34, nine defects of the 845-case hostile-input campaign and the weak messages a user
//! meets first. Each test is named after what it guards and failed before its fix.
//!
//! * defects 1, 4, 5: what the data do not determine is `null` with its reason, by one rule
//!   (`attrition::analysis::determined`) in `analyze`, `compare --fit` and `run`'s summary;
//! * defects 2, 3, 8: nothing written, locked or allocated before every bound is checked;
//! * defects 6, 7, 9: `dem pool` and `dem onset` read their inputs by what they are (the
//!   sample's fingerprint, the resolved DEM parameters, the binary's commit), not by where.

mod util;

use std::path::{Path, PathBuf};
use util::{assert_refused, ok, run_in, stderr, stdout};

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A sweep of `particles` spheres at the speeds `v0` (`--sequences`, `--impacts`, `--seed`).
fn sweep(d: &Path, out: &str, particles: &str, v0: &str, seq: &str, impacts: &str, seed: &str) {
    ok(run_in(
        d,
        &[
            "dem",
            "sweep",
            "--particles",
            particles,
            "--v0",
            v0,
            "--sequences",
            seq,
            "--impacts",
            impacts,
            "--seed",
            seed,
            "--threads",
            "1",
            "--out",
            out,
        ],
    ));
}

/// Every `{value, err}` in `v` is a measurement (finite, an error above 1e-12 of its value)
/// or `{value: null, err: null, reason}` (a speed's `m_r^a`: the fit's value, drawn, with
/// `err: null` and the reason); returns the reasons found.
fn check_determined(v: &serde_json::Value, path: &str, reasons: &mut Vec<(String, String)>) {
    match v {
        serde_json::Value::Object(m) => {
            if m.contains_key("value") && (m.contains_key("err") || m.contains_key("reason")) {
                match (m["value"].as_f64(), m.get("err").and_then(|e| e.as_f64())) {
                    (Some(x), Some(e)) => assert!(
                        x.is_finite() && e.is_finite() && e > 1e-12 * x.abs().max(1e-300),
                        "{path}: {x} ± {e} is reported as a measurement"
                    ),
                    (_, None) => {
                        let r = m["reason"].as_str();
                        assert!(
                            r.is_some_and(|r| !r.is_empty()),
                            "{path}: null without reason"
                        );
                        reasons.push((path.to_string(), r.unwrap().to_string()));
                    }
                    (x, e) => panic!("{path}: value {x:?} with err {e:?}"),
                }
            }
            for (k, x) in m {
                check_determined(x, &format!("{path}.{k}"), reasons);
            }
        }
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                check_determined(x, &format!("{path}[{i}]"), reasons);
            }
        }
        _ => {}
    }
}

fn reason_of<'a>(reasons: &'a [(String, String)], key: &str) -> Option<&'a str> {
    reasons
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, r)| r.as_str())
}

#[test]
fn defect_1_analyze_writes_what_a_bootstrap_cannot_determine_as_null_with_its_reason() {
    // The campaign's sweep: analyze refused to write scaling.json ("column
    // 'gamma_at_alpha_ratio.err' of row 0 is NaN or infinite") and wrote nothing.
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    sweep(d, "sw", "300", "30,60", "3", "8", "3");
    let o = ok(run_in(d, &["analyze", "sw", "--threads", "1"]));
    assert!(stdout(&o).contains("saturated c/a"), "{}", stdout(&o));
    let s = json(&d.join("sw/scaling.json"));
    let mut reasons = Vec::new();
    check_determined(&s, "", &mut reasons);
    for k in ["gamma_at_alpha_ratio", "gamma", "saturated_c_over_a", "v_c"] {
        assert!(s[k].is_object(), "{k}: {s}");
    }
    for f in ["mass_curves.csv", "scaling_mass.png", "scaling_shape.png"] {
        assert!(d.join("sw").join(f).is_file(), "{f}");
    }
    // Defect 5 on the same sweep: c/a never left its initial value (no saturation value),
    // and a vanishing error is none (b/a: 3.3e-15 on ratios that never changed).
    // (Since issue 32 item 3 the rule is "the shape does not rise", of which a ratio that
    // never leaves its initial value is the extreme.)
    let sat = reason_of(&reasons, ".saturated_c_over_a").unwrap_or_default();
    assert!(
        sat.starts_with(attrition::analysis::determined::NOT_LEVELLED)
            && sat.contains("30.00 m/s: mass levelled, shape did not rise"),
        "{reasons:?}"
    );
    // m_r^a at an end of [0, 1] (30 m/s: 0.1 % lost, extrapolated to 0) was no measurement.
    // Since issue 32 item 3 m_r^a is read from the reached plateau only: the residue after
    // the last impact, never an extrapolation; the fit's asymptote is kept apart.
    let slow = &s["m_r_asymptotic"][0];
    let (v, last) = (slow["value"].as_f64(), slow["m_r_last"].as_f64().unwrap());
    assert!(v == Some(last) && last > 0.99 && last < 1.0, "{slow}");
    assert!(slow["fit_m_a"].as_f64().is_some(), "{slow}");
    // The redraw from the record alone reads the new record.
    ok(run_in(d, &["analyze", "sw", "--replot"]));
}

#[test]
fn defect_5_a_flat_sweep_reports_no_asymptote_lifetime_or_shape_as_measured() {
    // Speeds that break nothing: m_r stays 1. Before: "m_r^a = 1.0000 ± 0.0000, N_c = 0.1 ±
    // 0.0" (0.1 is the end of the N_c bracket), flagged as having reached its plateau.
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    sweep(d, "flat", "150", "1,1.5", "2", "4", "1");
    let o = ok(run_in(d, &["analyze", "flat", "--bootstrap", "20"]));
    let out = stdout(&o);
    assert!(!out.contains("± 0.0000"), "{out}");
    let s = json(&d.join("flat/scaling.json"));
    let mut reasons = Vec::new();
    check_determined(&s, "", &mut reasons);
    for sp in s["m_r_asymptotic"].as_array().unwrap() {
        assert_eq!(sp["reached"], false, "{sp}");
        assert!(sp["err"].is_null(), "{sp}");
        assert!(sp["n_c"]["value"].is_null(), "{sp}");
        assert!(
            sp["reason"].as_str().unwrap().contains("never leaves"),
            "{sp}"
        );
    }
    for k in ["alpha", "gamma", "saturated_c_over_a", "saturated_b_over_a"] {
        assert!(s[k]["value"].is_null(), "{k}: {}", s[k]);
    }
}

#[test]
fn defect_5_partial_leaves_out_a_speed_with_one_finished_sequence() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    sweep(d, "sw", "150", "30,60", "2", "4", "2");
    // A running sweep: one of the two sequences at 60 m/s not finished yet.
    std::fs::remove_file(d.join("sw/tasks/v0_6.000000e1_s001.json")).unwrap();
    let o = ok(run_in(
        d,
        &[
            "analyze",
            "sw",
            "--partial",
            "--bootstrap",
            "20",
            "--out",
            "p",
        ],
    ));
    assert!(
        stderr(&o).contains("leaves out v0 = 60 m/s (1 sequence)"),
        "{}",
        stderr(&o)
    );
    let s = json(&d.join("p/scaling.json"));
    let speeds: Vec<f64> = s["m_r_asymptotic"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["v0"].as_f64().unwrap())
        .collect();
    assert_eq!(speeds, vec![30.0]);
    assert_eq!(s["speeds_left_out"][0][0], 60.0, "{s}");
}

#[test]
fn defect_2_pack_csf_and_gcf_refuse_the_out_of_another_study() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    sweep(d, "sw", "20", "30", "2", "1", "3");
    let params = std::fs::read(d.join("sw/params.toml")).unwrap();
    for args in [
        &["dem", "pack", "--particles", "20", "--out", "sw"][..],
        &["csf", "--out", "sw"],
        &["gcf", "--normals", "30", "--mu-max", "0.1", "--out", "sw"],
    ] {
        assert_refused(d, args, &["invalid --out", "Choose another --out"], None);
    }
    assert_eq!(std::fs::read(d.join("sw/params.toml")).unwrap(), params);
    assert!(!d.join("sw/sample.json").exists() && !d.join("sw/csf.csv").exists());
    // The sweep still resumes there.
    sweep(d, "sw", "20", "30", "2", "1", "3");
}

#[test]
fn defect_3_counts_whose_product_is_too_large_are_refused_before_any_allocation() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let big = d.join("big");
    for (args, needles) in [
        (
            &[
                "dem",
                "sweep",
                "--particles",
                "20",
                "--velocities",
                "10000",
                "--sequences",
                "100000",
                "--out",
                "big",
            ][..],
            &[
                "--sequences",
                "10000 x 100000 = 1000000000",
                "at most 1000000",
            ][..],
        ),
        (
            &[
                "dem",
                "sweep",
                "--particles",
                "20",
                "--velocities",
                "10000",
                "--sequences",
                "100000",
                "--shard",
                "merge",
                "--out",
                "big",
            ],
            &["--sequences", "1000000000"],
        ),
        (
            &[
                "dem",
                "phases",
                "--particles",
                "20",
                "--velocities",
                "10000",
                "--orientations",
                "100000",
                "--out",
                "big",
            ],
            &[
                "--velocities/--orientations",
                "10001 x 100000",
                "at most 1000000",
            ],
        ),
        (
            &["gcf", "--normals", "1000000", "--out", "big"],
            &["--normals", "normals in all", "GB"],
        ),
    ] {
        assert_refused(d, args, needles, Some(&big));
    }
    assert!(!big.exists(), "{big:?}");
}

#[test]
fn defect_4_a_fit_the_data_cannot_distinguish_gives_no_power() {
    use attrition::compare::fit::{fit, Member, FIT_QUANTITIES};
    use attrition::series::{ShapeRow, ShapeSeries};
    use attrition::shape::Descriptors;
    // A family whose members differ only beyond μ = 0.1, and DEM data at μ = 0 only (a body
    // that did not abrade): every P fits alike. Before: "P = 0.504 ± 0.000 (… a bound)" and an
    // error of 1.8e-15 in fit.json.
    let row = |mu: f64, p: f64, noise: f64| {
        let rise = (mu - 0.1).max(0.0) * p;
        ShapeRow {
            mu,
            shape: Descriptors::new_solid(
                0.71 + 0.3 * rise + noise,
                0.86 + 0.2 * rise + noise,
                0.78 + 0.1 * rise + noise,
                (1.0 - mu - rise).max(0.0),
            ),
            s_pairs: None,
        }
    };
    let members: Vec<Member> = [0.5, 1.0, 2.0]
        .iter()
        .map(|&p| Member {
            p,
            series: ShapeSeries {
                model: "flow".into(),
                variant: format!("{p}"),
                rows: (0..=100).map(|k| row(k as f64 * 0.01, p, 0.0)).collect(),
            },
        })
        .collect();
    let dem: Vec<ShapeSeries> = (0..6)
        .map(|s| ShapeSeries {
            model: "dem".into(),
            variant: "still".into(),
            rows: [0.0, 0.004]
                .iter()
                .map(|&mu| row(mu, 1.0, 1e-3 * (s as f64 - 2.5)))
                .collect(),
        })
        .collect();
    let grid = attrition::compare::grid(0.01, 0.8);
    let r = fit(
        "gcf_power",
        &FIT_QUANTITIES,
        &dem,
        &members,
        &grid,
        0.005,
        20,
        1,
    )
    .unwrap();
    assert!(r.p.value().is_none(), "{:?}", r.p);
    assert!(
        r.p.reason().unwrap().contains("not distinguished"),
        "{:?}",
        r.p
    );
    let j = serde_json::to_value(&r).unwrap();
    assert!(
        j["p"]["value"].is_null() && j["p"]["reason"].is_string(),
        "{j}"
    );
}

#[test]
fn defect_6_pool_refuses_one_packing_at_two_paths_and_two_materials() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let src = repo("validation/dem/onset/offset/phases");
    let copy = |from: &str, to: &str| {
        std::fs::create_dir_all(d.join(to)).unwrap();
        for f in ["phases_summary.json", "params.toml", "phases.csv"] {
            std::fs::copy(src.join(from).join(f), d.join(to).join(f)).unwrap();
        }
    };
    // The same packing, its sample file recorded at another path (a copy of the file).
    copy("n2000", "a");
    copy("n2000", "b");
    let sp = d.join("b/phases_summary.json");
    let text = std::fs::read_to_string(&sp).unwrap();
    let moved = text.replace(
        "validation/dem/onset/samples/n2000/sample.json",
        "elsewhere/copy_of_sample.json",
    );
    assert_ne!(moved, text);
    std::fs::write(&sp, moved).unwrap();
    assert_refused(
        d,
        &["dem", "pool", "--runs", "a,b", "--out", "pool"],
        &["--runs", "same packing"],
        None,
    );
    // Two packings of two materials (the second's beams those of another preset).
    copy("n2000_pack2", "c");
    let pp = d.join("c/params.toml");
    let p = std::fs::read_to_string(&pp).unwrap();
    let other = p.replacen("modulus = 10800000000.0", "modulus = 6000000000.0", 1);
    assert_ne!(other, p);
    std::fs::write(&pp, other).unwrap();
    assert_refused(
        d,
        &["dem", "pool", "--runs", "a,c", "--out", "pool"],
        &["--runs", "one material and model", "dem.beam.modulus"],
        None,
    );
    // Two packings of one material pool.
    copy("n2000_pack2", "e");
    ok(run_in(
        d,
        &["dem", "pool", "--runs", "a,e", "--out", "pool"],
    ));
}

#[test]
fn defect_7_onset_refuses_runs_and_sequences_of_other_variants() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let on = |v: &str, n: &str| repo(&format!("validation/dem/onset/{v}/phases/{n}"));
    let runs = |a: PathBuf, b: PathBuf| format!("{},{}", a.display(), b.display());
    assert_refused(
        d,
        &[
            "dem",
            "onset",
            "--runs",
            &runs(on("offset", "n300"), on("never", "n1000")),
            "--out",
            "o",
        ],
        &["--runs", "another model variant", "compressed_bending"],
        None,
    );
    let seq = repo("validation/dem/onset/never/sequences");
    assert_refused(
        d,
        &[
            "dem",
            "onset",
            "--runs",
            &runs(on("offset", "n300"), on("offset", "n1000")),
            "--sequences",
            seq.to_str().unwrap(),
            "--out",
            "o",
        ],
        &["--sweep", "another model variant"],
        None,
    );
    assert!(!d.join("o").exists());
}

#[test]
fn defect_8_a_refused_phase_diagram_leaves_nothing_behind() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let ph = d.join("ph");
    std::fs::create_dir(&ph).unwrap();
    assert_refused(
        d,
        &[
            "dem",
            "phases",
            "--particles",
            "20",
            "--v0-min",
            "30",
            "--v0-max",
            "30.000001",
            "--velocities",
            "3",
            "--out",
            "ph",
        ],
        &["--v0-min/--v0-max/--velocities", "7 significant digits"],
        Some(&ph),
    );
}

#[test]
fn defect_9_onset_records_the_commit_the_binary_was_built_from() {
    let head = std::process::Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("o");
    let on = |n: &str| repo(&format!("validation/dem/onset/offset/phases/{n}"));
    // From the file system's root: not a repository (before: "unknown").
    let o = ok(run_in(
        Path::new("/"),
        &[
            "dem",
            "onset",
            "--runs",
            &format!("{},{}", on("n300").display(), on("n1000").display()),
            "--out",
            out.to_str().unwrap(),
        ],
    ));
    let s = json(&out.join("onset_summary.json"));
    let commit = s["commit"].as_str().unwrap();
    assert_ne!(commit, "unknown", "{}", stderr(&o));
    if let Some(h) = head {
        assert_eq!(commit, h);
    }
}

#[test]
fn weak_run_checks_every_bound_before_any_work() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let out = d.join("out");
    for (args, needles) in [
        (
            &[
                "run",
                "--particles",
                "150",
                "--impacts",
                "1000001",
                "--v0",
                "40",
            ][..],
            &["--impacts", "1000001"][..],
        ),
        (
            &["run", "--particles", "150", "--samples", "100000000"],
            &["--samples", "100000000"],
        ),
        (
            &["run", "--particles", "150", "--v0", "1e4"],
            &["--v0", "10000"],
        ),
    ] {
        assert_refused(d, args, needles, Some(&out));
    }
    assert!(!out.join("csf").exists());
}

#[test]
fn weak_analyze_of_a_sweep_destroyed_at_impact_1_says_so() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    sweep(d, "sw", "150", "800", "2", "3", "1");
    assert_refused(
        d,
        &["analyze", "sw"],
        &["every sequence was destroyed", "slower speeds"],
        None,
    );
}

#[test]
fn weak_a_number_where_a_variant_name_belongs_lists_the_names() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    std::fs::write(d.join("p.toml"), "[beam]\ncompressed_bending = 3\n").unwrap();
    assert_refused(
        d,
        &[
            "dem",
            "impact",
            "--v0",
            "30",
            "--particles",
            "20",
            "--params",
            "p.toml",
            "--out",
            "i",
        ],
        &[
            "beam.compressed_bending",
            "must be a name",
            "never",
            "offset",
        ],
        None,
    );
    std::fs::write(d.join("q.toml"), "[contact]\ntangential = true\n").unwrap();
    assert_refused(
        d,
        &[
            "dem",
            "impact",
            "--v0",
            "30",
            "--particles",
            "20",
            "--params",
            "q.toml",
            "--out",
            "i",
        ],
        &["contact.tangential", "viscous", "spring"],
        None,
    );
}

#[test]
fn weak_settings_that_would_be_ignored_are_refused() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    std::fs::write(
        d.join("p.toml"),
        "[contact]\ntangential_stiffness_ratio = 0.5\n",
    )
    .unwrap();
    assert_refused(
        d,
        &[
            "dem",
            "impact",
            "--v0",
            "30",
            "--particles",
            "20",
            "--params",
            "p.toml",
            "--out",
            "i",
        ],
        &["contact.tangential_stiffness_ratio", "spring"],
        None,
    );
    assert_refused(
        d,
        &["compare", "--dem", "x", "--fit-powers", "1,2", "--out", "c"],
        &["--fit"],
        None,
    );
}

#[test]
fn weak_onset_names_its_flags_and_refuses_a_screen_it_cannot_read() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    let on = |n: &str| repo(&format!("validation/dem/onset/offset/phases/{n}"));
    let runs = format!("{},{}", on("n300").display(), on("n1000").display());
    std::fs::write(d.join("f"), "a file").unwrap();
    assert_refused(
        d,
        &["dem", "onset", "--runs", &runs, "--out", "f"],
        &["--out", "f"],
        None,
    );
    // Screens it cannot read (before: an empty screen, without a word, or NaN accepted):
    // sequences of 3 impacts (no m_r after 50), a header-only csv, a NaN. The directories
    // hold only the csv (no params.toml: no variant to compare).
    sweep(d, "sw", "20", "30", "2", "3", "1");
    let csv = std::fs::read_to_string(d.join("sw/sequences.csv")).unwrap();
    let header = csv.lines().next().unwrap().to_string();
    let second = csv.lines().nth(1).unwrap().to_string();
    let mut first = second.split(',').map(str::to_string).collect::<Vec<_>>();
    let m_r = header.split(',').position(|c| c == "m_r").unwrap();
    first[m_r] = "NaN".into();
    for (name, text, needle) in [
        ("short", csv.clone(), "50 impacts"),
        ("header", format!("{header}\n"), "50 impacts"),
        (
            "nan",
            csv.replacen(&second, &first.join(","), 1),
            "must be finite",
        ),
    ] {
        std::fs::create_dir(d.join(name)).unwrap();
        std::fs::write(d.join(name).join("sequences.csv"), text).unwrap();
        assert_refused(
            d,
            &[
                "dem",
                "onset",
                "--runs",
                &runs,
                "--sequences",
                name,
                "--out",
                "o",
            ],
            &["--sweep", needle],
            None,
        );
    }
}

#[test]
fn weak_figures_list_refuses_a_root_without_validation() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    std::fs::write(d.join("file"), "x").unwrap();
    for root in ["missing", "file"] {
        assert_refused(
            d,
            &["figures", "--list", "--root", root],
            &["--root", "no validation/ directory"],
            None,
        );
    }
}

#[test]
fn weak_intact_level_keys_are_short() {
    use attrition::compare::study::level_key;
    assert_eq!(level_key(1e-300), "1e-300");
    assert_eq!(level_key(0.01), "0.01");
    assert_eq!(level_key(0.0), "0");
    assert_eq!(level_key(0.05), "0.05");
}

#[test]
fn weak_summary_md_says_when_the_body_has_no_abrasion_phase_and_states_no_vanishing_error() {
    // A 150-particle body has no abrasion phase (v_a > v_c); the summary called the speeds
    // it ran "abrasion-phase speeds", and repeated errors of 1e-15 (defects 4, 5).
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    ok(run_in(
        d,
        &[
            "run",
            "--particles",
            "150",
            "--samples",
            "2",
            "--impacts",
            "8",
            "--v0",
            "40,70",
            "--threads",
            "1",
        ],
    ));
    let md = std::fs::read_to_string(d.join("out/summary.md")).unwrap();
    assert!(md.contains("the body has no abrasion phase"), "{md}");
    assert!(!md.contains("abrasion-phase speeds"), "{md}");
    assert!(!md.contains("e-15") && !md.contains("e-16"), "{md}");
    for f in ["dem/scaling.json", "compare/fit.json"] {
        let mut reasons = Vec::new();
        check_determined(&json(&d.join("out").join(f)), f, &mut reasons);
    }
}

#[test]
fn defect_4_compare_fit_on_a_body_that_did_not_abrade_reports_no_power() {
    // DEM data at μ = 0 only (speeds that break nothing): before, `P = 0.752 ± 0.000 (… a
    // bound)` and fit.json's err 2.3e-16.
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    sweep(d, "flat", "150", "1,1.5", "3", "4", "1");
    ok(run_in(d, &["analyze", "flat", "--bootstrap", "20"]));
    let cmp = repo("validation/compare/n2000");
    let o = ok(run_in(
        d,
        &[
            "compare",
            "--dem",
            "flat",
            "--gcf",
            cmp.join("gcf").to_str().unwrap(),
            "--csf",
            cmp.join("csf").to_str().unwrap(),
            "--bootstrap",
            "20",
            "--fit",
            "--fit-powers",
            "0.75,1.5",
            "--fit-normals",
            "100",
            "--out",
            "c",
        ],
    ));
    assert!(stdout(&o).contains("P = not determined"), "{}", stdout(&o));
    let f = json(&d.join("c/fit.json"));
    assert!(f["p"]["value"].is_null(), "{f}");
    assert!(
        f["p"]["reason"]
            .as_str()
            .unwrap()
            .contains("not distinguished on the μ the data cover"),
        "{f}"
    );
    let mut reasons = Vec::new();
    check_determined(&f, "fit.json", &mut reasons);
}

#[test]
fn weak_an_impact_without_the_wall_is_refused_by_name() {
    // Before: 500,000 steps (30-44 s), then a step-cap message that named no parameter.
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    std::fs::write(d.join("p.toml"), "[wall]\nenabled = false\n").unwrap();
    assert_refused(
        d,
        &[
            "dem",
            "impact",
            "--v0",
            "30",
            "--particles",
            "20",
            "--params",
            "p.toml",
            "--out",
            "i",
        ],
        &["wall.enabled", "must be true for an impact"],
        None,
    );
}
