//! The stop criterion of an impact (docs/dem.md §6; the rule is documented in
//! [`crate::dem::impact`]): what it sees at one check ([`StopCheck`]), which branch holds
//! ([`StopReason`]), and which fragments are done.

use crate::dem::dynamics::world::DemWorld;
use crate::dem::impact::flight::clears_wall_rigidly;
use crate::dem::impact::fragments::{fragment_motions, FragmentMotion, Fragments};
use serde::{Deserialize, Serialize};

/// Which branch of the stop criterion ended the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// No wall contact, every fragment moving away from the wall.
    Rebound,
    /// No contact at all, no fragment moving toward the wall.
    Separated,
    /// The partition is final (`end = "partition"`,
    /// [`crate::dem::impact::ImpactEnd::Partition`]); the body may still touch the wall.
    Partition,
}

/// What the stop criterion sees at one check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopCheck {
    /// Particles touching the wall.
    pub wall_contacts: usize,
    /// Hertz contacts between particles.
    pub contacts: usize,
    /// Fragments not yet done for `Rebound`: centre-of-mass `v_z ≤ 0` or bounding sphere on
    /// the wall.
    pub not_receding: usize,
    /// Fragments not yet done for `Separated`: `v_z < 0` or bounding sphere on the wall.
    pub approaching: usize,
    /// Fragments.
    pub fragments: usize,
}

impl StopCheck {
    /// The branch of the criterion that holds, if any.
    pub fn reason(&self) -> Option<StopReason> {
        if self.wall_contacts > 0 {
            None
        } else if self.not_receding == 0 {
            Some(StopReason::Rebound)
        } else if self.contacts == 0 && self.approaching == 0 {
            Some(StopReason::Separated)
        } else {
            None
        }
    }
}

/// Evaluates the stop criterion on the world's state with fragments `f`. With `lookahead`
/// (a margin \[m\]), a rising fragment whose bounding sphere still overlaps the wall counts as
/// clear if [`clears_wall_rigidly`] says it rises off without touching.
pub fn stop_check(
    w: &DemWorld,
    f: &Fragments,
    wall_contacts: usize,
    contacts: usize,
    lookahead: Option<f64>,
) -> StopCheck {
    stop_check_flags(
        w,
        f,
        &fragment_motions(w, f),
        wall_contacts,
        contacts,
        lookahead,
    )
    .0
}

/// [`stop_check`] with the fragments' motions `v` ([`fragment_motions`]), and whether each
/// fragment is done: a single particle off the wall, or a fragment rising with its bounding
/// sphere off the wall (or predicted to rise off it without touching, with `lookahead`).
pub fn stop_check_flags(
    w: &DemWorld,
    f: &Fragments,
    v: &[FragmentMotion],
    wall_contacts: usize,
    contacts: usize,
    lookahead: Option<f64>,
) -> (StopCheck, Vec<bool>) {
    let mut c = StopCheck {
        wall_contacts,
        contacts,
        not_receding: 0,
        approaching: 0,
        fragments: f.count(),
    };
    let mut done = vec![false; v.len()];
    let p = &w.particles;
    if wall_contacts > 0 {
        c.not_receding = v.iter().filter(|m| m.velocity.z <= 0.0).count();
        c.approaching = v.iter().filter(|m| m.velocity.z < 0.0).count();
    }
    let mut single_off = vec![false; v.len()];
    for i in 0..p.len() {
        let k = f.label[i] as usize;
        if v[k].particles == 1 {
            single_off[k] = p.position[i].z > p.radius[i];
        }
    }
    for (k, m) in v.iter().enumerate() {
        if m.particles == 1 {
            // A single particle off the wall has nothing left to break.
            done[k] = single_off[k];
            continue;
        }
        let clear = m.clear()
            || (m.velocity.z > 0.0
                && lookahead.is_some_and(|g| clears_wall_rigidly(w, f, m, k as u32, g)));
        done[k] = m.velocity.z > 0.0 && clear;
        if wall_contacts > 0 {
            continue;
        }
        if m.velocity.z <= 0.0 || !clear {
            c.not_receding += 1;
        }
        if m.velocity.z < 0.0 || !clear {
            c.approaching += 1;
        }
    }
    (c, done)
}

/// What keeps an impact from ending, for the step-cap error ([`crate::dem::impact::ImpactError::StepCap`]):
/// up to three fragments not yet done (`done`, from [`stop_check_flags`]: particles,
/// centre-of-mass height and velocity, bounding radius, the lowest sphere's gap to the wall),
/// then the fast-forward's view (how many clusters, the flight horizon it found; `margin` \[m\]
/// as in the run). Starts with `"; "`.
pub fn step_cap_detail(
    w: &DemWorld,
    f: &Fragments,
    v: &[FragmentMotion],
    done: &[bool],
    margin: f64,
) -> String {
    use crate::dem::impact::flight::{contact_clusters, flight_horizon, MAX_CLUSTERS};
    use std::fmt::Write;
    let p = &w.particles;
    let mut lowest = vec![f64::INFINITY; v.len()];
    for i in 0..p.len() {
        let k = f.label[i] as usize;
        lowest[k] = lowest[k].min(p.position[i].z - p.radius[i]);
    }
    let pending: Vec<usize> = (0..v.len()).filter(|&k| !done[k]).collect();
    let mut s = String::new();
    for &k in pending.iter().take(3) {
        let m = &v[k];
        let _ = write!(
            s,
            "; a fragment of {} particles, centre {:.3e} m above the wall (bounding radius \
             {:.3e} m, lowest sphere {:.3e} m above it), velocity ({:.3e}, {:.3e}, {:.3e}) m/s",
            m.particles, m.centre.z, m.bound, lowest[k], m.velocity.x, m.velocity.y, m.velocity.z
        );
    }
    if pending.len() > 3 {
        let _ = write!(s, "; {} more such fragments", pending.len() - 3);
    }
    let cl = contact_clusters(w, f, margin);
    let mc = fragment_motions(w, &cl);
    match flight_horizon(w, &cl, &mc, margin) {
        Some(t) => {
            let _ = write!(
                s,
                "; fast-forward: {} clusters, flight horizon {t:.3e} s ({:.1} steps)",
                cl.count(),
                t / w.dt()
            );
        }
        None => {
            let _ = write!(
                s,
                "; fast-forward: {} clusters (more than {MAX_CLUSTERS}, or too many close \
                 pairs): none",
                cl.count()
            );
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stop_reasons() {
        let c = StopCheck {
            wall_contacts: 1,
            contacts: 0,
            not_receding: 0,
            approaching: 0,
            fragments: 1,
        };
        assert_eq!(c.reason(), None);
        let c = StopCheck {
            wall_contacts: 0,
            ..c
        };
        assert_eq!(c.reason(), Some(StopReason::Rebound));
        let c = StopCheck {
            not_receding: 1,
            ..c
        };
        assert_eq!(c.reason(), Some(StopReason::Separated));
        let c = StopCheck { contacts: 3, ..c };
        assert_eq!(c.reason(), None);
    }
}
