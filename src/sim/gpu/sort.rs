//! GPU sorts of cell keys into the neighbour structure: `order` (sorted slot → original
//! index) and `offsets` (key k owns sorted slots `offsets[k]..offsets[k + 1]`). Counting sort
//! and bitonic sort produce the same structure and can be swapped between substeps.

use super::scan::{Scan, ScanPipelines};
use crate::gpu::{dispatch, groups, storage, uniform, GpuContext};
use crate::sim::constants::{SCAN_BLOCK, WORKGROUP_SIZE};
use crate::sim::layout::{BitonicParams, SortParams};
use crate::sim::params::SortMethod;
use crate::sim::shaders::{
    self, BITONIC_COMPARE, BITONIC_FINISH, BITONIC_INIT, SORT_CLEAR, SORT_HISTOGRAM, SORT_SCATTER,
};
use std::sync::{Arc, OnceLock};
use wgpu::ComputePass;

/// The sorts' pipelines, built once per device.
pub struct SortPipelines {
    clear: wgpu::ComputePipeline,
    histogram: wgpu::ComputePipeline,
    scatter: wgpu::ComputePipeline,
    scan: ScanPipelines,
    /// Compiled the first time bitonic sort is chosen: most pages never choose it.
    bitonic: OnceLock<BitonicPipelines>,
}

struct BitonicPipelines {
    init: wgpu::ComputePipeline,
    compare: wgpu::ComputePipeline,
    finish: wgpu::ComputePipeline,
}

impl SortPipelines {
    pub fn new(device: &wgpu::Device) -> Self {
        let counting = shaders::COUNTING_SORT.create(device);
        Self {
            clear: SORT_CLEAR.pipeline_of(device, &counting),
            histogram: SORT_HISTOGRAM.pipeline_of(device, &counting),
            scatter: SORT_SCATTER.pipeline_of(device, &counting),
            scan: ScanPipelines::new(device),
            bitonic: OnceLock::new(),
        }
    }

    fn bitonic(&self, device: &wgpu::Device) -> &BitonicPipelines {
        self.bitonic.get_or_init(|| {
            let bitonic = shaders::BITONIC_SORT.create(device);
            BitonicPipelines {
                init: BITONIC_INIT.pipeline_of(device, &bitonic),
                compare: BITONIC_COMPARE.pipeline_of(device, &bitonic),
                finish: BITONIC_FINISH.pipeline_of(device, &bitonic),
            }
        })
    }
}

/// Keys in, neighbour structure out, for up to a fixed key count and a fixed table size.
pub struct GpuSort {
    /// Keys sorted now.
    pub count: u32,
    /// Keys the buffers hold.
    pub capacity: u32,
    pub table_size: u32,
    /// One key per item, `< table_size`; written by the caller (the predict pass).
    pub keys: crate::gpu::Buffer,
    pub order: crate::gpu::Buffer,
    /// `table_size + 1` start indices.
    pub offsets: crate::gpu::Buffer,
    params: crate::gpu::Buffer,
    pipelines: Arc<SortPipelines>,
    counting: CountingSort,
    bitonic: Option<BitonicSort>,
}

struct CountingSort {
    clear: wgpu::BindGroup,
    histogram: wgpu::BindGroup,
    scatter: wgpu::BindGroup,
    scan: Scan,
    _rank: crate::gpu::Buffer,
}

struct BitonicSort {
    init: wgpu::BindGroup,
    stages: Vec<wgpu::BindGroup>,
    finish: wgpu::BindGroup,
    padded: u32,
    _buffers: [crate::gpu::Buffer; 2],
}

impl GpuSort {
    /// Room for `count` keys on `ctx`'s device; [`Self::set_count`] may lower the number
    /// sorted later.
    pub fn new(ctx: &GpuContext, count: u32, table_size: u32) -> Self {
        let pipelines = ctx.shared((), SortPipelines::new);
        Self::with_pipelines(&ctx.device, pipelines, count, table_size)
    }

    pub(crate) fn with_pipelines(
        device: &wgpu::Device,
        pipelines: Arc<SortPipelines>,
        count: u32,
        table_size: u32,
    ) -> Self {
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
        let counting = CountingSort::new(
            device, &pipelines, &params, &keys, &order, &offsets, count, table_size,
        );
        Self {
            count,
            capacity: count,
            table_size,
            keys,
            order,
            offsets,
            params,
            pipelines,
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
            SortMethod::Counting => {
                self.counting
                    .encode(&self.pipelines, pass, (self.count, self.table_size))
            }
            SortMethod::Bitonic => match (&self.bitonic, self.pipelines.bitonic.get()) {
                (Some(b), Some(p)) => b.encode(p, pass, (self.count, self.table_size)),
                // Not prepared: the counting sort yields the same structure.
                _ => self
                    .counting
                    .encode(&self.pipelines, pass, (self.count, self.table_size)),
            },
        }
    }
}

impl CountingSort {
    #[allow(clippy::too_many_arguments)]
    fn new(
        device: &wgpu::Device,
        p: &SortPipelines,
        params: &wgpu::Buffer,
        keys: &wgpu::Buffer,
        order: &wgpu::Buffer,
        offsets: &wgpu::Buffer,
        count: u32,
        table_size: u32,
    ) -> Self {
        let rank = storage(device, "rank", u64::from(count) * 4);
        Self {
            clear: SORT_CLEAR.bind(device, &p.clear, &[("sort", params), ("counts", offsets)]),
            histogram: SORT_HISTOGRAM.bind(
                device,
                &p.histogram,
                &[
                    ("sort", params),
                    ("keys", keys),
                    ("counts", offsets),
                    ("rank", &rank),
                ],
            ),
            scatter: SORT_SCATTER.bind(
                device,
                &p.scatter,
                &[
                    ("sort", params),
                    ("keys", keys),
                    ("rank", &rank),
                    ("offsets", offsets),
                    ("order", order),
                ],
            ),
            scan: Scan::new(device, &p.scan, offsets, table_size + 1),
            _rank: rank,
        }
    }

    fn encode(&self, p: &SortPipelines, pass: &mut ComputePass<'_>, (count, table): (u32, u32)) {
        dispatch(
            pass,
            &p.clear,
            &self.clear,
            groups(table + 1, WORKGROUP_SIZE),
        );
        dispatch(
            pass,
            &p.histogram,
            &self.histogram,
            groups(count, WORKGROUP_SIZE),
        );
        self.scan.encode(&p.scan, pass);
        dispatch(
            pass,
            &p.scatter,
            &self.scatter,
            groups(count, WORKGROUP_SIZE),
        );
    }
}

impl BitonicSort {
    fn new(device: &wgpu::Device, sort: &GpuSort) -> Self {
        let p = sort.pipelines.bitonic(device);
        let padded = sort.capacity.next_power_of_two();
        let pairs = storage(device, "bitonic pairs", u64::from(padded) * 8);
        let init = BITONIC_INIT.bind(
            device,
            &p.init,
            &[
                ("pairs", &pairs),
                ("sort", &sort.params),
                ("keys", &sort.keys),
            ],
        );
        let finish = BITONIC_FINISH.bind(
            device,
            &p.finish,
            &[
                ("pairs", &pairs),
                ("sort", &sort.params),
                ("order", &sort.order),
                ("offsets", &sort.offsets),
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
        let stage_buffer = crate::gpu::Buffer::init(
            device,
            &wgpu::util::BufferInitDescriptor {
                label: Some("bitonic stages"),
                contents: &bytes,
                usage: wgpu::BufferUsages::UNIFORM,
            },
        );
        let stages = (0..steps.len() as u64)
            .map(|s| {
                let stage = wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &stage_buffer,
                    offset: s * stride,
                    size: wgpu::BufferSize::new(16),
                });
                BITONIC_COMPARE.bind_resources(
                    device,
                    &p.compare,
                    vec![("stage", stage), ("pairs", pairs.as_entire_binding())],
                )
            })
            .collect();
        Self {
            init,
            stages,
            finish,
            padded,
            _buffers: [pairs, stage_buffer],
        }
    }

    fn encode(&self, p: &BitonicPipelines, pass: &mut ComputePass<'_>, (count, table): (u32, u32)) {
        dispatch(
            pass,
            &p.init,
            &self.init,
            groups(self.padded, WORKGROUP_SIZE),
        );
        for stage in &self.stages {
            dispatch(
                pass,
                &p.compare,
                stage,
                groups(self.padded / 2, WORKGROUP_SIZE),
            );
        }
        let items = count.max(table + 1);
        dispatch(pass, &p.finish, &self.finish, groups(items, WORKGROUP_SIZE));
    }
}
