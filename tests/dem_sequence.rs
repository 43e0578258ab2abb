//! Impact sequences (docs/dem.md §7): the residue is cut in its reference configuration with
//! exactly its intact beams, starts at rest without elastic energy and breaks nothing when
//! left alone; `m_r` and `S/S0` never increase and `μ = 1 − m_r`; a destroyed residue ends the
//! sequence by name; a gentle sequence keeps the initial cuboid's descriptors.

mod dem_common;

use attrition::dem::dynamics::world::DemWorld;
use attrition::dem::impact::fragments::fragments_of;
use attrition::dem::impact::specimen::Specimen;
use attrition::dem::impact::{impact_outcome, ImpactParams};
use attrition::dem::params::DemParams;
use attrition::dem::sequence::{run_sequence, SequenceEnd, SequenceParams};
use std::collections::BTreeSet;

/// One impact that breaks beams, and the residue cut from it with the world it came from.
fn hit(
    sample: &attrition::dem::solid::sample::Sample,
    dem: &DemParams,
    v0: f64,
) -> (attrition::dem::solid::sample::Sample, DemWorld) {
    let spec = Specimen::new(sample, dem).unwrap();
    let ip = ImpactParams {
        v0,
        ..ImpactParams::default()
    };
    let (r, w) = impact_outcome(&spec, &ip, 3, |_| {}).unwrap();
    assert!(
        r.broken_beams > 0 && r.n_fragments > 1,
        "the impact must break: {r:?}"
    );
    let keep = fragments_of(&w).largest();
    (sample.residue(&keep, &w.bonds.broken), w)
}

#[test]
fn the_residue_keeps_exactly_its_intact_beams_and_rests_without_energy() {
    let sample = dem_common::packed(400, 5);
    let dem = DemParams::default();
    let (res, w) = hit(&sample, &dem, 80.0);
    let keep = fragments_of(&w).largest();
    // Its beams: exactly those of the world between two kept particles, renumbered; the
    // broken ones among them marked broken, the intact ones exactly the world's intact ones.
    let pos: std::collections::HashMap<u32, u32> = keep
        .iter()
        .enumerate()
        .map(|(k, &i)| (i, k as u32))
        .collect();
    let mut intact_world = BTreeSet::new();
    let mut broken_world = BTreeSet::new();
    for (b, &[i, j]) in w.bonds.pairs.iter().enumerate() {
        if let (Some(&a), Some(&c)) = (pos.get(&i), pos.get(&j)) {
            if w.bonds.broken[b] {
                broken_world.insert([a, c]);
            } else {
                intact_world.insert([a, c]);
            }
        }
        // No intact beam leaves the largest fragment (it is a connected component).
        if !w.bonds.broken[b] {
            assert_eq!(pos.contains_key(&i), pos.contains_key(&j));
        }
    }
    let broken_res: BTreeSet<[u32; 2]> =
        res.broken.iter().map(|&b| res.beams[b as usize]).collect();
    let intact_res: BTreeSet<[u32; 2]> = res
        .beams
        .iter()
        .enumerate()
        .filter(|(b, _)| !res.broken.contains(&(*b as u32)))
        .map(|(_, p)| *p)
        .collect();
    assert_eq!(intact_res, intact_world);
    assert_eq!(broken_res, broken_world);
    assert!(
        !res.broken.is_empty(),
        "some beams inside the residue broke"
    );
    // Reference positions: the initial sample's.
    for (k, &i) in keep.iter().enumerate() {
        assert_eq!(res.positions[k], sample.positions[i as usize]);
        assert_eq!(res.radii[k], sample.radii[i as usize]);
        assert_eq!(res.outer[k], sample.outer[i as usize]);
    }
    // At rest, no elastic energy beyond what the packing itself holds at rest (the Hertz energy
    // of its few unbonded overlapping pairs), and it breaks nothing when left alone.
    let mut free = dem.clone();
    free.wall.enabled = false;
    let e_pack = DemWorld::from_sample(&sample, &free).unwrap().energies();
    let mut rw = DemWorld::from_sample(&res, &free).unwrap();
    let e = rw.energies();
    assert_eq!(e.kinetic_translational + e.kinetic_rotational, 0.0);
    // Energy of the impact that made it, for scale: ½ M v0².
    let e_impact = 0.5 * sample.total_mass() * 80.0f64.powi(2);
    // The beams at their rest state: zero to the rounding of the rest lengths and frames.
    assert!(
        e.beam < 1e-20 * e_impact,
        "{} J in the beams at rest",
        e.beam
    );
    assert!(
        e.contact <= e_pack.contact * (1.0 + 1e-12),
        "{} vs {}",
        e.contact,
        e_pack.contact
    );
    assert!(e.contact < 1e-9 * e_impact, "{} J at rest", e.contact);
    let broken0 = rw.bonds.broken_count();
    assert_eq!(broken0, res.broken.len());
    for _ in 0..2000 {
        rw.step();
    }
    assert_eq!(
        rw.bonds.broken_count(),
        broken0,
        "the residue broke a beam at rest"
    );
    let k = rw.energies();
    assert!(
        k.kinetic_translational + k.kinetic_rotational < 1e-9 * e_impact,
        "the residue at rest moved: {k:?}"
    );
}

#[test]
fn mass_and_intact_surface_never_increase_and_mu_is_one_minus_m_r_old_model() {
    // The model before issue 22 (`stock.toml`): its damaged residue abrades at 60 m/s, where
    // today's healed `offset` body (first crack near 70 m/s) keeps its mass.
    let sample = dem_common::packed(300, 2);
    let dem = dem_common::stock();
    let spec = Specimen::new(&sample, &dem).unwrap();
    let ip = ImpactParams {
        v0: 60.0,
        ..ImpactParams::default()
    };
    let r = run_sequence(&spec, &ip, &SequenceParams { impacts: 12 }, 0, 7, |_, _| {}).unwrap();
    let rows = &r.rows;
    assert_eq!(rows[0].impact, 0);
    assert_eq!((rows[0].m_r, rows[0].shape.s_over_s0), (1.0, 1.0));
    assert!(
        rows.last().unwrap().m_r < 0.95,
        "60 m/s abrades: {:?}",
        rows.last()
    );
    for w in rows.windows(2) {
        assert!(w[1].m_r <= w[0].m_r && w[1].shape.s_over_s0 <= w[0].shape.s_over_s0);
        assert!(w[1].particles <= w[0].particles);
        assert_eq!(w[1].impact, w[0].impact + 1);
    }
    for row in rows {
        assert_eq!(row.mu, 1.0 - row.m_r);
        assert!(row.c_over_a() <= row.b_over_a() && row.b_over_a() <= 1.0);
    }
    // The other readings of S/S0 (issue 23): 1 on the intact body; never increasing (beams
    // never heal, particles never come back); a damaged particle is gone before it detaches,
    // so `undamaged` never exceeds `detached`.
    let read = |r: &attrition::dem::sequence::SequenceRow| {
        (
            r.s_over_s0_undamaged.unwrap(),
            r.s_over_s0_first_layer.unwrap(),
        )
    };
    assert_eq!(read(&rows[0]), (1.0, 1.0));
    for w in rows.windows(2) {
        let (a, b) = (read(&w[0]), read(&w[1]));
        assert!(b.0 <= a.0 && b.1 <= a.1, "{a:?} -> {b:?}");
    }
    for row in rows {
        assert!(row.s_over_s0_undamaged.unwrap() <= row.shape.s_over_s0);
    }
    let last = read(rows.last().unwrap());
    assert!(
        last.0 < rows.last().unwrap().shape.s_over_s0,
        "60 m/s damages beams it does not detach"
    );
    assert_eq!(r.costs.len(), rows.len() - 1);
    // The comparator's one series type reads the same rows.
    let s = attrition::series::ShapeSeries::from_sequence("v0=60", rows);
    assert_eq!((s.model.as_str(), s.rows.len()), ("dem", rows.len()));
    for (a, b) in s.rows.iter().zip(rows) {
        assert_eq!((a.mu, a.shape), (b.mu, b.shape));
        assert!(a.shape.c_over_a.is_some());
    }
}

#[test]
fn a_residue_of_one_particle_ends_the_sequence_as_destroyed() {
    // A 2 x 2 x 3 block hit far above its fragmentation speed falls apart at once.
    let sample = dem_common::block(2, 2, 3, 1);
    let dem = DemParams::default();
    let spec = Specimen::new(&sample, &dem).unwrap();
    let ip = ImpactParams {
        v0: 400.0,
        ..ImpactParams::default()
    };
    let r = run_sequence(&spec, &ip, &SequenceParams { impacts: 50 }, 0, 1, |_, _| {}).unwrap();
    assert_eq!(r.end, SequenceEnd::Destroyed);
    let last = r.rows.last().unwrap();
    assert_eq!(last.particles, 1);
    assert!(r.rows.len() < 51);
}

#[test]
fn a_gentle_sequence_keeps_the_initial_cuboid() {
    // Below the onset of damage (v_a ≈ 15 m/s at 2,000 particles) nothing breaks: the
    // descriptors stay at the packed cuboid's, which are the box's 1 : 1.2/1.4 : 1/1.4 to the
    // packing's resolution (a particle diameter over the box).
    let sample = dem_common::packed(400, 4);
    let dem = DemParams::default();
    let spec = Specimen::new(&sample, &dem).unwrap();
    let ip = ImpactParams {
        v0: 2.0,
        ..ImpactParams::default()
    };
    let r = run_sequence(&spec, &ip, &SequenceParams { impacts: 5 }, 0, 11, |_, _| {}).unwrap();
    assert_eq!(r.end, SequenceEnd::Completed);
    let d = sample.mean_diameter();
    let a0 = sample.box_sides[0];
    for row in &r.rows {
        assert_eq!(
            (row.m_r, row.shape.s_over_s0, row.broken_beams),
            (1.0, 1.0, 0)
        );
        assert_eq!(row.c_over_a(), r.rows[0].c_over_a());
        assert!(
            (row.c_over_a() - 1.0 / 1.4).abs() < 2.0 * d / a0,
            "{}",
            row.c_over_a()
        );
        assert!(
            (row.b_over_a() - 1.2 / 1.4).abs() < 2.0 * d / a0,
            "{}",
            row.b_over_a()
        );
    }
}

/// A sequence resumed from its checkpoint (written to JSON and read back, as `dem sweep` does
/// after a kill) gives the rows of the uninterrupted sequence, bit for bit; a checkpoint of
/// another sequence is refused.
#[test]
fn a_sequence_resumed_from_its_checkpoint_is_the_uninterrupted_one() {
    use attrition::dem::sequence::{run_sequence_from, SequenceState};
    let sample = dem_common::packed(300, 2);
    let dem = DemParams::default();
    let spec = Specimen::new(&sample, &dem).unwrap();
    let ip = ImpactParams {
        v0: 60.0,
        ..ImpactParams::default()
    };
    let sp = SequenceParams { impacts: 8 };
    let mut saved: Vec<String> = Vec::new();
    let whole = run_sequence_from(
        &spec,
        &ip,
        &sp,
        0,
        7,
        None,
        |_, _| {},
        |v| saved.push(serde_json::to_string(&v).unwrap()),
    )
    .unwrap();
    assert_eq!(
        saved.len(),
        7,
        "a checkpoint after every impact but the last"
    );
    let state: SequenceState = serde_json::from_str(&saved[3]).unwrap();
    assert_eq!(state.rows.len(), 5, "impacts 0..=4");
    assert!(
        state.rows.last().unwrap().m_r < 1.0,
        "the checkpoint should hold a damaged residue"
    );
    let resumed = run_sequence_from(
        &spec,
        &ip,
        &sp,
        0,
        7,
        Some(state.clone()),
        |_, _| {},
        |_| {},
    )
    .unwrap();
    assert_eq!(resumed.rows, whole.rows);
    assert_eq!(resumed.end, whole.end);
    assert_eq!(resumed.costs.len(), whole.costs.len());
    // Another seed's checkpoint: refused by name.
    let e = run_sequence_from(&spec, &ip, &sp, 0, 8, Some(state), |_, _| {}, |_| {}).unwrap_err();
    assert!(e.to_string().contains("sequence checkpoint"), "{e}");
}
