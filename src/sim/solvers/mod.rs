//! The solvers, one folder each: what a substep does after the shared predict, sort and
//! neighbour stages, on the GPU (`gpu.rs`, its WGSL under `shaders/sim/<name>/`) and in the
//! CPU twin (`cpu.rs`), with its step limit and what its pressure reads, behind
//! [`SolverKind`]. [`kind`] is the registry: a new solver is a folder, a variant of
//! [`Solver`] and one line there.

pub mod pbf;
pub mod wcsph;

use super::cpu::neighbours::{Neighbours, Stepped};
use super::params::{Params, Solver};
use crate::gpu::shader::{ComputeEntry, Declared};
use crate::gpu::Cacheable;
use glam::Vec3;

/// One solver: its timed stages, step limit and pressure, its GPU passes and its CPU twin.
pub trait SolverKind: Sync {
    /// Its three timed stages, after the shared predict, sort and neighbours.
    fn stages(&self) -> [&'static str; 3];
    /// The largest stable substep for `params`, s.
    fn max_dt(&self, params: &Params) -> f32;
    /// Whether it iterates to a tolerance, so that a substep reports a [`super::Solve`] and
    /// `iterations` is its cap.
    fn iterates(&self) -> bool;
    /// The pressure of a particle read back of `density` (kg/m³) whose velocity's w held
    /// `kinematic`, Pa.
    fn pressure(&self, model: &PressureModel, density: f32, kinematic: f32) -> f32;
    /// Its compute pipelines, built once per device, the first time it steps there.
    fn pipelines(&self, device: &wgpu::Device) -> Box<dyn GpuPasses>;
    /// The CPU twin of its stages: from the sorted predicted positions in `nb`, the sorted
    /// predicted velocities `vpred` and each particle's last pressure over ρ0.
    fn cpu_step(&self, nb: &Neighbours, ids: &[u32], vpred: &[Vec3], pressure: &[f32]) -> Stepped;
}

/// The solver `solver` names.
pub fn kind(solver: Solver) -> &'static dyn SolverKind {
    match solver {
        Solver::Pbf => &pbf::Pbf,
        Solver::Wcsph => &wcsph::Wcsph,
    }
}

/// How a particle's pressure follows from what a solver keeps of it: the parameters the
/// solvers' [`SolverKind::pressure`] read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressureModel {
    pub(crate) solver: Solver,
    pub(crate) stiffness: f32,
    pub(crate) rest_density: f32,
    pub(crate) tension: f32,
    /// `Fluid::pressure_gain`.
    pub(crate) gain: f32,
}

impl PressureModel {
    /// What a read-back pressure is under `params` (`gain` is `Fluid::pressure_gain`).
    pub fn new(params: &Params, gain: f32) -> Self {
        Self {
            solver: params.solver,
            stiffness: params.stiffness,
            rest_density: params.rest_density,
            tension: params.tension,
            gain,
        }
    }

    /// The pressure of a particle of `density` (kg/m³) whose solver kept `kinematic`, Pa.
    pub fn of(&self, density: f32, kinematic: f32) -> f32 {
        kind(self.solver).pressure(self, density, kinematic)
    }
}

/// Where `solver` stands in [`Solver::ALL`], which orders every per-solver list.
pub fn index(solver: Solver) -> usize {
    Solver::ALL
        .iter()
        .position(|s| *s == solver)
        .unwrap_or_default()
}

/// A solver's pipelines on one device.
pub trait GpuPasses: Cacheable {
    /// Its bind groups for the substep that starts from set `c` of `b`.
    fn bind(&self, device: &wgpu::Device, c: usize, b: &Buffers<'_>) -> Box<dyn BoundPasses>;
}

/// A solver's bind groups for one parity, with its pipelines.
pub trait BoundPasses: Cacheable {
    /// Records its stage `stage` (0 to 2) of one substep into `pass`.
    fn encode(&self, stage: usize, pass: &mut wgpu::ComputePass<'_>, run: &Run<'_>);
}

/// What a substep's encoding knows: workgroups over the particles, the parameters, and the
/// indirect arguments PBF's decide pass writes.
pub struct Run<'a> {
    pub workgroups: u32,
    pub params: &'a Params,
    pub args: &'a wgpu::Buffer,
}

/// Everything the passes bind.
pub struct Buffers<'a> {
    pub uniforms: &'a wgpu::Buffer,
    pub obstacles: &'a wgpu::Buffer,
    pub pos: &'a [crate::gpu::Buffer; 2],
    pub vel: &'a [crate::gpu::Buffer; 2],
    /// Twice the capacity: PBF's third position buffer, then its vorticities and normals.
    pub scratch: &'a wgpu::Buffer,
    pub density: &'a wgpu::Buffer,
    /// Each particle's neighbours, `(MAX_NEIGHBOURS + 1) × capacity` entries.
    pub list: &'a wgpu::Buffer,
    pub recovered: &'a wgpu::Buffer,
    /// The grid's start offsets, the sort's keys and order.
    pub offsets: &'a wgpu::Buffer,
    pub keys: &'a wgpu::Buffer,
    pub order: &'a wgpu::Buffer,
    /// PBF's iteration state (`pbf/solve.wgsl`) and its indirect dispatch arguments.
    pub solve: &'a wgpu::Buffer,
    pub args: &'a wgpu::Buffer,
    /// The boundary model's octant table and adhesion profile.
    pub table: &'a wgpu::Buffer,
}

impl<'a> Buffers<'a> {
    /// The buffers that are the same in every pass, by the names the WGSL gives them.
    fn common(&self) -> [(&'static str, &'a wgpu::Buffer); 11] {
        [
            ("params", self.uniforms),
            ("obstacles", self.obstacles),
            ("density", self.density),
            ("list", self.list),
            ("recovered", self.recovered),
            ("offsets", self.offsets),
            ("keys", self.keys),
            ("order", self.order),
            ("solve", self.solve),
            ("args", self.args),
            ("boundary_table", self.table),
        ]
    }

    /// The bind group of `pipeline`, made from `entry`: `own`, what is particular to the
    /// pass (the positions and velocities it moves between, which swap with the parity and
    /// the iteration), and the [`Self::common`] buffer of every other binding it declares.
    pub fn bind(
        &self,
        device: &wgpu::Device,
        entry: &ComputeEntry,
        pipeline: &wgpu::ComputePipeline,
        own: &[(&'static str, &'a wgpu::Buffer)],
    ) -> wgpu::BindGroup {
        let mut named = own.to_vec();
        named.extend(
            self.common()
                .into_iter()
                .filter(|(name, _)| entry.declares(name)),
        );
        entry.bind(device, pipeline, &named)
    }
}
