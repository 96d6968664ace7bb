//! How much simulated time a frame may ask for: a substep budget that follows how long frames
//! take, so a slow device runs in slow motion instead of spiralling into ever longer frames.

use crate::sim::params::{Params, MAX_SUBSTEPS};

/// Frame times that shrink or grow the budget, s: above the first the device is falling
/// behind, below the second it has room.
pub const FRAME_TOO_SLOW: f64 = 0.045;
pub const FRAME_HAS_ROOM: f64 = 0.025;
/// Longest wall-clock frame the solver catches up on, s.
pub const MAX_FRAME: f64 = 1.0 / 30.0;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SubstepBudget {
    /// Most substeps a frame may run.
    substeps: u32,
}

impl Default for SubstepBudget {
    /// Starts low and grows while frames are quick, so a slow device never begins with a run
    /// of multi-second frames.
    fn default() -> Self {
        Self { substeps: 1 }
    }
}

impl SubstepBudget {
    pub fn substeps(&self) -> u32 {
        self.substeps
    }

    /// Wall time the frame after one that took `elapsed` seconds may integrate: shrinks the
    /// budget by a quarter after a slow frame, grows it by an eighth (at least one) after a
    /// quick one, never below the `substeps` parameter.
    pub fn allow(&mut self, elapsed: f64, params: &Params) -> f64 {
        let floor = params.substeps.max(1);
        if elapsed > FRAME_TOO_SLOW {
            self.substeps = (self.substeps * 3 / 4).max(floor);
        } else if elapsed < FRAME_HAS_ROOM {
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
            .min(MAX_FRAME)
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
    fn nonsense_frame_times_integrate_nothing_harmful() {
        let p = Params::default();
        let mut b = SubstepBudget::default();
        for e in [f64::NAN, -1.0, f64::INFINITY, 0.0] {
            let t = b.allow(e, &p);
            assert!(t.is_finite() && (0.0..=MAX_FRAME).contains(&t), "{e}: {t}");
        }
    }
}
