//! The screen-space water rendered offscreen on the native adapter: a ball of fluid resting on
//! the floor, through the whole chain, read back and checked for coverage and smoothness.

use crate::common;
use crate::common::offscreen;
use crate::common::still;

use glam::{Vec2, Vec3, Vec4};
use tidepool::render::camera::{to_ndc, OrbitCamera};
use tidepool::render::method::RenderMode;
use tidepool::render::style::{DebugView, Filter};
use tidepool::render::Renderer;
use tidepool::sim::Aabb;

const W: u32 = 256;
const H: u32 = 256;
const SPACING: f32 = 0.015;
const BALL: f32 = 0.15;
const CENTRE: Vec3 = Vec3::new(0.3, BALL, 0.3);

fn ball() -> Vec<Vec4> {
    common::with_ids(&common::lattice_ball(CENTRE, BALL - 0.5 * SPACING, SPACING))
}

fn camera() -> OrbitCamera {
    OrbitCamera {
        target: CENTRE,
        yaw: 0.3,
        pitch: 0.35,
        distance: 0.9,
        min_distance: 0.1,
        max_distance: 10.0,
    }
}

struct Image {
    colour: Vec<[u8; 4]>,
    depth: Vec<f32>,
    normals: Vec<Vec3>,
}

fn render(filter: Filter, iterations: u32, debug: DebugView) -> Image {
    let ctx = common::gpu();
    let particles = ball();
    let positions = common::storage(&ctx, &particles);
    let format = wgpu::TextureFormat::Rgba8UnormSrgb;
    let mut renderer = Renderer::new(&ctx, format);
    renderer.set_profiling(true);
    renderer.style.mode = RenderMode::parse("screen-space").unwrap();
    renderer.style.fluid.filter = filter;
    renderer.style.fluid.filter_iterations = iterations;
    renderer.style.fluid.debug = debug;
    let colour = offscreen::draw(
        &ctx,
        &mut renderer,
        (W, H),
        format,
        &common::lattice_frame(
            &camera(),
            Aabb::new(Vec3::ZERO, Vec3::new(0.6, 0.5, 0.6)),
            &positions,
            particles.len(),
            SPACING,
        ),
    );
    if ctx.timestamps {
        let t = renderer.timings().expect("timings of a profiled frame");
        let names: Vec<_> = t.stages.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, renderer.passes());
        assert_eq!(names[1..], tidepool::render::fluid::PASSES);
        assert!(t.stages.iter().all(|(_, ms)| ms.is_finite() && *ms >= 0.0));
    }
    Image {
        colour,
        depth: read_depth(&ctx, &renderer, "smoothed depth"),
        normals: offscreen::read_normals(&ctx, &renderer),
    }
}

fn read_depth(ctx: &tidepool::gpu::GpuContext, renderer: &Renderer, name: &str) -> Vec<f32> {
    offscreen::read_texture(ctx, offscreen::intermediate(renderer, name), 4)
}

/// Distance, m, from the ball's centre to the camera ray through each pixel.
fn miss_distances() -> Vec<f32> {
    let c = camera();
    let size = Vec2::new(W as f32, H as f32);
    (0..W * H)
        .map(|i| {
            let px = Vec2::new((i % W) as f32 + 0.5, (i / W) as f32 + 0.5);
            let ray = c.ray(to_ndc(px, size), 1.0);
            let to_c = CENTRE - ray.origin;
            (to_c - ray.dir * to_c.dot(ray.dir)).length()
        })
        .collect()
}

fn save(name: &str, pixels: &[[u8; 4]]) {
    offscreen::save_png(name, (W, H), pixels);
}

/// Mean angle, degrees, between the normals of horizontally and vertically neighbouring
/// pixels that both lie well inside the silhouette.
fn roughness(f: &Image, inside: &[bool]) -> f64 {
    let (mut sum, mut n) = (0.0f64, 0u32);
    for y in 0..H - 1 {
        for x in 0..W - 1 {
            let i = (y * W + x) as usize;
            for j in [i + 1, i + W as usize] {
                if inside[i] && inside[j] {
                    let d = f.normals[i]
                        .normalize()
                        .dot(f.normals[j].normalize())
                        .clamp(-1.0, 1.0);
                    sum += f64::from(d.acos().to_degrees());
                    n += 1;
                }
            }
        }
    }
    sum / f64::from(n)
}

#[test]
fn screen_space_water_covers_the_ball_and_smoothing_halves_the_roughness() {
    let miss = miss_distances();
    let splat = 0.5 * SPACING * tidepool::render::SPLAT_SCALE;
    // Well inside: rays that pass through at least a particle spacing of lattice.
    let inside: Vec<bool> = miss.iter().map(|&d| d < BALL - 2.0 * SPACING).collect();
    // Outside: beyond the outermost particles' spheres by more than one particle radius.
    let outside: Vec<bool> = miss
        .iter()
        .map(|&d| d > BALL + splat + 0.5 * SPACING)
        .collect();
    assert!(inside.iter().filter(|&&b| b).count() > 2000);

    let raw = render(Filter::Bilateral, 0, DebugView::None);
    let rough_raw = roughness(&raw, &inside);
    for filter in [Filter::Bilateral, Filter::NarrowRange] {
        let f = render(filter, 3, DebugView::None);
        save(&format!("screen-space-{}.png", filter.name()), &f.colour);
        let holes = (0..inside.len())
            .filter(|&i| inside[i] && f.depth[i] <= 0.0)
            .count();
        let total = inside.iter().filter(|&&b| b).count();
        assert!(
            (holes as f64) < 0.01 * total as f64,
            "{}: {holes} of {total} pixels inside the ball show background",
            filter.name()
        );
        let bleed = (0..outside.len())
            .filter(|&i| outside[i] && f.depth[i] > 0.0)
            .count();
        assert_eq!(bleed, 0, "{}: fluid drawn outside the ball", filter.name());
        let rough = roughness(&f, &inside);
        println!(
            "{}: mean neighbour normal angle {rough_raw:.2}° unsmoothed, {rough:.2}° smoothed",
            filter.name()
        );
        assert!(
            rough <= 0.5 * rough_raw,
            "{}: smoothing took the normal roughness from {rough_raw:.2}° only to {rough:.2}°",
            filter.name()
        );
    }
}

#[test]
fn every_debug_view_renders_something_different() {
    let mut images = Vec::new();
    for debug in DebugView::ALL {
        let f = render(Filter::Bilateral, 2, *debug);
        save(
            &format!("screen-space-debug-{}.png", debug.name()),
            &f.colour,
        );
        images.push(f.colour);
    }
    for i in 0..images.len() {
        for j in i + 1..images.len() {
            assert_ne!(
                images[i], images[j],
                "debug views {i} and {j} look the same"
            );
        }
    }
}

/// The seam measure's frames at the page's software budget (about 3 000 particles): (what it
/// shows, preset, frames of the CPU twin, whether the camera frames the water rather than the
/// tank, the share of seam pixels before the fix, at dc0287c).
const SEAM_FRAMES: [(&str, &str, u32, bool, f64); 3] = [
    ("settling column", "dam-break", 6, true, 0.00449),
    ("ball entering the pool", "drop", 14, false, 0.00884),
    ("splash", "drop", 30, false, 0.02412),
];
const SEAM_SIZE: (u32, u32) = (480, 360);
/// Most seam pixels a frame may show: one in 250, under the least before the fix (0.45%).
/// The frames changed with the boundary model, so the water is not what the fix was measured
/// on (it was held to a tenth of each frame's own share then): the pool's surface is rougher
/// a quarter second in and the splash busier, 0.17% and 0.32% of their pixels.
const MAX_SEAMS: f64 = 0.004;
const SEAM_DEGREES: f32 = 30.0;

/// The share of interior pixels whose normal differs from a right or lower neighbour's by
/// more than [`SEAM_DEGREES`]. Interior: fluid in the raw splat depth, with all four
/// neighbours fluid too and none of them nearer or further by more than two particle
/// spacings, which is a true silhouette (the water against the background, or a splash in
/// front of the pool) that should stay sharp rather than count as a seam.
fn seam_share(raw: &[f32], normals: &[Vec3], (w, h): (u32, u32), spacing: f32) -> f64 {
    let (w, h) = (w as usize, h as usize);
    let interior = |x: usize, y: usize| {
        let i = y * w + x;
        x > 0
            && y > 0
            && x + 1 < w
            && y + 1 < h
            && raw[i] > 0.0
            && [i - 1, i + 1, i - w, i + w]
                .iter()
                .all(|&j| raw[j] > 0.0 && (raw[j] - raw[i]).abs() < 2.0 * spacing)
    };
    let (mut seams, mut total) = (0usize, 0usize);
    for y in 0..h {
        for x in 0..w {
            if !interior(x, y) {
                continue;
            }
            total += 1;
            let i = y * w + x;
            let n = normals[i].normalize();
            let apart = |j: usize| {
                n.dot(normals[j].normalize())
                    .clamp(-1.0, 1.0)
                    .acos()
                    .to_degrees()
                    > SEAM_DEGREES
            };
            if (interior(x + 1, y) && apart(i + 1)) || (interior(x, y + 1) && apart(i + w)) {
                seams += 1;
            }
        }
    }
    assert!(total > 10_000, "only {total} interior pixels");
    seams as f64 / total as f64
}

/// Seams: normals that jump between neighbouring pixels inside the water, where smoothing
/// pulled a surface toward a silhouette or a depth jump, or a normal mixed two surfaces.
#[test]
fn screen_space_normals_have_no_seams_inside_the_water() {
    let ctx = common::gpu();
    let format = wgpu::TextureFormat::Rgba8UnormSrgb;
    let mut failures = Vec::new();
    for (what, preset, frames, close, before) in SEAM_FRAMES {
        let s = still::still(preset, 3000, frames);
        let camera = if close {
            let (lo, hi) = s.pos.iter().fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| {
                (lo.min(p.truncate()), hi.max(p.truncate()))
            });
            OrbitCamera::framing(Aabb::new(lo, hi), SEAM_SIZE.0 as f32 / SEAM_SIZE.1 as f32)
        } else {
            s.camera(SEAM_SIZE)
        };
        let mut renderer = Renderer::new(&ctx, format);
        renderer.style.mode = RenderMode::parse("screen-space").unwrap();
        let colour = s.draw(&ctx, &mut renderer, &camera, SEAM_SIZE, format);
        offscreen::save_png(&format!("seams-{preset}-{frames}.png"), SEAM_SIZE, &colour);
        let raw = read_depth(&ctx, &renderer, "fluid depth");
        let share = seam_share(
            &raw,
            &offscreen::read_normals(&ctx, &renderer),
            SEAM_SIZE,
            s.spacing,
        );
        println!(
            "{what}: {:.3}% of interior pixels on a seam, {:.3}% before",
            100.0 * share,
            100.0 * before
        );
        if share > MAX_SEAMS {
            failures.push(format!(
                "{what}: {:.3}% of interior pixels on a seam, more than {:.1}% (it was {:.3}% \
                 before the fix)",
                100.0 * share,
                100.0 * MAX_SEAMS,
                100.0 * before
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
