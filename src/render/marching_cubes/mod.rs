//! Marching-cubes water: the density volume's iso surface as a triangle mesh built on the
//! GPU each frame and drawn with an indirect draw, with no read-back. The case table is
//! derived in [`table`]; [`cpu`] is the mesh's twin.
//!
//! | pass      | reads                        | writes |
//! |-----------|------------------------------|--------|
//! | volume    | particle positions           | density volume |
//! | mesh      | volume, case table           | triangle counts, their scan, vertices, draw arguments |
//! | thickness | vertices                     | signed distances summed: the water along each pixel's ray |
//! | shade     | vertices, scene colour, thickness | the output target |

pub mod cpu;
pub mod table;

use super::method::{Method, MethodFrame, RenderMethod};
use super::pipeline::{begin, draw, Depth, DepthOps, Draw, DrawPipeline, ADD};
use super::volume::VolumeSurface;
use super::{shaders, Style};
use crate::gpu::shader::{ComputeEntry, Declared};
use crate::gpu::{storage, GpuContext};
use crate::sim::constants::WORKGROUP_SIZE;
use crate::sim::gpu::scan::{Scan, ScanPipelines};
use std::sync::Arc;
use wgpu::BindingResource as R;

pub const METHOD: Method = Method {
    name: "marching-cubes",
    passes: &PASSES,
    unsupported,
    create: |ctx, format| Box::new(MarchingCubes::new(ctx, format)),
};

/// Timed passes, in order (after the scene pass).
pub const PASSES: [&str; 4] = [super::method::VOLUME_PASS, "mesh", "thickness", "shade"];

/// Bytes a vertex takes: position bits and a packed normal.
pub const VERTEX_BYTES: u64 = 16;
/// The most the vertex buffer may take: about 700 000 triangles, more than a phone draws
/// in a frame, and within every device's storage binding.
pub const MESH_BYTES: u64 = 32 << 20;
pub const THICKNESS_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R16Float;

/// The vertex buffer a device must hold for a useful mesh: a ball at the coarsest volume.
const MIN_MESH_BYTES: u64 = 4 << 20;

fn unsupported(caps: &super::method::RenderCaps) -> Option<String> {
    super::volume::unsupported(caps).or_else(|| {
        (caps.max_storage_buffer_binding_size < MIN_MESH_BYTES).then(|| {
            format!(
                "its storage buffers hold {} KiB, and a mesh needs {} KiB",
                caps.max_storage_buffer_binding_size >> 10,
                MIN_MESH_BYTES >> 10
            )
        })
    })
}

struct Pipelines {
    classify: wgpu::ComputePipeline,
    emit: wgpu::ComputePipeline,
    finish: wgpu::ComputePipeline,
    scan: ScanPipelines,
    thickness: DrawPipeline,
    behind: DrawPipeline,
    shade: DrawPipeline,
}

impl Pipelines {
    fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let mesh = shaders::MC_MESH.create(device);
        let drawn = shaders::MC_DRAW.create(device);
        let surface = |entry| Draw::new(entry, format).of(&drawn);
        Self {
            classify: shaders::MC_CLASSIFY.pipeline_of(device, &mesh),
            emit: shaders::MC_EMIT.pipeline_of(device, &mesh),
            finish: shaders::MC_FINISH.pipeline_of(device, &mesh),
            scan: ScanPipelines::new(device),
            thickness: Draw {
                format: THICKNESS_FORMAT,
                blend: Some(ADD),
                ..surface(shaders::MC_THICKNESS)
            }
            .pipeline(device),
            behind: surface(shaders::MC_BEHIND)
                .depth(Depth::Ignore)
                .pipeline(device),
            shade: surface(shaders::MC_SHADE)
                .depth(Depth::Test(wgpu::CompareFunction::Less))
                .pipeline(device),
        }
    }
}

/// The mesh's buffers for one volume.
struct Mesh {
    /// The volume's texture the groups read.
    volume: wgpu::TextureView,
    cells: u32,
    _offsets: crate::gpu::Buffer,
    vertices: crate::gpu::Buffer,
    draw_args: crate::gpu::Buffer,
    scan: Scan,
    /// classify, emit, finish.
    compute: [wgpu::BindGroup; 3],
    /// Over the vertices: thickness, shade (with the thickness target), behind; re-made
    /// with the targets.
    draws: Option<(wgpu::TextureView, [wgpu::BindGroup; 3])>,
}

pub struct MarchingCubes {
    pipelines: Arc<Pipelines>,
    surface: VolumeSurface,
    table: crate::gpu::Buffer,
    mesh: Option<Mesh>,
    thickness: Option<(crate::gpu::Texture, wgpu::TextureView)>,
}

impl MarchingCubes {
    pub fn new(ctx: &GpuContext, format: wgpu::TextureFormat) -> Self {
        let words = table::CaseTable::new().words();
        Self {
            pipelines: ctx.shared(format, |d| Pipelines::new(d, format)),
            surface: VolumeSurface::new(ctx),
            table: crate::gpu::Buffer::init(
                &ctx.device,
                &wgpu::util::BufferInitDescriptor {
                    label: Some("marching cubes table"),
                    contents: bytemuck::cast_slice(&words),
                    usage: wgpu::BufferUsages::STORAGE,
                },
            ),
            mesh: None,
            thickness: None,
        }
    }

    /// Triangles the vertex buffer holds on `ctx`'s device.
    pub fn capacity(ctx: &GpuContext) -> u32 {
        let binding = ctx.device.limits().max_storage_buffer_binding_size;
        (MESH_BYTES.min(binding) / (3 * VERTEX_BYTES)) as u32
    }

    /// Re-makes the mesh's buffers when the volume was re-made.
    fn fit_mesh(&mut self, ctx: &GpuContext) {
        let volume = self.surface.volume().expect("prepared before the mesh");
        if self.mesh.as_ref().is_some_and(|m| m.volume == volume.view) {
            return;
        }
        self.mesh = None;
        let device = &ctx.device;
        let cells = volume.grid.cell_count();
        let max_triangles = Self::capacity(ctx);
        let offsets = storage(device, "mc offsets", u64::from(cells + 1) * 4);
        let vertices = storage(
            device,
            "mc vertices",
            u64::from(max_triangles) * 3 * VERTEX_BYTES,
        );
        let draw_args = crate::gpu::Buffer::new(
            device,
            &wgpu::BufferDescriptor {
                label: Some("mc draw arguments"),
                size: 32,
                usage: wgpu::BufferUsages::STORAGE
                    | wgpu::BufferUsages::INDIRECT
                    | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            },
        );
        let p = &self.pipelines;
        // Each entry point's bindings, by name, from the resources the three share.
        let group = |e: &ComputeEntry, pl: &wgpu::ComputePipeline| {
            let resource = |name: &str| match name {
                "vol" => volume.uniforms.as_entire_binding(),
                "volume" => R::TextureView(&volume.view),
                "table" => self.table.as_entire_binding(),
                "offsets" => offsets.as_entire_binding(),
                "vertices" => vertices.as_entire_binding(),
                "draw_args" => draw_args.as_entire_binding(),
                other => unreachable!("the mesh passes bind no `{other}`"),
            };
            e.bind_resources(
                device,
                pl,
                e.all().map(|(_, n)| (*n, resource(n))).collect(),
            )
        };
        let compute = [
            group(&shaders::MC_CLASSIFY, &p.classify),
            group(&shaders::MC_EMIT, &p.emit),
            group(&shaders::MC_FINISH, &p.finish),
        ];
        let scan = Scan::new(device, &p.scan, &offsets, cells + 1);
        self.mesh = Some(Mesh {
            volume: volume.view.clone(),
            cells,
            _offsets: offsets,
            vertices,
            draw_args,
            scan,
            compute,
            draws: None,
        });
    }
}

impl RenderMethod for MarchingCubes {
    fn resize(&mut self, ctx: &GpuContext, size: (u32, u32), _: &Style) {
        let fits = self
            .thickness
            .as_ref()
            .is_some_and(|(t, _)| (t.width(), t.height()) == (size.0.max(1), size.1.max(1)));
        if !fits {
            self.thickness = None;
            let usage =
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING;
            self.thickness = Some(crate::gpu::texture(
                &ctx.device,
                "mc thickness",
                size,
                THICKNESS_FORMAT,
                usage,
            ));
            if let Some(m) = self.mesh.as_mut() {
                m.draws = None;
            }
        }
    }

    fn encode(&mut self, f: &mut MethodFrame<'_>) {
        let capacity = Self::capacity(f.ctx);
        self.surface.prepare(f, 0, capacity);
        let ctx = f.ctx;
        self.fit_mesh(ctx);
        let (Some(mesh), Some((_, thickness))) = (self.mesh.as_mut(), self.thickness.as_ref())
        else {
            return;
        };
        let p = &self.pipelines;
        let s = &self.surface;
        let scene = f.scene;
        if mesh
            .draws
            .as_ref()
            .is_none_or(|(colour, _)| *colour != scene.colour_view)
        {
            let vertices = mesh.vertices.as_entire_binding();
            let (view, fluid) = (s.view.as_entire_binding(), s.fluid.as_entire_binding());
            let device = &ctx.device;
            let groups = [
                p.thickness.bind(
                    device,
                    vec![("view", view.clone()), ("vertices", vertices.clone())],
                ),
                p.shade.bind(
                    device,
                    vec![
                        ("view", view.clone()),
                        ("fluid", fluid.clone()),
                        ("scene_colour", R::TextureView(&scene.colour_view)),
                        ("linear_clamp", R::Sampler(&s.sampler)),
                        ("vertices", vertices),
                        ("thickness", R::TextureView(thickness)),
                    ],
                ),
                p.behind.bind(
                    device,
                    vec![
                        ("view", view),
                        ("fluid", fluid),
                        ("scene_colour", R::TextureView(&scene.colour_view)),
                    ],
                ),
            ];
            mesh.draws = Some((scene.colour_view.clone(), groups));
        }
        let cells = mesh.cells;
        {
            let mut pass = f.encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("mesh"),
                timestamp_writes: f.stamps.compute(1),
            });
            let run = |pass: &mut wgpu::ComputePass<'_>, pl, group, n: u32| {
                pass.set_pipeline(pl);
                pass.set_bind_group(0, group, &[]);
                pass.dispatch_workgroups(n, 1, 1);
            };
            let [classify, emit, finish] = &mesh.compute;
            run(
                &mut pass,
                &p.classify,
                classify,
                (cells + 1).div_ceil(WORKGROUP_SIZE),
            );
            mesh.scan.encode(&p.scan, &mut pass);
            run(
                &mut pass,
                &p.emit,
                emit,
                cells.div_ceil(WORKGROUP_SIZE).max(1),
            );
            run(&mut pass, &p.finish, finish, 1);
        }
        let draws = &mesh.draws.as_ref().expect("made above").1;
        {
            let mut pass = begin(
                f.encoder,
                "mc thickness",
                thickness,
                wgpu::Color::TRANSPARENT,
                None,
                f.stamps.writes(2, true, true),
            );
            pass.set_pipeline(&p.thickness.pipeline);
            pass.set_bind_group(0, &draws[0], &[]);
            pass.draw_indirect(&mesh.draw_args, 0);
        }
        let mut pass = begin(
            f.encoder,
            "mc shade",
            f.target,
            wgpu::Color::BLACK,
            Some(DepthOps::Load(&scene.depth_view)),
            f.stamps.writes(3, true, true),
        );
        draw(&mut pass, &p.behind, &draws[2], 3, 1);
        pass.set_pipeline(&p.shade.pipeline);
        pass.set_bind_group(0, &draws[1], &[]);
        pass.draw_indirect(&mesh.draw_args, 0);
    }

    /// The vertices, and the draw arguments: vertex count, instance count, first vertex,
    /// first instance, then the triangles the field asked for.
    fn buffers(&self) -> Vec<(&'static str, &wgpu::Buffer)> {
        self.mesh.as_ref().map_or_else(Vec::new, |m| {
            vec![
                ("vertices", &*m.vertices),
                ("draw arguments", &*m.draw_args),
            ]
        })
    }

    fn volume_samples(&self) -> Option<[u32; 3]> {
        self.surface.volume().map(|v| v.grid.dims.to_array())
    }

    fn intermediates(&self) -> Vec<(&'static str, &wgpu::Texture)> {
        let mut out = Vec::new();
        if let Some(v) = self.surface.volume() {
            out.push(("volume", &*v.texture));
        }
        if let Some((t, _)) = &self.thickness {
            out.push(("thickness", &**t));
        }
        out
    }
}
