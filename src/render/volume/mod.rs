//! The density volume the ray-marched and marching-cubes methods draw from: each frame the
//! particles are splatted with the solver's density kernel into a fixed-point field over the
//! padded tank, which is resolved into a 3D texture of density and gradient and a coarse
//! grid of block maxima for empty-space skipping. One compute pass, no read-back.
//!
//! | pass      | reads                     | writes |
//! |-----------|---------------------------|--------|
//! | splat     | particle positions        | field (atomic fixed point) |
//! | resolve   | field                     | volume texture: density, gradient |
//! | occupancy | field                     | block maxima |

pub mod cpu;
pub mod grid;

use super::shaders;
use super::uniforms::VolumeUniforms;
use crate::gpu::shader::ComputeEntry;
use crate::gpu::{groups, linear_sampler, storage, uniform, GpuContext};
use crate::sim::constants::WORKGROUP_SIZE;
use grid::{VolumeGrid, VolumeLimits, BLOCK, MIN_CELL_PER_H};
use std::sync::Arc;
use wgpu::BindingResource as R;

/// Fixed-point units per unit of density in the splatted field: fine enough that rounding
/// each contribution moves the surface by far less than a sample, coarse enough that a
/// sample holds thousands of overlapping particles.
pub const FIELD_SCALE: f32 = 1048576.0;
/// The most samples a particle reaches along one axis from its centre.
pub const MAX_REACH_SAMPLES: f32 = 1.0 / MIN_CELL_PER_H;
pub const VOLUME_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
pub const OCCUPANCY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;

/// What the volume is built from this frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldSource {
    /// The solver's smoothing radius, m.
    pub h: f32,
    /// Mass over rest density: the volume each particle stands for, m³.
    pub particle_volume: f32,
}

impl FieldSource {
    /// What `sim`'s particles stand for.
    pub fn of(sim: &crate::sim::Simulation) -> Self {
        let params = sim.params();
        Self {
            h: params.smoothing_radius,
            particle_volume: sim.mass() / params.rest_density,
        }
    }

    /// The density kernel's coefficient scaled so the field is 1 in water at rest.
    pub fn kernel(&self) -> f32 {
        crate::sim::kernels::KernelCoefficients::new(self.h).density * self.particle_volume
    }
}

/// Why a device cannot hold the coarsest density volume, if it cannot: the resolve pass
/// writes one 3D storage texture of at least [`grid::MIN_RESOLUTION`] samples a side.
pub fn unsupported(caps: &super::method::RenderCaps) -> Option<String> {
    if caps.max_texture_dimension_3d < grid::MIN_RESOLUTION {
        Some(format!(
            "its 3D textures reach {} samples a side, and the density volume needs {}",
            caps.max_texture_dimension_3d,
            grid::MIN_RESOLUTION
        ))
    } else if caps.max_storage_textures_per_shader_stage == 0 {
        Some("it cannot write storage textures, which the density volume is built in".into())
    } else {
        None
    }
}

struct Pipelines {
    splat: wgpu::ComputePipeline,
    resolve: wgpu::ComputePipeline,
    occupancy: wgpu::ComputePipeline,
}

/// The GPU resources of one lattice.
pub struct DensityVolume {
    pipelines: Arc<Pipelines>,
    pub grid: VolumeGrid,
    pub uniforms: crate::gpu::Buffer,
    field: crate::gpu::Buffer,
    pub texture: crate::gpu::Texture,
    pub view: wgpu::TextureView,
    pub occupancy: crate::gpu::Texture,
    pub occupancy_view: wgpu::TextureView,
    resolve_group: wgpu::BindGroup,
    occupancy_group: wgpu::BindGroup,
    /// The splat's group over each of the solver's position buffers, by the first's identity.
    splats: Option<(wgpu::Buffer, [wgpu::BindGroup; 2])>,
}

fn texture_3d(
    device: &wgpu::Device,
    label: &str,
    size: glam::UVec3,
    format: wgpu::TextureFormat,
) -> (crate::gpu::Texture, wgpu::TextureView) {
    let texture = crate::gpu::Texture::new(
        device,
        &wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: size.x.max(1),
                height: size.y.max(1),
                depth_or_array_layers: size.z.max(1),
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D3,
            format,
            usage: wgpu::TextureUsages::STORAGE_BINDING
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        },
    );
    let view = texture.create_view(&Default::default());
    (texture, view)
}

impl DensityVolume {
    pub fn new(ctx: &GpuContext, grid: VolumeGrid) -> Self {
        let device = &ctx.device;
        let pipelines = ctx.shared((), |d| {
            let splat = shaders::VOLUME_SPLAT.create(d);
            let resolve = shaders::VOLUME_RESOLVE.create(d);
            Pipelines {
                splat: shaders::VOLUME_SPLAT_MAIN.pipeline_of(d, &splat),
                resolve: shaders::VOLUME_RESOLVE_MAIN.pipeline_of(d, &resolve),
                occupancy: shaders::VOLUME_OCCUPANCY.pipeline_of(d, &resolve),
            }
        });
        let uniforms = uniform(device, "volume", &VolumeUniforms::default());
        let field = storage(device, "volume field", u64::from(grid.samples()) * 4);
        let (texture, view) = texture_3d(device, "volume", grid.dims, VOLUME_FORMAT);
        let (occupancy, occupancy_view) =
            texture_3d(device, "volume occupancy", grid.blocks(), OCCUPANCY_FORMAT);
        // The two passes that read the field, each into its own texture.
        let reading = |entry: &ComputeEntry, pipeline, (out, target)| {
            entry.bind_resources(
                device,
                pipeline,
                vec![
                    ("vol", uniforms.as_entire_binding()),
                    ("field", field.as_entire_binding()),
                    (out, R::TextureView(target)),
                ],
            )
        };
        let resolve_group = reading(
            &shaders::VOLUME_RESOLVE_MAIN,
            &pipelines.resolve,
            ("volume_out", &view),
        );
        let occupancy_group = reading(
            &shaders::VOLUME_OCCUPANCY,
            &pipelines.occupancy,
            ("occupancy_out", &occupancy_view),
        );
        Self {
            pipelines,
            grid,
            uniforms,
            field,
            texture,
            view,
            occupancy,
            occupancy_view,
            resolve_group,
            occupancy_group,
            splats: None,
        }
    }

    /// The lattice for `container` at the style's resolution on this device.
    pub fn fit(
        ctx: &GpuContext,
        container: crate::sim::Aabb,
        h: f32,
        resolution: u32,
    ) -> VolumeGrid {
        VolumeGrid::fit(
            container,
            h,
            resolution,
            VolumeLimits::of(&ctx.device.limits()),
        )
    }

    /// The uniforms of this lattice for `count` particles of `source`, with the reading
    /// methods' settings.
    pub fn uniforms(&self, source: FieldSource, count: u32) -> VolumeUniforms {
        let g = &self.grid;
        VolumeUniforms {
            origin: g.origin.extend(g.cell).to_array(),
            dims: g.dims.extend(count).to_array(),
            blocks: g.blocks().extend(BLOCK).to_array(),
            h: source.h,
            kernel: source.kernel(),
            ..VolumeUniforms::default()
        }
    }

    /// Records the splat, resolve and occupancy passes over `positions` into one compute pass.
    pub fn encode(
        &mut self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        particles: crate::sim::ParticleBuffers<'_>,
        count: u32,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let p = &self.pipelines;
        if self
            .splats
            .as_ref()
            .is_none_or(|(first, _)| first != particles.positions[0])
        {
            let groups = [0, 1].map(|c| {
                shaders::VOLUME_SPLAT_MAIN.bind(
                    &ctx.device,
                    &p.splat,
                    &[
                        ("vol", &self.uniforms),
                        ("positions", particles.positions[c]),
                        ("field", &self.field),
                    ],
                )
            });
            self.splats = Some((particles.positions[0].clone(), groups));
        }
        let splat = &self.splats.as_ref().expect("made above").1[particles.current];
        encoder.clear_buffer(&self.field, 0, None);
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("volume"),
            timestamp_writes: timestamps,
        });
        pass.set_pipeline(&p.splat);
        pass.set_bind_group(0, splat, &[]);
        pass.dispatch_workgroups(groups(count, WORKGROUP_SIZE), 1, 1);
        let by4 = |v: glam::UVec3| v.map(|x| x.div_ceil(4).max(1));
        let d = by4(self.grid.dims);
        pass.set_pipeline(&p.resolve);
        pass.set_bind_group(0, &self.resolve_group, &[]);
        pass.dispatch_workgroups(d.x, d.y, d.z);
        let b = by4(self.grid.blocks());
        pass.set_pipeline(&p.occupancy);
        pass.set_bind_group(0, &self.occupancy_group, &[]);
        pass.dispatch_workgroups(b.x, b.y, b.z);
    }
}

/// What the methods that draw from the volume share: their uniforms, the sampler and the
/// volume, re-made when the tank, the kernel or the resolution changes its lattice.
pub struct VolumeSurface {
    pub view: crate::gpu::Buffer,
    pub fluid: crate::gpu::Buffer,
    pub sampler: wgpu::Sampler,
    volume: Option<DensityVolume>,
}

impl VolumeSurface {
    pub fn new(ctx: &GpuContext) -> Self {
        let device = &ctx.device;
        Self {
            view: uniform(
                device,
                "volume view",
                &super::uniforms::ViewUniforms::default(),
            ),
            fluid: uniform(
                device,
                "volume material",
                &super::uniforms::FluidUniforms::default(),
            ),
            sampler: linear_sampler(device, "volume linear clamp"),
            volume: None,
        }
    }

    /// Writes this frame's uniforms and records the volume's passes as the method's timed
    /// pass `pass`; `max_triangles` is what the method's mesh holds (0 without one).
    pub fn prepare(
        &mut self,
        f: &mut super::method::MethodFrame<'_>,
        pass: usize,
        max_triangles: u32,
    ) {
        let ctx = f.ctx;
        let frame = f.frame;
        let grid = DensityVolume::fit(
            ctx,
            frame.container,
            frame.field.h,
            f.style.volume.resolution,
        );
        if self.volume.as_ref().is_none_or(|v| v.grid != grid) {
            self.volume = None;
            self.volume = Some(DensityVolume::new(ctx, grid));
        }
        let volume = self.volume.as_mut().expect("made above");
        let aspect = f.size.0.max(1) as f32 / f.size.1.max(1) as f32;
        let inv_view_proj = frame.camera.view_projection(aspect).inverse();
        let u = VolumeUniforms {
            inv_view_proj: inv_view_proj.to_cols_array_2d(),
            iso: f.style.volume.iso,
            max_steps: f.style.volume.max_steps,
            max_triangles,
            ..volume.uniforms(frame.field, frame.count)
        };
        let queue = &ctx.queue;
        queue.write_buffer(&volume.uniforms, 0, bytemuck::bytes_of(&u));
        queue.write_buffer(&self.view, 0, bytemuck::bytes_of(&f.view));
        let material = super::fluid::material_uniforms(f);
        queue.write_buffer(&self.fluid, 0, bytemuck::bytes_of(&material));
        volume.encode(
            ctx,
            f.encoder,
            frame.particles,
            frame.count,
            f.stamps.compute(pass),
        );
    }

    pub fn volume(&self) -> Option<&DensityVolume> {
        self.volume.as_ref()
    }
}
