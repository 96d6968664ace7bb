//! The water's shadow on the floor, rendered offscreen on the native adapter: a ball of water
//! held above the floor darkens the floor where the sun's rays through it land, and nowhere
//! else, and only with shadows on.

use crate::common;
use crate::common::offscreen;

use glam::{Vec2, Vec3, Vec4};
use tidepool::render::camera::{from_ndc, OrbitCamera};
use tidepool::render::method::RenderMode;
use tidepool::render::uniforms::{light_view_proj, LIGHT};
use tidepool::render::Renderer;
use tidepool::sim::Aabb;

const SIZE: (u32, u32) = (320, 320);
const SPACING: f32 = 0.02;
const RADIUS: f32 = 0.1;
const TANK: Vec3 = Vec3::new(1.0, 0.6, 1.0);
const CENTRE: Vec3 = Vec3::new(0.5, 0.3, 0.5);

fn ball() -> Vec<Vec4> {
    common::with_ids(&common::lattice_ball(CENTRE, RADIUS, SPACING))
}

/// Looking straight down at the tank, so the ball and its shadow land apart on screen.
fn camera() -> OrbitCamera {
    OrbitCamera {
        target: Vec3::new(0.5, 0.0, 0.5),
        yaw: 0.0,
        pitch: 1.5,
        distance: 2.2,
        min_distance: 0.1,
        max_distance: 10.0,
    }
}

fn render(shadows: bool) -> Vec<[u8; 4]> {
    let ctx = common::gpu();
    let particles = ball();
    let positions = common::storage(&ctx, &particles);
    let format = wgpu::TextureFormat::Rgba8UnormSrgb;
    let mut renderer = Renderer::new(&ctx, format);
    renderer.style.mode = RenderMode::parse("particles").unwrap();
    renderer.style.shadows = shadows;
    offscreen::draw(
        &ctx,
        &mut renderer,
        SIZE,
        format,
        &common::lattice_frame(
            &camera(),
            Aabb::new(Vec3::ZERO, TANK),
            &positions,
            particles.len(),
            SPACING,
        ),
    )
}

/// Mean brightness (0..255, over RGB) of the pixels within `r` pixels of where world point
/// `p` lands.
fn brightness(image: &[[u8; 4]], p: Vec3, r: f32) -> f32 {
    let size = Vec2::new(SIZE.0 as f32, SIZE.1 as f32);
    let ndc = camera().project(p, size.x / size.y).unwrap();
    let at = from_ndc(ndc, size);
    let (mut sum, mut n) = (0.0, 0.0);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            if (Vec2::new(x as f32 + 0.5, y as f32 + 0.5) - at).length() <= r {
                let c = image[(y * SIZE.0 + x) as usize];
                sum += f32::from(c[0]) + f32::from(c[1]) + f32::from(c[2]);
                n += 1.0;
            }
        }
    }
    assert!(n > 0.0, "{p} lands off screen");
    sum / (3.0 * n)
}

#[test]
fn the_water_casts_its_shadow_where_the_sun_says_and_nowhere_else() {
    let (lit, dark) = (render(false), render(true));
    offscreen::save_png("shadow-off.png", SIZE, &lit);
    offscreen::save_png("shadow-on.png", SIZE, &dark);
    // Where the sun's ray through the ball's centre meets the floor, and a floor point as far
    // from it on the ball's other side.
    let sun = LIGHT.normalize();
    let shadow = CENTRE - sun * (CENTRE.y / sun.y) * Vec3::ONE;
    let shadow = Vec3::new(shadow.x, 0.0, shadow.z);
    let clear = Vec3::new(2.0 * CENTRE.x - shadow.x, 0.0, 2.0 * CENTRE.z - shadow.z);
    let r = 4.0;
    let (on, off) = (brightness(&dark, shadow, r), brightness(&lit, shadow, r));
    println!("shadow centre: {off:.1} lit, {on:.1} shadowed");
    assert!(
        on < 0.8 * off,
        "the floor under the ball's shadow: {on:.1} with shadows, {off:.1} without"
    );
    let (a, b) = (brightness(&dark, clear, r), brightness(&lit, clear, r));
    assert!(
        (a - b).abs() <= 1.0,
        "open floor changed with shadows: {b:.1} → {a:.1}"
    );
}

#[test]
fn the_sun_sees_the_whole_tank_square() {
    let tank = Aabb::new(Vec3::new(-0.3, 0.0, 0.2), Vec3::new(1.3, 0.6, 0.5));
    let m = light_view_proj(tank);
    for i in 0..8 {
        let pick = |bit: u32, a: f32, b: f32| if i & bit == 0 { a } else { b };
        let corner = Vec3::new(
            pick(1, tank.min.x, tank.max.x),
            pick(2, tank.min.y, tank.max.y),
            pick(4, tank.min.z, tank.max.z),
        );
        let c = m.project_point3(corner);
        assert!(
            c.x.abs() <= 1.0 + 1e-4 && c.y.abs() <= 1.0 + 1e-4,
            "corner {corner} at {c}"
        );
        assert!(
            (-1e-4..=1.0 + 1e-4).contains(&c.z),
            "corner {corner} depth {}",
            c.z
        );
    }
    // Square: a metre across the sun's view is as many clip units either way.
    let scale_x = Vec3::new(m.x_axis.x, m.y_axis.x, m.z_axis.x).length();
    let scale_y = Vec3::new(m.x_axis.y, m.y_axis.y, m.z_axis.y).length();
    assert!(
        (scale_x - scale_y).abs() < 1e-4 * scale_x,
        "{scale_x} vs {scale_y}"
    );
}
