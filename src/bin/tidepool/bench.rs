use serde::Serialize;
use std::time::Instant;
use tidepool::gpu::GpuContext;
use tidepool::scene::preset;
use tidepool::settings::Value;
use tidepool::sim::{ParticleState, Simulation, Solver, SortMethod};

const FRAME: f32 = 1.0 / 60.0;

#[derive(clap::Args)]
pub struct Args {
    /// Particle counts, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "16000,64000,256000")]
    particles: Vec<u32>,
    /// pbf, wcsph or both.
    #[arg(long, default_value = "both")]
    solver: String,
    /// counting, bitonic or both.
    #[arg(long, default_value = "counting")]
    sort: String,
    /// A solver setting for every run, `name=value` (e.g. `iterations=4`, `flow_cfl=1.5`), as
    /// in docs/SETTINGS.md. Repeatable
    #[arg(long = "set", value_name = "NAME=VALUE")]
    settings: Vec<String>,
    #[command(flatten)]
    timing: crate::Timing,
}

#[derive(Serialize)]
struct Row {
    particles: u32,
    solver: &'static str,
    /// PBF's Jacobi iterations per substep over the timed frames (they stop at the density
    /// tolerance); 0 for WCSPH.
    iterations: f64,
    /// PBF's most iterations per substep, and the share of substeps that reached it.
    iteration_cap: u32,
    capped: f64,
    sort: &'static str,
    /// Substeps per 1/60 s frame (the plan's, at the cap when the run is slowed).
    substeps: u32,
    substeps_per_sim_second: f64,
    /// "timestamp" when the passes were timed on the GPU, "wall" otherwise.
    clock: &'static str,
    ms_per_substep: f64,
    ns_per_particle_substep: f64,
    /// Wall-clock ms a simulated second takes (each frame stepped and waited for).
    wall_ms_per_sim_second: f64,
    /// Simulated seconds per wall second: 1000 / `wall_ms_per_sim_second`.
    realtime: f64,
    /// Worst over the timed frames of the median of ρ/ρ0 − 1 over all particles (ρ measured
    /// on the CPU at the positions read back, the same for both solvers).
    median_density_error: f64,
    /// Largest ρ/ρ0 − 1 of any particle in a timed frame.
    max_density_error: f64,
    bytes_per_particle: f64,
    /// (pass, ms per substep)
    passes: Vec<(&'static str, f64)>,
}

#[derive(Serialize)]
struct Report {
    adapter: String,
    rows: Vec<Row>,
}

/// Every value of a named option, or the one named.
fn choose<T: Copy>(
    text: &str,
    all: &[T],
    parse: impl Fn(&str) -> Result<T, String>,
) -> Result<Vec<T>, String> {
    match text {
        "both" => Ok(all.to_vec()),
        s => Ok(vec![parse(s)?]),
    }
}

pub fn run(args: Args) -> Result<(), String> {
    let solvers = choose(&args.solver, Solver::ALL, |s| {
        Solver::parse(s).map_err(|e| e.to_string())
    })?;
    let sorts = choose(&args.sort, SortMethod::ALL, |s| {
        SortMethod::parse(s).map_err(|e| e.to_string())
    })?;
    if args.particles.is_empty() || args.particles.contains(&0) {
        return Err("--particles needs positive counts, e.g. 16000,64000".into());
    }
    let settings = args
        .settings
        .iter()
        .map(|s| setting(s))
        .collect::<Result<Vec<_>, _>>()?;
    let frames = args.timing.frames()?;
    let ctx = GpuContext::native().map_err(|e| e.to_string())?;
    let adapter = ctx.adapter_name();
    if !args.timing.json {
        println!("adapter: {adapter}");
        if !ctx.timestamps {
            println!("(no timestamp queries on this adapter: wall time per substep only)");
        }
    }
    let mut rows = Vec::new();
    for &n in &args.particles {
        for &solver in &solvers {
            for &sort in &sorts {
                let row = measure(&ctx, n, solver, sort, &settings, frames)?;
                if !args.timing.json {
                    print_row(&row, rows.is_empty());
                }
                rows.push(row);
            }
        }
    }
    args.timing.json(&Report { adapter, rows })?;
    Ok(())
}

/// `name=value` as a setting: a number where it reads as one, else the text.
fn setting(text: &str) -> Result<(String, Value), String> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| format!("--set wants name=value, like iterations=4, not {text:?}"))?;
    let value = match value.trim().parse::<f64>() {
        Ok(x) => Value::Number(x),
        Err(_) => Value::Text(value.trim().into()),
    };
    Ok((name.trim().into(), value))
}

/// `(median, max)` of ρ/ρ0 − 1 over the particles, ρ measured at the positions read back.
fn density_error(sim: &Simulation, state: &ParticleState, rest: f32) -> (f64, f64) {
    let mut e: Vec<f64> = sim
        .measure_density(state)
        .into_iter()
        .map(|rho| f64::from(rho / rest) - 1.0)
        .collect();
    e.sort_by(f64::total_cmp);
    (e[e.len() / 2], e.last().copied().unwrap_or(0.0))
}

fn measure(
    ctx: &GpuContext,
    n: u32,
    solver: Solver,
    sort: SortMethod,
    settings: &[(String, Value)],
    frames: u32,
) -> Result<Row, String> {
    let mut scene = preset("dam-break").expect("dam-break is a preset");
    scene.particles = Some(n);
    scene.params.sort = sort;
    scene.params.solver = solver;
    for (name, value) in settings {
        scene
            .params
            .set(name, value)
            .map_err(|e| format!("--set {name}: {e}"))?;
    }
    let setup = scene.setup().map_err(|e| e.to_string())?;
    let rest = setup.params.rest_density;
    let mut sim = Simulation::gpu(ctx, &setup).map_err(|e| e.to_string())?;
    for _ in 0..2 {
        sim.step(FRAME);
        sim.wait_idle();
    }
    sim.set_profiling(true);
    let (mut wall, mut substeps, mut simulated) = (0.0f64, 0u32, 0.0f64);
    let (mut passes, mut names, mut timed) = (vec![0.0f64; 6], Vec::new(), 0u32);
    let (mut median_error, mut max_error) = (0.0f64, 0.0f64);
    let mut solved = tidepool::sim::Solve::default();
    for _ in 0..frames {
        let start = Instant::now();
        let plan = sim.step(FRAME);
        sim.wait_idle();
        wall += start.elapsed().as_secs_f64() * 1e3;
        if let Some(s) = sim.solve() {
            solved = solved.then(s);
        }
        substeps += plan.substeps;
        simulated += f64::from(plan.dt) * f64::from(plan.substeps);
        if let Some(t) = sim.timings() {
            names = t.stages.iter().map(|s| s.0).collect();
            for (acc, (_, ms)) in passes.iter_mut().zip(&t.stages) {
                *acc += ms / f64::from(t.substeps);
            }
            timed += 1;
        }
        let state = pollster::block_on(sim.read_state()).map_err(|e| e.to_string())?;
        let (median, max) = density_error(&sim, &state, rest);
        median_error = median_error.max(median.abs());
        max_error = max_error.max(max);
    }
    let (clock, per_substep, passes) = if timed > 0 {
        let passes: Vec<_> = names
            .into_iter()
            .zip(passes.iter().map(|ms| ms / f64::from(timed)))
            .collect();
        ("timestamp", passes.iter().map(|p| p.1).sum(), passes)
    } else {
        ("wall", wall / f64::from(substeps), Vec::new())
    };
    let wall_ms_per_sim_second = wall / simulated;
    Ok(Row {
        particles: sim.particle_count(),
        solver: solver.name(),
        iterations: f64::from(solved.mean_iterations()),
        iteration_cap: if tidepool::sim::solvers::kind(solver).iterates() {
            sim.params().iterations
        } else {
            0
        },
        capped: f64::from(solved.capped) / f64::from(solved.substeps.max(1)),
        sort: sort.name(),
        substeps: substeps / frames,
        substeps_per_sim_second: f64::from(substeps) / simulated,
        clock,
        ms_per_substep: per_substep,
        ns_per_particle_substep: per_substep * 1e6 / f64::from(sim.particle_count()),
        wall_ms_per_sim_second,
        realtime: 1e3 / wall_ms_per_sim_second,
        median_density_error: median_error,
        max_density_error: max_error,
        bytes_per_particle: sim.bytes_per_particle(),
        passes,
    })
}

fn print_row(row: &Row, header: bool) {
    if header {
        println!(
            "{:>9} {:>6} {:>8} {:>4} {:>5} {:>7} {:>10} {:>9} {:>10} {:>8} {:>7} {:>7} {:>5} | per pass, ms per substep",
            "particles", "solver", "sort", "sub", "iter", "sub/s", "ms/substep", "ns/p/sub", "ms/sim s", "realtime", "ρ med", "ρ max", "B/p"
        );
    }
    println!(
        "{:>9} {:>6} {:>8} {:>4} {:>5.1} {:>7.0} {:>10.3} {:>9.2} {:>10.0} {:>8.4} {:>6.2}% {:>6.2}% {:>5.0} | {} ({})",
        row.particles,
        row.solver,
        row.sort,
        row.substeps,
        row.iterations,
        row.substeps_per_sim_second,
        row.ms_per_substep,
        row.ns_per_particle_substep,
        row.wall_ms_per_sim_second,
        row.realtime,
        100.0 * row.median_density_error,
        100.0 * row.max_density_error,
        row.bytes_per_particle,
        crate::passes_text(&row.passes, 3),
        row.clock
    );
}
