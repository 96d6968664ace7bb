//! `tidepool`: runs scenes and benchmarks headless on the default wgpu adapter.

mod bench;
mod engine;
mod render_bench;
mod simulate;

use clap::{Parser, Subcommand};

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
}

fn main() {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Bench(args) => bench::run(args),
        Command::RenderBench(args) => render_bench::run(args),
    };
    if let Err(message) = result {
        eprintln!("error: {message}");
        std::process::exit(2);
    }
}
