use super::params::ParamError;
use std::fmt;

/// Why a solver could not be created, changed or read.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    Param(ParamError),
    /// The initial state or container is unusable; the text says why.
    State(String),
    /// More particles than the device's buffer limits allow.
    TooManyParticles {
        requested: usize,
        max: usize,
    },
    /// Reading GPU buffers back failed.
    Readback,
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Param(e) => write!(f, "invalid parameter {e}"),
            SimError::State(s) => f.write_str(s),
            SimError::TooManyParticles { requested, max } => write!(
                f,
                "{requested} particles do not fit this GPU's buffer limits (at most {max})"
            ),
            SimError::Readback => f.write_str("reading simulation state back from the GPU failed"),
        }
    }
}

impl std::error::Error for SimError {}

impl From<ParamError> for SimError {
    fn from(e: ParamError) -> Self {
        SimError::Param(e)
    }
}
