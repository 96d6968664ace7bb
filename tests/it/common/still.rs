//! Shared by the render tests that draw a simulated frame (beside `common` and `offscreen`): a preset scene after some frames of
//! the CPU twin, which is deterministic, so only rendering can change the picture.

use glam::Vec4;
use tidepool::render::camera::OrbitCamera;
use tidepool::render::{Frame, Renderer};
use tidepool::scene::preset;
use tidepool::sim::{ParticleBuffers, Simulation};

/// A scene refilled with about `particles` particles, after `frames` frames of the CPU twin.
pub struct Still {
    pub scene: tidepool::scene::Scene,
    pub spacing: f32,
    pub field: tidepool::render::volume::FieldSource,
    /// Positions (id in w) and velocities as the renderer reads them.
    pub pos: Vec<Vec4>,
    pub vel: Vec<Vec4>,
    /// Neighbour lists as the GPU solver writes them, for the anisotropic splats.
    pub list: Vec<u32>,
}

pub fn still(name: &str, particles: u32, frames: u32) -> Still {
    let mut scene = preset(name).unwrap();
    scene.particles = Some(particles);
    let setup = scene.setup().unwrap();
    let mut sim = Simulation::cpu(&setup).unwrap();
    for _ in 0..frames {
        sim.step(1.0 / 60.0);
    }
    let state = crate::common::read(&sim);
    let pos: Vec<Vec4> = state
        .particles
        .iter()
        .map(|p| p.position.extend(p.id as f32))
        .collect();
    let vel = state
        .particles
        .iter()
        .map(|p| p.velocity.extend(0.0))
        .collect();
    let field = tidepool::render::volume::FieldSource::of(&sim);
    Still {
        scene,
        spacing: setup.state.spacing,
        list: crate::common::neighbour_lists(&pos, field.h),
        field,
        pos,
        vel,
    }
}

impl Still {
    /// The camera the page starts with for this scene at `size`.
    pub fn camera(&self, size: (u32, u32)) -> OrbitCamera {
        OrbitCamera::framing(self.scene.container.aabb(), size.0 as f32 / size.1 as f32)
    }

    /// Draws this frame with `renderer` from `camera` into a new target of `size`.
    pub fn draw(
        &self,
        ctx: &tidepool::gpu::GpuContext,
        renderer: &mut Renderer,
        camera: &OrbitCamera,
        size: (u32, u32),
        format: wgpu::TextureFormat,
    ) -> Vec<[u8; 4]> {
        let (positions, velocities) = (
            crate::common::storage(ctx, &self.pos),
            crate::common::storage(ctx, &self.vel),
        );
        let listed = crate::common::listed_buffers(ctx, &self.list, self.pos.len(), self.field.h);
        crate::common::offscreen::draw(
            ctx,
            renderer,
            size,
            format,
            &Frame {
                camera,
                container: self.scene.container.aabb(),
                particles: ParticleBuffers {
                    neighbours: Some(listed.neighbours()),
                    ..ParticleBuffers::one(&positions, &velocities)
                },
                count: self.pos.len() as u32,
                particle_radius: 0.5 * self.spacing,
                field: self.field,
                obstacles: &self.scene.obstacles,
                time: 0.0,
            },
        )
    }
}
