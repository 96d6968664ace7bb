//! Whitewater (Ihmsen et al. 2012, *Unified spray, foam and bubbles for particle-based
//! fluids*): diffuse particles shed where the water traps air, where a crest breaks and where
//! it moves fast, carried by the water without pushing back, and drawn as soft sprites over
//! the shaded surface. The compute passes are `shaders/render/fluid/whitewater.wgsl`, over
//! the solver's own neighbour lists and grid; [`surface_normals`], [`spawn`] and [`advect`]
//! are their CPU twins.
//!
//! The particles live in a ring of [`Style`](crate::render::Style)'s budget of slots: a
//! frame that sheds more than are free overwrites the oldest, so neither memory nor drawing
//! grows with the splash.

use crate::gpu::layout::gpu_struct;
use crate::gpu::{dispatch, groups, grown, storage, uniform, GpuContext};
use crate::render::pipeline::{Cached, Draw, DrawPipeline};
use crate::render::shaders::{WHITEWATER_ADVECT, WHITEWATER_SPAWN, WHITEWATER_SURFACE};
use crate::sim::constants::{MAX_NEIGHBOURS, WORKGROUP_SIZE};
use crate::sim::grid::Grid;
use crate::sim::NeighbourLists;
use glam::{Vec3, Vec4};
use std::sync::Arc;

/// Of a surface particle, the weighted mean offset from its neighbours, over h, at least.
pub const SURFACE: f32 = 0.15;
/// Least cosine between a particle's motion and its surface normal for a crest to break.
pub const FACING: f32 = 0.6;
/// Most diffuse particles one fluid particle sheds in a frame.
pub const MAX_SPAWN: u32 = 8;
/// Sideways speed of a new diffuse particle, as a share of its parent's speed.
pub const SPREAD: f32 = 0.15;
/// A diffuse particle with fewer fluid neighbours than this is spray...
pub const SPRAY_BELOW: u32 = 6;
/// ... with more than this a bubble, and foam between.
pub const BUBBLE_ABOVE: u32 = 20;
/// Longest simulated time one frame advances the whitewater by, s: a frame after a stall
/// does not fling it across the tank.
pub const LONGEST_FRAME: f32 = 0.05;

gpu_struct! {
    /// One diffuse particle.
    pub struct Diffuse {
        /// xyz: position, m; w: seconds left to live (≤ 0: a free slot).
        pub pos: [f32; 4],
        /// xyz: velocity, m/s; w: kind, 0 spray, 1 foam, 2 bubble.
        pub vel: [f32; 4],
    }
}

gpu_struct! {
    pub struct WhitewaterParams {
        /// Fluid particles the solver listed.
        pub count: u32,
        /// Slots in the ring: the budget.
        pub capacity: u32,
        /// Changes every stepped frame, so each frame draws fresh random numbers.
        pub seed: u32,
        pub _pad0: u32,
        /// Simulated seconds since the previous frame.
        pub dt: f32,
        /// Diffuse particles a fluid particle sheds per second at full potential.
        pub trapped_air_rate: f32,
        pub wave_crest_rate: f32,
        /// Mean seconds a diffuse particle lives.
        pub lifetime: f32,
        /// Where each potential starts and saturates (Ihmsen's τ_min, τ_max).
        pub trapped_air_min: f32,
        pub trapped_air_max: f32,
        pub wave_crest_min: f32,
        pub wave_crest_max: f32,
        /// Kinetic energy per kilogram, J/kg.
        pub energy_min: f32,
        pub energy_max: f32,
        /// Bubbles: upward push as a multiple of gravity, and the share of the gap to the
        /// water's velocity closed per frame.
        pub buoyancy: f32,
        pub drag: f32,
    }
}

impl WhitewaterParams {
    /// The tuning, for `count` fluid particles and a ring of `capacity`, one frame of `dt`.
    /// Thresholds are for tanks of tens of centimetres: water falling a few centimetres
    /// starts to shed, a dam break's front sheds at full rate.
    pub fn new(count: u32, capacity: u32, seed: u32, dt: f32) -> Self {
        Self {
            count,
            capacity: capacity.max(1),
            seed,
            _pad0: 0,
            dt,
            trapped_air_rate: 400.0,
            wave_crest_rate: 400.0,
            lifetime: 1.5,
            trapped_air_min: 5.0,
            trapped_air_max: 20.0,
            wave_crest_min: 0.5,
            wave_crest_max: 2.0,
            energy_min: 0.5,
            energy_max: 3.0,
            buoyancy: 1.6,
            drag: 0.5,
        }
    }
}

/// Bytes of one diffuse particle.
pub const DIFFUSE_BYTES: u64 = std::mem::size_of::<Diffuse>() as u64;

impl Diffuse {
    pub fn alive(&self) -> bool {
        self.pos[3] > 0.0
    }

    pub fn position(&self) -> Vec3 {
        Vec3::from_slice(&self.pos[..3])
    }

    pub fn velocity(&self) -> Vec3 {
        Vec3::from_slice(&self.vel[..3])
    }

    /// 0 spray, 1 foam, 2 bubble.
    pub fn kind(&self) -> u32 {
        self.vel[3] as u32
    }
}

/// The shader's `pcg`.
fn pcg(v: u32) -> u32 {
    let s = v.wrapping_mul(747796405).wrapping_add(2891336453);
    let w = ((s >> ((s >> 28) + 4)) ^ s).wrapping_mul(277803737);
    (w >> 22) ^ w
}

/// The shader's `random`.
fn random(seed: u32, i: u32, k: u32, c: u32) -> f32 {
    (pcg(seed ^ pcg(i ^ pcg(k.wrapping_mul(8).wrapping_add(c)))) >> 8) as f32 / 16777216.0
}

/// The shader's `ramp` (Ihmsen's Φ).
fn ramp(x: f32, lo: f32, hi: f32) -> f32 {
    (x.min(hi) - x.min(lo)) / (hi - lo)
}

fn falloff(d: Vec3, inv_h: f32) -> f32 {
    (1.0 - d.length() * inv_h).max(0.0)
}

/// The fluid as the whitewater passes read it: the solver's positions (its order),
/// velocities and neighbour lists (`stride` entries per row, the first `listed` particles
/// listed), with its support radius.
pub struct FluidParticles<'a> {
    pub positions: &'a [Vec4],
    pub velocities: &'a [Vec4],
    pub list: &'a [u32],
    pub stride: usize,
    pub listed: usize,
    pub h: f32,
}

impl FluidParticles<'_> {
    fn neighbours(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        let n = self.list[i].min(MAX_NEIGHBOURS) as usize;
        (1..=n).map(move |k| self.list[k * self.stride + i] as usize)
    }

    fn at(&self, i: usize) -> Vec3 {
        self.positions[i].truncate()
    }
}

/// The `surface_normals` pass: each listed particle's outward normal (w = 1), or zeros
/// inside the water.
pub fn surface_normals(fluid: &FluidParticles<'_>) -> Vec<Vec4> {
    let inv_h = 1.0 / fluid.h;
    (0..fluid.listed)
        .map(|i| {
            let xi = fluid.at(i);
            let (away, total) = fluid.neighbours(i).fold((Vec3::ZERO, 0.0), |(a, t), j| {
                let d = xi - fluid.at(j);
                let w = falloff(d, inv_h);
                (a + w * d, t + w)
            });
            let m = away.length();
            if total > 0.0 && m > SURFACE * total * fluid.h {
                (away / m).extend(1.0)
            } else {
                Vec4::ZERO
            }
        })
        .collect()
}

/// What makes particle `i` shed: its trapped-air and wave-crest potentials and its kinetic
/// energy per kilogram, unclamped; `None` for a broken particle.
pub fn potentials(
    fluid: &FluidParticles<'_>,
    surface: &[Vec4],
    i: usize,
) -> Option<(f32, f32, f32)> {
    let inv_h = 1.0 / fluid.h;
    let xi = fluid.at(i);
    let vi = fluid.velocities[i].truncate();
    if !xi.is_finite() || !vi.is_finite() {
        return None;
    }
    let ni = surface[i];
    let (mut trapped, mut crest) = (0.0, 0.0);
    for j in fluid.neighbours(i) {
        let d = xi - fluid.at(j);
        let w = falloff(d, inv_h);
        let r = d.length();
        let vij = vi - fluid.velocities[j].truncate();
        let s = vij.length();
        if r > 0.0 && s > 0.0 {
            trapped += s * (1.0 - (vij / s).dot(d / r)) * w;
        }
        let nj = surface[j];
        if ni.w > 0.0 && nj.w > 0.0 && d.dot(ni.truncate()) > 0.0 {
            crest += (1.0 - ni.truncate().dot(nj.truncate())) * w;
        }
    }
    if (vi / vi.length()).dot(ni.truncate()) < FACING {
        crest = 0.0;
    }
    Some((trapped, crest, 0.5 * vi.dot(vi)))
}

/// The `spawn` pass: the diffuse particles the listed particles shed this frame, particle by
/// particle (the GPU writes the same ones, in whatever order its threads reserve slots).
pub fn spawn(p: &WhitewaterParams, fluid: &FluidParticles<'_>, surface: &[Vec4]) -> Vec<Diffuse> {
    let mut out = Vec::new();
    for i in 0..fluid.listed.min(p.count as usize) {
        let Some((trapped, crest, energy)) = potentials(fluid, surface, i) else {
            continue;
        };
        let energy = ramp(energy, p.energy_min, p.energy_max);
        if energy <= 0.0 {
            continue;
        }
        let rate = p.trapped_air_rate * ramp(trapped, p.trapped_air_min, p.trapped_air_max)
            + p.wave_crest_rate * ramp(crest, p.wave_crest_min, p.wave_crest_max);
        let (xi, vi) = (fluid.at(i), fluid.velocities[i].truncate());
        let i = i as u32;
        let count = ((energy * rate * p.dt + random(p.seed, i, 0, 0)) as u32).min(MAX_SPAWN);
        let speed = vi.length();
        let dir = vi / speed;
        let side = if dir.y.abs() > 0.9 { Vec3::X } else { Vec3::Y };
        let e1 = dir.cross(side).normalize();
        let e2 = dir.cross(e1);
        for k in 0..count {
            let a = std::f32::consts::TAU * random(p.seed, i, k, 1);
            let across = a.cos() * e1 + a.sin() * e2;
            let r = 0.5 * fluid.h * random(p.seed, i, k, 2).sqrt();
            let x = xi + r * across + random(p.seed, i, k, 3) * p.dt * vi;
            let life = p.lifetime * (0.5 + random(p.seed, i, k, 4));
            let v = vi + SPREAD * speed * across;
            out.push(Diffuse {
                pos: x.extend(life).to_array(),
                vel: v.extend(0.0).to_array(),
            });
        }
    }
    out
}

/// The solver's grid as the `advect` pass walks it: the sorted slots of key k are
/// `offsets[k]..offsets[k + 1]` of `fluid`'s positions.
pub struct FluidGrid<'a> {
    pub grid: Grid,
    pub offsets: &'a [u32],
    pub gravity: Vec3,
    pub box_min: Vec3,
    pub box_max: Vec3,
}

/// The `advect` pass for one slot.
pub fn advect(
    p: &WhitewaterParams,
    fluid: &FluidParticles<'_>,
    g: &FluidGrid<'_>,
    d: Diffuse,
) -> Diffuse {
    if !d.alive() {
        return d;
    }
    let inv_h = 1.0 / fluid.h;
    let x = d.position();
    let (mut around, mut total, mut flow) = (0u32, 0.0, Vec3::ZERO);
    for (first, last) in g.grid.rows(g.grid.cell_of(x)) {
        for j in g.offsets[first as usize]..g.offsets[last as usize + 1] {
            let dj = x - fluid.at(j as usize);
            if dj.length_squared() < fluid.h * fluid.h {
                let w = falloff(dj, inv_h);
                around += 1;
                total += w;
                flow += w * fluid.velocities[j as usize].truncate();
            }
        }
    }
    let mut v = d.velocity();
    let kind = if around < SPRAY_BELOW {
        v += p.dt * g.gravity;
        0.0
    } else if around > BUBBLE_ABOVE {
        v += -p.buoyancy * p.dt * g.gravity + p.drag * (flow / total - v);
        2.0
    } else {
        v = flow / total;
        1.0
    };
    let moved = x + p.dt * v;
    let held = moved.clamp(g.box_min, g.box_max);
    let v = Vec3::select(held.cmpne(moved), Vec3::ZERO, v);
    let life = if moved.is_finite() && v.is_finite() {
        d.pos[3] - p.dt
    } else {
        0.0
    };
    Diffuse {
        pos: held.extend(life).to_array(),
        vel: v.extend(kind).to_array(),
    }
}

/// The solver's buffers a stepped frame reads.
pub struct FluidBuffers<'a> {
    pub neighbours: NeighbourLists<'a>,
    /// The solver's two sets, which swap every substep, and which holds the current state.
    pub positions: [&'a wgpu::Buffer; 2],
    pub velocities: [&'a wgpu::Buffer; 2],
    pub current: usize,
    pub count: u32,
}

struct Pipelines {
    surface: wgpu::ComputePipeline,
    spawn: wgpu::ComputePipeline,
    advect: wgpu::ComputePipeline,
}

/// What one step binds, by identity; the group is re-made when any is replaced.
type StepKey = [wgpu::Buffer; 6];

/// The diffuse particles and the passes that move and draw them.
pub struct Whitewater {
    pipelines: Arc<Pipelines>,
    sprites: Arc<DrawPipeline>,
    params: crate::gpu::Buffer,
    head: crate::gpu::Buffer,
    diffuse: crate::gpu::Buffer,
    capacity: u32,
    surface: Option<crate::gpu::Buffer>,
    /// Per current set of the solver's.
    step_groups: [Cached<StepKey, [wgpu::BindGroup; 3]>; 2],
    draw_group: Cached<(wgpu::Buffer, wgpu::TextureView, wgpu::TextureView), wgpu::BindGroup>,
    /// The simulated time of the last frame, and the solver's first positions buffer then: a
    /// restart (time going back) or new buffers (a new scene) clear the ring. Which of the
    /// two sets is current changes with every substep, so it says nothing.
    last: Option<(f64, wgpu::Buffer)>,
    seed: u32,
}

impl Whitewater {
    /// Slots for `capacity` diffuse particles (at least one), drawn into `format` targets.
    pub fn new(ctx: &GpuContext, format: wgpu::TextureFormat, capacity: u32) -> Self {
        let device = &ctx.device;
        let capacity = Self::fit(device, capacity);
        Self {
            pipelines: ctx.shared("whitewater", |device| {
                let module = crate::render::shaders::WHITEWATER.create(device);
                Pipelines {
                    surface: WHITEWATER_SURFACE.pipeline_of(device, &module),
                    spawn: WHITEWATER_SPAWN.pipeline_of(device, &module),
                    advect: WHITEWATER_ADVECT.pipeline_of(device, &module),
                }
            }),
            sprites: ctx.shared(("whitewater sprites", format), |device| {
                Draw {
                    blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                    ..Draw::new(crate::render::shaders::WHITEWATER_SPRITE, format)
                }
                .pipeline(device)
            }),
            params: uniform(device, "whitewater", &WhitewaterParams::default()),
            head: storage(device, "whitewater head", 16),
            diffuse: storage(
                device,
                "diffuse particles",
                u64::from(capacity) * DIFFUSE_BYTES,
            ),
            capacity,
            surface: None,
            step_groups: Default::default(),
            draw_group: Cached::default(),
            last: None,
            seed: 0,
        }
    }

    /// The most slots one binding on `device` holds, at most `capacity`, at least one.
    fn fit(device: &wgpu::Device, capacity: u32) -> u32 {
        let most = device.limits().max_storage_buffer_binding_size / DIFFUSE_BYTES;
        u64::from(capacity.max(1)).min(most) as u32
    }

    /// The ring, for tests.
    pub fn diffuse(&self) -> &wgpu::Buffer {
        &self.diffuse
    }

    /// The fluid's surface normals of the last stepped frame, for tests.
    pub fn surface(&self) -> Option<&wgpu::Buffer> {
        self.surface.as_deref()
    }

    /// Records one frame's passes into a compute pass with `timestamp_writes`: the fluid at
    /// simulated time `time`. Nothing moves while the time stands still (paused).
    pub fn step(
        &mut self,
        ctx: &GpuContext,
        (encoder, timestamp_writes): (
            &mut wgpu::CommandEncoder,
            Option<wgpu::ComputePassTimestampWrites<'_>>,
        ),
        fluid: &FluidBuffers<'_>,
        time: f64,
    ) {
        let device = &ctx.device;
        let elapsed = match &self.last {
            Some((t, buffer)) if buffer == fluid.positions[0] && time >= *t => (time - t) as f32,
            _ => {
                encoder.clear_buffer(&self.diffuse, 0, None);
                0.0
            }
        };
        self.last = Some((time, fluid.positions[0].clone()));
        let bytes = u64::from(fluid.count.max(1)) * 16;
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("whitewater"),
            timestamp_writes,
        });
        // More particles than one binding holds: no whitewater rather than a fault.
        let Some(surface) = grown(&mut self.surface, device, "fluid surface", bytes) else {
            return;
        };
        if elapsed <= 0.0 || fluid.count == 0 {
            return;
        }
        self.seed = self.seed.wrapping_add(1);
        let params = WhitewaterParams::new(
            fluid.count,
            self.capacity,
            self.seed,
            elapsed.min(LONGEST_FRAME),
        );
        ctx.queue
            .write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
        let n = fluid.neighbours;
        let key = [
            n.params.clone(),
            n.offsets.clone(),
            fluid.positions[fluid.current].clone(),
            fluid.velocities[fluid.current].clone(),
            n.list.clone(),
            (**surface).clone(),
        ];
        let (p, diffuse, head, uniforms) =
            (&self.pipelines, &self.diffuse, &self.head, &self.params);
        // Each entry point's implied layout holds only the bindings it uses.
        let group = self.step_groups[fluid.current].get(&key, || {
            let (pos, vel) = (
                fluid.positions[fluid.current],
                fluid.velocities[fluid.current],
            );
            [
                WHITEWATER_SURFACE.bind(
                    device,
                    &p.surface,
                    &[
                        ("params", n.params),
                        ("pred", pos),
                        ("list", n.list),
                        ("surface", surface),
                        ("ww", uniforms),
                    ],
                ),
                WHITEWATER_SPAWN.bind(
                    device,
                    &p.spawn,
                    &[
                        ("params", n.params),
                        ("pred", pos),
                        ("vel", vel),
                        ("list", n.list),
                        ("surface", surface),
                        ("diffuse", diffuse),
                        ("head", head),
                        ("ww", uniforms),
                    ],
                ),
                WHITEWATER_ADVECT.bind(
                    device,
                    &p.advect,
                    &[
                        ("params", n.params),
                        ("offsets", n.offsets),
                        ("pred", pos),
                        ("vel", vel),
                        ("diffuse", diffuse),
                        ("ww", uniforms),
                    ],
                ),
            ]
        });
        let fluid_groups = groups(fluid.count, WORKGROUP_SIZE);
        dispatch(&mut pass, &p.surface, &group[0], fluid_groups);
        dispatch(&mut pass, &p.spawn, &group[1], fluid_groups);
        dispatch(
            &mut pass,
            &p.advect,
            &group[2],
            groups(self.capacity, WORKGROUP_SIZE),
        );
    }

    /// Draws the live diffuse particles over `target`, hidden where `scene_depth` is nearer
    /// and dimmed under the water's `surface_distance`; the render pass ends the timed pass
    /// through `timestamps`.
    pub fn draw(
        &mut self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        (target, timestamps): (
            &wgpu::TextureView,
            Option<wgpu::RenderPassTimestampWrites<'_>>,
        ),
        view: &wgpu::Buffer,
        (surface_distance, scene_depth): (&wgpu::TextureView, &wgpu::TextureView),
    ) {
        let (sprites, diffuse) = (&self.sprites, &self.diffuse);
        let group = self.draw_group.get(
            &(
                (**diffuse).clone(),
                surface_distance.clone(),
                scene_depth.clone(),
            ),
            || {
                use wgpu::BindingResource as R;
                sprites.bind(
                    device,
                    vec![
                        ("view", view.as_entire_binding()),
                        ("diffuse", diffuse.as_entire_binding()),
                        ("surface_distance", R::TextureView(surface_distance)),
                        ("scene_depth", R::TextureView(scene_depth)),
                    ],
                )
            },
        );
        let mut pass =
            crate::render::pipeline::begin_over(encoder, "whitewater", target, timestamps);
        crate::render::pipeline::draw(&mut pass, sprites, group, 6, self.capacity);
    }
}
