//! The frame: resizing, stepping the simulation with its budget, drawing, and the notices a
//! frame raises.

use super::fallback;
use super::fallback::Allocation;
use super::{budget, App, Engine, OnGpu, Sprites, HOST_RENDER_BUDGET, HOST_TARGET_BYTES};
use crate::render::Frame;
use glam::Vec2;

impl App {
    /// The drawing-buffer size for a canvas of `css` pixels at `pixel_ratio` device pixels
    /// per CSS pixel: the render scale applied, within the device's texture limit. Call once
    /// per frame before [`Self::frame`]; returns the new size when it changed.
    pub fn resize(&mut self, css: Vec2, pixel_ratio: f64) -> Option<(u32, u32)> {
        let css = if css.is_finite() {
            css.max(Vec2::ONE)
        } else {
            Vec2::ONE
        };
        let ratio = if pixel_ratio.is_finite() && pixel_ratio > 0.0 {
            pixel_ratio as f32
        } else {
            1.0
        } * self.settings.render_scale;
        let (max, target_bytes, render_budget) = match &self.engine {
            Engine::Gpu(g) => (
                g.ctx.device.limits().max_texture_dimension_2d,
                g.target_bytes,
                g.render_budget,
            ),
            Engine::Host { max_texture } => (*max_texture, HOST_TARGET_BYTES, HOST_RENDER_BUDGET),
        };
        let asked = (
            ((css.x * ratio).round() as u32).clamp(1, max),
            ((css.y * ratio).round() as u32).clamp(1, max),
        );
        let size = fallback::within_budget(asked, target_bytes, render_budget);
        if size != asked && size != self.drawing {
            self.notify(format!(
                "The canvas needs {}×{} pixels, more than this GPU's {} MiB for drawing holds; \
                 drawing {}×{} and stretching it.",
                asked.0,
                asked.1,
                render_budget >> 20,
                size.0,
                size.1
            ));
        }
        let reshaped = css != self.viewport;
        self.viewport = css;
        if reshaped && self.auto_framed {
            self.reset_view();
        }
        (size != self.drawing).then(|| {
            self.drawing = size;
            size
        })
    }

    pub(super) fn aspect(&self) -> f32 {
        self.viewport.x / self.viewport.y
    }

    /// One animation frame at `now` ms: picks, the tool, and the simulation's step within
    /// the substep budget.
    pub fn frame(&mut self, now: f64) {
        let elapsed = self.clock.tick(now);
        if let Some(why) = self.sim.failure().filter(|_| !self.halted) {
            self.notify(format!(
                "The simulation stopped: {why}. Reloading the page starts it again."
            ));
            self.halted = true;
        }
        self.frames += 1;
        if let Some(notice) = self.sim.take_notice() {
            self.notify(notice);
        }
        if !self.settle() {
            return;
        }
        self.poll_pick();
        self.aim_tool();
        if let Some(t) = self.sim.timings() {
            self.timings = Some(t);
        }
        self.solve = self.sim.solve();
        if let Engine::Gpu(g) = &mut self.engine {
            self.render_timings = g.renderer.timings();
        }
        self.benchmark_frame(now);
        self.follow_tilt(elapsed);
        // A backend elsewhere still on the last frame: this frame's time goes to the next.
        if !self.sim.ready() {
            self.waited += elapsed;
            return;
        }
        let elapsed = std::mem::take(&mut self.waited) + elapsed;
        // A benchmark measures the simulation running; the user's pause comes back after it.
        let running = !self.paused || self.benchmarking();
        if running {
            let seconds = match self.engine {
                Engine::Gpu(_) => self.budget.allow(elapsed, self.sim.params()),
                Engine::Host { .. } => {
                    let cost = f64::from(self.sim.step_ms().unwrap_or(0.0)) / 1000.0;
                    let cap = budget::MAX_FRAME_BESIDE;
                    self.budget
                        .allow_beside(elapsed, cost, cap, self.sim.params())
                }
            };
            self.sim.step(seconds as f32);
            self.realtime = seconds * f64::from(self.sim.params().time_scale) / elapsed.max(1e-6);
        } else if self.steps_queued > 0 {
            self.steps_queued -= 1;
            self.sim.step(1.0 / 60.0);
        }
        if !self.benchmarking() {
            self.adapt_quality(elapsed, running);
        }
    }

    /// Animation frames stop until the next [`frame`](Self::frame) (the page is hidden): that
    /// frame then integrates one typical frame's time, not the time away.
    pub fn suspend(&mut self) {
        self.clock.suspend();
    }

    /// Whether [`Self::draw`] will draw this frame: a page that presents its canvas asks
    /// before taking a texture, so a frame that draws nothing never shows a blank one.
    pub fn drawable(&mut self) -> bool {
        self.settle()
    }

    /// Draws the current state into `target`, the drawing buffer's size, and submits it.
    pub fn draw(&mut self, target: &wgpu::TextureView) {
        if !self.settle() {
            return;
        }
        let now = (self.drawing, self.settings.style.resources());
        if self.drawn == Some(now) {
            self.encode_draw(target);
            return;
        }
        self.watched(Allocation::Render(self.drawing), |app| {
            app.encode_draw(target)
        });
        self.drawn = Some(now);
        self.settle();
    }

    /// What a page without WebGPU draws this frame; `None` on a GPU, where [`Self::draw`]
    /// does it, or while nothing may be drawn.
    pub fn sprites(&mut self) -> Option<Sprites<'_>> {
        if !matches!(self.engine, Engine::Host { .. }) || !self.settle() {
            return None;
        }
        let aspect = self.aspect();
        Some(Sprites {
            positions: self.sim.host_positions()?,
            radius: 0.5 * self.sim.spacing(),
            view: self.camera.view(),
            projection: self.camera.gl_projection(aspect),
            container: self.sim.container(),
            obstacles: self.sim.obstacles(),
        })
    }

    /// Adds a notice for the user; the page shows it ([`Self::take_new_notices`]).
    pub(super) fn notify(&mut self, notice: String) {
        self.notices.push(notice);
    }

    /// Notices added since the last call, for the page to show as they happen.
    pub fn take_new_notices(&mut self) -> Vec<String> {
        let fresh = self
            .notices
            .get(self.delivered..)
            .unwrap_or_default()
            .to_vec();
        self.delivered = self.notices.len();
        fresh
    }

    pub(super) fn encode_draw(&mut self, target: &wgpu::TextureView) {
        let Engine::Gpu(g) = &mut self.engine else {
            return;
        };
        let OnGpu { ctx, renderer, .. } = &mut **g;
        let Some(particles) = self.sim.gpu_buffers() else {
            return;
        };
        renderer.style = self.settings.style;
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        renderer.render(
            ctx,
            &mut encoder,
            target,
            self.drawing,
            &Frame {
                camera: &self.camera,
                container: self.sim.container(),
                particles,
                count: self.sim.particle_count(),
                particle_radius: 0.5 * self.sim.spacing(),
                field: crate::render::volume::FieldSource::of(&self.sim),
                obstacles: self.sim.obstacles(),
                time: self.sim.time(),
            },
        );
        ctx.queue.submit([encoder.finish()]);
        renderer.after_submit();
    }
}
