//! Scenes: what a simulation starts from, as presets, JSON files or share links, and the
//! builder that edits them.

pub mod edit;
mod error;
pub mod limits;
pub mod notices;
mod presets;
pub mod share;
mod spec;
mod version;

pub use error::SceneError;
pub use presets::{preset, DAM_COLUMN, PRESETS, SPHERIC_COLUMN, SPHERIC_TANK};
pub use spec::{BoxSpec, CameraSpec, RenderSpec, Scene, SphereSpec};
pub use version::SCENE_VERSION;
