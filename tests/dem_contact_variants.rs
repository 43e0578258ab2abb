//! The contact and breaking variants of issue 22, each a field of the parameter file:
//! the Cundall–Strack tangential spring against the analytic loading of a sphere dragged
//! along the wall (stick below `μ F_n`, slip at it), the energy balance of an impact with
//! every variant, the variants' fields parsed, recorded and refused out of range, and the
//! healed residue of a sequence.

mod dem_common;

use attrition::dem::dynamics::world::DemWorld;
use attrition::dem::impact::specimen::Specimen;
use attrition::dem::impact::{impact, ImpactParams};
use attrition::dem::params::DemParams;
use attrition::dem::sequence::{run_sequence, SequenceParams};
use attrition::dem::solid::sample::Sample;
use attrition::math::Vec3;
use std::sync::OnceLock;

fn sample() -> &'static Sample {
    static S: OnceLock<Sample> = OnceLock::new();
    S.get_or_init(|| dem_common::packed(300, 2))
}

/// A sphere held at a fixed overlap `δ` with the wall and dragged along `x` at a constant
/// speed `v` (a driven particle: its velocity is imposed). With the spring law the wall's
/// tangential force grows as `F_t = −(k_t v t + c_t v)` (`k_t = κ_t 2E*√(rδ)`,
/// `c_t = 2γ_t√(m k_n)`) until it reaches `μ F_n` (stick), then stays there (slip); the
/// viscous law gives `c_t v` at once and for ever (so `μ F_n` is never reached at this speed).
#[test]
fn dragged_sphere_sticks_then_slips_at_mu_times_the_normal_force() {
    let r = 2.5e-4;
    let delta = 2e-6;
    let v = 0.05;
    for spring in [true, false] {
        let mut p = DemParams::default();
        p.contact.friction = 0.5;
        if spring {
            p.contact.tangential =
                attrition::dem::dynamics::contact::tangential::Tangential::Spring;
        }
        p.time.dt = Some(1e-8);
        let s = dem_common::spheres(&[[0.0, 0.0, r - delta]], &[r]);
        let mut w = DemWorld::from_sample(&s, &p).unwrap();
        w.particles.driven[0] = true;
        w.particles.velocity[0] = Vec3::new(v, 0.0, 0.0);
        let e = p.wall_effective_modulus();
        let m = w.particles.mass[0];
        let k_n = 2.0 * e * (r * delta).sqrt();
        let f_n = 4.0 / 3.0 * e * (r * delta).sqrt() * delta;
        let c_t = 2.0 * p.contact.damping_tangential * (m * k_n).sqrt();
        let k_t = p.tangential_stiffness_ratio() * k_n;
        let cap = 0.5 * f_n;
        let (mut stuck, mut slipped) = (0, 0);
        for n in 1..=4000u32 {
            w.step();
            let f = w.particles.force[0];
            assert!(
                (f.z - f_n).abs() < 1e-9 * f_n,
                "normal force {} vs {f_n}",
                f.z
            );
            let expected = if spring {
                (k_t * v * n as f64 * 1e-8 + c_t * v).min(cap)
            } else {
                c_t * v
            };
            assert!(
                (f.x + expected).abs() < 1e-9 * cap,
                "spring {spring}, step {n}: F_t = {} vs {}",
                f.x,
                -expected
            );
            if expected < cap {
                stuck += 1
            } else {
                slipped += 1
            }
        }
        if spring {
            assert!(
                stuck > 100 && slipped > 100,
                "{stuck} stuck, {slipped} slipped"
            );
        } else {
            assert_eq!(slipped, 0);
        }
    }
}

fn variant(text: &str) -> DemParams {
    DemParams::from_toml_str(text).unwrap_or_else(|e| panic!("{text}: {e}"))
}

/// The energy balance closes with every variant as with the default law, with the bounds of
/// `dem_impact_balance` (below 4e-3 of the initial energy at a quarter of the critical step
/// with breaking, and below 4e-3/2.2 at half that step). Measured on this scene (seed 3),
/// `dt = 0.25 / 0.125 dt_crit`, 40 m/s: viscous (the default) 1.27e-3 / 3.7e-4, spring
/// 1.33e-3 / 3.5e-4, rate 1.19e-3 / 4.2e-4, wall modulus 2.06e-3 / 5.3e-4, bonded Hertz
/// 1.44e-3 / 4.3e-4; 80 m/s: never 2.1e-5 / 5.1e-7, offset 6.0e-5 / 3.5e-5, threshold (f = 3)
/// 1.94e-3 / 9.9e-4.
#[test]
fn energy_balance_closes_with_every_variant() {
    // The break rules that spare compressed beams break nothing at 40 m/s on this scene
    // (all 22 beams broken there are compressed): they are tested at 80 m/s.
    for (text, v0) in [
        ("[contact]\ntangential = \"spring\"", 40.0),
        ("[contact]\ndamping = \"rate\"", 40.0),
        ("[wall]\nhertz_modulus = \"wall\"", 40.0),
        ("[beam]\ncompressed_bending = \"never\"", 80.0),
        ("[beam]\ncompressed_bending = \"offset\"", 80.0),
        ("[beam]\ncompressed_bending = \"threshold\"", 80.0),
        ("[contact]\nbonded_hertz = true", 40.0),
    ] {
        let mut errs = Vec::new();
        for fraction in [0.25, 0.125] {
            let mut p = variant(text);
            if !text.contains("compressed_bending") {
                // The contact variants on the rule they were measured with (dem_common::stock).
                p.beam.compressed_bending = attrition::dem::params::CompressedBending::Breaks;
            }
            p.time.dt_fraction = fraction;
            let r = impact(
                sample(),
                &p,
                &ImpactParams {
                    v0,
                    ..ImpactParams::default()
                },
                3,
            )
            .unwrap();
            assert!(r.broken_beams > 10, "{text}: {} broken", r.broken_beams);
            let e = &r.energies;
            let sum = e.final_kinetic
                + e.elastic_left
                + e.broken_beams
                + e.dissipated_damping
                + e.dissipated_friction
                + e.dissipated_beam_damping
                + e.balance_error
                - e.contact_at_break;
            assert!(
                (sum - e.initial_total).abs() < 1e-12 * e.initial_total,
                "{text}"
            );
            assert!(e.dissipated_friction.is_finite() && e.dissipated_damping >= 0.0);
            eprintln!(
                "{text:?} dt {fraction}: broken {}, m_1st {:.4}, balance {:.2e}",
                r.broken_beams, r.m_1st, e.balance_error_relative
            );
            errs.push(e.balance_error_relative.abs());
        }
        assert!(errs[0] < 4e-3, "{text}: balance error {:e} of E_0", errs[0]);
        // At half the step the error falls below the bound / 2.2 (the ratio itself is not
        // clean where the set of broken beams changes with the step, each break adding a
        // small first-order term: never 2.1e-5 -> 5.1e-7 with 13 -> 14 breaks, offset
        // 6.0e-5 -> 3.5e-5 with 24 -> 22).
        assert!(
            errs[1] < 4e-3 / 2.2,
            "{text}: halving dt: {:e} -> {:e}",
            errs[0],
            errs[1]
        );
    }
}

/// Each field is parsed, recorded in the resolved parameters (`params.toml` is their TOML),
/// and refused with its name when out of range.
#[test]
fn variant_fields_are_parsed_recorded_and_refused() {
    let p = variant(
        "[beam]\ncompressed_bending = \"offset\"\n[contact]\ntangential = \"spring\"\n\
         damping = \"rate\"\ntangential_stiffness_ratio = 0.4\nbonded_hertz = true\n[wall]\nhertz_modulus = \"wall\"\n\
         [sequence]\nresidue = \"healed\"",
    );
    let q =
        variant("[beam]\ncompressed_bending = \"threshold\"\ncompressed_threshold_factor = 2.5");
    let text_q = toml::to_string(&q).unwrap();
    for field in [
        "compressed_bending = \"threshold\"",
        "compressed_threshold_factor = 2.5",
    ] {
        assert!(text_q.contains(field), "{field} not recorded in\n{text_q}");
    }
    let text = toml::to_string(&p).unwrap();
    for field in [
        "compressed_bending = \"offset\"",
        "tangential = \"spring\"",
        "damping = \"rate\"",
        "tangential_stiffness_ratio = 0.4",
        "hertz_modulus = \"wall\"",
        "residue = \"healed\"",
        "bonded_hertz = true",
    ] {
        assert!(text.contains(field), "{field} not recorded in\n{text}");
    }
    assert_eq!(DemParams::from_toml_str(&text).unwrap(), p);
    assert_eq!(p.wall_effective_modulus(), 7e10);
    let bad = |text: &str, field: &str| {
        let e = DemParams::from_toml_str(text).unwrap_err().to_string();
        assert!(e.contains(field), "{text}: {e}");
    };
    bad(
        "[contact]\ntangential_stiffness_ratio = 0",
        "contact.tangential_stiffness_ratio",
    );
    bad("[contact]\ntangential = \"sticky\"", "tangential");
    bad(
        "[beam]\ncompressed_bending = \"sometimes\"",
        "compressed_bending",
    );
    bad("[sequence]\nresidue = \"new\"", "residue");
    bad(
        "[beam]\ncompressed_bending = \"threshold\"\ncompressed_threshold_factor = 0.5",
        "beam.compressed_threshold_factor",
    );
    bad("[contact]\nbonded_hertz = 2", "bonded_hertz");
    bad(
        "[beam]\ncompression_breaks = true\ncompressed_bending = \"never\"",
        "beam.compressed_bending",
    );
    // Rates are not bounded by 1 (a ratio is).
    assert!(DemParams::from_toml_str("[contact]\ndamping = \"rate\"\ndamping_normal = 5").is_ok());
    assert!(DemParams::from_toml_str("[contact]\ndamping_normal = 5").is_err());
}

/// A healed residue carries every beam of the initial sample between its particles; a
/// damaged one keeps the broken ones broken.
#[test]
fn healed_residue_restores_every_beam() {
    let ip = ImpactParams {
        v0: 60.0,
        ..ImpactParams::default()
    };
    let sp = SequenceParams { impacts: 3 };
    for healed in [false, true] {
        let mut p = dem_common::stock();
        if healed {
            p.sequence.residue = attrition::dem::params::ResidueBeams::Healed;
        }
        let spec = Specimen::new(sample(), &p).unwrap();
        let mut last = None;
        let res = run_sequence(&spec, &ip, &sp, 0, 7, |_, s| last = Some(s.clone())).unwrap();
        let residue = last.unwrap();
        let broken_in_run: u32 = res.rows.iter().map(|r| r.broken_beams).sum();
        assert!(broken_in_run > 0);
        if healed {
            assert!(residue.broken.is_empty());
        } else {
            assert!(!residue.broken.is_empty());
        }
    }
}

/// Every variant file of validation/dem/variants parses, and names its break rule and its
/// residue, so it means the same model whatever the defaults are.
#[test]
fn every_variant_file_parses_and_names_its_rule_and_residue() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("validation/dem/variants");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let path = e.unwrap().path();
        if path.extension().and_then(|x| x.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        DemParams::from_toml_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for key in ["compressed_bending", "residue"] {
            assert!(text.contains(key), "{} does not name {key}", path.display());
        }
        n += 1;
    }
    assert!(n >= 10, "{n} variant files");
}
