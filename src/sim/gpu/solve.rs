//! PBF's iteration state on the GPU (`shaders/sim/pbf/solve.wgsl`), the indirect arguments
//! its decide pass writes, and the frame's statistics read back without ever stalling a frame:
//! a frame copies them out only while no earlier copy is still on its way.

use crate::gpu::layout::gpu_struct;
use crate::sim::convergence::Solve;

gpu_struct! {
    /// `Solve` in `solve.wgsl` (its atomics as plain words): what the statistics' offsets
    /// below are checked against.
    pub struct SolveState {
        pub sum_lo: u32,
        pub sum_hi: u32,
        pub max_units: u32,
        pub judged: u32,
        pub done: u32,
        pub applied: u32,
        pub capped: u32,
        pub _pad0: u32,
        pub frame_substeps: u32,
        pub frame_iterations: u32,
        pub frame_capped: u32,
        pub _pad1: u32,
        pub last_mean: f32,
        pub last_max: f32,
        pub _pad2: u32,
        pub _pad3: u32,
    }
}
use crate::gpu::PolledReadback;

/// Bytes of `Solve` in `solve.wgsl`.
const STATE_BYTES: u64 = std::mem::size_of::<SolveState>() as u64;
/// Where the frame's statistics start in it, and how many bytes they take.
const FRAME_AT: u64 = std::mem::offset_of!(SolveState, frame_substeps) as u64;
const FRAME_BYTES: u64 = STATE_BYTES - FRAME_AT;
/// Byte offset of the copy's arguments in the indirect buffer.
pub const COPY_ARGS: u64 = 12;

pub struct SolveBuffers {
    pub state: crate::gpu::Buffer,
    pub args: crate::gpu::Buffer,
    readback: PolledReadback,
    latest: Option<Solve>,
}

impl SolveBuffers {
    pub fn new(device: &wgpu::Device) -> Self {
        let state = crate::gpu::storage(device, "pbf solve", STATE_BYTES);
        let args = crate::gpu::Buffer::init(
            device,
            &wgpu::util::BufferInitDescriptor {
                label: Some("pbf iteration dispatch"),
                contents: bytemuck::cast_slice(&[0u32, 1, 1, 0, 1, 1]),
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::INDIRECT,
            },
        );
        let readback = PolledReadback::new(device, "pbf solve readback", FRAME_BYTES);
        Self {
            state,
            args,
            readback,
            latest: None,
        }
    }

    /// Zeroes the frame's statistics before its substeps are submitted.
    pub fn begin_frame(&self, queue: &wgpu::Queue) {
        queue.write_buffer(&self.state, FRAME_AT, &[0; FRAME_BYTES as usize]);
    }

    /// Copies the frame's statistics out at the end of its commands, unless an earlier copy
    /// is still on its way; returns whether it did (then call [`Self::map`] after submitting).
    pub fn end_frame(&mut self, encoder: &mut wgpu::CommandEncoder) -> bool {
        self.collect();
        if !self.readback.idle() {
            return false;
        }
        let readback = self.readback.buffer();
        encoder.copy_buffer_to_buffer(&self.state, FRAME_AT, readback, 0, FRAME_BYTES);
        true
    }

    pub fn map(&self) {
        self.readback.map(..);
    }

    fn collect(&mut self) {
        let solve = self.readback.collect(.., |view| {
            // The frame's part of the state, as the whole struct's tail.
            let mut whole = [0u8; STATE_BYTES as usize];
            whole[FRAME_AT as usize..].copy_from_slice(view);
            let s: SolveState = bytemuck::pod_read_unaligned(&whole);
            Solve {
                substeps: s.frame_substeps,
                iterations: s.frame_iterations,
                capped: s.frame_capped,
                error: [s.last_mean, s.last_max],
            }
        });
        if solve.is_some() {
            self.latest = solve;
        }
    }

    /// The statistics of the latest frame that came back.
    pub fn latest(&mut self) -> Option<Solve> {
        self.collect();
        self.latest.filter(|s| s.substeps > 0)
    }
}
