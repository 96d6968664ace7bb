//! Scenes: what a simulation starts from, as presets, JSON files or share links.

mod presets;
pub mod share;
mod spec;

pub use presets::{preset, DAM_COLUMN, PRESETS};
pub use spec::{BoxSpec, CameraSpec, RenderSpec, Scene, SphereSpec, SCENE_VERSION, SPACING_RANGE};
