//! The settings registry: every setting the panel and the JS API offer, each declared once
//! where its value lives (the solver's in `sim::params`, the look's in `render::style`,
//! the scene's, tank's, view's and tool's here), listed in panel order; and [`Settings`],
//! the app's values of all of them.

use super::startup::PARTICLES_DESKTOP;
use crate::render::method::{RenderCaps, RenderMode};
use crate::render::Style;
use crate::scene::limits::{EXTENT, MIN_BOX, PARTICLES};
use crate::scene::{preset, RenderSpec, Scene, PRESETS};
use crate::settings::{
    choice, named, number, shortest, Effect, Kind, Range, Setting, SettingError, Value,
};
use crate::sim::{smoothing_range, Params};
use glam::Vec3;
use serde::Serialize;

pub use crate::settings::Toggle;

named! {
    /// What a press on the water does.
    pub enum Tool("tool", default Push) {
        Push => "push",
        Pull => "pull",
    }
}

named! {
    /// The frame rate the controller holds: `auto` is 60, or 30 where the display refreshes
    /// at 30 Hz or the battery is low and discharging.
    pub enum TargetFps("target frame rate", default Auto) {
        Auto => "auto",
        Fps60 => "60",
        Fps30 => "30",
    }
}

/// The window the controller judges over, s, unless set.
pub const DEFAULT_WINDOW_S: f64 = 2.0;
/// Device pixels per CSS pixel the default render scale allows: a DPR-3 phone renders at
/// 1.5, a quarter of its native pixel count.
pub const DEFAULT_MAX_PIXEL_RATIO: f64 = 1.5;

/// One edge of the tank, m, as long as a scene may make it; the slider reaches `slider_max`.
const fn tank(name: &'static str, label: &'static str, default: f64, slider_max: f64) -> Setting {
    let longest = EXTENT.max - EXTENT.min;
    number(name, label, "Scene", "m", default, (MIN_BOX, longest))
        .slider(MIN_BOX, slider_max)
        .step(0.01)
        .effect(Effect::Container)
        .default_note("the scene's")
}

const RENDER_SCALE: Setting = number("render_scale", "Render scale", "View", "", 1.0, (0.25, 1.0))
    .step(0.05)
    .effect(Effect::Style)
    .default_note("at most 1.5 device pixels per CSS pixel")
    .help("fraction of the device's pixels the canvas renders");

const QUALITY_WINDOW: Setting = number(
    "quality_window",
    "Quality window",
    "View",
    "s",
    DEFAULT_WINDOW_S,
    (0.25, 30.0),
)
.slider(0.5, 10.0)
.step(0.25)
.effect(Effect::Device)
.help("how long adaptive quality measures frames before it steps down or up");

/// The scene, tank, view, quality, tilt and tool settings.
pub const APP_SETTINGS: [Setting; 11] = [
    choice("scene", "Scene", "Scene", PRESETS[0], || PRESETS.to_vec())
        .effect(Effect::Preset)
        .help("a built-in scene, loaded afresh with its own tank and parameters"),
    number(
        "particles",
        "Particles",
        "Scene",
        "",
        PARTICLES_DESKTOP as f64,
        (PARTICLES.min, PARTICLES.max),
    )
    .slider(500.0, 60_000.0)
    .step(100.0)
    .integer()
    .effect(Effect::Rebuild)
    .default_note("40 000 desktop, 12 000 phone, 3 000 software adapter")
    .help("about how many particles the scene is refilled with, up to what the device holds"),
    tank("container_x", "Tank length", 1.6, 3.0)
        .help("tank size along x; its min corner stays put"),
    tank("container_y", "Tank height", 0.6, 2.0).help("tank size along y"),
    tank("container_z", "Tank width", 0.3, 2.0).help("tank size along z"),
    RENDER_SCALE,
    Toggle::On
        .choice("adaptive_quality", "Adaptive quality", "View")
        .effect(Effect::Device)
        .help(
            "lowers the render scale, then the water's detail, then the next reset's \
             particles to hold the target frame rate; never touches what you set",
        ),
    TargetFps::DEFAULT
        .choice("target_fps", "Target frame rate", "View")
        .effect(Effect::Device)
        .help(
            "fps adaptive quality holds; auto is 60, or 30 on a 30 Hz display or a low, \
             discharging battery",
        ),
    QUALITY_WINDOW,
    Toggle::Off
        .choice("tilt_gravity", "Tilt gravity", "Forces")
        .effect(Effect::Device)
        .default_note("on for touch devices whose browser asks no permission")
        .help("gravity follows the way the device is held, with the scene's strength"),
    Tool::DEFAULT
        .choice("tool", "Tool", "Tool")
        .effect(Effect::Tool)
        .help("what a press on the water does"),
];

/// Panel sections, in order.
const GROUPS: [&str; 8] = [
    "Scene", "View", "Water", "Volume", "Forces", "Fluid", "Solver", "Tool",
];

/// Every setting, in panel order: by section, each section in declaration order.
pub fn registry() -> Vec<&'static Setting> {
    let all: Vec<&'static Setting> = APP_SETTINGS
        .iter()
        .chain(&crate::render::style::SETTINGS)
        .chain(&crate::sim::params::SETTINGS)
        .collect();
    GROUPS
        .iter()
        .flat_map(|g| all.iter().copied().filter(move |s| s.group == *g))
        .collect()
}

/// The setting called `name`.
pub fn find(name: &str) -> Option<&'static Setting> {
    registry().into_iter().find(|s| s.name == name)
}

/// Limits that depend on the running scene and the device.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Particle spacing of the running scene, m: the smoothing radius must stay within
    /// [`crate::sim::H_OVER_SPACING`] of it.
    pub spacing: f32,
    /// The device's particle cap ([`super::startup::Device::budget_cap`]): the most the
    /// panel, `setParam` and the benchmark may ask for.
    pub max_particles: u32,
    /// What the device offers the render methods.
    pub render: RenderCaps,
}

impl Limits {
    /// The range a number setting accepts now: its valid range, narrowed by the scene and
    /// the device.
    pub fn range(&self, s: &Setting) -> Option<Range> {
        let valid = s.valid()?;
        Some(match s.name {
            "particles" => Range::new(valid.min, valid.max.min(f64::from(self.max_particles))),
            "smoothing_radius" => {
                let (min, max) = smoothing_range(self.spacing);
                Range::new(shortest(min).max(valid.min), shortest(max).min(valid.max))
            }
            _ => valid,
        })
    }

    /// The options of choice `s` this device cannot use, with why.
    pub fn unavailable(&self, s: &Setting) -> Vec<Unavailable> {
        if s.name != "render_mode" {
            return Vec::new();
        }
        RenderMode::all()
            .filter_map(|m| {
                Some(Unavailable {
                    option: m.name(),
                    reason: m.unsupported(&self.render)?,
                })
            })
            .collect()
    }
}

/// An option the panel shows greyed out.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Unavailable {
    pub option: &'static str,
    pub reason: String,
}

/// One setting as the panel and `paramSpecs()` see it.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Spec {
    pub name: &'static str,
    pub label: &'static str,
    pub group: &'static str,
    pub unit: &'static str,
    pub help: &'static str,
    /// `"number"`, `"choice"` with `options`, or `"colour"`.
    pub kind: &'static str,
    pub min: f64,
    pub max: f64,
    /// The range the panel's slider spans; the API accepts all of `min..=max`.
    pub slider_min: f64,
    pub slider_max: f64,
    pub step: f64,
    pub integer: bool,
    pub options: Vec<&'static str>,
    /// Options this device cannot use, greyed out with the reason.
    pub unavailable: Vec<Unavailable>,
    pub effect: &'static str,
}

/// Every setting as the panel sees it, in panel order.
pub fn specs(limits: &Limits) -> Vec<Spec> {
    registry()
        .into_iter()
        .map(|s| {
            let base = Spec {
                name: s.name,
                label: s.label,
                group: s.group,
                unit: s.unit,
                help: s.help,
                kind: "choice",
                min: 0.0,
                max: 0.0,
                slider_min: 0.0,
                slider_max: 0.0,
                step: 0.0,
                integer: false,
                options: s.options(),
                unavailable: limits.unavailable(s),
                effect: effect_name(s.effect),
            };
            match s.kind {
                Kind::Number(n) => {
                    let r = limits.range(s).unwrap_or(n.valid);
                    Spec {
                        kind: "number",
                        min: r.min,
                        max: r.max,
                        slider_min: n.slider.min.clamp(r.min, r.max),
                        slider_max: n.slider.max.clamp(r.min, r.max),
                        step: n.step,
                        integer: n.integer,
                        ..base
                    }
                }
                Kind::Colour { .. } => Spec {
                    kind: "colour",
                    ..base
                },
                Kind::Choice { .. } => base,
            }
        })
        .collect()
}

fn effect_name(e: Effect) -> &'static str {
    match e {
        Effect::Params => "params",
        Effect::Container => "container",
        Effect::Rebuild => "rebuild",
        Effect::Preset => "preset",
        Effect::Tool => "tool",
        Effect::Device => "device",
        Effect::Style => "style",
    }
}

/// Everything the user controls.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub params: Params,
    pub style: Style,
    /// The preset the scene came from, or the name a link or file gave it.
    pub scene: String,
    /// The bodies, obstacles and tank position the scene is built from.
    pub layout: Scene,
    pub particles: u32,
    /// Tank edge lengths, m; its min corner stays where the scene put it.
    pub container: [f32; 3],
    pub tool: Tool,
    pub render_scale: f32,
    /// The device's own settings, which no scene holds: tilt gravity and adaptive quality.
    pub tilt: Toggle,
    pub adaptive: Toggle,
    pub target_fps: TargetFps,
    /// Adaptive quality's window, s.
    pub quality_window: f32,
}

impl Settings {
    /// Settings for a preset at a particle budget, with the preset's own tank and parameters.
    pub fn for_preset(name: &str, particles: u32, render_scale: f32) -> Option<Self> {
        Some(Self::from_scene(preset(name)?, particles, render_scale))
    }

    /// Settings for any scene (a preset, a share link, a file) at a particle budget.
    pub fn from_scene(scene: Scene, particles: u32, render_scale: f32) -> Self {
        Self {
            params: scene.params.clone(),
            style: scene.render.style(),
            scene: scene.name.clone(),
            particles,
            container: scene.container.aabb().size().to_array(),
            tool: Tool::DEFAULT,
            render_scale,
            layout: scene,
            tilt: Toggle::Off,
            adaptive: Toggle::On,
            target_fps: TargetFps::DEFAULT,
            quality_window: DEFAULT_WINDOW_S as f32,
        }
    }

    /// These settings as `device` starts them: no shadows on a software adapter, where the
    /// shadow map costs a frame more than the rest of the scene pass.
    pub fn on_device(mut self, device: &super::startup::Device) -> Self {
        self.style.shadows &= !device.software;
        self
    }

    /// These settings with `before`'s tool and device settings (shadows among them), which a
    /// scene does not hold.
    pub fn keeping(self, before: &Settings) -> Self {
        Self {
            style: Style {
                shadows: before.style.shadows,
                ..self.style
            },
            tool: before.tool,
            tilt: before.tilt,
            adaptive: before.adaptive,
            target_fps: before.target_fps,
            quality_window: before.quality_window,
            ..self
        }
    }

    /// The value of a setting, by name.
    pub fn get(&self, name: &str) -> Option<Value> {
        let n = |x: f32| Some(Value::Number(shortest(x)));
        match name {
            "scene" => Some(Value::Text(self.scene.clone())),
            "particles" => Some(Value::Number(f64::from(self.particles))),
            "container_x" => n(self.container[0]),
            "container_y" => n(self.container[1]),
            "container_z" => n(self.container[2]),
            "render_scale" => n(self.render_scale),
            "tool" => Some(Value::Text(self.tool.name().into())),
            "tilt_gravity" => Some(Value::Text(self.tilt.name().into())),
            "adaptive_quality" => Some(Value::Text(self.adaptive.name().into())),
            "target_fps" => Some(Value::Text(self.target_fps.name().into())),
            "quality_window" => n(self.quality_window),
            _ => self.params.get(name).or_else(|| self.style.get(name)),
        }
    }

    /// Every setting's name and value, in panel order.
    pub fn all(&self) -> Vec<(&'static str, Value)> {
        registry()
            .into_iter()
            .filter_map(|s| Some((s.name, self.get(s.name)?)))
            .collect()
    }

    /// Sets one setting after checking it against what the scene and device allow; on
    /// refusal nothing changes and the error says why in words.
    pub fn set(
        &mut self,
        limits: &Limits,
        name: &str,
        value: &Value,
    ) -> Result<Effect, SettingError> {
        let s = find(name).ok_or_else(|| SettingError::Unknown(name.into()))?;
        let number = || s.check_number(value, limits.range(s));
        match name {
            "scene" => self.scene = s.check_choice(value)?.into(),
            "particles" => self.particles = number()? as u32,
            "container_x" | "container_y" | "container_z" => {
                let axis = usize::from(name.as_bytes()[name.len() - 1] - b'x');
                self.container[axis] = number()? as f32;
            }
            "render_scale" => self.render_scale = number()? as f32,
            "tool" => self.tool = Tool::parse(value.text(name)?)?,
            "tilt_gravity" => self.tilt = Toggle::parse(value.text(name)?)?,
            "adaptive_quality" => self.adaptive = Toggle::parse(value.text(name)?)?,
            "target_fps" => self.target_fps = TargetFps::parse(value.text(name)?)?,
            "quality_window" => self.quality_window = number()? as f32,
            "render_mode" => {
                let mode = RenderMode::parse(value.text(name)?)?;
                if let Some(why) = mode.unsupported(&limits.render) {
                    return Err(SettingError::Unsupported {
                        what: "the render mode".into(),
                        option: mode.name(),
                        why,
                    });
                }
                self.style.mode = mode;
            }
            _ if crate::sim::params::setting(name).is_some() => {
                // The scene narrows some ranges (the smoothing radius follows the spacing).
                let value = match s.kind {
                    Kind::Number(_) => Value::Number(number()?),
                    _ => value.clone(),
                };
                self.params.set(name, &value)?;
            }
            _ => self.style.set(name, value)?,
        }
        Ok(s.effect)
    }

    /// The scene these settings describe. `spacing` is the running scene's particle spacing,
    /// to which the current smoothing radius is relative: a rebuild at another particle count
    /// keeps their ratio.
    pub fn scene(&self, spacing: f32) -> Scene {
        let mut scene = self.layout.clone();
        let min = Vec3::from(scene.container.min);
        scene.container.max = (min + Vec3::from(self.container)).to_array();
        scene.spacing = spacing;
        scene.particles = Some(self.particles);
        scene.params = self.params.clone();
        scene.name = self.scene.clone();
        scene.render = RenderSpec::from_style(&self.style);
        scene
    }
}

/// The render scale's valid range.
pub fn render_scale_range() -> Range {
    RENDER_SCALE.valid().unwrap_or(Range::new(1.0, 1.0))
}

/// The render scale a device starts with: its full resolution up to
/// [`DEFAULT_MAX_PIXEL_RATIO`] device pixels per CSS pixel.
pub fn default_render_scale(device_pixel_ratio: f64) -> f32 {
    let dpr = if device_pixel_ratio.is_finite() && device_pixel_ratio > 0.0 {
        device_pixel_ratio
    } else {
        1.0
    };
    let range = render_scale_range();
    (DEFAULT_MAX_PIXEL_RATIO / dpr).clamp(range.min, range.max) as f32
}

/// The settings table of docs/SETTINGS.md, derived from the registry; a test holds the doc to
/// it.
pub fn settings_table() -> String {
    let mut out = String::from("| name | group | unit | valid values | default | meaning |\n");
    out.push_str("|---|---|---|---|---|---|\n");
    for s in registry() {
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} |\n",
            s.name,
            s.group,
            if s.unit.is_empty() { "–" } else { s.unit },
            s.range_text(),
            s.default_text(),
            s.help
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> Settings {
        let mut s = Settings::for_preset("dam-break", 4000, 0.5).unwrap();
        s.params.smoothing_radius = 0.03;
        s
    }

    const LIMITS: Limits = Limits {
        spacing: 0.015,
        max_particles: 100_000,
        render: RenderCaps::WEBGPU,
    };

    #[test]
    fn a_render_mode_the_device_cannot_run_is_greyed_out_and_refused_in_words() {
        let flat = Limits {
            render: RenderCaps {
                max_texture_dimension_3d: 8,
                ..LIMITS.render
            },
            ..LIMITS
        };
        let spec = specs(&flat)
            .into_iter()
            .find(|s| s.name == "render_mode")
            .unwrap();
        let greyed: Vec<_> = spec.unavailable.iter().map(|u| u.option).collect();
        assert_eq!(greyed, ["ray-march", "marching-cubes"]);
        assert!(spec.unavailable[0].reason.contains("3D textures reach 8"));
        let mut s = settings();
        let e = s
            .set(&flat, "render_mode", &Value::Text("ray-march".into()))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("cannot use the render mode \"ray-march\""),
            "{e}"
        );
        assert_eq!(s.style.mode, RenderMode::default());
        s.set(&flat, "render_mode", &Value::Text("particles".into()))
            .unwrap();
        s.set(
            &LIMITS,
            "render_mode",
            &Value::Text("marching-cubes".into()),
        )
        .unwrap();
        assert!(specs(&LIMITS).iter().all(|s| s.unavailable.is_empty()));
    }

    #[test]
    fn names_are_unique_every_spec_reads_back_and_sliders_lie_in_range() {
        let all = registry();
        let declared = APP_SETTINGS.len()
            + crate::render::style::SETTINGS.len()
            + crate::sim::params::SETTINGS.len();
        assert_eq!(
            all.len(),
            declared,
            "every setting's group is a panel group"
        );
        let mut names: Vec<_> = all.iter().map(|s| s.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), all.len(), "a setting is declared twice");
        let s = settings();
        let specs = specs(&LIMITS);
        assert_eq!(specs.len(), all.len());
        for spec in &specs {
            assert!(s.get(spec.name).is_some(), "{} has no value", spec.name);
            assert!(!spec.help.is_empty(), "{} has no help", spec.name);
            assert!(spec.slider_min <= spec.slider_max, "{}", spec.name);
            if spec.kind == "number" {
                assert!(
                    spec.min <= spec.slider_min && spec.slider_max <= spec.max,
                    "{}",
                    spec.name
                );
            } else if spec.kind == "choice" {
                assert!(!spec.options.is_empty(), "{}", spec.name);
            }
        }
        assert_eq!(s.all().len(), specs.len());
        // Sections are contiguous, in GROUPS order.
        let groups: Vec<_> = specs.iter().map(|s| s.group).collect();
        let mut seen: Vec<&str> = groups.clone();
        seen.dedup();
        assert_eq!(seen, GROUPS.to_vec());
    }

    #[test]
    fn every_number_accepts_exactly_its_range_ends() {
        for s in registry() {
            let Some(n) = s.numeric() else { continue };
            let mut settings = settings();
            let r = LIMITS.range(s).unwrap();
            for x in [r.min, r.max] {
                let got = settings.set(&LIMITS, s.name, &Value::Number(x));
                assert!(got.is_ok(), "{} refused its range end {x}: {got:?}", s.name);
            }
            let below = if n.integer {
                r.min - 1.0
            } else {
                r.min - r.min.abs().max(1e-3) * 1e-3
            };
            let above = if n.integer {
                r.max + 1.0
            } else {
                r.max + r.max.abs().max(1e-3) * 1e-3
            };
            for x in [below, above] {
                let before = settings.clone();
                assert!(
                    settings.set(&LIMITS, s.name, &Value::Number(x)).is_err(),
                    "{} accepted {x} outside {r:?}",
                    s.name
                );
                assert_eq!(settings, before);
            }
        }
    }

    #[test]
    fn valid_values_apply_with_their_effect() {
        let mut s = settings();
        let n = Value::Number;
        let t = |v: &str| Value::Text(v.into());
        assert_eq!(s.set(&LIMITS, "viscosity", &n(5.0)), Ok(Effect::Params));
        assert_eq!(s.params.viscosity, 5.0);
        assert_eq!(s.get("damping"), Some(Value::Number(0.3)));
        assert_eq!(s.set(&LIMITS, "particles", &n(2500.4)), Ok(Effect::Rebuild));
        assert_eq!(s.particles, 2500);
        assert_eq!(
            s.set(&LIMITS, "container_y", &n(1.0)),
            Ok(Effect::Container)
        );
        assert_eq!(s.container, [1.6, 1.0, 0.3]);
        assert_eq!(s.set(&LIMITS, "gravity_x", &n(-2.0)), Ok(Effect::Params));
        assert_eq!(s.params.gravity[0], -2.0);
        assert_eq!(s.set(&LIMITS, "sort", &t("bitonic")), Ok(Effect::Params));
        assert_eq!(s.set(&LIMITS, "tool", &t("pull")), Ok(Effect::Tool));
        assert_eq!(s.tool, Tool::Pull);
        assert_eq!(s.set(&LIMITS, "colormap", &t("turbo")), Ok(Effect::Style));
        assert_eq!(
            s.set(&LIMITS, "render_mode", &t("particles")),
            Ok(Effect::Style)
        );
        assert_eq!(s.style.mode.name(), "particles");
        assert_eq!(
            s.set(&LIMITS, "filter_iterations", &n(0.0)),
            Ok(Effect::Style)
        );
        assert_eq!(
            s.set(&LIMITS, "thickness_resolution", &t("quarter")),
            Ok(Effect::Style)
        );
        assert_eq!(s.style.fluid.thickness.scale(), 0.25);
        assert_eq!(
            s.set(&LIMITS, "water_colour", &t("#1a6fb5")),
            Ok(Effect::Style)
        );
        assert_eq!(s.get("water_colour"), Some(t("#1a6fb5")));
        assert_eq!(s.set(&LIMITS, "scene", &t("pool")), Ok(Effect::Preset));
        assert_eq!(s.get("scene"), Some(t("pool")));
        assert_eq!(
            s.set(&LIMITS, "smoothing_radius", &n(0.05)),
            Ok(Effect::Params)
        );
        assert_eq!(s.set(&LIMITS, "max_speed", &n(0.01)), Ok(Effect::Params));
        assert_eq!(s.set(&LIMITS, "render_scale", &n(0.75)), Ok(Effect::Style));
    }

    #[test]
    fn bad_values_are_refused_in_words_and_change_nothing() {
        let cases: [(&str, Value, &str); 15] = [
            (
                "water_colour",
                Value::Text("javascript:alert(1)".into()),
                "#rrggbb",
            ),
            ("filter_iterations", Value::Number(99.0), "0..=8"),
            (
                "render_mode",
                Value::Text("ray-traced".into()),
                "unknown render mode",
            ),
            (
                "thickness_resolution",
                Value::Text("eighth".into()),
                "quarter, half or full",
            ),
            (
                "viscosityy",
                Value::Number(1.0),
                "unknown parameter \"viscosityy\"",
            ),
            (
                "damping",
                Value::Number(2.0),
                "outside the valid range 0..=1",
            ),
            ("stiffness", Value::Number(f64::NAN), "finite number"),
            ("stiffness", Value::Text("hard".into()), "must be a number"),
            (
                "particles",
                Value::Number(1e9),
                "outside the valid range 100..=100000",
            ),
            ("container_x", Value::Number(1e30), "0.1..=200 m"),
            // 4.5× the spacing: beyond what the solver accepts.
            (
                "smoothing_radius",
                Value::Number(0.0675),
                "smoothing_radius",
            ),
            ("sort", Value::Text("quick".into()), "unknown sort method"),
            ("colormap", Value::Number(3.0), "named options"),
            ("scene", Value::Text("<img src=x>".into()), "unknown scene"),
            (
                "tool",
                Value::Text("grab".into()),
                "unknown tool \"grab\": use push or pull",
            ),
        ];
        for (name, value, words) in cases {
            let mut s = settings();
            let e = s.set(&LIMITS, name, &value).unwrap_err().to_string();
            assert!(e.contains(words), "{name}: {e}");
            assert_eq!(s, settings(), "{name}: a refused value must change nothing");
        }
    }

    #[test]
    fn rebuilt_scene_keeps_the_radius_to_spacing_ratio_and_the_tank() {
        let mut s = Settings::for_preset("dam-break", 8000, 1.0).unwrap();
        s.params.smoothing_radius = 0.045; // 3× the preset's 1.5 cm spacing
        s.container[1] = 1.0;
        let (state, params) = s.scene(0.015).build().unwrap();
        let n = state.len() as f64;
        assert!((n - 8000.0).abs() / 8000.0 < 0.15, "{n} particles");
        assert!((params.smoothing_radius / state.spacing - 3.0).abs() < 1e-4);
        assert!((state.container.size().y - 1.0).abs() < 1e-6);
        assert!(Settings::for_preset("nowhere", 10, 1.0).is_none());
    }

    #[test]
    fn notes_and_help_name_the_numbers_the_code_uses() {
        use super::super::startup::{PARTICLES_PHONE, PARTICLES_SOFTWARE};
        let note = find("particles").unwrap().default_note;
        for n in [PARTICLES_DESKTOP, PARTICLES_PHONE, PARTICLES_SOFTWARE] {
            let grouped = format!("{} {:03}", n / 1000, n % 1000);
            assert!(note.contains(&grouped), "{note} lacks {grouped}");
        }
        assert!(find("render_scale")
            .unwrap()
            .default_note
            .contains(&DEFAULT_MAX_PIXEL_RATIO.to_string()));
        let (lo, hi) = crate::sim::H_OVER_SPACING;
        let help = find("smoothing_radius").unwrap().help;
        assert!(help.contains(&format!("{lo}–{hi}×")), "{help}");
    }

    #[test]
    fn default_render_scale_caps_dense_screens() {
        assert_eq!(default_render_scale(1.0), 1.0);
        assert_eq!(default_render_scale(3.0), 0.5);
        assert_eq!(default_render_scale(f64::NAN), 1.0);
        assert_eq!(default_render_scale(100.0), 0.25);
    }
}
