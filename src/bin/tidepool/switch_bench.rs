//! `tidepool switch-bench`: how long a scene switch takes on the default adapter, from the
//! first scene, which builds the pipelines, to a restart that fits the buffers it has. Each
//! switch is timed until the device holds the new particles, and until one (zero-length)
//! substep has run on them, which is where an adapter that compiles shaders lazily pays.

use serde::Serialize;
use std::time::Instant;
use tidepool::gpu::GpuContext;
use tidepool::scene::{preset, PRESETS};
use tidepool::sim::{Setup, SimError, Simulation};

#[derive(clap::Args)]
pub struct Args {
    /// Particles each scene is refilled with.
    #[arg(long, default_value_t = 16000)]
    particles: u32,
    /// Passes over every preset.
    #[arg(long, default_value_t = 3)]
    rounds: u32,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Mean ms until the particles are on the device, and until a first substep has run.
#[derive(Default, Serialize)]
struct Times {
    ready_ms: f64,
    first_substep_ms: f64,
}

#[derive(Serialize)]
struct Report {
    adapter: String,
    particles: u32,
    /// The first simulation on the device: shaders and pipelines built.
    first: Times,
    /// A new simulation once the pipelines exist: only buffers are allocated.
    new_simulation: Times,
    /// A restart in place: buffers reused when the scene fits.
    restart: Times,
    switches: u32,
}

/// Times `switch`, adding its share (of `n`) to `into`.
fn time(
    into: &mut Times,
    n: f64,
    switch: impl FnOnce() -> Result<Simulation, SimError>,
) -> Result<Simulation, SimError> {
    let start = Instant::now();
    let mut sim = switch()?;
    sim.wait_idle();
    into.ready_ms += start.elapsed().as_secs_f64() * 1e3 / n;
    sim.substep(0.0);
    sim.wait_idle();
    into.first_substep_ms += start.elapsed().as_secs_f64() * 1e3 / n;
    Ok(sim)
}

pub fn run(args: Args) -> Result<(), String> {
    if args.rounds == 0 || args.particles == 0 {
        return Err("--rounds and --particles must be at least 1".into());
    }
    let ctx = GpuContext::native().map_err(|e| e.to_string())?;
    let setups = PRESETS
        .iter()
        .map(|name| {
            let mut scene = preset(name).ok_or("a preset is missing")?;
            scene.particles = Some(args.particles);
            scene.setup().map_err(|e| e.to_string())
        })
        .collect::<Result<Vec<Setup>, String>>()?;
    let e = |e: SimError| e.to_string();
    let mut first = Times::default();
    let mut sim = time(&mut first, 1.0, || Simulation::gpu(&ctx, &setups[0])).map_err(e)?;
    let switches = args.rounds * setups.len() as u32;
    let n = f64::from(switches);
    let (mut fresh, mut restart) = (Times::default(), Times::default());
    for _ in 0..args.rounds {
        for setup in &setups {
            time(&mut fresh, n, || Simulation::gpu(&ctx, setup)).map_err(e)?;
            sim = time(&mut restart, n, || sim.restart(setup).map(|()| sim)).map_err(e)?;
        }
    }
    let report = Report {
        adapter: ctx.adapter_name(),
        particles: args.particles,
        first,
        new_simulation: fresh,
        restart,
        switches,
    };
    if args.json {
        return crate::print_json(&report);
    }
    println!("adapter: {}", report.adapter);
    println!(
        "{switches} switches between {} presets at {} particles; ms until the particles are on \
         the device, and until a first substep has run:",
        PRESETS.len(),
        args.particles
    );
    for (what, t) in [
        ("first simulation (pipelines built)", &report.first),
        ("new simulation, pipelines cached", &report.new_simulation),
        ("restart in place", &report.restart),
    ] {
        println!("  {what:36} {:8.1} {:8.1}", t.ready_ms, t.first_substep_ms);
    }
    Ok(())
}
