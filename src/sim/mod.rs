//! The SPH solvers: parameters, the grid, the [`Simulation`] and its two backends (the
//! GPU passes and their CPU twin).

mod backend;
pub mod boundary;
pub mod constants;
mod convergence;
pub mod cpu;
pub mod emitter;
mod error;
pub mod fluid;
pub mod gpu;
pub mod grid;
pub mod kernels;
pub mod layout;
pub mod params;
pub mod pick;
pub mod probe;
pub mod remote;
mod setup;
pub mod shaders;
mod simulation;
pub mod solvers;
pub mod state;
mod state_readback;
mod step;
pub mod timing;

pub use backend::{Backend, NeighbourLists, ParticleBuffers, PendingState, Substeps};
pub use convergence::Solve;
pub use error::SimError;
pub use params::{Params, Solver, SortMethod};
pub use pick::{PendingPick, Ray};
pub use setup::{
    check_container, check_obstacles, smoothing_range, H_OVER_SPACING, MAX_COORDINATE,
    MAX_PARTICLES,
};
pub use simulation::{Setup, Simulation};
pub use state::{Aabb, InitialState, MovingWall, Obstacle, Particle, ParticleState, Pointer};
pub use step::StepPlan;
