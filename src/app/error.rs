use crate::gpu::GpuError;
use crate::scene::SceneError;
use crate::settings::SettingError;
use crate::sim::SimError;

/// Why the app could not start or refused a request. Each variant has the name the JS API
/// gives its `Error` ([`AppError::js_name`]).
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// The browser has no WebGPU, or no adapter behind it.
    #[error("{0}")]
    NoWebGpu(String),
    #[error("{0}")]
    Gpu(#[from] GpuError),
    /// The canvas cannot show WebGPU output.
    #[error("{0}")]
    Canvas(String),
    #[error("{0}")]
    Setting(#[from] SettingError),
    #[error("{0}")]
    Scene(#[from] SceneError),
    #[error("{0}")]
    Simulation(#[from] SimError),
    /// A request that does not fit the app's state (an edit outside the builder, say).
    #[error("{0}")]
    Refused(String),
    /// The user stopped what was running (the benchmark).
    #[error("{0}")]
    Cancelled(String),
}

impl AppError {
    /// The `name` of the JS `Error` this becomes.
    pub fn js_name(&self) -> &'static str {
        match self {
            AppError::NoWebGpu(_) => "NoWebGpu",
            AppError::Gpu(GpuError::Limits(_)) => "GpuLimits",
            AppError::Gpu(_) => "GpuError",
            AppError::Canvas(_) => "CanvasError",
            AppError::Setting(_) => "SettingError",
            AppError::Scene(_) => "SceneError",
            AppError::Simulation(_) => "SimulationError",
            AppError::Refused(_) => "Refused",
            // The name the web platform gives a cancelled operation.
            AppError::Cancelled(_) => "AbortError",
        }
    }
}
