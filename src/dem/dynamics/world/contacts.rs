//! Hertz contacts of the world: the candidate pairs that can interact (no intact beam), their
//! forces in one slot per pair, the wall, and the per-particle gather of beam and pair forces
//! in a fixed order (the same bytes on any number of threads).

use super::beams::{BeamChunks, LoadRecord, Records};
use super::*;
use crate::dem::solid::csr::Csr;

#[derive(Debug, Clone, Copy, Default)]
pub(super) struct PairOut {
    pub(super) force: Vec3,
    pub(super) torque_i: Vec3,
    pub(super) torque_j: Vec3,
    /// Dissipative parts of `force`: normal damping and friction (torques: all friction).
    pub(super) damping: Vec3,
    pub(super) friction: Vec3,
}

/// Dissipative force of one wall contact (see [`PairOut`]).
#[derive(Debug, Clone, Copy)]
pub(super) struct WallOut {
    pub(super) particle: u32,
    pub(super) damping: Vec3,
    pub(super) friction: Vec3,
    pub(super) torque: Vec3,
}

/// The contacts' state, one job of [`DemWorld`]: the candidate pairs that can touch by Hertz
/// (no intact beam), their forces and per-particle slots, the tangential springs of pairs and
/// of wall contacts (carried across neighbour rebuilds and [`DemWorld::subset`]), and the
/// counts of the last force evaluation.
#[derive(Debug, Clone)]
pub(super) struct ContactState {
    /// Candidate pairs that can interact by Hertz (no intact beam), as pair ids.
    pub(super) active: Vec<u32>,
    /// Their forces, one slot per entry of `active`.
    pub(super) active_out: Vec<PairOut>,
    /// Per-particle CSR over `active` slots: offsets and (slot, particle is j).
    pub(super) active_pairs: crate::dem::solid::csr::Csr<(u32, bool)>,
    /// (neighbour builds, broken beams) when `active` was made.
    pub(super) active_key: (u64, usize),
    /// Whether the contact law keeps a tangential spring per contact.
    pub(super) springs: bool,
    /// The particles `[i, j]` of every `active` slot (the keys of the pair springs across
    /// neighbour rebuilds), kept only with springs.
    pub(super) active_ij: Vec<[u32; 2]>,
    /// Tangential spring of every `active` slot (zero without springs).
    pub(super) pair_spring: Vec<Vec3>,
    /// Pair springs carried over from the world this one was cut from ([`DemWorld::subset`]),
    /// by particle pair, taken up at the next refresh of `active`.
    pub(super) carried: std::collections::HashMap<[u32; 2], Vec3>,
    /// Tangential spring of every particle's wall contact (zero without springs).
    pub(super) wall_spring: Vec<Vec3>,
    /// The step by which the force evaluation in progress advances the springs (`dt` in
    /// [`DemWorld::step`], 0 when the forces are only evaluated again).
    pub(super) advance: f64,
    pub(super) contacts: usize,
    pub(super) wall_contacts: usize,
    /// Dissipative forces of the wall contacts at the last force evaluation.
    pub(super) wall_out: Vec<WallOut>,
}

impl DemWorld {
    /// Refreshes the list of candidate pairs without an intact beam (after a neighbour
    /// rebuild or a break); pairs held by an intact beam are skipped by the Hertz loop.
    pub(super) fn refresh_active(&mut self) {
        let key = (self.neighbors.builds(), self.bonds.broken_count());
        if key == self.contact_state.active_key {
            return;
        }
        self.contact_state.active_key = key;
        let nl = &self.neighbors;
        let bonds = &self.bonds;
        self.contact_state.active.clear();
        let bonded_hertz = self.params.contact.bonded_hertz;
        for (k, &b) in nl.bond.iter().enumerate() {
            if b == NO_BOND || bonded_hertz || bonds.broken[b as usize] {
                self.contact_state.active.push(k as u32);
            }
        }
        let n = self.particles.len();
        // Per particle, its active pairs in slot order, as (slot, particle is j).
        let pairs = self
            .contact_state
            .active
            .iter()
            .enumerate()
            .flat_map(|(slot, &k)| {
                let [i, j] = nl.pairs[k as usize];
                [
                    (i as usize, (slot as u32, false)),
                    (j as usize, (slot as u32, true)),
                ]
            });
        self.contact_state.active_pairs = Csr::from_pairs(n, pairs);
        self.contact_state
            .active_out
            .resize(self.contact_state.active.len(), PairOut::default());
        if self.contact_state.springs {
            self.remap_springs();
        } else {
            self.contact_state
                .pair_spring
                .resize(self.contact_state.active.len(), Vec3::zeros());
        }
    }

    /// Carries the pair springs over to the new `active` list, by particle pair (the slots of
    /// a pair change with every neighbour rebuild and break); new pairs start unloaded.
    fn remap_springs(&mut self) {
        let mut by_pair = std::mem::take(&mut self.contact_state.carried);
        for (ij, xi) in self
            .contact_state
            .active_ij
            .iter()
            .zip(&self.contact_state.pair_spring)
        {
            if *xi != Vec3::zeros() {
                by_pair.insert(*ij, *xi);
            }
        }
        let nl = &self.neighbors;
        self.contact_state.active_ij.clear();
        self.contact_state.active_ij.extend(
            self.contact_state
                .active
                .iter()
                .map(|&k| nl.pairs[k as usize]),
        );
        self.contact_state.pair_spring.clear();
        self.contact_state.pair_spring.extend(
            self.contact_state
                .active_ij
                .iter()
                .map(|ij| by_pair.get(ij).copied().unwrap_or_else(Vec3::zeros)),
        );
    }

    /// Contact pairs, wall, and the per-particle sums of beam records and pair forces.
    pub(super) fn contacts_and_sums(&mut self) {
        self.refresh_active();
        let tb2 = Instant::now();
        let Self {
            particles: p,
            bonds,
            neighbors,
            contact,
            params,
            chunked:
                BeamChunks {
                    records,
                    beam_sum,
                    sums,
                    rank,
                    ..
                },
            contact_state:
                ContactState {
                    active,
                    active_out,
                    active_pairs,
                    pair_spring,
                    wall_spring,
                    advance,
                    springs,
                    ..
                },
            ..
        } = self;
        let advance = *advance;
        let springs = *springs;
        let bonded_hertz = params.contact.bonded_hertz;
        let p_ro: &ParticleSet = p;
        let bonds_ro: &BondSet = bonds;
        let law = *contact;
        let nl: &NeighborList = neighbors;
        let active: &[u32] = active;
        let contacts: usize = active_out
            .par_chunks_mut(MIN_LEN)
            .zip(active.par_chunks(MIN_LEN))
            .zip(pair_spring.par_chunks_mut(MIN_LEN))
            .map(|((outs, ks), xis)| {
                let mut n = 0;
                for ((out, &k), xi) in outs.iter_mut().zip(ks).zip(xis) {
                    let k = k as usize;
                    let [i, j] = nl.pairs[k];
                    let (i, j) = (i as usize, j as usize);
                    let c = Self::reach(bonds_ro, p_ro, i, j, nl.bond[k], bonded_hertz).and_then(
                        |reach| {
                            law.sphere_sphere(
                                &Self::body(p_ro, i),
                                &Self::body(p_ro, j),
                                reach,
                                xi,
                                advance,
                            )
                        },
                    );
                    *out = c.map(PairOut::from).unwrap_or_default();
                    n += usize::from(c.is_some());
                }
                n
            })
            .sum();
        let tc = Instant::now();
        let wall = params.wall.enabled;
        // Beam sums in rank order: the records a particle reads are near each other.
        match &*records {
            Records::F64(r) => sum_beam_records(beam_sum, r, sums),
            Records::F32(r) => sum_beam_records(beam_sum, r, sums),
            Records::Empty => beam_sum.iter_mut().for_each(|s| *s = [0.0; 6]),
        }
        let beam_sum: &[[f64; 6]] = beam_sum;
        let rank: &[u32] = rank;
        let active_out: &[PairOut] = active_out;
        let active_pairs: &Csr<(u32, bool)> = active_pairs;
        let ParticleSet {
            position,
            velocity,
            omega,
            radius,
            mass,
            force,
            torque,
            ..
        } = p;
        // One pass per particle: its beams, its pairs, the wall; the wall contacts' dissipative
        // forces are kept, in particle order, for the dissipation account.
        let piece = verlet::piece(force.len());
        let pieces: Vec<Vec<WallOut>> = force
            .par_chunks_mut(piece)
            .zip(torque.par_chunks_mut(piece))
            .zip(wall_spring.par_chunks_mut(piece))
            .enumerate()
            .map(|(c, ((fs, ts), xis))| {
                let mut walls = Vec::new();
                for (k, ((f, t), xi)) in fs.iter_mut().zip(ts.iter_mut()).zip(xis).enumerate() {
                    let i = c * piece + k;
                    let s = &beam_sum[rank[i] as usize];
                    let mut sf = Vec3::new(s[0], s[1], s[2]);
                    let mut st = Vec3::new(s[3], s[4], s[5]);
                    for &(slot, is_j) in active_pairs.row(i) {
                        let o = &active_out[slot as usize];
                        if is_j {
                            sf += o.force;
                            st += o.torque_j;
                        } else {
                            sf -= o.force;
                            st += o.torque_i;
                        }
                    }
                    let mut touching = None;
                    if !(wall && position[i].z < radius[i]) {
                        // Off the wall the history is dropped (only a spring law keeps one:
                        // the default viscous law writes nothing in the hot loop).
                        if springs {
                            *xi = Vec3::zeros();
                        }
                    } else {
                        let b = Body {
                            position: position[i],
                            velocity: velocity[i],
                            omega: omega[i],
                            radius: radius[i],
                            mass: mass[i],
                        };
                        if let Some(c) = law.sphere_wall(&b, xi, advance) {
                            sf += c.force;
                            st += c.torque_i;
                            touching = Some(WallOut {
                                particle: i as u32,
                                damping: c.damping_force,
                                friction: c.friction_force,
                                torque: c.torque_i,
                            });
                        }
                    }
                    *f = sf;
                    *t = st;
                    walls.extend(touching);
                }
                walls
            })
            .collect();
        let wall_out = pieces.concat();
        let td = Instant::now();
        self.contact_state.contacts = contacts;
        self.contact_state.wall_contacts = wall_out.len();
        self.contact_state.wall_out = wall_out;
        self.store_beam_damping();
        self.timings.pairs += (tc - tb2).as_secs_f64();
        self.timings.gather += (td - tc).as_secs_f64();
    }
}

impl From<ContactForce> for PairOut {
    fn from(c: ContactForce) -> Self {
        PairOut {
            force: c.force,
            torque_i: c.torque_i,
            torque_j: c.torque_j,
            damping: c.damping_force,
            friction: c.friction_force,
        }
    }
}

/// The beam force and torque on every particle, in rank order (`beam_sum[rank]`), from the
/// beams' load records: `sums` lists the records of every rank as
/// `record · 2 + (1 if the particle is the beam's j end)`, in the fixed order of
/// [`BondSet::links`] (the same bytes on any number of threads): `−F_j, T_i` at end `i`,
/// `F_j, T_j` at end `j`.
fn sum_beam_records<R: LoadRecord>(beam_sum: &mut [[f64; 6]], records: &[R], sums: &Csr<u32>) {
    let piece = verlet::piece(beam_sum.len());
    beam_sum
        .par_chunks_mut(piece)
        .enumerate()
        .for_each(|(c, outs)| {
            for (k, out) in outs.iter_mut().enumerate() {
                let mut sf = Vec3::zeros();
                let mut st = Vec3::zeros();
                for &e in sums.row(c * piece + k) {
                    let o = &records[(e >> 1) as usize];
                    // Without a branch (which end is as good as random): `s + (−1) f` is
                    // `s − f` to the bit, and the torque is picked by offset.
                    let j = (e & 1) as usize;
                    let sign = [-1.0, 1.0][j];
                    let t = 3 + 3 * j;
                    sf += Vec3::new(o.at(0), o.at(1), o.at(2)) * sign;
                    st += Vec3::new(o.at(t), o.at(t + 1), o.at(t + 2));
                }
                *out = [sf.x, sf.y, sf.z, st.x, st.y, st.z];
            }
        });
}
