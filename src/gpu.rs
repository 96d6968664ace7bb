//! Adapter and device acquisition, with the limits and features the solver asks for.

use std::fmt;

/// A device ready for the solver, and what it runs on.
pub struct GpuContext {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub adapter_info: wgpu::AdapterInfo,
    /// Whether passes can be timed with timestamp queries.
    pub timestamps: bool,
}

#[derive(Debug)]
pub enum GpuError {
    NoAdapter(String),
    /// The adapter offers less than the solver needs: `(limit, needed, offered)`.
    Limits(Vec<(&'static str, u64, u64)>),
    Device(String),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter(e) => write!(f, "no GPU adapter is available ({e})"),
            GpuError::Limits(short) => {
                write!(f, "this GPU offers less than Tidepool needs:")?;
                for (name, needed, offered) in short {
                    write!(f, " {name} is {offered}, at least {needed} is needed;")?;
                }
                Ok(())
            }
            GpuError::Device(e) => write!(f, "the GPU adapter refused to create a device ({e})"),
        }
    }
}

impl std::error::Error for GpuError {}

/// The limits the solver needs: WebGPU's defaults (what every conforming adapter, phones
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

impl GpuContext {
    /// Creates the device on a chosen adapter.
    pub async fn from_adapter(adapter: wgpu::Adapter) -> Result<Self, GpuError> {
        let timestamps = adapter.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        let features = if timestamps {
            wgpu::Features::TIMESTAMP_QUERY
        } else {
            wgpu::Features::empty()
        };
        let offered = adapter.limits();
        let limits = required_limits(&offered);
        let mut short = Vec::new();
        limits.check_limits_with_fail_fn(&offered, false, |name, needed, has| {
            short.push((name, needed, has));
        });
        if !short.is_empty() {
            return Err(GpuError::Limits(short));
        }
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
        })
    }

    /// The default adapter of this machine (`WGPU_BACKEND` / `WGPU_ADAPTER_NAME` pick another).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn native() -> Result<Self, GpuError> {
        pollster::block_on(async {
            let instance = wgpu::Instance::new(
                wgpu::InstanceDescriptor::new_without_display_handle_from_env(),
            );
            let adapter = instance
                .request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::HighPerformance,
                    force_fallback_adapter: false,
                    compatible_surface: None,
                    apply_limit_buckets: false,
                })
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
        let mut short = Vec::new();
        required_limits(&offered).check_limits_with_fail_fn(&offered, false, |n, a, b| {
            short.push((n, a, b));
        });
        assert_eq!(short, vec![("max_storage_buffers_per_shader_stage", 8, 4)]);
        let e = GpuError::Limits(short).to_string();
        assert!(
            e.contains("max_storage_buffers_per_shader_stage is 4, at least 8"),
            "{e}"
        );
        // A conforming adapter is never short.
        let d = wgpu::Limits::default();
        assert!(required_limits(&d).check_limits(&d));
    }
}
