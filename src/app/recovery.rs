//! Coming back from a lost GPU device: what of the running app a new device must restore
//! (the scene from its share string — bodies, parameters, camera, render settings — and what
//! a scene does not hold: the render scale, the tool, the pause), and when to give up.

use super::startup::Options;
use super::App;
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
    pub share: String,
    pub render_scale: f32,
    pub tool: Value,
    pub paused: bool,
}

impl Restore {
    pub fn capture(app: &App) -> Self {
        Self {
            share: crate::scene::share::encode(&app.scene()),
            render_scale: app.settings().render_scale,
            tool: app
                .settings()
                .get("tool")
                .unwrap_or(Value::Text("push".into())),
            paused: app.paused,
        }
    }

    /// The start-up options that rebuild the scene.
    pub fn options(&self) -> Options {
        Options {
            link: Some(self.share.clone()),
            ..Options::default()
        }
    }

    /// Puts back what the scene does not hold; start-up's notices (the same as the first
    /// time's) are not repeated.
    pub fn apply(&self, app: &mut App) {
        let _ = app.set("render_scale", &Value::Number(f64::from(self.render_scale)));
        let _ = app.set("tool", &self.tool);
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
