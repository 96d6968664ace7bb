//! Share links: a scene as a short, versioned, URL-safe string, and a decoder that takes
//! anything (truncated, mangled, hostile, from a future version) and returns a usable scene
//! plus, in words, everything it had to change.
//!
//! Format: `<version>.<payload>`, where the payload is the scene's JSON with every field
//! equal to its default left out, deflated, then base64url without padding. Numbers are
//! written as the shortest decimal that reads back as the same f32, so a scene survives a
//! round trip exactly. Old versions stay readable: a payload is merged onto today's defaults,
//! and fields a version did not have simply keep them.

use super::spec::{
    BoxSpec, CameraSpec, RenderSpec, Scene, SphereSpec, SCENE_VERSION, SPACING_RANGE,
};
use crate::render::colormap::Colormap;
use crate::render::fluid::style::{parse_colour, Filter, MAX_FILTER_ITERATIONS};
use crate::render::RenderMode;
use crate::sim::constants::MAX_OBSTACLES;
use crate::sim::emitter::{Emitter, MAX_EMITTERS};
use crate::sim::params::{range_of, GRAVITY_RANGE};
use crate::sim::{MovingWall, Obstacle, Params, SortMethod, H_OVER_SPACING};
use base64::Engine;
use glam::Vec3;
use serde_json::Value;

/// Longest link text the decoder reads; the rest is cut off.
pub const MAX_LINK_CHARS: usize = 16 * 1024;
/// Most bytes a payload may inflate to (a deflate bomb stops here).
pub const MAX_INFLATED: usize = 64 * 1024;
/// Largest scene file the importer reads.
pub const MAX_FILE_BYTES: usize = 4 * 1024 * 1024;
/// Coordinates a shared scene may use, m on every axis.
pub const MAX_EXTENT: f32 = 100.0;
/// Most fluid boxes, and separately fluid spheres, a shared scene may hold.
pub const MAX_BODIES: usize = 32;
/// Largest particle budget a link may ask for; the app lowers it to what the device holds.
pub const MAX_LINK_PARTICLES: u32 = 2_000_000;
/// The budget given to a scene whose lattice would need more particles than
/// [`MAX_LINK_PARTICLES`].
pub const FALLBACK_PARTICLES: u32 = 20_000;
const MAX_NAME_CHARS: usize = 60;

const B64: base64::engine::GeneralPurpose = base64::engine::general_purpose::URL_SAFE_NO_PAD;

/// The share string of `scene`.
pub fn encode(scene: &Scene) -> String {
    let mut value = serde_json::to_value(scene).expect("a scene always serialises");
    let defaults = serde_json::to_value(Scene::default()).expect("a scene always serialises");
    strip_defaults(&mut value, &defaults);
    if let Value::Object(map) = &mut value {
        map.remove("version");
    }
    let json = serde_json::to_vec(&value).expect("a value always serialises");
    let packed = miniz_oxide::deflate::compress_to_vec(&json, 9);
    format!("{SCENE_VERSION}.{}", B64.encode(packed))
}

/// Removes every entry equal to its default from the scene and from its parameter and
/// render sections (the structs whose fields all have defaults).
fn strip_defaults(value: &mut Value, defaults: &Value) {
    let strip = |value: &mut Value, defaults: &Value| {
        if let (Value::Object(map), Value::Object(def)) = (value, defaults) {
            map.retain(|k, v| def.get(k) != Some(v));
        }
    };
    for section in ["params", "render"] {
        if let (Some(v), Some(d)) = (value.get_mut(section), defaults.get(section)) {
            strip(v, d);
        }
    }
    strip(value, defaults);
}

/// A decoded link: the scene to load, and what was changed from what the link asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct Decoded {
    pub scene: Scene,
    pub changes: Vec<String>,
}

/// Reads a share string, a whole URL holding one in `s=`, or anything else. Never fails:
/// what cannot be read is replaced by defaults, and `changes` says so.
pub fn decode(text: &str) -> Decoded {
    let mut changes = Vec::new();
    let value = read_payload(text, &mut changes);
    finish(value, changes)
}

/// The scene from what could be read, or the default preset when nothing could.
fn finish(value: Option<Value>, mut changes: Vec<String>) -> Decoded {
    let scene = match value {
        Some(v) => sanitize(v, &mut changes),
        None => fallback(),
    };
    Decoded { scene, changes }
}

/// What a link or file that could not be read at all shows instead.
pub fn fallback() -> Scene {
    super::preset(super::PRESETS[0]).expect("the default preset exists")
}

/// Reads a scene file's JSON (an export, or one written by hand) with the same care as a
/// link: never fails, and lists what it changed.
pub fn from_json(text: &str) -> Decoded {
    let mut changes = Vec::new();
    let value = if text.len() > MAX_FILE_BYTES {
        changes.push(format!(
            "The scene file is larger than {MAX_FILE_BYTES} bytes; showing the default scene."
        ));
        None
    } else {
        match serde_json::from_str::<Value>(text) {
            Ok(v @ Value::Object(_)) => Some(v),
            Ok(_) => {
                changes.push(
                    "The file is JSON but not a scene description; showing the default scene."
                        .into(),
                );
                None
            }
            Err(e) => {
                changes.push(format!(
                    "The file is not valid JSON ({e}); showing the default scene."
                ));
                None
            }
        }
    };
    if let Some(v) = value
        .as_ref()
        .and_then(|v| v.get("version"))
        .and_then(Value::as_u64)
    {
        if v > u64::from(SCENE_VERSION) {
            changes.push(format!(
                "The file comes from a newer Tidepool (format {v}); what this version understands was used."
            ));
        }
    }
    finish(value, changes)
}

fn shown(text: &str) -> String {
    let clean: String = text.chars().filter(|c| !c.is_control()).take(40).collect();
    if text.chars().count() > 40 {
        format!("{clean}…")
    } else {
        clean
    }
}

fn read_payload(text: &str, changes: &mut Vec<String>) -> Option<Value> {
    let mut text = text.trim();
    if let Some(i) = text.find("s=") {
        text = &text[i + 2..];
        text = text.split(['&', '#']).next().unwrap_or("");
    }
    if text.len() > MAX_LINK_CHARS {
        changes.push(format!(
            "The link is longer than {MAX_LINK_CHARS} characters; only its start was read."
        ));
        let mut end = MAX_LINK_CHARS;
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        text = &text[..end];
    }
    let Some((version, payload)) = text.split_once('.') else {
        changes.push(
            "The link holds no scene (it has no version mark); showing the default scene.".into(),
        );
        return None;
    };
    match version.parse::<u32>() {
        Ok(v) if v > SCENE_VERSION => changes.push(format!(
            "The link comes from a newer Tidepool (format {v}; this one reads up to {SCENE_VERSION}); \
             what this version understands was used."
        )),
        Ok(0) | Err(_) => {
            changes.push(format!(
                "The link's version mark \"{}\" is not valid; reading it as format {SCENE_VERSION}.",
                shown(version)
            ));
        }
        Ok(_) => {}
    }
    let cleaned: String = payload
        .chars()
        .filter(|c| !c.is_whitespace() && *c != '=')
        .collect();
    let bytes = match B64.decode(cleaned.replace('+', "-").replace('/', "_")) {
        Ok(b) => b,
        Err(_) => {
            changes.push(
                "The link's scene data is damaged (not base64url); showing the default scene."
                    .into(),
            );
            return None;
        }
    };
    let json = match miniz_oxide::inflate::decompress_to_vec_with_limit(&bytes, MAX_INFLATED) {
        Ok(j) => j,
        Err(_) => {
            changes.push(
                "The link's scene data is truncated or damaged and could not be unpacked; showing the default scene."
                    .into(),
            );
            return None;
        }
    };
    match serde_json::from_slice::<Value>(&json) {
        Ok(v @ Value::Object(_)) => Some(v),
        _ => {
            changes.push(
                "The link's scene data is not a scene description; showing the default scene."
                    .into(),
            );
            None
        }
    }
}

/// Builds a scene field by field from untrusted JSON, clamping or dropping what is out of
/// bounds and noting each change.
fn sanitize(value: Value, changes: &mut Vec<String>) -> Scene {
    let mut scene = Scene::default();
    let Value::Object(map) = value else {
        return scene;
    };
    let mut ch = |m: String| changes.push(m);
    for (key, v) in map {
        match key.as_str() {
            "version" => {}
            "name" => match v.as_str() {
                Some(n) => {
                    let clean: String = n
                        .chars()
                        .filter(|c| !c.is_control())
                        .take(MAX_NAME_CHARS)
                        .collect();
                    if clean != n {
                        ch(format!("The scene name was shortened to \"{clean}\"."));
                    }
                    scene.name = clean;
                }
                None => ch("Ignored the scene name: it is not text.".into()),
            },
            "container" => match serde_json::from_value::<BoxSpec>(v) {
                Ok(b) => scene.container = clamp_box(b, "the tank", &mut ch),
                Err(_) => ch("Ignored the tank: it is not a {min, max} box.".into()),
            },
            "fluid" => {
                scene.fluid = list(v, "fluid box", MAX_BODIES, &mut ch, |b: BoxSpec, ch| {
                    Some(clamp_box(b, "a fluid box", ch))
                })
            }
            "fluid_spheres" => {
                scene.fluid_spheres = list(
                    v,
                    "fluid sphere",
                    MAX_BODIES,
                    &mut ch,
                    |s: SphereSpec, ch| clamp_sphere(s, ch),
                )
            }
            "obstacles" => {
                scene.obstacles = list(
                    v,
                    "obstacle",
                    MAX_OBSTACLES as usize,
                    &mut ch,
                    |o: Obstacle, ch| clamp_obstacle(o, ch),
                )
            }
            "emitters" => {
                scene.emitters = list(v, "emitter", MAX_EMITTERS, &mut ch, |e: Emitter, ch| {
                    clamp_emitter(e, ch)
                })
            }
            "moving_wall" => match v {
                Value::Null => scene.moving_wall = None,
                v => match serde_json::from_value::<MovingWall>(v) {
                    Ok(w) => scene.moving_wall = clamp_wall(w, &mut ch),
                    Err(_) => {
                        ch("Ignored the moving wall: it is not {axis, amplitude, period}.".into())
                    }
                },
            },
            "spacing" => match v.as_f64() {
                Some(x) => {
                    scene.spacing = clamp_f32(
                        x,
                        SPACING_RANGE.0 as f64,
                        SPACING_RANGE.1 as f64,
                        "particle spacing",
                        "m",
                        &mut ch,
                    )
                }
                None => ch("Ignored the particle spacing: it is not a number.".into()),
            },
            "particles" => match v {
                Value::Null => scene.particles = None,
                v => match v.as_f64() {
                    Some(x) => {
                        scene.particles = Some(
                            clamp_f32(
                                x,
                                1.0,
                                f64::from(MAX_LINK_PARTICLES),
                                "particle count",
                                "",
                                &mut ch,
                            )
                            .round() as u32,
                        )
                    }
                    None => ch("Ignored the particle count: it is not a number.".into()),
                },
            },
            "params" => scene.params = params(v, &mut ch),
            "camera" => scene.camera = camera(v, &mut ch),
            "render" => scene.render = render(v, &mut ch),
            other => ch(format!(
                "Ignored \"{}\": this version does not know it.",
                shown(other)
            )),
        }
    }
    fit_budget(&mut scene, changes);
    scene
}

fn list<T: serde::de::DeserializeOwned>(
    v: Value,
    what: &str,
    max: usize,
    ch: &mut dyn FnMut(String),
    mut keep: impl FnMut(T, &mut dyn FnMut(String)) -> Option<T>,
) -> Vec<T> {
    let Value::Array(items) = v else {
        ch(format!("Ignored the {what}s: they are not a list."));
        return Vec::new();
    };
    if items.len() > max {
        ch(format!("Kept the first {max} of {} {what}s.", items.len()));
    }
    let mut out = Vec::new();
    for (i, item) in items.into_iter().take(max).enumerate() {
        match serde_json::from_value::<T>(item) {
            Ok(t) => out.extend(keep(t, ch)),
            Err(_) => ch(format!(
                "Dropped {what} {}: it is not a valid {what}.",
                i + 1
            )),
        }
    }
    out
}

fn clamp_f32(x: f64, lo: f64, hi: f64, what: &str, unit: &str, ch: &mut dyn FnMut(String)) -> f32 {
    let c = if x.is_finite() { x.clamp(lo, hi) } else { lo };
    let stored = c as f32;
    if f64::from(stored) != x && !(x.is_finite() && (x as f32) == stored) {
        let u = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        ch(format!(
            "The {what} {x}{u} is outside {lo}..{hi}{u}; using {stored}{u}."
        ));
    }
    stored
}

fn clamp_vec(v: [f32; 3], what: &str, ch: &mut dyn FnMut(String)) -> [f32; 3] {
    let e = f64::from(MAX_EXTENT);
    v.map(|x| clamp_f32(f64::from(x), -e, e, what, "m", ch))
}

fn clamp_box(b: BoxSpec, what: &str, ch: &mut dyn FnMut(String)) -> BoxSpec {
    let min = clamp_vec(b.min, &format!("{what}'s corner"), ch);
    let mut max = clamp_vec(b.max, &format!("{what}'s corner"), ch);
    let mut min = min;
    for a in 0..3 {
        if max[a] <= min[a] {
            if min[a] + 0.1 <= MAX_EXTENT {
                max[a] = min[a] + 0.1;
            } else {
                min[a] = MAX_EXTENT - 0.1;
                max[a] = MAX_EXTENT;
            }
            ch(format!(
                "{}'s max corner did not exceed its min corner; made it 0.1 m larger.",
                capitalise(what)
            ));
        }
    }
    BoxSpec { min, max }
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

fn clamp_sphere(s: SphereSpec, ch: &mut dyn FnMut(String)) -> Option<SphereSpec> {
    let centre = clamp_vec(s.centre, "sphere centre", ch);
    let radius = clamp_f32(
        f64::from(s.radius),
        0.005,
        f64::from(MAX_EXTENT),
        "sphere radius",
        "m",
        ch,
    );
    Some(SphereSpec { centre, radius })
}

fn clamp_obstacle(o: Obstacle, ch: &mut dyn FnMut(String)) -> Option<Obstacle> {
    Some(match o {
        Obstacle::Box { min, max } => {
            let b = clamp_box(
                BoxSpec {
                    min: min.to_array(),
                    max: max.to_array(),
                },
                "an obstacle",
                ch,
            );
            Obstacle::Box {
                min: Vec3::from(b.min),
                max: Vec3::from(b.max),
            }
        }
        Obstacle::Sphere { centre, radius } => {
            let s = clamp_sphere(
                SphereSpec {
                    centre: centre.to_array(),
                    radius,
                },
                ch,
            )?;
            Obstacle::Sphere {
                centre: Vec3::from(s.centre),
                radius: s.radius,
            }
        }
    })
}

fn clamp_emitter(e: Emitter, ch: &mut dyn FnMut(String)) -> Option<Emitter> {
    let mut direction = e.direction;
    if !direction.iter().all(|x| x.is_finite()) || Vec3::from(direction).length() < 1e-6 {
        ch("An emitter had no direction; it points up.".into());
        direction = [0.0, 1.0, 0.0];
    }
    Some(Emitter {
        position: clamp_vec(e.position, "emitter position", ch),
        direction,
        rate: clamp_f32(
            f64::from(e.rate),
            0.0,
            1e6,
            "emitter rate",
            "particles/s",
            ch,
        ),
        speed: clamp_f32(f64::from(e.speed), 0.01, 50.0, "emitter speed", "m/s", ch),
        radius: clamp_f32(f64::from(e.radius), 0.005, 5.0, "emitter radius", "m", ch),
    })
}

fn clamp_wall(w: MovingWall, ch: &mut dyn FnMut(String)) -> Option<MovingWall> {
    if w.axis > 2 {
        ch(format!(
            "Ignored the moving wall: axis {} is not 0, 1 or 2.",
            w.axis
        ));
        return None;
    }
    Some(MovingWall {
        axis: w.axis,
        amplitude: clamp_f32(
            f64::from(w.amplitude),
            -10.0,
            10.0,
            "wall amplitude",
            "m",
            ch,
        ),
        period: clamp_f32(f64::from(w.period), 0.05, 1000.0, "wall period", "s", ch),
    })
}

fn params(v: Value, ch: &mut dyn FnMut(String)) -> Params {
    let mut p = Params::default();
    let Value::Object(map) = v else {
        ch("Ignored the parameters: they are not an object.".into());
        return p;
    };
    for (k, v) in map {
        match k.as_str() {
            "gravity" => match serde_json::from_value::<[f64; 3]>(v) {
                Ok(g) => {
                    for (slot, x) in p.gravity.iter_mut().zip(g) {
                        *slot = clamp_f32(
                            x,
                            GRAVITY_RANGE.min,
                            GRAVITY_RANGE.max,
                            "gravity",
                            "m/s²",
                            ch,
                        );
                    }
                }
                Err(_) => ch("Ignored gravity: it is not three numbers.".into()),
            },
            "sort" => match v.as_str().map(str::parse::<SortMethod>) {
                Some(Ok(s)) => p.sort = s,
                _ => ch("Ignored the sort method: use counting or bitonic.".into()),
            },
            name => match (range_of(name), v.as_f64()) {
                (Some(r), Some(x)) => {
                    let c = clamp_f32(x, r.min, r.max, name, r.unit, ch);
                    p.set(name, f64::from(c))
                        .expect("a clamped value is in range");
                }
                (Some(_), None) => ch(format!("Ignored {name}: it is not a number.")),
                (None, _) => ch(format!(
                    "Ignored the parameter \"{}\": this version does not know it.",
                    shown(name)
                )),
            },
        }
    }
    p
}

fn camera(v: Value, ch: &mut dyn FnMut(String)) -> Option<CameraSpec> {
    if v.is_null() {
        return None;
    }
    match serde_json::from_value::<CameraSpec>(v) {
        Ok(c)
            if c.target.iter().all(|x| x.is_finite())
                && c.yaw.is_finite()
                && c.pitch.is_finite()
                && c.distance.is_finite() =>
        {
            let e = f64::from(MAX_EXTENT);
            Some(CameraSpec {
                target: clamp_vec(c.target, "camera target", ch),
                yaw: c.yaw,
                pitch: clamp_f32(f64::from(c.pitch), -1.5, 1.5, "camera pitch", "rad", ch),
                distance: clamp_f32(
                    f64::from(c.distance),
                    0.01,
                    10.0 * e,
                    "camera distance",
                    "m",
                    ch,
                ),
            })
        }
        _ => {
            ch("Ignored the camera: it is not a valid view; the tank is framed instead.".into());
            None
        }
    }
}

fn render(v: Value, ch: &mut dyn FnMut(String)) -> RenderSpec {
    let mut r = RenderSpec::default();
    let Value::Object(map) = v else {
        ch("Ignored the render settings: they are not an object.".into());
        return r;
    };
    for (k, v) in map {
        let text = v.as_str().unwrap_or("");
        let num = v.as_f64();
        match k.as_str() {
            "mode" => match RenderMode::parse(text) {
                Ok(m) => r.mode = m,
                Err(e) => ch(format!("Ignored the render mode: {e}.")),
            },
            "colormap" => match text.parse::<Colormap>() {
                Ok(c) => r.colormap = c,
                Err(e) => ch(format!("Ignored the colormap: {e}.")),
            },
            "filter" => match Filter::parse(text) {
                Ok(f) => r.filter = f,
                Err(e) => ch(format!("Ignored the filter: {e}.")),
            },
            "water_colour" => match parse_colour(text) {
                Ok(_) => r.water_colour = text.to_ascii_lowercase(),
                Err(e) => ch(format!("Ignored the water colour: {e}.")),
            },
            "speed_range" | "filter_radius" | "filter_iterations" | "thickness_scale"
            | "absorption" => {
                let Some(x) = num else {
                    ch(format!("Ignored {k}: it is not a number."));
                    continue;
                };
                match k.as_str() {
                    "speed_range" => {
                        r.speed_range = clamp_f32(x, 0.05, 100.0, "colour range", "m/s", ch)
                    }
                    "filter_radius" => {
                        r.filter_radius = clamp_f32(x, 0.5, 16.0, "smoothing radius", "radii", ch)
                    }
                    "filter_iterations" => {
                        r.filter_iterations = clamp_f32(
                            x,
                            0.0,
                            f64::from(MAX_FILTER_ITERATIONS),
                            "smoothing passes",
                            "",
                            ch,
                        )
                        .round() as u32
                    }
                    "thickness_scale" => {
                        let nearest = [0.25f32, 0.5, 1.0]
                            .into_iter()
                            .min_by(|a, b| {
                                (f64::from(*a) - x)
                                    .abs()
                                    .total_cmp(&(f64::from(*b) - x).abs())
                            })
                            .expect("three choices");
                        if f64::from(nearest) != x {
                            ch(format!("The thickness resolution {x} is not 0.25, 0.5 or 1; using {nearest}."));
                        }
                        r.thickness_scale = nearest;
                    }
                    _ => r.absorption = clamp_f32(x, 0.0, 200.0, "absorption", "1/m", ch),
                }
            }
            other => ch(format!(
                "Ignored the render setting \"{}\": this version does not know it.",
                shown(other)
            )),
        }
    }
    r
}

/// Keeps the smoothing radius within its allowed ratio to the spacing, and the lattice
/// within the particle budget.
fn fit_budget(scene: &mut Scene, changes: &mut Vec<String>) {
    let (lo, hi) = H_OVER_SPACING;
    let ratio = scene.params.smoothing_radius / scene.spacing;
    if !(lo..=hi).contains(&ratio) {
        let fixed = ratio.clamp(lo, hi) * scene.spacing;
        changes.push(format!(
            "The smoothing radius {} m was {ratio:.2}× the particle spacing (allowed {lo}–{hi}×); using {fixed} m.",
            scene.params.smoothing_radius
        ));
        scene.params.smoothing_radius = fixed;
    }
    if scene.particles.is_none() {
        let volume = lattice_estimate(scene);
        if volume > f64::from(MAX_LINK_PARTICLES) {
            changes.push(format!(
                "The fluid would need about {volume:.0} particles at this spacing; using a budget of {FALLBACK_PARTICLES}."
            ));
            scene.particles = Some(FALLBACK_PARTICLES);
        }
    }
}

/// About how many particles the scene's bodies hold at its spacing.
pub fn lattice_estimate(scene: &Scene) -> f64 {
    let s = f64::from(scene.spacing);
    let boxes: f64 = scene
        .fluid
        .iter()
        .map(|b| {
            (0..3)
                .map(|a| (f64::from(b.max[a]) - f64::from(b.min[a])).max(0.0) / s)
                .product::<f64>()
        })
        .sum();
    let spheres: f64 = scene
        .fluid_spheres
        .iter()
        .map(|b| 4.0 / 3.0 * std::f64::consts::PI * (f64::from(b.radius) / s).powi(3))
        .sum();
    boxes + spheres
}

/// Whether a scene lies within what a link may ask for (the decoder's guarantee).
pub fn within_limits(scene: &Scene) -> bool {
    let coords_ok = |v: &[f32; 3]| v.iter().all(|x| x.is_finite() && x.abs() <= MAX_EXTENT);
    let box_ok =
        |b: &BoxSpec| coords_ok(&b.min) && coords_ok(&b.max) && (0..3).all(|a| b.max[a] > b.min[a]);
    let r = &scene.render;
    box_ok(&scene.container)
        && scene.fluid.len() <= MAX_BODIES
        && scene.fluid.iter().all(box_ok)
        && scene.fluid_spheres.len() <= MAX_BODIES
        && scene
            .fluid_spheres
            .iter()
            .all(|s| coords_ok(&s.centre) && s.radius > 0.0 && s.radius <= MAX_EXTENT)
        && crate::sim::check_obstacles(&scene.obstacles).is_ok()
        && scene.emitters.len() <= MAX_EMITTERS
        && scene.emitters.iter().all(Emitter::is_valid)
        && scene.moving_wall.is_none_or(|w| w.is_valid())
        && (SPACING_RANGE.0..=SPACING_RANGE.1).contains(&scene.spacing)
        && scene
            .particles
            .is_none_or(|n| (1..=MAX_LINK_PARTICLES).contains(&n))
        && (scene.particles.is_some() || lattice_estimate(scene) <= f64::from(MAX_LINK_PARTICLES))
        && scene.params.validate().is_ok()
        && (H_OVER_SPACING.0..=H_OVER_SPACING.1)
            .contains(&(scene.params.smoothing_radius / scene.spacing))
        && scene
            .camera
            .is_none_or(|c| c.distance.is_finite() && c.distance > 0.0)
        && parse_colour(&r.water_colour).is_ok()
        && r.filter_iterations <= MAX_FILTER_ITERATIONS
        && [0.25, 0.5, 1.0].contains(&r.thickness_scale)
        && r.speed_range.is_finite()
        && r.filter_radius.is_finite()
        && r.absorption.is_finite()
}
