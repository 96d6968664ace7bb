//! The particle view rendered offscreen on the native adapter and checked against the
//! camera's CPU projection of the same particles.

use crate::common;
use crate::common::offscreen;

use glam::{Vec2, Vec3};
use tidepool::render::camera::{from_ndc, OrbitCamera};
use tidepool::render::colormap::linear_to_srgb;
use tidepool::render::method::RenderMode;
use tidepool::render::{Frame, Renderer, BACKGROUND};
use tidepool::scene::preset;
use tidepool::sim::Simulation;

const W: u32 = 320;
const H: u32 = 256;

fn particles() -> RenderMode {
    RenderMode::parse("particles").unwrap()
}

fn render(format: wgpu::TextureFormat) -> (Vec<[u8; 4]>, OrbitCamera, Vec<Vec3>) {
    render_scene(format, "dam-break", particles())
}

fn render_scene(
    format: wgpu::TextureFormat,
    name: &str,
    mode: RenderMode,
) -> (Vec<[u8; 4]>, OrbitCamera, Vec<Vec3>) {
    let ctx = common::gpu();
    let mut scene = preset(name).unwrap();
    scene.particles = Some(3000);
    let setup = scene.setup().unwrap();
    let solver = Simulation::gpu(&ctx, &setup).unwrap();
    let state = setup.state;
    let camera = OrbitCamera::framing(state.container, W as f32 / H as f32);
    let mut renderer = Renderer::new(&ctx, format);
    renderer.style.mode = mode;
    let particles = solver.gpu_buffers().unwrap();
    let mut pixels = offscreen::draw(
        &ctx,
        &mut renderer,
        (W, H),
        format,
        &Frame {
            camera: &camera,
            container: state.container,
            particles,
            count: solver.particle_count(),
            particle_radius: 0.5 * state.spacing,
            field: tidepool::render::volume::FieldSource::of(&solver),
            obstacles: solver.obstacles(),
            time: solver.time(),
        },
    );
    if format == wgpu::TextureFormat::Bgra8Unorm {
        for p in &mut pixels {
            p.swap(0, 2);
        }
    }
    (pixels, camera, state.positions)
}

fn save(name: &str, pixels: &[[u8; 4]]) {
    offscreen::save_png(name, (W, H), pixels);
}

fn is_fluid(p: [u8; 4]) -> bool {
    // The ocean colormap at rest is deep blue: blue well above red.
    i32::from(p[2]) > i32::from(p[0]) + 40 && p[2] > 80
}

#[test]
fn particle_view_draws_the_fluid_where_the_camera_projects_it() {
    let (pixels, camera, positions) = render(wgpu::TextureFormat::Rgba8UnormSrgb);
    save("particle-view-native.png", &pixels);
    let aspect = W as f32 / H as f32;
    let size = Vec2::new(W as f32, H as f32);
    let at = |p: Vec2| pixels[(p.y as u32 * W + p.x as u32) as usize];
    // The fluid column's projected pixels are fluid-coloured (every one of its particles
    // is covered by some sphere, its own or a nearer one).
    let mut checked = 0;
    for p in positions.iter().step_by(37) {
        let px = from_ndc(camera.project(*p, aspect).unwrap(), size);
        assert!(
            is_fluid(at(px)),
            "particle at {p} projects to {px} = {:?}",
            at(px)
        );
        checked += 1;
    }
    assert!(checked > 50);
    let fluid = pixels.iter().filter(|p| is_fluid(**p)).count();
    let share = fluid as f64 / pixels.len() as f64;
    assert!(
        (0.01..0.5).contains(&share),
        "fluid covers {share:.3} of the image"
    );
    // The top corners are sky: the background colour.
    let bg = BACKGROUND.map(|c| (linear_to_srgb(c) * 255.0).round() as i32);
    for corner in [Vec2::new(1.0, 1.0), Vec2::new(W as f32 - 2.0, 1.0)] {
        let p = at(corner);
        for c in 0..3 {
            assert!(
                (i32::from(p[c]) - bg[c]).abs() <= 2,
                "corner {corner}: {p:?} vs {bg:?}"
            );
        }
    }
}

#[test]
fn non_srgb_targets_get_the_same_image() {
    // Browsers hand out bgra8unorm canvases: the shader encodes sRGB itself there.
    let (srgb, _, _) = render(wgpu::TextureFormat::Rgba8UnormSrgb);
    let (plain, _, _) = render(wgpu::TextureFormat::Bgra8Unorm);
    let worst = srgb
        .iter()
        .zip(&plain)
        .flat_map(|(a, b)| (0..3).map(move |c| (i32::from(a[c]) - i32::from(b[c])).abs()))
        .max()
        .unwrap();
    assert!(worst <= 2, "images differ by up to {worst} levels");
}

#[test]
fn obstacles_are_drawn_in_every_render_mode() {
    let scene = preset("obstacle-course").unwrap();
    for mode in RenderMode::all() {
        let (pixels, camera, _) =
            render_scene(wgpu::TextureFormat::Rgba8UnormSrgb, "obstacle-course", mode);
        save(&format!("obstacles-{}.png", mode.name()), &pixels);
        let size = Vec2::new(W as f32, H as f32);
        for o in &scene.obstacles {
            let top = match *o {
                tidepool::sim::Obstacle::Sphere { centre, radius } => {
                    centre + Vec3::Y * radius * 0.7
                }
                tidepool::sim::Obstacle::Box { min, max } => {
                    Vec3::new(0.5 * (min.x + max.x), max.y - 0.01, 0.5 * (min.z + max.z))
                }
            };
            let px = from_ndc(camera.project(top, W as f32 / H as f32).unwrap(), size);
            let p = pixels[(px.y as u32 * W + px.x as u32) as usize];
            // Stone is warm: red above blue, unlike the water, floor and sky.
            assert!(
                p[0] > p[2] + 10,
                "{}: obstacle {o:?} at {px} shows {p:?}",
                mode.name()
            );
        }
    }
}
