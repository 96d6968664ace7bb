//! Per-pass GPU time from timestamp queries, read back without ever stalling a frame: a frame
//! records timestamps only while no earlier readback is still in flight.

use super::PolledReadback;

/// GPU milliseconds per pass, summed over the repeats (substeps) of one timed frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PassTimings {
    /// How many times the frame ran the passes (the solver's substeps; 1 for rendering).
    pub substeps: u32,
    /// `(pass name, ms)` in pipeline order.
    pub stages: Vec<(&'static str, f64)>,
    /// Which of its timer's readbacks this is, from 1: a reader that changed what the GPU
    /// draws can tell timings taken before the change from later ones.
    pub readback: u64,
}

impl PassTimings {
    pub fn total_ms(&self) -> f64 {
        self.stages.iter().map(|(_, ms)| ms).sum()
    }
}

pub struct GpuTimer {
    names: Vec<&'static str>,
    queries: wgpu::QuerySet,
    resolve: crate::gpu::Buffer,
    readback: PolledReadback,
    capacity: u32,
    period_ns: f64,
    /// Substeps recorded into the frame whose readback is in flight.
    in_flight: u32,
    latest: Option<PassTimings>,
    /// Readbacks completed so far.
    readbacks: u64,
}

impl Drop for GpuTimer {
    fn drop(&mut self) {
        self.queries.destroy();
    }
}

impl GpuTimer {
    /// Room for `max_repeats` runs of each named pass per frame.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        names: Vec<&'static str>,
        max_repeats: u32,
    ) -> Self {
        let capacity = 2 * names.len() as u32 * max_repeats;
        let bytes = u64::from(capacity) * 8;
        Self {
            names,
            queries: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("pass timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: capacity,
            }),
            resolve: crate::gpu::Buffer::new(
                device,
                &wgpu::BufferDescriptor {
                    label: Some("timestamp resolve"),
                    size: bytes,
                    usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                },
            ),
            readback: PolledReadback::new(device, "timestamp readback", bytes),
            capacity,
            period_ns: f64::from(queue.get_timestamp_period()),
            in_flight: 0,
            latest: None,
            readbacks: 0,
        }
    }

    /// New labels for the same number of passes (the solver changed); timings taken under
    /// the old labels are dropped.
    pub fn rename(&mut self, names: Vec<&'static str>) {
        assert_eq!(
            names.len(),
            self.names.len(),
            "a timer keeps its pass count"
        );
        if names != self.names {
            self.names = names;
            self.latest = None;
        }
    }

    /// Whether this frame may record timestamps (no readback is in flight).
    pub fn can_record(&mut self) -> bool {
        self.collect();
        self.readback.idle()
    }

    fn base(&self, repeat: u32, pass: usize) -> u32 {
        let base = 2 * (repeat * self.names.len() as u32 + pass as u32);
        debug_assert!(base + 1 < self.capacity);
        base
    }

    /// Timestamp writes for compute pass `pass` of run `repeat`.
    pub fn writes(&self, repeat: u32, pass: usize) -> wgpu::ComputePassTimestampWrites<'_> {
        let base = self.base(repeat, pass);
        wgpu::ComputePassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(base),
            end_of_pass_write_index: Some(base + 1),
        }
    }

    /// Timestamp writes for a compute pass that begins the timed pass `pass`, which render
    /// passes go on with.
    pub fn compute_begins(&self, pass: usize) -> wgpu::ComputePassTimestampWrites<'_> {
        wgpu::ComputePassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(self.base(0, pass)),
            end_of_pass_write_index: None,
        }
    }

    /// Timestamp writes for a render pass that begins (`begin`) and/or ends (`end`) the
    /// timed pass `pass`: a timed pass may span several render passes.
    pub fn render_writes(
        &self,
        pass: usize,
        begin: bool,
        end: bool,
    ) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        let base = self.base(0, pass);
        (begin || end).then(|| wgpu::RenderPassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: begin.then_some(base),
            end_of_pass_write_index: end.then_some(base + 1),
        })
    }

    /// Resolves the recorded queries at the end of a timed frame's commands.
    pub fn resolve(&mut self, encoder: &mut wgpu::CommandEncoder, substeps: u32) {
        let used = 2 * self.names.len() as u32 * substeps;
        encoder.resolve_query_set(&self.queries, 0..used, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(
            &self.resolve,
            0,
            self.readback.buffer(),
            0,
            u64::from(used) * 8,
        );
        self.in_flight = substeps;
    }

    /// Starts the readback of a resolved frame; call after its submission.
    pub fn map(&self) {
        self.readback.map(0..self.in_flight_bytes());
    }

    /// Reads a finished readback, if any, into [`Self::latest`].
    fn collect(&mut self) {
        let ticks: Option<Vec<u64>> = self
            .readback
            .collect(0..self.in_flight_bytes(), bytemuck::pod_collect_to_vec);
        if let Some(ticks) = ticks.filter(|t| !t.is_empty()) {
            self.readbacks += 1;
            self.latest = Some(self.summarise(&ticks));
        }
    }

    /// Bytes of the timestamps of the frame whose readback is in flight.
    fn in_flight_bytes(&self) -> u64 {
        u64::from(self.in_flight) * 2 * self.names.len() as u64 * 8
    }

    fn summarise(&self, ticks: &[u64]) -> PassTimings {
        let stages = self
            .names
            .iter()
            .enumerate()
            .map(|(s, name)| {
                let ns: f64 = (0..self.in_flight)
                    .map(|sub| {
                        let base = 2 * (sub as usize * self.names.len() + s);
                        ticks[base + 1].saturating_sub(ticks[base]) as f64 * self.period_ns
                    })
                    .sum();
                (*name, ns / 1e6)
            })
            .collect();
        PassTimings {
            substeps: self.in_flight,
            stages,
            readback: self.readbacks,
        }
    }

    /// The most recent complete timings.
    pub fn latest(&mut self) -> Option<PassTimings> {
        self.collect();
        self.latest.clone()
    }
}
