//! Retiring the fragments of an impact that have flown off (docs/dem.md §6, "model no more
//! than a scene needs").
//!
//! After a fragmenting impact most of the mass flies off within a few thousand steps, but the
//! stop criterion ([`crate::dem::impact`]) waits for the last fragment: a dimer skimming along the
//! wall at 45 m/s with `v_z = −0.4 m/s`, or the whole body tumbling back onto the wall with a
//! few chipped spheres beside it. Simulating the 2,000 or 12,000 spheres for that tail cost
//! 25,000–100,000 full steps. Instead, a fragment that is *done* — a single sphere off the
//! wall, or a fragment rising with its bounding sphere off the wall or predicted by the rigid
//! look-ahead to rise off it ([`crate::dem::impact::stop::stop_check_flags`]) — is **retired** together
//! with every fragment within `retire_gap` mean radii of it (its cluster,
//! [`crate::dem::impact::flight::contact_clusters`]), if they are all done: the run goes on in a
//! world of the particles left ([`DemWorld::subset`]) and the retired ones keep the state they
//! had then.
//!
//! What is kept exact:
//! * the fragment masses (fragments only ever split, and a done fragment is in free flight:
//!   nothing breaks it unless something hits it);
//! * the energy account: the retired particles' kinetic and elastic energy at retirement
//!   (the world's energies before minus after the cut: no contact or intact beam joins a
//!   retired particle to a kept one) and the dissipation of every world are summed, so the
//!   balance closes as before; a retired fragment's internal vibrations are frozen;
//! * the centre-of-mass velocities of the fragments (constant in free flight).
//!
//! What is not foreseen: a fragment still simulated that later catches up with a retired one
//! (it rebounds from the wall faster than the retired one rises). The same omission is already
//! in the stop criterion (two rising fragments colliding later), so retirement changes the
//! criterion's reach, not its kind. It is measured: at every look-ahead the retired
//! fragments' bounding spheres, moved with their centre-of-mass velocity, are tested against
//! the particles still simulated, and every retired fragment one of them entered is counted in
//! `retired_encounters` of `impact.json` (an upper bound: a bounding sphere is larger than its
//! fragment).

use crate::dem::dynamics::world::{DemWorld, Dissipation, Energies};
use crate::dem::impact::flight::contact_clusters;
use crate::dem::impact::fragments::FragmentMotion;
use crate::dem::impact::fragments::Fragments;
use crate::dem::solid::bond::BondId;
use crate::math::Vec3;

/// The whole body's world and what has been retired from it.
#[derive(Debug, Clone)]
pub struct Retired {
    /// The whole body: the retired particles hold their state at retirement; the others are
    /// brought up to date by [`Retired::sync`].
    pub full: DemWorld,
    /// Index in `full` of every particle of the simulated world.
    map: Vec<u32>,
    /// Index in `full` of every beam of the simulated world.
    beam_map: Vec<u32>,
    /// Energies of the retired particles at their retirement, summed \[J\].
    pub energies: Energies,
    /// Dissipation of the worlds replaced by a retirement, summed \[J\].
    pub dissipated: Dissipation,
    /// Retired fragments: bounding sphere and centre-of-mass velocity at the retirement time.
    spheres: Vec<Sphere>,
    /// Retirements done.
    pub retirements: usize,
    /// Particles retired.
    pub particles: usize,
}

#[derive(Debug, Clone, Copy)]
struct Sphere {
    centre: Vec3,
    velocity: Vec3,
    radius: f64,
    time: f64,
    met: bool,
    /// A simulated particle was inside at the retirement: not watched.
    blind: bool,
}

fn add(a: &mut Energies, b: &Energies, sign: f64) {
    a.kinetic_translational += sign * b.kinetic_translational;
    a.kinetic_rotational += sign * b.kinetic_rotational;
    a.beam += sign * b.beam;
    a.contact += sign * b.contact;
    a.wall += sign * b.wall;
}

impl Retired {
    /// Nothing retired yet from the world `w` (the whole body).
    pub fn new(w: &DemWorld) -> Self {
        Self {
            full: w.clone(),
            map: (0..w.particles.len() as u32).collect(),
            beam_map: (0..w.bonds.len() as u32).collect(),
            energies: Energies::default(),
            dissipated: Dissipation::default(),
            spheres: Vec::new(),
            retirements: 0,
            particles: 0,
        }
    }

    /// Writes the simulated world's state (particles and broken beams) into `full`.
    pub fn sync(&mut self, w: &DemWorld) {
        let (src, dst) = (&w.particles, &mut self.full.particles);
        for (k, &i) in self.map.iter().enumerate() {
            let i = i as usize;
            dst.position[i] = src.position[k];
            dst.velocity[i] = src.velocity[k];
            dst.omega[i] = src.omega[k];
            dst.orientation[i] = src.orientation[k];
        }
        for (b, &ob) in self.beam_map.iter().enumerate() {
            if w.bonds.broken[b] {
                self.full.bonds.break_bond(BondId(ob), w.bonds.broken_at[b]);
            }
        }
        self.full.step = w.step;
        self.full.time = w.time;
    }

    /// Retires the fragments `retire[k]` of `w` (fragments `f`, motions `m`): replaces `w` by
    /// the world of the other particles.
    pub fn retire(
        &mut self,
        w: &mut DemWorld,
        f: &Fragments,
        m: &[FragmentMotion],
        retire: &[bool],
    ) {
        self.sync(w);
        let keep: Vec<bool> = f.label.iter().map(|&l| !retire[l as usize]).collect();
        let before = w.energies();
        let (next, old, old_beams) = w.subset(&keep);
        let after = next.energies();
        add(&mut self.energies, &before, 1.0);
        add(&mut self.energies, &after, -1.0);
        self.dissipated += w.dissipated();
        for (k, mk) in m.iter().enumerate() {
            if retire[k] {
                self.spheres.push(Sphere {
                    centre: mk.centre,
                    velocity: mk.velocity,
                    radius: mk.bound,
                    time: w.time,
                    met: false,
                    blind: false,
                });
            }
        }
        self.particles += w.particles.len() - next.particles.len();
        self.map = old.iter().map(|&k| self.map[k as usize]).collect();
        self.beam_map = old_beams
            .iter()
            .map(|&b| self.beam_map[b as usize])
            .collect();
        self.retirements += 1;
        *w = next;
        // Spheres that already hold a simulated particle cannot be watched.
        let first = self.spheres.len() - retire.iter().filter(|&&r| r).count();
        self.watch(w);
        for s in &mut self.spheres[first..] {
            s.blind = s.met;
            s.met = false;
        }
    }

    /// Marks the retired fragments whose bounding sphere (moved with its centre-of-mass
    /// velocity to the world's time) a simulated particle overlaps. Spheres outside the
    /// simulated particles' bounding box are skipped; the others are tested against every
    /// simulated particle.
    pub fn watch(&mut self, w: &DemWorld) {
        let p = &w.particles;
        if self.spheres.is_empty() || p.is_empty() {
            return;
        }
        let r_max = p.radius.iter().fold(0.0f64, |a, &b| a.max(b));
        let (mut lo, mut hi) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
        for x in &p.position {
            lo = lo.inf(x);
            hi = hi.sup(x);
        }
        for s in self.spheres.iter_mut().filter(|s| !s.met && !s.blind) {
            let c = s.centre + s.velocity * (w.time - s.time);
            let reach = Vec3::repeat(s.radius + r_max);
            let (a, b) = (c - reach, c + reach);
            if a.x > hi.x || a.y > hi.y || a.z > hi.z || b.x < lo.x || b.y < lo.y || b.z < lo.z {
                continue;
            }
            s.met = (0..p.len()).any(|i| (p.position[i] - c).norm() < s.radius + p.radius[i]);
        }
    }

    /// Retired fragments a simulated particle met after their retirement ([`Retired::watch`]).
    pub fn encounters(&self) -> usize {
        self.spheres.iter().filter(|s| s.met).count()
    }

    /// Retired fragments whose bounding sphere held a simulated particle at their retirement
    /// (not watched).
    pub fn unwatched(&self) -> usize {
        self.spheres.iter().filter(|s| s.blind).count()
    }

    /// Ends the run with `w` the world still simulated: the whole body's world brought up to
    /// date, the energies of its final state (the simulated particles' now, the retired ones'
    /// at retirement) and the dissipation of every world.
    pub fn finish(mut self, w: &DemWorld) -> Finished {
        self.sync(w);
        add(&mut self.energies, &w.energies(), 1.0);
        let mut dissipated = self.dissipated;
        dissipated += w.dissipated();
        Finished {
            encounters: self.encounters(),
            unwatched: self.unwatched(),
            retirements: self.retirements,
            particles: self.particles,
            energies: self.energies,
            dissipated,
            full: self.full,
        }
    }
}

/// The whole body at the end of a run with retirement ([`Retired::finish`]).
#[derive(Debug, Clone)]
pub struct Finished {
    /// The whole body's world.
    pub full: DemWorld,
    /// Energies of the final state \[J\].
    pub energies: Energies,
    /// Dissipation of every world \[J\].
    pub dissipated: Dissipation,
    /// Retirements done.
    pub retirements: usize,
    /// Particles retired.
    pub particles: usize,
    /// [`Retired::encounters`].
    pub encounters: usize,
    /// [`Retired::unwatched`].
    pub unwatched: usize,
}

/// When fragments retire (the `retire_*` settings of [`crate::dem::impact::ImpactParams`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RetireRule {
    /// Retire when the fragments that may go hold at least this fraction of the particles
    /// still simulated (or the rest would be a single cluster).
    pub fraction: f64,
    /// Fragments within this gap of each other retire together or not at all \[m\].
    pub gap: f64,
    /// Every intact beam of a retiring cluster must be below this load ratio.
    pub load_ratio: f64,
}

/// The fragments of `w` to retire now (indexed by fragment label), or `None`: whole clusters
/// of fragments within `rule.gap` of each other ([`contact_clusters`]), every fragment of them
/// done (`done`, from the stop criterion), every intact beam in them below
/// `rule.load_ratio`, single particles rising; and only if they hold at least `rule.fraction`
/// of the simulated particles or what is left is one cluster, and something is left. The
/// caller checks that no beam broke since the last look-ahead.
pub fn choose(
    w: &DemWorld,
    frag: &Fragments,
    m: &[FragmentMotion],
    done: &[bool],
    rule: &RetireRule,
) -> Option<Vec<bool>> {
    if frag.count() <= 1 {
        return None;
    }
    let cl = contact_clusters(w, frag, rule.gap);
    let mut cluster_done = vec![true; cl.count()];
    for (i, &l) in frag.label.iter().enumerate() {
        if !done[l as usize] {
            cluster_done[cl.label[i] as usize] = false;
        }
    }
    let ratios = w.load_ratios();
    for (b, &[i, _]) in w.bonds.pairs.iter().enumerate() {
        if !w.bonds.broken[b] && ratios[b] >= rule.load_ratio {
            cluster_done[cl.label[i as usize] as usize] = false;
        }
    }
    // Singles retire only once rising (one falling back may hit a fragment).
    for (i, &l) in frag.label.iter().enumerate() {
        if m[l as usize].particles == 1 && m[l as usize].velocity.z <= 0.0 {
            cluster_done[cl.label[i] as usize] = false;
        }
    }
    let mut go = vec![false; frag.count()];
    for (i, &l) in frag.label.iter().enumerate() {
        go[l as usize] = cluster_done[cl.label[i] as usize];
    }
    let n_go: usize = (0..frag.count())
        .filter(|&k| go[k])
        .map(|k| m[k].particles)
        .sum();
    let left = cluster_done.iter().filter(|&&g| !g).count();
    let enough = n_go as f64 >= rule.fraction * w.particles.len() as f64 || left == 1;
    (n_go > 0 && left > 0 && enough).then_some(go)
}
