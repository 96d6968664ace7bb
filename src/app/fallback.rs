//! What the app does when the GPU refuses an allocation: the next smaller budget (half the
//! particles, half the render scale), and the drawing buffer sized to the memory the device
//! admits, so a failure or a huge canvas shows less detail rather than a blank canvas.

use super::startup::MIN_PARTICLES;
use crate::gpu::scope::Check;

/// What a watched block allocated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Allocation {
    /// The simulation's buffers, for this many particles.
    Simulation(u32),
    /// The render targets and the render method's resources, at this drawing-buffer size.
    Render((u32, u32)),
}

/// An allocation whose answer from the GPU is on its way.
pub struct Pending {
    pub what: Allocation,
    pub check: Check,
}

/// The particle budget to try after `particles` failed, or `None` at the floor.
pub fn fewer_particles(particles: u32) -> Option<u32> {
    (particles > MIN_PARTICLES).then(|| (particles / 2).max(MIN_PARTICLES))
}

/// The render scale to try after `scale` failed, or `None` at the floor `min`.
pub fn smaller_scale(scale: f32, min: f32) -> Option<f32> {
    (scale > min).then(|| (scale / 2.0).max(min))
}

/// Bytes the render targets may take: the largest single allocation the device admits
/// (`max_buffer_size`: 256 MiB on a device with WebGPU's defaults, such as a phone, up to
/// the 1 GiB Tidepool asks for), which keeps them within what its memory was sized for.
pub fn render_budget(limits: &wgpu::Limits) -> u64 {
    limits.max_buffer_size
}

/// `size` shrunk, keeping its shape, until `bytes_per_pixel` for each pixel fits `budget`.
pub fn within_budget(size: (u32, u32), bytes_per_pixel: u64, budget: u64) -> (u32, u32) {
    let pixels = u64::from(size.0) * u64::from(size.1);
    if pixels * bytes_per_pixel <= budget {
        return size;
    }
    let scale = ((budget / bytes_per_pixel) as f64 / pixels as f64).sqrt();
    let side = |v: u32| ((f64::from(v) * scale).floor() as u32).max(1);
    (side(size.0), side(size.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budgets_halve_down_to_their_floor() {
        assert_eq!(fewer_particles(12_000), Some(6_000));
        assert_eq!(fewer_particles(MIN_PARTICLES + 1), Some(MIN_PARTICLES));
        assert_eq!(fewer_particles(MIN_PARTICLES), None);
        assert_eq!(smaller_scale(1.0, 0.25), Some(0.5));
        assert_eq!(smaller_scale(0.3, 0.25), Some(0.25));
        assert_eq!(smaller_scale(0.25, 0.25), None);
    }

    #[test]
    fn a_huge_canvas_is_shrunk_to_the_budget_keeping_its_shape() {
        let budget = 256 << 20;
        let (w, h) = within_budget((8000, 4000), 48, budget);
        assert!(u64::from(w) * u64::from(h) * 48 <= budget, "{w}×{h}");
        assert!(
            u64::from(w + 2) * u64::from(h + 1) * 48 > budget,
            "{w}×{h} is needlessly small"
        );
        assert_eq!((w as f32 / h as f32 * 100.0).round(), 200.0);
        assert_eq!(within_budget((1280, 720), 48, budget), (1280, 720));
    }
}
