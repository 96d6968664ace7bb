//! Built-in scenes.

use super::spec::{BoxSpec, Scene};
use crate::sim::Params;

pub const PRESETS: [&str; 2] = ["dam-break", "pool"];

/// Height (and length) of the dam-break water column, m.
pub const DAM_COLUMN: f32 = 0.3;

/// The named preset, or `None`.
pub fn preset(name: &str) -> Option<Scene> {
    let spacing = 0.015;
    let params = Params {
        smoothing_radius: 2.0 * spacing,
        ..Params::default()
    };
    match name {
        // A square 0.3 m column against the left wall of a 1.6 m tank, the whole tank's
        // width: the laboratory dam break of Martin & Moyce (1952).
        "dam-break" => Some(Scene {
            name: name.into(),
            container: BoxSpec {
                min: [0.0; 3],
                max: [1.6, 0.6, 0.3],
            },
            fluid: vec![BoxSpec {
                min: [0.0; 3],
                max: [DAM_COLUMN, DAM_COLUMN, 0.3],
            }],
            spacing,
            params,
            ..Scene::default()
        }),
        "pool" => Some(Scene {
            name: name.into(),
            container: BoxSpec {
                min: [0.0; 3],
                max: [0.6, 0.5, 0.3],
            },
            fluid: vec![BoxSpec {
                min: [0.0; 3],
                max: [0.6, 0.2, 0.3],
            }],
            spacing,
            params,
            ..Scene::default()
        }),
        _ => None,
    }
}
