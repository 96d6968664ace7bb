//! Render pipelines and passes as the renderer's passes use them: vertices pulled from the
//! vertex index, one colour target, an optional depth test.

use super::DEPTH_FORMAT;
use crate::gpu::shader::{Declared, DrawEntry};

/// How a pipeline uses the pass's depth attachment.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Depth {
    /// The pass has none.
    None,
    /// Test against it and write the nearer depth.
    Test(wgpu::CompareFunction),
    /// The pass has one, but this draw neither tests nor writes it.
    Ignore,
}

/// Adds each fragment's colour to the target's.
pub const ADD: wgpu::BlendState = wgpu::BlendState {
    color: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    },
    alpha: wgpu::BlendComponent::REPLACE,
};

/// A render pipeline as it is being described: a draw of [`DrawEntry`].
pub struct Draw<'a> {
    pub entry: DrawEntry,
    /// Made from `entry.module` for draws that share it; `None` compiles the module for
    /// this pipeline alone.
    pub module: Option<&'a wgpu::ShaderModule>,
    pub format: wgpu::TextureFormat,
    pub topology: wgpu::PrimitiveTopology,
    pub depth: Depth,
    pub blend: Option<wgpu::BlendState>,
}

impl<'a> Draw<'a> {
    /// Triangles, no depth, no blending.
    pub fn new(entry: DrawEntry, format: wgpu::TextureFormat) -> Self {
        Self {
            entry,
            module: None,
            format,
            topology: wgpu::PrimitiveTopology::TriangleList,
            depth: Depth::None,
            blend: None,
        }
    }

    pub fn depth(self, depth: Depth) -> Self {
        Self { depth, ..self }
    }

    /// From `module`, made from the entry's module and shared with other draws.
    pub fn of(self, module: &'a wgpu::ShaderModule) -> Self {
        Self {
            module: Some(module),
            ..self
        }
    }

    pub fn pipeline(&self, device: &wgpu::Device) -> DrawPipeline {
        let depth_stencil = match self.depth {
            Depth::None => None,
            Depth::Test(compare) => Some((true, compare)),
            Depth::Ignore => Some((false, wgpu::CompareFunction::Always)),
        }
        .map(|(write, compare)| wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(write),
            depth_compare: Some(compare),
            stencil: Default::default(),
            bias: Default::default(),
        });
        let own;
        let module = match self.module {
            Some(m) => m,
            None => {
                own = self.entry.module.create(device);
                &own
            }
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(self.entry.fragment),
            layout: None,
            vertex: wgpu::VertexState {
                module,
                entry_point: Some(self.entry.vertex),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState {
                topology: self.topology,
                ..Default::default()
            },
            depth_stencil,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module,
                entry_point: Some(self.entry.fragment),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: self.format,
                    blend: self.blend,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        DrawPipeline {
            entry: self.entry,
            pipeline,
        }
    }
}

/// A render pipeline and the draw it was made for, which names what it binds.
pub struct DrawPipeline {
    pub entry: DrawEntry,
    pub pipeline: wgpu::RenderPipeline,
}

impl DrawPipeline {
    /// Its bind group over resources given by name: every binding its draw declares, each
    /// once.
    pub fn bind(
        &self,
        device: &wgpu::Device,
        named: Vec<(&str, wgpu::BindingResource<'_>)>,
    ) -> wgpu::BindGroup {
        self.entry
            .group(device, &self.pipeline.get_bind_group_layout(0), named)
    }

    /// The same over whole buffers.
    pub fn bind_buffers(
        &self,
        device: &wgpu::Device,
        named: &[(&str, &wgpu::Buffer)],
    ) -> wgpu::BindGroup {
        self.entry
            .group_of_buffers(device, &self.pipeline.get_bind_group_layout(0), named)
    }
}

/// What a render pass does with its depth attachment.
pub enum DepthOps<'a> {
    /// Starts cleared; kept when `store`.
    Clear(&'a wgpu::TextureView, bool),
    /// Starts with what an earlier pass left.
    Load(&'a wgpu::TextureView),
}

/// A render pass onto `target`, cleared to `clear`.
pub fn begin<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    target: &wgpu::TextureView,
    clear: wgpu::Color,
    depth: Option<DepthOps<'_>>,
    timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
) -> wgpu::RenderPass<'e> {
    start(
        encoder,
        (label, target, wgpu::LoadOp::Clear(clear)),
        depth,
        timestamps,
    )
}

/// A render pass that draws over what `target` holds, without depth.
pub fn begin_over<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    target: &wgpu::TextureView,
    timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
) -> wgpu::RenderPass<'e> {
    start(
        encoder,
        (label, target, wgpu::LoadOp::Load),
        None,
        timestamps,
    )
}

fn start<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    (label, target, load): (&str, &wgpu::TextureView, wgpu::LoadOp<wgpu::Color>),
    depth: Option<DepthOps<'_>>,
    timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
) -> wgpu::RenderPass<'e> {
    let depth_stencil_attachment = depth.map(|d| {
        let (view, load, store) = match d {
            DepthOps::Clear(view, store) => (view, wgpu::LoadOp::Clear(1.0), store),
            DepthOps::Load(view) => (view, wgpu::LoadOp::Load, false),
        };
        wgpu::RenderPassDepthStencilAttachment {
            view,
            depth_ops: Some(wgpu::Operations {
                load,
                store: if store {
                    wgpu::StoreOp::Store
                } else {
                    wgpu::StoreOp::Discard
                },
            }),
            stencil_ops: None,
        }
    });
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: target,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load,
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment,
        timestamp_writes: timestamps,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// Something made for a key (a buffer, a target's view) and kept while the key stays the
/// same, so a frame makes no bind groups unless the buffers or targets changed.
pub struct Cached<K, T>(Option<(K, T)>);

impl<K, T> Default for Cached<K, T> {
    fn default() -> Self {
        Self(None)
    }
}

impl<K: PartialEq + Clone, T> Cached<K, T> {
    pub fn get(&mut self, key: &K, make: impl FnOnce() -> T) -> &T {
        if self.0.as_ref().is_none_or(|(k, _)| k != key) {
            self.0 = Some((key.clone(), make()));
        }
        &self.0.as_ref().expect("made above").1
    }

    pub fn clear(&mut self) {
        self.0 = None;
    }
}

/// Sets `pipeline` and `group` and draws `vertices` × `instances`.
pub fn draw(
    pass: &mut wgpu::RenderPass<'_>,
    pipeline: &DrawPipeline,
    group: &wgpu::BindGroup,
    vertices: u32,
    instances: u32,
) {
    pass.set_pipeline(&pipeline.pipeline);
    pass.set_bind_group(0, group, &[]);
    pass.draw(0..vertices, 0..instances);
}

/// The group of a separable filter pass (`fluid/filter.wgsl`) on `pipeline`: its step
/// uniforms, the texture it reads, and `more` that the pass binds.
pub fn filter_group<'a>(
    device: &wgpu::Device,
    pipeline: &DrawPipeline,
    (step, source): (&'a wgpu::Buffer, &'a wgpu::TextureView),
    mut more: Vec<(&str, wgpu::BindingResource<'a>)>,
) -> wgpu::BindGroup {
    more.push(("pass_step", step.as_entire_binding()));
    more.push(("source", wgpu::BindingResource::TextureView(source)));
    pipeline.bind(device, more)
}

/// The two directions of a separable filter pass, x then y, as its step uniforms.
pub fn filter_steps(device: &wgpu::Device) -> [crate::gpu::Buffer; 2] {
    [[1, 0], [0, 1]].map(|dir| {
        crate::gpu::uniform(
            device,
            "filter step",
            &super::uniforms::FilterStep {
                dir,
                ..Default::default()
            },
        )
    })
}
