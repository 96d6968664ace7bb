//! Position Based Fluids (Macklin & Müller 2013): a density constraint solved in Jacobi
//! iterations until the compression is within its tolerance, warm-started, then the velocity
//! from the position change, XSPH and vorticity confinement; its step follows the flow.

mod cpu;
mod gpu;

use super::{GpuPasses, PressureModel, SolverKind};
use crate::sim::cpu::neighbours::{Neighbours, Stepped};
use crate::sim::params::Params;
use glam::Vec3;

pub struct Pbf;

impl SolverKind for Pbf {
    fn stages(&self) -> [&'static str; 3] {
        ["constraint", "velocity", "viscosity"]
    }

    /// A flow CFL on the speed clamp: the constraint projection is unconditionally stable,
    /// so neither sound nor forces bound it.
    fn max_dt(&self, p: &Params) -> f32 {
        p.flow_cfl * p.smoothing_radius / p.max_speed
    }

    fn iterates(&self) -> bool {
        true
    }

    /// From the multipliers its iterations applied, `kinematic` = −Σλ/dt² (m²/s²): the
    /// pressure over ρ0 that would have moved the particle as far in one step through the
    /// lattice's SPH gradient.
    fn pressure(&self, m: &PressureModel, _: f32, kinematic: f32) -> f32 {
        m.rest_density * kinematic / m.gain
    }

    fn pipelines(&self, device: &wgpu::Device) -> Box<dyn GpuPasses> {
        Box::new(gpu::Pipelines::new(device))
    }

    fn cpu_step(&self, nb: &Neighbours, ids: &[u32], vpred: &[Vec3], pressure: &[f32]) -> Stepped {
        cpu::step(nb, ids, vpred, pressure)
    }
}
