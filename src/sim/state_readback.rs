//! The particles on their way back from the GPU solver, turned into a [`ParticleState`] once
//! the copies are mapped.

use super::error::SimError;
use super::state::{Particle, ParticleState};
use crate::gpu::Readback;
use glam::Vec4;

/// The particles on their way back from the GPU, as `Backend::read` starts them.
pub struct StateReadback {
    pub(super) device: wgpu::Device,
    /// What the pressure of a particle read back is.
    pub(super) pressure: crate::sim::solvers::PressureModel,
    pub(super) pos: Readback<Vec4>,
    pub(super) vel: Readback<Vec4>,
    pub(super) density: Readback<[f32; 4]>,
    pub(super) recovered: Readback<u32>,
}

impl StateReadback {
    pub async fn finish(self) -> Result<ParticleState, SimError> {
        let d = &self.device;
        let failed = |_| SimError::Readback;
        let pos = self.pos.wait(d).await.map_err(failed)?;
        let vel = self.vel.wait(d).await.map_err(failed)?;
        let density = self.density.wait(d).await.map_err(failed)?;
        let recovered = self.recovered.wait(d).await.map_err(failed)?;
        let particles = pos
            .iter()
            .zip(&vel)
            .zip(&density)
            .map(|((p, v), d)| Particle {
                id: p.w as u32,
                position: p.truncate(),
                velocity: v.truncate(),
                density: d[0],
                near_density: d[1],
                pressure: self.pressure.of(d[0], v.w),
            })
            .collect();
        Ok(ParticleState {
            particles,
            recovered: recovered.first().copied().unwrap_or(0),
        })
    }
}
