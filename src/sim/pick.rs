//! Picking: the point where a ray from the camera first meets the fluid, found on the GPU from
//! the solver's own positions, with [`nearest_hit`] as its CPU twin.

use super::constants::WORKGROUP_SIZE;
use super::gpu_util::{bind, dispatch, groups, pipeline, Readback};
use super::layout::PickParams;
use crate::shaders;
use glam::Vec3;

/// A ray in world space; `dir` has unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub dir: Vec3,
}

impl Ray {
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.dir * t
    }
}

/// Distance along `ray` to the first particle sphere of `radius` it enters, if any; the
/// GPU pass computes the same.
pub fn nearest_hit(
    positions: impl IntoIterator<Item = Vec3>,
    ray: Ray,
    radius: f32,
) -> Option<f32> {
    let r2 = radius * radius;
    positions
        .into_iter()
        .filter_map(|p| {
            let to_p = p - ray.origin;
            let along = to_p.dot(ray.dir);
            let miss2 = to_p.dot(to_p) - along * along;
            (along > 0.0 && miss2 <= r2).then(|| (along - (r2 - miss2).max(0.0).sqrt()).max(0.0))
        })
        .min_by(f32::total_cmp)
}

/// The pick pass and its buffers, bound to both of the solver's position buffers.
pub struct GpuPicker {
    pipeline: wgpu::ComputePipeline,
    groups: [wgpu::BindGroup; 2],
    uniforms: wgpu::Buffer,
    nearest: wgpu::Buffer,
}

/// A pick on its way back from the GPU.
pub struct PendingPick {
    readback: Readback<u32>,
    pub ray: Ray,
}

impl PendingPick {
    /// `Some(hit distance or None for a miss)` once the GPU has answered.
    pub fn try_take(&mut self) -> Option<Option<f32>> {
        self.readback
            .try_take()
            .map(|r| r.ok().and_then(|v| decode(v.first().copied()?)))
    }

    pub async fn wait(self, device: &wgpu::Device) -> Option<f32> {
        decode(*self.readback.wait(device).await.ok()?.first()?)
    }
}

fn decode(bits: u32) -> Option<f32> {
    (bits != u32::MAX).then(|| f32::from_bits(bits))
}

impl GpuPicker {
    pub fn new(device: &wgpu::Device, positions: [&wgpu::Buffer; 2]) -> Self {
        let module = shaders::PICK.create(device);
        let pipeline = pipeline(device, &module, "main");
        let uniforms = super::gpu_util::uniform(device, "pick params", &PickParams::default());
        let nearest = super::gpu_util::storage(device, "pick nearest", 4);
        let groups = positions.map(|pos| {
            bind(
                device,
                &pipeline,
                &[(0, &uniforms), (1, pos), (2, &nearest)],
            )
        });
        Self {
            pipeline,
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
        PendingPick {
            readback: readback.map(),
            ray,
        }
    }
}
