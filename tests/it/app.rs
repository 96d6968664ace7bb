//! The app in plain Rust on the native adapter: start-up from hostile links, settings and
//! their effects, scene switches that build no pipelines, builder drags that never rebuild
//! the simulation, and the substep budget.

use crate::common;
use crate::common::offscreen;

use glam::Vec2;
use tidepool::app::startup::{Device, Options};
use tidepool::app::{max_particles, App, AppError, Edit};
use tidepool::scene::edit::{Handle, List, NewItem};
use tidepool::scene::{preset, share};
use tidepool::settings::Value;

const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const CSS: Vec2 = Vec2::new(320.0, 240.0);

fn app(options: Options) -> App {
    let ctx = common::gpu();
    let device = Device {
        adapter: ctx.adapter_name(),
        software: true,
        phone: false,
        host: false,
        max_particles: max_particles(&ctx),
    };
    let mut app = App::new(ctx, FORMAT, device, &options, 1.0, CSS).unwrap();
    app.resize(CSS, 1.0);
    app
}

fn preset_options(scene: &str, particles: u32) -> Options {
    Options {
        scene: Some(scene.into()),
        particles: Some(f64::from(particles)),
        ..Options::default()
    }
}

/// The app on a preset, one frame stepped and drawn.
fn running(scene: &str, particles: u32) -> App {
    let mut a = app(preset_options(scene, particles));
    a.frame(0.0);
    draw(&mut a);
    a
}

/// A share link to the pool with `json`'s fields in place of its own, hostile values intact.
fn with_link(json: &str) -> Options {
    let fields: serde_json::Value = serde_json::from_str(json).unwrap();
    let mut base = serde_json::to_value(preset("pool").unwrap()).unwrap();
    for (k, v) in fields.as_object().unwrap() {
        base[k] = v.clone();
    }
    let packed = miniz_oxide::deflate::compress_to_vec(base.to_string().as_bytes(), 6);
    use base64::Engine;
    Options {
        link: Some(share::decode(&format!(
            "{}.{}",
            tidepool::scene::SCENE_VERSION,
            base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(packed)
        ))),
        particles: Some(800.0),
        ..Options::default()
    }
}

/// Draws a frame offscreen at the app's drawing size and reads it back.
fn draw(app: &mut App) -> Vec<[u8; 4]> {
    let (w, h) = (CSS.x as u32, CSS.y as u32);
    let (target, view) = offscreen::target(app.context().expect("a GPU app"), (w, h), FORMAT);
    app.draw(&view);
    app.context().expect("a GPU app").wait_idle();
    offscreen::read_texture(app.context().expect("a GPU app"), &target, 4)
}

#[test]
fn links_with_values_at_or_past_a_range_end_open_with_a_notice() {
    // (link fields, whether a value lies past a range end and is clamped with a notice)
    for (json, clamped) in [
        (r#"{"params":{"max_speed":0}}"#, true),
        (r#"{"params":{"interaction_radius":0.004}}"#, true),
        (r#"{"params":{"interaction_radius":0.005}}"#, false),
        (
            r#"{"params":{"max_speed":0.01,"cfl":0.05,"substeps":64}}"#,
            false,
        ),
        (
            r#"{"render":{"speed_range":0,"filter_radius":1e9,"absorption":-1}}"#,
            true,
        ),
        (
            r#"{"camera":{"target":[0,0,0],"yaw":0,"pitch":9,"distance":0}}"#,
            true,
        ),
    ] {
        let mut a = app(with_link(json));
        a.settings().params.validate().unwrap();
        for _ in 0..3 {
            a.frame(16.0);
        }
        // Both methods draw over the same scene pass: where they differ, water was drawn.
        let surface = draw(&mut a);
        a.set("render_mode", &Value::Text("particles".into()))
            .unwrap();
        let spheres = draw(&mut a);
        let water = surface.iter().zip(&spheres).filter(|(s, p)| s != p).count();
        assert!(water > 500, "{json}: {water} pixels of water drawn");
        assert_eq!(
            !a.notices().is_empty(),
            clamped,
            "{json}: notices {:?}",
            a.notices()
        );
    }
}

#[test]
fn the_documented_range_ends_are_accepted_and_refusals_are_named() {
    let mut a = app(Options::default());
    a.set("max_speed", &Value::Number(0.01)).unwrap();
    assert_eq!(a.settings().params.max_speed, 0.01);
    a.set("interaction_radius", &Value::Number(0.005)).unwrap();
    let e = a.set("max_speed", &Value::Number(0.0)).unwrap_err();
    assert_eq!(e.js_name(), "SettingError");
    assert!(e.to_string().contains("max_speed"), "{e}");
    let e = a.set("nonsense", &Value::Number(1.0)).unwrap_err();
    assert!(matches!(e, AppError::Setting(_)), "{e:?}");
    assert_eq!(
        a.settings().params.max_speed,
        0.01,
        "a refusal changes nothing"
    );
}

#[test]
fn a_scene_switch_builds_no_pipelines_and_reuses_buffers_that_fit() {
    let mut a = running("dam-break", 3000);
    // Both render methods, so every pipeline is built once.
    a.set("render_mode", &Value::Text("particles".into()))
        .unwrap();
    draw(&mut a);
    let built = a.context().expect("a GPU app").built();
    let allocations = a.simulation().allocations();
    for scene in ["pool", "drop", "obstacle-course", "dam-break"] {
        a.set("scene", &Value::Text(scene.into())).unwrap();
        a.frame(16.0);
        draw(&mut a);
    }
    assert_eq!(
        a.context().expect("a GPU app").built(),
        built,
        "a scene switch built pipelines"
    );
    // A scene that fits reuses the buffers; one far smaller returns them.
    let fits = a.simulation().allocations();
    a.set("particles", &Value::Number(2000.0)).unwrap();
    assert_eq!(a.simulation().allocations(), fits);
    a.set("particles", &Value::Number(500.0)).unwrap();
    assert_eq!(a.simulation().allocations(), fits + 1);
    assert!(a.simulation().capacity() < 1000);
    assert!(fits - allocations <= 4);
    assert_eq!(a.context().expect("a GPU app").built(), built);
}

#[test]
fn dragging_builder_handles_moves_items_in_place_without_rebuilding() {
    let mut a = running("pool", 1500);
    let items = a.begin_edit().unwrap();
    assert!(a.paused && a.editing());
    assert_eq!(items.len(), 1);
    a.edit(Edit::Add(NewItem::Rock)).unwrap();
    a.edit(Edit::Add(NewItem::Nozzle)).unwrap();
    draw(&mut a);
    let built = a.context().expect("a GPU app").built();
    let allocations = a.simulation().allocations();
    let count = a.simulation().particle_count();
    for (list, handle) in [
        (List::Obstacles, Handle::Move),
        (List::Emitters, Handle::Lift),
        (List::Fluid, Handle::Move),
        (List::Fluid, Handle::Size),
    ] {
        for i in 1..=15 {
            a.edit(Edit::Drag {
                list,
                index: 0,
                handle,
                delta: Vec2::new(2.0 * i as f32, -(i as f32)),
            })
            .unwrap();
            draw(&mut a);
        }
        a.edit(Edit::EndDrag).unwrap();
    }
    assert_eq!(
        a.simulation().allocations(),
        allocations,
        "a drag reallocated"
    );
    assert_eq!(
        a.context().expect("a GPU app").built(),
        built,
        "a drag built pipelines"
    );
    let moved = a.scene();
    assert_ne!(moved.obstacles, preset("pool").unwrap().obstacles);
    // The simulation shows the edited scene: its obstacles and its refilled water.
    assert_eq!(a.simulation().obstacles(), &moved.obstacles[..]);
    // Refilled at the scene's budget: the lattice's rounding makes the count vary.
    let n = a.simulation().particle_count();
    assert!(
        n > count / 3 && n <= a.simulation().capacity(),
        "{count} → {n}"
    );
    // Four drags, four steps back.
    for _ in 0..4 {
        a.edit(Edit::Undo).unwrap();
    }
    assert_eq!(a.edit_state().unwrap().0.len(), 3);
    // The panel still works while the builder is open, and an edit keeps what it set.
    a.set("viscosity", &Value::Number(7.0)).unwrap();
    a.set("render_mode", &Value::Text("particles".into()))
        .unwrap();
    a.edit(Edit::Redo).unwrap();
    assert_eq!(a.settings().params.viscosity, 7.0);
    assert_eq!(a.simulation().params().viscosity, 7.0);
    assert_eq!(a.settings().style.mode.name(), "particles");
    // An edit the simulation refuses (no water left) leaves the builder as it was.
    let before = a.edit_state().unwrap().0;
    let e = a.edit(Edit::Delete(List::Fluid, 0)).unwrap_err();
    assert!(e.to_string().contains("no fluid"), "{e}");
    assert_eq!(a.edit_state().unwrap().0, before);
    // A scene loaded meanwhile is what the builder edits from then on.
    a.load(tidepool::scene::share::check(&preset("drop").unwrap()))
        .unwrap();
    let names: Vec<_> = a
        .edit_state()
        .unwrap()
        .0
        .into_iter()
        .map(|i| i.name)
        .collect();
    assert_eq!(names, ["Water box 1", "Water ball 1"]);
    assert!(
        !a.edit_state().unwrap().1,
        "a fresh scene has nothing to undo"
    );
    a.end_edit(true);
    assert!(!a.paused && !a.editing());
    assert!(matches!(a.edit(Edit::Undo), Err(AppError::Refused(_))));
}

#[test]
fn a_slow_device_runs_in_slow_motion_and_a_fast_one_in_real_time() {
    let mut a = app(preset_options("dam-break", 2000));
    // WCSPH's step follows the speed of sound, so its fewest substeps fall short of a
    // half-second frame's catch-up budget.
    a.set("solver", &Value::Text("wcsph".into())).unwrap();
    let max_dt = f64::from(a.simulation().params().max_dt());
    let substeps = f64::from(a.simulation().params().substeps);
    // Half-second frames: the budget falls to the fewest substeps, so a frame simulates
    // only that many steps, far less than the 1/30 s a frame may catch up on at most.
    let mut now = 0.0;
    for _ in 0..20 {
        now += 500.0;
        a.frame(now);
    }
    let s = a.stats();
    assert!(s.slowed, "{s:?}");
    assert!(
        (s.realtime - substeps * max_dt / 0.5).abs() < 1e-3,
        "realtime {} for {substeps} substeps of {max_dt} s per 0.5 s frame",
        s.realtime
    );
    // 60 Hz frames: the budget grows until a frame simulates all of its 1/60 s.
    for _ in 0..60 {
        now += 1000.0 / 60.0;
        a.frame(now);
    }
    let s = a.stats();
    assert!(!s.slowed && (s.realtime - 1.0).abs() < 1e-3, "{s:?}");
    // At half speed, real time is half speed: not "slowed".
    a.set("time_scale", &Value::Number(0.5)).unwrap();
    for _ in 0..10 {
        now += 1000.0 / 60.0;
        a.frame(now);
    }
    let s = a.stats();
    assert!(!s.slowed && (s.realtime - 0.5).abs() < 1e-3, "{s:?}");
    assert_eq!(s.particles, a.simulation().particle_count());
}

#[test]
fn a_frame_after_a_long_gap_integrates_one_frame_not_the_gap() {
    let mut a = app(preset_options("dam-break", 2000));
    let frame = 1000.0 / 60.0;
    let mut now = 0.0;
    for _ in 0..30 {
        now += frame;
        a.frame(now);
    }
    // Ten seconds without frames, unannounced (a sleeping laptop) and announced (a hidden
    // page): each time the next frame simulates at most one 60 Hz frame.
    for announced in [false, true] {
        if announced {
            a.suspend();
        }
        let before = a.stats();
        now += 10_000.0;
        a.frame(now);
        let after = a.stats();
        let stepped = after.sim_time - before.sim_time;
        // Exactly one frame: the gap did not shrink the substep budget into slow motion
        // either, nor does it read as a slow device.
        assert!(
            (stepped - 1.0 / 60.0).abs() < 1e-5,
            "announced {announced}: {stepped} s simulated after a 10 s gap"
        );
        assert_eq!(after.frames, before.frames + 1);
        assert!(!after.slowed && after.fps > 55.0, "{after:?}");
        now += frame;
        a.frame(now);
    }
}

#[test]
fn a_press_on_the_water_pulls_when_the_pull_tool_is_chosen_even_after_a_load() {
    use tidepool::app::input::{PointerInput, PointerKind, Press};
    let mut a = running("pool", 1500);
    a.set("tool", &Value::Text("pull".into())).unwrap();
    a.load(tidepool::scene::share::check(&preset("pool").unwrap()))
        .unwrap();
    assert_eq!(a.settings().get("tool"), Some(Value::Text("pull".into())));
    let tank = a.simulation().container();
    let surface = glam::Vec3::new(tank.center().x, 0.19, tank.center().z);
    let at = a.project(surface).unwrap();
    a.pointer(PointerInput::Down(Press {
        id: 1,
        at,
        kind: PointerKind::Touch,
        button: 0,
        pull: false,
        time: 0.0,
    }));
    let mut now = 0.0;
    while a.simulation().pointer().is_none() && now < 2000.0 {
        now += 16.0;
        a.frame(now);
        a.context().expect("a GPU app").wait_idle();
    }
    let tool = a
        .simulation()
        .pointer()
        .expect("the press landed on the water");
    assert!(tool.pull, "the pull tool pushed");
    a.pointer(PointerInput::Up { id: 1, time: now });
    assert!(a.simulation().pointer().is_none());
}

/// Runs frames of 16 ms, each sized, stepped and drawn offscreen at the drawing size, until
/// the benchmark ends or `limit` frames have run; returns its outcome.
fn bench_frames(
    a: &mut App,
    limit: u32,
) -> Option<Result<tidepool::app::benchmark::report::Report, AppError>> {
    let mut now = 0.0;
    for _ in 0..limit {
        now += 16.0;
        a.resize(CSS, 1.0);
        a.frame(now);
        let [w, h] = a.stats().canvas;
        let (_target, view) = offscreen::target(a.context().expect("a GPU app"), (w, h), FORMAT);
        a.draw(&view);
        // Timestamp readbacks resolve only when the device is polled.
        a.context().expect("a GPU app").wait_idle();
        if let Some(outcome) = a.take_benchmark() {
            return Some(outcome);
        }
    }
    None
}

#[test]
fn the_benchmark_runs_every_mode_and_solver_then_gives_the_scene_back() {
    use tidepool::render::method::RenderMode;
    let mut a = running("pool", 800);
    a.set("viscosity", &Value::Number(7.0)).unwrap();
    a.set("render_scale", &Value::Number(0.75)).unwrap();
    a.paused = true;
    let before = a.settings().clone();
    let camera = *a.camera();
    let notices = a
        .start_benchmark(r#"{"frames": 4, "warmup": 2, "particles": [600, 900], "scales": 0.5}"#)
        .unwrap();
    assert!(notices.is_empty(), "{notices:?}");
    // The panel and the API cannot change what is being measured.
    let e = a.set("viscosity", &Value::Number(1.0)).unwrap_err();
    assert!(e.to_string().contains("benchmark is running"), "{e}");
    assert!(a.reset().is_err() && a.begin_edit().is_err());
    assert!(
        a.start_benchmark("{}").is_err(),
        "a second benchmark started"
    );
    let first = a.benchmark_progress().unwrap();
    assert!(first.text.starts_with("Benchmark 1 of "), "{}", first.text);

    let report = bench_frames(&mut a, 400)
        .expect("the benchmark ended")
        .unwrap();
    let solvers = tidepool::app::registry::find("solver").unwrap().options();
    assert_eq!(
        report.runs.len(),
        2 * RenderMode::names().len() * solvers.len()
    );
    for mode in RenderMode::names() {
        assert!(
            report.runs.iter().any(|r| r.mode == mode),
            "{mode} never ran"
        );
    }
    for solver in &solvers {
        assert!(
            report.runs.iter().any(|r| r.solver == *solver),
            "{solver} never ran"
        );
    }
    for r in &report.runs {
        assert!(r.fps > 0.0 && r.fps.is_finite(), "{r:?}");
        assert!((r.fps - 62.5).abs() < 1e-6, "16 ms frames: {r:?}");
        assert!(r.realtime > 0.0 && r.substeps >= 1.0, "{r:?}");
        assert_eq!(r.canvas, [160, 120], "scale 0.5 of 320×240");
        assert!(r.count > 300 && r.count < 1200, "{r:?}");
    }
    if a.context().expect("a GPU app").timestamps {
        // Each run's render timings name its own method's passes.
        for r in &report.runs {
            if let Some(gpu) = &r.render_gpu_ms {
                let names: Vec<&str> = gpu.iter().map(|p| p.0).collect();
                assert_eq!(names, RenderMode::parse(r.mode).unwrap().passes());
            }
        }
        assert!(report.runs.iter().any(|r| r.render_gpu_ms.is_some()));
        assert!(report.runs.iter().any(|r| r.solver_gpu_ms.is_some()));
    }
    assert_eq!(report.csv().lines().count(), report.runs.len() + 1);
    // The user's scene, settings, camera and pause are back.
    assert_eq!(a.settings(), &before);
    assert_eq!(a.simulation().params().viscosity, 7.0);
    assert_eq!(*a.camera(), camera);
    assert!(a.paused && !a.benchmarking());
    a.set("viscosity", &Value::Number(1.0)).unwrap();
}

#[test]
fn a_cancelled_benchmark_rejects_and_restores_the_settings() {
    let mut a = running("dam-break", 800);
    a.set("render_mode", &Value::Text("particles".into()))
        .unwrap();
    let before = a.settings().clone();
    a.start_benchmark(r#"{"frames": 50}"#).unwrap();
    assert!(bench_frames(&mut a, 10).is_none());
    assert!(a.benchmark_progress().unwrap().frame > 0);
    assert!(a.cancel_benchmark());
    let e = a.take_benchmark().unwrap().unwrap_err();
    assert_eq!(e.js_name(), "AbortError");
    assert!(e.to_string().contains("cancelled"), "{e}");
    assert_eq!(a.settings(), &before);
    assert!(!a.cancel_benchmark() && a.take_benchmark().is_none());
    // Bad options are refused in words and start nothing.
    let e = a
        .start_benchmark(r#"{"modes": ["ray-traced"]}"#)
        .unwrap_err();
    assert!(e.to_string().contains("unknown render mode"), "{e}");
    assert!(!a.benchmarking());
}

#[test]
fn the_device_cap_holds_for_the_page_the_panel_and_links_and_a_url_needs_its_s() {
    let a = app(Options {
        particles: Some(1e9),
        ..Options::default()
    });
    let device = Device {
        adapter: String::new(),
        software: true,
        phone: false,
        host: false,
        max_particles: max_particles(a.context().expect("a GPU app")),
    };
    let cap = device.budget_cap();
    assert!(
        cap < device.max_particles,
        "the cap is the page's, not the buffers'"
    );
    assert!(a.simulation().particle_count() <= cap);
    assert!(
        a.notices().iter().any(|n| n.contains(&cap.to_string())),
        "{:?}",
        a.notices()
    );
    let mut a = a;
    let e = a
        .set("particles", &Value::Number(f64::from(cap) + 100.0))
        .unwrap_err();
    assert_eq!(e.js_name(), "SettingError");
    let before = a.scene();
    let e = App::link_in("https://example.org/tidepool/?scene=pool&ids=2.x").unwrap_err();
    assert_eq!(e.js_name(), "SceneError");
    assert!(e.to_string().contains("no s= parameter"), "{e}");
    assert_eq!(a.scene(), before, "a refused URL keeps the scene");
    let mut fountain = preset("fountain").unwrap();
    fountain.particles = Some(2_000_000);
    let link = share::encode(&fountain);
    let found = App::link_in(&format!("https://example.org/?ids=1.2&s={link}#top")).unwrap();
    let changes = a.load(share::decode(&found)).unwrap();
    assert!(changes.iter().any(|c| c.contains("at most")), "{changes:?}");
    assert_eq!(a.scene().emitters, fountain.emitters);
    assert!(a.simulation().capacity() <= cap);
}

#[test]
fn adaptive_quality_keeps_the_users_settings_and_links_keep_the_detail_asked_for() {
    let mut a = running("dam-break", 1500);
    a.set("render_scale", &Value::Number(0.9)).unwrap();
    a.set("quality_window", &Value::Number(0.5)).unwrap();
    // Quarter-second frames, far below 60 fps, for a while.
    let mut now = 0.0;
    for _ in 0..80 {
        now += 250.0;
        a.frame(now);
    }
    let q = a.stats().quality;
    assert!(q.level == q.floor && q.floor > 0, "{q:?}");
    let s = a.settings();
    assert_eq!(s.render_scale, 0.9, "the user's render scale is theirs");
    assert_eq!(s.style.fluid.filter_iterations, 1);
    assert_eq!(
        s.get("thickness_resolution"),
        Some(Value::Text("quarter".into()))
    );
    assert!(s.particles < 1500, "{}", s.particles);
    assert!(
        a.notices().iter().any(|n| n.starts_with("Lowered to")),
        "{:?}",
        a.notices()
    );
    // A link made now carries the detail asked for, not the device's lowered one.
    let scene = a.scene();
    assert_eq!(scene.render.filter_iterations, 2);
    // Off: everything back.
    a.set("adaptive_quality", &Value::Text("off".into()))
        .unwrap();
    assert_eq!(a.settings().particles, 1500);
    assert_eq!(a.settings().style.fluid.filter_iterations, 2);
}

#[test]
fn tilt_readings_turn_the_simulations_gravity_and_nonsense_does_not() {
    let mut a = running("pool", 1000);
    let g = |a: &App| glam::Vec3::from(a.simulation().params().gravity);
    assert!(
        !a.tilt_reading(Some(10.0), Some(-40.0), 0.0),
        "off by default"
    );
    a.set("tilt_gravity", &Value::Text("on".into())).unwrap();
    assert!(a.tilt_reading(Some(10.0), Some(-40.0), 0.0));
    let mut now = 0.0;
    for _ in 0..120 {
        now += 1000.0 / 60.0;
        a.frame(now);
    }
    let tilted = g(&a);
    assert!((tilted.length() - 9.81).abs() < 1e-3, "{tilted}");
    assert!(tilted.y > -9.0, "{tilted}");
    assert_eq!(a.gravity(), tilted);
    // The scene's setting stays what it was, and is what a link holds.
    assert_eq!(a.settings().params.gravity, [0.0, -9.81, 0.0]);
    assert_eq!(a.scene().params.gravity, [0.0, -9.81, 0.0]);
    assert!(!a.tilt_reading(Some(f64::NAN), Some(0.0), 0.0));
    assert!(!a.tilt_reading(None, Some(0.0), 0.0));
    now += 1000.0 / 60.0;
    a.frame(now);
    assert!((g(&a) - tilted).length() < 1e-3);
    a.set("tilt_gravity", &Value::Text("off".into())).unwrap();
    now += 1000.0 / 60.0;
    a.frame(now);
    assert_eq!(g(&a), glam::Vec3::new(0.0, -9.81, 0.0));
}

#[test]
fn shadows_start_off_on_a_software_adapter_and_the_users_choice_outlives_a_scene_change() {
    let mut a = running("dam-break", 500);
    let shadows = |a: &App| a.settings().get("shadows");
    assert_eq!(shadows(&a), Some(Value::Text("off".into())));
    a.set("shadows", &Value::Text("on".into())).unwrap();
    a.set("scene", &Value::Text("drop".into())).unwrap();
    a.frame(1.0 / 60.0);
    draw(&mut a);
    assert_eq!(shadows(&a), Some(Value::Text("on".into())));
    assert!(a.set("shadows", &Value::Text("maybe".into())).is_err());
    assert_eq!(shadows(&a), Some(Value::Text("on".into())));
}
