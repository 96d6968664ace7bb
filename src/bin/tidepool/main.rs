//! `tidepool`: runs scenes and benchmarks headless on the default wgpu adapter.

mod bench;
mod engine;
mod render_bench;
mod simulate;
mod switch_bench;

use clap::{Parser, Subcommand};

/// How many frames a benchmark times and how it reports them.
#[derive(clap::Args)]
pub struct Timing {
    /// Frames timed per configuration (after two warm-up frames).
    #[arg(long, default_value_t = 5)]
    frames: u32,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

impl Timing {
    pub fn frames(&self) -> Result<u32, String> {
        if self.frames == 0 {
            return Err("--frames must be at least 1".into());
        }
        Ok(self.frames)
    }

    /// Prints `report` as JSON if asked to; returns whether it did.
    pub fn json(&self, report: &impl serde::Serialize) -> Result<bool, String> {
        if self.json {
            print_json(report)?;
        }
        Ok(self.json)
    }
}

/// Each pass's name and ms to `decimals` places, `, ` between them.
pub fn passes_text(passes: &[(&str, f64)], decimals: usize) -> String {
    let texts: Vec<String> = passes
        .iter()
        .map(|(n, ms)| format!("{n} {ms:.decimals$}"))
        .collect();
    texts.join(", ")
}

pub fn print_json(report: &impl serde::Serialize) -> Result<(), String> {
    let text = serde_json::to_string_pretty(report).map_err(|e| e.to_string())?;
    println!("{text}");
    Ok(())
}

#[derive(Parser)]
#[command(
    name = "tidepool",
    version,
    about = "Real-time SPH fluid: headless runs and benchmarks"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene and write particle state as CSV (`time,id,x,y,z,vx,vy,vz`).
    Simulate(simulate::Args),
    /// Time every solver pass on the GPU at several particle counts.
    Bench(bench::Args),
    /// Time every render pass of every render method offscreen.
    RenderBench(render_bench::Args),
    /// Time a scene switch: the first scene, a new simulation, a restart in place.
    SwitchBench(switch_bench::Args),
}

fn main() {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Bench(args) => bench::run(args),
        Command::RenderBench(args) => render_bench::run(args),
        Command::SwitchBench(args) => switch_bench::run(args),
    };
    if let Err(message) = result {
        eprintln!("error: {message}");
        std::process::exit(2);
    }
}
