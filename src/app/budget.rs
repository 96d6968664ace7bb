//! How much simulated time a frame may ask for: a substep budget that follows how long frames
//! take, so a slow device runs in slow motion instead of spiralling into ever longer frames.

use crate::sim::params::{Params, MAX_SUBSTEPS};

/// Frame times that shrink or grow the budget at a 60 fps target, s: above the first the
/// device is falling behind, below the second it has room. Other targets scale them, so a
/// 30 Hz display's 33 ms frames still have room.
pub const FRAME_TOO_SLOW: f64 = 0.045;
pub const FRAME_HAS_ROOM: f64 = 0.025;
/// Longest wall-clock frame the solver catches up on, s.
pub const MAX_FRAME: f64 = 1.0 / 30.0;
/// The same where the solver runs beside the page's frames (the CPU twin in a worker): a
/// page drawing at 10 fps still shows real time when the worker keeps up.
pub const MAX_FRAME_BESIDE: f64 = 0.1;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SubstepBudget {
    /// Most substeps a frame may run.
    substeps: u32,
    /// The frame rate frames are judged against.
    target_fps: u32,
}

impl Default for SubstepBudget {
    /// Starts low and grows while frames are quick, so a slow device never begins with a run
    /// of multi-second frames.
    fn default() -> Self {
        Self {
            substeps: 1,
            target_fps: 60,
        }
    }
}

impl SubstepBudget {
    pub fn substeps(&self) -> u32 {
        self.substeps
    }

    /// Judges frames against `fps` (adaptive quality's target) from now on.
    pub fn set_target_fps(&mut self, fps: u32) {
        self.target_fps = fps.max(1);
    }

    /// Wall time the frame after one that took `elapsed` seconds may integrate: shrinks the
    /// budget by a quarter after a slow frame, grows it by an eighth (at least one) after a
    /// quick one, never below the `substeps` parameter.
    pub fn allow(&mut self, elapsed: f64, params: &Params) -> f64 {
        self.allow_beside(elapsed, elapsed, MAX_FRAME, params)
    }

    /// As [`Self::allow`], for a solver whose own time for the last frame's substeps,
    /// `cost` seconds, is not the frame's (a worker beside the page): that time grows or
    /// shrinks the budget, and a frame may integrate up to `max_frame`.
    pub fn allow_beside(
        &mut self,
        elapsed: f64,
        cost: f64,
        max_frame: f64,
        params: &Params,
    ) -> f64 {
        let floor = params.substeps.max(1);
        let cost = if cost.is_finite() {
            cost
        } else {
            f64::INFINITY
        };
        let scale = 60.0 / f64::from(self.target_fps);
        if cost > FRAME_TOO_SLOW * scale {
            self.substeps = (self.substeps * 3 / 4).max(floor);
        } else if cost < FRAME_HAS_ROOM * scale {
            let grown = self.substeps + (self.substeps / 8).max(1);
            self.substeps = grown.min(MAX_SUBSTEPS);
        }
        let per_substep = f64::from(params.max_dt()) / f64::from(params.time_scale).max(1e-6);
        let elapsed = if elapsed.is_finite() {
            elapsed.max(0.0)
        } else {
            0.0
        };
        elapsed
            .min(max_frame)
            .min(f64::from(self.substeps.max(floor)) * per_substep)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slow_frames_shrink_the_budget_to_the_floor_and_quick_ones_grow_it() {
        let p = Params::default();
        let mut b = SubstepBudget::default();
        for _ in 0..200 {
            b.allow(0.016, &p);
        }
        assert_eq!(b.substeps(), MAX_SUBSTEPS);
        // Quick frames ask for all of their wall time.
        assert!((b.allow(0.016, &p) - 0.016).abs() < 1e-9);
        for _ in 0..50 {
            b.allow(0.5, &p);
        }
        assert_eq!(b.substeps(), p.substeps);
        // A slow device integrates only what its budget covers: slow motion.
        let per_substep = f64::from(p.max_dt());
        let t = b.allow(0.5, &p);
        assert!(t <= f64::from(p.substeps) * per_substep + 1e-9, "{t}");
        assert!(t <= MAX_FRAME);
    }

    #[test]
    fn a_worker_that_keeps_up_follows_slow_frames_in_real_time() {
        let p = Params::default();
        let mut b = SubstepBudget::default();
        // Frames every 80 ms on the page, 20 ms of solver work each in the worker.
        let mut t = 0.0;
        for _ in 0..100 {
            t = b.allow_beside(0.08, 0.02, MAX_FRAME_BESIDE, &p);
        }
        assert!((t - 0.08).abs() < 1e-9, "{t}");
        // The worker falling behind shrinks the budget to the floor: slow motion.
        for _ in 0..50 {
            t = b.allow_beside(0.08, 0.2, MAX_FRAME_BESIDE, &p);
        }
        assert_eq!(b.substeps(), p.substeps);
        assert!(t <= f64::from(p.substeps) * f64::from(p.max_dt()) + 1e-9);
        // A long pause integrates at most the cap.
        let mut b = SubstepBudget::default();
        for _ in 0..100 {
            b.allow_beside(0.01, 0.001, MAX_FRAME_BESIDE, &p);
        }
        assert!(b.allow_beside(5.0, 0.001, MAX_FRAME_BESIDE, &p) <= MAX_FRAME_BESIDE);
        assert!(b
            .allow_beside(0.05, f64::NAN, MAX_FRAME_BESIDE, &p)
            .is_finite());
    }

    #[test]
    fn at_a_30_fps_target_33_ms_frames_grow_the_budget_to_real_speed() {
        let p = Params::default();
        let mut b = SubstepBudget::default();
        b.set_target_fps(30);
        let mut t = 0.0;
        for _ in 0..100 {
            t = b.allow(1.0 / 30.0, &p);
        }
        assert!((t - 1.0 / 30.0).abs() < 1e-9, "{t}");
        // At 60 the same frames are no room, and the budget stays where it started.
        let mut b = SubstepBudget::default();
        for _ in 0..100 {
            t = b.allow(1.0 / 30.0, &p);
        }
        assert_eq!(b.substeps(), 1);
        assert!(t < 1.0 / 30.0, "{t}");
    }

    #[test]
    fn nonsense_frame_times_integrate_nothing_harmful() {
        let p = Params::default();
        let mut b = SubstepBudget::default();
        for e in [f64::NAN, -1.0, f64::INFINITY, 0.0] {
            let t = b.allow(e, &p);
            assert!(t.is_finite() && (0.0..=MAX_FRAME).contains(&t), "{e}: {t}");
        }
    }
}
