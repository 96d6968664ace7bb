//! What runs the substeps: the GPU solver or its CPU twin. Both implement [`Backend`]; the
//! [`super::Simulation`] in front of them owns the parameters, the tank, obstacles, wall
//! motion, emitters and the tool, checks every change once, and hands each frame's
//! substeps to whichever backend it has.

use super::convergence::Solve;
use super::error::SimError;
use super::fluid::Fluid;
use super::params::Params;
use super::pick::{PendingPick, Ray};
use super::state::{Aabb, InitialState, Obstacle, ParticleState, Pointer};
use crate::gpu::PassTimings;
use glam::Vec3;

/// What every substep of one frame needs, whoever runs it.
#[derive(Clone, Copy, Debug)]
pub struct Substeps<'a> {
    pub dt: f32,
    pub params: &'a Params,
    pub fluid: Fluid,
    pub container: Aabb,
    pub pointer: Option<Pointer>,
}

pub trait Backend {
    /// What runs the substeps, in words: the adapter, or the CPU and its threads.
    fn describe(&self) -> String;
    fn particle_count(&self) -> u32;
    /// Most particles it holds without new buffers.
    fn capacity(&self) -> u32;
    /// Replaces every particle with `state`, in room for `capacity`; what it holds is
    /// reused when that is enough and not more than twice that. The caller has checked the
    /// state.
    fn load(&mut self, state: &InitialState, capacity: usize) -> Result<(), SimError>;
    /// Adds particles after the live ones; the caller has checked that they are finite and
    /// fit.
    fn append(&mut self, positions: &[Vec3], velocities: &[Vec3]);
    /// The static obstacles, already checked.
    fn set_obstacles(&mut self, obstacles: &[Obstacle]);
    /// Newly accepted parameters (the GPU makes the chosen sort's buffers).
    fn configure(&mut self, params: &Params);
    fn run(&mut self, frame: &Substeps<'_>, substeps: u32);
    /// Starts copying the particles back; never per frame.
    fn read(&self) -> PendingState;
    /// Where `ray` first enters a particle sphere of `radius`.
    fn pick(&self, ray: Ray, radius: f32) -> PendingPick;
    /// Memory it holds per particle, bytes.
    fn bytes_per_particle(&self) -> f64;
    /// How many times it has allocated particle storage: loads that fit reuse it.
    fn allocations(&self) -> u32;
    /// Its particle buffers, for a renderer on the same device.
    fn gpu_buffers(&self) -> Option<ParticleBuffers<'_>> {
        None
    }
    fn has_timestamps(&self) -> bool {
        false
    }
    /// Records per-pass GPU time on frames where no earlier readback is pending.
    fn set_profiling(&mut self, _on: bool) {}
    /// The latest per-pass timings, summed over one frame's substeps.
    fn timings(&mut self) -> Option<PassTimings> {
        None
    }
    /// Blocks until submitted work is done (native GPU).
    fn wait_idle(&self) {}
    /// Whether it can take the next frame: a backend elsewhere is still running the last.
    fn ready(&mut self) -> bool {
        true
    }
    /// The particles' positions in memory here, for a renderer without this GPU.
    fn host_positions(&self) -> Option<&[Vec3]> {
        None
    }
    /// Wall milliseconds the last frame's substeps took, where it measures them itself.
    fn step_ms(&self) -> Option<f32> {
        None
    }
    /// Why it stopped working, once it has (a worker that failed).
    fn failure(&self) -> Option<String> {
        None
    }
    /// Something the user should hear about how it runs (a worker left on one thread), once.
    fn take_notice(&mut self) -> Option<String> {
        None
    }
    /// What PBF's iterations did over the latest frame it knows of (the GPU's come back a
    /// frame or two late); none for WCSPH.
    fn solve(&mut self) -> Option<Solve> {
        None
    }
}

/// The GPU solver's two ping-pong sets of positions (`vec4<f32>`, id in `w`) and velocities,
/// and which set holds the current state: a renderer binds both once and picks one per
/// frame.
#[derive(Clone, Copy, Debug)]
pub struct ParticleBuffers<'a> {
    pub positions: [&'a wgpu::Buffer; 2],
    pub velocities: [&'a wgpu::Buffer; 2],
    pub current: usize,
    /// The solver's neighbour lists of the current particles, where it has them.
    pub neighbours: Option<NeighbourLists<'a>>,
}

/// Each particle's neighbours as the solver's last substep listed them
/// (`shaders/sim/neighbour_list.wgsl`: entry 0 at `i` the count, entry k at
/// `k·list_stride + i` the k-th), for the particles it listed: indices below the uniforms'
/// `particle_count`, in the order the current positions hold them.
#[derive(Clone, Copy, Debug)]
pub struct NeighbourLists<'a> {
    /// The solver's uniforms (`SimParams`): `particle_count`, `list_stride`, `h`.
    pub params: &'a wgpu::Buffer,
    pub list: &'a wgpu::Buffer,
    /// The grid the lists were walked on: key k owns sorted slots `offsets[k]..offsets[k + 1]`
    /// (`SimParams`' `grid_origin`, `grid_dims`).
    pub offsets: &'a wgpu::Buffer,
}

impl<'a> ParticleBuffers<'a> {
    /// One set only, for a caller with fixed particles.
    pub fn one(positions: &'a wgpu::Buffer, velocities: &'a wgpu::Buffer) -> Self {
        Self {
            positions: [positions; 2],
            velocities: [velocities; 2],
            current: 0,
            neighbours: None,
        }
    }
}

/// Particles on their way back from a backend.
pub enum PendingState {
    Gpu(super::state_readback::StateReadback),
    Ready(ParticleState),
}

impl PendingState {
    pub async fn finish(self) -> Result<ParticleState, SimError> {
        match self {
            PendingState::Gpu(r) => r.finish().await,
            PendingState::Ready(s) => Ok(s),
        }
    }
}
