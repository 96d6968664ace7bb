//! Exclusive prefix sum of a `u32` buffer in place, on the GPU: the counting sort's cell
//! offsets and the marching-cubes triangle offsets.

use crate::gpu::{dispatch, groups, storage, uniform};
use crate::sim::constants::{SCAN_BLOCK, WORKGROUP_SIZE};
use crate::sim::layout::ScanParams;
use crate::sim::shaders::{self, SCAN_ADD, SCAN_BLOCKS};

pub struct ScanPipelines {
    scan_blocks: wgpu::ComputePipeline,
    add_block_sums: wgpu::ComputePipeline,
}

impl ScanPipelines {
    pub fn new(device: &wgpu::Device) -> Self {
        let scan = shaders::SCAN.create(device);
        Self {
            scan_blocks: SCAN_BLOCKS.pipeline_of(device, &scan),
            add_block_sums: SCAN_ADD.pipeline_of(device, &scan),
        }
    }
}

/// The scan of one buffer's first `len` elements, level by level.
pub struct Scan {
    /// Per level: element count, scan bind group, add bind group.
    levels: Vec<(u32, wgpu::BindGroup, wgpu::BindGroup)>,
    _buffers: Vec<crate::gpu::Buffer>,
}

impl Scan {
    pub fn new(device: &wgpu::Device, p: &ScanPipelines, data: &wgpu::Buffer, len: u32) -> Self {
        let mut levels = Vec::new();
        let mut buffers: Vec<crate::gpu::Buffer> = Vec::new();
        let mut level_len = len;
        loop {
            let blocks = level_len.div_ceil(SCAN_BLOCK);
            let sums = storage(device, "scan block sums", u64::from(blocks) * 4);
            let params = uniform(
                device,
                "scan params",
                &ScanParams {
                    len: level_len,
                    ..Default::default()
                },
            );
            let level_data = buffers.last().map_or(data, |b| b);
            let scan_bg = SCAN_BLOCKS.bind(
                device,
                &p.scan_blocks,
                &[
                    ("scan", &params),
                    ("data", level_data),
                    ("block_sums", &sums),
                ],
            );
            let add_bg = SCAN_ADD.bind(
                device,
                &p.add_block_sums,
                &[
                    ("scan", &params),
                    ("data", level_data),
                    ("scanned_sums", &sums),
                ],
            );
            levels.push((level_len, scan_bg, add_bg));
            buffers.push(params);
            buffers.push(sums);
            if blocks == 1 {
                break;
            }
            level_len = blocks;
        }
        Self {
            levels,
            _buffers: buffers,
        }
    }

    pub fn encode(&self, p: &ScanPipelines, pass: &mut wgpu::ComputePass<'_>) {
        for (len, scan_bg, _) in &self.levels {
            dispatch(pass, &p.scan_blocks, scan_bg, len.div_ceil(SCAN_BLOCK));
        }
        // The top level fits one block and is complete; fold each level's sums back down.
        for (len, _, add_bg) in self.levels.iter().rev().skip(1) {
            dispatch(
                pass,
                &p.add_block_sums,
                add_bg,
                groups(*len, WORKGROUP_SIZE),
            );
        }
    }
}
