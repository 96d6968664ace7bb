//! Shared by the test modules: the device, which must exist (lavapipe on CI), and
//! simulations of a state on either backend.

pub mod chart;
pub mod offscreen;
pub mod still;

use tidepool::gpu::GpuContext;
use tidepool::sim::{InitialState, Params, ParticleState, Setup, Simulation};

/// A test for each solver: `$pbf` and `$wcsph` call `$check` with theirs (and any `$arg`
/// after it), so each solver passes or fails on its own.
macro_rules! per_solver {
    ($check:ident $(, $arg:expr)* => $pbf:ident, $wcsph:ident) => {
        #[test]
        fn $pbf() {
            $check(tidepool::sim::Solver::Pbf $(, $arg)*);
        }

        #[test]
        fn $wcsph() {
            $check(tidepool::sim::Solver::Wcsph $(, $arg)*);
        }
    };
}
pub(crate) use per_solver;

/// The machine's wgpu adapter. There is no silent skip: a missing adapter fails the test,
/// with the fix in the message (the README's test command installs lavapipe).
pub fn gpu() -> GpuContext {
    GpuContext::native().unwrap_or_else(|e| {
        panic!(
            "GPU tests need a wgpu adapter: {e}. Install Mesa's lavapipe \
             (apt-get install mesa-vulkan-drivers) or run the README's test command, which does."
        )
    })
}

/// `state` and `params` on the GPU solver.
pub fn on_gpu(ctx: &GpuContext, state: &InitialState, params: &Params) -> Simulation {
    Simulation::gpu(ctx, &Setup::new(state.clone(), params.clone())).unwrap()
}

/// `state` and `params` on the CPU twin.
pub fn on_cpu(state: &InitialState, params: &Params) -> Simulation {
    Simulation::cpu(&Setup::new(state.clone(), params.clone())).unwrap()
}

/// The preset `name` refilled with about `particles` particles, as it starts.
pub fn sized_preset(name: &str, particles: u32) -> (InitialState, Params) {
    let mut scene = tidepool::scene::preset(name).unwrap();
    scene.particles = Some(particles);
    scene.build().unwrap()
}

/// `n` nozzles 5 m wide at `position` in `scene`, made 1 mm fine: a layer of about 78
/// million points each, as wide and fine as a scene may ask for.
pub fn wide_fine_nozzles(scene: &mut tidepool::scene::Scene, position: [f32; 3], n: usize) {
    scene.spacing = 0.001;
    scene.params.smoothing_radius = 0.002;
    scene.emitters = vec![
        tidepool::sim::emitter::Emitter {
            position,
            direction: [0.0, -1.0, 0.0],
            rate: 1e6,
            speed: 50.0,
            radius: 5.0,
        };
        n
    ];
}

pub fn read(sim: &Simulation) -> ParticleState {
    pollster::block_on(sim.read_state()).unwrap()
}

/// Runs `substeps` substeps of `dt` on both simulations, then compares them particle by
/// particle: the largest position difference in smoothing radii, and the largest velocity
/// difference relative to the CPU twin's speed (at least 1 cm/s).
pub fn twins_apart(
    gpu: &mut Simulation,
    cpu: &mut Simulation,
    substeps: u32,
    dt: f32,
) -> (f32, f32) {
    for _ in 0..substeps {
        gpu.substep(dt);
        cpu.substep(dt);
    }
    let h = cpu.params().smoothing_radius;
    let (g, c) = (read(gpu).by_id(), read(cpu).by_id());
    assert_eq!(g.len(), c.len());
    let (mut dx, mut dv) = (0.0f32, 0.0f32);
    for (a, b) in g.iter().zip(&c) {
        assert_eq!(a.id, b.id);
        dx = dx.max((a.position - b.position).length() / h);
        dv = dv.max((a.velocity - b.velocity).length() / b.velocity.length().max(0.01));
    }
    (dx, dv)
}

/// The points of a cubic lattice of `spacing` around `centre` that lie within `radius` of it:
/// a ball of water as the solver lays one out.
pub fn lattice_ball(centre: glam::Vec3, radius: f32, spacing: f32) -> Vec<glam::Vec3> {
    let n = (radius / spacing).ceil() as i32;
    let mut out = Vec::new();
    for z in -n..=n {
        for y in -n..=n {
            for x in -n..=n {
                let p = centre + glam::Vec3::new(x as f32, y as f32, z as f32) * spacing;
                if (p - centre).length() <= radius {
                    out.push(p);
                }
            }
        }
    }
    out
}

/// `points` as the renderer reads particle positions: the particle's id in w.
pub fn with_ids(points: &[glam::Vec3]) -> Vec<glam::Vec4> {
    points
        .iter()
        .enumerate()
        .map(|(i, p)| p.extend(i as f32))
        .collect()
}

/// A storage buffer holding `data`, as the renderer reads particles.
pub fn storage(ctx: &GpuContext, data: &[glam::Vec4]) -> wgpu::Buffer {
    use wgpu::util::DeviceExt;
    ctx.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("test particles"),
            contents: bytemuck::cast_slice(data),
            usage: wgpu::BufferUsages::STORAGE,
        })
}

/// A frame of fixed particles at `positions` (`count` of them, on a lattice of `spacing`) in
/// `container`, with nothing else in the tank.
pub fn lattice_frame<'a>(
    camera: &'a tidepool::render::camera::OrbitCamera,
    container: tidepool::sim::Aabb,
    positions: &'a wgpu::Buffer,
    count: usize,
    spacing: f32,
) -> tidepool::render::Frame<'a> {
    tidepool::render::Frame {
        camera,
        container,
        particles: tidepool::sim::ParticleBuffers::one(positions, positions),
        count: count as u32,
        particle_radius: 0.5 * spacing,
        field: tidepool::render::volume::FieldSource {
            h: 2.0 * spacing,
            particle_volume: spacing * spacing * spacing,
        },
        obstacles: &[],
        time: 0.0,
    }
}

/// Neighbour lists as `shaders/sim/list.wgsl` writes them, by brute force: entry 0 (at i)
/// the count, itself included; entry k (at k·stride + i, stride the particle count) the
/// k-th particle within `h`; a crowded particle's count is MAX_NEIGHBOURS + 1 and its entries
/// are not written.
pub fn neighbour_lists(points: &[glam::Vec4], h: f32) -> Vec<u32> {
    use tidepool::sim::constants::MAX_NEIGHBOURS;
    let stride = points.len();
    let mut list = vec![0u32; stride * (MAX_NEIGHBOURS as usize + 1)];
    for (i, p) in points.iter().enumerate() {
        let mut count = 0usize;
        for (j, q) in points.iter().enumerate() {
            if (q.truncate() - p.truncate()).length_squared() < h * h {
                count += 1;
                if count <= MAX_NEIGHBOURS as usize {
                    list[count * stride + i] = j as u32;
                }
            }
        }
        list[i] = count.min(MAX_NEIGHBOURS as usize + 1) as u32;
    }
    list
}

/// The solver's neighbour structure on the GPU for `count` particles with lists `list`:
/// the uniforms a pass over it reads (`particle_count`, `list_stride`, `h`, the grid), the
/// lists, and a grid of one cell holding every particle, which a walk over it visits whole.
pub struct Listed {
    pub params: wgpu::Buffer,
    pub list: wgpu::Buffer,
    pub offsets: wgpu::Buffer,
}

impl Listed {
    pub fn neighbours(&self) -> tidepool::sim::NeighbourLists<'_> {
        tidepool::sim::NeighbourLists {
            params: &self.params,
            list: &self.list,
            offsets: &self.offsets,
        }
    }
}

/// The one-cell grid of [`Listed`], as the CPU twins walk it.
pub fn one_cell() -> tidepool::sim::grid::Grid {
    tidepool::sim::grid::Grid {
        origin: glam::Vec3::ZERO,
        inv_cell: 0.0,
        dims: glam::UVec3::ONE,
    }
}

pub fn listed_buffers(ctx: &GpuContext, list: &[u32], count: usize, h: f32) -> Listed {
    listed_with(
        ctx,
        list,
        count,
        tidepool::sim::layout::SimParams {
            h,
            inv_h: 1.0 / h,
            h2: h * h,
            ..Default::default()
        },
    )
}

/// [`listed_buffers`] with the rest of the uniforms from `uniforms`.
pub fn listed_with(
    ctx: &GpuContext,
    list: &[u32],
    count: usize,
    uniforms: tidepool::sim::layout::SimParams,
) -> Listed {
    use wgpu::util::DeviceExt;
    let uniforms = tidepool::sim::layout::SimParams {
        particle_count: count as u32,
        list_stride: count as u32,
        grid_origin: [0.0; 4],
        grid_dims: [1, 1, 1, 0],
        ..uniforms
    };
    let buffer = |label, contents: &[u8], usage| {
        ctx.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
    };
    Listed {
        params: buffer(
            "sim params",
            bytemuck::bytes_of(&uniforms),
            wgpu::BufferUsages::UNIFORM,
        ),
        list: buffer(
            "neighbour list",
            bytemuck::cast_slice(list),
            wgpu::BufferUsages::STORAGE,
        ),
        offsets: buffer(
            "one cell",
            bytemuck::cast_slice(&[0u32, count as u32]),
            wgpu::BufferUsages::STORAGE,
        ),
    }
}
