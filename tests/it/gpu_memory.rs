//! GPU memory in the app on the native adapter: an allocation the device refuses falls back
//! to a smaller budget with a notice; rebuilds and resizes leave the count of live buffers and
//! textures flat; a huge canvas gets a drawing buffer within the device's memory budget. The
//! live counts are the process's, so the test that reads them runs in a process of its own
//! (rusty-fork), away from the other tests' buffers.

use crate::common;
use crate::common::offscreen;

use glam::Vec2;
use rusty_fork::rusty_fork_test;
use tidepool::app::startup::{Device, Options};
use tidepool::app::{max_particles, App};
use tidepool::gpu::{track, GpuContext};
use tidepool::settings::Value;

const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const CSS: Vec2 = Vec2::new(160.0, 120.0);

fn device(ctx: &GpuContext, max: u32) -> Device {
    Device {
        adapter: ctx.adapter_name(),
        software: false,
        phone: false,
        host: false,
        max_particles: max,
    }
}

fn options(particles: u32) -> Options {
    Options {
        scene: Some("dam-break".into()),
        particles: Some(f64::from(particles)),
        ..Options::default()
    }
}

/// The app on the test GPU, with the dam break at `particles`.
fn start(particles: u32) -> App {
    let ctx = common::gpu();
    let dev = device(&ctx, max_particles(&ctx));
    App::new(ctx, FORMAT, dev, &options(particles), 1.0, CSS).unwrap()
}

fn draw(app: &mut App) {
    let (w, h) = app.stats().canvas.into();
    let (_target, view) = offscreen::target(app.context().expect("a GPU app"), (w, h), FORMAT);
    app.draw(&view);
    app.context().expect("a GPU app").wait_idle();
}

/// A device whose buffers hold at most `bytes` while its bindings claim the usual 128 MiB:
/// the solver's own count check passes, and only the GPU's refusal can stop it.
fn small_gpu(bytes: u32) -> GpuContext {
    pollster::block_on(async {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions::default())
            .await
            .expect("a GPU adapter");
        let limits = wgpu::Limits {
            max_buffer_size: u64::from(bytes),
            ..tidepool::gpu::required_limits(&adapter.limits())
        };
        GpuContext::with_limits(adapter, limits).await.unwrap()
    })
}

#[test]
fn a_simulation_the_gpu_refuses_runs_with_fewer_particles_and_says_so() {
    // The page thinks 60 000 fit; the device's 4 MiB buffers hold about 21 000 (196 B each
    // in the neighbour list), so 60 000 and 30 000 are refused by the GPU itself.
    let ctx = small_gpu(4 << 20);
    let mut app = App::new(ctx, FORMAT, device_for_small(), &options(60_000), 1.0, CSS).unwrap();
    app.resize(CSS, 1.0);
    let count = app.simulation().particle_count();
    assert!((5_000..=21_400).contains(&count), "{count} particles");
    let notices = app.notices().join(" ");
    assert!(
        notices.contains("could not hold 60000 particles") && notices.contains("running 15000"),
        "{notices}"
    );
    // It runs: frames step and draw with no further refusal.
    for i in 0..3 {
        app.frame(f64::from(i) * 16.0);
        draw(&mut app);
    }
    assert!(app.simulation().time() > 0.0);
    assert!(
        app.take_new_notices().is_empty(),
        "start-up's notices are the page's"
    );
    // A later rebuild the GPU refuses falls back the same way.
    app.set("particles", &Value::Number(50_000.0)).unwrap();
    assert!(app.simulation().particle_count() <= 21_400);
    assert!(app
        .take_new_notices()
        .join(" ")
        .contains("could not hold 50000"));
}

fn device_for_small() -> Device {
    Device {
        adapter: "small".into(),
        software: false,
        phone: false,
        host: false,
        max_particles: 100_000,
    }
}

rusty_fork_test! {
    #[test]
    fn rebuilds_and_resizes_leave_the_live_buffer_and_texture_counts_flat() {
        let mut app = start(2_000);
        app.resize(CSS, 1.0);
        app.frame(0.0);
        draw(&mut app);
        let before = track::live();
        assert!(before.buffers > 10 && before.textures > 2, "{before:?}");
        for i in 0..40 {
            // Alternate counts so the buffers are re-made, not reused.
            let n = if i % 2 == 0 { 6_000.0 } else { 1_000.0 };
            app.set("particles", &Value::Number(n)).unwrap();
            app.resize(CSS + Vec2::splat((i % 7) as f32 * 10.0), 1.0);
            app.frame(f64::from(i) * 16.0);
            draw(&mut app);
        }
        app.set("particles", &Value::Number(2_000.0)).unwrap();
        app.resize(CSS, 1.0);
        app.frame(1_000.0);
        draw(&mut app);
        assert_eq!(track::live(), before);
        drop(app);
        let after = track::live();
        assert_eq!(after.buffers, 0, "{after:?}");
        assert_eq!(after.textures, 0, "{after:?}");
    }
}

#[test]
fn a_huge_canvas_draws_within_the_devices_memory_budget() {
    let mut app = start(1_000);
    let limits = app.context().expect("a GPU app").device.limits();
    let budget = limits.max_buffer_size;
    let (w, h) = app.resize(Vec2::splat(8000.0), 1.0).expect("a new size");
    let bytes = u64::from(w) * u64::from(h) * tidepool::render::target_bytes_per_pixel(FORMAT);
    assert!(bytes <= budget, "{w}×{h}: {bytes} B over {budget} B");
    assert_eq!(w, h);
    assert!(
        app.notices().join(" ").contains("8000×8000"),
        "{:?}",
        app.notices()
    );
}

#[test]
fn a_new_device_restores_the_scene_parameters_camera_and_render_settings() {
    use tidepool::app::recovery::Restore;
    let ctx = common::gpu();
    let max = max_particles(&ctx);
    let dev = device(&ctx, max);
    let mut app = App::new(ctx, FORMAT, dev.clone(), &options(1_500), 1.0, CSS).unwrap();
    app.resize(CSS, 1.0);
    for (name, v) in [
        ("viscosity", Value::Number(7.0)),
        ("render_mode", Value::Text("particles".into())),
        ("render_scale", Value::Number(0.5)),
        ("tool", Value::Text("pull".into())),
    ] {
        app.set(name, &v).unwrap();
    }
    app.paused = true;
    app.pointer(tidepool::app::input::PointerInput::Wheel(120.0));
    let restore = Restore::capture(&app);
    let mut again = App::new(common::gpu(), FORMAT, dev, &restore.options(), 1.0, CSS).unwrap();
    restore.apply(&mut again);
    assert_eq!(again.settings().all(), app.settings().all());
    assert_eq!(again.camera(), app.camera());
    assert_eq!(
        again.simulation().particle_count(),
        app.simulation().particle_count()
    );
    assert!(again.paused);
}
