//! The density volume and the two methods that draw from it, offscreen on the native
//! adapter: the volume against its CPU twin, the marching-cubes mesh against its twin and
//! closed around a ball of water, the ray-marched silhouette against the screen-space one,
//! and every debug view.

use crate::common;
use crate::common::offscreen;

use glam::{Vec3, Vec4};
use tidepool::render::camera::OrbitCamera;
use tidepool::render::marching_cubes::{cpu as mc, table::CaseTable};
use tidepool::render::method::RenderMode;
use tidepool::render::style::DebugView;
use tidepool::render::volume::grid::{VolumeGrid, VolumeLimits};
use tidepool::render::volume::{cpu, FieldSource};
use tidepool::render::{Frame, Renderer};
use tidepool::sim::{Aabb, ParticleBuffers};

const W: u32 = 256;
const H: u32 = 256;
const SPACING: f32 = 0.015;
const RADIUS: f32 = 0.15;
const CENTRE: Vec3 = Vec3::new(0.3, 0.22, 0.3);
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

fn tank() -> Aabb {
    Aabb::new(Vec3::ZERO, Vec3::new(0.6, 0.5, 0.6))
}

/// As the solver's: a particle's mass is rest density over the lattice's kernel sum.
fn field() -> FieldSource {
    let h = 2.0 * SPACING;
    FieldSource {
        h,
        particle_volume: 1.0 / tidepool::sim::kernels::lattice_density_sum(SPACING, h),
    }
}

/// A ball of water on the solver's lattice, floating mid-tank.
fn ball() -> Vec<Vec3> {
    common::lattice_ball(CENTRE, RADIUS, SPACING)
}

fn camera() -> OrbitCamera {
    OrbitCamera {
        target: CENTRE,
        yaw: 0.6,
        pitch: 0.35,
        distance: 0.9,
        ..OrbitCamera::framing(tank(), 1.0)
    }
}

struct Drawn {
    pixels: Vec<[u8; 4]>,
    renderer: Renderer,
}

fn draw(ctx: &tidepool::gpu::GpuContext, mode: &str, debug: DebugView) -> Drawn {
    let points = ball();
    let data: Vec<Vec4> = points
        .iter()
        .enumerate()
        .map(|(i, p)| p.extend(i as f32))
        .collect();
    let positions = {
        use wgpu::util::DeviceExt;
        ctx.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("ball"),
                contents: bytemuck::cast_slice(&data),
                usage: wgpu::BufferUsages::STORAGE,
            })
    };
    let mut renderer = Renderer::new(ctx, FORMAT);
    renderer.style.mode = RenderMode::parse(mode).unwrap();
    renderer.style.fluid.debug = debug;
    renderer.set_profiling(true);
    let pixels = offscreen::draw(
        ctx,
        &mut renderer,
        (W, H),
        FORMAT,
        &Frame {
            camera: &camera(),
            container: tank(),
            particles: ParticleBuffers::one(&positions, &positions),
            count: points.len() as u32,
            particle_radius: 0.5 * SPACING,
            field: field(),
            obstacles: &[],
            time: 0.0,
        },
    );
    Drawn { pixels, renderer }
}

fn grid(ctx: &tidepool::gpu::GpuContext) -> VolumeGrid {
    let style = tidepool::render::Style::default();
    VolumeGrid::fit(
        tank(),
        field().h,
        style.volume.resolution,
        VolumeLimits::of(&ctx.device.limits()),
    )
}

fn texture<'a>(d: &'a Drawn, name: &str) -> &'a wgpu::Texture {
    let method = d.renderer.method().unwrap();
    method
        .intermediates()
        .into_iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| t)
        .unwrap_or_else(|| panic!("no {name} target"))
}

/// The volume's samples as the GPU left them: density and gradient.
fn gpu_samples(ctx: &tidepool::gpu::GpuContext, d: &Drawn) -> Vec<[f32; 4]> {
    let raw: Vec<[u16; 4]> = offscreen::read_texture(ctx, texture(d, "volume"), 8);
    raw.iter().map(|t| t.map(offscreen::half)).collect()
}

#[test]
fn the_density_volume_matches_its_cpu_twin() {
    let ctx = common::gpu();
    let d = draw(&ctx, "ray-march", DebugView::None);
    let g = grid(&ctx);
    let field_cpu = cpu::splat(&ball(), &g, field().h, field().kernel());
    let twin = cpu::resolve(&field_cpu, &g);
    let gpu = gpu_samples(&ctx, &d);
    assert_eq!(gpu.len(), twin.len());
    let steepest = twin
        .iter()
        .map(|s| Vec3::new(s[1], s[2], s[3]).length())
        .fold(0.0, f32::max);
    let inside = twin.iter().filter(|s| s[0] > 0.9).count();
    assert!(inside > 1000, "the ball fills {inside} samples");
    for (i, (a, b)) in gpu.iter().zip(&twin).enumerate() {
        // Half floats: 11 bits of mantissa.
        assert!(
            (a[0] - b[0]).abs() <= 1e-3 * b[0].abs() + 1e-4,
            "sample {i}: {a:?} vs {b:?}"
        );
        for k in 1..4 {
            assert!(
                (a[k] - b[k]).abs() <= 1e-3 * b[k].abs() + 1e-3 * steepest,
                "sample {i} gradient: {a:?} vs {b:?}"
            );
        }
    }
    // Water at rest reads 1 inside the ball.
    let c = ((CENTRE - g.origin) / g.cell).round().as_uvec3();
    assert!(
        (twin[g.index(c)][0] - 1.0).abs() < 0.03,
        "{:?}",
        twin[g.index(c)]
    );
    let occupancy: Vec<f32> = offscreen::read_texture(&ctx, texture(&d, "occupancy"), 4);
    let occupancy_twin = cpu::occupancy(&field_cpu, &g);
    assert_eq!(occupancy.len(), occupancy_twin.len());
    for (a, b) in occupancy.iter().zip(&occupancy_twin) {
        assert!((a - b).abs() <= 1e-6 * b.max(1.0), "{a} vs {b}");
    }
    assert!(occupancy.contains(&0.0) && occupancy.iter().any(|&m| m > 0.9));
}

fn read_words(ctx: &tidepool::gpu::GpuContext, buffer: &wgpu::Buffer, words: usize) -> Vec<u32> {
    let copy = tidepool::gpu::storage(&ctx.device, "copy", (words * 4) as u64);
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(buffer, 0, &copy, 0, (words * 4) as u64);
    ctx.queue.submit([encoder.finish()]);
    pollster::block_on(tidepool::gpu::read_buffer(
        &ctx.device,
        &ctx.queue,
        &copy,
        words,
    ))
    .unwrap()
}

#[test]
fn the_marching_cubes_mesh_of_a_ball_is_its_twin_closed_and_holds_its_volume() {
    let ctx = common::gpu();
    let d = draw(&ctx, "marching-cubes", DebugView::None);
    let method = d.renderer.method().unwrap();
    let buffers = method.buffers();
    let buffer = |name: &str| buffers.iter().find(|(n, _)| *n == name).unwrap().1;
    let args = read_words(&ctx, buffer("draw arguments"), 5);
    let triangles = args[4] as usize;
    assert_eq!(
        args[0] as usize,
        3 * triangles,
        "the buffer holds the whole mesh"
    );
    assert_eq!(args[1], 1);
    let raw = read_words(&ctx, buffer("vertices"), 12 * triangles);
    let gpu: Vec<[Vec3; 3]> = raw
        .chunks(12)
        .map(|t| {
            [0, 1, 2].map(|v| {
                let w = &t[4 * v..4 * v + 3];
                Vec3::new(
                    f32::from_bits(w[0]),
                    f32::from_bits(w[1]),
                    f32::from_bits(w[2]),
                )
            })
        })
        .collect();

    let g = grid(&ctx);
    let iso = tidepool::render::Style::default().volume.iso;
    let twin = mc::mesh(&gpu_samples(&ctx, &d), &g, iso, &CaseTable::new());
    assert_eq!(twin.len(), triangles, "the twin's triangle count");
    for (a, b) in gpu.iter().zip(&twin) {
        for (p, v) in a.iter().zip(b) {
            assert!((*p - v.position).length() < 1e-5, "{p} vs {:?}", v.position);
        }
    }
    assert_eq!(
        mc::open_edges(&gpu),
        0,
        "every edge joins exactly two triangles"
    );
    let water = ball().len() as f32 * SPACING.powi(3);
    let enclosed = mc::enclosed_volume(&gpu);
    let off = (enclosed - water).abs() / water;
    eprintln!(
        "{triangles} triangles enclose {enclosed:.6} m³ of {water:.6} m³ ({:.1}% off)",
        off * 100.0
    );
    assert!(off < 0.05, "{enclosed} m³ against {water} m³");
}

/// Pixels that differ from the corner's (empty) pixel: where something was drawn.
fn covered(pixels: &[[u8; 4]]) -> Vec<bool> {
    let empty = pixels[0];
    pixels
        .iter()
        .map(|p| (0..3).any(|c| p[c].abs_diff(empty[c]) > 2))
        .collect()
}

/// Pixels within `r` of a covered pixel of `mask`.
fn near(mask: &[bool], r: i32) -> Vec<bool> {
    let (w, h) = (W as i32, H as i32);
    (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            (-r..=r).any(|dy| {
                (-r..=r).any(|dx| {
                    let (u, v) = (x + dx, y + dy);
                    (0..w).contains(&u) && (0..h).contains(&v) && mask[(v * w + u) as usize]
                })
            })
        })
        .collect()
}

/// The share of the pixels either mask covers that one covers with the other nowhere
/// within `r` pixels.
fn disagreement(a: &[bool], b: &[bool], r: i32) -> f64 {
    let (near_a, near_b) = (near(a, r), near(b, r));
    let either = a.iter().zip(b).filter(|(x, y)| **x || **y).count();
    let apart = (0..a.len())
        .filter(|&i| (a[i] && !near_b[i]) || (b[i] && !near_a[i]))
        .count();
    apart as f64 / either.max(1) as f64
}

/// The screen-space surface is splats 1.2 particle radii wide, smoothed in screen space; the
/// ray-marched one is the field's iso level. On a ball about 50 pixels in radius they may
/// differ by a ring of two pixels (8% of its pixels), and nowhere by more than that.
const RING_PX: i32 = 2;
const SILHOUETTE_DISAGREEMENT: f64 = 0.01;

#[test]
fn ray_marched_and_screen_space_silhouettes_agree() {
    let ctx = common::gpu();
    let march = draw(&ctx, "ray-march", DebugView::Depth);
    let screen = draw(&ctx, "screen-space", DebugView::Depth);
    offscreen::save_png("ball-ray-march-depth.png", (W, H), &march.pixels);
    offscreen::save_png("ball-screen-space-depth.png", (W, H), &screen.pixels);
    let (a, b) = (covered(&march.pixels), covered(&screen.pixels));
    let share = a.iter().filter(|&&x| x).count() as f64 / a.len() as f64;
    assert!(
        (0.1..0.6).contains(&share),
        "the ball covers {share:.3} of the frame"
    );
    let off = disagreement(&a, &b, RING_PX);
    eprintln!(
        "silhouettes disagree on {:.2}% of the covered pixels, {:.2}% by more than {RING_PX} px",
        disagreement(&a, &b, 0) * 100.0,
        off * 100.0
    );
    assert!(off < SILHOUETTE_DISAGREEMENT, "{off}");
}

#[test]
fn every_debug_view_of_both_volume_methods_renders() {
    let ctx = common::gpu();
    for mode in ["ray-march", "marching-cubes"] {
        let mut shaded = draw(&ctx, mode, DebugView::None);
        offscreen::save_png(&format!("ball-{mode}.png"), (W, H), &shaded.pixels);
        if ctx.timestamps {
            let t = shaded
                .renderer
                .timings()
                .expect("timings of a profiled frame");
            let names: Vec<_> = t.stages.iter().map(|(n, _)| *n).collect();
            assert_eq!(names, RenderMode::parse(mode).unwrap().passes());
            assert!(t.stages.iter().all(|(_, ms)| ms.is_finite() && *ms >= 0.0));
        }
        let mut seen = vec![shaded.pixels];
        for debug in [DebugView::Depth, DebugView::Normals, DebugView::Thickness] {
            let d = draw(&ctx, mode, debug);
            offscreen::save_png(
                &format!("ball-{mode}-{}.png", debug.name()),
                (W, H),
                &d.pixels,
            );
            let share = covered(&d.pixels).iter().filter(|&&x| x).count() as f64 / (W * H) as f64;
            assert!(share > 0.1, "{mode} {}: {share}", debug.name());
            assert!(
                seen.iter().all(|s| *s != d.pixels),
                "{mode} {} looks like another view",
                debug.name()
            );
            seen.push(d.pixels);
        }
    }
}
