//! How a frame is split into substeps: each solver's largest stable step, and the plan of
//! substeps a frame of wall time gets.

use super::params::{Params, MAX_FRAME_SECONDS, MAX_SUBSTEPS};
use super::solvers::kind;
use serde::Serialize;

/// The substeps one frame runs and the dt of each.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StepPlan {
    pub substeps: u32,
    /// Seconds of simulated time per substep.
    pub dt: f32,
    /// True when [`MAX_SUBSTEPS`] was not enough and simulated time runs slower than asked.
    pub slowed: bool,
}

impl Params {
    /// Largest stable substep, s: the solver's own limit ([`super::solvers::SolverKind::max_dt`]).
    pub fn max_dt(&self) -> f32 {
        kind(self.solver).max_dt(self)
    }

    /// How one frame of `frame_seconds` wall time is split into substeps.
    pub fn plan(&self, frame_seconds: f32) -> StepPlan {
        let wall = if frame_seconds.is_finite() {
            frame_seconds.clamp(0.0, MAX_FRAME_SECONDS)
        } else {
            0.0
        };
        let sim = wall * self.time_scale;
        let max_dt = self.max_dt();
        let wanted = (sim / max_dt).ceil().max(1.0);
        let substeps = (wanted as u32).clamp(self.substeps.max(1), MAX_SUBSTEPS);
        let dt = (sim / substeps as f32).min(max_dt);
        StepPlan {
            substeps,
            dt,
            slowed: dt * (substeps as f32) < sim * 0.999,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Solver;

    #[test]
    fn plan_respects_cfl_and_caps() {
        let p = Params::default();
        let plan = p.plan(1.0 / 60.0);
        assert!(plan.dt <= p.max_dt());
        assert!((plan.dt * plan.substeps as f32 - 1.0 / 60.0).abs() < 1e-6);
        assert!(!plan.slowed);
        let stiff = Params {
            stiffness: 1e6,
            solver: Solver::Wcsph,
            ..Params::default()
        };
        let plan = stiff.plan(1.0 / 60.0);
        assert_eq!(plan.substeps, MAX_SUBSTEPS);
        assert!(plan.slowed);
        assert_eq!(p.plan(f32::NAN).dt, 0.0);
        assert!(p.plan(10.0).dt * p.plan(10.0).substeps as f32 <= MAX_FRAME_SECONDS + 1e-6);
    }
}
