use serde::Serialize;
use std::time::Instant;
use tidepool::gpu::GpuContext;
use tidepool::scene::preset;
use tidepool::sim::{Simulation, SortMethod};

const FRAME: f32 = 1.0 / 60.0;

#[derive(clap::Args)]
pub struct Args {
    /// Particle counts, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "16000,64000,256000")]
    particles: Vec<u32>,
    /// counting, bitonic or both.
    #[arg(long, default_value = "both")]
    sort: String,
    #[command(flatten)]
    timing: crate::Timing,
}

#[derive(Serialize)]
struct Row {
    particles: u32,
    sort: &'static str,
    substeps: u32,
    /// "timestamp" when the passes were timed on the GPU, "wall" otherwise.
    clock: &'static str,
    ms_per_substep: f64,
    ns_per_particle_substep: f64,
    bytes_per_particle: f64,
    /// (pass, ms per substep)
    passes: Vec<(&'static str, f64)>,
}

#[derive(Serialize)]
struct Report {
    adapter: String,
    rows: Vec<Row>,
}

pub fn run(args: Args) -> Result<(), String> {
    let sorts = match args.sort.as_str() {
        "both" => vec![SortMethod::Counting, SortMethod::Bitonic],
        s => vec![SortMethod::parse(s).map_err(|e| e.to_string())?],
    };
    if args.particles.is_empty() || args.particles.contains(&0) {
        return Err("--particles needs positive counts, e.g. 16000,64000".into());
    }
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
        for &sort in &sorts {
            let mut scene = preset("dam-break").expect("dam-break is a preset");
            scene.particles = Some(n);
            scene.params.sort = sort;
            let setup = scene.setup().map_err(|e| e.to_string())?;
            let mut solver = Simulation::gpu(&ctx, &setup).map_err(|e| e.to_string())?;
            for _ in 0..2 {
                solver.step(FRAME);
                solver.wait_idle();
            }
            solver.set_profiling(true);
            let (mut wall, mut substeps, mut passes) = (0.0f64, 0u32, vec![0.0f64; 6]);
            let mut names = Vec::new();
            let mut timed = 0u32;
            for _ in 0..frames {
                let start = Instant::now();
                let plan = solver.step(FRAME);
                solver.wait_idle();
                wall += start.elapsed().as_secs_f64() * 1e3;
                substeps += plan.substeps;
                if let Some(t) = solver.timings() {
                    names = t.stages.iter().map(|s| s.0).collect();
                    for (acc, (_, ms)) in passes.iter_mut().zip(&t.stages) {
                        *acc += ms / f64::from(t.substeps);
                    }
                    timed += 1;
                }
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
            let row = Row {
                particles: solver.particle_count(),
                sort: sort.name(),
                substeps: substeps / frames,
                clock,
                ms_per_substep: per_substep,
                ns_per_particle_substep: per_substep * 1e6 / f64::from(solver.particle_count()),
                bytes_per_particle: solver.bytes_per_particle(),
                passes,
            };
            if !args.timing.json {
                print_row(&row, rows.is_empty());
            }
            rows.push(row);
        }
    }
    args.timing.json(&Report { adapter, rows })?;
    Ok(())
}

fn print_row(row: &Row, header: bool) {
    if header {
        println!(
            "{:>9} {:>8} {:>5} {:>10} {:>9} {:>6} | per pass, ms per substep",
            "particles", "sort", "sub", "ms/substep", "ns/p/sub", "B/p"
        );
    }
    let passes: Vec<String> = row
        .passes
        .iter()
        .map(|(n, ms)| format!("{n} {ms:.3}"))
        .collect();
    println!(
        "{:>9} {:>8} {:>5} {:>10.3} {:>9.2} {:>6.0} | {} ({})",
        row.particles,
        row.sort,
        row.substeps,
        row.ms_per_substep,
        row.ns_per_particle_substep,
        row.bytes_per_particle,
        passes.join(", "),
        row.clock
    );
}
