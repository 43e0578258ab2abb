//! The beam law: forces and torques of a co-rotational Euler–Bernoulli beam between two
//! particles, and its load ratio (docs/dem.md §3).
//!
//! Geometry. Chord `c = x_j − x_i`, length `l`, direction `n = c/l`, axial strain
//! `ε = (l − l0)/l0`. Each particle carries the beam's initial direction in its body frame;
//! rotated to the world, `a_i = R_i d_i`, `a_j = R_j d_j`. The bending angle of end `i` is the
//! rotation vector `θ_i` taking `n` to `a_i` (`|θ_i| = Θ_i = ∠(a_i, n)`, `θ_i ⊥ n`); the twist
//! `τ` is the rotation angle about the beam axis of the relative rotation
//! `D = (q_i⁻¹ q_j)(q_i⁻¹ q_j)₀⁻¹` (swing–twist decomposition about `d_i`).
//!
//! Stiffness (section: circle of radius `r_b`, `A = π r_b²`, `I = π r_b⁴/4`, `J = 2I`;
//! `G = E/(2(1+ν))`):
//! * axial: `F = (EA/l0)(l − l0)` along `n`;
//! * bending: end moments `M_i = (EI/l0)(4θ_i + 2θ_j)`, `M_j = (EI/l0)(2θ_i + 4θ_j)`, and the
//!   shear force `F_j = (M_i + M_j) × n / l` that balances them. With the chord rotation
//!   `φ = w/l` this is exactly the Euler–Bernoulli element: transverse stiffness `12EI/l³`,
//!   coupling `6EI/l²`, end stiffnesses `4EI/l` and `2EI/l` (Przemieniecki, *Theory of Matrix
//!   Structural Analysis*, 1968, §5.2);
//! * torsion: `T = (GJ/l0) τ` about the axis.
//!
//! The elastic energy is `½(EA/l0)(l − l0)² + (EI/l0)(2θ_i² + 2θ_i·θ_j + 2θ_j²) + ½(GJ/l0)τ²`;
//! the forces are its gradient to first order in the angles (co-rotational small-strain beam:
//! a rigid motion leaves `ε`, `θ`, `τ` at exactly zero).
//!
//! Load ratio (the paper's breaking rule, [`BeamMaterial::ratio`]): while a beam is stretched
//! (`ε ≥ 0`), `ρ = (ε/ε_th)² + max(Θ_i, Θ_j)/Θ_th`; while it is shortened, by default (the
//! `offset` rule of today's model, [`CompressedBending::Offset`]) `ρ = max(0, Θ/Θ_th +
//! ε/ε_th)`: axial compression offsets the bending fibre tension. The other readings of a
//! shortened beam are named in [`crate::dem::params::BeamParams::compressed_bending`]
//! (`breaks`, the model before issue 22: `ρ = Θ/Θ_th`, stretching only in the axial term;
//! `never`; `threshold`), and `beam.compression_breaks = true` counts the signed strain, as
//! literally written. The beam breaks when `ρ ≥ 1` (bookkeeping in
//! [`crate::dem::solid::bond::BondSet::break_bond`], after LAMMPS BPM's `elastic_forces` returning a
//! ratio and `process_broken`; Wang, *Granular Matter* 11, 2009).

use crate::dem::params::CompressedBending;
use crate::math::{Quat, Vec3};
use nalgebra::Matrix3;
use std::f64::consts::PI;

/// Material constants of the beams, derived once from [`crate::dem::params::BeamParams`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamMaterial {
    /// Young's modulus `E` \[Pa\].
    pub modulus: f64,
    /// Shear modulus `G` \[Pa\].
    pub shear_modulus: f64,
    /// `1/ε_th`.
    pub inv_strain_threshold: f64,
    /// `1/Θ_th` \[1/rad\].
    pub inv_bending_threshold: f64,
    /// Axial damping ratio `ζ` (fraction of critical for the axial spring).
    pub damping_ratio: f64,
    /// Whether a compressive strain counts in the load ratio
    /// ([`crate::dem::params::BeamParams::compression_breaks`]).
    pub compression_breaks: bool,
    /// How a compressed beam breaks by bending
    /// ([`crate::dem::params::BeamParams::compressed_bending`]).
    pub compressed_bending: CompressedBending,
    /// `1/(f Θ_th)`, the bending threshold of a compressed beam under
    /// [`CompressedBending::Threshold`] \[1/rad\].
    pub inv_compressed_bending_threshold: f64,
}

impl BeamMaterial {
    /// The strain (or elongation: only its sign matters) as the breaking rule counts it: as it
    /// is, or clamped at 0 when compression does not count.
    #[inline(always)]
    pub fn counted_strain(&self, strain: f64) -> f64 {
        if self.compression_breaks {
            strain
        } else {
            strain.max(0.0)
        }
    }

    /// The load ratio of a beam of elongation `dl` (`l − l0`) and largest bending angle
    /// `theta` \[rad\], with `inv_l0_strain = 1/(l0 ε_th)`: the breaking rule of
    /// [`crate::dem::params::BeamParams::compressed_bending`]. `breaks` is today's
    /// `counted(ε)² /ε_th² + Θ/Θ_th`, to the bit.
    #[inline(always)]
    pub fn ratio(&self, dl: f64, inv_l0_strain: f64, theta: f64) -> f64 {
        match self.compressed_bending {
            CompressedBending::Breaks => {
                let e = self.counted_strain(dl) * inv_l0_strain;
                e * e + theta * self.inv_bending_threshold
            }
            CompressedBending::Never => {
                if dl < 0.0 {
                    0.0
                } else {
                    let e = dl * inv_l0_strain;
                    e * e + theta * self.inv_bending_threshold
                }
            }
            CompressedBending::Offset => {
                let e = dl * inv_l0_strain;
                if dl < 0.0 {
                    (theta * self.inv_bending_threshold + e).max(0.0)
                } else {
                    e * e + theta * self.inv_bending_threshold
                }
            }
            CompressedBending::Threshold => {
                if dl < 0.0 {
                    theta * self.inv_compressed_bending_threshold
                } else {
                    let e = dl * inv_l0_strain;
                    e * e + theta * self.inv_bending_threshold
                }
            }
        }
    }

    /// [`BeamMaterial::ratio`] of [`LANES`] beams, the rule chosen once for all lanes and
    /// each lane's branch as a select (so the loop vectorises); the same bits as `ratio`
    /// lane by lane.
    #[inline(always)]
    pub fn ratio_lanes(&self, dl: &Lanes, inv_l0_strain: &Lanes, theta: &Lanes) -> Lanes {
        let mut r = [0.0; LANES];
        let ib = self.inv_bending_threshold;
        match self.compressed_bending {
            CompressedBending::Offset => {
                for k in 0..LANES {
                    let e = dl[k] * inv_l0_strain[k];
                    let b = theta[k] * ib;
                    let compressed = (b + e).max(0.0);
                    let stretched = e * e + b;
                    r[k] = if dl[k] < 0.0 { compressed } else { stretched };
                }
            }
            _ => {
                for k in 0..LANES {
                    r[k] = self.ratio(dl[k], inv_l0_strain[k], theta[k]);
                }
            }
        }
        r
    }

    /// From the beam parameters.
    pub fn new(p: &crate::dem::params::BeamParams) -> Self {
        Self {
            modulus: p.modulus,
            shear_modulus: p.shear_modulus(),
            inv_strain_threshold: 1.0 / p.strain_threshold,
            inv_bending_threshold: 1.0 / p.bending_threshold(),
            damping_ratio: p.damping_ratio,
            compression_breaks: p.compression_breaks,
            compressed_bending: p.compressed_bending,
            inv_compressed_bending_threshold: 1.0
                / (p.compressed_threshold_factor * p.bending_threshold()),
        }
    }

    /// Stiffnesses `(EA/l0, EI/l0, GJ/l0)` of a beam of radius `r_b` and rest length `l0`
    /// \[N/m, N m, N m\].
    #[inline]
    pub fn stiffness(&self, rb: f64, l0: f64) -> (f64, f64, f64) {
        let r2 = rb * rb;
        let area = PI * r2;
        let inertia = 0.25 * PI * r2 * r2;
        let k_ax = self.modulus * area / l0;
        let k_b = self.modulus * inertia / l0;
        let k_t = self.shear_modulus * 2.0 * inertia / l0;
        (k_ax, k_b, k_t)
    }
}

/// Rest geometry of one beam (see [`crate::dem::solid::bond::BondSet`]).
#[derive(Debug, Clone, Copy)]
pub struct BeamRest {
    /// Rest length `l0` \[m\].
    pub length: f64,
    /// Section radius `r_b` \[m\].
    pub radius: f64,
    /// Initial chord in the body frame of `i`.
    pub dir_i: Vec3,
    /// Initial chord in the body frame of `j`.
    pub dir_j: Vec3,
    /// Initial relative orientation `q_i⁻¹ q_j`.
    pub rel0: Quat,
}

/// Kinematic state of one beam end (a particle).
#[derive(Debug, Clone, Copy)]
pub struct BeamEnd<'a> {
    /// Centre \[m\].
    pub position: Vec3,
    /// Velocity \[m/s\] (for the axial damping).
    pub velocity: Vec3,
    /// Orientation.
    pub orientation: &'a Quat,
    /// Its rotation matrix (`orientation.to_rotation_matrix()`).
    pub rotation: Matrix3<f64>,
    /// Mass \[kg\].
    pub mass: f64,
}

/// Deformation measures of a beam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamStrain {
    /// Current length `l` \[m\].
    pub length: f64,
    /// Unit chord `i → j`.
    pub n: Vec3,
    /// Axial strain `ε = (l − l0)/l0`.
    pub strain: f64,
    /// Bending rotation vector of end `i` (`|θ_i| = Θ_i`) \[rad\].
    pub theta_i: Vec3,
    /// Bending rotation vector of end `j` \[rad\].
    pub theta_j: Vec3,
    /// Twist `τ` \[rad\].
    pub twist: f64,
    /// World direction of end `i`'s axis (`a_i`), the twist axis.
    pub axis_i: Vec3,
}

/// What the law returns for one beam: the force on `j` (the force on `i` is its opposite),
/// the torques on both ends and the load ratio.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BeamLoad {
    /// Force on particle `j` \[N\]; particle `i` feels `−force_j`.
    pub force_j: Vec3,
    /// Torque on particle `i` \[N m\].
    pub torque_i: Vec3,
    /// Torque on particle `j` \[N m\].
    pub torque_j: Vec3,
    /// Load ratio `(ε/ε_th)² + max(Θ_i, Θ_j)/Θ_th`.
    pub ratio: f64,
}

/// Rotation vector taking unit `n` to unit `a` (perpendicular to both).
#[inline]
fn rotation_vector(n: &Vec3, a: &Vec3) -> Vec3 {
    let c = n.cross(a);
    let s2 = c.norm_squared();
    let cos = n.dot(a);
    if cos > 0.0 && s2 < SERIES_LIMIT * cos * cos {
        let inv = 1.0 / cos;
        c * (atan_series(s2 * inv * inv) * inv)
    } else {
        let s = s2.sqrt();
        if s > 1e-300 {
            c * (s.atan2(cos) / s)
        } else {
            c
        }
    }
}

/// `x²` below which [`atan_series`] is used (`|x| < 0.06`, angles below 3.43°, which covers
/// every intact beam: they break at `Θ_th` = 3°).
pub(super) const SERIES_LIMIT: f64 = 0.0036;

/// `atan(x)/x` for `x² ≤ 0.0036` by its Taylor series to `x¹⁰` (truncation error
/// `< x¹²/13 < 2e-16`, i.e. round-off), evaluated in Estrin form (short dependency chain);
/// avoids a libm `atan2` per beam end.
#[inline]
pub(super) fn atan_series(x2: f64) -> f64 {
    let x4 = x2 * x2;
    let a = 1.0 - x2 * (1.0 / 3.0);
    let b = 1.0 / 5.0 - x2 * (1.0 / 7.0);
    let c = 1.0 / 9.0 - x2 * (1.0 / 11.0);
    a + x4 * (b + x4 * c)
}

/// Deformation of a beam between ends `i` and `j`.
#[inline]
pub fn beam_strain(rest: &BeamRest, ei: &BeamEnd, ej: &BeamEnd) -> BeamStrain {
    let c = ej.position - ei.position;
    let l = c.norm();
    let n = c * (1.0 / l);
    let a_i = ei.rotation * rest.dir_i;
    let a_j = ej.rotation * rest.dir_j;
    let theta_i = rotation_vector(&n, &a_i);
    let theta_j = rotation_vector(&n, &a_j);
    // Relative rotation since rest, in the body frame of i: D = (q_i⁻¹ q_j) rel0⁻¹; only its
    // scalar part and the component of its vector part along d_i are needed.
    let (w1, v1) = (ei.orientation.w, ei.orientation.imag());
    let (w2, v2) = (ej.orientation.w, ej.orientation.imag());
    let pw = w1 * w2 + v1.dot(&v2);
    let pv = w2 * (-v1) + w1 * v2 - v1.cross(&v2);
    let r = rest.rel0.quaternion();
    let (mut w, mut vd) = if r.i == 0.0 && r.j == 0.0 && r.k == 0.0 {
        (pw, pv.dot(&rest.dir_i))
    } else {
        let vr = r.imag();
        let dv = -pw * vr + r.w * pv - pv.cross(&vr);
        (pw * r.w + pv.dot(&vr), dv.dot(&rest.dir_i))
    };
    if w < 0.0 {
        w = -w;
        vd = -vd;
    }
    let twist = if vd * vd < SERIES_LIMIT * w * w {
        let t = vd / w;
        2.0 * t * atan_series(t * t)
    } else {
        2.0 * vd.atan2(w)
    };
    BeamStrain {
        length: l,
        n,
        strain: (l - rest.length) / rest.length,
        theta_i,
        theta_j,
        twist,
        axis_i: a_i,
    }
}

/// Load ratio of a deformation, `(max(ε,0)/ε_th)² + max(Θ_i, Θ_j)/Θ_th` by default
/// ([`BeamMaterial::ratio`]).
#[inline]
pub fn load_ratio(s: &BeamStrain, mat: &BeamMaterial) -> f64 {
    let theta = s
        .theta_i
        .norm_squared()
        .max(s.theta_j.norm_squared())
        .sqrt();
    mat.ratio(s.strain, mat.inv_strain_threshold, theta)
}

/// Stiffnesses `(EA/l0, EI/l0, GJ/l0)` of one beam, computed once per beam
/// ([`BeamMaterial::stiffness`]) \[N/m, N m, N m\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BeamStiffness {
    /// `EA/l0` \[N/m\].
    pub axial: f64,
    /// `EI/l0` \[N m\].
    pub bending: f64,
    /// `GJ/l0` \[N m\].
    pub torsion: f64,
}

impl BeamStiffness {
    /// The stiffnesses of `rest` in material `mat`.
    pub fn new(rest: &BeamRest, mat: &BeamMaterial) -> Self {
        let (axial, bending, torsion) = mat.stiffness(rest.radius, rest.length);
        Self {
            axial,
            bending,
            torsion,
        }
    }
}

/// Elastic forces, torques and load ratio of one beam (plus the axial damping if
/// `mat.damping_ratio > 0`).
#[inline]
pub fn beam_forces(rest: &BeamRest, ei: &BeamEnd, ej: &BeamEnd, mat: &BeamMaterial) -> BeamLoad {
    beam_forces_with(rest, &BeamStiffness::new(rest, mat), ei, ej, mat)
}

/// [`beam_forces`] with the beam's stiffnesses precomputed.
#[inline]
pub fn beam_forces_with(
    rest: &BeamRest,
    k: &BeamStiffness,
    ei: &BeamEnd,
    ej: &BeamEnd,
    mat: &BeamMaterial,
) -> BeamLoad {
    let s = beam_strain(rest, ei, ej);
    let (k_ax, k_b, k_t) = (k.axial, k.bending, k.torsion);
    let n = s.n;
    let mut f_axial = -k_ax * (s.length - rest.length);
    if mat.damping_ratio > 0.0 {
        let m_star = ei.mass * ej.mass / (ei.mass + ej.mass);
        let c = 2.0 * mat.damping_ratio * (m_star * k_ax).sqrt();
        f_axial -= c * n.dot(&(ej.velocity - ei.velocity));
    }
    let m_i = k_b * (4.0 * s.theta_i + 2.0 * s.theta_j);
    let m_j = k_b * (2.0 * s.theta_i + 4.0 * s.theta_j);
    let shear = (m_i + m_j).cross(&n) * (1.0 / s.length);
    let t_twist = (k_t * s.twist) * s.axis_i;
    BeamLoad {
        force_j: f_axial * n + shear,
        torque_i: t_twist - m_i,
        torque_j: -t_twist - m_j,
        ratio: load_ratio(&s, mat),
    }
}

/// Number of beams of one chunk of [`super::beam_chunk::beam_forces_chunk`]: 8, one AVX-512 register or two
/// AVX2 registers per quantity (two independent dependency chains, which the out-of-order
/// core overlaps: the law is latency-bound on 4 lanes).
pub const LANES: usize = 8;
/// One value per lane.
pub type Lanes = [f64; LANES];

/// Elastic energy stored in one beam \[J\].
pub fn beam_energy(rest: &BeamRest, ei: &BeamEnd, ej: &BeamEnd, mat: &BeamMaterial) -> f64 {
    let s = beam_strain(rest, ei, ej);
    let (k_ax, k_b, k_t) = mat.stiffness(rest.radius, rest.length);
    let dl = s.length - rest.length;
    0.5 * k_ax * dl * dl
        + k_b
            * (2.0 * s.theta_i.norm_squared()
                + 2.0 * s.theta_i.dot(&s.theta_j)
                + 2.0 * s.theta_j.norm_squared())
        + 0.5 * k_t * s.twist * s.twist
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::dem::params::BeamParams;
    use crate::dem::solid::beam_chunk::{beam_forces_chunk, BeamChunk, EndLanes};

    /// The three readings of a compressed beam's bending (`ε = −3.75 %`, `Θ = 2 Θ_th`, the
    /// median first broken beam of issue 22 is `−3.75 %`, `3.03°`), and all three agree on a
    /// stretched beam (`ε = +1 %`, `Θ = Θ_th/2`: `0.25 + 0.5`).
    #[test]
    fn compressed_bending_rules() {
        use crate::dem::params::CompressedBending as C;
        let ratio = |rule, dl: f64, theta_rel: f64| {
            let m = BeamMaterial::new(&BeamParams {
                compressed_bending: rule,
                ..BeamParams::default()
            });
            // l0 = 1: dl is the strain.
            m.ratio(
                dl,
                m.inv_strain_threshold,
                theta_rel / m.inv_bending_threshold,
            )
        };
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        assert!(close(ratio(C::Breaks, -0.0375, 2.0), 2.0));
        assert_eq!(ratio(C::Never, -0.0375, 2.0), 0.0);
        assert!(close(ratio(C::Offset, -0.0375, 2.0), 2.0 - 1.875));
        assert_eq!(ratio(C::Offset, -0.0375, 1.5), 0.0);
        // A beam shortened by |ε| breaks at Θ_th (1 + |ε|/ε_th) under `offset`.
        assert!(close(ratio(C::Offset, -0.02, 2.0), 1.0));
        // `threshold`: a compressed beam breaks at f Θ_th (f = 3 by default), whatever |ε|.
        assert!(close(ratio(C::Threshold, -0.0375, 2.0), 2.0 / 3.0));
        assert!(close(ratio(C::Threshold, -0.001, 3.0), 1.0));
        for rule in [C::Breaks, C::Never, C::Offset, C::Threshold] {
            assert!(close(ratio(rule, 0.01, 0.5), 0.75), "{rule:?}");
            assert!(close(ratio(rule, 0.0, 1.0), 1.0), "{rule:?}");
        }
    }

    /// The lane form of the ratio gives the scalar form's bits under every rule.
    #[test]
    fn ratio_lanes_equals_ratio() {
        for rule in [
            CompressedBending::Breaks,
            CompressedBending::Never,
            CompressedBending::Offset,
            CompressedBending::Threshold,
        ] {
            let mat = BeamMaterial::new(&BeamParams {
                compressed_bending: rule,
                ..BeamParams::default()
            });
            let dl = [-2e-5, -1e-6, 0.0, 1e-7, 3e-6, 1e-5, -0.0, 2e-5];
            let inv = [2e5; LANES];
            let theta = [0.0, 0.01, 0.05, 0.0, 0.03, 0.06, 0.02, 0.0];
            let r = mat.ratio_lanes(&dl, &inv, &theta);
            for k in 0..LANES {
                assert_eq!(r[k].to_bits(), mat.ratio(dl[k], inv[k], theta[k]).to_bits());
            }
        }
    }

    fn rest() -> BeamRest {
        BeamRest {
            length: 5e-4,
            radius: 2.5e-4,
            dir_i: Vec3::x(),
            dir_j: Vec3::x(),
            rel0: Quat::identity(),
        }
    }

    /// Random beams of equal initial end orientation `q0` (`rel0 = 1`), each end turned a
    /// little and moved a little, as one chunk, with their scalar loads.
    pub(crate) fn random_chunk(
        rng: &mut rand_chacha::ChaCha8Rng,
        mat: &BeamMaterial,
    ) -> (BeamChunk, EndLanes, EndLanes, [BeamLoad; LANES]) {
        random_chunk_turned(rng, mat, 3.0)
    }

    /// [`random_chunk`] with the beams' common orientation `q0` turned by up to `spin` (per
    /// component of its rotation vector) \[rad\] from the reference in which `d` is given,
    /// with the rest directions `d = q0⁻¹ n0` (i.e. `d` and `n0` differ by `q0`).
    #[allow(clippy::needless_range_loop)]
    pub(crate) fn random_chunk_turned(
        rng: &mut rand_chacha::ChaCha8Rng,
        mat: &BeamMaterial,
        spin: f64,
    ) -> (BeamChunk, EndLanes, EndLanes, [BeamLoad; LANES]) {
        use rand::RngExt;
        let mut small = |s: f64| {
            Vec3::new(
                rng.random_range(-s..s),
                rng.random_range(-s..s),
                rng.random_range(-s..s),
            )
        };
        let (mut chunk, mut ei_l, mut ej_l) = (
            BeamChunk::default(),
            EndLanes::default(),
            EndLanes::default(),
        );
        let mut expected = [BeamLoad::default(); LANES];
        for l in 0..LANES {
            let n0 = (Vec3::x() + small(0.5)).normalize();
            let q0 = Quat::from_scaled_axis(small(spin));
            let qi = Quat::from_scaled_axis(small(0.02)) * q0;
            let qj = Quat::from_scaled_axis(small(0.02)) * q0;
            let d = q0.inverse() * n0;
            let rest = BeamRest {
                length: 5e-4,
                radius: 2.5e-4,
                dir_i: d,
                dir_j: d,
                rel0: Quat::identity(),
            };
            let (ri, rj) = (
                *qi.to_rotation_matrix().matrix(),
                *qj.to_rotation_matrix().matrix(),
            );
            let xi = small(1e-3);
            let xj = xi + n0 * 5e-4 * 1.01 + small(5e-6);
            let ei = BeamEnd {
                position: xi,
                velocity: Vec3::zeros(),
                orientation: &qi,
                rotation: ri,
                mass: 1.0,
            };
            let ej = BeamEnd {
                position: xj,
                orientation: &qj,
                rotation: rj,
                ..ei
            };
            let k = BeamStiffness::new(&rest, mat);
            expected[l] = beam_forces_with(&rest, &k, &ei, &ej, mat);
            for a in 0..3 {
                ei_l.x[a][l] = xi[a];
                ej_l.x[a][l] = xj[a];
                chunk.d[a][l] = d[a];
            }
            for (e, (a, b)) in [(qi.w, qj.w)]
                .into_iter()
                .chain((0..3).map(|a| (qi.imag()[a], qj.imag()[a])))
                .enumerate()
            {
                ei_l.q[e][l] = a;
                ej_l.q[e][l] = b;
            }
            chunk.l0[l] = rest.length;
            chunk.inv_l0_strain[l] = mat.inv_strain_threshold / rest.length;
            chunk.k_ax[l] = k.axial;
            chunk.k_b[l] = k.bending;
            chunk.k_t[l] = k.torsion;
            chunk.live[l] = u64::MAX;
        }
        (chunk, ei_l, ej_l, expected)
    }

    /// The SIMD chunk law against the scalar law. The lanes rotate `d` by the quaternion
    /// instead of the matrix and take the reciprocals from one division: a few ulp of
    /// difference in the inputs of angles of 1e-2, i.e. ~1e-14 relative.
    #[test]
    fn chunk_law_equals_scalar_law() {
        use rand::SeedableRng;
        let mat = BeamMaterial::new(&BeamParams::default());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..50 {
            let (chunk, ei, ej, expected) = random_chunk(&mut rng, &mat);
            let got = beam_forces_chunk(&chunk, &ei, &ej, &mat);
            for (l, e) in expected.iter().enumerate() {
                assert!(got.ok[l]);
                let lane = |v: &[Lanes; 3]| Vec3::new(v[0][l], v[1][l], v[2][l]);
                let close = |a: &Vec3, b: &Vec3| (a - b).norm() <= 1e-12 * b.norm().max(1e-30);
                assert!(close(&lane(&got.force_j), &e.force_j), "{got:?} vs {e:?}");
                assert!(close(&lane(&got.torque_i), &e.torque_i), "{got:?} vs {e:?}");
                assert!(close(&lane(&got.torque_j), &e.torque_j), "{got:?} vs {e:?}");
                assert!(
                    (got.ratio[l] - e.ratio).abs() <= 1e-12 * e.ratio,
                    "{got:?} vs {e:?}"
                );
            }
        }
    }

    /// A dead lane (broken beam or padding) gives exact zeros and never asks for the scalar
    /// law, whatever its geometry (here: ends on top of each other and turned by 180°).
    #[test]
    fn dead_lanes_give_zero() {
        use rand::SeedableRng;
        let mat = BeamMaterial::new(&BeamParams::default());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
        let (mut chunk, mut ei, ej, _) = random_chunk(&mut rng, &mat);
        chunk.live[1] = 0;
        chunk.live[2] = 0;
        for a in 0..3 {
            ei.x[a][1] = ej.x[a][1];
        }
        ei.q[0][2] = 0.0;
        ei.q[1][2] = 1.0;
        let got = beam_forces_chunk(&chunk, &ei, &ej, &mat);
        for l in [1, 2] {
            assert!(got.ok[l]);
            assert_eq!(got.ratio[l].to_bits(), 0);
            for v in [&got.force_j, &got.torque_i, &got.torque_j] {
                assert!((0..3).all(|a| v[a][l].to_bits() == 0));
            }
        }
        assert!(got.ok[0] && got.ratio[0] > 0.0);
    }

    #[test]
    fn atan_series_matches_libm() {
        for k in 0..=1000 {
            let x = 0.06 * k as f64 / 1000.0;
            let exact = if x == 0.0 { 1.0 } else { x.atan() / x };
            // Both sides carry up to ~1 ulp of round-off (1.1e-16 each).
            assert!((atan_series(x * x) - exact).abs() < 4.5e-16, "x = {x}");
        }
    }

    #[test]
    fn axial_force_is_ea_over_l0_times_elongation() {
        // E^b = 6 GPa (the table1-beams modulus); the beam radius is the rest record's.
        let mat = BeamMaterial::new(&BeamParams {
            modulus: 6e9,
            ..BeamParams::default()
        });
        let q = Quat::identity();
        let r = Matrix3::identity();
        let end = |x: Vec3| BeamEnd {
            position: x,
            velocity: Vec3::zeros(),
            orientation: &q,
            rotation: r,
            mass: 1.0,
        };
        let dl = 1e-6;
        let load = beam_forces(
            &rest(),
            &end(Vec3::zeros()),
            &end(Vec3::x() * (5e-4 + dl)),
            &mat,
        );
        let ea = 6e9 * PI * 2.5e-4 * 2.5e-4;
        let expected = -ea / 5e-4 * dl;
        assert!((load.force_j.x - expected).abs() < 1e-12 * ea);
        let eps: f64 = dl / 5e-4;
        assert!((load.ratio - (eps / 0.02).powi(2)).abs() < 1e-12);
    }

    /// A straight beam shortened by 1.5 ε_th: ratio (1.5)² = 2.25 when compression counts (the
    /// rule as written), 0 when it does not; a stretched one is the same either way. Scalar
    /// law and SIMD chunk alike. The force does not depend on the rule.
    #[test]
    fn compression_counts_only_when_asked() {
        let q = Quat::identity();
        let r = Matrix3::identity();
        let end = |x: Vec3| BeamEnd {
            position: x,
            velocity: Vec3::zeros(),
            orientation: &q,
            rotation: r,
            mass: 1.0,
        };
        // The signed axial term goes with the `breaks` bending rule (the only one it allows).
        let mut p = BeamParams {
            compressed_bending: CompressedBending::Breaks,
            ..BeamParams::default()
        };
        for (counts, expected) in [(true, 2.25), (false, 0.0)] {
            p.compression_breaks = counts;
            let mat = BeamMaterial::new(&p);
            let l0 = 5e-4;
            let short = beam_forces(
                &rest(),
                &end(Vec3::zeros()),
                &end(Vec3::x() * (l0 * (1.0 - 1.5 * 0.02))),
                &mat,
            );
            assert!(
                (short.ratio - expected).abs() < 1e-12,
                "{counts}: {short:?}"
            );
            assert!(short.force_j.x > 0.0);
            let long = beam_forces(
                &rest(),
                &end(Vec3::zeros()),
                &end(Vec3::x() * (l0 * (1.0 + 1.5 * 0.02))),
                &mat,
            );
            assert!((long.ratio - 2.25).abs() < 1e-12, "{counts}: {long:?}");
            // The chunk law: lane 0 compressed by 1.5 ε_th along its own direction.
            use rand::SeedableRng;
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
            let (mut chunk, mut ei, mut ej, _) = random_chunk(&mut rng, &mat);
            let d = Vec3::new(chunk.d[0][0], chunk.d[1][0], chunk.d[2][0]);
            let qi = Quat::from_quaternion(nalgebra::Quaternion::new(
                ei.q[0][0], ei.q[1][0], ei.q[2][0], ei.q[3][0],
            ));
            let n = qi * d;
            for a in 0..4 {
                ej.q[a][0] = ei.q[a][0];
            }
            for a in 0..3 {
                ei.x[a][0] = 0.0;
                ej.x[a][0] = n[a] * l0 * (1.0 - 1.5 * 0.02);
            }
            chunk.l0[0] = l0;
            let got = beam_forces_chunk(&chunk, &ei, &ej, &mat);
            assert!(got.ok[0]);
            assert!(
                (got.ratio[0] - expected).abs() < 1e-9,
                "{counts}: {}",
                got.ratio[0]
            );
        }
    }
}
