use crate::engine::{load_scene, start};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;
use tidepool::sim::probe::{Gauges, Probe};
use tidepool::sim::Simulation;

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
    /// A gauge read every frame: `height:x,z` (the water's free surface over that point of
    /// the floor, m) or `pressure:x,y,z` (Pa). Repeatable.
    #[arg(long = "probe", value_name = "KIND:COORDS")]
    probes: Vec<String>,
    /// Where the gauges' CSV goes (a `time` column, then one per probe); default: beside
    /// `--out`, as `<out>-probes.csv`.
    #[arg(long = "probes", value_name = "FILE")]
    probes_out: Option<PathBuf>,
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
    let probes = args
        .probes
        .iter()
        .map(|p| Probe::parse(p))
        .collect::<Result<Vec<_>, _>>()?;
    for p in &probes {
        p.check(&state.container)?;
    }
    let mut sim = start(args.cpu, &setup)?;
    let adapter = sim.describe();
    eprintln!("tidepool: {} particles on {adapter}", state.len());
    let mut gauges = match (&probes[..], &args.probes_out, &args.out) {
        ([], _, _) => None,
        (_, Some(path), _) => Some(GaugeLog::create(path, &probes)?),
        (_, None, Some(out)) => {
            let stem = out.file_stem().and_then(|s| s.to_str()).unwrap_or("out");
            Some(GaugeLog::create(
                &out.with_file_name(format!("{stem}-probes.csv")),
                &probes,
            )?)
        }
        (_, None, None) => {
            return Err("--probe needs --probes FILE (or --out, beside which it goes)".into())
        }
    };
    let plan = params.plan(FRAME);
    let meta = json!({
        "scene": scene,
        "resolved": { "spacing": state.spacing, "particles": state.len(), "params": params },
        "adapter": adapter,
        "frame_seconds": FRAME,
        "substeps_per_frame": plan.substeps,
        "dt": plan.dt,
        "columns": ["time", "id", "x", "y", "z", "vx", "vy", "vz", "rho", "p"],
        "probes": probes.iter().map(Probe::name).collect::<Vec<_>>(),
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
    writeln!(out, "time,id,x,y,z,vx,vy,vz,rho,p").map_err(io)?;

    let bar = ProgressBar::new((args.seconds * 1000.0) as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {msg} [{elapsed_precise}, eta {eta}]")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut next = 0.0;
    loop {
        let t = sim.time();
        let write_state = t + 1e-9 >= next;
        if write_state || gauges.is_some() {
            let s = pollster::block_on(sim.read_state()).map_err(|e| e.to_string())?;
            if let Some(g) = gauges.as_mut() {
                g.write(t, &sim, &s, &probes)?;
            }
            if write_state {
                for p in s.by_id() {
                    let (x, v) = (p.position, p.velocity);
                    writeln!(
                        out,
                        "{t:.6},{},{},{},{},{},{},{},{},{}",
                        p.id, x.x, x.y, x.z, v.x, v.y, v.z, p.density, p.pressure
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
        }
        if t >= args.seconds - 1e-9 {
            break;
        }
        step(&mut sim, &bar);
    }
    out.flush().map_err(io)?;
    if let Some(g) = gauges.as_mut() {
        g.flush()?;
    }
    bar.finish_and_clear();
    eprintln!("tidepool: simulated {:.3} s", sim.time());
    Ok(())
}

/// One frame, its progress shown.
fn step(sim: &mut Simulation, bar: &ProgressBar) {
    let plan = sim.step(FRAME);
    bar.set_position((sim.time() * 1000.0) as u64);
    let solve = sim
        .solve()
        .map(|s| format!(", {:.1} iterations", s.mean_iterations()))
        .unwrap_or_default();
    bar.set_message(format!(
        "t = {:.3} s, {} substeps of {:.2e} s{solve}",
        sim.time(),
        plan.substeps,
        plan.dt
    ));
}

/// The gauges' CSV: a row per frame.
struct GaugeLog {
    out: std::io::BufWriter<std::fs::File>,
    path: PathBuf,
}

impl GaugeLog {
    fn create(path: &std::path::Path, probes: &[Probe]) -> Result<Self, String> {
        let file = std::fs::File::create(path)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        let mut log = Self {
            out: std::io::BufWriter::new(file),
            path: path.to_path_buf(),
        };
        let names: Vec<String> = probes.iter().map(Probe::name).collect();
        log.line(&format!("time,{}", names.join(",")))?;
        Ok(log)
    }

    fn line(&mut self, text: &str) -> Result<(), String> {
        writeln!(self.out, "{text}")
            .map_err(|e| format!("writing {} failed: {e}", self.path.display()))
    }

    fn write(
        &mut self,
        t: f64,
        sim: &Simulation,
        state: &tidepool::sim::ParticleState,
        probes: &[Probe],
    ) -> Result<(), String> {
        let readings = Gauges::new(sim.water(), state).read(probes);
        let cells: Vec<String> = readings.iter().map(|r| format!("{r}")).collect();
        self.line(&format!("{t:.6},{}", cells.join(",")))
    }

    fn flush(&mut self) -> Result<(), String> {
        self.out
            .flush()
            .map_err(|e| format!("writing {} failed: {e}", self.path.display()))
    }
}
