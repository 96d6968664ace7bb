//! The seed's weakly compressible SPH: density, an equation of state with near-pressure and
//! the momentum-conserving pressure term, then XSPH and the walls; its step follows the
//! speed of sound.

mod cpu;
mod gpu;

use super::{GpuPasses, PressureModel, SolverKind};
use crate::sim::cpu::neighbours::{Neighbours, Stepped};
use crate::sim::params::Params;
use glam::Vec3;

pub struct Wcsph;

impl SolverKind for Wcsph {
    fn stages(&self) -> [&'static str; 3] {
        ["density", "pressure", "integrate"]
    }

    /// An acoustic CFL with the speed clamp as the flow-speed bound, and the force criterion
    /// `0.25·√(h/a)` for the larger of gravity and the push/pull tool.
    fn max_dt(&self, p: &Params) -> f32 {
        let h = p.smoothing_radius;
        let acoustic = p.cfl * h / (p.stiffness.sqrt() + p.max_speed);
        let g = Vec3::from(p.gravity).length().max(p.interaction_strength);
        let force = if g > 0.0 {
            0.25 * (h / g).sqrt()
        } else {
            f32::INFINITY
        };
        acoustic.min(force)
    }

    fn iterates(&self) -> bool {
        false
    }

    /// The equation of state, with `tension` of it below ρ0.
    fn pressure(&self, m: &PressureModel, density: f32, _: f32) -> f32 {
        let p = m.stiffness * (density - m.rest_density);
        if p < 0.0 {
            p * m.tension
        } else {
            p
        }
    }

    fn pipelines(&self, device: &wgpu::Device) -> Box<dyn GpuPasses> {
        Box::new(gpu::Pipelines::new(device))
    }

    fn cpu_step(&self, nb: &Neighbours, ids: &[u32], vpred: &[Vec3], _: &[f32]) -> Stepped {
        cpu::step(nb, ids, vpred)
    }
}
