//! The GCF scheme seam (issue 11 item 5): both discretisations are a `GcfScheme` stepped by one
//! loop, `drive`, which gives exactly the series of `run`; and `drive` turns the faces a scheme
//! reports as gone into face and face-pair extinction events at the midpoint of their step
//! (a pair is gone with its later face).

use attrition::flow::gcf::row::Body;
use attrition::flow::gcf::stepper::StepStats;
use attrition::flow::gcf::MeshParams;
use attrition::flow::gcf::PolytopeParams;
use attrition::flow::gcf::{
    drive, initial_flow, run, GcfError, GcfParams, GcfScheme, MeshScheme, PolytopeScheme, Scheme,
};
use attrition::math::Vec3;
use attrition::shape::FacePair;
use std::f64::consts::PI;

#[test]
fn both_schemes_are_driven_through_the_trait_as_run_drives_them() {
    let p = GcfParams {
        mu_max: 0.4,
        polytope: PolytopeParams {
            normals: 100,
            cap_density: 1.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let axes0 = [0, 1, 2];
    let mut poly = PolytopeScheme::new(initial_flow(&p).unwrap(), &p);
    assert_eq!(poly.name(), "polytope");
    assert!(poly.citation().contains("Hairer"));
    let (r, failure) = drive(&mut poly, p.mu_max, axes0);
    assert!(failure.is_none(), "{failure:?}");
    let reference = run(&p).unwrap();
    assert_eq!(r.samples, reference.samples);
    assert_eq!(r.extinction, reference.extinction);
    assert_eq!(r.scheme, "polytope");

    let m = GcfParams {
        scheme: Scheme::Mesh,
        mu_max: 0.05,
        mesh: MeshParams {
            subdivisions: 6,
            ..Default::default()
        },
        ..Default::default()
    };
    let mut mesh = MeshScheme::new(&m);
    assert_eq!(mesh.name(), "mesh");
    assert!(mesh.citation().contains("Meyer"));
    let (r, failure) = drive(&mut mesh, m.mu_max, axes0);
    assert!(failure.is_none(), "{failure:?}");
    assert_eq!(r.samples, run(&m).unwrap().samples);
    assert_eq!(r.resolution, mesh.resolution());
}

/// A toy scheme: a box whose volume falls at exactly 4π per unit time, with the `+x` face
/// reported gone after step 3 and the `−x` face after step 5.
struct Toy {
    t: f64,
    steps: usize,
    corners: Vec<Vec3>,
}

impl GcfScheme for Toy {
    fn name(&self) -> &'static str {
        "toy"
    }
    fn citation(&self) -> &'static str {
        "none"
    }
    fn body(&self) -> Body<'_> {
        Body {
            t: self.t,
            vertices: &self.corners,
            volume: 1.68 - 4.0 * PI * self.t,
            area: 1.0,
            face_areas: [0.1; 6],
        }
    }
    fn volume_rate(&self) -> f64 {
        -4.0 * PI
    }
    fn resolution(&self) -> usize {
        8
    }
    fn stats(&self) -> StepStats {
        StepStats {
            accepted: self.steps,
            ..Default::default()
        }
    }
    fn step(&mut self, _mu_max: f64) -> Result<Vec<usize>, GcfError> {
        self.steps += 1;
        self.t += 0.01;
        Ok(match self.steps {
            3 => vec![0],
            5 => vec![1],
            _ => vec![],
        })
    }
}

#[test]
fn drive_places_face_and_pair_extinctions_at_the_midpoint_of_their_step() {
    let mut corners = Vec::new();
    for x in [-0.7, 0.7] {
        for y in [-0.6, 0.6] {
            for z in [-0.5, 0.5] {
                corners.push(Vec3::new(x, y, z));
            }
        }
    }
    let mut toy = Toy {
        t: 0.0,
        steps: 0,
        corners,
    };
    // x is the longest axis of the 1.4 × 1.2 × 1.0 box: its faces are the a faces.
    let (r, failure) = drive(&mut toy, 0.5, [0, 1, 2]);
    assert!(failure.is_none());
    let mu_at = |t: f64| 4.0 * PI * t / 1.68;
    let n = r.samples.len();
    assert!(r.samples[n - 1].mu >= 0.5 && r.samples[n - 2].mu < 0.5);
    assert_eq!(r.volume_rate.len(), n);
    assert_eq!(r.stats.accepted, n - 1);
    let plus_x = r.face_extinction[0].unwrap();
    assert!((plus_x.t - 0.025).abs() < 1e-15, "{plus_x:?}");
    assert!((plus_x.mu - mu_at(0.025)).abs() < 1e-14);
    let pair = r.extinction[FacePair::A as usize].unwrap();
    assert!((pair.t - 0.045).abs() < 1e-15, "{pair:?}");
    assert_eq!(r.face_extinction[1], Some(pair));
    assert!(r.extinction[FacePair::B as usize].is_none());
    assert!(r.extinction[FacePair::C as usize].is_none());
    assert!(r.face_extinction[2..].iter().all(|e| e.is_none()));
}
