use super::limits::SPACING;
use super::version::SCENE_VERSION;
use crate::sim::{SimError, MAX_COORDINATE, MAX_PARTICLES};

/// Why a scene could not be read or built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    #[error("the scene file is not valid: {0}")]
    Json(String),
    #[error(
        "the scene is format version {0}, newer than this build understands ({SCENE_VERSION})"
    )]
    Version(u32),
    #[error(
        "particle spacing must be between {min} m and {max} m, got {0}",
        min = SPACING.min,
        max = SPACING.max
    )]
    Spacing(f32),
    #[error("particle count must be between 1 and {MAX_PARTICLES}, got {0}")]
    Count(u32),
    #[error("fluid box {0} must lie within ±{MAX_COORDINATE} m")]
    FluidBox(usize),
    #[error("fluid sphere {0} must have a positive radius and lie within ±{MAX_COORDINATE} m")]
    FluidSphere(usize),
    #[error("the scene has no fluid inside its container")]
    NoFluid,
    /// A URL that holds no share string.
    #[error("{0}")]
    NoLink(String),
    #[error("{0}")]
    Sim(#[from] SimError),
}
