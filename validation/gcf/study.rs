//! Studies of the Gauss curvature flow schemes (issue 3 items 4, 6, 7).
//!
//! `cargo run --release --example gcf_study -- stability` writes validation/gcf/stability.csv:
//! explicit Euler with a fixed step `f · Δt_crit(0)` on the circumscribed sphere (N = 300),
//! where it fails (theory: `Δt_crit ∝ r³ ∝ 1 − μ`, so it fails near `μ = 1 − f`), and the
//! vertex mesh at several step fractions, where it tangles.
//!
//! The figures (figures/gcf_convergence.png, gcf_work_precision.png, gcf_stability.png) are
//! drawn from the CSVs alone by `attrition figures` ([`attrition::figures::gcf`]);
//! `gcf_study -- figures` draws the same.

use attrition::flow::gcf::mesh::run_mesh_partial;
use attrition::flow::gcf::MeshParams;
use attrition::flow::gcf::PolytopeParams;
use attrition::flow::gcf::{
    initial_flow, run_flow, FaceShare, GcfError, GcfParams, NormalSet, PolytopeFlow, Scheme,
};
use std::path::Path;

fn main() {
    let mode = std::env::args().nth(1).unwrap_or_default();
    match mode.as_str() {
        "stability" => stability(),
        "figures" => {
            match attrition::figures::gcf::draw(Path::new("validation/gcf"), Path::new("figures")) {
                Ok(files) => println!("wrote {files:?}"),
                Err(e) => eprintln!("{e}"),
            }
        }
        _ => eprintln!("usage: gcf_study stability|figures"),
    }
}

fn stability() {
    let mut out = String::from("scheme,resolution,step_fraction,mu_reached,failed,steps,reason\n");
    let normals = NormalSet::fibonacci(300, FaceShare::Voronoi).unwrap();
    let n = normals.len();
    let sphere = PolytopeFlow::new(normals, vec![1.0; n]).unwrap();
    let bound = sphere.explicit_bound();
    let cub = initial_flow(&GcfParams {
        polytope: PolytopeParams {
            normals: 300,
            ..Default::default()
        },
        ..Default::default()
    })
    .unwrap();
    let life = |f: &PolytopeFlow| f.volume() / (4.0 * std::f64::consts::PI);
    println!(
        "explicit bound / lifetime: sphere {:.3e}, rounded cuboid {:.3e}",
        bound / life(&sphere),
        cub.explicit_bound() / life(&cub)
    );
    for f in [0.1, 0.25, 0.5, 0.75, 0.9, 1.0, 1.1, 1.25, 1.5, 2.0, 3.0] {
        let p = GcfParams {
            fixed_dt: Some(f * bound),
            mu_max: 0.95,
            polytope: PolytopeParams {
                explicit: true,
                ..Default::default()
            },
            ..Default::default()
        };
        let (mu, failed, steps, reason) = match run_flow(sphere.clone(), &p) {
            Ok(r) => (
                r.samples.last().unwrap().mu,
                false,
                r.stats.accepted,
                String::new(),
            ),
            Err(GcfError::Unstable { mu, t, reason, .. }) => {
                (mu, true, (t / (f * bound)).round() as usize, reason)
            }
            Err(e) => (0.0, true, 0, e.to_string()),
        };
        println!("polytope explicit f = {f}: mu {mu:.3} failed {failed} {reason}");
        out += &format!("polytope_sphere,{n},{f},{mu},{failed},{steps},{reason}\n");
    }
    for m in [6usize, 12] {
        for cfl in [0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0] {
            let p = GcfParams {
                scheme: Scheme::Mesh,
                mesh: MeshParams {
                    subdivisions: m,
                    cfl,
                },
                ..Default::default()
            };
            let (r, fail) = run_mesh_partial(&p).unwrap();
            let mu = r.samples.last().unwrap().mu;
            let reason = fail
                .map(|e| match e {
                    GcfError::MeshFailure { reason, .. } => {
                        reason.split(':').next().unwrap_or("").to_string()
                    }
                    e => e.to_string(),
                })
                .unwrap_or_default();
            println!("mesh m = {m} cfl = {cfl}: mu {mu:.3} {reason}");
            out += &format!(
                "mesh,{},{cfl},{mu},{},{},{reason}\n",
                r.resolution,
                !reason.is_empty(),
                r.stats.accepted
            );
        }
    }
    std::fs::write("validation/gcf/stability.csv", out).unwrap();
}
