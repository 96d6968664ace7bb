//! Small wgpu helpers shared by the solver's and the renderer's passes.

use super::track::{Buffer, Texture};
use bytemuck::Pod;

/// A compute pipeline for `entry` of `module`, with the layout WGSL implies.
pub fn compute_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    entry: &str,
) -> wgpu::ComputePipeline {
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: None,
        module,
        entry_point: Some(entry),
        compilation_options: Default::default(),
        cache: None,
    })
}

/// A bind group on `layout` with each `(binding, resource)`.
pub fn bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    entries: &[(u32, wgpu::BindingResource<'_>)],
) -> wgpu::BindGroup {
    let entries: Vec<_> = entries
        .iter()
        .map(|(binding, resource)| wgpu::BindGroupEntry {
            binding: *binding,
            resource: resource.clone(),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout,
        entries: &entries,
    })
}

pub fn storage(device: &wgpu::Device, label: &str, bytes: u64) -> Buffer {
    Buffer::new(
        device,
        &wgpu::BufferDescriptor {
            label: Some(label),
            size: bytes.max(16),
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_DST
                | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        },
    )
}

/// A buffer the CPU maps to read what is copied into it.
pub fn staging(device: &wgpu::Device, label: &str, bytes: u64) -> Buffer {
    Buffer::new(
        device,
        &wgpu::BufferDescriptor {
            label: Some(label),
            size: bytes,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        },
    )
}

/// The storage buffer in `slot`, replaced only when it holds fewer than `bytes`: by one with
/// room to double, so a count that creeps up (an emitter's) does not re-make it every frame,
/// within what one binding may hold; `None` where `bytes` is more than that.
pub fn grown<'a>(
    slot: &'a mut Option<Buffer>,
    device: &wgpu::Device,
    label: &str,
    bytes: u64,
) -> Option<&'a Buffer> {
    let most = device.limits().max_storage_buffer_binding_size;
    if bytes > most {
        return None;
    }
    if slot.as_ref().is_none_or(|b| b.size() < bytes) {
        *slot = Some(storage(device, label, (bytes * 2).min(most)));
    }
    slot.as_ref()
}

pub fn uniform<T: Pod>(device: &wgpu::Device, label: &str, value: &T) -> Buffer {
    Buffer::init(
        device,
        &wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::bytes_of(value),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        },
    )
}

/// A sampler that filters linearly, clamped to the edge (wgpu's default).
pub fn linear_sampler(device: &wgpu::Device, label: &str) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some(label),
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    })
}

/// Workgroups needed for one thread per item.
pub fn groups(items: u32, workgroup: u32) -> u32 {
    items.div_ceil(workgroup).max(1)
}

pub fn dispatch(
    pass: &mut wgpu::ComputePass<'_>,
    pipeline: &wgpu::ComputePipeline,
    group: &wgpu::BindGroup,
    workgroups: u32,
) {
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, group, &[]);
    pass.dispatch_workgroups(workgroups, 1, 1);
}

/// A 2D texture of at least 1×1 pixels and its default view: render targets, and offscreen
/// targets in the CLI and tests.
pub fn texture(
    device: &wgpu::Device,
    label: &str,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> (Texture, wgpu::TextureView) {
    let texture = Texture::new(
        device,
        &wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: width.max(1),
                height: height.max(1),
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        },
    );
    let view = texture.create_view(&Default::default());
    (texture, view)
}
