//! The pick pass, bound to both of the solver's position buffers.

use crate::gpu::{dispatch, groups, storage, uniform, Readback};
use crate::sim::constants::WORKGROUP_SIZE;
use crate::sim::layout::PickParams;
use crate::sim::pick::{PendingPick, Ray};
use crate::sim::shaders::PICK_MAIN;

pub struct GpuPicker {
    pipeline: wgpu::ComputePipeline,
    groups: [wgpu::BindGroup; 2],
    uniforms: crate::gpu::Buffer,
    nearest: crate::gpu::Buffer,
}

impl GpuPicker {
    pub fn new(
        device: &wgpu::Device,
        pipeline: &wgpu::ComputePipeline,
        positions: [&wgpu::Buffer; 2],
    ) -> Self {
        let uniforms = uniform(device, "pick params", &PickParams::default());
        let nearest = storage(device, "pick nearest", 4);
        let groups = positions.map(|pos| {
            PICK_MAIN.bind(
                device,
                pipeline,
                &[("pick", &uniforms), ("pos", pos), ("nearest", &nearest)],
            )
        });
        Self {
            pipeline: pipeline.clone(),
            groups,
            uniforms,
            nearest,
        }
    }

    /// Casts `ray` against `count` particles of position set `set`.
    pub fn pick(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        set: usize,
        count: u32,
        ray: Ray,
        radius: f32,
    ) -> PendingPick {
        let params = PickParams {
            origin: ray.origin.extend(radius).to_array(),
            dir: ray.dir.normalize_or_zero().extend(0.0).to_array(),
            count,
            ..PickParams::default()
        };
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&params));
        queue.write_buffer(&self.nearest, 0, bytemuck::bytes_of(&u32::MAX));
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("pick"),
        });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("pick"),
                timestamp_writes: None,
            });
            dispatch(
                &mut pass,
                &self.pipeline,
                &self.groups[set],
                groups(count, WORKGROUP_SIZE),
            );
        }
        let readback = Readback::encode(device, &mut encoder, &self.nearest, 1);
        queue.submit([encoder.finish()]);
        PendingPick::gpu(ray, device.clone(), readback.map())
    }
}
