//! Loading: presets, settings that rebuild, share links and files, restarts, and adopting a
//! scene as the running one.

use super::fallback::Allocation;
use super::quality::{Knob, Knobs};
use super::registry::Settings;
use super::startup::MIN_PARTICLES;
use super::AppError;
use super::{camera_from, fit_mode, startup, App};
use crate::scene::edit::Builder;
use crate::scene::notices::summarise;
use crate::scene::{share, CameraSpec, Scene, SceneError};
use crate::settings::{Effect, Value};
use crate::sim::Aabb;
use glam::Vec3;

impl App {
    pub fn step_once(&mut self) {
        self.steps_queued += 1;
    }

    /// Starts the scene over from the current settings.
    pub fn reset(&mut self) -> Result<(), AppError> {
        self.idle()?;
        self.rebuild(self.sim.spacing(), 0)
    }

    /// The running simulation restarted from the current settings, in place, with buffers
    /// for at least `room` particles (the emitters still fill only to the scene's budget);
    /// `spacing` is what the smoothing radius in the settings is relative to.
    pub(super) fn rebuild(&mut self, spacing: f32, room: usize) -> Result<(), AppError> {
        let mut setup = self.settings.scene(spacing).setup()?;
        setup.room = room;
        let restarted = self.watched(Allocation::Simulation(self.settings.particles), |app| {
            app.sim.restart(&setup)
        });
        restarted?;
        self.settle();
        self.settings.params = self.sim.params().clone();
        self.limits.spacing = self.sim.spacing();
        self.tool = None;
        self.pick = None;
        self.timings = None;
        Ok(())
    }

    /// An open builder edits a newly loaded scene from then on; its history was of the one
    /// before.
    pub(super) fn rebase_builder(&mut self) {
        if self.builder.is_some() {
            self.builder = Some(Builder::new(self.scene()));
        }
    }

    /// The named preset's settings at the current particle count and render scale.
    pub(super) fn preset_settings(&self) -> Result<Settings, AppError> {
        let name = &self.settings.scene;
        Settings::for_preset(name, self.settings.particles, self.settings.render_scale)
            .ok_or_else(|| AppError::Refused(format!("there is no scene called \"{name}\"")))
    }

    /// Starts the named preset afresh, with its own tank and parameters.
    pub(super) fn load_preset(&mut self) -> Result<(), AppError> {
        let fresh = self.preset_settings()?;
        self.settings.container = fresh.container;
        self.settings.params = fresh.params;
        self.settings.layout = fresh.layout;
        self.start_preset()
    }

    /// Runs the settings' layout from its start, framed afresh.
    pub(super) fn start_preset(&mut self) -> Result<(), AppError> {
        self.rebuild(self.settings.layout.spacing, 0)?;
        self.rebase_builder();
        self.reset_view();
        Ok(())
    }

    /// Sets one setting; on refusal nothing changes and the error says why.
    pub fn set(&mut self, name: &str, value: &Value) -> Result<(), AppError> {
        self.idle()?;
        self.apply_setting(name, value)?;
        if let Some(knob) = Knob::of_setting(name) {
            self.quality.user_set(knob, &Knobs::of(&self.settings));
            self.apply_quality();
        }
        match name {
            "render_mode" => {
                let uses = self.settings.style.mode.uses_volume();
                self.quality.set_uses_volume(uses);
                self.apply_quality();
            }
            "adaptive_quality" => {
                self.quality.set_adaptive(self.settings.adaptive.on());
                self.apply_quality();
            }
            "target_fps" => self.quality.set_target(self.settings.target_fps),
            "quality_window" => self
                .quality
                .set_window(f64::from(self.settings.quality_window)),
            "tilt_gravity" => self.tilt.set_on(self.settings.tilt.on()),
            _ => {}
        }
        Ok(())
    }

    /// Sets one setting as [`Self::set`] does, benchmark or not; returns what it took.
    pub(super) fn apply_setting(&mut self, name: &str, value: &Value) -> Result<Effect, AppError> {
        let before = self.settings.clone();
        let effect = self.settings.set(&self.limits, name, value)?;
        let result = match effect {
            Effect::Params => self
                .sim
                .set_params(&self.settings.params)
                .map_err(AppError::from),
            Effect::Container => {
                let min = self.sim.container().min;
                let r = self
                    .sim
                    .set_container(Aabb::new(min, min + Vec3::from(self.settings.container)))
                    .map_err(AppError::from);
                if r.is_ok() && self.auto_framed {
                    self.reset_view();
                }
                r
            }
            Effect::Preset => self.load_preset(),
            Effect::Rebuild => self.rebuild(self.sim.spacing(), 0),
            Effect::Tool | Effect::Device | Effect::Style => Ok(()),
        };
        if result.is_err() {
            self.settings = before;
        }
        result.map(|()| effect)
    }

    /// Returns every setting to the running preset's defaults, keeping the particle count
    /// and render scale.
    pub fn reset_defaults(&mut self) -> Result<(), AppError> {
        self.idle()?;
        self.settings = self.preset_settings()?.keeping(&self.settings);
        self.start_preset()?;
        self.quality.rebase(&Knobs::of(&self.settings), false);
        self.apply_quality();
        Ok(())
    }

    /// The running scene as a description: what a share link or an export holds, camera
    /// included.
    pub fn scene(&self) -> Scene {
        // A link made while adaptive quality has lowered the detail carries the detail asked
        // for, not what this device could afford.
        let mut asked = self.settings.clone();
        let ceiling = self.quality.ceiling();
        asked.style.fluid.filter_iterations = ceiling.filter_passes;
        asked.style.fluid.thickness = ceiling.thickness;
        asked.style.volume.resolution = ceiling.volume;
        let mut scene = asked.scene(self.sim.spacing());
        let c = &self.camera;
        scene.camera = Some(CameraSpec {
            target: c.target.to_array(),
            yaw: c.yaw,
            pitch: c.pitch,
            distance: c.distance,
        });
        scene
    }

    /// The share string in `text`: `text` itself, or the `s` parameter of a URL; a URL
    /// without one is refused in words, so the running scene stays. Read it with
    /// `share::decode` and [`App::load`] it.
    pub fn link_in(text: &str) -> Result<String, AppError> {
        share::link_text(text).map_err(|why| SceneError::NoLink(format!("{why}.")).into())
    }

    /// Replaces the running scene with one from a link or a file; returns what was changed
    /// from what it asked for.
    pub fn load(&mut self, decoded: share::Decoded) -> Result<Vec<String>, AppError> {
        self.idle()?;
        let mut changes = decoded.changes;
        let scene = decoded.scene;
        let (particles, notice) =
            startup::scene_budget(scene.particles, self.settings.particles, &self.device);
        changes.extend(notice);
        let mut camera = scene.camera;
        if let Err(e) = self.adopt(scene, particles, 0) {
            changes.push(format!(
                "The scene could not be built ({e}); showing the dam break."
            ));
            camera = None;
            self.adopt(share::fallback(), particles, 0)?;
        }
        changes.extend(fit_mode(&mut self.settings, &self.limits.render));
        self.rebase_builder();
        self.quality.rebase(&Knobs::of(&self.settings), true);
        self.apply_quality();
        match camera {
            Some(c) => {
                self.camera = camera_from(c, self.sim.container(), self.aspect());
                self.auto_framed = false;
            }
            None => self.reset_view(),
        }
        Ok(summarise(changes))
    }

    /// Shows an edited `scene` from its start, in place, with room for at least `capacity`
    /// particles; the camera and the debug view stay as they are.
    pub(super) fn show(&mut self, scene: Scene, capacity: usize) -> Result<(), AppError> {
        let particles = scene
            .particles
            .unwrap_or(self.settings.particles)
            .clamp(MIN_PARTICLES, self.device.budget_cap());
        let before = self.settings.clone();
        self.adopt(scene, particles, capacity)?;
        self.settings.style.fluid.debug = before.style.fluid.debug;
        self.quality.rebase(&Knobs::of(&self.settings), false);
        self.apply_quality();
        Ok(())
    }

    /// Runs `scene` at `particles` in place, with room for at least `capacity`, keeping what
    /// a scene does not hold (the tool, the render scale); on refusal nothing changes.
    pub(super) fn adopt(
        &mut self,
        scene: Scene,
        particles: u32,
        capacity: usize,
    ) -> Result<(), AppError> {
        let before = self.settings.clone();
        let spacing = scene.spacing;
        self.settings =
            Settings::from_scene(scene, particles, before.render_scale).keeping(&before);
        let result = self.rebuild(spacing, capacity);
        if result.is_err() {
            self.settings = before;
        }
        result
    }
}
