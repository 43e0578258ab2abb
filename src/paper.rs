//! The published numbers of Pál, Domokos, Kun, "Curvature flows, scaling laws and the geometry
//! of attrition under impacts", *Sci. Rep.* 11 (2021), doi:10.1038/s41598-021-00030-1: one
//! source for every figure, summary and default that quotes the paper.
//!
//! The values are as printed; an `*_ERR` constant is the paper's quoted uncertainty where it
//! gives one. The same numbers, with the paper's wording, are in `docs/paper.toml` (a copy of
//! the project's reference file) and explained in `docs/paper.md`; the test below reads that
//! file and fails if the two ever disagree. Units: SI here (the TOML keeps the paper's GPa, mm,
//! degrees).

/// `v_a/v_f`: the onset of damage (the abrasion phase begins), read off the paper's figure of
/// `m_1st(v0)` at N = 12,000 (docs/paper.md §2).
pub const VA_OVER_VF: f64 = 0.124;
/// Uncertainty of [`VA_OVER_VF`].
pub const VA_OVER_VF_ERR: f64 = 0.004;
/// `v_c/v_f`: abrasion → cleavage (the asymptotic residual mass reaches zero).
pub const VC_OVER_VF: f64 = 0.224;
/// Uncertainty of [`VC_OVER_VF`].
pub const VC_OVER_VF_ERR: f64 = 0.005;
/// `α`: `m_r(N, v0) = f(N v0^α)`, `N_c ∝ v0^−α`.
pub const ALPHA: f64 = 2.1;
/// Uncertainty of [`ALPHA`].
pub const ALPHA_ERR: f64 = 0.15;
/// `β`: `m_r^a ∝ (v_c − v0)^β` for `v0 ≤ v_c`.
pub const BETA: f64 = 4.2;
/// Uncertainty of [`BETA`].
pub const BETA_ERR: f64 = 0.2;
/// `γ`: `c/a`, `b/a` = `Φ(N v0^γ)`.
pub const GAMMA: f64 = 3.0;
/// Uncertainty of [`GAMMA`].
pub const GAMMA_ERR: f64 = 0.07;
/// `μ*`: the transition between the two geometric phases (DEM and PDE agree, per the paper).
pub const MU_STAR: f64 = 0.34;
/// Late-time (saturated) `c/a` of the abrasion phase.
pub const SATURATED_C_OVER_A: f64 = 0.865;
/// Late-time (saturated) `b/a` of the abrasion phase.
pub const SATURATED_B_OVER_A: f64 = 0.925;
/// `N_max`, the longest sequence of the paper's protocol (impacts).
pub const MAX_IMPACTS: usize = 400;

/// Table 1 of the paper: the DEM's microscopic parameters and the macroscopic properties
/// measured on its solid (SI units).
pub mod table1 {
    /// `E^b`, longitudinal stiffness of the beams \[Pa\].
    pub const BEAM_MODULUS: f64 = 6.0e9;
    /// `ε_th`, breaking strain of a beam.
    pub const STRAIN_THRESHOLD: f64 = 0.02;
    /// `Θ_th`, breaking bending angle of a beam \[degrees\].
    pub const BENDING_THRESHOLD_DEG: f64 = 3.0;
    /// `E^p`, particle stiffness in Hertz contacts \[Pa\].
    pub const PARTICLE_MODULUS: f64 = 3.0e9;
    /// `⟨d⟩`, mean particle diameter \[m\].
    pub const MEAN_DIAMETER: f64 = 0.5e-3;
    /// `Δd/⟨d⟩`, relative width of the uniform diameter distribution.
    pub const DIAMETER_SPREAD: f64 = 0.05;
    /// Particle density \[kg/m³\].
    pub const DENSITY: f64 = 3000.0;
    /// `E^w`, wall stiffness \[Pa\].
    pub const WALL_MODULUS: f64 = 70.0e9;
    /// Coulomb friction coefficient.
    pub const FRICTION: f64 = 1.0;
    /// `γ_n` as printed ("s⁻¹").
    pub const DAMPING_NORMAL: f64 = 0.25;
    /// `γ_t` as printed ("s⁻¹").
    pub const DAMPING_TANGENTIAL: f64 = 0.05;
    /// The paper's time step \[s\].
    pub const TIME_STEP: f64 = 1.0e-7;
    /// Mean number of particles of a sample.
    pub const MEAN_PARTICLES: usize = 12_000;
    /// Mean number of beams of a sample.
    pub const MEAN_BEAMS: usize = 105_000;
    /// Solid fraction of the packing.
    pub const SOLID_FRACTION: f64 = 0.65;
    /// Sides of the initial cuboid `c0 : b0 : a0`.
    pub const SAMPLE_SIDES: [f64; 3] = [1.0, 1.2, 1.4];
    /// Young's modulus of the DEM solid \[Pa\].
    pub const YOUNGS_MODULUS: f64 = 7.4e9;
    /// Uncertainty of [`YOUNGS_MODULUS`] \[Pa\].
    pub const YOUNGS_MODULUS_ERR: f64 = 0.5e9;
    /// Poisson ratio of the DEM solid.
    pub const POISSON_RATIO: f64 = 0.2;
    /// Compressive strength of the DEM solid \[Pa\].
    pub const STRENGTH: f64 = 110.0e6;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn get(t: &toml::Table, path: &str) -> f64 {
        let (table, key) = path.split_once('.').unwrap();
        let v = &t[table][key];
        v.as_float()
            .or_else(|| v.as_integer().map(|i| i as f64))
            .unwrap_or_else(|| panic!("{path} is not a number"))
    }

    /// Every constant here is the number of `docs/paper.toml`, converted to SI.
    #[test]
    fn the_constants_are_the_reference_file() {
        let t: toml::Table = include_str!("../docs/paper.toml").parse().unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        let pairs = [
            ("phase_diagram.va_over_vf", VA_OVER_VF),
            ("phase_diagram.va_over_vf_err", VA_OVER_VF_ERR),
            ("phase_diagram.vc_over_vf", VC_OVER_VF),
            ("phase_diagram.vc_over_vf_err", VC_OVER_VF_ERR),
            ("scaling.alpha", ALPHA),
            ("scaling.alpha_err", ALPHA_ERR),
            ("scaling.beta", BETA),
            ("scaling.beta_err", BETA_ERR),
            ("scaling.gamma", GAMMA),
            ("scaling.gamma_err", GAMMA_ERR),
            ("shape.mu_star", MU_STAR),
            ("shape.saturated_c_over_a", SATURATED_C_OVER_A),
            ("shape.saturated_b_over_a", SATURATED_B_OVER_A),
            ("protocol.max_impacts", MAX_IMPACTS as f64),
            (
                "dem_parameters.beam_stiffness_GPa",
                table1::BEAM_MODULUS / 1e9,
            ),
            ("dem_parameters.strain_threshold", table1::STRAIN_THRESHOLD),
            (
                "dem_parameters.bending_threshold_deg",
                table1::BENDING_THRESHOLD_DEG,
            ),
            (
                "dem_parameters.particle_stiffness_GPa",
                table1::PARTICLE_MODULUS / 1e9,
            ),
            (
                "dem_parameters.mean_diameter_mm",
                table1::MEAN_DIAMETER * 1e3,
            ),
            ("dem_parameters.diameter_spread", table1::DIAMETER_SPREAD),
            ("dem_parameters.density_kg_m3", table1::DENSITY),
            (
                "dem_parameters.wall_stiffness_GPa",
                table1::WALL_MODULUS / 1e9,
            ),
            ("dem_parameters.friction_coefficient", table1::FRICTION),
            ("dem_parameters.damping_normal", table1::DAMPING_NORMAL),
            (
                "dem_parameters.damping_tangential",
                table1::DAMPING_TANGENTIAL,
            ),
            ("dem_parameters.time_step_s", table1::TIME_STEP),
            (
                "dem_parameters.mean_particles",
                table1::MEAN_PARTICLES as f64,
            ),
            ("dem_parameters.mean_beams", table1::MEAN_BEAMS as f64),
            ("dem_parameters.solid_fraction", table1::SOLID_FRACTION),
            (
                "dem_macroscopic.youngs_modulus_GPa",
                table1::YOUNGS_MODULUS / 1e9,
            ),
            (
                "dem_macroscopic.youngs_modulus_err_GPa",
                table1::YOUNGS_MODULUS_ERR / 1e9,
            ),
            ("dem_macroscopic.poisson_ratio", table1::POISSON_RATIO),
            ("dem_macroscopic.strength_MPa", table1::STRENGTH / 1e6),
        ];
        for (path, ours) in pairs {
            let theirs = get(&t, path);
            assert!(
                close(ours, theirs),
                "{path}: {ours} here, {theirs} in docs/paper.toml"
            );
        }
        let sides: Vec<f64> = t["dem_parameters"]["sample_sides"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_float().unwrap())
            .collect();
        assert_eq!(sides, table1::SAMPLE_SIDES);
        // The initial ratios the paper prints are the cuboid's.
        assert!((get(&t, "shape.initial_c_over_a") - 1.0 / 1.4).abs() < 1e-6);
        assert!((get(&t, "shape.initial_b_over_a") - 1.2 / 1.4).abs() < 1e-6);
    }
}
