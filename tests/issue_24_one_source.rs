//! Issue 24 item 5, one source per decision: one log-spaced speed grid for `dem phases` and
//! `dem sweep` (ends exact, equal ratios between neighbours), one rule for an impact speed
//! (finite, `>= V0_MIN` = 1e-3 m/s) whichever flag gives it, and each `--samples` under the
//! name of what it counts (`dem phases --orientations`, `dem sweep --sequences`), the old name
//! kept as an alias.

mod util;

use attrition::dem::impact::phase_sweep::PhasesParams;
use attrition::dem::impact::{check_v0, V0_MIN};
use util::{assert_refused, run_in, stderr};

#[test]
fn phases_and_sweeps_share_one_log_grid() {
    let p = PhasesParams {
        v0_min: 17.37,
        v0_max: 104.2,
        velocities: 8,
        ..PhasesParams::default()
    };
    let g = p.grid();
    assert_eq!(g, attrition::sweep::log_speeds(17.37, 104.2, 8));
    // The speeds of the committed 2,000-particle sweep (validation/dem/sequences/n2000/run,
    // written by `dem sweep --v0-min 17.37 --v0-max 104.2 --velocities 8`), bit for bit.
    let committed = [
        17.37,
        22.43635875231176,
        28.98043719415294,
        37.433246153532224,
        48.35151064848838,
        62.45433731293654,
        80.67057671795824,
        104.2,
    ];
    assert_eq!(g, committed);
    let ratio = g[1] / g[0];
    assert!(g.windows(2).all(|w| (w[1] / w[0] - ratio).abs() < 1e-12));
}

#[test]
fn one_rule_for_an_impact_speed() {
    assert!(check_v0("v0", V0_MIN).is_ok());
    for bad in [0.0, -1.0, 0.5 * V0_MIN, f64::NAN, f64::INFINITY] {
        let e = check_v0("--v0", bad).unwrap_err();
        assert_eq!(e.field, "--v0");
        assert!(e.allowed.contains(">= 0.001 m/s"), "{e}");
    }
    let d = tempfile::tempdir().unwrap();
    let d = d.path();
    // The same bound, up front, by each flag that gives a speed.
    for (args, flag) in [
        (
            &["dem", "sweep", "--particles", "20", "--v0", "20,0.0005"][..],
            "--v0",
        ),
        (
            &["dem", "sweep", "--particles", "20", "--v0-min", "0.0005"][..],
            "--v0-min",
        ),
        (
            &["dem", "phases", "--particles", "20", "--v0-min", "0.0005"][..],
            "--v0-min",
        ),
    ] {
        let mut a = args.to_vec();
        a.extend(["--out", "o"]);
        assert_refused(d, &a, &[flag, "0.0005", ">= 0.001 m/s"], Some(&d.join("o")));
    }
}

#[test]
fn samples_has_a_name_per_command_and_the_old_one_still_works() {
    let d = tempfile::tempdir().unwrap();
    let d = d.path();
    for (cmd, name) in [("phases", "--orientations"), ("sweep", "--sequences")] {
        for flag in [name, "--samples"] {
            assert_refused(
                d,
                &["dem", cmd, "--particles", "20", flag, "0", "--out", "o"],
                &[name, "= 0"],
                Some(&d.join("o")),
            );
        }
        let o = run_in(d, &["dem", cmd, "--help"]);
        let help = util::stdout(&o);
        assert!(
            help.contains(name) && help.contains("--samples"),
            "{}",
            stderr(&o)
        );
    }
}
