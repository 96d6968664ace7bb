use crate::settings::SettingError;

/// Why a simulation could not be created, changed or read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("{0}")]
    Param(#[from] SettingError),
    /// The initial state, container, obstacles, wall or emitters are unusable; the text says
    /// why.
    #[error("{0}")]
    State(String),
    /// More particles than the device's buffer limits allow.
    #[error("{requested} particles do not fit this GPU's buffer limits (at most {max})")]
    TooManyParticles { requested: usize, max: usize },
    #[error("reading simulation state back from the GPU failed")]
    Readback,
}
