//! Scene loading and the simulation on the GPU or the CPU twin.

use tidepool::gpu::GpuContext;
use tidepool::scene::{preset, Scene, PRESETS};
use tidepool::sim::{Setup, Simulation};

/// A simulation of `setup` on the default adapter, or on the CPU twin with `cpu`.
pub fn start(cpu: bool, setup: &Setup) -> Result<Simulation, String> {
    let e = |e: tidepool::sim::SimError| e.to_string();
    if cpu {
        return Simulation::cpu(setup).map_err(e);
    }
    let ctx =
        GpuContext::native().map_err(|e| format!("{e}; pass --cpu to run on the CPU twin"))?;
    Simulation::gpu(&ctx, setup).map_err(e)
}

/// A preset by name, or a scene JSON file by path.
pub fn load_scene(arg: &str) -> Result<Scene, String> {
    if let Some(scene) = preset(arg) {
        return Ok(scene);
    }
    let text = std::fs::read_to_string(arg).map_err(|e| {
        format!(
            "\"{arg}\" is neither a preset ({}) nor a readable scene file: {e}",
            PRESETS.join(", ")
        )
    })?;
    Scene::from_json(&text).map_err(|e| format!("{arg}: {e}"))
}
