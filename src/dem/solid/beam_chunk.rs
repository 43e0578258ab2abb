//! The beam law of [`LANES`] beams at once (docs/dem.md §3): the same equations as
//! [`super::beam_law::beam_forces`], on beams laid out component by component ([`BeamChunk`],
//! [`EndLanes`]) so that the law runs with SIMD instructions; what the world's force loop calls.

use super::beam_law::{atan_series, BeamMaterial, Lanes, LANES, SERIES_LIMIT};

type L = Lanes;

/// Static data of [`LANES`] beams, component by component (structure of lanes), built once
/// when the world is built, so that the law runs with SIMD instructions (4 beams per AVX2
/// instruction) without re-transposing it every step. Valid for beams whose ends start with
/// the same orientation (`rel0 = 1`, `d_i = d_j = d`): every world starts at identity
/// orientations and only rotates rigidly (see [`crate::dem::dynamics::world::DemWorld`]).
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
pub struct BeamChunk {
    /// Initial chord `d` in the body frames of both ends.
    pub d: [L; 3],
    /// Rest length `l0` \[m\].
    pub l0: L,
    /// `1/(l0 ε_th)` \[1/m\].
    pub inv_l0_strain: L,
    /// `EA/l0` \[N/m\].
    pub k_ax: L,
    /// `EI/l0` \[N m\].
    pub k_b: L,
    /// `GJ/l0` \[N m\].
    pub k_t: L,
    /// All bits set for a live (intact) lane, 0 for a broken beam or a padding lane: the
    /// outputs are masked with it, so broken beams never leave the SIMD path.
    pub live: [u64; LANES],
}

/// Kinematic inputs of one end of [`LANES`] beams: centres and orientation quaternions
/// (`w, x, y, z`), per component.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
pub struct EndLanes {
    /// Centre \[m\].
    pub x: [L; 3],
    /// Orientation quaternion `w, x, y, z`.
    pub q: [L; 4],
}

/// Outputs of [`beam_forces_chunk`] (0 in dead lanes).
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
pub struct ChunkLoads {
    /// Force on `j` \[N\] (`i` feels its opposite).
    pub force_j: [L; 3],
    /// Torque on `i` \[N m\].
    pub torque_i: [L; 3],
    /// Torque on `j` \[N m\].
    pub torque_j: [L; 3],
    /// Load ratio.
    pub ratio: L,
    /// Whether the small-angle series applied (always true in dead lanes); a live lane with
    /// `false` must be redone with [`beam_forces_with`](super::beam_law::beam_forces_with).
    pub ok: [bool; LANES],
}

#[inline(always)]
fn lmap(f: impl Fn(usize) -> f64) -> L {
    let mut r = [0.0; LANES];
    for (k, v) in r.iter_mut().enumerate() {
        *v = f(k);
    }
    r
}

#[inline(always)]
fn vmap(f: impl Fn(usize, usize) -> f64) -> [L; 3] {
    [lmap(|k| f(0, k)), lmap(|k| f(1, k)), lmap(|k| f(2, k))]
}

#[inline(always)]
fn cross3(a: &[L; 3], b: &[L; 3]) -> [L; 3] {
    [
        lmap(|k| a[1][k] * b[2][k] - a[2][k] * b[1][k]),
        lmap(|k| a[2][k] * b[0][k] - a[0][k] * b[2][k]),
        lmap(|k| a[0][k] * b[1][k] - a[1][k] * b[0][k]),
    ]
}

#[inline(always)]
fn dot3(a: &[L; 3], b: &[L; 3]) -> L {
    lmap(|k| a[0][k] * b[0][k] + a[1][k] * b[1][k] + a[2][k] * b[2][k])
}

/// `v` rotated by the unit quaternion `(w, u)`: `t = 2 u × v`, `v + w t + u × t`.
#[inline(always)]
fn rotate(q: &[L; 4], v: &[L; 3]) -> [L; 3] {
    let u = [q[1], q[2], q[3]];
    let t0 = cross3(&u, v);
    let t = vmap(|a, k| 2.0 * t0[a][k]);
    let ut = cross3(&u, &t);
    vmap(|a, k| v[a][k] + q[0][k] * t[a][k] + ut[a][k])
}

#[inline(always)]
fn mask(v: f64, m: u64) -> f64 {
    f64::from_bits(v.to_bits() & m)
}

/// The undamped beam law for [`LANES`] beams at once (same equations as [`beam_forces`](super::beam_law::beam_forces), for
/// `rel0 = 1` and `d_i = d_j`), on the small-angle series branch of the bending and twist
/// angles. The three reciprocals `1/cos Θ_i`, `1/cos Θ_j`, `1/w` come from one division; the
/// end directions from the quaternions; so lanes differ from the scalar law by round-off.
#[inline(always)]
pub fn beam_forces_chunk(
    b: &BeamChunk,
    ei: &EndLanes,
    ej: &EndLanes,
    mat: &BeamMaterial,
) -> ChunkLoads {
    let c = vmap(|a, k| ej.x[a][k] - ei.x[a][k]);
    let l = lmap(|k| (c[0][k] * c[0][k] + c[1][k] * c[1][k] + c[2][k] * c[2][k]).sqrt());
    let il = lmap(|k| 1.0 / l[k]);
    let n = vmap(|a, k| c[a][k] * il[k]);
    let a_i = rotate(&ei.q, &b.d);
    let a_j = rotate(&ej.q, &b.d);
    // Bending: θ = (n × a) atan(s/cos)/s, s = |n × a|, by the series of atan(x)/x.
    let ci = cross3(&n, &a_i);
    let cj = cross3(&n, &a_j);
    let s2i = dot3(&ci, &ci);
    let s2j = dot3(&cj, &cj);
    let cos_i = dot3(&n, &a_i);
    let cos_j = dot3(&n, &a_j);
    // Twist: P = q_i⁻¹ q_j (= D for rel0 = 1); P.w and P.v · d.
    let (qi, qj) = (&ei.q, &ej.q);
    let v1 = [qi[1], qi[2], qi[3]];
    let v2 = [qj[1], qj[2], qj[3]];
    let pw = lmap(|k| {
        qi[0][k] * qj[0][k] + (v1[0][k] * v2[0][k] + v1[1][k] * v2[1][k] + v1[2][k] * v2[2][k])
    });
    let v12 = cross3(&v1, &v2);
    let pv = vmap(|a, k| qj[0][k] * -v1[a][k] + qi[0][k] * v2[a][k] - v12[a][k]);
    let vd0 = dot3(&pv, &b.d);
    let w = lmap(|k| pw[k].abs());
    let vd = lmap(|k| if pw[k] < 0.0 { -vd0[k] } else { vd0[k] });
    let mut ok = [true; LANES];
    for k in 0..LANES {
        let series = cos_i[k] > 0.0
            && s2i[k] < SERIES_LIMIT * cos_i[k] * cos_i[k]
            && cos_j[k] > 0.0
            && s2j[k] < SERIES_LIMIT * cos_j[k] * cos_j[k]
            && vd[k] * vd[k] < SERIES_LIMIT * w[k] * w[k];
        ok[k] = series || b.live[k] == 0;
    }
    let r = lmap(|k| 1.0 / (cos_i[k] * cos_j[k] * w[k]));
    let inv_i = lmap(|k| r[k] * (cos_j[k] * w[k]));
    let inv_j = lmap(|k| r[k] * (cos_i[k] * w[k]));
    let inv_w = lmap(|k| r[k] * (cos_i[k] * cos_j[k]));
    let fi = lmap(|k| atan_series(s2i[k] * inv_i[k] * inv_i[k]) * inv_i[k]);
    let fj = lmap(|k| atan_series(s2j[k] * inv_j[k] * inv_j[k]) * inv_j[k]);
    let th_i = vmap(|a, k| ci[a][k] * fi[k]);
    let th_j = vmap(|a, k| cj[a][k] * fj[k]);
    let twist = lmap(|k| {
        let t = vd[k] * inv_w[k];
        2.0 * t * atan_series(t * t)
    });
    // Forces and torques.
    let dl = lmap(|k| l[k] - b.l0[k]);
    let f_axial = lmap(|k| -b.k_ax[k] * dl[k]);
    let m_i = vmap(|a, k| b.k_b[k] * (4.0 * th_i[a][k] + 2.0 * th_j[a][k]));
    let m_j = vmap(|a, k| b.k_b[k] * (2.0 * th_i[a][k] + 4.0 * th_j[a][k]));
    let m_s = vmap(|a, k| m_i[a][k] + m_j[a][k]);
    let shear = cross3(&m_s, &n);
    let kt = lmap(|k| b.k_t[k] * twist[k]);
    let force_j = vmap(|a, k| mask(f_axial[k] * n[a][k] + shear[a][k] * il[k], b.live[k]));
    let torque_i = vmap(|a, k| mask(kt[k] * a_i[a][k] - m_i[a][k], b.live[k]));
    let torque_j = vmap(|a, k| mask(-(kt[k] * a_i[a][k]) - m_j[a][k], b.live[k]));
    let t2i = dot3(&th_i, &th_i);
    let t2j = dot3(&th_j, &th_j);
    let ratio = lmap(|k| {
        let theta = t2i[k].max(t2j[k]).sqrt();
        mask(mat.ratio(dl[k], b.inv_l0_strain[k], theta), b.live[k])
    });
    ChunkLoads {
        force_j,
        torque_i,
        torque_j,
        ratio,
        ok,
    }
}
