//! The GPU layer shared by the solver and the renderer: the device, a cache that builds each
//! pipeline once per device, bind/dispatch helpers, read-backs, pass timers, the uniform
//! layout macro, WGSL module sources and their minifier.

mod cache;
pub mod layout;
pub mod minify;
mod polled;
mod readback;
pub mod scope;
pub mod shader;
mod timer;
pub mod track;
mod util;

pub use cache::Cacheable;
pub use polled::PolledReadback;
pub use readback::{read_buffer, read_texture, Readback};
pub use timer::{GpuTimer, PassTimings};
pub use track::{Buffer, Texture};
pub use util::{
    bind_group, compute_pipeline, dispatch, groups, grown, linear_sampler, staging, storage,
    texture, uniform,
};

use cache::Cache;
use std::sync::Arc;

/// A device ready for the solver and the renderer, and what it runs on.
pub struct GpuContext {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub adapter_info: wgpu::AdapterInfo,
    /// Whether passes can be timed with timestamp queries.
    pub timestamps: bool,
    cache: Cache,
}

/// One limit the adapter offers less of than Tidepool needs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Shortfall {
    pub limit: &'static str,
    pub needed: u64,
    pub offered: u64,
}

#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error("no GPU adapter is available ({0})")]
    NoAdapter(String),
    #[error("this GPU offers less than Tidepool needs:{}", shortfalls(.0))]
    Limits(Vec<Shortfall>),
    #[error("the GPU adapter refused to create a device ({0})")]
    Device(String),
}

fn shortfalls(short: &[Shortfall]) -> String {
    short
        .iter()
        .map(|s| {
            format!(
                " {} is {}, at least {} is needed;",
                s.limit, s.offered, s.needed
            )
        })
        .collect()
}

/// The limits Tidepool needs: WebGPU's defaults (what every conforming adapter, phones
/// included, must offer), with buffer sizes raised to what this adapter allows so that large
/// particle counts fit where the hardware has room.
pub fn required_limits(adapter: &wgpu::Limits) -> wgpu::Limits {
    let base = wgpu::Limits::default();
    wgpu::Limits {
        max_storage_buffer_binding_size: adapter
            .max_storage_buffer_binding_size
            .max(base.max_storage_buffer_binding_size)
            .min(1 << 30),
        max_buffer_size: adapter.max_buffer_size.clamp(base.max_buffer_size, 1 << 30),
        ..base
    }
}

/// What `offered` lacks of [`required_limits`].
pub fn shortfall(offered: &wgpu::Limits) -> Vec<Shortfall> {
    let mut short = Vec::new();
    required_limits(offered).check_limits_with_fail_fn(offered, false, |limit, needed, has| {
        short.push(Shortfall {
            limit,
            needed,
            offered: has,
        });
    });
    short
}

/// `instance`'s high-performance adapter, asked for before any surface is made.
pub async fn request_adapter(
    instance: &wgpu::Instance,
) -> Result<wgpu::Adapter, wgpu::RequestAdapterError> {
    instance
        .request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        })
        .await
}

impl GpuContext {
    /// Creates the device on a chosen adapter.
    pub async fn from_adapter(adapter: wgpu::Adapter) -> Result<Self, GpuError> {
        let offered = adapter.limits();
        let short = shortfall(&offered);
        if !short.is_empty() {
            return Err(GpuError::Limits(short));
        }
        Self::with_limits(adapter, required_limits(&offered)).await
    }

    /// Creates the device with exactly `limits`: what a smaller GPU than this one offers.
    pub async fn with_limits(
        adapter: wgpu::Adapter,
        limits: wgpu::Limits,
    ) -> Result<Self, GpuError> {
        let timestamps = adapter.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        let features = if timestamps {
            wgpu::Features::TIMESTAMP_QUERY
        } else {
            wgpu::Features::empty()
        };
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("tidepool"),
                required_features: features,
                required_limits: limits,
                experimental_features: wgpu::ExperimentalFeatures::disabled(),
                memory_hints: wgpu::MemoryHints::Performance,
                trace: wgpu::Trace::Off,
            })
            .await
            .map_err(|e| GpuError::Device(e.to_string()))?;
        Ok(Self {
            device,
            queue,
            adapter_info: adapter.get_info(),
            timestamps,
            cache: Cache::default(),
        })
    }

    /// The default adapter of this machine (`WGPU_BACKEND` / `WGPU_ADAPTER_NAME` pick another).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn native() -> Result<Self, GpuError> {
        pollster::block_on(async {
            let instance = wgpu::Instance::new(
                wgpu::InstanceDescriptor::new_without_display_handle_from_env(),
            );
            let adapter = request_adapter(&instance)
                .await
                .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
            Self::from_adapter(adapter).await
        })
    }

    /// A one-line description of the adapter, e.g. for logs and benchmark records.
    pub fn adapter_name(&self) -> String {
        let i = &self.adapter_info;
        format!("{} ({:?}, {})", i.name, i.backend, i.driver_info)
    }

    /// Something built once per device (pipelines, mostly) and shared by every user after:
    /// `make` runs the first time a `T` is asked for under `variant`.
    pub fn shared<T: cache::Cacheable>(
        &self,
        variant: impl std::hash::Hash,
        make: impl FnOnce(&wgpu::Device) -> T,
    ) -> Arc<T> {
        self.cache.get(&self.device, variant, make)
    }

    /// How many things [`Self::shared`] has built on this device so far.
    pub fn built(&self) -> usize {
        self.cache.len()
    }

    /// Blocks until the GPU has finished all submitted work (native only).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn wait_idle(&self) {
        let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_short_adapter_is_named_in_words() {
        let offered = wgpu::Limits {
            max_storage_buffers_per_shader_stage: 4,
            ..wgpu::Limits::default()
        };
        let short = shortfall(&offered);
        assert_eq!(
            short,
            vec![Shortfall {
                limit: "max_storage_buffers_per_shader_stage",
                needed: 8,
                offered: 4
            }]
        );
        let e = GpuError::Limits(short).to_string();
        assert!(
            e.contains("max_storage_buffers_per_shader_stage is 4, at least 8"),
            "{e}"
        );
        // A conforming adapter is never short.
        assert!(shortfall(&wgpu::Limits::default()).is_empty());
    }
}
