//! Frame timing and what `stats()` reports.

use std::collections::VecDeque;

/// Frames the fps and frame-time figures average over.
const FRAME_WINDOW: usize = 60;

/// Wall-clock frame times of the last [`FRAME_WINDOW`] frames.
#[derive(Clone, Debug, Default)]
pub struct FrameClock {
    times: VecDeque<f64>,
    last: Option<f64>,
    first: Option<f64>,
}

impl FrameClock {
    /// Records a frame at `now` ms; returns the seconds since the previous one (1/60 for the
    /// first; never negative or non-finite).
    pub fn tick(&mut self, now: f64) -> f64 {
        let elapsed = self
            .last
            .map_or(1.0 / 60.0, |t| (now - t) / 1000.0)
            .max(0.0);
        let elapsed = if elapsed.is_finite() { elapsed } else { 0.0 };
        if now.is_finite() {
            self.last = Some(now);
            self.first.get_or_insert(now);
        }
        self.times.push_back(elapsed);
        if self.times.len() > FRAME_WINDOW {
            self.times.pop_front();
        }
        elapsed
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
    /// PBF's Jacobi iterations per substep; none for WCSPH.
    pub iterations: Option<u32>,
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
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_clock_averages_recent_frames_and_ignores_nonsense() {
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
}
