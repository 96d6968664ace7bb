//! Whitewater: the compute passes held against their CPU twins pass by pass (each twin fed
//! what the GPU's previous pass wrote), how each kind of diffuse particle moves, and the seam
//! with the real solver and renderer: still water sheds nothing, a dam break's splash does.

use crate::common;
use crate::common::offscreen;

use glam::{Vec3, Vec4};
use tidepool::gpu::GpuContext;
use tidepool::render::camera::OrbitCamera;
use tidepool::render::fluid::whitewater::{
    advect, spawn, surface_normals, Diffuse, FluidBuffers, FluidGrid, FluidParticles, Whitewater,
    WhitewaterParams,
};
use tidepool::render::method::RenderMode;
use tidepool::render::{Frame, Renderer};
use tidepool::sim::layout::SimParams;

const SPACING: f32 = 0.015;
const H: f32 = 2.0 * SPACING;
const TANK: Vec3 = Vec3::new(0.3, 0.4, 0.3);
const GRAVITY: Vec3 = Vec3::new(0.0, -9.81, 0.0);
const FRAME: f64 = 1.0 / 60.0;

/// A pool at rest, 0.3 × 0.06 × 0.3 m, and a cube of water just above it falling at 3 m/s
/// and bursting sideways at up to 2 m/s: air trapped where it meets the pool, crests at its
/// flying edges.
fn splash() -> (Vec<Vec4>, Vec<Vec4>) {
    let (mut points, mut velocities) = (Vec::new(), Vec::new());
    for z in 0..20 {
        for y in 0..4 {
            for x in 0..20 {
                points.push((Vec3::new(x as f32, y as f32, z as f32) + 0.5) * SPACING);
                velocities.push(Vec3::ZERO);
            }
        }
    }
    let centre = Vec3::new(0.15, 0.06 + 2.5 * SPACING, 0.15);
    for z in 0..6 {
        for y in 0..6 {
            for x in 0..6 {
                let offset = (Vec3::new(x as f32, y as f32, z as f32) - 2.5) * SPACING;
                points.push(centre + offset);
                let out = Vec3::new(offset.x, 0.0, offset.z) / (2.5 * SPACING);
                velocities.push(Vec3::new(0.0, -3.0, 0.0) + 2.0 * out);
            }
        }
    }
    (
        common::with_ids(&points),
        velocities.iter().map(|v| v.extend(0.0)).collect(),
    )
}

fn uniforms() -> SimParams {
    SimParams {
        gravity: GRAVITY.extend(0.0).to_array(),
        box_min: [0.0; 4],
        box_max: TANK.extend(0.0).to_array(),
        h: H,
        inv_h: 1.0 / H,
        h2: H * H,
        ..Default::default()
    }
}

fn read<T: bytemuck::Pod>(ctx: &GpuContext, buffer: &wgpu::Buffer, len: usize) -> Vec<T> {
    pollster::block_on(tidepool::gpu::read_buffer(
        &ctx.device,
        &ctx.queue,
        buffer,
        len,
    ))
    .unwrap()
}

fn alive(ring: &[Diffuse]) -> Vec<Diffuse> {
    ring.iter().copied().filter(Diffuse::alive).collect()
}

/// Every `twin` particle has its own GPU particle, the same to float precision.
fn assert_same_particles(gpu: &[Diffuse], twin: &[Diffuse]) {
    assert_eq!(gpu.len(), twin.len(), "as many particles on both sides");
    let mut free: Vec<Diffuse> = gpu.to_vec();
    for t in twin {
        let (k, d) = free
            .iter()
            .enumerate()
            .map(|(k, g)| (k, g.position().distance(t.position())))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a GPU particle is left");
        let g = free.swap_remove(k);
        assert!(
            d < 1e-5,
            "{t:?} is {d} m from the nearest GPU particle {g:?}"
        );
        assert!(g.velocity().distance(t.velocity()) < 1e-4, "{g:?} / {t:?}");
        assert!((g.pos[3] - t.pos[3]).abs() < 1e-6, "{g:?} / {t:?}");
        assert_eq!(g.kind(), t.kind(), "{g:?} / {t:?}");
    }
}

#[test]
fn the_gpu_passes_match_their_cpu_twins() {
    let ctx = common::gpu();
    let (points, velocities) = splash();
    let n = points.len();
    let list = common::neighbour_lists(&points, H);
    let listed = common::listed_with(&ctx, &list, n, uniforms());
    // Both of the solver's sets hold this state: it swaps them every substep.
    let (positions, vel) = (
        [0, 1].map(|_| common::storage(&ctx, &points)),
        [0, 1].map(|_| common::storage(&ctx, &velocities)),
    );
    let fluid = FluidParticles {
        positions: &points,
        velocities: &velocities,
        list: &list,
        stride: n,
        listed: n,
        h: H,
    };
    let offsets = [0, n as u32];
    let grid = FluidGrid {
        grid: common::one_cell(),
        offsets: &offsets,
        gravity: GRAVITY,
        box_min: Vec3::ZERO,
        box_max: TANK,
    };
    let capacity = 1 << 16;
    let format = wgpu::TextureFormat::Rgba8UnormSrgb;
    let mut ww = Whitewater::new(&ctx, format, capacity);
    let step = |ww: &mut Whitewater, time: f64, current: usize| {
        let buffers = FluidBuffers {
            neighbours: listed.neighbours(),
            positions: [&positions[0], &positions[1]],
            velocities: [&vel[0], &vel[1]],
            current,
            count: n as u32,
        };
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        ww.step(&ctx, (&mut encoder, None), &buffers, time);
        ctx.queue.submit([encoder.finish()]);
    };
    // The first frame only notes the time: nothing has moved yet.
    step(&mut ww, 0.0, 0);
    step(&mut ww, FRAME, 0);

    let surface: Vec<Vec4> = read(&ctx, ww.surface().unwrap(), n);
    let twin = surface_normals(&fluid);
    let flagged = |s: &[Vec4]| s.iter().filter(|v| v.w > 0.0).count();
    let differ = surface
        .iter()
        .zip(&twin)
        .filter(|(g, t)| g.w != t.w || g.distance(**t) > 1e-4)
        .count();
    println!(
        "surface: {} of {n} particles on the GPU, {} in the twin, {differ} differ",
        flagged(&surface),
        flagged(&twin)
    );
    assert_eq!(differ, 0);
    // The pool's top layer and the cube's faces are surface; the pool's middle is not.
    assert!(flagged(&twin) > 400 && flagged(&twin) < n - 400);

    let dt = FRAME as f32;
    let params = |seed| WhitewaterParams::new(n as u32, capacity, seed, dt);
    let shed = spawn(&params(1), &fluid, &surface);
    let only = |trapped: f32, crest: f32| {
        let p = WhitewaterParams {
            trapped_air_rate: trapped * params(1).trapped_air_rate,
            wave_crest_rate: crest * params(1).wave_crest_rate,
            ..params(1)
        };
        spawn(&p, &fluid, &surface).len()
    };
    let (trapped, crest) = (only(1.0, 0.0), only(0.0, 1.0));
    println!(
        "first frame: {} shed ({trapped} from trapped air alone, {crest} from crests alone)",
        shed.len()
    );
    assert!(trapped > 20 && crest > 5, "both potentials shed");
    // The twin's ring after a frame: `particles` advected with the frame's parameters.
    let advected = |seed, particles: &[Diffuse]| -> Vec<Diffuse> {
        let params = params(seed);
        particles
            .iter()
            .map(|d| advect(&params, &fluid, &grid, *d))
            .collect()
    };
    let alive_in = |ww: &Whitewater| alive(&read(&ctx, ww.diffuse(), capacity as usize));
    let first = alive_in(&ww);
    assert_same_particles(&first, &advected(1, &shed));

    // The next frame, after an odd number of substeps, moves those and sheds more.
    step(&mut ww, 2.0 * FRAME, 1);
    let surface: Vec<Vec4> = read(&ctx, ww.surface().unwrap(), n);
    let mut unmoved = first.clone();
    unmoved.extend(spawn(&params(2), &fluid, &surface));
    let second = alive_in(&ww);
    let kinds = |k| second.iter().filter(|d| d.kind() == k).count();
    println!(
        "second frame: {} alive: {} spray, {} foam, {} bubbles",
        second.len(),
        kinds(0),
        kinds(1),
        kinds(2)
    );
    assert_same_particles(&second, &advected(2, &unmoved));
    assert!(
        kinds(0) > 0 && kinds(1) > 0 && kinds(2) > 0,
        "every kind is made"
    );

    // Time going back (a restart) empties the ring.
    step(&mut ww, 0.0, 0);
    assert!(alive_in(&ww).is_empty());
}

/// A fluid of `points` moving at `velocity`, listed by brute force, and the one-cell grid.
struct Still {
    points: Vec<Vec4>,
    velocities: Vec<Vec4>,
    list: Vec<u32>,
    offsets: [u32; 2],
}

impl Still {
    fn new(points: &[Vec3], velocity: Vec3) -> Self {
        let points = common::with_ids(points);
        Self {
            velocities: vec![velocity.extend(0.0); points.len()],
            list: common::neighbour_lists(&points, H),
            offsets: [0, points.len() as u32],
            points,
        }
    }

    fn step(&self, d: Diffuse, frames: usize) -> Diffuse {
        let fluid = FluidParticles {
            positions: &self.points,
            velocities: &self.velocities,
            list: &self.list,
            stride: self.points.len(),
            listed: self.points.len(),
            h: H,
        };
        let grid = FluidGrid {
            grid: common::one_cell(),
            offsets: &self.offsets,
            gravity: GRAVITY,
            box_min: Vec3::ZERO,
            box_max: TANK,
        };
        let p = WhitewaterParams::new(0, 1, 0, FRAME as f32);
        (0..frames).fold(d, |d, _| advect(&p, &fluid, &grid, d))
    }
}

/// A block of water filling the tank's floor to `depth`, on a lattice.
fn layer(depth: f32) -> Vec<Vec3> {
    let side = (TANK.x / SPACING) as u32;
    let layers = (depth / SPACING) as u32;
    let mut out = Vec::new();
    for z in 0..side {
        for y in 0..layers {
            for x in 0..side {
                out.push((Vec3::new(x as f32, y as f32, z as f32) + 0.5) * SPACING);
            }
        }
    }
    out
}

fn diffuse(at: Vec3, velocity: Vec3) -> Diffuse {
    Diffuse {
        pos: at.extend(5.0).to_array(),
        vel: velocity.extend(0.0).to_array(),
    }
}

#[test]
fn spray_flies_foam_rides_bubbles_rise() {
    // Spray far from the water is a thrown stone (symplectic Euler's discrete parabola).
    let pool = Still::new(&layer(0.06), Vec3::ZERO);
    let (x0, v0) = (Vec3::new(0.05, 0.3, 0.15), Vec3::new(0.5, 1.0, 0.0));
    let frames = 12;
    let flown = pool.step(diffuse(x0, v0), frames);
    let (t, k) = (FRAME as f32, frames as f32);
    let parabola = x0 + k * t * v0 + GRAVITY * t * t * k * (k + 1.0) / 2.0;
    assert_eq!(flown.kind(), 0);
    assert!(
        flown.position().distance(parabola) < 1e-5,
        "{flown:?} / {parabola}"
    );
    assert!((flown.pos[3] - (5.0 - k * t)).abs() < 1e-5, "it ages");

    // Foam on a river goes with the river.
    let river = Still::new(&layer(0.06), Vec3::new(0.4, 0.0, 0.0));
    let at = Vec3::new(0.1, 0.06, 0.15);
    let foam = river.step(diffuse(at, Vec3::ZERO), 10);
    assert_eq!(foam.kind(), 1);
    assert!(foam.velocity().distance(Vec3::new(0.4, 0.0, 0.0)) < 1e-5);
    assert!(
        foam.position()
            .distance(at + Vec3::new(0.4 * 10.0 * t, 0.0, 0.0))
            < 1e-5
    );

    // A bubble deep in still water rises, at a speed its drag holds, and stops at the surface
    // as foam.
    let deep = Still::new(&layer(0.15), Vec3::ZERO);
    let at = Vec3::new(0.15, 0.03, 0.15);
    let rising = deep.step(diffuse(at, Vec3::ZERO), 3);
    assert_eq!(rising.kind(), 2);
    assert!(
        rising.velocity().y > 0.0 && rising.position().y > at.y,
        "{rising:?}"
    );
    let surfaced = deep.step(diffuse(at, Vec3::ZERO), 90);
    assert_eq!(surfaced.kind(), 1, "{surfaced:?}");
    assert!((surfaced.position().y - 0.15).abs() < H, "{surfaced:?}");

    // The tank holds it; a broken one dies.
    let thrown = pool.step(
        diffuse(Vec3::new(0.29, 0.3, 0.15), Vec3::new(10.0, 0.0, 0.0)),
        3,
    );
    assert!(thrown.position().x <= TANK.x && thrown.velocity().x == 0.0);
    let broken = pool.step(diffuse(Vec3::NAN, Vec3::ZERO), 1);
    assert!(!broken.alive());
}

fn solver_frames(
    ctx: &GpuContext,
    scene: &tidepool::scene::Scene,
    frames: u32,
) -> Vec<(f64, Vec<Diffuse>)> {
    let setup = scene.setup().unwrap();
    let mut sim = tidepool::sim::Simulation::gpu(ctx, &setup).unwrap();
    let format = wgpu::TextureFormat::Rgba8UnormSrgb;
    let size = (160, 120);
    let (_target, view) = offscreen::target(ctx, size, format);
    let mut renderer = Renderer::new(ctx, format);
    renderer.style.mode = RenderMode::parse("screen-space").unwrap();
    renderer.style.fluid.whitewater = true;
    let camera = OrbitCamera::framing(sim.container(), 4.0 / 3.0);
    let mut out = Vec::new();
    for _ in 0..frames {
        sim.step(FRAME as f32);
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        renderer.render(
            ctx,
            &mut encoder,
            &view,
            size,
            &Frame {
                camera: &camera,
                container: sim.container(),
                particles: sim.gpu_buffers().unwrap(),
                count: sim.particle_count(),
                particle_radius: 0.5 * sim.spacing(),
                field: tidepool::render::volume::FieldSource::of(&sim),
                obstacles: sim.obstacles(),
                time: sim.time(),
            },
        );
        ctx.queue.submit([encoder.finish()]);
        renderer.after_submit();
        let method = renderer.method().unwrap();
        let (_, ring) = method.buffers()[0];
        let budget = renderer.style.fluid.whitewater_budget as usize;
        out.push((sim.time(), alive(&read(ctx, ring, budget))));
    }
    out
}

#[test]
fn still_water_sheds_nothing_and_a_dam_break_sheds_in_its_splash() {
    let ctx = common::gpu();
    let mut pool = tidepool::scene::preset("dam-break").unwrap();
    pool.particles = Some(3000);
    // The same water spread over the floor, at rest.
    pool.fluid = vec![tidepool::scene::BoxSpec {
        min: pool.container.min,
        max: [pool.container.max[0], 0.04, pool.container.max[2]],
    }];
    let still = solver_frames(&ctx, &pool, 30);
    // The lattice's first settling jolts a few particles; after that nothing is shed (and
    // nothing shed has lived out its life yet).
    let counts: Vec<usize> = still.iter().map(|(_, d)| d.len()).collect();
    println!("still pool, diffuse particles per frame: {counts:?}");
    assert!(counts[6] <= 5, "{counts:?}");
    assert!(
        counts[6..].iter().all(|&c| c == counts[6]),
        "still water sheds: {counts:?}"
    );

    let mut dam = tidepool::scene::preset("dam-break").unwrap();
    dam.particles = Some(3000);
    let frames = solver_frames(&ctx, &dam, 75);
    for (t, d) in frames.iter().step_by(6) {
        let kinds: Vec<usize> = (0..3)
            .map(|k| d.iter().filter(|p| p.kind() == k).count())
            .collect();
        println!(
            "t = {t:.2} s: {} alive (spray, foam, bubbles {kinds:?})",
            d.len()
        );
    }
    // The front reaches the far wall at about 1.05 s: the run-up along the floor sheds a
    // little, the impact most.
    let run_up = frames[35].1.len();
    let (_, last) = frames.last().unwrap();
    assert!(
        last.len() > 5 * run_up,
        "{} after the impact, {run_up} before",
        last.len()
    );
    let kinds = |k| last.iter().filter(|p| p.kind() == k).count();
    assert!(
        kinds(0) > 0 && kinds(1) > 0,
        "the splash makes spray and foam"
    );
}
