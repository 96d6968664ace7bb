//! Tilt gravity and adaptive quality, wired into the frame: readings in, gravity and the
//! quality controller's steps out.

use super::quality::Controller;
use super::App;
use super::{quality, registry};
use glam::Vec3;

impl App {
    /// Gives the simulation the gravity of the moment: the scene's, or tilt's.
    pub(super) fn follow_tilt(&mut self, elapsed: f64) {
        let scene = Vec3::from(self.settings.params.gravity);
        // A benchmark's runs all fall the same way.
        let g = if self.benchmarking() {
            scene
        } else {
            self.tilt.gravity(elapsed, &self.camera, scene)
        };
        if g == Vec3::from(self.sim.params().gravity) {
            self.gravity = g;
            return;
        }
        let mut params = self.settings.params.clone();
        params.gravity = g.to_array();
        // Within the scene's |g| every component stays within its range, so this is only
        // refused where the scene's own parameters are.
        if self.sim.set_params(&params).is_ok() {
            self.gravity = g;
        }
    }

    /// One frame for adaptive quality; a step it takes applies at once (the particles at the
    /// next reset), with a notice for the particles.
    pub(super) fn adapt_quality(&mut self, elapsed: f64, running: bool) {
        let time_scale = f64::from(self.sim.params().time_scale);
        let realtime = if running && time_scale > 0.0 {
            self.realtime / time_scale
        } else {
            1.0
        };
        let gpu_ms = [&self.timings, &self.render_timings]
            .iter()
            .map(|t| {
                t.as_ref()
                    .map(|t| t.stages.iter().map(|(_, ms)| ms).sum::<f64>())
            })
            .sum::<Option<f64>>();
        let sample = quality::Sample {
            elapsed,
            gpu_ms,
            realtime,
        };
        self.budget.set_target_fps(self.quality.target_fps());
        let Some(change) = self.quality.observe(sample) else {
            return;
        };
        if let quality::Rung::Particles(_) = change.rung {
            let fps = self.quality.target_fps();
            let n = crate::settings::grouped(change.knobs.particles.into());
            self.notify(if change.lowered {
                format!("Lowered to {n} particles to keep {fps} fps; the next reset uses them.")
            } else {
                format!("Raised to {n} particles: there is room at {fps} fps; the next reset uses them.")
            });
        }
        change.knobs.write(&mut self.settings);
    }

    /// Writes adaptive quality's current values into the settings.
    pub(super) fn apply_quality(&mut self) {
        self.quality.knobs().write(&mut self.settings);
    }

    /// An orientation reading: `DeviceOrientationEvent`'s beta and gamma, degrees, and the
    /// screen's angle (`screen.orientation.angle`). Nonsense is ignored; returns whether the
    /// reading was used (tilt gravity is on and it made sense).
    pub fn tilt_reading(
        &mut self,
        beta: Option<f64>,
        gamma: Option<f64>,
        screen_angle: f64,
    ) -> bool {
        self.tilt.reading(beta, gamma, screen_angle)
    }

    /// Turns tilt gravity on or off as the device starts: see [`Tilt::starts_on`].
    pub fn start_tilt(&mut self, on: bool) {
        self.settings.tilt = registry::Toggle::of(on);
        self.tilt.set_on(on);
    }

    /// Whether the browser waits for a tap before it sends orientation readings (iOS): the
    /// stats then say so, and the page offers the tap.
    pub fn tilt_asks(&mut self, asks: bool) {
        self.tilt.set_asks(asks);
    }

    /// The gravity the simulation runs with, m/s²: the scene's, or tilt's.
    pub fn gravity(&self) -> Vec3 {
        self.gravity
    }

    /// What the device says about its display and battery, for the target frame rate.
    pub fn set_power(&mut self, power: quality::Power) {
        self.quality.set_power(power);
    }

    pub fn quality(&self) -> &Controller {
        &self.quality
    }

    /// Puts back a controller captured from an app on a lost device, with its values.
    pub fn restore_quality(&mut self, quality: Controller) {
        self.quality = quality;
        self.apply_quality();
    }
}
