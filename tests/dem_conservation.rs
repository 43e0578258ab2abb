//! Conservation laws of the bonded sample in free flight (no wall).
//!
//! * Linear and angular momentum: every internal interaction (beam, Hertz pair with its
//!   lever arms, axial beam damping, friction) is an action–reaction pair with zero net moment,
//!   so `P` and `L` are conserved to round-off even with damping and breaking: the bound is
//!   1e-12 of `Σ m|v|` (resp. `Σ m |x||v| + I|ω|`) after 400 steps.
//! * Energy without damping at the default step (`dt_fraction` = 0.5 of the critical step,
//!   `ω_max dt = 1`): velocity Verlet conserves a shadow energy `H + O(dt²)`, so the total
//!   energy fluctuates without drift. Random velocities (all modes excited) gave a largest
//!   deviation of 4.8 % at the default step with beam section = particle section
//!   (`table1-beams`); the bound is 6 %, with no drift (mean of the last 100 steps within 0.5 %
//!   of the first 100). The default beams (radius 0.62 r) gave 9.1 % at the same `ω_max dt`:
//!   their rotational stiffness over the translational one goes as `r_b²`, so the rotational
//!   modes, which top the spectrum with `table1-beams`, come down among the translational ones
//!   and more of the kinetic energy sits near `ω_max`, where Verlet's shadow energy departs
//!   most (∝ (ω dt)²). Bound 12 %. Halving the step divides the deviation by 4 ± 1 (second
//!   order) with either beams.

mod dem_common;

use attrition::dem::dynamics::world::DemWorld;
use attrition::dem::params::{DemParams, Preset};
use dem_common::{block, kick, unbreakable, undamped};

#[test]
fn momentum_is_conserved_to_round_off_with_damping_and_breaking() {
    let s = block(6, 5, 4, 2);
    let mut params = DemParams::default();
    params.wall.enabled = false;
    params.beam.damping_ratio = 0.01;
    let mut w = DemWorld::from_sample(&s, &params).unwrap();
    // Violent enough to break beams and make contacts.
    kick(&mut w, 40.0, 3e4, 5);
    let p = &w.particles;
    let scale_p: f64 = (0..p.len()).map(|i| p.mass[i] * p.velocity[i].norm()).sum();
    let scale_l: f64 = (0..p.len())
        .map(|i| {
            p.mass[i] * p.position[i].norm() * p.velocity[i].norm()
                + p.inertia(i) * p.omega[i].norm()
        })
        .sum();
    let p0 = p.momentum();
    let l0 = p.angular_momentum();
    let mut contacts = 0;
    for _ in 0..400 {
        contacts += w.step().contacts;
    }
    assert!(w.bonds.broken_count() > 0, "the test should break beams");
    assert!(contacts > 0, "the test should make contacts");
    let dp = (w.particles.momentum() - p0).norm() / scale_p;
    let dl = (w.particles.angular_momentum() - l0).norm() / scale_l;
    assert!(dp < 1e-12, "momentum drift {dp:e}");
    assert!(dl < 1e-12, "angular momentum drift {dl:e}");
}

fn energy_deviation(base: DemParams, fraction: f64, steps: usize) -> (f64, f64) {
    let s = block(6, 5, 4, 3);
    let mut params = unbreakable(base);
    params.wall.enabled = false;
    params.time.dt_fraction = fraction;
    let mut w = DemWorld::from_sample(&s, &params).unwrap();
    assert_eq!(w.dt(), fraction * w.critical().unwrap().dt_critical);
    kick(&mut w, 0.05, 50.0, 7);
    let e0 = w.energies().total();
    let mut energies = Vec::new();
    for _ in 0..steps {
        w.step();
        energies.push(w.energies().total());
    }
    let dev = energies
        .iter()
        .map(|e| (e - e0).abs() / e0)
        .fold(0.0, f64::max);
    let first: f64 = energies[..100].iter().sum::<f64>() / 100.0;
    let last: f64 = energies[steps - 100..].iter().sum::<f64>() / 100.0;
    (dev, (last - first) / e0)
}

#[test]
fn energy_is_conserved_without_damping_at_the_default_step() {
    // The default step, whatever it is (the test runs at it and at half of it).
    let fraction = DemParams::default().time.dt_fraction;
    let table1 = || {
        let mut p = Preset::Table1Beams.params();
        p.contact = undamped().contact;
        p.beam.damping_ratio = 0.0;
        p
    };
    for (name, base, bound) in [
        ("default beams", undamped as fn() -> DemParams, 12e-2),
        ("table1-beams", table1, 6e-2),
    ] {
        let (dev, drift) = energy_deviation(base(), fraction, 1000);
        eprintln!("{name}, default step: max relative energy deviation {dev:e}, drift {drift:e}");
        assert!(dev < bound, "{name}: energy deviation {dev:e}");
        assert!(drift.abs() < 5e-3, "{name}: energy drift {drift:e}");
        let (dev2, drift2) = energy_deviation(base(), 0.5 * fraction, 2000);
        eprintln!("{name}, half step: max relative energy deviation {dev2:e}, drift {drift2:e}");
        let order = dev / dev2;
        assert!(
            (3.0..5.0).contains(&order),
            "{name}: deviation ratio {order} for a halved step"
        );
    }
}
