//! Energies of the world's current state ([`Energies`]) and of single beams.

use super::*;

/// Energies of the current state \[J\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Energies {
    /// `Σ ½ m v²`.
    pub kinetic_translational: f64,
    /// `Σ ½ I ω²`.
    pub kinetic_rotational: f64,
    /// Elastic energy of the intact beams.
    pub beam: f64,
    /// Hertz energy of particle–particle contacts.
    pub contact: f64,
    /// Hertz energy of wall contacts.
    pub wall: f64,
}

impl Energies {
    /// Sum of all terms.
    pub fn total(&self) -> f64 {
        self.kinetic_translational + self.kinetic_rotational + self.beam + self.contact + self.wall
    }
}

impl DemWorld {
    /// Deformation of beam `b` between its two particles in the current state (also for a
    /// broken beam: what it would feel if it were intact).
    pub fn beam_strain(&self, b: usize) -> BeamStrain {
        let [i, j] = self.bonds.pairs[b];
        let p = &self.particles;
        beam_strain(
            &Self::rest(&self.bonds, b),
            &Self::end(p, i as usize),
            &Self::end(p, j as usize),
        )
    }

    /// Elastic energy beam `b` holds in the current state (for a broken beam: would hold)
    /// \[J\].
    pub fn beam_energy(&self, b: usize) -> f64 {
        let [i, j] = self.bonds.pairs[b];
        let p = &self.particles;
        beam_energy(
            &Self::rest(&self.bonds, b),
            &Self::end(p, i as usize),
            &Self::end(p, j as usize),
            &self.beam_mat,
        )
    }

    /// Energies of the current state (summed in index order).
    pub fn energies(&self) -> Energies {
        let p = &self.particles;
        let (kt, kr) = p.kinetic_energy();
        let mut beam = 0.0;
        for b in 0..self.bonds.len() {
            if self.bonds.broken[b] {
                continue;
            }
            beam += self.beam_energy(b);
        }
        let mut contact = 0.0;
        for (k, &[i, j]) in self.neighbors.pairs.iter().enumerate() {
            let (i, j) = (i as usize, j as usize);
            if let Some(reach) = Self::reach(
                &self.bonds,
                p,
                i,
                j,
                self.neighbors.bond[k],
                self.params.contact.bonded_hertz,
            ) {
                let d = (p.position[j] - p.position[i]).norm();
                if d < reach {
                    let r_star = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
                    contact += self.contact.pair_energy(r_star, reach - d);
                }
            }
        }
        let mut wall = 0.0;
        if self.params.wall.enabled {
            for i in 0..p.len() {
                let delta = p.radius[i] - p.position[i].z;
                if delta > 0.0 {
                    wall += self.contact.wall_energy(p.radius[i], delta);
                }
            }
        }
        Energies {
            kinetic_translational: kt,
            kinetic_rotational: kr,
            beam,
            contact,
            wall,
        }
    }

    /// Load ratio of every beam at the last force evaluation (0 for broken beams, also for
    /// those that broke in it).
    pub fn load_ratios(&self) -> Vec<f64> {
        self.chunked
            .beam_lane
            .iter()
            .map(|&q| self.chunked.ratios[q as usize / LANES][q as usize % LANES])
            .collect()
    }
}
