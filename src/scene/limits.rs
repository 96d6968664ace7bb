//! What a scene may ask for, declared once: the share-link sanitizer clamps to these, the
//! scene builder's edits go through that sanitizer, and `share::within_limits` checks every
//! decoded scene against them. Emitter and wall limits live with their types in `sim`.

use crate::settings::Range;

/// Coordinates a scene may use, m on every axis.
pub const EXTENT: Range = Range::new(-100.0, 100.0);
/// Particle spacing, m.
pub const SPACING: Range = Range::new(1e-3, 1.0);
/// Radius of a fluid ball or a spherical obstacle, m.
pub const RADIUS: Range = Range::new(0.005, 100.0);
/// Particle counts and budgets a scene or the panel may ask for; the app lowers it to what
/// the device holds.
pub const PARTICLES: Range = Range::new(100.0, 2_000_000.0);
/// The camera's pitch, radians: short of straight up or down, where yaw loses its meaning.
pub const CAMERA_PITCH: Range = Range::new(
    -crate::render::camera::MAX_PITCH as f64,
    crate::render::camera::MAX_PITCH as f64,
);
/// The camera's distance from its target, m.
pub const CAMERA_DISTANCE: Range = Range::new(0.01, 1000.0);
/// How much larger than its min corner a box's max corner is made when it is not, m.
pub const MIN_BOX: f64 = 0.1;

/// Most fluid boxes, and separately fluid balls, a scene may hold.
pub const MAX_BODIES: usize = 32;
/// Longest scene name, characters.
pub const MAX_NAME_CHARS: usize = 60;
