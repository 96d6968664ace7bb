//! The constants each particle carries, derived once from the parameters and the spacing the
//! fluid was filled at.

use super::boundary::{Calibration, Table};
use super::kernels::{
    lattice_density_sum, lattice_gradient_gain, lattice_gradient_sum, lattice_near_sum,
};
use super::params::Params;

/// Per-particle constants derived once from the parameters and the fill spacing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fluid {
    /// Particle mass, kg: puts a lattice of the fill spacing exactly at rest density.
    pub mass: f32,
    /// Near-density of that lattice, kg/m³; near-pressure acts only above it, so it keeps
    /// close neighbours apart without shifting the rest density.
    pub near_rest_density: f32,
    /// PBF's `Σ_k |∇_k C|²` for a particle of that lattice, 1/m².
    pub rest_constraint_gradient: f32,
    /// How the solids' exact kernel shares are fitted to the fill lattice, so that the
    /// water starts at rest density against the walls, edges and corners.
    pub boundary: Calibration,
    /// 1 over the lattice's gradient gain ([`lattice_gradient_gain`]): WCSPH's pressure
    /// force is scaled by it, so that still water's pressure is ρ0·g·depth rather than 12%
    /// more, and PBF's multipliers read as pressure through it.
    pub pressure_gain: f32,
}

impl Fluid {
    pub fn new(params: &Params, spacing: f32) -> Self {
        let h = params.smoothing_radius;
        let sum = lattice_density_sum(spacing, h);
        let mass = params.rest_density / sum;
        Self {
            mass,
            near_rest_density: mass * lattice_near_sum(spacing, h),
            // ∇_j C_i = (m/ρ0)∇W_ij, and m/ρ0 = 1/sum.
            rest_constraint_gradient: lattice_gradient_sum(spacing, h) / (sum * sum),
            boundary: Calibration::fit(Table::get(), spacing, h),
            pressure_gain: 1.0 / lattice_gradient_gain(spacing, h),
        }
    }
}
