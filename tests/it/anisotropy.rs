//! Anisotropic splats: the compute pass held against its CPU twin on neighbour lists laid
//! out as the solver lays them, the shapes it gives a slab of water, and what it is for: the
//! slab's top reads flat where spheres leave it bumpy. Then the seam with the real solver.

use crate::common;
use crate::common::offscreen;

use glam::{Vec3, Vec4};
use tidepool::gpu::GpuContext;
use tidepool::render::camera::OrbitCamera;
use tidepool::render::fluid::anisotropy::{ellipsoids, Anisotropy, Ellipsoid};
use tidepool::render::method::RenderMode;
use tidepool::render::Renderer;
use tidepool::sim::{Aabb, NeighbourLists, ParticleBuffers};

const SPACING: f32 = 0.015;
/// The solver's support radius at this spacing.
const H: f32 = 2.0 * SPACING;
const SIDE: f32 = 0.45;
/// Six layers: the middle two lie farther than H from either face.
const DEPTH: f32 = 0.09;

/// A slab of water SIDE × DEPTH × SIDE on a lattice of SPACING, each particle moved by up to
/// a fifth of the spacing (a fixed pseudo-random pattern), as a settled pool lies; one
/// particle far above it, alone.
fn slab() -> Vec<Vec4> {
    let n = (SIDE / SPACING) as u32;
    let layers = (DEPTH / SPACING) as u32;
    let mut seed = 12345u32;
    let mut jitter = || {
        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        ((seed >> 8) as f32 / (1u32 << 24) as f32 - 0.5) * 0.4 * SPACING
    };
    let mut points = Vec::new();
    for z in 0..n {
        for y in 0..layers {
            for x in 0..n {
                let p = (Vec3::new(x as f32, y as f32, z as f32) + 0.5) * SPACING;
                points.push(p + Vec3::new(jitter(), jitter(), jitter()));
            }
        }
    }
    points.push(Vec3::new(0.5 * SIDE, 0.4, 0.5 * SIDE));
    common::with_ids(&points)
}

/// The GPU side of a slab: positions, lists and the solver uniforms the pass reads.
struct Listed {
    points: Vec<Vec4>,
    list: Vec<u32>,
    positions: wgpu::Buffer,
    buffers: common::Listed,
}

fn listed(ctx: &GpuContext) -> Listed {
    let points = slab();
    let list = common::neighbour_lists(&points, H);
    let buffers = common::listed_buffers(ctx, &list, points.len(), H);
    Listed {
        positions: common::storage(ctx, &points),
        points,
        list,
        buffers,
    }
}

impl Listed {
    fn neighbours(&self) -> NeighbourLists<'_> {
        self.buffers.neighbours()
    }
}

#[test]
fn the_gpu_ellipsoids_match_their_cpu_twin_and_flatten_the_top() {
    let ctx = common::gpu();
    let s = listed(&ctx);
    let n = s.points.len();
    let mut pass = Anisotropy::new(&ctx);
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let shapes = pass
        .encode(
            &ctx,
            (&mut encoder, None),
            s.neighbours(),
            ([&s.positions, &s.positions], 0),
            n as u32,
        )
        .expect("a few thousand ellipsoids fit one binding")
        .clone();
    ctx.queue.submit([encoder.finish()]);
    let gpu: Vec<Ellipsoid> = pollster::block_on(tidepool::gpu::read_buffer(
        &ctx.device,
        &ctx.queue,
        &shapes,
        n,
    ))
    .unwrap();
    let cpu = ellipsoids(&s.points, &s.list, n, n, H);

    let (mut centre, mut form) = (0.0f32, 0.0f32);
    for (g, c) in gpu.iter().zip(&cpu) {
        let d = Vec4::from(g.centre) - Vec4::from(c.centre);
        centre = centre.max(d.truncate().length());
        let (fg, fc) = (g.form(), c.form());
        form = form.max(
            (fg - fc)
                .abs()
                .to_cols_array()
                .into_iter()
                .fold(0.0, f32::max),
        );
    }
    println!("GPU against the twin: centres within {centre:e} m, shapes within {form:e}");
    assert!(centre < 1e-5, "centres {centre} m apart");
    assert!(form < 1e-3, "shapes {form} apart");

    // What the shapes are: the top layer's discs lie flat, the middle stays round, the
    // lone particle is a sphere of one splat radius.
    let thinnest = |e: &Ellipsoid| {
        *e.axes()
            .iter()
            .min_by(|a, b| a.length().total_cmp(&b.length()))
            .unwrap()
    };
    let stretch = |e: &Ellipsoid| {
        let l = e.axes().map(|a| a.length());
        l.iter().fold(0.0f32, |m, &x| m.max(x)) / l.iter().fold(f32::MAX, |m, &x| m.min(x))
    };
    let away_from_edges = |p: Vec3| {
        let m = 4.0 * SPACING;
        p.x > m && p.x < SIDE - m && p.z > m && p.z < SIDE - m
    };
    let (mut top, mut flat, mut inner, mut round) = (0, 0, 0, 0);
    let mut stretches = (0.0f32, 0.0f32);
    for (p, e) in s.points[..n - 1].iter().zip(&cpu) {
        let p = p.truncate();
        if !away_from_edges(p) {
            continue;
        }
        if p.y > DEPTH - 0.8 * SPACING {
            top += 1;
            let t = thinnest(e);
            flat += usize::from(t.normalize().y.abs() > 0.9 && stretch(e) > 1.5);
            stretches.0 += stretch(e);
        } else if (p.y - 0.5 * DEPTH).abs() < 0.8 * SPACING {
            inner += 1;
            round += usize::from(stretch(e) < 1.5);
            stretches.1 += stretch(e);
        }
    }
    println!(
        "top layer: {flat} of {top} flat discs (widest over thinnest radius {:.2} on average); \
         middle: {round} of {inner} round ({:.2})",
        stretches.0 / top as f32,
        stretches.1 / inner as f32
    );
    assert!(
        flat * 10 >= top * 9,
        "{flat} of {top} top particles are flat discs"
    );
    assert!(
        round * 10 >= inner * 9,
        "{round} of {inner} middle particles are round"
    );
    let lone = &cpu[n - 1];
    assert_eq!(*lone, Ellipsoid::sphere(s.points[n - 1].truncate()));
}

/// Mean angle, degrees, between each water pixel's normal and the slab's, over pixels whose
/// neighbours within two pixels are water too.
fn tilt_from_flat(renderer: &mut Renderer, ctx: &GpuContext, s: &Listed, anisotropic: bool) -> f64 {
    const W: u32 = 256;
    let camera = OrbitCamera {
        target: Vec3::new(0.5 * SIDE, DEPTH, 0.5 * SIDE),
        yaw: 0.4,
        pitch: 1.2,
        distance: 0.15,
        min_distance: 0.05,
        max_distance: 10.0,
    };
    renderer.style.fluid.anisotropic = anisotropic;
    let frame = tidepool::render::Frame {
        particles: ParticleBuffers {
            neighbours: Some(s.neighbours()),
            ..ParticleBuffers::one(&s.positions, &s.positions)
        },
        ..common::lattice_frame(
            &camera,
            Aabb::new(Vec3::ZERO, Vec3::new(SIDE, 0.3, SIDE)),
            &s.positions,
            s.points.len(),
            SPACING,
        )
    };
    let format = wgpu::TextureFormat::Rgba8UnormSrgb;
    offscreen::draw(ctx, renderer, (W, W), format, &frame);
    let normals = offscreen::read_normals(ctx, renderer);
    let up = camera.view().transform_vector3(Vec3::Y);
    let water = |x: u32, y: u32| normals[(y * W + x) as usize].length() > 0.5;
    let (mut sum, mut count) = (0.0f64, 0u32);
    for y in 2..W - 2 {
        for x in 2..W - 2 {
            if (0..5).all(|dy| (0..5).all(|dx| water(x + dx - 2, y + dy - 2))) {
                let n = normals[(y * W + x) as usize].normalize();
                sum += f64::from(n.dot(up).clamp(-1.0, 1.0).acos().to_degrees());
                count += 1;
            }
        }
    }
    assert!(count > W * W / 2, "only {count} water pixels");
    sum / f64::from(count)
}

#[test]
fn anisotropic_splats_make_a_flat_surface_flat() {
    let ctx = common::gpu();
    let s = listed(&ctx);
    let mut renderer = Renderer::new(&ctx, wgpu::TextureFormat::Rgba8UnormSrgb);
    renderer.style.mode = RenderMode::parse("screen-space").unwrap();
    let spheres = tilt_from_flat(&mut renderer, &ctx, &s, false);
    let discs = tilt_from_flat(&mut renderer, &ctx, &s, true);
    println!("a jittered slab's top: normals {spheres:.2}° from flat with spheres, {discs:.2}° with ellipsoids");
    assert!(discs < 0.6 * spheres, "{discs:.2}° against {spheres:.2}°");
}

#[test]
fn the_gpu_solver_lists_neighbours_once_it_has_stepped() {
    let ctx = common::gpu();
    let scene = tidepool::scene::preset("drop").unwrap();
    let setup = scene.setup().unwrap();
    let mut sim = tidepool::sim::Simulation::gpu(&ctx, &setup).unwrap();
    assert!(
        sim.gpu_buffers().unwrap().neighbours.is_none(),
        "nothing listed before the first substep"
    );
    sim.substep(1e-3);
    assert!(sim.gpu_buffers().unwrap().neighbours.is_some());
    sim.restart(&setup).unwrap();
    assert!(
        sim.gpu_buffers().unwrap().neighbours.is_none(),
        "a restart loads new particles"
    );
}
