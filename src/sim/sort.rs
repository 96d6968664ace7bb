//! GPU sorts of cell keys into the neighbour structure: `order` (sorted slot → original
//! index) and `offsets` (key k owns sorted slots `offsets[k]..offsets[k + 1]`). Counting sort
//! and bitonic sort produce the same structure and can be swapped between substeps.

use super::constants::{SCAN_BLOCK, WORKGROUP_SIZE};
use super::gpu_util::{bind, dispatch, groups, pipeline, storage, uniform};
use super::layout::{BitonicParams, ScanParams, SortParams};
use super::params::SortMethod;
use crate::shaders;

/// Keys in, neighbour structure out, for up to a fixed key count and a fixed table size.
pub struct GpuSort {
    /// Keys sorted now.
    pub count: u32,
    /// Keys the buffers hold.
    pub capacity: u32,
    pub table_size: u32,
    /// One key per item, `< table_size`; written by the caller (the predict pass).
    pub keys: wgpu::Buffer,
    pub order: wgpu::Buffer,
    /// `table_size + 1` start indices.
    pub offsets: wgpu::Buffer,
    params: wgpu::Buffer,
    counting: CountingSort,
    bitonic: Option<BitonicSort>,
}

struct CountingSort {
    clear: (wgpu::ComputePipeline, wgpu::BindGroup),
    histogram: (wgpu::ComputePipeline, wgpu::BindGroup),
    scatter: (wgpu::ComputePipeline, wgpu::BindGroup),
    scan: Scan,
    _rank: wgpu::Buffer,
}

/// Exclusive scan of `offsets` in place, level by level.
struct Scan {
    scan_blocks: wgpu::ComputePipeline,
    add_block_sums: wgpu::ComputePipeline,
    /// Per level: element count, scan bind group, add bind group.
    levels: Vec<(u32, wgpu::BindGroup, wgpu::BindGroup)>,
    _buffers: Vec<wgpu::Buffer>,
}

struct BitonicSort {
    init: (wgpu::ComputePipeline, wgpu::BindGroup),
    compare: wgpu::ComputePipeline,
    stages: Vec<wgpu::BindGroup>,
    finish: (wgpu::ComputePipeline, wgpu::BindGroup),
    padded: u32,
    _buffers: [wgpu::Buffer; 2],
}

impl GpuSort {
    /// Room for `count` keys; [`Self::set_count`] may lower the number sorted later.
    pub fn new(device: &wgpu::Device, count: u32, table_size: u32) -> Self {
        let keys = storage(device, "keys", u64::from(count) * 4);
        let order = storage(device, "order", u64::from(count) * 4);
        let offsets = storage(device, "offsets", u64::from(table_size + 1) * 4);
        let params = uniform(
            device,
            "sort params",
            &SortParams {
                count,
                table_size,
                padded: count.next_power_of_two(),
                _pad0: 0,
            },
        );
        let counting =
            CountingSort::new(device, &params, &keys, &order, &offsets, count, table_size);
        Self {
            count,
            capacity: count,
            table_size,
            keys,
            order,
            offsets,
            params,
            counting,
            bitonic: None,
        }
    }

    /// Bytes of GPU memory per item the sort holds now: keys, order, the start table, the
    /// counting sort's ranks and scan sums, and the bitonic pairs once bitonic was chosen.
    pub fn bytes_per_item(&self) -> f64 {
        let n = f64::from(self.capacity);
        let table = f64::from(self.table_size + 1) * 4.0;
        let counting = n * 4.0 + table / f64::from(SCAN_BLOCK) * 1.01;
        let bitonic = if self.bitonic.is_some() {
            f64::from(self.capacity.next_power_of_two()) * 8.0
        } else {
            0.0
        };
        (n * 8.0 + table + counting + bitonic) / n
    }

    /// Sorts only the first `count` keys from now on (at most the capacity it was made with).
    pub fn set_count(&mut self, queue: &wgpu::Queue, count: u32) {
        self.count = count.min(self.capacity);
        let params = SortParams {
            count: self.count,
            table_size: self.table_size,
            padded: self.capacity.next_power_of_two(),
            _pad0: 0,
        };
        queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
    }

    /// Creates the bitonic sort's buffers the first time it is chosen.
    pub fn prepare(&mut self, device: &wgpu::Device, method: SortMethod) {
        if method == SortMethod::Bitonic && self.bitonic.is_none() {
            self.bitonic = Some(BitonicSort::new(device, self));
        }
    }

    /// Records the sort into `pass`; [`Self::prepare`] must have seen `method`.
    pub fn encode(&self, pass: &mut wgpu::ComputePass<'_>, method: SortMethod) {
        match method {
            SortMethod::Counting => self.counting.encode(pass, self.count, self.table_size),
            SortMethod::Bitonic => self
                .bitonic
                .as_ref()
                .expect("GpuSort::prepare was not called for bitonic sort")
                .encode(pass, self.count, self.table_size),
        }
    }
}

impl CountingSort {
    fn new(
        device: &wgpu::Device,
        params: &wgpu::Buffer,
        keys: &wgpu::Buffer,
        order: &wgpu::Buffer,
        offsets: &wgpu::Buffer,
        count: u32,
        table_size: u32,
    ) -> Self {
        let module = shaders::COUNTING_SORT.create(device);
        let rank = storage(device, "rank", u64::from(count) * 4);
        let clear = pipeline(device, &module, "clear");
        let histogram = pipeline(device, &module, "histogram");
        let scatter = pipeline(device, &module, "scatter");
        let clear_bg = bind(device, &clear, &[(0, params), (2, offsets)]);
        let histogram_bg = bind(
            device,
            &histogram,
            &[(0, params), (1, keys), (2, offsets), (3, &rank)],
        );
        let scatter_bg = bind(
            device,
            &scatter,
            &[(0, params), (1, keys), (3, &rank), (4, offsets), (5, order)],
        );
        Self {
            clear: (clear, clear_bg),
            histogram: (histogram, histogram_bg),
            scatter: (scatter, scatter_bg),
            scan: Scan::new(device, offsets, table_size + 1),
            _rank: rank,
        }
    }

    fn encode(&self, pass: &mut wgpu::ComputePass<'_>, count: u32, table_size: u32) {
        dispatch(
            pass,
            &self.clear.0,
            &self.clear.1,
            groups(table_size + 1, WORKGROUP_SIZE),
        );
        dispatch(
            pass,
            &self.histogram.0,
            &self.histogram.1,
            groups(count, WORKGROUP_SIZE),
        );
        self.scan.encode(pass);
        dispatch(
            pass,
            &self.scatter.0,
            &self.scatter.1,
            groups(count, WORKGROUP_SIZE),
        );
    }
}

impl Scan {
    fn new(device: &wgpu::Device, data: &wgpu::Buffer, len: u32) -> Self {
        let module = shaders::SCAN.create(device);
        let scan_blocks = pipeline(device, &module, "scan_blocks");
        let add_block_sums = pipeline(device, &module, "add_block_sums");
        let mut levels = Vec::new();
        let mut buffers: Vec<wgpu::Buffer> = Vec::new();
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
            let level_data = buffers.last().unwrap_or(data);
            let scan_bg = bind(
                device,
                &scan_blocks,
                &[(0, &params), (1, level_data), (2, &sums)],
            );
            let add_bg = bind(
                device,
                &add_block_sums,
                &[(0, &params), (1, level_data), (3, &sums)],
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
            scan_blocks,
            add_block_sums,
            levels,
            _buffers: buffers,
        }
    }

    fn encode(&self, pass: &mut wgpu::ComputePass<'_>) {
        for (len, scan_bg, _) in &self.levels {
            dispatch(pass, &self.scan_blocks, scan_bg, len.div_ceil(SCAN_BLOCK));
        }
        // The top level fits one block and is complete; fold each level's sums back down.
        for (len, _, add_bg) in self.levels.iter().rev().skip(1) {
            dispatch(
                pass,
                &self.add_block_sums,
                add_bg,
                groups(*len, WORKGROUP_SIZE),
            );
        }
    }
}

impl BitonicSort {
    fn new(device: &wgpu::Device, sort: &GpuSort) -> Self {
        let module = shaders::BITONIC_SORT.create(device);
        let padded = sort.capacity.next_power_of_two();
        let pairs = storage(device, "bitonic pairs", u64::from(padded) * 8);
        let init = pipeline(device, &module, "init");
        let compare = pipeline(device, &module, "compare_exchange");
        let finish = pipeline(device, &module, "finish");
        let init_bg = bind(
            device,
            &init,
            &[(1, &pairs), (2, &sort.params), (3, &sort.keys)],
        );
        let finish_bg = bind(
            device,
            &finish,
            &[
                (1, &pairs),
                (2, &sort.params),
                (4, &sort.order),
                (5, &sort.offsets),
            ],
        );

        let mut steps = Vec::new();
        let mut k = 2;
        while k <= padded {
            let mut j = k / 2;
            while j > 0 {
                steps.push(BitonicParams {
                    k,
                    j,
                    padded,
                    _pad0: 0,
                });
                j /= 2;
            }
            k *= 2;
        }
        // One uniform slot per network stage, each at the device's offset alignment.
        let stride = u64::from(device.limits().min_uniform_buffer_offset_alignment).max(16);
        let mut bytes = vec![0u8; stride as usize * steps.len().max(1)];
        for (s, step) in steps.iter().enumerate() {
            let at = s * stride as usize;
            bytes[at..at + 16].copy_from_slice(bytemuck::bytes_of(step));
        }
        let stage_buffer = wgpu::util::DeviceExt::create_buffer_init(
            device,
            &wgpu::util::BufferInitDescriptor {
                label: Some("bitonic stages"),
                contents: &bytes,
                usage: wgpu::BufferUsages::UNIFORM,
            },
        );
        let layout = compare.get_bind_group_layout(0);
        let stages = (0..steps.len() as u64)
            .map(|s| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("bitonic stage"),
                    layout: &layout,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 0,
                            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                                buffer: &stage_buffer,
                                offset: s * stride,
                                size: wgpu::BufferSize::new(16),
                            }),
                        },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: pairs.as_entire_binding(),
                        },
                    ],
                })
            })
            .collect();
        Self {
            init: (init, init_bg),
            compare,
            stages,
            finish: (finish, finish_bg),
            padded,
            _buffers: [pairs, stage_buffer],
        }
    }

    fn encode(&self, pass: &mut wgpu::ComputePass<'_>, count: u32, table_size: u32) {
        dispatch(
            pass,
            &self.init.0,
            &self.init.1,
            groups(self.padded, WORKGROUP_SIZE),
        );
        for stage in &self.stages {
            dispatch(
                pass,
                &self.compare,
                stage,
                groups(self.padded / 2, WORKGROUP_SIZE),
            );
        }
        let items = count.max(table_size + 1);
        dispatch(
            pass,
            &self.finish.0,
            &self.finish.1,
            groups(items, WORKGROUP_SIZE),
        );
    }
}
