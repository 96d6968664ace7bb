//! The benchmark in the app: it takes over the frame loop, sets each run up through the
//! same settings path the panel uses, and afterwards puts back the user's scene, settings,
//! camera and pause state.

use super::plan::{plan, Defaults};
use super::report::Report;
use super::{Observation, Progress, Runner, Step};
use crate::app::registry::Settings;
use crate::app::{App, AppError};
use crate::render::camera::OrbitCamera;
use crate::settings::{Effect, Value};

/// What a benchmark changes and gives back when it ends.
struct Saved {
    settings: Settings,
    spacing: f32,
    camera: OrbitCamera,
    auto_framed: bool,
    paused: bool,
}

pub struct Session {
    runner: Runner,
    saved: Saved,
}

/// The app's benchmark, if one ran.
#[derive(Default)]
pub enum Bench {
    #[default]
    Idle,
    Running(Box<Session>),
    /// Finished, cancelled or failed, until the host takes the outcome.
    Ended(Result<Report, AppError>),
}

impl App {
    /// Starts the benchmark with `options` (JSON, as `sim.benchmark(options)` takes them);
    /// from the next frame it runs instead of the user's scene. Returns what was changed
    /// from the options, in words.
    pub fn start_benchmark(&mut self, options: &str) -> Result<Vec<String>, AppError> {
        self.idle()?;
        if self.editing() {
            return Err(AppError::Refused(
                "close the scene builder before running the benchmark".into(),
            ));
        }
        let defaults = Defaults {
            particles: self.device.default_particles(),
            render_scale: self.settings.render_scale,
            limits: self.limits,
        };
        let plan = plan(options, &defaults).map_err(AppError::Refused)?;
        let notices = plan.notices.clone();
        let saved = Saved {
            settings: self.settings.clone(),
            spacing: self.sim.spacing(),
            camera: self.camera,
            auto_framed: self.auto_framed,
            paused: self.paused,
        };
        // Always loaded afresh, even when it is the scene running: the user's own changes
        // to it must not make one device's numbers incomparable with another's.
        if let Err(e) = self.apply_setting("scene", &Value::Text(plan.scene.into())) {
            return self.restore(saved).and(Err(e));
        }
        self.bench = Bench::Running(Box::new(Session {
            runner: Runner::new(plan),
            saved,
        }));
        Ok(notices)
    }

    pub fn benchmarking(&self) -> bool {
        matches!(self.bench, Bench::Running(_))
    }

    /// Refuses what would change the scene or settings under a running benchmark.
    pub(crate) fn idle(&self) -> Result<(), AppError> {
        if self.benchmarking() {
            return Err(AppError::Refused(
                "a benchmark is running: wait for it to finish or cancel it".into(),
            ));
        }
        Ok(())
    }

    pub fn benchmark_progress(&self) -> Option<Progress> {
        match &self.bench {
            Bench::Running(s) => s.runner.progress(),
            _ => None,
        }
    }

    /// Stops a running benchmark and gives the user's scene back; its outcome is an
    /// `AbortError`. Returns whether one was running.
    pub fn cancel_benchmark(&mut self) -> bool {
        let Bench::Running(session) = std::mem::take(&mut self.bench) else {
            return false;
        };
        let restored = self.restore(session.saved);
        self.bench = Bench::Ended(restored.and(Err(AppError::Cancelled(
            "the benchmark was cancelled".into(),
        ))));
        true
    }

    /// The finished benchmark's report, or why it has none; once.
    pub fn take_benchmark(&mut self) -> Option<Result<Report, AppError>> {
        match std::mem::take(&mut self.bench) {
            Bench::Ended(outcome) => Some(outcome),
            other => {
                self.bench = other;
                None
            }
        }
    }

    /// The benchmark's part of a frame at `now` ms, before the simulation steps.
    pub(crate) fn benchmark_frame(&mut self, now: f64) {
        let Bench::Running(session) = &mut self.bench else {
            return;
        };
        let observation = Observation {
            now,
            sim_time: self.sim.time(),
            substeps: self.sim.last_plan().substeps,
            count: self.sim.particle_count(),
            canvas: self.drawing,
            render: self.render_timings.clone(),
            solver: self.timings.clone(),
        };
        let outcome = match session.runner.observe(&observation) {
            Step::Continue => return,
            Step::Start(run) => match self.start_run(run) {
                Ok(()) => return,
                Err(e) => Err(e),
            },
            Step::Done => Ok(()),
        };
        let Bench::Running(session) = std::mem::take(&mut self.bench) else {
            return;
        };
        let report = session
            .runner
            .report(&self.device.adapter, self.timestamps());
        let restored = self.restore(session.saved);
        self.bench = Bench::Ended(outcome.and(restored).map(|()| report));
    }

    /// Applies a run's settings, the way the panel would, and starts the scene over so every
    /// run begins from the same state.
    fn start_run(&mut self, run: super::plan::Run) -> Result<(), AppError> {
        let changes = [
            ("particles", Value::Number(f64::from(run.particles))),
            ("solver", Value::Text(run.solver.into())),
            (
                "render_scale",
                Value::Number(crate::settings::shortest(run.scale)),
            ),
            ("render_mode", Value::Text(run.mode.name().into())),
        ];
        let mut restarted = false;
        for (name, value) in changes {
            if self.settings.get(name).as_ref() == Some(&value) {
                continue;
            }
            let effect = self.apply_setting(name, &value)?;
            restarted |= effect == Effect::Rebuild;
        }
        if !restarted {
            self.rebuild(self.sim.spacing(), 0)?;
        }
        Ok(())
    }

    /// The user's scene from its start, with their settings, camera and pause state.
    fn restore(&mut self, saved: Saved) -> Result<(), AppError> {
        self.settings = saved.settings;
        self.paused = saved.paused;
        let rebuilt = self.rebuild(saved.spacing, 0);
        self.camera = saved.camera;
        self.auto_framed = saved.auto_framed;
        rebuilt
    }
}
