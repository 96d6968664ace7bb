//! Scenes: what a simulation starts from, as presets or JSON files.

mod presets;
mod spec;

pub use presets::{preset, DAM_COLUMN, PRESETS};
pub use spec::{BoxSpec, Scene, SCENE_VERSION, SPACING_RANGE};
