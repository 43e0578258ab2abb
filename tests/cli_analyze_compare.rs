//! `attrition analyze` and `attrition compare` on a small sweep: the files and keys of the
//! contracts (docs/contracts.md), the paper's values beside ours, and bad input refused by name.

mod util;

use util::{assert_refused, run_in, stderr, stdout};

fn small_sweep(d: &std::path::Path) {
    let o = run_in(
        d,
        &[
            "dem",
            "sweep",
            "--particles",
            "150",
            "--v0",
            "25,60,120",
            "--samples",
            "3",
            "--impacts",
            "12",
            "--seed",
            "2",
            "--out",
            "sw",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn analyze_and_compare_write_their_contracts() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    small_sweep(d);
    let o = run_in(d, &["analyze", "sw", "--bootstrap", "20", "--out", "an"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The paper's values beside ours, every one from `attrition::paper`.
    let printed = stdout(&o);
    for paper in [
        "paper 2.1 ± 0.15",
        "paper 4.2 ± 0.2",
        "paper 3.0 ± 0.07",
        "paper 0.224 ± 0.005",
        "paper 0.865, 0.925",
    ] {
        assert!(printed.contains(paper), "no '{paper}' in {printed}");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("an/scaling.json")).unwrap()).unwrap();
    // Every key of the contract is there, and is a `{value, err}` of finite numbers (err ≥ 0)
    // or null; which ones are null is pinned: without --phases there is no v_f, so no v_c/v_f.
    let estimate = |k: &str| -> (f64, f64) {
        let e = &s[k];
        let (v, err) = (e["value"].as_f64(), e["err"].as_f64());
        match (v, err) {
            (Some(v), Some(err)) if v.is_finite() && err.is_finite() && err >= 0.0 => (v, err),
            _ => panic!("scaling.json {k} is not a {{value, err}}: {e}"),
        }
    };
    for k in ["vc_over_vf", "alpha", "beta", "gamma", "v_c"] {
        assert!(s.get(k).is_some(), "scaling.json lacks {k}: {s}");
    }
    // What the data cannot determine is `{value: null, err: null, reason}`, the reason
    // starting with its rule (attrition::analysis::determined).
    let undetermined = |k: &str, rule: &str| {
        let e = &s[k];
        let reason = e["reason"].as_str().unwrap_or_default();
        assert!(
            e["value"].is_null() && e["err"].is_null() && reason.starts_with(rule),
            "scaling.json {k} should be undetermined ({rule}…): {e}"
        );
    };
    use attrition::analysis::determined::{DOES_NOT_RISE, NOT_LEVELLED, NO_DEGREES_OF_FREEDOM};
    assert_eq!(s["v_f"]["reason"], "no --phases given", "{s}");
    // v_c: twelve impacts level off only two residues (25 m/s never lost a particle, 120 m/s
    // still loses 22 % of itself over the last quarter): two points for the three parameters
    // of m_r^a = A (v_c − v0)^β, so v_c, β and v_c/v_f are not determined (issue 32 item 3).
    undetermined("v_c", NO_DEGREES_OF_FREEDOM);
    undetermined("beta", NO_DEGREES_OF_FREEDOM);
    undetermined("vc_over_vf", NO_DEGREES_OF_FREEDOM);
    assert!(s["v_c_at_bound"].is_null(), "{s}");
    // The plateau reading brackets v_c between 60 m/s (levelled) and 120 m/s (not).
    let (v, err) = estimate("v_c_plateau");
    assert!(
        (v - (60.0f64 * 120.0).sqrt()).abs() < 1e-9 && err > 0.0,
        "{v} {err}"
    );
    // α: twelve impacts at three speeds; the mass curves collapse best unscaled (α at the
    // lower end of [0, 8]), which gives no exponent.
    undetermined("alpha", "no collapse");
    // One abrasion-phase speed's ratios rose by 0.02 (120 m/s, which kept a tenth of the body;
    // without v_c every such speed counts): a collapse needs two, so no γ; no speed levelled
    // in mass and shape after a rise: no saturation value.
    undetermined("gamma", DOES_NOT_RISE);
    undetermined("gamma_pca", DOES_NOT_RISE);
    undetermined("saturated_c_over_a", NOT_LEVELLED);
    undetermined("saturated_b_over_a", NOT_LEVELLED);
    assert_eq!(s["gamma_speeds"], serde_json::json!([120.0]), "{s}");
    assert_eq!(s["saturated_speeds"], serde_json::json!([]), "{s}");
    // m_r^a per speed only from a reached plateau: 60 m/s; 25 m/s never leaves 1; 120 m/s
    // has not levelled off, and its record keeps the residue after the last impact (a bound)
    // and the exponential's asymptote beside the reason. Both fall with the speed.
    let sp = s["m_r_asymptotic"].as_array().unwrap();
    assert_eq!(sp.len(), 3);
    let (v60, e60) = (
        sp[1]["value"].as_f64().unwrap(),
        sp[1]["err"].as_f64().unwrap(),
    );
    assert!((0.0..=1.0).contains(&v60) && e60 >= 0.0, "{}", sp[1]);
    assert!((v60 - sp[1]["m_r_last"].as_f64().unwrap()).abs() < 1e-15);
    for (k, rule) in [(0, "the curve never leaves"), (2, NOT_LEVELLED)] {
        assert!(
            sp[k]["value"].is_null()
                && sp[k]["reason"]
                    .as_str()
                    .unwrap_or_default()
                    .starts_with(rule),
            "{}",
            sp[k]
        );
    }
    let last: Vec<f64> = sp.iter().map(|r| r["m_r_last"].as_f64().unwrap()).collect();
    assert!(last[0] >= last[1] && last[1] >= last[2], "{last:?}");
    assert!(sp[2]["late_loss"].as_f64().unwrap() > 0.01, "{}", sp[2]);
    assert_eq!(s["paper"]["alpha"][0], attrition::paper::ALPHA);
    assert_eq!(s["paper"]["vc_over_vf"][0], attrition::paper::VC_OVER_VF);
    for f in [
        "mass_curves.csv",
        "scaling_mass.png",
        "scaling_asymptote.png",
        "scaling_shape.png",
        "scaling_shape_mu.png",
    ] {
        assert!(d.join("an").join(f).exists(), "{f}");
    }
    // --replot redraws the three figures from the records alone (sequences.csv and
    // scaling.json), byte for byte the figures the analysis drew.
    let pngs = [
        "scaling_mass.png",
        "scaling_asymptote.png",
        "scaling_shape.png",
        "scaling_shape_mu.png",
    ];
    let drawn: Vec<Vec<u8>> = pngs
        .iter()
        .map(|f| std::fs::read(d.join("an").join(f)).unwrap())
        .collect();
    for f in pngs {
        std::fs::remove_file(d.join("an").join(f)).unwrap();
    }
    let o = run_in(d, &["analyze", "sw", "--out", "an", "--replot"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for (f, before) in pngs.iter().zip(&drawn) {
        assert!(
            std::fs::read(d.join("an").join(f)).unwrap() == *before,
            "{f} redrawn differs"
        );
    }
    // A record written before v_c_amplitude existed cannot redraw the power law: refused
    // with what to do. (The small sweep's v_c is only a bound, so the old record is given
    // a located one, as the records of that time had.)
    {
        let mut old = s.clone();
        old["v_c"] = serde_json::json!({"value": 120.0, "err": 5.0});
        old["beta"] = serde_json::json!({"value": 4.0, "err": 0.5});
        old.as_object_mut().unwrap().remove("v_c_amplitude");
        std::fs::create_dir_all(d.join("old")).unwrap();
        std::fs::write(d.join("old/scaling.json"), old.to_string()).unwrap();
        assert_refused(
            d,
            &["analyze", "sw", "--out", "old", "--replot"],
            &["no v_c_amplitude", "run `attrition analyze`"],
            None,
        );
    }
    // A record of another analysis (here: of fewer sequences) is not drawn against these rows.
    let mut stale = s.clone();
    stale["sequences"] = serde_json::json!(5);
    std::fs::create_dir_all(d.join("stale")).unwrap();
    std::fs::write(d.join("stale/scaling.json"), stale.to_string()).unwrap();
    assert_refused(
        d,
        &["analyze", "sw", "--out", "stale", "--replot"],
        &[
            "is not the analysis of",
            "5 sequences",
            "and 9",
            "run `attrition analyze`",
        ],
        None,
    );
    // The mean mass curve of every speed starts at 1 (impact 0: the intact body) and never
    // rises (mass only leaves the residue), with a standard error >= 0 and every sequence
    // counted: the three per speed.
    let text = std::fs::read_to_string(d.join("an/mass_curves.csv")).unwrap();
    assert!(text.starts_with("v0,impact,m_r_mean,m_r_err,sequences\n"));
    let mut curves: std::collections::BTreeMap<String, Vec<(u32, f64, f64, u32)>> =
        Default::default();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        curves.entry(f[0].to_string()).or_default().push((
            f[1].parse().unwrap(),
            f[2].parse().unwrap(),
            f[3].parse().unwrap(),
            f[4].parse().unwrap(),
        ));
    }
    assert_eq!(curves.len(), 3, "{text}");
    for (v0, c) in &curves {
        assert_eq!((c[0].0, c[0].1, c[0].2), (0, 1.0, 0.0), "v0 {v0}: {c:?}");
        assert!(c.len() > 1, "v0 {v0}: no impact recorded");
        for w in c.windows(2) {
            assert_eq!(w[1].0, w[0].0 + 1, "v0 {v0}: impacts not consecutive");
            assert!(w[1].1 <= w[0].1, "v0 {v0}: m_r rises: {w:?}");
        }
        assert!(
            c.iter().all(|p| p.1 > 0.0 && p.2 >= 0.0 && p.3 <= 3),
            "{c:?}"
        );
    }
    // The fastest speed abrades more than the slowest after the same impacts.
    let last = |v: &str| curves[v].last().unwrap().1;
    assert!(last("120.0") < last("25.0"), "{curves:?}");
    // compare: the flows run on their defaults into OUT/csf, OUT/gcf.
    let o = run_in(
        d,
        &[
            "compare",
            "--dem",
            "sw",
            "--bootstrap",
            "10",
            "--out",
            "cmp",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(d.join("cmp/compare.csv")).unwrap();
    assert!(
        text.starts_with("model,variant,mu,quantity,value,err,n\n"),
        "{}",
        &text[..80]
    );
    for m in ["csf,default", "gcf,default", "dem,v0=25.00"] {
        assert!(text.contains(m), "compare.csv has no {m}");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("cmp/compare_summary.json")).unwrap())
            .unwrap();
    for m in ["csf", "gcf", "dem"] {
        assert!(s["mu_star"].get(m).is_some(), "mu_star.{m}: {s}");
    }
    // The GCF's intact surface vanishes with its last face pair (validation/gcf: 0.504).
    let g = s["mu_star"]["gcf"]["intact"]["value"].as_f64().unwrap();
    assert!((g - 0.504).abs() < 0.01, "{g}");
    assert!(d.join("cmp/compare.png").exists() && d.join("cmp/params.toml").exists());
    // The figure drawn again from the comparison's records alone is the one it drew.
    attrition::compare::Comparison::draw_recorded(&d.join("cmp"), d, &d.join("again.png")).unwrap();
    assert!(
        std::fs::read(d.join("again.png")).unwrap()
            == std::fs::read(d.join("cmp/compare.png")).unwrap(),
        "compare.png redrawn from its records differs"
    );
    // compare --partial reads the finished task files of a sweep still running: on a
    // finished sweep it is the same comparison as from sequences.csv, byte for byte.
    let flows = ["--csf", "cmp/csf", "--gcf", "cmp/gcf", "--bootstrap", "10"];
    let partial = |dem: &str, out: &str| {
        let mut args = vec!["compare", "--dem", dem, "--partial", "--out", out];
        args.extend(flows);
        run_in(d, &args)
    };
    let o = partial("sw", "cmp_partial");
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = |dir: &str| std::fs::read(d.join(dir).join("compare.csv")).unwrap();
    let summary = |dir: &str| -> serde_json::Value {
        serde_json::from_str(
            &std::fs::read_to_string(d.join(dir).join("compare_summary.json")).unwrap(),
        )
        .unwrap()
    };
    let mut args = vec!["compare", "--dem", "sw", "--out", "cmp_given"];
    args.extend(flows);
    assert!(run_in(d, &args).status.success());
    assert!(
        csv("cmp_partial") == csv("cmp_given"),
        "--partial changed compare.csv"
    );
    assert_eq!(summary("cmp_partial"), summary("cmp_given"));
    let recorded = std::fs::read_to_string(d.join("cmp_partial/params.toml")).unwrap();
    assert!(recorded.contains("partial = true"), "{recorded}");
    // A speed with one finished sequence has no bootstrap error: left out, and named.
    let tasks = d.join("running/tasks");
    std::fs::create_dir_all(&tasks).unwrap();
    for e in std::fs::read_dir(d.join("sw/tasks")).unwrap() {
        let f = e.unwrap().path();
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        let later_sequence_of_25 = name.starts_with("v0_2.500000e1_s00") && !name.contains("s000");
        if !later_sequence_of_25 {
            std::fs::copy(&f, tasks.join(&name)).unwrap();
        }
    }
    let o = partial("running", "cmp_running");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("leaves out v0 = 25 m/s (1 sequence)"),
        "{}",
        stderr(&o)
    );
    let s = summary("cmp_running");
    assert!(
        !s["mu_star_dem_speeds"]
            .as_object()
            .unwrap()
            .contains_key("v0=25.00"),
        "{s}"
    );
}

/// A sweep that cannot determine the laws' errors is refused, not reported with a vanishing
/// error (issue 24: one sequence per speed gave `m_r^a = 0.9692 ± 0.0000`).
#[test]
fn analyze_refuses_what_the_data_cannot_determine() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = run_in(
        d,
        &[
            "dem",
            "sweep",
            "--particles",
            "60",
            "--v0",
            "25,60",
            "--samples",
            "1",
            "--impacts",
            "2",
            "--out",
            "one",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_refused(
        d,
        &["analyze", "one", "--out", "o"],
        &["SWEEP_DIR", "one sequence per speed", "--sequences >= 2"],
        Some(&d.join("o")),
    );
    let o = run_in(
        d,
        &[
            "dem",
            "sweep",
            "--particles",
            "60",
            "--v0",
            "25",
            "--samples",
            "2",
            "--impacts",
            "2",
            "--out",
            "short",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_refused(
        d,
        &["analyze", "short", "--out", "o"],
        &["SWEEP_DIR", "2 impacts", "--impacts >= 3"],
        Some(&d.join("o")),
    );
}

#[test]
fn bad_input_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("empty")).unwrap();
    let out = d.join("o");
    assert_refused(
        d,
        &["analyze", "empty", "--out", "o"],
        &["SWEEP_DIR", "sequences.csv"],
        Some(&out),
    );
    assert_refused(
        d,
        &["analyze", "empty", "--partial", "--out", "o"],
        &["SWEEP_DIR", "tasks"],
        Some(&out),
    );
    assert_refused(
        d,
        &["analyze", "empty", "--bootstrap", "1", "--out", "o"],
        &["--bootstrap", "1"],
        Some(&out),
    );
    assert_refused(
        d,
        &["compare", "--dem", "empty", "--out", "o"],
        &["--dem", "sequences.csv"],
        Some(&out),
    );
    assert_refused(
        d,
        &["compare", "--dem", "empty", "--window", "1.5", "--out", "o"],
        &["--window", "1.5"],
        Some(&out),
    );
    assert_refused(
        d,
        &[
            "compare",
            "--dem",
            "empty",
            "--grid-step",
            "0",
            "--out",
            "o",
        ],
        &["--grid-step", "0"],
        Some(&out),
    );
    // issue 24: 1e-9 was accepted and grew to 8.8 GB.
    assert_refused(
        d,
        &[
            "compare",
            "--dem",
            "empty",
            "--grid-step",
            "1e-9",
            "--out",
            "o",
        ],
        &["--grid-step", "1e-4"],
        Some(&out),
    );
}
