//! Fragments: the connected components of the graph of intact beams (union–find with path
//! halving and union by size), and their masses as fractions of the body (docs/dem.md §6);
//! the fragments of a world and their rigid-body kinematics ([`fragment_motions`]: mass,
//! centre, velocity, bounding sphere), which the stop criterion, the free flight and the
//! retirement read.

use crate::dem::dynamics::world::DemWorld;
use crate::math::Vec3;

/// Disjoint-set forest over `n` elements.
#[derive(Debug, Clone)]
pub struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl UnionFind {
    /// `n` singletons.
    pub fn new(n: usize) -> Self {
        Self {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
        }
    }

    /// The representative of `i`'s set.
    pub fn find(&mut self, mut i: u32) -> u32 {
        while self.parent[i as usize] != i {
            let p = self.parent[i as usize];
            self.parent[i as usize] = self.parent[p as usize];
            i = self.parent[i as usize];
        }
        i
    }

    /// Joins the sets of `a` and `b`.
    pub fn union(&mut self, a: u32, b: u32) {
        let (mut ra, mut rb) = (self.find(a), self.find(b));
        if ra == rb {
            return;
        }
        if self.size[ra as usize] < self.size[rb as usize] {
            std::mem::swap(&mut ra, &mut rb);
        }
        self.parent[rb as usize] = ra;
        self.size[ra as usize] += self.size[rb as usize];
    }
}

/// The fragments of a body of particles with masses `masses`, glued by the `intact` beams.
#[derive(Debug, Clone, PartialEq)]
pub struct Fragments {
    /// Fragment id of every particle; fragments are numbered by decreasing mass (0 = largest),
    /// ties broken by the smallest particle index, so the labelling is deterministic.
    pub label: Vec<u32>,
    /// Fragment masses as fractions of the body's mass, largest first.
    pub mass_fractions: Vec<f64>,
}

impl Fragments {
    /// Finds the fragments. `beams` are particle index pairs; only those with `intact[k]` glue.
    pub fn find(masses: &[f64], beams: &[[u32; 2]], intact: &[bool]) -> Self {
        let n = masses.len();
        let mut uf = UnionFind::new(n);
        for (b, &ok) in beams.iter().zip(intact) {
            if ok {
                uf.union(b[0], b[1]);
            }
        }
        // Root → (mass, smallest member).
        let mut root_of = vec![0u32; n];
        let mut mass = vec![0.0f64; n];
        let mut first = vec![u32::MAX; n];
        for i in 0..n {
            let r = uf.find(i as u32) as usize;
            root_of[i] = r as u32;
            mass[r] += masses[i];
            first[r] = first[r].min(i as u32);
        }
        let mut roots: Vec<usize> = (0..n).filter(|&r| first[r] != u32::MAX).collect();
        roots.sort_by(|&a, &b| mass[b].total_cmp(&mass[a]).then(first[a].cmp(&first[b])));
        let mut rank = vec![0u32; n];
        for (k, &r) in roots.iter().enumerate() {
            rank[r] = k as u32;
        }
        let total: f64 = masses.iter().sum();
        Self {
            label: root_of.iter().map(|&r| rank[r as usize]).collect(),
            mass_fractions: roots.iter().map(|&r| mass[r] / total).collect(),
        }
    }

    /// Number of fragments.
    pub fn count(&self) -> usize {
        self.mass_fractions.len()
    }

    /// Mass fraction of the largest fragment (`m_1st`).
    pub fn m_1st(&self) -> f64 {
        self.mass_fractions.first().copied().unwrap_or(0.0)
    }

    /// Mass fraction of the second largest fragment (`m_2nd`; 0 if the body is whole).
    pub fn m_2nd(&self) -> f64 {
        self.mass_fractions.get(1).copied().unwrap_or(0.0)
    }

    /// Indices of the particles of the largest fragment (the residue), ascending.
    pub fn largest(&self) -> Vec<u32> {
        (0..self.label.len() as u32)
            .filter(|&i| self.label[i as usize] == 0)
            .collect()
    }
}

/// The fragments of the world's current beam network.
pub fn fragments_of(w: &DemWorld) -> Fragments {
    let intact: Vec<bool> = w.bonds.broken.iter().map(|b| !b).collect();
    Fragments::find(&w.particles.mass, &w.bonds.pairs, &intact)
}

/// Rigid-body summary of one fragment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FragmentMotion {
    /// Mass \[kg\].
    pub mass: f64,
    /// Centre of mass \[m\].
    pub centre: Vec3,
    /// Centre-of-mass velocity \[m/s\].
    pub velocity: Vec3,
    /// Radius of the sphere about the centre of mass that holds every particle of the
    /// fragment, `max |x_i − x_c| + r_i` \[m\].
    pub bound: f64,
    /// Number of particles.
    pub particles: usize,
}

impl FragmentMotion {
    /// Whether the bounding sphere is off the wall (`z_c > bound`): in no orientation can the
    /// fragment touch the wall.
    pub fn clear(&self) -> bool {
        self.centre.z > self.bound
    }
}

/// Mass, centre, velocity and bounding radius of every fragment (indexed by fragment label).
pub fn fragment_motions(w: &DemWorld, f: &Fragments) -> Vec<FragmentMotion> {
    let zero = FragmentMotion {
        mass: 0.0,
        centre: Vec3::zeros(),
        velocity: Vec3::zeros(),
        bound: 0.0,
        particles: 0,
    };
    let mut out = vec![zero; f.count()];
    let p = &w.particles;
    for i in 0..p.len() {
        let o = &mut out[f.label[i] as usize];
        o.mass += p.mass[i];
        o.centre += p.mass[i] * p.position[i];
        o.velocity += p.mass[i] * p.velocity[i];
        o.particles += 1;
    }
    for o in &mut out {
        o.centre /= o.mass;
        o.velocity /= o.mass;
    }
    for i in 0..p.len() {
        let o = &mut out[f.label[i] as usize];
        o.bound = o.bound.max((p.position[i] - o.centre).norm() + p.radius[i]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chain_broken_in_the_middle() {
        // 0-1-2-3-4 with the beam 2-3 broken: fragments {0,1,2} and {3,4}.
        let m = [1.0; 5];
        let beams = [[0, 1], [1, 2], [2, 3], [3, 4]];
        let f = Fragments::find(&m, &beams, &[true, true, false, true]);
        assert_eq!(f.count(), 2);
        assert_eq!(f.label, vec![0, 0, 0, 1, 1]);
        assert!((f.m_1st() - 0.6).abs() < 1e-15);
        assert!((f.m_2nd() - 0.4).abs() < 1e-15);
        assert!((f.mass_fractions.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert_eq!(f.largest(), vec![0, 1, 2]);
    }

    #[test]
    fn ties_are_labelled_by_smallest_member() {
        let m = [1.0; 4];
        let f = Fragments::find(&m, &[[2, 3], [0, 1]], &[true, true]);
        assert_eq!(f.label, vec![0, 0, 1, 1]);
        let whole = Fragments::find(&m, &[[0, 1], [1, 2], [2, 3]], &[true; 3]);
        assert_eq!(whole.count(), 1);
        assert_eq!(whole.m_2nd(), 0.0);
    }
}
