//! Issue 33: today's model is pinned, the paper's numbers have one source, flags mean one thing.
//!
//! * The default DEM parameters are today's model (docs/dem.md): the `paper` solid, the
//!   `offset` bending rule, the `healed` residue; the model before issue 22 is
//!   `validation/dem/variants/stock.toml` and differs from it in exactly those two fields.
//! * Every DEM command records the default model in its `params.toml` and says so in its
//!   `--preset` help.
//! * The defaults that quote the paper are `attrition::paper`'s numbers.
//! * `--particles` is checked once: every command refuses the same range with the same words.
//! * `--orientations` and `--sequences` are counts, `dem onset --sweep` a directory; the old
//!   spellings are aliases.

mod dem_common;
mod util;

use attrition::dem::params::{
    CompressedBending, ContactDamping, DemParams, Precision, Preset, ResidueBeams, Tangential,
    WallModulus,
};
use attrition::paper::{self, table1};
use std::path::Path;
use util::{assert_refused, run_in, stderr, stdout};

#[test]
fn the_default_parameters_are_todays_model() {
    let p = DemParams::default();
    p.validate().unwrap();
    assert_eq!(p.preset, Preset::Paper);
    // The `paper` solid: calibrated beams.
    assert_eq!(p.beam.modulus, 10.8e9);
    assert_eq!(p.beam.radius_factor, 0.62);
    // The breaking rule: `offset`, the axial term counting elongation only.
    assert_eq!(p.beam.compressed_bending, CompressedBending::Offset);
    assert!(!p.beam.compression_breaks);
    // The residue: `healed`.
    assert_eq!(p.sequence.residue, ResidueBeams::Healed);
    // The rest of the model as docs/dem.md §4–5 states it.
    assert_eq!(p.contact.tangential, Tangential::Viscous);
    assert_eq!(p.contact.damping, ContactDamping::Ratio);
    assert!(!p.contact.bonded_hertz);
    assert_eq!(p.wall.hertz_modulus, WallModulus::Combined);
    assert_eq!(p.time.dt, None);
    assert_eq!(p.time.dt_fraction, 0.5);
    assert_eq!(p.time.precision, Precision::F64);
    // Table 1, from the one source.
    assert_eq!(p.beam.strain_threshold, table1::STRAIN_THRESHOLD);
    assert_eq!(p.beam.bending_threshold_deg, table1::BENDING_THRESHOLD_DEG);
    assert_eq!(p.material.modulus, table1::PARTICLE_MODULUS);
    assert_eq!(p.wall.modulus, table1::WALL_MODULUS);
    assert_eq!(p.contact.friction, table1::FRICTION);
    assert_eq!(p.contact.damping_normal, table1::DAMPING_NORMAL);
    assert_eq!(p.contact.damping_tangential, table1::DAMPING_TANGENTIAL);
    // The other preset changes the beams' section only: it runs today's rule and residue too.
    let t = DemParams::preset("table1-beams").unwrap();
    assert_eq!(t.beam.compressed_bending, CompressedBending::Offset);
    assert_eq!(t.sequence.residue, ResidueBeams::Healed);
    assert_eq!(t.beam.modulus, table1::BEAM_MODULUS);
}

#[test]
fn the_old_model_is_stock_toml_and_differs_only_in_its_rule_and_residue() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("validation/dem/variants/stock.toml")).unwrap();
    let old = DemParams::from_toml_str(&text).unwrap();
    assert_eq!(old.beam.compressed_bending, CompressedBending::Breaks);
    assert_eq!(old.sequence.residue, ResidueBeams::Damaged);
    // The tests' helper for the old model is that file.
    assert_eq!(old, dem_common::stock());
    let mut back = old;
    back.beam.compressed_bending = CompressedBending::Offset;
    back.sequence.residue = ResidueBeams::Healed;
    assert_eq!(back, DemParams::default());
    // The default model's own variant file is the default.
    let text =
        std::fs::read_to_string(root.join("validation/dem/variants/offset_healed.toml")).unwrap();
    assert_eq!(
        DemParams::from_toml_str(&text).unwrap(),
        DemParams::default()
    );
}

#[test]
fn the_defaults_that_quote_the_paper_are_its_numbers() {
    use attrition::dem::sequence::SequenceParams;
    use attrition::dem::solid::pack::PackParams;
    assert_eq!(SequenceParams::default().impacts, paper::MAX_IMPACTS);
    let pack = PackParams::default();
    assert_eq!(pack.particles, table1::MEAN_PARTICLES);
    assert_eq!(pack.seed, attrition::DEFAULT_SEED);
    assert_eq!(pack.solid_fraction, table1::SOLID_FRACTION);
    assert_eq!(pack.mean_diameter, table1::MEAN_DIAMETER);
    assert_eq!(pack.spread, table1::DIAMETER_SPREAD);
    assert_eq!(pack.density, table1::DENSITY);
    // The packing's box is the paper's cuboid, longest side first.
    let mut sides = table1::SAMPLE_SIDES;
    sides.reverse();
    assert_eq!(pack.sides, sides);
    assert_eq!(attrition::compare::PAPER_MU_STAR, paper::MU_STAR);
    assert_eq!(
        attrition::analysis::scaling::AnalyzeParams::default().seed,
        attrition::DEFAULT_SEED
    );
}

#[test]
fn every_dem_command_records_and_documents_the_default_model() {
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(
        dir.path(),
        &[
            "dem",
            "impact",
            "--particles",
            "40",
            "--v0",
            "1",
            "--out",
            "o",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("o/params.toml")).unwrap();
    let recorded: toml::Table = text.parse().unwrap();
    let dem = recorded
        .get("dem")
        .and_then(|d| d.as_table())
        .unwrap_or(&recorded);
    assert_eq!(
        dem["beam"]["compressed_bending"].as_str(),
        Some("offset"),
        "{text}"
    );
    assert_eq!(
        dem["sequence"]["residue"].as_str(),
        Some("healed"),
        "{text}"
    );
    assert_eq!(dem["preset"].as_str(), Some("paper"), "{text}");
    // The five commands that take --preset say what the default model is.
    for cmd in [
        &["dem", "impact"][..],
        &["dem", "phases"],
        &["dem", "sequence"],
        &["dem", "sweep"],
        &["dem", "compress"],
    ] {
        let mut args = cmd.to_vec();
        args.push("--help");
        let h = stdout(&run_in(dir.path(), &args));
        assert!(
            h.contains("offset breaking rule") && h.contains("healed residue"),
            "{cmd:?} --help: {h}"
        );
        assert!(!h.contains("stretching and bending only"), "{cmd:?}: {h}");
    }
}

#[test]
fn every_command_checks_the_particle_range_the_same_way() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    for n in ["3", "10000001"] {
        for cmd in [
            vec!["dem", "pack", "--particles", n],
            vec!["dem", "impact", "--v0", "1", "--particles", n],
            vec!["dem", "compress", "--particles", n],
            vec!["dem", "sweep", "--v0", "20", "--particles", n],
            vec!["run", "--particles", n],
        ] {
            let mut args = cmd.clone();
            args.extend(["--out", o]);
            assert_refused(
                dir.path(),
                &args,
                &["--particles", n, "must be an integer from 4 to 10000000"],
                Some(&out),
            );
        }
    }
}

#[test]
fn counts_and_directories_have_one_name_each_and_the_old_spellings_are_aliases() {
    let dir = tempfile::tempdir().unwrap();
    for (cmd, flag, alias) in [
        (
            &["dem", "phases"][..],
            "--orientations <",
            "[alias: --samples]",
        ),
        (&["dem", "sweep"], "--sequences <", "[alias: --samples]"),
        (&["run"], "--sequences <", "[alias: --samples]"),
        (
            &["dem", "onset"],
            "--sweep <SWEEP_DIR>",
            "[alias: --sequences]",
        ),
    ] {
        let mut args = cmd.to_vec();
        args.push("--help");
        let h = stdout(&run_in(dir.path(), &args));
        let line = h
            .lines()
            .find(|l| l.trim_start().starts_with(flag))
            .unwrap_or_else(|| panic!("{cmd:?} --help has no {flag}: {h}"));
        assert!(line.contains(alias), "{cmd:?}: {line}");
    }
    // `dem onset` reads a sweep directory under either name: a missing one is refused by name.
    for name in ["--sweep", "--sequences"] {
        assert_refused(
            dir.path(),
            &[
                "dem", "onset", "--runs", "nope", name, "nowhere", "--out", "o",
            ],
            &["nope"],
            None,
        );
    }
}
