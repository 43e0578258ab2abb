//! The Verlet neighbour lists of the packing relaxation, built from the DEM's cell list
//! ([`crate::dem::solid::cells::CellList`]).

use crate::dem::solid::cells::CellList;
use crate::dem::solid::csr::Csr;
use crate::math::Vec3;
use rayon::prelude::*;

/// Verlet neighbour lists in compressed rows ([`Csr`]): row `i` holds the neighbours of `i`,
/// every pair appearing in both rows.
#[derive(Debug, Clone, Default)]
pub struct PackNeighbours {
    rows: Csr<u32>,
}

impl PackNeighbours {
    /// All pairs `(i, j)`, `i ≠ j`, with `|x_i − x_j| < r_i + r_j + skin`.
    pub fn build(positions: &[Vec3], radii: &[f64], box_sides: [f64; 3], skin: f64) -> Self {
        let rmax = radii.iter().cloned().fold(0.0, f64::max);
        let cells = CellList::build(positions, box_sides, 2.0 * rmax + skin);
        let rows: Vec<Vec<u32>> = (0..positions.len())
            .into_par_iter()
            .map(|i| {
                let mut row = Vec::with_capacity(24);
                let p = positions[i];
                cells.for_each_near(&p, |j| {
                    if j != i {
                        let reach = radii[i] + radii[j] + skin;
                        if (positions[j] - p).norm_squared() < reach * reach {
                            row.push(j as u32);
                        }
                    }
                });
                row
            })
            .collect();
        Self {
            rows: Csr::from_rows(rows),
        }
    }

    /// Neighbours of particle `i`.
    pub fn row(&self, i: usize) -> &[u32] {
        self.rows.row(i)
    }
}
