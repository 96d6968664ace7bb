//! Frame timing and what `stats()` reports.

use super::{App, Engine};
use crate::render::camera::from_ndc;
use glam::{Vec2, Vec3};
use std::collections::VecDeque;

/// Frames the fps and frame-time figures average over.
const FRAME_WINDOW: usize = 60;
/// What the first frame, and the first after a gap, counts as having taken, s: one frame of a
/// 60 Hz display.
pub const NOMINAL_FRAME: f64 = 1.0 / 60.0;
/// A frame longer than this, s, and [`GAP_FACTOR`] times the recent mean is a gap, not a frame:
/// animation frames stopped (a hidden tab, a sleeping laptop, a background iframe, a debugger)
/// and the time away is not simulated. A device that is steadily this slow is not gapped,
/// because its own mean follows it.
pub const GAP: f64 = 0.5;
pub const GAP_FACTOR: f64 = 4.0;

/// Wall-clock frame times of the last [`FRAME_WINDOW`] frames.
#[derive(Clone, Debug, Default)]
pub struct FrameClock {
    times: VecDeque<f64>,
    last: Option<f64>,
    first: Option<f64>,
}

impl FrameClock {
    /// Records a frame at `now` ms; returns the seconds the frame stands for: the time since
    /// the previous one, or one typical frame (the recent mean, [`NOMINAL_FRAME`] before there
    /// is one) for the first frame, the first after [`suspend`](Self::suspend) and one after a
    /// gap. Never negative or non-finite. Those stand-ins are not averaged into fps, so the
    /// figures describe frames the device drew.
    pub fn tick(&mut self, now: f64) -> f64 {
        let typical = if self.times.is_empty() {
            NOMINAL_FRAME
        } else {
            self.mean()
        };
        let since = self.last.map(|t| (now - t) / 1000.0);
        if now.is_finite() {
            self.last = Some(now);
            self.first.get_or_insert(now);
        }
        let elapsed = match since {
            None => return typical,
            Some(s) if !s.is_finite() || s < 0.0 => 0.0,
            Some(s) if s > GAP && s > GAP_FACTOR * typical && !self.times.is_empty() => {
                return typical;
            }
            Some(s) => s,
        };
        self.times.push_back(elapsed);
        if self.times.len() > FRAME_WINDOW {
            self.times.pop_front();
        }
        elapsed
    }

    /// Animation frames stop here (the page was hidden): the next frame is the first after a
    /// gap, however long the gap turns out to be.
    pub fn suspend(&mut self) {
        self.last = None;
    }

    /// Mean frame time, s.
    pub fn mean(&self) -> f64 {
        self.times.iter().sum::<f64>() / self.times.len().max(1) as f64
    }

    pub fn fps(&self) -> f64 {
        let m = self.mean();
        if m > 0.0 {
            1.0 / m
        } else {
            0.0
        }
    }

    /// When the first frame ran, ms.
    pub fn first(&self) -> Option<f64> {
        self.first
    }
}

#[derive(Clone, Debug, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Stats {
    pub fps: f64,
    pub frame_ms: f64,
    pub particles: u32,
    pub sim_time: f64,
    /// `pbf` or `wcsph`.
    pub solver: &'static str,
    /// PBF's Jacobi iterations per substep over the latest frame that came back (they stop
    /// at the density tolerance); none for WCSPH.
    pub iterations: Option<f32>,
    /// PBF's most iterations per substep; none for WCSPH.
    pub iteration_cap: Option<u32>,
    /// PBF's mean and largest compression (ρ/ρ0 − 1) when its iterations stopped.
    pub density_error: Option<[f32; 2]>,
    pub substeps: u32,
    pub dt: f32,
    /// True when simulated time runs slower than wall time (the device cannot keep up).
    pub slowed: bool,
    /// Simulated seconds per wall second.
    pub realtime: f64,
    pub paused: bool,
    pub interacting: bool,
    /// Where the push/pull tool acts, m, while it is held on the fluid.
    pub tool: Option<[f32; 3]>,
    /// Drawing-buffer size, device pixels.
    pub canvas: [u32; 2],
    /// GPU ms per solver pass over the last timed frame, where timestamps exist.
    pub gpu_ms: Option<Vec<(String, f64)>>,
    /// GPU ms per render pass of the current mode over the last timed frame.
    pub render_gpu_ms: Option<Vec<(String, f64)>>,
    /// Samples per axis of the density volume the current mode draws from, if any.
    pub volume: Option<[u32; 3]>,
    /// Whether this adapter can time passes at all.
    pub timestamps: bool,
    pub adapter: String,
    /// GPU buffers and textures alive in this page (or process): flat while nothing leaks.
    pub gpu_buffers: usize,
    pub gpu_textures: usize,
    /// When the first frame ran, ms after the page started loading.
    pub first_frame_ms: Option<f64>,
    /// `webgpu`, or `cpu` where the solver's CPU twin runs (in a worker) and WebGL2 draws.
    pub path: &'static str,
    /// What runs the substeps, in words.
    pub backend: String,
    /// Wall ms the CPU twin took for the last frame's substeps, on the CPU path.
    pub cpu_step_ms: Option<f32>,
    /// Adaptive quality: its level, target and why it did what it did.
    pub quality: super::quality::Status,
    /// Whether tilt gravity is off, waiting for a sensor reading, or on.
    pub tilt: super::tilt::TiltState,
    /// The gravity the simulation runs with, m/s².
    pub gravity: [f32; 3],
    /// Animation frames run (stepped and drawn) since the app started.
    pub frames: u64,
}

impl App {
    /// Where a world point shows on the canvas, CSS pixels from its top left.
    pub fn project(&self, p: Vec3) -> Option<Vec2> {
        self.camera
            .project(p, self.aspect())
            .map(|ndc| from_ndc(ndc, self.viewport))
    }

    pub fn stats(&self) -> Stats {
        let plan = self.sim.last_plan();
        let named = |t: &Option<crate::gpu::PassTimings>| {
            t.as_ref().map(|t| {
                t.stages
                    .iter()
                    .map(|(s, ms)| (s.to_string(), *ms))
                    .collect()
            })
        };
        Stats {
            fps: self.clock.fps(),
            frame_ms: self.clock.mean() * 1000.0,
            particles: self.sim.particle_count(),
            sim_time: self.sim.time(),
            solver: self.sim.params().solver.name(),
            iterations: self.solve.map(|s| s.mean_iterations()),
            iteration_cap: crate::sim::solvers::kind(self.sim.params().solver)
                .iterates()
                .then_some(self.sim.params().iterations),
            density_error: self.solve.map(|s| s.error),
            substeps: plan.substeps,
            dt: plan.dt,
            slowed: plan.slowed || self.realtime < 0.95 * f64::from(self.sim.params().time_scale),
            realtime: self.realtime,
            paused: self.paused,
            interacting: self.gestures.interacting(),
            tool: self.sim.pointer().map(|p| p.point.to_array()),
            canvas: [self.drawing.0, self.drawing.1],
            gpu_ms: named(&self.timings),
            render_gpu_ms: named(&self.render_timings),
            volume: match &self.engine {
                Engine::Gpu(g) => g.renderer.method().and_then(|m| m.volume_samples()),
                Engine::Host { .. } => None,
            },
            timestamps: self.sim.has_timestamps(),
            path: match self.engine {
                Engine::Gpu(_) => "webgpu",
                Engine::Host { .. } => "cpu",
            },
            backend: self.sim.describe(),
            cpu_step_ms: self.sim.step_ms(),
            adapter: self.device.adapter.clone(),
            gpu_buffers: crate::gpu::track::live().buffers,
            gpu_textures: crate::gpu::track::live().textures,
            first_frame_ms: self.clock.first(),
            quality: self.quality.status(),
            tilt: self.tilt.state(),
            gravity: self.gravity.to_array(),
            frames: self.frames,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    pub(super) fn the_clock_averages_recent_frames_and_ignores_nonsense() {
        let mut c = FrameClock::default();
        assert!((c.tick(1000.0) - 1.0 / 60.0).abs() < 1e-12);
        for i in 1..=100 {
            c.tick(1000.0 + 20.0 * f64::from(i));
        }
        assert!((c.fps() - 50.0).abs() < 1e-6, "{}", c.fps());
        assert_eq!(c.tick(0.0), 0.0, "time going backwards is no frame time");
        assert_eq!(c.tick(f64::NAN), 0.0);
        assert_eq!(c.first(), Some(1000.0));
    }

    /// Ticks `n` frames `ms` apart after `now`; returns the last one's time.
    pub(super) fn run(c: &mut FrameClock, mut now: f64, n: usize, ms: f64) -> f64 {
        for _ in 0..n {
            now += ms;
            c.tick(now);
        }
        now
    }

    #[test]
    pub(super) fn a_gap_counts_as_one_frame_and_leaves_the_figures_alone() {
        let mut c = FrameClock::default();
        let now = run(&mut c, 0.0, 61, 1000.0 / 60.0);
        let fps = c.fps();
        // Ten seconds without animation frames, unannounced: one frame's time, not ten seconds.
        let step = c.tick(now + 10_000.0);
        assert!((step - 1.0 / 60.0).abs() < 1e-9, "{step}");
        assert!((c.fps() - fps).abs() < 1e-9);
        // The frames after it are measured again.
        assert!((c.tick(now + 10_020.0) - 0.020).abs() < 1e-9);
        // Announced: however short the gap, the first frame after it is one typical frame.
        let now = run(&mut c, now + 10_020.0, 60, 20.0);
        c.suspend();
        assert!((c.tick(now + 300.0) - 0.020).abs() < 1e-9);
        assert!((c.fps() - 50.0).abs() < 1e-6, "{}", c.fps());
    }

    #[test]
    pub(super) fn a_device_that_is_steadily_slow_is_measured_not_gapped() {
        let mut c = FrameClock::default();
        assert_eq!(c.tick(0.0), NOMINAL_FRAME);
        // Second-long frames from the start: every one of them is a frame.
        for i in 1..=10 {
            assert_eq!(c.tick(1000.0 * f64::from(i)), 1.0);
        }
        assert!((c.fps() - 1.0).abs() < 1e-9);
        // Its own gap is judged against its own frames.
        assert_eq!(c.tick(13_000.0), 3.0);
        assert_eq!(c.tick(30_000.0), c.mean());
    }
}
