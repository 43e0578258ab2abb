//! Rigid free flight of fragments between contacts (docs/dem.md §6): the look-ahead of the
//! stop criterion and the fast-forward of an impact.
//!
//! A fragment off the wall and out of contact flies freely: its centre of mass moves at
//! constant velocity, it turns torque-free with its angular momentum `L` conserved, and (being
//! near-rigid, strains ≤ 2 %) its particles keep their places in the rotating frame. Over such
//! a flight nothing breaks and nothing dissipates, so the simulation can jump it:
//! [`flight_horizon`] gives a time before which no contact can start — the first approach of
//! a cluster to the wall from its rigid flight ([`rigid_flight`]), and for every pair of
//! clusters a lower bound from their bounding spheres (moving linearly) or, when those
//! overlap, from the smallest particle gap over the largest speed a point can have
//! (`|Δv| + ω_max,a ρ_a + ω_max,b ρ_b`, `ω_max = |L| / I_min`). [`advance_rigidly`] moves
//! every cluster along its flight. Clusters are the fragments joined by their contacts and near
//! pairs ([`contact_clusters`]): spheres that touch or nearly touch move as one rigid body, as
//! the unbonded contacts inside a fragment already do.

use crate::dem::dynamics::world::DemWorld;
use crate::dem::impact::fragments::{fragment_motions, FragmentMotion, Fragments};
use crate::math::{Quat, Vec3};
use nalgebra::Matrix3;

/// Members, positions relative to the centre of mass, inertia tensor about it and angular
/// momentum of one fragment.
struct RigidState {
    members: Vec<usize>,
    rel: Vec<Vec3>,
    inertia: Matrix3<f64>,
    l: Vec3,
}

fn rigid_state(w: &DemWorld, f: &Fragments, m: &FragmentMotion, label: u32) -> RigidState {
    let p = &w.particles;
    let members: Vec<usize> = (0..p.len()).filter(|&i| f.label[i] == label).collect();
    let mut inertia = Matrix3::zeros();
    let mut l = Vec3::zeros();
    let rel: Vec<Vec3> = members.iter().map(|&i| p.position[i] - m.centre).collect();
    for (k, &i) in members.iter().enumerate() {
        let r = rel[k];
        let mi = p.mass[i];
        inertia += mi * (Matrix3::identity() * r.norm_squared() - r * r.transpose())
            + Matrix3::identity() * p.inertia(i);
        l += mi * r.cross(&(p.velocity[i] - m.velocity)) + p.inertia(i) * p.omega[i];
    }
    RigidState {
        members,
        rel,
        inertia,
        l,
    }
}

/// Outcome of a rigid free flight ([`rigid_flight`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Flight {
    /// The fragment rises clear of the wall (bounding sphere off it) without touching.
    Clears,
    /// Some sphere comes within the margin of the wall at time `t` \[s\] from now.
    Touches {
        /// Time of the approach \[s\].
        t: f64,
    },
    /// The flight reached the requested stop time: rotation `rot` and angular velocity
    /// `omega` then.
    Stopped {
        /// Rotation since the start.
        rot: nalgebra::Rotation3<f64>,
        /// Angular velocity at the stop \[rad/s\].
        omega: Vec3,
        /// Angular velocity at the start \[rad/s\].
        omega0: Vec3,
    },
}

/// Rigid free flight of fragment `label`: its particles move as one rigid body (centre of mass
/// at constant velocity, torque-free rotation with the fragment's angular momentum `L`
/// conserved: `Ω = R I₀⁻¹ Rᵀ L`, `R ← exp(Ω Δt) R`, steps of at most 0.01 rad and `margin` of
/// travel) until it clears the wall (bounding sphere off it and rising), a sphere comes within
/// `margin` of the wall, or time `t_stop`. Exact up to the second-order error of the rotation
/// steps (explicit midpoint) and the fragment's vibrations, which `margin` covers.
pub fn rigid_flight(
    w: &DemWorld,
    f: &Fragments,
    m: &FragmentMotion,
    label: u32,
    margin: f64,
    t_stop: Option<f64>,
) -> Flight {
    flight(w, f, m, label, margin, t_stop, true)
}

/// [`rigid_flight`]; with `watch_wall = false` the flight goes on to `t_stop` whatever the
/// wall (the caller knows it cannot touch it: [`flight_horizon`]).
fn flight(
    w: &DemWorld,
    f: &Fragments,
    m: &FragmentMotion,
    label: u32,
    margin: f64,
    t_stop: Option<f64>,
    watch_wall: bool,
) -> Flight {
    use nalgebra::Rotation3;
    let p = &w.particles;
    let RigidState {
        members,
        rel,
        inertia,
        l,
    } = rigid_state(w, f, m, label);
    let Some(inv) = inertia.try_inverse() else {
        return Flight::Touches { t: 0.0 };
    };
    let omega0 = inv * l;
    if let (1, Some(ts), false) = (members.len(), t_stop, watch_wall) {
        // A single sphere (isotropic inertia) turns at its constant ω: exact, however fast
        // it spins. The stepped rotation below would need |ω| t / 0.01 steps, beyond its
        // cap for a chip spinning at 1e6 rad/s over a 0.1 s flight, and the fast-forward of
        // every cluster beside it would fail (issue 22: the 400 m/s impact at 12,000
        // particles ran into its step cap that way).
        return Flight::Stopped {
            rot: Rotation3::new(omega0 * ts),
            omega: omega0,
            omega0,
        };
    }
    // The margin covers the fragment's vibrations; a fragment already closer to the wall
    // than the margin (not touching it) gets half its present clearance instead.
    let clearance = members
        .iter()
        .map(|&i| p.position[i].z - p.radius[i])
        .fold(f64::INFINITY, f64::min);
    let margin = if clearance > 0.0 {
        margin.min(0.5 * clearance)
    } else {
        margin
    };
    let mut rot = Rotation3::identity();
    let mut t = 0.0;
    let mut low_skip = false;
    for _ in 0..1_000_000 {
        let rm = rot.matrix();
        let omega = rm * inv * rm.transpose() * l;
        if let Some(ts) = t_stop {
            if t >= ts {
                return Flight::Stopped { rot, omega, omega0 };
            }
        }
        let z_c = m.centre.z + m.velocity.z * t;
        // Clear of the wall for good (with a stop time, fly on to it).
        if m.velocity.z > 0.0 && z_c > m.bound + margin {
            if t_stop.is_none() {
                return Flight::Clears;
            }
            low_skip = true;
        }
        let low = if low_skip {
            f64::INFINITY
        } else {
            members
                .iter()
                .zip(&rel)
                .map(|(&i, r)| (rot * r).z - p.radius[i])
                .fold(f64::INFINITY, f64::min)
        };
        if watch_wall && z_c + low <= margin {
            return Flight::Touches { t };
        }
        let speed = m.velocity.norm() + omega.norm() * m.bound;
        let mut dt = 0.01 / omega.norm().max(1e-300);
        if !low_skip {
            // Near the wall: steps of at most `margin` of travel.
            dt = dt.min(margin / speed.max(1e-300));
        }
        if let Some(ts) = t_stop {
            dt = dt.min(ts - t);
        }
        // Explicit midpoint on SO(3) (second order): a first-order step `exp(Ω dt) R` drifts
        // the rotational energy `½ L · I⁻¹ L` (in the body frame) by 1e-4 of E_0 over a
        // fast-forward at 5 m/s; the midpoint step conserves it to the measured
        // `fast_forward_change` of `impact.json`.
        let half = Rotation3::new(omega * (0.5 * dt)) * rot;
        let hm = half.matrix();
        let omega_mid = hm * inv * hm.transpose() * l;
        rot = Rotation3::new(omega_mid * dt) * rot;
        t += dt;
    }
    Flight::Touches { t }
}

/// Whether fragment `label` rises clear of the wall without touching it
/// ([`rigid_flight`] ends in [`Flight::Clears`]).
pub fn clears_wall_rigidly(
    w: &DemWorld,
    f: &Fragments,
    m: &FragmentMotion,
    label: u32,
    margin: f64,
) -> bool {
    m.velocity.z > 0.0 && rigid_flight(w, f, m, label, margin, None) == Flight::Clears
}

/// Clusters for [`flight_horizon`]: the fragments `f` joined by every pair of particles of
/// different fragments closer than `gap` \[m\] (surface to surface; touching pairs included),
/// from the world's neighbour list.
pub fn contact_clusters(w: &DemWorld, f: &Fragments, gap: f64) -> Fragments {
    let p = &w.particles;
    let mut pairs: Vec<[u32; 2]> = w.bonds.pairs.clone();
    let mut on: Vec<bool> = w.bonds.broken.iter().map(|b| !b).collect();
    for pr in &w.neighbors.pairs {
        let (i, j) = (pr[0] as usize, pr[1] as usize);
        if f.label[i] != f.label[j]
            && (p.position[j] - p.position[i]).norm() - p.radius[i] - p.radius[j] < gap
        {
            pairs.push(*pr);
            on.push(true);
        }
    }
    Fragments::find(&p.mass, &pairs, &on)
}

/// Largest clusters [`flight_horizon`] handles (pairs are tested one by one).
pub const MAX_CLUSTERS: usize = 64;

/// Largest number of particle pairs [`flight_horizon`] measures for clusters whose bounding
/// spheres overlap.
const MAX_GAP_PAIRS: usize = 4_000_000;

/// A time \[s\] before which no sphere of the clusters `c` (motions `m`) can come within
/// `margin` of the wall or of a sphere of another cluster, if every cluster flies rigidly (see
/// the module documentation). `None` when there are more than [`MAX_CLUSTERS`] clusters or
/// too many close pairs to measure.
pub fn flight_horizon(
    w: &DemWorld,
    c: &Fragments,
    m: &[FragmentMotion],
    margin: f64,
) -> Option<f64> {
    let n = c.count();
    if n > MAX_CLUSTERS {
        return None;
    }
    let p = &w.particles;
    let mut horizon = f64::INFINITY;
    let mut omega_max = vec![0.0; n];
    for (k, mk) in m.iter().enumerate() {
        let st = rigid_state(w, c, mk, k as u32);
        let i_min = st.inertia.symmetric_eigen().eigenvalues.min();
        omega_max[k] = if i_min > 0.0 {
            st.l.norm() / i_min
        } else {
            f64::INFINITY
        };
        let t_wall = if mk.particles == 1 {
            let i = st.members[0];
            // A sphere off the wall touches it only if it descends, at h / |v_z| (exact:
            // no margin for vibrations needed).
            let h = (p.position[i].z - p.radius[i]).max(0.0);
            if p.velocity[i].z < 0.0 {
                h / -p.velocity[i].z
            } else {
                f64::INFINITY
            }
        } else {
            match rigid_flight(w, c, mk, k as u32, margin, None) {
                Flight::Clears => f64::INFINITY,
                Flight::Touches { t } => t,
                Flight::Stopped { .. } => unreachable!("no stop time"),
            }
        };
        horizon = horizon.min(t_wall);
    }
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..p.len() {
        members[c.label[i] as usize].push(i);
    }
    let mut gap_pairs = 0usize;
    for a in 0..n {
        for b in a + 1..n {
            let (ma, mb) = (&m[a], &m[b]);
            let d = mb.centre - ma.centre;
            let dv = mb.velocity - ma.velocity;
            let reach = ma.bound + mb.bound + margin;
            // Two spheres: exact, they touch only while approaching, when |d + Δv t| =
            // r_a + r_b + margin (now, if already that close). Other pairs: while their
            // bounding spheres are apart, the first time those reach each other.
            let t = if (ma.particles == 1 && mb.particles == 1) || d.norm() > reach {
                first_reach(&d, &dv, reach)
            } else {
                gap_pairs += members[a].len() * members[b].len();
                if gap_pairs > MAX_GAP_PAIRS {
                    return None;
                }
                let mut g = f64::INFINITY;
                for &i in &members[a] {
                    for &j in &members[b] {
                        g = g.min(
                            (p.position[j] - p.position[i]).norm() - p.radius[i] - p.radius[j],
                        );
                    }
                }
                let speed = dv.norm() + omega_max[a] * ma.bound + omega_max[b] * mb.bound;
                if g <= margin {
                    0.0
                } else {
                    (g - margin) / speed
                }
            };
            horizon = horizon.min(t);
        }
    }
    Some(horizon)
}

/// First time `t ≥ 0` at which `|d + Δv t| = reach` while the distance shrinks (0 if already
/// within `reach` and approaching), `∞` if the two points never come that close.
fn first_reach(d: &Vec3, dv: &Vec3, reach: f64) -> f64 {
    let (qa, qb, qc) = (
        dv.norm_squared(),
        d.dot(dv),
        d.norm_squared() - reach * reach,
    );
    let disc = qb * qb - qa * qc;
    if qb >= 0.0 || disc < 0.0 {
        f64::INFINITY
    } else {
        ((-qb - disc.sqrt()) / qa).max(0.0)
    }
}

/// Moves every cluster of `c` (motions `m`) rigidly along its free flight by `t` \[s\]:
/// centre of mass at constant velocity, torque-free rotation; each particle keeps its motion
/// relative to the rotating frame (internal vibrations are carried along, frozen in phase).
/// `t` must not exceed the [`flight_horizon`]. Returns `false` (and changes nothing) if a
/// cluster's flight cannot be followed (singular inertia).
pub fn advance_rigidly(
    w: &mut DemWorld,
    c: &Fragments,
    m: &[FragmentMotion],
    margin: f64,
    t: f64,
) -> bool {
    let mut moves = Vec::with_capacity(m.len());
    for (k, mk) in m.iter().enumerate() {
        let Flight::Stopped { rot, omega, omega0 } =
            flight(w, c, mk, k as u32, margin, Some(t), false)
        else {
            return false;
        };
        moves.push((Quat::from_rotation_matrix(&rot), rot, omega, omega0));
    }
    let p = &mut w.particles;
    for i in 0..p.len() {
        let k = c.label[i] as usize;
        let (q, rot, omega, omega0) = &moves[k];
        let mk = &m[k];
        let r = p.position[i] - mk.centre;
        let rr = rot * r;
        let v_int = p.velocity[i] - mk.velocity - omega0.cross(&r);
        p.position[i] = mk.centre + mk.velocity * t + rr;
        p.velocity[i] = mk.velocity + rot * v_int + omega.cross(&rr);
        p.omega[i] = rot * (p.omega[i] - omega0) + omega;
        p.orientation[i] = q * p.orientation[i];
    }
    w.time += t;
    w.refresh();
    true
}

/// The fast-forward of an impact: when nothing touches the wall and there are at most
/// [`MAX_CLUSTERS`] clusters of fragments (joined by contacts and pairs within `margin`),
/// moves every cluster along its rigid flight to `lead` seconds before the first contact that
/// can start ([`flight_horizon`]), if that is more than `2 lead` away. Returns the time
/// skipped \[s\] and the change of the total energy it made \[J\], or `None` when it did not
/// advance.
pub fn fast_forward(
    w: &mut DemWorld,
    frag: &Fragments,
    margin: f64,
    lead: f64,
) -> Option<(f64, f64)> {
    let cl = contact_clusters(w, frag, margin);
    if cl.count() > MAX_CLUSTERS {
        return None;
    }
    let m = fragment_motions(w, &cl);
    let t = flight_horizon(w, &cl, &m, margin);
    let t = t?;
    if !(t.is_finite() && t > 2.0 * lead) {
        return None;
    }
    let before = w.energies().total();
    advance_rigidly(w, &cl, &m, margin, t - lead).then(|| (t - lead, w.energies().total() - before))
}
