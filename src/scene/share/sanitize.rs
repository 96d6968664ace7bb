//! The sanitiser: a scene built field by field from untrusted JSON, every value clamped to
//! its limits or dropped with a word, and the check that a decoded scene lies within them.

use crate::render::style::{parse_colour, ThicknessResolution};
use crate::render::Style;
use crate::scene::limits::{
    CAMERA_DISTANCE, CAMERA_PITCH, EXTENT, MAX_BODIES, MAX_NAME_CHARS, MIN_BOX, PARTICLES, RADIUS,
    SPACING,
};
use crate::scene::notices::Unknown;
use crate::scene::spec::{BoxSpec, CameraSpec, RenderSpec, Scene, SphereSpec, DEFAULT_BUDGET};
use crate::settings::{clamp_notice, Number, Range, Setting, Value as SettingValue};
use crate::sim::constants::MAX_OBSTACLES;
use crate::sim::emitter::{Emitter, MAX_EMITTERS};
use crate::sim::{smoothing_range, MovingWall, Obstacle, Params, H_OVER_SPACING};
use glam::Vec3;
use serde_json::Value;

/// Builds a scene field by field from untrusted JSON, clamping or dropping what is out of
/// bounds and noting each change.
pub(super) fn sanitize(value: Value, changes: &mut Vec<String>) -> Scene {
    let mut scene = Scene::default();
    let Value::Object(map) = value else {
        return scene;
    };
    let mut unknown = Unknown::default();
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
                Some(x) => scene.spacing = clamp(x, SPACING, "particle spacing", "m", &mut ch),
                None => ch("Ignored the particle spacing: it is not a number.".into()),
            },
            "particles" => match v {
                Value::Null => scene.particles = None,
                v => match v.as_f64() {
                    Some(x) => {
                        scene.particles =
                            Some(clamp(x, PARTICLES, "particle count", "", &mut ch).round() as u32)
                    }
                    None => ch("Ignored the particle count: it is not a number.".into()),
                },
            },
            "params" => scene.params = params(v, &mut ch, &mut unknown),
            "camera" => scene.camera = camera(v, &mut ch),
            "render" => scene.render = render(v, &mut ch, &mut unknown),
            other => unknown.add(other),
        }
    }
    changes.extend(unknown.lines());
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

/// `x` clamped into `range` as the scene stores it (`f32`), noting a change.
fn clamp(x: f64, range: Range, what: &str, unit: &str, ch: &mut dyn FnMut(String)) -> f32 {
    let stored = range.clamp(x);
    if !(x.is_finite() && (x as f32) == stored) {
        ch(clamp_notice(what, x, range, stored, unit));
    }
    stored
}

fn clamp_vec(v: [f32; 3], what: &str, ch: &mut dyn FnMut(String)) -> [f32; 3] {
    v.map(|x| clamp(f64::from(x), EXTENT, what, "m", ch))
}

fn clamp_box(b: BoxSpec, what: &str, ch: &mut dyn FnMut(String)) -> BoxSpec {
    let min = clamp_vec(b.min, &format!("{what}'s corner"), ch);
    let mut max = clamp_vec(b.max, &format!("{what}'s corner"), ch);
    let mut min = min;
    let top = EXTENT.max as f32;
    for a in 0..3 {
        if max[a] <= min[a] {
            let step = MIN_BOX as f32;
            if min[a] + step <= top {
                max[a] = min[a] + step;
            } else {
                min[a] = top - step;
                max[a] = top;
            }
            ch(format!(
                "{}'s max corner did not exceed its min corner; made it {MIN_BOX} m larger.",
                capitalise(what)
            ));
        }
    }
    BoxSpec { min, max }
}

/// Labels are ASCII: ASCII case mapping keeps Unicode's case tables out of the download.
fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or_else(String::new, |f| {
        std::iter::once(f.to_ascii_uppercase()).chain(c).collect()
    })
}

fn clamp_sphere(s: SphereSpec, ch: &mut dyn FnMut(String)) -> Option<SphereSpec> {
    let centre = clamp_vec(s.centre, "sphere centre", ch);
    let radius = clamp(f64::from(s.radius), RADIUS, "sphere radius", "m", ch);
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
    if !Emitter::points(direction) {
        ch("An emitter had no direction; it points up.".into());
        direction = [0.0, 1.0, 0.0];
    }
    Some(Emitter {
        position: clamp_vec(e.position, "emitter position", ch),
        direction,
        rate: clamp(
            f64::from(e.rate),
            Emitter::RATE,
            "emitter rate",
            "particles/s",
            ch,
        ),
        speed: clamp(
            f64::from(e.speed),
            Emitter::SPEED,
            "emitter speed",
            "m/s",
            ch,
        ),
        radius: clamp(
            f64::from(e.radius),
            Emitter::RADIUS,
            "emitter radius",
            "m",
            ch,
        ),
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
        amplitude: clamp(
            f64::from(w.amplitude),
            MovingWall::AMPLITUDE,
            "wall amplitude",
            "m",
            ch,
        ),
        period: clamp(
            f64::from(w.period),
            MovingWall::PERIOD,
            "wall period",
            "s",
            ch,
        ),
    })
}

/// `x` clamped to a number setting's valid range, as the setting stores it.
fn clamp_setting(x: f64, s: &Setting, n: &Number, ch: &mut dyn FnMut(String)) -> SettingValue {
    let c = n.clamp(x, n.valid);
    if !(x.is_finite() && n.store(x) == c) {
        ch(clamp_notice(s.name, x, n.valid, c as f32, s.unit));
    }
    SettingValue::Number(c)
}

fn params(v: Value, ch: &mut dyn FnMut(String), unknown: &mut Unknown) -> Params {
    use crate::sim::params::setting;
    let mut p = Params::default();
    let Value::Object(map) = v else {
        ch("Ignored the parameters: they are not an object.".into());
        return p;
    };
    let put = |p: &mut Params, name: &str, value: SettingValue, ch: &mut dyn FnMut(String)| {
        if let Err(e) = p.set(name, &value) {
            ch(format!("Ignored {name}: {e}."));
        }
    };
    for (k, v) in map {
        match (k.as_str(), setting(&k)) {
            ("gravity", _) => match serde_json::from_value::<[f64; 3]>(v) {
                Ok(g) => {
                    for (axis, x) in ["gravity_x", "gravity_y", "gravity_z"].into_iter().zip(g) {
                        if let Some((s, n)) = setting(axis).and_then(|s| Some((s, s.numeric()?))) {
                            let value = clamp_setting(x, s, n, ch);
                            put(&mut p, axis, value, ch);
                        }
                    }
                }
                Err(_) => ch("Ignored gravity: it is not three numbers.".into()),
            },
            (name, Some(s)) => match (&v, s.numeric()) {
                (Value::String(t), None) => put(&mut p, name, SettingValue::Text(t.clone()), ch),
                (v, Some(n)) => match v.as_f64() {
                    Some(x) => {
                        let value = clamp_setting(x, s, n, ch);
                        put(&mut p, name, value, ch)
                    }
                    None => ch(format!("Ignored {name}: it is not a number.")),
                },
                _ => ch(format!(
                    "Ignored {name}: it is not one of its named options."
                )),
            },
            (name, None) => unknown.add(&format!("params.{name}")),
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
            Some(CameraSpec {
                target: clamp_vec(c.target, "camera target", ch),
                yaw: c.yaw,
                pitch: clamp(f64::from(c.pitch), CAMERA_PITCH, "camera pitch", "rad", ch),
                distance: clamp(
                    f64::from(c.distance),
                    CAMERA_DISTANCE,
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

fn render(v: Value, ch: &mut dyn FnMut(String), unknown: &mut Unknown) -> RenderSpec {
    use crate::render::style::setting;
    let mut style = Style::default();
    let Value::Object(map) = v else {
        ch("Ignored the render settings: they are not an object.".into());
        return RenderSpec::default();
    };
    for (k, v) in map {
        let Some((name, s)) = RenderSpec::FIELDS
            .iter()
            .find(|(field, _)| *field == k)
            .and_then(|(_, name)| Some((*name, setting(name)?)))
        else {
            unknown.add(&format!("render.{k}"));
            continue;
        };
        let value = match (name, &v, s.numeric()) {
            // Files store the thickness resolution as its scale.
            ("thickness_resolution", v, _) => match v.as_f64() {
                Some(x) => {
                    let r = ThicknessResolution::nearest(x);
                    if f64::from(r.scale()) != x {
                        let scales: Vec<String> = ThicknessResolution::ALL
                            .iter()
                            .map(|t| t.scale().to_string())
                            .collect();
                        let scales: Vec<&str> = scales.iter().map(String::as_str).collect();
                        ch(format!(
                            "The thickness resolution {x} is not {}; using {}.",
                            crate::settings::either(&scales),
                            r.scale()
                        ));
                    }
                    SettingValue::Text(r.name().into())
                }
                None => {
                    ch(format!("Ignored {k}: it is not a number."));
                    continue;
                }
            },
            (_, v, Some(n)) => match v.as_f64() {
                Some(x) => clamp_setting(x, s, n, ch),
                None => {
                    ch(format!("Ignored {k}: it is not a number."));
                    continue;
                }
            },
            (_, Value::String(t), None) => SettingValue::Text(t.clone()),
            _ => {
                ch(format!("Ignored {k}: it is not text."));
                continue;
            }
        };
        if let Err(e) = style.set(name, &value) {
            ch(format!(
                "Ignored the {}: {e}.",
                s.label.to_ascii_lowercase()
            ));
        }
    }
    RenderSpec::from_style(&style)
}

/// Keeps the smoothing radius within its allowed ratio to the spacing, and the lattice
/// within the particle budget.
fn fit_budget(scene: &mut Scene, changes: &mut Vec<String>) {
    let (lo, hi) = H_OVER_SPACING;
    let ratio = scene.params.smoothing_radius / scene.spacing;
    if !(lo..=hi).contains(&ratio) {
        let (min, max) = smoothing_range(scene.spacing);
        let fixed = scene.params.smoothing_radius.clamp(min, max);
        changes.push(format!(
            "The smoothing radius {} m was {ratio:.2}× the particle spacing (allowed {lo}–{hi}×); using {fixed} m.",
            scene.params.smoothing_radius
        ));
        scene.params.smoothing_radius = fixed;
    }
    if scene.particles.is_none() {
        let volume = lattice_estimate(scene);
        if volume > PARTICLES.max {
            changes.push(format!(
                "The fluid would need about {volume:.0} particles at this spacing; using a budget of {DEFAULT_BUDGET}."
            ));
            scene.particles = Some(DEFAULT_BUDGET);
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

/// Whether a scene lies within what a link may ask for: the decoder's guarantee. Checked
/// against the same limits the decoder clamps to, but independently of how it clamps, so
/// that a clamp the decoder loses shows here.
pub fn within_limits(scene: &Scene) -> bool {
    let coord = |x: f32| EXTENT.holds(x);
    let point = |v: &[f32; 3]| v.iter().all(|x| coord(*x));
    let box_ok = |min: &[f32; 3], max: &[f32; 3]| {
        point(min) && point(max) && (0..3).all(|a| max[a] > min[a])
    };
    let ball_ok = |c: &[f32; 3], r: f32| point(c) && RADIUS.holds(r);
    let obstacle_ok = |o: &Obstacle| match o {
        Obstacle::Box { min, max } => box_ok(&min.to_array(), &max.to_array()),
        Obstacle::Sphere { centre, radius } => ball_ok(&centre.to_array(), *radius),
    };
    let emitter_ok = |e: &Emitter| e.is_valid() && point(&e.position);
    let camera_ok = |c: &CameraSpec| {
        point(&c.target)
            && c.yaw.is_finite()
            && CAMERA_PITCH.holds(c.pitch)
            && CAMERA_DISTANCE.holds(c.distance)
    };
    let render_ok = |r: &RenderSpec| {
        let style = r.style();
        parse_colour("water_colour", &r.water_colour).is_ok()
            && ThicknessResolution::ALL
                .iter()
                .any(|t| t.scale() == r.thickness_scale)
            && crate::render::style::SETTINGS
                .iter()
                .all(|s| match (s.valid(), style.get(s.name)) {
                    (Some(range), Some(SettingValue::Number(v))) => range.holds(v as f32),
                    _ => true,
                })
    };
    let c = &scene.container;
    box_ok(&c.min, &c.max)
        && scene.fluid.len() <= MAX_BODIES
        && scene.fluid.iter().all(|b| box_ok(&b.min, &b.max))
        && scene.fluid_spheres.len() <= MAX_BODIES
        && scene
            .fluid_spheres
            .iter()
            .all(|s| ball_ok(&s.centre, s.radius))
        && scene.obstacles.len() <= MAX_OBSTACLES as usize
        && scene.obstacles.iter().all(obstacle_ok)
        && scene.emitters.len() <= MAX_EMITTERS
        && scene.emitters.iter().all(emitter_ok)
        && scene.moving_wall.is_none_or(|w| w.is_valid())
        && SPACING.holds(scene.spacing)
        && scene.particles.is_none_or(|n| PARTICLES.holds(n as f32))
        && (scene.particles.is_some() || lattice_estimate(scene) <= PARTICLES.max)
        && scene.params.validate().is_ok()
        && (H_OVER_SPACING.0..=H_OVER_SPACING.1)
            .contains(&(scene.params.smoothing_radius / scene.spacing))
        && scene.camera.as_ref().is_none_or(camera_ok)
        && render_ok(&scene.render)
        && scene.name.chars().count() <= MAX_NAME_CHARS
        && !scene.name.chars().any(char::is_control)
}
