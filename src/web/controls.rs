//! Everything the panel and the JS API can set, by name: the solver's parameters plus the
//! scene, tool and view settings, each with its unit, valid range and a practical slider
//! range. Plain Rust, so validation is tested natively; the wasm exports only translate.

use crate::render::colormap::Colormap;
use crate::render::fluid::style::{
    format_colour, parse_colour, DebugView, Filter, FluidStyle, MAX_FILTER_ITERATIONS,
    THICKNESS_SCALES,
};
use crate::render::RenderMode;
use crate::scene::{preset, RenderSpec, Scene, PRESETS};
use crate::sim::params::{range_of, GRAVITY_RANGE};
use crate::sim::{Params, SortMethod, H_OVER_SPACING};
use glam::Vec3;
use serde::Serialize;

/// Container edge lengths the panel allows, m.
pub const CONTAINER_RANGE: (f64, f64) = (0.1, 5.0);
/// Fewest particles a scene may be rebuilt with.
pub const MIN_PARTICLES: u32 = 100;
/// Render scale: fraction of the device's pixels the canvas renders at.
pub const RENDER_SCALE_RANGE: (f64, f64) = (0.25, 1.0);
/// Device pixels per CSS pixel the default render scale allows: a DPR-3 phone renders at
/// 1.5, a quarter of its native pixel count.
pub const DEFAULT_MAX_PIXEL_RATIO: f64 = 1.5;

/// Everything the user controls, beyond the solver parameters' own struct.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub params: Params,
    /// The preset the scene came from, or the name a link or file gave it.
    pub scene: String,
    /// The bodies, obstacles and tank position the scene is built from.
    pub layout: Scene,
    pub particles: u32,
    /// Container edge lengths, m; its min corner stays at the origin.
    pub container: [f32; 3],
    pub pull: bool,
    pub colormap: Colormap,
    /// Speed at the top of the colormap, m/s.
    pub speed_range: f32,
    pub render_scale: f32,
    pub mode: RenderMode,
    pub fluid: FluidStyle,
}

/// What a change needs from the app to take effect.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Effect {
    /// New solver parameters (the solver may still refuse them).
    Params,
    Container,
    /// A new particle set: the scene is rebuilt.
    Rebuild,
    Tool,
    Style,
    RenderScale,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Spec {
    pub name: &'static str,
    pub label: &'static str,
    pub group: &'static str,
    pub unit: &'static str,
    /// `"number"`, or `"choice"` with `options`.
    pub kind: &'static str,
    pub min: f64,
    pub max: f64,
    /// The range the panel's slider spans; the API accepts all of `min..=max`.
    pub slider_min: f64,
    pub slider_max: f64,
    pub step: f64,
    pub integer: bool,
    pub options: Vec<String>,
}

/// A value as JS hands it over: a number, or a string for choices.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Number(f64),
    Text(String),
}

#[derive(Clone, Copy)]
struct Row {
    name: &'static str,
    label: &'static str,
    group: &'static str,
    slider: (f64, f64),
    step: f64,
}

const fn row(
    name: &'static str,
    label: &'static str,
    group: &'static str,
    slider: (f64, f64),
    step: f64,
) -> Row {
    Row {
        name,
        label,
        group,
        slider,
        step,
    }
}

/// Numeric controls in panel order, with the range their slider spans; `(0, 0)` spans the
/// whole valid range (for limits that depend on the scene).
const NUMBERS: [Row; 25] = [
    row("particles", "Particles", "Scene", (500.0, 60_000.0), 100.0),
    row("container_x", "Tank length", "Scene", (0.2, 3.0), 0.01),
    row("container_y", "Tank height", "Scene", (0.2, 2.0), 0.01),
    row("container_z", "Tank width", "Scene", (0.1, 2.0), 0.01),
    row("gravity_x", "Gravity x", "Forces", (-20.0, 20.0), 0.1),
    row("gravity_y", "Gravity y", "Forces", (-20.0, 20.0), 0.1),
    row("gravity_z", "Gravity z", "Forces", (-20.0, 20.0), 0.1),
    row(
        "smoothing_radius",
        "Smoothing radius",
        "Fluid",
        (0.0, 0.0),
        0.0005,
    ),
    row(
        "rest_density",
        "Rest density",
        "Fluid",
        (200.0, 3000.0),
        10.0,
    ),
    row("stiffness", "Stiffness", "Fluid", (50.0, 2000.0), 10.0),
    row(
        "near_stiffness",
        "Near stiffness",
        "Fluid",
        (0.0, 100.0),
        0.5,
    ),
    row("tension", "Tension", "Fluid", (0.0, 1.0), 0.01),
    row("viscosity", "Viscosity", "Fluid", (0.0, 50.0), 0.1),
    row("damping", "Wall damping", "Fluid", (0.0, 1.0), 0.01),
    row("substeps", "Min substeps", "Solver", (1.0, 16.0), 1.0),
    row("time_scale", "Time scale", "Solver", (0.0, 2.0), 0.01),
    row("max_speed", "Max speed", "Solver", (0.5, 20.0), 0.1),
    row("cfl", "CFL number", "Solver", (0.05, 1.0), 0.01),
    row(
        "interaction_radius",
        "Tool radius",
        "Tool",
        (0.02, 0.5),
        0.005,
    ),
    row(
        "interaction_strength",
        "Tool strength",
        "Tool",
        (0.0, 300.0),
        1.0,
    ),
    row("render_scale", "Render scale", "View", (0.25, 1.0), 0.05),
    row("speed_range", "Colour range", "View", (0.2, 10.0), 0.1),
    row(
        "filter_radius",
        "Smoothing radius",
        "Water",
        (1.0, 12.0),
        0.5,
    ),
    row(
        "filter_iterations",
        "Smoothing passes",
        "Water",
        (0.0, 8.0),
        1.0,
    ),
    row("absorption", "Absorption", "Water", (0.0, 30.0), 0.5),
];

/// Smoothing radius the water filters allow, in particle radii.
pub const FILTER_RADIUS_RANGE: (f64, f64) = (0.5, 16.0);
/// Absorption the water allows, 1/m.
pub const ABSORPTION_RANGE: (f64, f64) = (0.0, 200.0);

/// Speeds at the top of the colormap the panel allows, m/s.
pub const SPEED_RANGE: (f64, f64) = (0.05, 100.0);

fn unknown(name: &str) -> String {
    format!("unknown parameter \"{name}\"")
}

fn number(name: &str, v: &Value) -> Result<f64, String> {
    match v {
        Value::Number(x) if x.is_finite() => Ok(*x),
        Value::Number(x) => Err(format!("{name} must be a finite number, got {x}")),
        Value::Text(t) => Err(format!("{name} must be a number, got \"{t}\"")),
    }
}

fn text<'a>(name: &str, v: &'a Value) -> Result<&'a str, String> {
    match v {
        Value::Text(t) => Ok(t),
        Value::Number(x) => Err(format!("{name} must be one of its named options, got {x}")),
    }
}

fn in_range(name: &str, x: f64, (lo, hi): (f64, f64), unit: &str) -> Result<f64, String> {
    if x < lo || x > hi {
        let u = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        return Err(format!(
            "{name}: {x}{u} is outside the valid range {lo}..={hi}{u}"
        ));
    }
    Ok(x)
}

/// Limits that depend on the running scene and device.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Particle spacing of the running scene, m: the smoothing radius must stay within
    /// [`H_OVER_SPACING`] of it.
    pub spacing: f32,
    /// Most particles this device's buffers hold.
    pub max_particles: u32,
}

impl Limits {
    fn range(&self, name: &str) -> Option<((f64, f64), &'static str)> {
        Some(match name {
            "particles" => ((MIN_PARTICLES as f64, self.max_particles as f64), ""),
            "container_x" | "container_y" | "container_z" => (CONTAINER_RANGE, "m"),
            "gravity_x" | "gravity_y" | "gravity_z" => {
                ((GRAVITY_RANGE.min, GRAVITY_RANGE.max), GRAVITY_RANGE.unit)
            }
            "smoothing_radius" => {
                let s = f64::from(self.spacing);
                let (lo, hi) = H_OVER_SPACING;
                ((s * f64::from(lo), s * f64::from(hi)), "m")
            }
            "render_scale" => (RENDER_SCALE_RANGE, ""),
            "filter_radius" => (FILTER_RADIUS_RANGE, "radii"),
            "filter_iterations" => ((0.0, f64::from(MAX_FILTER_ITERATIONS)), ""),
            "absorption" => (ABSORPTION_RANGE, "1/m"),
            "speed_range" => (SPEED_RANGE, "m/s"),
            _ => {
                let r = range_of(name)?;
                ((r.min, r.max), r.unit)
            }
        })
    }
}

const CHOICES: [(&str, &str, &str); 9] = [
    ("scene", "Scene", "Scene"),
    ("render_mode", "Render mode", "View"),
    ("sort", "Neighbour sort", "Solver"),
    ("tool", "Tool", "Tool"),
    ("colormap", "Colormap", "View"),
    ("filter", "Smoothing filter", "Water"),
    ("thickness_resolution", "Thickness resolution", "Water"),
    ("water_colour", "Water colour", "Water"),
    ("debug_view", "Debug view", "Water"),
];

fn options(name: &str) -> Vec<String> {
    let v: Vec<&str> = match name {
        "scene" => PRESETS.to_vec(),
        "sort" => vec!["counting", "bitonic"],
        "tool" => vec!["push", "pull"],
        "colormap" => Colormap::ALL.iter().map(|c| c.name()).collect(),
        "render_mode" => RenderMode::ALL.iter().map(|m| m.name()).collect(),
        "filter" => Filter::ALL.iter().map(|f| f.name()).collect(),
        "thickness_resolution" => THICKNESS_SCALES.iter().map(|(n, _)| *n).collect(),
        "debug_view" => DebugView::ALL.iter().map(|d| d.name()).collect(),
        _ => Vec::new(),
    };
    v.into_iter().map(String::from).collect()
}

/// Every control, in panel order.
pub fn specs(limits: &Limits) -> Vec<Spec> {
    let mut out = Vec::new();
    for (name, label, group) in CHOICES {
        out.push(Spec {
            name,
            label,
            group,
            unit: "",
            kind: if name == "water_colour" {
                "colour"
            } else {
                "choice"
            },
            min: 0.0,
            max: 0.0,
            slider_min: 0.0,
            slider_max: 0.0,
            step: 0.0,
            integer: false,
            options: options(name),
        });
    }
    for r in NUMBERS {
        let ((min, max), unit) = limits.range(r.name).expect("every row has a range");
        let (mut lo, mut hi) = r.slider;
        if lo >= hi {
            (lo, hi) = (min, max);
        }
        out.push(Spec {
            name: r.name,
            label: r.label,
            group: r.group,
            unit,
            kind: "number",
            min,
            max,
            slider_min: lo.clamp(min, max),
            slider_max: hi.clamp(min, max),
            step: r.step,
            integer: matches!(r.name, "particles" | "substeps" | "filter_iterations"),
            options: Vec::new(),
        });
    }
    out
}

impl Settings {
    /// The value of a control, by name.
    pub fn get(&self, name: &str) -> Option<Value> {
        let p = &self.params;
        let n = |x: f32| Some(Value::Number(shortest(x)));
        match name {
            "scene" => Some(Value::Text(self.scene.clone())),
            "sort" => Some(Value::Text(p.sort.name().into())),
            "tool" => Some(Value::Text(if self.pull { "pull" } else { "push" }.into())),
            "colormap" => Some(Value::Text(self.colormap.name().into())),
            "particles" => Some(Value::Number(f64::from(self.particles))),
            "container_x" => n(self.container[0]),
            "container_y" => n(self.container[1]),
            "container_z" => n(self.container[2]),
            "gravity_x" => n(p.gravity[0]),
            "gravity_y" => n(p.gravity[1]),
            "gravity_z" => n(p.gravity[2]),
            "render_scale" => n(self.render_scale),
            "render_mode" => Some(Value::Text(self.mode.name().into())),
            "filter" => Some(Value::Text(self.fluid.filter.name().into())),
            "thickness_resolution" => THICKNESS_SCALES
                .iter()
                .find(|(_, s)| *s == self.fluid.thickness_scale)
                .map(|(name, _)| Value::Text((*name).into())),
            "water_colour" => Some(Value::Text(format_colour(self.fluid.water_colour))),
            "debug_view" => Some(Value::Text(self.fluid.debug.name().into())),
            "filter_radius" => n(self.fluid.filter_radius),
            "filter_iterations" => Some(Value::Number(f64::from(self.fluid.filter_iterations))),
            "absorption" => n(self.fluid.absorption),
            "speed_range" => n(self.speed_range),
            _ => p
                .scalars()
                .iter()
                .find(|(r, _)| r.name == name)
                .map(|(_, v)| Value::Number(shortest(*v as f32))),
        }
    }

    /// Every control's name and value, in [`specs`] order.
    pub fn all(&self, limits: &Limits) -> Vec<(&'static str, Value)> {
        specs(limits)
            .into_iter()
            .map(|s| (s.name, self.get(s.name).expect("every spec has a value")))
            .collect()
    }

    /// Sets one control after checking it; on error nothing changes and the message says why
    /// in words.
    pub fn set(&mut self, limits: &Limits, name: &str, value: &Value) -> Result<Effect, String> {
        match name {
            "scene" => {
                let v = text(name, value)?;
                if !PRESETS.contains(&v) {
                    return Err(format!(
                        "unknown scene \"{v}\": use one of {}",
                        PRESETS.join(", ")
                    ));
                }
                self.scene = v.into();
                return Ok(Effect::Rebuild);
            }
            "sort" => {
                self.params.sort = text(name, value)?.parse::<SortMethod>()?;
                return Ok(Effect::Params);
            }
            "tool" => {
                self.pull = match text(name, value)? {
                    "push" => false,
                    "pull" => true,
                    other => return Err(format!("unknown tool \"{other}\": use push or pull")),
                };
                return Ok(Effect::Tool);
            }
            "colormap" => {
                self.colormap = text(name, value)?.parse()?;
                return Ok(Effect::Style);
            }
            "render_mode" => {
                self.mode = RenderMode::parse(text(name, value)?)?;
                return Ok(Effect::Style);
            }
            "filter" => {
                self.fluid.filter = Filter::parse(text(name, value)?)?;
                return Ok(Effect::Style);
            }
            "debug_view" => {
                self.fluid.debug = DebugView::parse(text(name, value)?)?;
                return Ok(Effect::Style);
            }
            "water_colour" => {
                self.fluid.water_colour = parse_colour(text(name, value)?)?;
                return Ok(Effect::Style);
            }
            "thickness_resolution" => {
                let v = text(name, value)?;
                self.fluid.thickness_scale = THICKNESS_SCALES
                    .iter()
                    .find(|(n, _)| *n == v)
                    .map(|(_, s)| *s)
                    .ok_or_else(|| {
                        format!("unknown thickness resolution \"{v}\": use quarter, half or full")
                    })?;
                return Ok(Effect::Style);
            }
            _ => {}
        }
        let ((lo, hi), unit) = limits.range(name).ok_or_else(|| unknown(name))?;
        let x = in_range(name, number(name, value)?, (lo, hi), unit)?;
        let axis = |n: &str| match n.as_bytes().last() {
            Some(b'x') => 0,
            Some(b'y') => 1,
            _ => 2,
        };
        match name {
            "particles" => {
                self.particles = x.round() as u32;
                Ok(Effect::Rebuild)
            }
            "container_x" | "container_y" | "container_z" => {
                self.container[axis(name)] = x as f32;
                Ok(Effect::Container)
            }
            "render_scale" => {
                self.render_scale = x as f32;
                Ok(Effect::RenderScale)
            }
            "speed_range" => {
                self.speed_range = x as f32;
                Ok(Effect::Style)
            }
            "filter_radius" => {
                self.fluid.filter_radius = x as f32;
                Ok(Effect::Style)
            }
            "filter_iterations" => {
                self.fluid.filter_iterations = x.round() as u32;
                Ok(Effect::Style)
            }
            "absorption" => {
                self.fluid.absorption = x as f32;
                Ok(Effect::Style)
            }
            _ => {
                self.params.set(name, x).map_err(|e| e.to_string())?;
                Ok(Effect::Params)
            }
        }
    }
}

impl Settings {
    /// Settings for a preset at a particle budget, with the preset's own tank and parameters.
    pub fn for_preset(name: &str, particles: u32, render_scale: f32) -> Option<Self> {
        Some(Self::from_scene(preset(name)?, particles, render_scale))
    }

    /// Settings for any scene (a preset, a share link, a file) at a particle budget.
    pub fn from_scene(scene: Scene, particles: u32, render_scale: f32) -> Self {
        let r = &scene.render;
        Self {
            params: scene.params.clone(),
            scene: scene.name.clone(),
            particles,
            container: scene.container.aabb().size().to_array(),
            pull: false,
            colormap: r.colormap,
            speed_range: r.speed_range,
            render_scale,
            mode: r.mode,
            fluid: FluidStyle {
                filter: r.filter,
                filter_radius: r.filter_radius,
                filter_iterations: r.filter_iterations,
                thickness_scale: r.thickness_scale,
                water_colour: parse_colour(&r.water_colour)
                    .unwrap_or(FluidStyle::default().water_colour),
                absorption: r.absorption,
                debug: DebugView::None,
            },
            layout: scene,
        }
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
        scene.render = RenderSpec {
            mode: self.mode,
            colormap: self.colormap,
            speed_range: self.speed_range,
            filter: self.fluid.filter,
            filter_radius: self.fluid.filter_radius,
            filter_iterations: self.fluid.filter_iterations,
            thickness_scale: self.fluid.thickness_scale,
            water_colour: format_colour(self.fluid.water_colour),
            absorption: self.fluid.absorption,
        };
        scene
    }
}

/// The f64 nearest the shortest decimal that reads back as `x`: a damping of 0.3 reads as
/// 0.3 in JS, not 0.30000001192092896.
fn shortest(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(f64::from(x))
}

/// The render scale a device starts with: its full resolution up to
/// [`DEFAULT_MAX_PIXEL_RATIO`] device pixels per CSS pixel.
pub fn default_render_scale(device_pixel_ratio: f64) -> f32 {
    let dpr = if device_pixel_ratio.is_finite() && device_pixel_ratio > 0.0 {
        device_pixel_ratio
    } else {
        1.0
    };
    (DEFAULT_MAX_PIXEL_RATIO / dpr).clamp(RENDER_SCALE_RANGE.0, 1.0) as f32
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
    };

    #[test]
    fn every_spec_reads_back_and_sliders_lie_inside_the_valid_range() {
        let s = settings();
        let specs = specs(&LIMITS);
        assert_eq!(specs.len(), NUMBERS.len() + CHOICES.len());
        for spec in &specs {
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
        let all = s.all(&LIMITS);
        assert_eq!(all.len(), specs.len());
        // Every solver parameter has a control.
        for r in crate::sim::params::RANGES {
            assert!(
                specs.iter().any(|s| s.name == r.name),
                "{} has no control",
                r.name
            );
        }
    }

    #[test]
    fn valid_values_apply_with_their_effect() {
        let mut s = settings();
        let n = Value::Number;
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
        let t = |v: &str| Value::Text(v.into());
        assert_eq!(s.set(&LIMITS, "sort", &t("bitonic")), Ok(Effect::Params));
        assert_eq!(s.params.sort, SortMethod::Bitonic);
        assert_eq!(s.set(&LIMITS, "tool", &t("pull")), Ok(Effect::Tool));
        assert!(s.pull);
        assert_eq!(s.set(&LIMITS, "colormap", &t("turbo")), Ok(Effect::Style));
        assert_eq!(
            s.set(&LIMITS, "render_mode", &t("particles")),
            Ok(Effect::Style)
        );
        assert_eq!(s.mode, RenderMode::Particles);
        assert_eq!(
            s.set(&LIMITS, "filter", &t("narrow-range")),
            Ok(Effect::Style)
        );
        assert_eq!(
            s.set(&LIMITS, "filter_iterations", &n(0.0)),
            Ok(Effect::Style)
        );
        assert_eq!(s.fluid.filter_iterations, 0);
        assert_eq!(
            s.set(&LIMITS, "thickness_resolution", &t("quarter")),
            Ok(Effect::Style)
        );
        assert_eq!(s.fluid.thickness_scale, 0.25);
        assert_eq!(
            s.set(&LIMITS, "water_colour", &t("#1a6fb5")),
            Ok(Effect::Style)
        );
        assert_eq!(s.get("water_colour"), Some(t("#1a6fb5")));
        assert_eq!(
            s.set(&LIMITS, "debug_view", &t("normals")),
            Ok(Effect::Style)
        );
        assert_eq!(s.set(&LIMITS, "scene", &t("pool")), Ok(Effect::Rebuild));
        assert_eq!(s.get("scene"), Some(t("pool")));
        assert_eq!(
            s.set(&LIMITS, "smoothing_radius", &n(0.05)),
            Ok(Effect::Params)
        );
    }

    #[test]
    fn bad_values_are_refused_in_words_and_change_nothing() {
        let cases: [(&str, Value, &str); 14] = [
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
            ("container_x", Value::Number(1e30), "0.1..=5 m"),
            // 4.5× the spacing: beyond what the solver accepts.
            (
                "smoothing_radius",
                Value::Number(0.0675),
                "smoothing_radius",
            ),
            ("sort", Value::Text("quick".into()), "unknown sort method"),
            ("colormap", Value::Number(3.0), "named options"),
            ("scene", Value::Text("<img src=x>".into()), "unknown scene"),
        ];
        for (name, value, words) in cases {
            let mut s = settings();
            let e = s.set(&LIMITS, name, &value).unwrap_err();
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
    fn default_render_scale_caps_dense_screens() {
        assert_eq!(default_render_scale(1.0), 1.0);
        assert_eq!(default_render_scale(3.0), 0.5);
        assert_eq!(default_render_scale(f64::NAN), 1.0);
        assert_eq!(default_render_scale(100.0), 0.25);
    }
}
