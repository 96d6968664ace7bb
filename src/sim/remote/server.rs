//! The side that runs the substeps: the CPU twin, fed the commands that arrive.

use super::wire::{Command, Reply};
use crate::sim::backend::{Backend, Substeps};
use crate::sim::cpu::CpuBackend;
use crate::sim::fluid::Fluid;
use crate::sim::params::Params;
use crate::sim::state::{Aabb, InitialState};
use glam::Vec3;

/// The side that runs the substeps: the CPU twin and the commands it is sent, with the
/// parameters last configured and the fluid constants they give at the loaded spacing (as
/// the page's `Simulation` derives them).
pub struct Server {
    backend: CpuBackend,
    params: Params,
    spacing: f32,
    fluid: Fluid,
}

impl Default for Server {
    fn default() -> Self {
        let params = Params::default();
        Self {
            backend: CpuBackend::new(
                &InitialState::at_rest(Vec::new(), Aabb::new(Vec3::ZERO, Vec3::ONE), 1.0),
                0,
            ),
            fluid: Fluid::new(&params, 1.0),
            params,
            spacing: 1.0,
        }
    }
}

impl Server {
    /// Runs one command; a frame answers with its particles. `clock` gives milliseconds.
    pub fn handle(&mut self, command: Command, clock: impl Fn() -> f64) -> Option<Reply> {
        match command {
            Command::Load {
                state, capacity, ..
            } => {
                let _ = self.backend.load(&state, capacity);
                self.spacing = state.spacing;
                self.fluid = Fluid::new(&self.params, self.spacing);
                None
            }
            Command::Append {
                positions,
                velocities,
            } => {
                self.backend.append(&positions, &velocities);
                None
            }
            Command::Obstacles(o) => {
                self.backend.set_obstacles(&o);
                None
            }
            Command::Configure(params) => {
                self.fluid = Fluid::new(&params, self.spacing);
                self.params = params;
                None
            }
            Command::Run {
                dt,
                container,
                pointer,
                substeps,
                epoch,
            } => {
                let start = clock();
                let frame = Substeps {
                    dt,
                    params: &self.params,
                    fluid: self.fluid,
                    container,
                    pointer,
                };
                self.backend.run(&frame, substeps);
                let ms = (clock() - start) as f32;
                let (positions, velocities) = self.backend.positions_velocities();
                Some(Reply {
                    epoch,
                    positions,
                    velocities,
                    ms,
                    threads: rayon::current_num_threads() as u32,
                    solve: self.backend.solve(),
                })
            }
        }
    }
}
