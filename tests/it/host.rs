//! The page without WebGPU, natively: the CPU twin behind the worker's protocol (a thread
//! here, a Web Worker on the web) gives the same particles as the twin run in place, and the
//! app runs on it with the panel's settings, links and the tool, drawn as sprites.

use glam::{Vec2, Vec3};
use std::time::Duration;
use tidepool::app::startup::{Device, Options, PARTICLES_HOST};
use tidepool::app::App;
use tidepool::scene::{preset, share};
use tidepool::settings::Value;
use tidepool::sim::remote::thread::ThreadLink;
use tidepool::sim::remote::{Link, RemoteBackend, Wire};
use tidepool::sim::{Simulation, MAX_PARTICLES};

const CSS: Vec2 = Vec2::new(400.0, 300.0);

fn remote() -> Box<RemoteBackend> {
    Box::new(RemoteBackend::new(
        Box::new(ThreadLink::spawn()),
        "CPU twin on a thread",
    ))
}

fn host() -> Device {
    Device {
        adapter: "CPU (no WebGPU)".into(),
        software: true,
        phone: true,
        host: true,
        max_particles: MAX_PARTICLES as u32,
    }
}

/// Waits (as the page does, frame after frame) until the frame in flight is back.
fn settle(sim: &mut Simulation) {
    for _ in 0..10_000 {
        if sim.ready() {
            return;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    panic!("the remote frame never came back");
}

fn sorted(sim: &Simulation) -> Vec<(u32, Vec3, Vec3)> {
    let state = pollster::block_on(sim.read_state()).unwrap();
    let mut out: Vec<_> = state
        .particles
        .iter()
        .map(|p| (p.id, p.position, p.velocity))
        .collect();
    out.sort_by_key(|p| p.0);
    out
}

#[test]
fn the_worker_protocol_gives_the_twins_particles_exactly() {
    let mut scene = preset("dam-break").unwrap();
    scene.particles = Some(1200);
    let setup = scene.setup().unwrap();
    let mut direct = Simulation::cpu(&setup).unwrap();
    let mut far = Simulation::on(remote(), &setup).unwrap();
    for _ in 0..12 {
        direct.step(1.0 / 60.0);
        far.step(1.0 / 60.0);
        settle(&mut far);
    }
    let (a, b) = (sorted(&direct), sorted(&far));
    assert_eq!(a.len(), b.len());
    assert!(
        a.iter().zip(&b).all(|(x, y)| x == y),
        "the particles differ"
    );
    assert!(far.step_ms().is_some());
    // The page's description names the threads the server's frames ran on.
    let threads = rayon::current_num_threads();
    let unit = if threads == 1 { "thread" } else { "threads" };
    assert_eq!(
        far.describe(),
        format!("CPU twin on a thread ({threads} {unit})")
    );
    // A restart drops the frame in flight and shows the new scene at once.
    far.step(1.0 / 60.0);
    far.restart(&setup).unwrap();
    assert!(far.ready());
    let fresh = sorted(&far);
    assert!(fresh
        .iter()
        .zip(&setup.state.positions)
        .all(|(p, q)| p.1 == *q));
}

fn start(options: Options) -> App {
    let mut app = App::on_host(remote(), host(), &options, 2.0, CSS, 4096).unwrap();
    app.resize(CSS, 2.0);
    app
}

/// Runs `frames` animation frames 16 ms apart, each after the last remote frame is back.
fn run(app: &mut App, t: &mut f64, frames: u32) {
    for _ in 0..frames {
        for _ in 0..10_000 {
            if app.simulation_ready() {
                break;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        *t += 16.0;
        app.frame(*t);
    }
}

fn mean_y(app: &mut App) -> f32 {
    let s = app.sprites().expect("sprites on the CPU path");
    s.positions.iter().map(|p| p.y).sum::<f32>() / s.positions.len() as f32
}

#[test]
fn the_app_runs_on_the_cpu_path_with_settings_links_and_sprites() {
    let mut app = start(Options {
        scene: Some("dam-break".into()),
        ..Options::default()
    });
    let stats = app.stats();
    assert_eq!(stats.path, "cpu");
    assert!(
        stats.particles <= PARTICLES_HOST && stats.particles > PARTICLES_HOST / 2,
        "{}",
        stats.particles
    );
    assert_eq!(app.settings().style.mode.name(), "particles");
    assert!(app.notices().is_empty(), "{:?}", app.notices());
    let mut t = 0.0;
    let before = mean_y(&mut app);
    run(&mut app, &mut t, 40);
    let after = mean_y(&mut app);
    assert!(
        after < before - 0.01,
        "the column does not fall: {before} → {after}"
    );
    let stats = app.stats();
    assert!(stats.sim_time > 0.1, "{}", stats.sim_time);
    assert!(stats.cpu_step_ms.is_some());
    {
        let s = app.sprites().unwrap();
        assert_eq!(s.positions.len() as u32, stats.particles);
        assert!(s.positions.iter().all(|p| p.is_finite()));
        assert!(s.radius > 0.0 && s.projection.is_finite() && s.view.is_finite());
    }

    // Only the sprites' look exists here, and a refusal says why.
    let e = app
        .set("render_mode", &Value::Text("screen-space".into()))
        .unwrap_err();
    assert!(e.to_string().contains("without WebGPU"), "{e}");
    app.set("render_mode", &Value::Text("particles".into()))
        .unwrap();
    app.set("solver", &Value::Text("wcsph".into())).unwrap();
    app.set("particles", &Value::Number(900.0)).unwrap();
    assert_eq!(app.simulation().params().solver.name(), "wcsph");
    run(&mut app, &mut t, 5);
    assert!(app.stats().particles <= 900);

    // A link to a scene with obstacles loads, and its look falls back in words.
    let mut pool = preset("pool").unwrap();
    pool.render.mode = tidepool::render::method::RenderMode::parse("ray-march").unwrap();
    let notices = app.load(share::decode(&share::encode(&pool))).unwrap();
    assert!(
        notices.iter().any(|n| n.contains("ray-march")),
        "{notices:?}"
    );
    run(&mut app, &mut t, 5);
    assert_eq!(app.settings().style.mode.name(), "particles");
    let s = app.sprites().unwrap();
    assert!(!s.obstacles.is_empty() || s.positions.len() > 100);
}

#[test]
fn a_link_asking_for_millions_gets_the_cpu_cap() {
    let mut scene = preset("dam-break").unwrap();
    scene.particles = Some(2_000_000);
    let app = start(Options {
        link: Some(share::decode(&share::encode(&scene))),
        ..Options::default()
    });
    assert!(app.stats().particles <= host().budget_cap());
    assert!(
        app.notices().iter().any(|n| n.contains("2000000")),
        "{:?}",
        app.notices()
    );
}

/// A worker that died: what the page's link reports after an error event.
struct Dead;

impl Link for Dead {
    fn send(&mut self, _: Wire) {}
    fn receive(&mut self) -> Option<Vec<f32>> {
        None
    }
    fn failure(&self) -> Option<String> {
        Some("the simulation's worker stopped: out of memory".into())
    }
}

#[test]
fn a_worker_that_stops_is_reported_and_nothing_steps() {
    let backend = Box::new(RemoteBackend::new(Box::new(Dead), "gone"));
    let mut app = App::on_host(backend, host(), &Options::default(), 1.0, CSS, 4096).unwrap();
    app.frame(16.0);
    app.frame(32.0);
    let fresh = app.take_new_notices();
    assert_eq!(fresh.len(), 1, "{fresh:?}");
    assert!(fresh[0].contains("out of memory"), "{fresh:?}");
    assert!(app.sprites().is_none());
    assert_eq!(app.stats().sim_time, 0.0);
}
