//! The beam law of [`super::beam_chunk::beam_forces_chunk`] in mixed precision (issue 25,
//! `[time] precision = "mixed"`): the relative quantities that cancel are formed in f64, the
//! law itself runs in f32, eight beams per 256-bit register instead of four.
//!
//! What is f64 and why:
//! * the chord `c = x_j − x_i` (a difference of two absolute positions: in f32 the positions
//!   of a 12 mm body would carry 1e-9 m of round-off, 2e-6 of a rest length), its length `l`
//!   and the elongation `dl = l − l0` (the axial force is the stiffest term: `dl` is 1e-5 of
//!   `l0` at a strain of 1e-5, which f32 could not resolve as `l − l0` but keeps to 6e-8 as a
//!   value);
//! * the load ratio's arithmetic (`dl`, `1/(l0 ε_th)`; the largest bending angle enters as
//!   f32 — its relative error, about 1e-6 at a breaking angle, moves the moment a beam breaks
//!   by far less than one step);
//! * everything outside the law: positions, velocities, orientations, the force and torque
//!   sums (the outputs are widened to f64 before they are summed).
//!
//! What is f32: the chord direction `n`, the end directions `a = q d q⁻¹` (unit vectors, from
//! the f32 quaternions: a rotation error of about 1e-7 rad), the bending and twist angles, the
//! moments, the shear and the torques. Their error is relative to the loads themselves, about
//! 1e-6 of the loads at breaking (f32 has 24 bits), except for the bending angles of a beam at
//! rest, which carry an absolute error of about 1e-7 rad (a moment of `4 EI/l0 · 1e-7`, 3e-7 of
//! the moment at `Θ_th` = 3°). The small-angle series of `atan(x)/x` stops at `x⁴`: its
//! truncation, `x⁶/7 < 7e-9` for `x² ≤ 0.0036`, is below f32's round-off.
//!
//! The tolerances this gives on whole scenes (energy balance, breaking, rebound, phases,
//! sequences) are stated and tested in `tests/dem_mixed_precision.rs`.

use super::beam_chunk::{BeamChunk, ChunkLoads, EndLanes};
use super::beam_law::{BeamMaterial, Lanes, LANES};

/// Eight f32 lanes.
type M = [f32; LANES];

/// `x²` below which the series applies (as [`super::beam_law`]'s limit, in f32).
const SERIES_LIMIT: f32 = 0.0036;

#[inline(always)]
fn mmap(f: impl Fn(usize) -> f32) -> M {
    let mut r = [0.0f32; LANES];
    for (k, v) in r.iter_mut().enumerate() {
        *v = f(k);
    }
    r
}

#[inline(always)]
fn mvmap(f: impl Fn(usize, usize) -> f32) -> [M; 3] {
    [mmap(|k| f(0, k)), mmap(|k| f(1, k)), mmap(|k| f(2, k))]
}

#[inline(always)]
fn lmap(f: impl Fn(usize) -> f64) -> Lanes {
    let mut r = [0.0; LANES];
    for (k, v) in r.iter_mut().enumerate() {
        *v = f(k);
    }
    r
}

#[inline(always)]
fn cross3(a: &[M; 3], b: &[M; 3]) -> [M; 3] {
    [
        mmap(|k| a[1][k] * b[2][k] - a[2][k] * b[1][k]),
        mmap(|k| a[2][k] * b[0][k] - a[0][k] * b[2][k]),
        mmap(|k| a[0][k] * b[1][k] - a[1][k] * b[0][k]),
    ]
}

#[inline(always)]
fn dot3(a: &[M; 3], b: &[M; 3]) -> M {
    mmap(|k| a[0][k] * b[0][k] + a[1][k] * b[1][k] + a[2][k] * b[2][k])
}

/// The turn `Δa` of the rest direction `d` by the unit quaternion `q = (w, u)`
/// (`q d q⁻¹ = d + Δa`, `Δa = w t + u × t`, `t = 2 u × d`), and the bending vector
/// `n × (d + Δa)` for the chord direction `n = d + Δn`, as `d × (Δa − Δn) + Δn × Δa`.
#[inline(always)]
fn bend(q: &[M; 4], d: &[M; 3], dn: &[M; 3]) -> ([M; 3], [M; 3]) {
    let u = [q[1], q[2], q[3]];
    let t0 = cross3(&u, d);
    let t = mvmap(|a, k| 2.0 * t0[a][k]);
    let ut = cross3(&u, &t);
    let da = mvmap(|a, k| q[0][k] * t[a][k] + ut[a][k]);
    let e = mvmap(|a, k| da[a][k] - dn[a][k]);
    let x = cross3(d, &e);
    let y = cross3(dn, &da);
    (da, mvmap(|a, k| x[a][k] + y[a][k]))
}

/// `atan(x)/x` for `x² ≤ 0.0036` to `x⁴` (truncation `< 7e-9`, below f32's round-off).
#[inline(always)]
fn atan_series(x2: f32) -> f32 {
    1.0 - x2 * (1.0 / 3.0 - x2 * (1.0 / 5.0))
}

#[inline(always)]
fn narrow_lanes(v: &Lanes) -> M {
    mmap(|k| v[k] as f32)
}

#[inline(always)]
fn mask(v: f32, m: u64) -> f64 {
    f64::from_bits((v as f64).to_bits() & m)
}

/// The f32 inputs of the law of [`LANES`] beams ([`narrow`]), as whole 256-bit lanes.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(32))]
pub struct MixedIn {
    /// `Δn = n − d`, the chord direction's departure from the rest direction.
    pub dn: [M; 3],
    /// The rest direction `d`.
    pub d: [M; 3],
    /// Orientation quaternions of the ends (`w, x, y, z`).
    pub qi: [M; 4],
    /// See `qi`.
    pub qj: [M; 4],
    /// `1/l` \[1/m\].
    pub il: M,
    /// `l − l0` \[m\].
    pub dl: M,
    /// `EA/l0`, `EI/l0`, `GJ/l0`.
    pub k_ax: M,
    /// See `k_ax`.
    pub k_b: M,
    /// See `k_ax`.
    pub k_t: M,
}

/// The f32 outputs of [`law`].
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(32))]
pub struct MixedOut {
    /// Force on `j`.
    pub force_j: [M; 3],
    /// Torque on `i`.
    pub torque_i: [M; 3],
    /// Torque on `j`.
    pub torque_j: [M; 3],
    /// The larger bending angle of the two ends \[rad\].
    pub theta: M,
    /// Whether the small-angle series applied.
    pub series: [bool; LANES],
}

/// The f64 stage before the law: the chord, its length and elongation (returned, f64), and
/// the departures and constants narrowed to f32.
#[inline(always)]
pub fn narrow(b: &BeamChunk, ei: &EndLanes, ej: &EndLanes) -> (MixedIn, Lanes) {
    let c = [
        lmap(|k| ej.x[0][k] - ei.x[0][k]),
        lmap(|k| ej.x[1][k] - ei.x[1][k]),
        lmap(|k| ej.x[2][k] - ei.x[2][k]),
    ];
    let l = lmap(|k| (c[0][k] * c[0][k] + c[1][k] * c[1][k] + c[2][k] * c[2][k]).sqrt());
    let dl = lmap(|k| l[k] - b.l0[k]);
    let il = lmap(|k| 1.0 / l[k]);
    let q4 = |q: &[Lanes; 4]| {
        [
            narrow_lanes(&q[0]),
            narrow_lanes(&q[1]),
            narrow_lanes(&q[2]),
            narrow_lanes(&q[3]),
        ]
    };
    let inp = MixedIn {
        dn: mvmap(|a, k| (c[a][k] * il[k] - b.d[a][k]) as f32),
        d: [
            narrow_lanes(&b.d[0]),
            narrow_lanes(&b.d[1]),
            narrow_lanes(&b.d[2]),
        ],
        qi: q4(&ei.q),
        qj: q4(&ej.q),
        il: narrow_lanes(&il),
        dl: narrow_lanes(&dl),
        k_ax: narrow_lanes(&b.k_ax),
        k_b: narrow_lanes(&b.k_b),
        k_t: narrow_lanes(&b.k_t),
    };
    (inp, dl)
}

/// The law in f32 (same equations as [`super::beam_chunk::beam_forces_chunk`], on the
/// departures of [`MixedIn`]).
#[inline(always)]
pub fn law(x: &MixedIn) -> MixedOut {
    let (d, dn, qi, qj) = (&x.d, &x.dn, &x.qi, &x.qj);
    let n = mvmap(|a, k| d[a][k] + dn[a][k]);
    // End directions a = d + Δa; the bending vector n × a = d × (Δa − Δn) + Δn × Δa.
    let (da_i, ci) = bend(qi, d, dn);
    let (da_j, cj) = bend(qj, d, dn);
    let a_i = mvmap(|a, k| d[a][k] + da_i[a][k]);
    let a_j = mvmap(|a, k| d[a][k] + da_j[a][k]);
    let s2i = dot3(&ci, &ci);
    let s2j = dot3(&cj, &cj);
    let cos_i = dot3(&n, &a_i);
    let cos_j = dot3(&n, &a_j);
    let v1 = [qi[1], qi[2], qi[3]];
    let v2 = [qj[1], qj[2], qj[3]];
    let pw = mmap(|k| {
        qi[0][k] * qj[0][k] + (v1[0][k] * v2[0][k] + v1[1][k] * v2[1][k] + v1[2][k] * v2[2][k])
    });
    let v12 = cross3(&v1, &v2);
    let pv = mvmap(|a, k| qj[0][k] * -v1[a][k] + qi[0][k] * v2[a][k] - v12[a][k]);
    let vd0 = dot3(&pv, d);
    let w = mmap(|k| pw[k].abs());
    let vd = mmap(|k| if pw[k] < 0.0 { -vd0[k] } else { vd0[k] });
    let mut series = [true; LANES];
    for k in 0..LANES {
        series[k] = cos_i[k] > 0.0
            && s2i[k] < SERIES_LIMIT * cos_i[k] * cos_i[k]
            && cos_j[k] > 0.0
            && s2j[k] < SERIES_LIMIT * cos_j[k] * cos_j[k]
            && vd[k] * vd[k] < SERIES_LIMIT * w[k] * w[k];
    }
    let r = mmap(|k| 1.0 / (cos_i[k] * cos_j[k] * w[k]));
    let inv_i = mmap(|k| r[k] * (cos_j[k] * w[k]));
    let inv_j = mmap(|k| r[k] * (cos_i[k] * w[k]));
    let inv_w = mmap(|k| r[k] * (cos_i[k] * cos_j[k]));
    let fi = mmap(|k| atan_series(s2i[k] * inv_i[k] * inv_i[k]) * inv_i[k]);
    let fj = mmap(|k| atan_series(s2j[k] * inv_j[k] * inv_j[k]) * inv_j[k]);
    let th_i = mvmap(|a, k| ci[a][k] * fi[k]);
    let th_j = mvmap(|a, k| cj[a][k] * fj[k]);
    let twist = mmap(|k| {
        let t = vd[k] * inv_w[k];
        2.0 * t * atan_series(t * t)
    });
    let f_axial = mmap(|k| -x.k_ax[k] * x.dl[k]);
    let m_i = mvmap(|a, k| x.k_b[k] * (4.0 * th_i[a][k] + 2.0 * th_j[a][k]));
    let m_j = mvmap(|a, k| x.k_b[k] * (2.0 * th_i[a][k] + 4.0 * th_j[a][k]));
    let m_s = mvmap(|a, k| m_i[a][k] + m_j[a][k]);
    let shear = cross3(&m_s, &n);
    let kt = mmap(|k| x.k_t[k] * twist[k]);
    let t2i = dot3(&th_i, &th_i);
    let t2j = dot3(&th_j, &th_j);
    MixedOut {
        force_j: mvmap(|a, k| f_axial[k] * n[a][k] + shear[a][k] * x.il[k]),
        torque_i: mvmap(|a, k| kt[k] * a_i[a][k] - m_i[a][k]),
        torque_j: mvmap(|a, k| -(kt[k] * a_i[a][k]) - m_j[a][k]),
        theta: mmap(|k| t2i[k].max(t2j[k]).sqrt()),
        series,
    }
}

/// The load ratios of the lanes from the f64 elongation and the f32 angle (0 in dead lanes).
#[inline(always)]
pub fn ratios(o: &MixedOut, dl: &Lanes, b: &BeamChunk, mat: &BeamMaterial) -> Lanes {
    let r = mat.ratio_lanes(dl, &b.inv_l0_strain, &lmap(|k| o.theta[k] as f64));
    lmap(|k| f64::from_bits(r[k].to_bits() & b.live[k]))
}

/// The f64 stage after the law: loads widened and masked, the load ratio from the f64
/// elongation.
#[inline(always)]
pub fn widen(o: &MixedOut, dl: &Lanes, b: &BeamChunk, mat: &BeamMaterial) -> ChunkLoads {
    let w = |v: &[M; 3]| {
        [
            lmap(|k| mask(v[0][k], b.live[k])),
            lmap(|k| mask(v[1][k], b.live[k])),
            lmap(|k| mask(v[2][k], b.live[k])),
        ]
    };
    let mut ok = [false; LANES];
    for (k, ok) in ok.iter_mut().enumerate() {
        *ok = o.series[k] || b.live[k] == 0;
    }
    ChunkLoads {
        force_j: w(&o.force_j),
        torque_i: w(&o.torque_i),
        torque_j: w(&o.torque_j),
        ratio: ratios(o, dl, b, mat),
        ok,
    }
}

/// The undamped beam law for [`LANES`] beams, as [`super::beam_chunk::beam_forces_chunk`] (same
/// inputs, same outputs, the same `ok` flags for the lanes the scalar law must redo), in
/// mixed precision (module doc): [`narrow`], [`law`], [`widen`].
#[inline(always)]
pub fn beam_forces_chunk_mixed(
    b: &BeamChunk,
    ei: &EndLanes,
    ej: &EndLanes,
    mat: &BeamMaterial,
) -> ChunkLoads {
    let (inp, dl) = narrow(b, ei, ej);
    widen(&law(&inp), &dl, b, mat)
}

/// [`law`] written with AVX2 intrinsics on eight f32 lanes (LLVM's SLP vectoriser does not
/// pack the portable form into 256-bit registers), operation for operation in the same order
/// and without FMA, so that it gives the same bits as [`law`].
///
/// # Safety
/// AVX2 available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
pub unsafe fn law_avx2(x: &MixedIn) -> MixedOut {
    use std::arch::x86_64::*;
    // Textual helpers: expanded inside this `target_feature` function, so every intrinsic
    // inlines.
    macro_rules! ld {
        ($a:expr) => {
            _mm256_load_ps($a.as_ptr())
        };
    }
    macro_rules! add {
        ($a:expr, $b:expr) => {
            _mm256_add_ps($a, $b)
        };
    }
    macro_rules! sub {
        ($a:expr, $b:expr) => {
            _mm256_sub_ps($a, $b)
        };
    }
    macro_rules! mul {
        ($a:expr, $b:expr) => {
            _mm256_mul_ps($a, $b)
        };
    }
    macro_rules! splat {
        ($v:expr) => {
            _mm256_set1_ps($v)
        };
    }
    macro_rules! cross {
        ($a:expr, $b:expr) => {{
            let (a, b) = ($a, $b);
            [
                sub!(mul!(a[1], b[2]), mul!(a[2], b[1])),
                sub!(mul!(a[2], b[0]), mul!(a[0], b[2])),
                sub!(mul!(a[0], b[1]), mul!(a[1], b[0])),
            ]
        }};
    }
    macro_rules! dot {
        ($a:expr, $b:expr) => {{
            let (a, b) = ($a, $b);
            add!(add!(mul!(a[0], b[0]), mul!(a[1], b[1])), mul!(a[2], b[2]))
        }};
    }
    macro_rules! v3 {
        (|$a:ident| $e:expr) => {
            [
                {
                    let $a = 0;
                    $e
                },
                {
                    let $a = 1;
                    $e
                },
                {
                    let $a = 2;
                    $e
                },
            ]
        };
    }
    macro_rules! atan_series {
        ($x2:expr) => {{
            let x2 = $x2;
            sub!(
                splat!(1.0),
                mul!(x2, sub!(splat!(1.0 / 3.0), mul!(x2, splat!(1.0 / 5.0))))
            )
        }};
    }
    let d = [ld!(x.d[0]), ld!(x.d[1]), ld!(x.d[2])];
    let dn = [ld!(x.dn[0]), ld!(x.dn[1]), ld!(x.dn[2])];
    let qi = [ld!(x.qi[0]), ld!(x.qi[1]), ld!(x.qi[2]), ld!(x.qi[3])];
    let qj = [ld!(x.qj[0]), ld!(x.qj[1]), ld!(x.qj[2]), ld!(x.qj[3])];
    let n = v3!(|a| add!(d[a], dn[a]));
    let bend = |q: &[__m256; 4]| {
        let u = [q[1], q[2], q[3]];
        let t0 = cross!(u, d);
        let t = v3!(|a| mul!(splat!(2.0), t0[a]));
        let ut = cross!(u, t);
        let da = v3!(|a| add!(mul!(q[0], t[a]), ut[a]));
        let e = v3!(|a| sub!(da[a], dn[a]));
        let xx = cross!(d, e);
        let yy = cross!(dn, da);
        (da, v3!(|a| add!(xx[a], yy[a])))
    };
    let (da_i, ci) = bend(&qi);
    let (da_j, cj) = bend(&qj);
    let a_i = v3!(|a| add!(d[a], da_i[a]));
    let a_j = v3!(|a| add!(d[a], da_j[a]));
    let s2i = dot!(ci, ci);
    let s2j = dot!(cj, cj);
    let cos_i = dot!(n, a_i);
    let cos_j = dot!(n, a_j);
    let v1 = [qi[1], qi[2], qi[3]];
    let v2 = [qj[1], qj[2], qj[3]];
    let pw = add!(mul!(qi[0], qj[0]), dot!(v1, v2));
    let v12 = cross!(v1, v2);
    let sign = splat!(-0.0);
    let pv = v3!(|a| sub!(
        add!(mul!(qj[0], _mm256_xor_ps(v1[a], sign)), mul!(qi[0], v2[a])),
        v12[a]
    ));
    let vd0 = dot!(pv, d);
    let w = _mm256_andnot_ps(sign, pw);
    let zero = _mm256_setzero_ps();
    let neg = _mm256_cmp_ps::<_CMP_LT_OQ>(pw, zero);
    let vd = _mm256_blendv_ps(vd0, _mm256_xor_ps(vd0, sign), neg);
    let lim = splat!(SERIES_LIMIT);
    let lt = |a: __m256, b: __m256| _mm256_cmp_ps::<_CMP_LT_OQ>(a, b);
    let gt0 = |a: __m256| _mm256_cmp_ps::<_CMP_GT_OQ>(a, zero);
    let ok = _mm256_and_ps(
        _mm256_and_ps(
            _mm256_and_ps(gt0(cos_i), lt(s2i, mul!(mul!(lim, cos_i), cos_i))),
            _mm256_and_ps(gt0(cos_j), lt(s2j, mul!(mul!(lim, cos_j), cos_j))),
        ),
        lt(mul!(vd, vd), mul!(mul!(lim, w), w)),
    );
    let bits = _mm256_movemask_ps(ok);
    let r = _mm256_div_ps(splat!(1.0), mul!(mul!(cos_i, cos_j), w));
    let inv_i = mul!(r, mul!(cos_j, w));
    let inv_j = mul!(r, mul!(cos_i, w));
    let inv_w = mul!(r, mul!(cos_i, cos_j));
    let fi = mul!(atan_series!(mul!(mul!(s2i, inv_i), inv_i)), inv_i);
    let fj = mul!(atan_series!(mul!(mul!(s2j, inv_j), inv_j)), inv_j);
    let th_i = v3!(|a| mul!(ci[a], fi));
    let th_j = v3!(|a| mul!(cj[a], fj));
    let tw = mul!(vd, inv_w);
    let twist = mul!(mul!(splat!(2.0), tw), atan_series!(mul!(tw, tw)));
    let f_axial = mul!(_mm256_xor_ps(ld!(x.k_ax), sign), ld!(x.dl));
    let k_b = ld!(x.k_b);
    let m_i = v3!(|a| mul!(
        k_b,
        add!(mul!(splat!(4.0), th_i[a]), mul!(splat!(2.0), th_j[a]))
    ));
    let m_j = v3!(|a| mul!(
        k_b,
        add!(mul!(splat!(2.0), th_i[a]), mul!(splat!(4.0), th_j[a]))
    ));
    let m_s = v3!(|a| add!(m_i[a], m_j[a]));
    let shear = cross!(m_s, n);
    let kt = mul!(ld!(x.k_t), twist);
    let t2i = dot!(th_i, th_i);
    let t2j = dot!(th_j, th_j);
    let il = ld!(x.il);
    let mut o = MixedOut::default();
    for a in 0..3 {
        let f = add!(mul!(f_axial, n[a]), mul!(shear[a], il));
        _mm256_store_ps(o.force_j[a].as_mut_ptr(), f);
        let kta = mul!(kt, a_i[a]);
        _mm256_store_ps(o.torque_i[a].as_mut_ptr(), sub!(kta, m_i[a]));
        _mm256_store_ps(
            o.torque_j[a].as_mut_ptr(),
            sub!(_mm256_xor_ps(kta, sign), m_j[a]),
        );
    }
    _mm256_store_ps(
        o.theta.as_mut_ptr(),
        _mm256_sqrt_ps(_mm256_max_ps(t2i, t2j)),
    );
    for (k, s) in o.series.iter_mut().enumerate() {
        *s = bits & (1 << k) != 0;
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::params::BeamParams;
    use crate::dem::solid::beam_chunk::beam_forces_chunk;
    use crate::dem::solid::beam_law::tests::random_chunk_turned;
    use crate::math::Vec3;

    /// Worst relative error of the forces, torques and ratios of the mixed law against the
    /// f64 chunk law over `chunks` random chunks whose beams are turned by up to `spin`.
    fn worst(spin: f64, chunks: usize) -> (f64, f64) {
        use rand::SeedableRng;
        let mat = BeamMaterial::new(&BeamParams::default());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let (mut load, mut ratio): (f64, f64) = (0.0, 0.0);
        for _ in 0..chunks {
            let (chunk, ei, ej, _) = random_chunk_turned(&mut rng, &mat, spin);
            let exact = beam_forces_chunk(&chunk, &ei, &ej, &mat);
            let got = beam_forces_chunk_mixed(&chunk, &ei, &ej, &mat);
            assert_eq!(got.ok, exact.ok);
            for l in 0..LANES {
                let lane = |v: &[Lanes; 3]| Vec3::new(v[0][l], v[1][l], v[2][l]);
                for (g, e) in [
                    (&got.force_j, &exact.force_j),
                    (&got.torque_i, &exact.torque_i),
                    (&got.torque_j, &exact.torque_j),
                ] {
                    load = load.max((lane(g) - lane(e)).norm() / lane(e).norm());
                }
                ratio = ratio.max((got.ratio[l] - exact.ratio[l]).abs() / exact.ratio[l]);
            }
        }
        (load, ratio)
    }

    /// The AVX2 form of the f32 stage gives the portable form's bits.
    #[test]
    fn avx2_law_gives_the_portable_bits() {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            use rand::SeedableRng;
            let mat = BeamMaterial::new(&BeamParams::default());
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
            for spin in [1e-3, 1.0] {
                for _ in 0..50 {
                    let (chunk, ei, ej, _) = random_chunk_turned(&mut rng, &mat, spin);
                    let (inp, _) = narrow(&chunk, &ei, &ej);
                    let (p, v) = (law(&inp), unsafe { law_avx2(&inp) });
                    let bits = |o: &MixedOut| {
                        let mut b: Vec<u32> = Vec::new();
                        for v in [&o.force_j, &o.torque_i, &o.torque_j] {
                            b.extend(v.iter().flatten().map(|x| x.to_bits()));
                        }
                        b.extend(o.theta.iter().map(|x| x.to_bits()));
                        (b, o.series)
                    };
                    assert_eq!(bits(&p), bits(&v));
                }
            }
        }
    }

    /// The stated tolerance: a beam whose ends turned less than 0.1 rad from the reference
    /// (the loaded body during an impact) has its loads within 1e-5 of the f64 law's and its
    /// ratio within 1e-5; turned by radians (a tumbling fragment: the departures `Δn`, `Δa`
    /// are then of order 1 and so is their round-off) within 3e-4 and 1e-4. Measured on 200
    /// chunks (1,600 beams bent by up to 0.03 rad, stretched by about 1 %): 1.8e-6 / 8e-7 at
    /// 1e-3 rad, 7.2e-6 / 3.7e-6 at 0.1 rad, 1.5e-4 / 4.8e-5 at 1–3 rad. The law is really in
    /// f32: the error is far above f64's round-off.
    #[test]
    fn mixed_chunk_law_matches_f64_law_within_its_tolerance() {
        for (spin, load_tol, ratio_tol) in [
            (1e-3, 1e-5, 1e-5),
            (1e-2, 1e-5, 1e-5),
            (0.1, 1e-5, 1e-5),
            (1.0, 3e-4, 1e-4),
            (3.0, 3e-4, 1e-4),
        ] {
            let (load, ratio) = worst(spin, 200);
            assert!(
                load < load_tol,
                "turned {spin} rad: loads off by {load:.3e}"
            );
            assert!(
                ratio < ratio_tol,
                "turned {spin} rad: ratios off by {ratio:.3e}"
            );
            assert!(load > 1e-9, "the mixed law is not in f32 ({load:.3e})");
        }
    }
}
