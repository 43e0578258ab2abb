//! A packed and bonded sample has the properties docs/dem.md §1–2 asks for:
//! solid fraction 0.65 ± 0.01 (spheres confined by the walls, so `Σ V_i / V_box` counts no
//! volume outside the box; net of overlap lenses and wall caps too), every centre inside the
//! box, bounded overlaps, diameters in `⟨d⟩(1 ± spread/2)`, beams per particle in the Delaunay
//! range of a dense packing, and bitwise the same sample at 1 and 2 threads.
#![allow(clippy::needless_range_loop)] // x, y, z indexed together with the box sides

use attrition::dem::solid::measure::solid_fraction_grid;
use attrition::dem::solid::pack::{pack, pack_sample, PackParams};
use attrition::math::Vec3;
use attrition::shape::intact::outer_layer;

fn params(n: usize, seed: u64) -> PackParams {
    PackParams {
        particles: n,
        seed,
        ..PackParams::default()
    }
}

#[test]
fn packing_has_the_target_solid_fraction_and_small_overlaps() {
    let p = params(1500, 3);
    let (s, rep) = pack_sample(&p).unwrap();
    assert_eq!(s.len(), 1500);
    s.validate().unwrap();
    let st = rep.pack.stats;
    // Nominal: fixed by the choice of the box, up to rounding.
    assert!((st.solid_fraction - 0.65).abs() < 1e-12, "{st:?}");
    // Net of the doubly counted lenses and wall caps: the real union volume inside the box.
    assert!((st.solid_fraction_net - 0.65).abs() < 0.01, "{st:?}");
    // Overlaps: measured 1.6 % mean, 3.3 % max of <d> at N = 1500–2000 (RESULTS.md); the
    // bound leaves room for other seeds but catches a failed relaxation (≈ 10 % and more).
    assert!(st.overlap_mean < 0.025, "{st:?}");
    assert!(st.overlap_max < 0.05, "{st:?}");
    assert!(st.wall_penetration_max < 0.05, "{st:?}");
    assert!(rep.pack.converged);

    // Every centre inside the box, and every sphere inside it up to the wall penetration.
    let d = p.mean_diameter;
    for (x, r) in s.positions.iter().zip(&s.radii) {
        for k in 0..3 {
            assert!(x[k] > 0.0 && x[k] < s.box_sides[k]);
            assert!(x[k] - r > -0.05 * d && x[k] + r < s.box_sides[k] + 0.05 * d);
        }
        // Diameters uniform in <d>(1 ± 0.025).
        assert!(2.0 * r >= 0.975 * d && 2.0 * r <= 1.025 * d);
    }
    // Box shape 1.4 : 1.2 : 1.0 along x, y, z.
    let b = s.box_sides;
    assert!((b[0] / b[2] - 1.4).abs() < 1e-12 && (b[1] / b[2] - 1.2).abs() < 1e-12);

    // The union volume counted on a grid agrees with the lens-corrected value (grid error
    // ≈ 1e-3 at h = <d>/25; triple overlaps are of order overlap³, negligible).
    let xs: Vec<Vec3> = s.positions.iter().map(|p| Vec3::from(*p)).collect();
    let hi = Vec3::new(b[0], b[1], b[2]);
    let grid = solid_fraction_grid(&xs, &s.radii, b, Vec3::zeros(), hi, d / 25.0);
    assert!(
        (grid - st.solid_fraction_net).abs() < 3e-3,
        "grid {grid} vs {st:?}"
    );

    // Outer layer: centre within one mean diameter of a face.
    assert_eq!(s.outer, outer_layer(&xs, Vec3::zeros(), hi, d));

    // Beams: Delaunay edges of a dense packing ≈ 7 per particle, fewer after the sliver
    // cutoff and at the surface; interior particles below the Poisson value 7.77.
    let bs = &rep.beams;
    assert!(
        bs.beams_per_particle > 6.0 && bs.beams_per_particle < 7.2,
        "{bs:?}"
    );
    assert!(
        bs.interior_beams_per_particle > 6.8 && bs.interior_beams_per_particle < 7.77,
        "{bs:?}"
    );
    assert!(bs.length_ratio_max <= p.beam_cutoff);
    assert_eq!(bs.beams, s.beams.len());
}

#[test]
fn same_seed_gives_identical_bytes_at_any_thread_count() {
    let p = params(800, 9);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| pack_sample(&p).unwrap().0.to_json().unwrap())
    };
    let one = run(1);
    let two = run(2);
    assert!(one == two, "1 and 2 threads differ");
    let other = pack_sample(&params(800, 10)).unwrap().0.to_json().unwrap();
    assert!(one != other, "another seed gave the same sample");
}

#[test]
fn small_and_odd_boxes_pack() {
    // A cube and an elongated box, few particles: still inside, still the solid fraction.
    // (A plate two diameters thick cannot hold 0.65 without ~4 % overlaps: the walls thin the
    // packing; RESULTS.md.)
    for sides in [[1.0, 1.0, 1.0], [2.0, 1.5, 1.0]] {
        let p = PackParams {
            particles: 300,
            sides,
            ..PackParams::default()
        };
        let k = pack(&p).unwrap();
        assert!(
            (k.info.stats.solid_fraction_net - 0.65).abs() < 0.01,
            "{sides:?} {:?}",
            k.info
        );
        for x in &k.positions {
            for a in 0..3 {
                assert!(x[a] > 0.0 && x[a] < k.box_sides[a]);
            }
        }
    }
}

/// `extra_beam_reach` (issue 22's denser network): every pair within `λ (r_i + r_j)` gets a
/// beam, on top of the Delaunay beams, which all stay; the list stays sorted and valid; 1.63
/// gives the paper's 8.75 beams per particle within 3 % (measured at N = 2,000, seed 1:
/// 8.53 at 1.62, 8.88 at 1.64; N = 600 here has more surface, hence fewer). Out of range is
/// refused by name.
#[test]
fn extra_beams_bond_every_pair_within_the_reach() {
    let base = params(600, 2);
    let (s0, r0) = pack_sample(&base).unwrap();
    let dense = PackParams {
        extra_beam_reach: 1.63,
        ..base.clone()
    };
    let (s1, r1) = pack_sample(&dense).unwrap();
    s1.validate().unwrap();
    assert_eq!(s0.positions, s1.positions);
    assert!(s0.beams.iter().all(|b| s1.beams.binary_search(b).is_ok()));
    assert_eq!(r1.beams.extra_beams, s1.beams.len() - s0.beams.len());
    assert_eq!(r0.beams.extra_beams, 0);
    let lambda = |i: usize, j: usize| {
        (Vec3::from(s1.positions[i]) - Vec3::from(s1.positions[j])).norm()
            / (s1.radii[i] + s1.radii[j])
    };
    // Every pair within the reach is bonded (brute force over all pairs).
    for i in 0..s1.len() {
        for j in i + 1..s1.len() {
            if lambda(i, j) <= 1.63 {
                assert!(
                    s1.beams.binary_search(&[i as u32, j as u32]).is_ok(),
                    "pair ({i}, {j}) at {} (r_i + r_j) has no beam",
                    lambda(i, j)
                );
            }
        }
    }
    let per = r1.beams.beams_per_particle;
    assert!(
        per > r0.beams.beams_per_particle + 1.0 && per < 9.0,
        "{per}"
    );
    for bad in [0.5, 2.5, f64::NAN] {
        let e = PackParams {
            extra_beam_reach: bad,
            ..base.clone()
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(e.contains("--extra-beam-reach"), "{e}");
    }
}
