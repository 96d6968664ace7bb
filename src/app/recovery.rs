//! Coming back from a lost GPU device: what of the running app a new device must restore
//! (the scene — bodies, parameters, camera, render settings — and what
//! a scene does not hold: the render scale and what adaptive quality lowered, the tool, tilt
//! gravity, the quality settings, the pause), and when to give up.

use super::quality::Controller;
use super::startup::Options;
use super::App;
use crate::scene::share::Decoded;
use crate::scene::Scene;
use crate::settings::Value;
use std::collections::VecDeque;

/// Losses within [`WINDOW_MS`] after which the app stops trying.
pub const MAX_LOSSES: usize = 3;
pub const WINDOW_MS: f64 = 60_000.0;

/// When the device was lost lately.
#[derive(Clone, Debug, Default)]
pub struct Losses(VecDeque<f64>);

impl Losses {
    /// Records a loss at `now` ms; whether to recover from it (false once [`MAX_LOSSES`]
    /// fell within [`WINDOW_MS`]).
    pub fn record(&mut self, now: f64) -> bool {
        let now = if now.is_finite() { now } else { 0.0 };
        self.0.retain(|&t| now - t < WINDOW_MS);
        self.0.push_back(now);
        self.0.len() < MAX_LOSSES
    }
}

/// The app's state as a new device needs it.
#[derive(Clone, Debug, PartialEq)]
pub struct Restore {
    pub scene: Scene,
    /// The settings no scene holds, by name: the tool, tilt gravity, the quality settings.
    pub settings: Vec<(&'static str, Value)>,
    /// Adaptive quality as it stood, with the render scale and what it lowered.
    pub quality: Controller,
    pub paused: bool,
}

/// The settings a scene does not hold and a new device must be given back.
const KEPT: [&str; 5] = [
    "tool",
    "tilt_gravity",
    "adaptive_quality",
    "target_fps",
    "quality_window",
];

impl Restore {
    pub fn capture(app: &App) -> Self {
        Self {
            scene: app.scene(),
            settings: KEPT
                .iter()
                .filter_map(|&name| Some((name, app.settings().get(name)?)))
                .collect(),
            quality: app.quality().clone(),
            paused: app.paused,
        }
    }

    /// The start-up options that rebuild the scene.
    pub fn options(&self) -> Options {
        Options {
            link: Some(Decoded {
                scene: self.scene.clone(),
                changes: Vec::new(),
            }),
            ..Options::default()
        }
    }

    /// Puts back what the scene does not hold; start-up's notices (the same as the first
    /// time's) are not repeated.
    pub fn apply(&self, app: &mut App) {
        for (name, value) in &self.settings {
            let _ = app.set(name, value);
        }
        app.restore_quality(self.quality.clone());
        app.paused = self.paused;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_third_loss_in_a_minute_stops_recovery_and_an_older_one_does_not_count() {
        let mut l = Losses::default();
        assert!(l.record(0.0));
        assert!(l.record(1_000.0));
        assert!(!l.record(2_000.0));
        let mut l = Losses::default();
        assert!(l.record(0.0));
        assert!(l.record(30_000.0));
        assert!(l.record(61_000.0));
        assert!(!l.record(62_000.0));
        assert!(Losses::default().record(f64::NAN));
    }
}
