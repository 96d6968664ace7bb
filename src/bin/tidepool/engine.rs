//! The GPU solver or the CPU twin behind one interface, and scene loading.

use tidepool::gpu::GpuContext;
use tidepool::scene::{preset, Scene, PRESETS};
use tidepool::sim::emitter::Nozzles;
use tidepool::sim::{CpuSolver, InitialState, Params, ParticleState, Solver, StepPlan};

pub enum Solvers {
    Gpu(Box<Solver>),
    Cpu(Box<CpuSolver>),
}

/// A solver with the scene's obstacles, moving wall and emitters.
pub struct Engine {
    solver: Solvers,
    nozzles: Nozzles,
    spacing: f32,
}

impl Engine {
    pub fn new(
        cpu: bool,
        scene: &Scene,
        state: &InitialState,
        params: &Params,
    ) -> Result<(Self, String), String> {
        let capacity = scene.capacity(state.len());
        let e = |e: tidepool::sim::SimError| e.to_string();
        let (solver, adapter) = if cpu {
            let threads = rayon::current_num_threads();
            let mut s = CpuSolver::with_capacity(state, params, capacity).map_err(e)?;
            s.set_obstacles(&scene.obstacles).map_err(e)?;
            s.set_moving_wall(scene.moving_wall).map_err(e)?;
            (
                Solvers::Cpu(Box::new(s)),
                format!("CPU twin ({threads} threads)"),
            )
        } else {
            let ctx = GpuContext::native()
                .map_err(|e| format!("{e}; pass --cpu to run on the CPU twin"))?;
            let mut s = Solver::with_capacity(&ctx, state, params, capacity).map_err(e)?;
            s.set_obstacles(&scene.obstacles).map_err(e)?;
            s.set_moving_wall(scene.moving_wall).map_err(e)?;
            (Solvers::Gpu(Box::new(s)), ctx.adapter_name())
        };
        let engine = Self {
            solver,
            nozzles: Nozzles::new(&scene.emitters, state.spacing),
            spacing: state.spacing,
        };
        Ok((engine, adapter))
    }

    pub fn step(&mut self, frame_seconds: f32) -> StepPlan {
        let plan = match &mut self.solver {
            Solvers::Gpu(s) => s.step(frame_seconds),
            Solvers::Cpu(s) => s.step(frame_seconds),
        };
        let dt = f64::from(plan.dt) * f64::from(plan.substeps);
        let (p, v) = self.nozzles.spawn(dt, self.spacing);
        match &mut self.solver {
            Solvers::Gpu(s) => s.emit(&p, &v),
            Solvers::Cpu(s) => s.emit(&p, &v),
        };
        plan
    }

    pub fn time(&self) -> f64 {
        match &self.solver {
            Solvers::Gpu(s) => s.time(),
            Solvers::Cpu(s) => s.time(),
        }
    }

    pub fn state(&self) -> Result<ParticleState, String> {
        match &self.solver {
            Solvers::Gpu(s) => pollster::block_on(s.read_state()).map_err(|e| e.to_string()),
            Solvers::Cpu(s) => Ok(s.state()),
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
