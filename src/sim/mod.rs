//! The SPH solver: parameters, hashed grid, GPU sort and passes, and the CPU twin.

pub mod constants;
pub mod cpu;
pub mod emitter;
mod error;
pub mod gpu_util;
pub mod grid;
pub mod kernels;
pub mod layout;
pub mod params;
pub mod pick;
mod setup;
mod solver;
pub mod sort;
pub mod state;
pub mod timing;

pub use cpu::CpuSolver;
pub use error::SimError;
pub use params::{ParamError, Params, SortMethod, StepPlan};
pub use pick::Ray;
pub use setup::{check_container, check_obstacles, H_OVER_SPACING, MAX_COORDINATE, MAX_PARTICLES};
pub use solver::{Solver, StateReadback};
pub use state::{Aabb, InitialState, MovingWall, Obstacle, Particle, ParticleState, Pointer};
pub use timing::PassTimings;
