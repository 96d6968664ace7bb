//! The in-app benchmark: a [`plan::Plan`] of runs, stepped through one animation frame at a
//! time by a [`Runner`] that tells the app when to set up the next run and measures each
//! one, then a [`report::Report`] with its CSV, share text and [`chart`]. None of it touches
//! the GPU; `session` drives it from the app.

pub mod chart;
pub mod plan;
pub mod report;
mod session;

pub(crate) use session::Bench;

use crate::gpu::PassTimings;
use plan::{Plan, Run};
use report::{describe, PassMs, Report, RunResult};
use serde::Serialize;

/// What the app saw at the start of one frame, before it steps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Observation {
    /// The frame's timestamp, ms.
    pub now: f64,
    /// Simulated seconds so far.
    pub sim_time: f64,
    /// Substeps the previous frame ran.
    pub substeps: u32,
    /// Particles simulated.
    pub count: u32,
    /// Drawing-buffer size, device pixels.
    pub canvas: (u32, u32),
    /// The latest timings of the current render method and of the solver.
    pub render: Option<PassTimings>,
    pub solver: Option<PassTimings>,
}

/// What the app does this frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Step {
    /// Set up this run (its settings, the scene from its start), then step and draw.
    Start(Run),
    /// Step and draw as usual.
    Continue,
    /// Every run is measured: [`Runner::report`] has the numbers.
    Done,
}

/// Where the benchmark is, for the page's progress line.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Progress {
    /// The run in progress, from 1.
    pub run: usize,
    pub runs: usize,
    pub mode: &'static str,
    pub solver: &'static str,
    pub particles: u32,
    pub scale: f32,
    /// Frames of this run done, warm-up included, of `frames`.
    pub frame: u32,
    pub frames: u32,
    pub warming_up: bool,
    /// `Benchmark 3 of 16: particles, PBF, 8 000 particles, scale 0.5 — frame 12/20`.
    pub text: String,
}

/// Mean GPU ms per pass over the readbacks of one timer taken after a run began.
#[derive(Clone, Debug, Default)]
struct Samples {
    /// The readback seen on the run's first frame. Timings up to one past it may come from a
    /// frame recorded before the run's settings applied (a readback in flight across the
    /// change), so they are skipped.
    baseline: Option<u64>,
    /// The last readback added.
    last: u64,
    sums: PassMs,
    n: u32,
}

impl Samples {
    fn begin(&mut self, t: Option<&PassTimings>) {
        self.baseline = t.map(|t| t.readback);
    }

    fn add(&mut self, t: Option<&PassTimings>) {
        let Some(t) = t else { return };
        // A timer whose readings were dropped (its passes renamed) shows none at first; the
        // first one it shows may still be from before the change.
        let baseline = *self.baseline.get_or_insert(t.readback.saturating_sub(1));
        if t.readback < baseline + 2 || t.readback <= self.last {
            return;
        }
        if self.n > 0
            && self
                .sums
                .iter()
                .map(|s| s.0)
                .ne(t.stages.iter().map(|s| s.0))
        {
            // Passes the run did not draw: not this run's timer.
            return;
        }
        if self.n == 0 {
            self.sums = t.stages.iter().map(|(name, _)| (*name, 0.0)).collect();
        }
        for (sum, (_, ms)) in self.sums.iter_mut().zip(&t.stages) {
            sum.1 += ms;
        }
        self.n += 1;
        self.last = t.readback;
    }

    fn mean(&self) -> Option<PassMs> {
        (self.n > 0).then(|| {
            self.sums
                .iter()
                .map(|(name, sum)| (*name, sum / f64::from(self.n)))
                .collect()
        })
    }
}

/// The numbers of the run in progress.
#[derive(Clone, Debug, Default)]
struct Measure {
    /// Frames of the run done.
    frame: u32,
    /// When its measured frames began: ms, simulated s.
    start: Option<(f64, f64)>,
    substeps: u64,
    render: Samples,
    solver: Samples,
}

/// Steps through a plan, one observation per animation frame.
pub struct Runner {
    plan: Plan,
    /// The run in progress, or the next to start.
    index: usize,
    current: Option<Measure>,
    results: Vec<RunResult>,
}

impl Runner {
    pub fn new(plan: Plan) -> Self {
        Self {
            plan,
            index: 0,
            current: None,
            results: Vec::new(),
        }
    }

    /// Takes in the frame the app is about to run; says what to do with it.
    pub fn observe(&mut self, o: &Observation) -> Step {
        let (warmup, frames) = (self.plan.warmup, self.plan.frames);
        if let (Some(m), Some(run)) = (self.current.as_mut(), self.plan.runs.get(self.index)) {
            m.frame += 1;
            if m.frame == 1 {
                m.render.begin(o.render.as_ref());
                m.solver.begin(o.solver.as_ref());
            } else {
                m.render.add(o.render.as_ref());
                m.solver.add(o.solver.as_ref());
            }
            if m.frame > warmup {
                m.substeps += u64::from(o.substeps);
            }
            if m.frame == warmup {
                m.start = Some((o.now, o.sim_time));
            }
            if m.frame < warmup + frames {
                return Step::Continue;
            }
            let result = finish(run, m, o, frames);
            self.results.push(result);
            self.current = None;
            self.index += 1;
        }
        match self.plan.runs.get(self.index) {
            Some(run) => {
                self.current = Some(Measure::default());
                Step::Start(*run)
            }
            None => Step::Done,
        }
    }

    pub fn progress(&self) -> Option<Progress> {
        let run = self.plan.runs.get(self.index)?;
        let (warmup, frames) = (self.plan.warmup, self.plan.frames);
        let frame = self.current.as_ref().map_or(0, |m| m.frame);
        let warming_up = frame < warmup;
        let label = describe(run.mode.name(), run.solver, run.particles, run.scale);
        let at = if warming_up {
            format!("warming up {}/{warmup}", frame + 1)
        } else {
            format!("frame {}/{frames}", frame - warmup + 1)
        };
        Some(Progress {
            run: self.index + 1,
            runs: self.plan.runs.len(),
            mode: run.mode.name(),
            solver: run.solver,
            particles: run.particles,
            scale: run.scale,
            frame,
            frames: warmup + frames,
            warming_up,
            text: format!(
                "Benchmark {} of {}: {label} — {at}",
                self.index + 1,
                self.plan.runs.len()
            ),
        })
    }

    /// The results so far, as a report on `adapter`.
    pub fn report(&self, adapter: &str, timestamps: bool) -> Report {
        Report {
            adapter: adapter.into(),
            timestamps,
            scene: self.plan.scene,
            frames: self.plan.frames,
            warmup: self.plan.warmup,
            notices: self.plan.notices.clone(),
            runs: self.results.clone(),
        }
    }
}

/// One run's result from its measure, at the observation after its last measured frame.
fn finish(run: &Run, m: &Measure, o: &Observation, frames: u32) -> RunResult {
    let (t0, sim0) = m.start.unwrap_or((o.now, o.sim_time));
    let wall_ms = o.now - t0;
    let timed = wall_ms.is_finite() && wall_ms > 0.0;
    let per_second = |x: f64| {
        let r = x / (wall_ms / 1000.0);
        if timed && r.is_finite() {
            r.max(0.0)
        } else {
            0.0
        }
    };
    RunResult {
        mode: run.mode.name(),
        solver: run.solver,
        particles: run.particles,
        count: o.count,
        scale: run.scale,
        canvas: [o.canvas.0, o.canvas.1],
        frames,
        fps: per_second(f64::from(frames)),
        frame_ms: if timed {
            wall_ms / f64::from(frames)
        } else {
            0.0
        },
        substeps: m.substeps as f64 / f64::from(frames),
        realtime: per_second(o.sim_time - sim0),
        render_gpu_ms: m.render.mean(),
        solver_gpu_ms: m.solver.mean(),
    }
}

#[cfg(test)]
mod tests {
    use super::plan::{plan, Defaults};
    use super::*;
    use crate::app::registry::Limits;

    fn small_plan(json: &str) -> Plan {
        let defaults = Defaults {
            particles: 1_000,
            render_scale: 1.0,
            limits: Limits {
                spacing: 0.015,
                max_particles: 100_000,
                render: crate::render::method::RenderCaps::WEBGPU,
            },
        };
        plan(json, &defaults).unwrap()
    }

    fn timings(names: &[&'static str], ms: f64, readback: u64) -> PassTimings {
        PassTimings {
            substeps: 1,
            stages: names.iter().map(|n| (*n, ms)).collect(),
            readback,
        }
    }

    /// A device drawing a frame every `frame_ms`, simulating 8 ms per frame, whose render
    /// timer reads back a new reading every frame: that of the run in progress, except that
    /// its first two readings after a change are still the previous run's (one shown when
    /// the change came, one in flight across it).
    struct FakeApp {
        now: f64,
        sim_time: f64,
        frame_ms: f64,
        readback: u64,
        stale: Option<PassTimings>,
        stale_frames: u32,
        fresh: Option<PassTimings>,
        run: Option<Run>,
        starts: Vec<Run>,
    }

    impl FakeApp {
        fn new(frame_ms: f64) -> Self {
            Self {
                now: 1000.0,
                sim_time: 0.0,
                frame_ms,
                readback: 7,
                stale: None,
                stale_frames: 0,
                fresh: None,
                run: None,
                starts: Vec::new(),
            }
        }

        fn observation(&mut self, gpu: bool) -> Observation {
            let render = if gpu {
                self.readback += 1;
                let stale = self.stale_frames > 0;
                self.stale_frames = self.stale_frames.saturating_sub(1);
                let reading = if stale { &self.stale } else { &self.fresh };
                reading.clone().map(|mut t| {
                    t.readback = self.readback;
                    t
                })
            } else {
                None
            };
            Observation {
                now: self.now,
                sim_time: self.sim_time,
                substeps: 3,
                count: self.run.map_or(0, |r| r.particles - 5),
                canvas: (200, 100),
                render,
                solver: None,
            }
        }

        /// Runs `runner` to the end; returns the frames it took.
        fn drive(&mut self, runner: &mut Runner, gpu: bool) -> u32 {
            for frame in 0.. {
                let o = self.observation(gpu);
                match runner.observe(&o) {
                    Step::Done => return frame,
                    Step::Start(run) => {
                        self.starts.push(run);
                        self.stale = self.fresh.take().or(Some(timings(&["old"], 99.0, 0)));
                        self.stale_frames = 2;
                        let ms = run.scale as f64 * 10.0;
                        self.fresh = Some(timings(&run.mode.passes(), ms, 0));
                        self.run = Some(run);
                    }
                    Step::Continue => {}
                }
                self.now += self.frame_ms;
                self.sim_time += 0.008;
            }
            unreachable!()
        }
    }

    #[test]
    fn every_run_is_started_once_in_order_and_measured_over_its_frames() {
        let p = small_plan(r#"{"frames": 10, "warmup": 2, "scales": [0.5, 1]}"#);
        let mut runner = Runner::new(p.clone());
        let mut app = FakeApp::new(20.0);
        let frames = app.drive(&mut runner, true);
        assert_eq!(app.starts, p.runs);
        assert_eq!(frames as usize, p.runs.len() * 12);
        let report = runner.report("Fake", true);
        assert_eq!(report.runs.len(), p.runs.len());
        for (r, run) in report.runs.iter().zip(&p.runs) {
            assert_eq!(
                r.label(),
                describe(run.mode.name(), run.solver, run.particles, run.scale)
            );
            assert!((r.fps - 50.0).abs() < 1e-9, "{}", r.fps);
            assert!((r.frame_ms - 20.0).abs() < 1e-9);
            assert!((r.realtime - 0.4).abs() < 1e-9, "{}", r.realtime);
            assert_eq!(r.substeps, 3.0);
            assert_eq!(r.count, run.particles - 5);
            assert_eq!(r.canvas, [200, 100]);
            // Only this run's passes, at this run's cost: the stale reading was skipped.
            let gpu = r.render_gpu_ms.as_ref().expect("timings were read back");
            let names: Vec<&str> = gpu.iter().map(|p| p.0).collect();
            assert_eq!(names, run.mode.passes());
            for (_, ms) in gpu {
                assert!((ms - f64::from(run.scale) * 10.0).abs() < 1e-9, "{ms}");
            }
            assert_eq!(r.solver_gpu_ms, None);
        }
    }

    #[test]
    fn without_timestamps_the_runs_still_have_fps_and_frame_times() {
        let p = small_plan(r#"{"frames": 3, "warmup": 1}"#);
        let mut runner = Runner::new(p);
        FakeApp::new(40.0).drive(&mut runner, false);
        let report = runner.report("Fake", false);
        assert!(!report.gpu_measured());
        for r in &report.runs {
            assert!((r.fps - 25.0).abs() < 1e-9);
            assert!(r.render_gpu_ms.is_none() && r.solver_gpu_ms.is_none());
        }
    }

    #[test]
    fn nonsense_clocks_give_zeros_not_nan() {
        let p = small_plan(r#"{"frames": 3, "warmup": 1, "modes": "particles", "solvers": "pbf"}"#);
        for clock in [f64::NAN, 0.0, -5.0] {
            let mut runner = Runner::new(p.clone());
            let mut app = FakeApp::new(clock);
            app.drive(&mut runner, true);
            for r in runner.report("Fake", true).runs {
                for x in [r.fps, r.frame_ms, r.realtime, r.substeps] {
                    assert!(x.is_finite() && x >= 0.0, "{clock}: {r:?}");
                }
            }
        }
    }

    #[test]
    fn readings_from_before_a_run_are_never_counted() {
        let mut s = Samples::default();
        let t = |ms, readback| timings(&["scene"], ms, readback);
        // On the run's first frame the timer shows readback 4; 5 may have been in flight.
        s.begin(Some(&t(100.0, 4)));
        s.add(Some(&t(100.0, 4)));
        s.add(Some(&t(100.0, 5)));
        assert!(s.mean().is_none());
        s.add(Some(&t(2.0, 6)));
        s.add(Some(&t(2.0, 6)));
        s.add(Some(&t(4.0, 8)));
        assert_eq!(s.mean(), Some(vec![("scene", 3.0)]));
        // A timer with no reading at first: its first reading may be old, the next is not.
        let mut s = Samples::default();
        s.begin(None);
        s.add(None);
        s.add(Some(&t(100.0, 40)));
        s.add(Some(&t(1.0, 41)));
        assert_eq!(s.mean(), Some(vec![("scene", 1.0)]));
        // Readings of other passes are not this run's.
        s.add(Some(&timings(&["sort"], 50.0, 42)));
        assert_eq!(s.mean(), Some(vec![("scene", 1.0)]));
    }

    #[test]
    fn progress_names_the_run_and_the_frame() {
        let p = small_plan(
            r#"{"frames": 4, "warmup": 2, "modes": "particles", "solvers": "pbf", "particles": 8000, "scales": 0.5}"#,
        );
        let mut runner = Runner::new(p);
        let mut app = FakeApp::new(16.0);
        let first = runner.progress().unwrap();
        assert_eq!(
            first.text,
            "Benchmark 1 of 1: particles, PBF, 8 000 particles, scale 0.5 — warming up 1/2"
        );
        let mut texts = Vec::new();
        for _ in 0..6 {
            let o = app.observation(false);
            assert_ne!(runner.observe(&o), Step::Done);
            texts.push(runner.progress().unwrap().text);
        }
        assert!(texts[2].ends_with("frame 1/4"), "{texts:?}");
        assert!(texts[5].ends_with("frame 4/4"), "{texts:?}");
        assert_eq!(runner.observe(&app.observation(false)), Step::Done);
        assert!(runner.progress().is_none());
    }
}
