//! The GPU solver or the CPU twin behind one interface, and scene loading.

use tidepool::gpu::GpuContext;
use tidepool::scene::{preset, Scene, PRESETS};
use tidepool::sim::{CpuSolver, InitialState, Params, ParticleState, Solver, StepPlan};

pub enum Engine {
    Gpu(Box<Solver>),
    Cpu(Box<CpuSolver>),
}

impl Engine {
    pub fn new(cpu: bool, state: &InitialState, params: &Params) -> Result<(Self, String), String> {
        if cpu {
            let threads = rayon::current_num_threads();
            let solver = CpuSolver::new(state, params).map_err(|e| e.to_string())?;
            return Ok((
                Engine::Cpu(Box::new(solver)),
                format!("CPU twin ({threads} threads)"),
            ));
        }
        let ctx =
            GpuContext::native().map_err(|e| format!("{e}; pass --cpu to run on the CPU twin"))?;
        let solver = Solver::new(&ctx, state, params).map_err(|e| e.to_string())?;
        Ok((Engine::Gpu(Box::new(solver)), ctx.adapter_name()))
    }

    pub fn step(&mut self, frame_seconds: f32) -> StepPlan {
        match self {
            Engine::Gpu(s) => s.step(frame_seconds),
            Engine::Cpu(s) => s.step(frame_seconds),
        }
    }

    pub fn time(&self) -> f64 {
        match self {
            Engine::Gpu(s) => s.time(),
            Engine::Cpu(s) => s.time(),
        }
    }

    pub fn state(&self) -> Result<ParticleState, String> {
        match self {
            Engine::Gpu(s) => pollster::block_on(s.read_state()).map_err(|e| e.to_string()),
            Engine::Cpu(s) => Ok(s.state()),
        }
    }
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
