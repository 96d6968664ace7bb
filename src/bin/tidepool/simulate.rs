use crate::engine::{load_scene, start};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;

/// Wall-clock frame the CLI advances per step, s; substeps follow from the CFL plan.
const FRAME: f32 = 1.0 / 60.0;

#[derive(clap::Args)]
pub struct Args {
    /// A preset (dam-break, pool) or a scene JSON file.
    #[arg(long)]
    scene: String,
    /// Fill the scene's fluid with about this many particles.
    #[arg(long)]
    particles: Option<u32>,
    /// Simulated seconds to run.
    #[arg(long, default_value_t = 2.0)]
    seconds: f64,
    /// Write the particles every this many simulated seconds.
    #[arg(long, default_value_t = 0.1)]
    every: f64,
    /// CSV output file (a `.json` sidecar with the scene and parameters goes beside it);
    /// without it the CSV goes to stdout after a `#` line holding that JSON.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Run on the CPU twin instead of the GPU.
    #[arg(long)]
    cpu: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    if !(args.seconds.is_finite() && args.seconds > 0.0 && args.seconds <= 1e5) {
        return Err(format!(
            "--seconds must be between 0 and 100000, got {}",
            args.seconds
        ));
    }
    if !(args.every.is_finite() && args.every > 0.0) {
        return Err(format!(
            "--every must be a positive number of seconds, got {}",
            args.every
        ));
    }
    let mut scene = load_scene(&args.scene)?;
    if let Some(n) = args.particles {
        scene.particles = Some(n);
    }
    let setup = scene.setup().map_err(|e| e.to_string())?;
    let (state, params) = (&setup.state, &setup.params);
    let mut sim = start(args.cpu, &setup)?;
    let adapter = sim.describe();
    eprintln!("tidepool: {} particles on {adapter}", state.len());
    let plan = params.plan(FRAME);
    let meta = json!({
        "scene": scene,
        "resolved": { "spacing": state.spacing, "particles": state.len(), "params": params },
        "adapter": adapter,
        "frame_seconds": FRAME,
        "substeps_per_frame": plan.substeps,
        "dt": plan.dt,
        "columns": ["time", "id", "x", "y", "z", "vx", "vy", "vz"],
    });

    let mut out: Box<dyn Write> = match &args.out {
        Some(path) => {
            let sidecar = path.with_extension("json");
            std::fs::write(
                &sidecar,
                serde_json::to_string_pretty(&meta).unwrap_or_default(),
            )
            .map_err(|e| format!("cannot write {}: {e}", sidecar.display()))?;
            let file = std::fs::File::create(path)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            Box::new(std::io::BufWriter::new(file))
        }
        None => {
            let mut stdout = Box::new(std::io::BufWriter::new(std::io::stdout()));
            writeln!(stdout, "# {meta}").map_err(|e| e.to_string())?;
            stdout
        }
    };
    let io = |e: std::io::Error| format!("writing the CSV failed: {e}");
    writeln!(out, "time,id,x,y,z,vx,vy,vz").map_err(io)?;

    let bar = ProgressBar::new((args.seconds * 1000.0) as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {msg} [{elapsed_precise}, eta {eta}]")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut next = 0.0;
    loop {
        let t = sim.time();
        if t + 1e-9 >= next {
            let s = pollster::block_on(sim.read_state()).map_err(|e| e.to_string())?;
            for p in s.by_id() {
                let (x, v) = (p.position, p.velocity);
                writeln!(
                    out,
                    "{t:.6},{},{},{},{},{},{},{}",
                    p.id, x.x, x.y, x.z, v.x, v.y, v.z
                )
                .map_err(io)?;
            }
            if s.recovered > 0 {
                bar.println(format!(
                    "warning: {} particles went non-finite and were reset",
                    s.recovered
                ));
            }
            next += args.every;
        }
        if t >= args.seconds - 1e-9 {
            break;
        }
        let plan = sim.step(FRAME);
        bar.set_position((sim.time() * 1000.0) as u64);
        bar.set_message(format!(
            "t = {:.3} s, {} substeps of {:.2e} s",
            sim.time(),
            plan.substeps,
            plan.dt
        ));
    }
    out.flush().map_err(io)?;
    bar.finish_and_clear();
    eprintln!("tidepool: simulated {:.3} s", sim.time());
    Ok(())
}
