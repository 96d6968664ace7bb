//! Quality that holds a frame rate: a controller that watches frame times over a window and,
//! while the frames miss the target or the water runs slower than real time, lowers one step
//! of a fixed ladder: the render scale first, then the render method's detail (smoothing
//! passes, thickness resolution, volume resolution), then the particle count the next reset
//! builds. A setting the user changed is taken off the ladder for good. With lots of headroom
//! (the GPU busy under half the frame, where timestamps tell) it steps back up, never past
//! the user's or the scene's values; a raise that has to be undone doubles how long the next
//! one waits, so it does not oscillate.

use super::registry::{Settings, TargetFps, DEFAULT_WINDOW_S};
use crate::render::style::ThicknessResolution;
use crate::settings::grouped;

/// Fewest frames a window needs before it is judged: a software adapter at 1 fps waits for
/// them rather than judging one frame.
const MIN_FRAMES: u32 = 2;
/// Frames below this share of the target, or water below this share of real time, lower a
/// step.
const LOWER_BELOW: f64 = 0.85;
const SLOW_WATER: f64 = 0.9;
/// A window with the GPU busy under this share of the target frame, at the target rate,
/// counts as headroom.
const HEADROOM: f64 = 0.5;
/// Headroom windows before the first raise; each failed raise doubles it, up to the most.
const RAISE_AFTER: u32 = 3;
const MOST_RAISE_AFTER: u32 = 48;
/// A frame longer than this is a gap (a hidden tab, a debugger), not a measurement, s.
const GAP_S: f64 = 5.0;
/// Battery share at or below which a discharging device targets 30 fps.
pub const LOW_BATTERY: f64 = 0.2;
/// A display whose frames come no faster than this refreshes at 30 Hz, Hz.
const SLOW_DISPLAY_HZ: f64 = 40.0;
/// The ladder's floors: the least render scale, volume resolution and particle count it
/// steps down to.
const MIN_RENDER_SCALE: f32 = 0.25;
const MIN_VOLUME: u32 = 32;
const MIN_PARTICLES: u32 = 1_000;

/// What the device says about power and its display.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Power {
    /// How often the display refreshes, Hz, from the quickest animation frames measured.
    pub display_hz: Option<f64>,
    /// Whether the battery charges and how full it is (0–1), where the browser says.
    pub battery: Option<(bool, f64)>,
}

/// The frame rate `target` asks for on a device with `power`, and why, in words.
pub fn resolve(target: TargetFps, power: &Power) -> (u32, String) {
    match target {
        TargetFps::Fps60 => (60, "set to 60 fps".into()),
        TargetFps::Fps30 => (30, "set to 30 fps".into()),
        TargetFps::Auto => {
            if let Some(hz) = power.display_hz.filter(|hz| hz.is_finite() && *hz > 0.0) {
                if hz <= SLOW_DISPLAY_HZ {
                    return (30, format!("auto: the display refreshes at {hz:.0} Hz"));
                }
            }
            match power.battery {
                Some((false, level)) if level.is_finite() && level <= LOW_BATTERY => (
                    30,
                    format!(
                        "auto: the battery is at {:.0}% and discharging",
                        level * 100.0
                    ),
                ),
                _ => (60, "auto".into()),
            }
        }
    }
}

/// A setting the controller turns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Knob {
    RenderScale,
    FilterPasses,
    Thickness,
    Volume,
    Particles,
}

impl Knob {
    /// The knob a setting is, by its name.
    pub fn of_setting(name: &str) -> Option<Self> {
        Some(match name {
            "render_scale" => Self::RenderScale,
            "filter_iterations" => Self::FilterPasses,
            "thickness_resolution" => Self::Thickness,
            "volume_resolution" => Self::Volume,
            "particles" => Self::Particles,
            _ => return None,
        })
    }
}

/// The values of every knob.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Knobs {
    pub render_scale: f32,
    pub filter_passes: u32,
    pub thickness: ThicknessResolution,
    pub volume: u32,
    pub particles: u32,
}

impl Knobs {
    pub fn of(s: &Settings) -> Self {
        Self {
            render_scale: s.render_scale,
            filter_passes: s.style.fluid.filter_iterations,
            thickness: s.style.fluid.thickness,
            volume: s.style.volume.resolution,
            particles: s.particles,
        }
    }

    pub fn write(&self, s: &mut Settings) {
        s.render_scale = self.render_scale;
        s.style.fluid.filter_iterations = self.filter_passes;
        s.style.fluid.thickness = self.thickness;
        s.style.volume.resolution = self.volume;
        s.particles = self.particles;
    }

    /// `self` with one rung's value.
    fn with(mut self, rung: Rung) -> Self {
        match rung {
            Rung::RenderScale(v) => self.render_scale = v,
            Rung::FilterPasses(v) => self.filter_passes = v,
            Rung::Thickness(v) => self.thickness = v,
            Rung::Volume(v) => self.volume = v,
            Rung::Particles(v) => self.particles = v,
        }
        self
    }

    /// `knob`'s value taken from `other`.
    fn take(mut self, knob: Knob, other: &Self) -> Self {
        match knob {
            Knob::RenderScale => self.render_scale = other.render_scale,
            Knob::FilterPasses => self.filter_passes = other.filter_passes,
            Knob::Thickness => self.thickness = other.thickness,
            Knob::Volume => self.volume = other.volume,
            Knob::Particles => self.particles = other.particles,
        }
        self
    }
}

/// One step down the ladder: a knob and the value it takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rung {
    RenderScale(f32),
    FilterPasses(u32),
    Thickness(ThicknessResolution),
    Volume(u32),
    Particles(u32),
}

impl Rung {
    pub fn knob(self) -> Knob {
        match self {
            Rung::RenderScale(_) => Knob::RenderScale,
            Rung::FilterPasses(_) => Knob::FilterPasses,
            Rung::Thickness(_) => Knob::Thickness,
            Rung::Volume(_) => Knob::Volume,
            Rung::Particles(_) => Knob::Particles,
        }
    }

    /// The rung in words, for the stats' reason.
    pub fn describe(self) -> String {
        match self {
            Rung::RenderScale(v) => format!("render scale {v}"),
            Rung::FilterPasses(v) => format!("{v} smoothing passes"),
            Rung::Thickness(v) => format!("{} thickness resolution", v.name()),
            Rung::Volume(v) => format!("{v} volume samples"),
            Rung::Particles(v) => format!("{} particles at the next reset", grouped(v.into())),
        }
    }
}

/// The steps down from `ceiling`, in order, leaving out the `owned` knobs and, where the
/// render method draws no density volume, its resolution.
pub fn ladder(ceiling: &Knobs, owned: &[Knob], uses_volume: bool) -> Vec<Rung> {
    let mut rungs = Vec::new();
    let free = |k: Knob| !owned.contains(&k);
    if free(Knob::RenderScale) {
        let c = ceiling.render_scale;
        let steps =
            [0.8, 0.65, 0.5].map(|f| ((c * f * 100.0).round() / 100.0).max(MIN_RENDER_SCALE));
        push_falling(&mut rungs, c, steps, Rung::RenderScale);
    }
    if free(Knob::FilterPasses) {
        let mut v = ceiling.filter_passes;
        while v > 1 {
            v = (v / 2).max(1);
            rungs.push(Rung::FilterPasses(v));
        }
    }
    if free(Knob::Thickness) {
        let order = ThicknessResolution::ALL;
        let at = order.iter().position(|t| *t == ceiling.thickness);
        for t in order[..at.unwrap_or(0)].iter().rev() {
            rungs.push(Rung::Thickness(*t));
        }
    }
    if free(Knob::Volume) && uses_volume {
        let c = f64::from(ceiling.volume);
        let steps = [0.75, 0.5].map(|f| ((c * f / 8.0).round() as u32 * 8).max(MIN_VOLUME));
        push_falling(&mut rungs, ceiling.volume, steps, Rung::Volume);
    }
    if free(Knob::Particles) {
        let floor = MIN_PARTICLES.min(ceiling.particles);
        let c = f64::from(ceiling.particles);
        let steps = [0.7, 0.5].map(|f| ((c * f / 100.0).round() as u32 * 100).max(floor));
        push_falling(&mut rungs, ceiling.particles, steps, Rung::Particles);
    }
    rungs
}

/// A rung for each of `steps` below `ceiling` and every step before it: rounding and the
/// floors can make two steps one value, or leave one no lower than the ceiling.
fn push_falling<T: PartialOrd + Copy>(
    rungs: &mut Vec<Rung>,
    ceiling: T,
    steps: impl IntoIterator<Item = T>,
    rung: fn(T) -> Rung,
) {
    let mut last = ceiling;
    for v in steps {
        if v < last {
            rungs.push(rung(v));
            last = v;
        }
    }
}

/// One frame as the controller sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Wall time since the previous frame, s.
    pub elapsed: f64,
    /// GPU ms of the solver and the render passes, where the adapter times them.
    pub gpu_ms: Option<f64>,
    /// Simulated time per wall time over the time scale: 1 at real speed.
    pub realtime: f64,
}

/// A step the controller took.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Change {
    /// Down the ladder, or back up.
    pub lowered: bool,
    /// The rung taken, or (going up) the one left.
    pub rung: Rung,
    /// Every knob's value now.
    pub knobs: Knobs,
}

/// What `stats().quality` shows.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Status {
    /// Steps taken down the ladder: 0 is full quality.
    pub level: usize,
    /// Steps the ladder has: `level` there is the floor.
    pub floor: usize,
    pub target_fps: u32,
    /// Why the target is what it is.
    pub target_reason: String,
    /// What the controller did last and why, in words.
    pub reason: String,
    pub adaptive: bool,
}

/// The frames of the window being measured.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Window {
    frames: u32,
    seconds: f64,
    realtime: f64,
    gpu_ms: f64,
    timed: u32,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Controller {
    adaptive: bool,
    target: TargetFps,
    window_s: f64,
    power: Power,
    /// The user's or the scene's values: the most the controller raises to.
    ceiling: Knobs,
    /// Knobs the user set, which the controller never turns again.
    owned: Vec<Knob>,
    uses_volume: bool,
    level: usize,
    window: Window,
    /// Frames to leave out after a step: the first pays for re-made targets.
    skip: u32,
    headroom: u32,
    raise_after: u32,
    /// The last step was a raise, not yet held for a window.
    raised: bool,
    reason: String,
}

impl Controller {
    pub fn new(ceiling: Knobs, uses_volume: bool) -> Self {
        Self {
            adaptive: true,
            target: TargetFps::DEFAULT,
            window_s: DEFAULT_WINDOW_S,
            power: Power::default(),
            ceiling,
            owned: Vec::new(),
            uses_volume,
            level: 0,
            window: Window::default(),
            skip: 0,
            headroom: 0,
            raise_after: RAISE_AFTER,
            raised: false,
            reason: "measuring".into(),
        }
    }

    fn ladder(&self) -> Vec<Rung> {
        ladder(&self.ceiling, &self.owned, self.uses_volume)
    }

    /// Every knob's value at the current level.
    pub fn knobs(&self) -> Knobs {
        self.ladder()[..self.level]
            .iter()
            .fold(self.ceiling, |k, r| k.with(*r))
    }

    pub fn target_fps(&self) -> u32 {
        resolve(self.target, &self.power).0
    }

    pub fn adaptive(&self) -> bool {
        self.adaptive
    }

    pub fn target(&self) -> TargetFps {
        self.target
    }

    pub fn window(&self) -> f64 {
        self.window_s
    }

    pub fn status(&self) -> Status {
        let (target_fps, target_reason) = resolve(self.target, &self.power);
        Status {
            level: self.level,
            floor: self.ladder().len(),
            target_fps,
            target_reason,
            reason: self.reason.clone(),
            adaptive: self.adaptive,
        }
    }

    /// A new ladder: the level keeps the steps taken that are still on it.
    fn relevel(&mut self, change: impl FnOnce(&mut Self)) {
        let taken = self.ladder()[..self.level].to_vec();
        change(self);
        let now = self.ladder();
        self.level = taken
            .iter()
            .filter(|r| now.contains(r))
            .count()
            .min(now.len());
        self.restart_window();
    }

    fn restart_window(&mut self) {
        self.window = Window::default();
        self.headroom = 0;
    }

    /// Turns the controller on or off; off puts every knob back to its ceiling.
    pub fn set_adaptive(&mut self, on: bool) {
        self.adaptive = on;
        if !on {
            self.level = 0;
            self.reason = "off: every setting as the user and the scene have it".into();
        } else {
            self.reason = "measuring".into();
        }
        self.restart_window();
    }

    pub fn set_target(&mut self, target: TargetFps) {
        self.target = target;
        self.restart_window();
    }

    /// The window judged over, s (a setting's checked value).
    pub fn set_window(&mut self, seconds: f64) {
        self.window_s = seconds;
        self.restart_window();
    }

    pub fn set_power(&mut self, power: Power) {
        self.power = power;
    }

    pub fn power(&self) -> Power {
        self.power
    }

    /// The user set `knob` to its value in `now`: it is theirs from then on.
    pub fn user_set(&mut self, knob: Knob, now: &Knobs) {
        self.relevel(|c| {
            c.ceiling = c.ceiling.take(knob, now);
            if !c.owned.contains(&knob) {
                c.owned.push(knob);
            }
        });
    }

    /// The device could not hold `knob` at its ceiling (the GPU refused it): its value in
    /// `now` is the most from then on, without making it the user's.
    pub fn cap(&mut self, knob: Knob, now: &Knobs) {
        self.relevel(|c| c.ceiling = c.ceiling.take(knob, now));
    }

    /// Whether the render method draws a density volume (its resolution is on the ladder).
    pub fn set_uses_volume(&mut self, uses: bool) {
        if uses != self.uses_volume {
            self.relevel(|c| c.uses_volume = uses);
        }
    }

    /// A scene brought its own render detail (and, with `particles`, its particle count):
    /// those are the new ceilings. The render scale is the device's, not the scene's.
    pub fn rebase(&mut self, scene: &Knobs, particles: bool) {
        self.relevel(|c| {
            let mut k = c.ceiling;
            for knob in [Knob::FilterPasses, Knob::Thickness, Knob::Volume] {
                k = k.take(knob, scene);
            }
            if particles {
                k = k.take(Knob::Particles, scene);
            }
            c.ceiling = k;
        });
    }

    /// The user's and the scene's values, with nothing lowered.
    pub fn ceiling(&self) -> Knobs {
        self.ceiling
    }

    /// Records a frame; at the end of a window, steps down or up if it should.
    pub fn observe(&mut self, s: Sample) -> Option<Change> {
        if !self.adaptive {
            return None;
        }
        if !(s.elapsed.is_finite() && s.elapsed > 0.0) || s.elapsed > GAP_S {
            self.window = Window::default();
            return None;
        }
        if self.skip > 0 {
            self.skip -= 1;
            return None;
        }
        let w = &mut self.window;
        w.frames += 1;
        w.seconds += s.elapsed;
        w.realtime += if s.realtime.is_finite() {
            s.realtime
        } else {
            1.0
        };
        if let Some(ms) = s.gpu_ms.filter(|ms| ms.is_finite() && *ms >= 0.0) {
            w.gpu_ms += ms;
            w.timed += 1;
        }
        if w.seconds < self.window_s || w.frames < MIN_FRAMES {
            return None;
        }
        let w = std::mem::take(&mut self.window);
        self.judge(&w)
    }

    fn judge(&mut self, w: &Window) -> Option<Change> {
        let target = f64::from(self.target_fps());
        let fps = f64::from(w.frames) / w.seconds;
        let realtime = w.realtime / f64::from(w.frames);
        let ladder = self.ladder();
        let behind = if fps < LOWER_BELOW * target {
            Some(format!("{fps:.1} fps, below the {target} fps target"))
        } else if realtime < SLOW_WATER {
            Some(format!("the water ran at {realtime:.2}× real time"))
        } else {
            None
        };
        if let Some(why) = behind {
            self.headroom = 0;
            if self.raised {
                self.raise_after = (self.raise_after * 2).min(MOST_RAISE_AFTER);
                self.raised = false;
            }
            let Some(&rung) = ladder.get(self.level) else {
                self.reason = format!("at the floor: {why}, with everything lowered");
                return None;
            };
            self.level += 1;
            self.skip = 1;
            self.reason = format!("lowered to {}: {why}", rung.describe());
            return Some(Change {
                lowered: true,
                rung,
                knobs: self.knobs(),
            });
        }
        self.raised = false;
        let busy = (w.timed > 0).then(|| w.gpu_ms / f64::from(w.timed));
        let frame_ms = 1000.0 / target;
        match busy {
            Some(ms) if ms < HEADROOM * frame_ms && self.level > 0 => {
                self.headroom += 1;
                if self.headroom < self.raise_after {
                    self.reason = format!("holding {fps:.0} fps, the GPU busy {ms:.1} ms");
                    return None;
                }
                self.headroom = 0;
                self.level -= 1;
                self.skip = 1;
                self.raised = true;
                let rung = ladder[self.level];
                self.reason = format!(
                    "raised from {}: the GPU was busy {ms:.1} of {frame_ms:.1} ms",
                    rung.describe()
                );
                Some(Change {
                    lowered: false,
                    rung,
                    knobs: self.knobs(),
                })
            }
            _ => {
                self.headroom = 0;
                self.reason = format!("holding {fps:.0} fps");
                None
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FULL: Knobs = Knobs {
        render_scale: 1.0,
        filter_passes: 2,
        thickness: ThicknessResolution::Half,
        volume: 128,
        particles: 12_000,
    };

    fn frame(ms: f64, gpu: Option<f64>) -> Sample {
        Sample {
            elapsed: ms / 1000.0,
            gpu_ms: gpu,
            realtime: 1.0,
        }
    }

    /// Feeds `seconds` of frames of `ms` each; returns the steps taken.
    fn feed(c: &mut Controller, ms: f64, gpu: Option<f64>, seconds: f64) -> Vec<Change> {
        let n = (seconds * 1000.0 / ms).ceil() as usize;
        (0..n).filter_map(|_| c.observe(frame(ms, gpu))).collect()
    }

    #[test]
    fn slow_frames_step_down_in_order_and_stop_at_the_floor() {
        let mut c = Controller::new(FULL, true);
        let steps = feed(&mut c, 100.0, None, 120.0);
        let rungs: Vec<_> = steps.iter().map(|s| s.rung).collect();
        assert_eq!(
            rungs,
            [
                Rung::RenderScale(0.8),
                Rung::RenderScale(0.65),
                Rung::RenderScale(0.5),
                Rung::FilterPasses(1),
                Rung::Thickness(ThicknessResolution::Quarter),
                Rung::Volume(96),
                Rung::Volume(64),
                Rung::Particles(8_400),
                Rung::Particles(6_000),
            ]
        );
        assert!(steps.iter().all(|s| s.lowered));
        let s = c.status();
        assert_eq!((s.level, s.floor), (9, 9));
        assert!(s.reason.starts_with("at the floor"), "{}", s.reason);
        let floor = c.knobs();
        assert_eq!(floor.render_scale, 0.5);
        assert_eq!(floor.particles, 6_000);
        // One step a window: 2 s of 10 fps frames, and the frame after a step left out.
        assert!(steps.len() == 9 && c.status().target_fps == 60);
    }

    #[test]
    fn frames_on_target_change_nothing_and_slow_water_lowers_too() {
        let mut c = Controller::new(FULL, false);
        assert!(feed(&mut c, 16.7, None, 30.0).is_empty());
        assert_eq!(c.knobs(), FULL);
        assert!(
            c.status().reason.starts_with("holding 60"),
            "{:?}",
            c.status()
        );
        let slow = Sample {
            realtime: 0.5,
            ..frame(16.7, None)
        };
        let change = (0..200).find_map(|_| c.observe(slow)).unwrap();
        assert_eq!(change.rung, Rung::RenderScale(0.8));
        assert!(c.status().reason.contains("0.50× real time"));
        // Without a density volume its resolution is no step.
        assert!(!ladder(&FULL, &[], false)
            .iter()
            .any(|r| r.knob() == Knob::Volume));
    }

    #[test]
    fn what_the_user_set_is_never_turned_and_the_rest_goes_on() {
        let mut c = Controller::new(FULL, false);
        feed(&mut c, 100.0, None, 4.5);
        assert_eq!(c.knobs().render_scale, 0.65);
        // The user picks a render scale: it is theirs, the steps on it are undone.
        let mut now = c.knobs();
        now.render_scale = 0.9;
        c.user_set(Knob::RenderScale, &now);
        assert_eq!(c.status().level, 0);
        assert_eq!(c.knobs().render_scale, 0.9);
        let steps = feed(&mut c, 100.0, None, 60.0);
        assert!(steps.iter().all(|s| s.rung.knob() != Knob::RenderScale));
        assert_eq!(c.knobs().render_scale, 0.9);
        assert_eq!(steps[0].rung, Rung::FilterPasses(1));
        // Raised back with all the headroom in the world, never past the user's values.
        let ups = feed(&mut c, 16.7, Some(1.0), 600.0);
        assert!(ups.iter().all(|s| !s.lowered));
        assert_eq!(
            c.knobs(),
            Knobs {
                render_scale: 0.9,
                ..FULL
            }
        );
        assert_eq!(c.status().level, 0);
    }

    #[test]
    fn a_failed_raise_waits_twice_as_long_before_the_next() {
        let mut c = Controller::new(FULL, false);
        feed(&mut c, 100.0, None, 2.2);
        assert_eq!(c.status().level, 1);
        // A device that makes the target only one step down: busy GPU frames at the full
        // level are slow, light ones one step down.
        let mut raises = Vec::new();
        let mut t = 0.0;
        while t < 600.0 {
            let slow = c.status().level == 0;
            let s = if slow {
                frame(30.0, Some(25.0))
            } else {
                frame(16.7, Some(4.0))
            };
            t += s.elapsed;
            if let Some(ch) = c.observe(s) {
                if !ch.lowered {
                    raises.push(t);
                }
            }
        }
        // Gaps between raises grow: 3, 6, 12, 24, 48 windows, then 48 each.
        let gaps: Vec<f64> = raises.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(raises.len() >= 4 && raises.len() <= 10, "{raises:?}");
        for g in gaps.windows(2).take(3) {
            assert!(g[1] > 1.5 * g[0], "{gaps:?}");
        }
    }

    #[test]
    fn off_restores_everything_and_gaps_are_no_measurement() {
        let mut c = Controller::new(FULL, true);
        feed(&mut c, 100.0, None, 10.0);
        assert!(c.status().level > 2);
        c.set_adaptive(false);
        assert_eq!(c.knobs(), FULL);
        assert!(feed(&mut c, 100.0, None, 30.0).is_empty());
        c.set_adaptive(true);
        // A hidden tab's 30 s frame, NaN and negative times are left out.
        for e in [30.0, f64::NAN, -1.0, f64::INFINITY] {
            assert_eq!(
                c.observe(Sample {
                    elapsed: e,
                    gpu_ms: None,
                    realtime: f64::NAN
                }),
                None
            );
        }
        assert_eq!(c.status().level, 0);
        // A scene with its own detail moves the ceilings, but not the render scale.
        let scene = Knobs {
            filter_passes: 4,
            render_scale: 0.3,
            ..FULL
        };
        c.rebase(&scene, false);
        assert_eq!(c.ceiling().filter_passes, 4);
        assert_eq!(c.ceiling().render_scale, 1.0);
    }

    #[test]
    fn the_target_follows_the_display_and_the_battery() {
        let p = |hz: Option<f64>, battery| Power {
            display_hz: hz,
            battery,
        };
        assert_eq!(resolve(TargetFps::Auto, &Power::default()).0, 60);
        assert_eq!(resolve(TargetFps::Auto, &p(Some(59.9), None)).0, 60);
        let (fps, why) = resolve(TargetFps::Auto, &p(Some(30.0), None));
        assert_eq!(fps, 30);
        assert!(why.contains("30 Hz"), "{why}");
        let (fps, why) = resolve(TargetFps::Auto, &p(None, Some((false, 0.15))));
        assert_eq!(fps, 30);
        assert!(why.contains("15%"), "{why}");
        assert_eq!(resolve(TargetFps::Auto, &p(None, Some((true, 0.05)))).0, 60);
        assert_eq!(
            resolve(TargetFps::Auto, &p(Some(f64::NAN), Some((false, f64::NAN)))).0,
            60
        );
        assert_eq!(resolve(TargetFps::Fps30, &Power::default()).0, 30);
        assert_eq!(resolve(TargetFps::Fps60, &p(Some(30.0), None)).0, 60);
        // At a 30 fps target, 33 ms frames hold it.
        let mut c = Controller::new(FULL, false);
        c.set_target(TargetFps::Fps30);
        assert!(feed(&mut c, 33.3, None, 20.0).is_empty());
    }
}
