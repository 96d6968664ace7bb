//! Share links: a scene as a short, versioned, URL-safe string, and a decoder that takes
//! anything (truncated, mangled, hostile, from a future version) and returns a usable scene
//! plus, in words, everything it had to change.
//!
//! Format: `<version>.<payload>`, where the payload is the scene's JSON with every field
//! equal to its default left out, deflated, then base64url without padding. Numbers are
//! written as the shortest decimal that reads back as the same f32, so a scene survives a
//! round trip exactly. Old versions stay readable: a payload is merged onto today's defaults,
//! and fields a version did not have simply keep them.
//!
//! Natively `miniz_oxide` deflates; the page leaves that one step to the browser
//! (`web::deflate`), through [`payload`], [`link_of`] and [`unpack`].

use super::limits::{
    CAMERA_DISTANCE, CAMERA_PITCH, EXTENT, MAX_BODIES, MAX_NAME_CHARS, MIN_BOX, PARTICLES, RADIUS,
    SPACING,
};
use super::notices::{summarise, Unknown};
use super::spec::{BoxSpec, CameraSpec, RenderSpec, Scene, SphereSpec, DEFAULT_BUDGET};
use super::version::SCENE_VERSION;
use crate::render::settings::{parse_colour, ThicknessResolution};
use crate::render::Style;
use crate::settings::{
    clamp_notice, shorten as shown, Number, Range, Setting, Value as SettingValue,
};
use crate::sim::constants::MAX_OBSTACLES;
use crate::sim::emitter::{Emitter, MAX_EMITTERS};
use crate::sim::{smoothing_range, MovingWall, Obstacle, Params, H_OVER_SPACING};
use base64::Engine;
use glam::Vec3;
use serde_json::Value;

/// Longest link text the decoder reads; the rest is cut off.
pub const MAX_LINK_CHARS: usize = 16 * 1024;
/// Most bytes a payload may inflate to (a deflate bomb stops here).
pub const MAX_INFLATED: usize = 64 * 1024;
/// Why a link's payload could not be inflated, when it is the payload's fault.
pub const DAMAGED: &str =
    "The link's scene data is truncated or damaged and could not be unpacked; showing the default scene.";
/// Largest scene file the importer reads.
pub const MAX_FILE_BYTES: usize = 4 * 1024 * 1024;

const B64: base64::engine::GeneralPurpose = base64::engine::general_purpose::URL_SAFE_NO_PAD;
/// What links are read with: a link cut short ends in a character whose spare bits are not
/// zero, and the inflater, not the base64, should be the one to say it is truncated.
const B64_READ: base64::engine::GeneralPurpose = base64::engine::GeneralPurpose::new(
    &base64::alphabet::URL_SAFE,
    base64::engine::GeneralPurposeConfig::new()
        .with_decode_padding_mode(base64::engine::DecodePaddingMode::RequireNone)
        .with_decode_allow_trailing_bits(true),
);

/// The share string of `scene`.
#[cfg(not(target_arch = "wasm32"))]
pub fn encode(scene: &Scene) -> String {
    link_of(&miniz_oxide::deflate::compress_to_vec(&payload(scene), 9))
}

/// The JSON a link of `scene` deflates: every entry equal to its default left out.
pub fn payload(scene: &Scene) -> Vec<u8> {
    let mut value = crate::json::to_value(scene).expect("a scene always serialises");
    let defaults = crate::json::to_value(&Scene::default()).expect("a scene always serialises");
    strip_defaults(&mut value, &defaults);
    if let Value::Object(map) = &mut value {
        map.remove("version");
    }
    serde_json::to_vec(&value).expect("a value always serialises")
}

/// The share string of a deflated [`payload`].
pub fn link_of(deflated: &[u8]) -> String {
    format!("{SCENE_VERSION}.{}", B64.encode(deflated))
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

/// Reads a share string, a whole URL holding one in its `s` parameter, or anything else.
/// Never fails: what cannot be read is replaced by defaults, and `changes` says so.
#[cfg(not(target_arch = "wasm32"))]
pub fn decode(text: &str) -> Decoded {
    let link = unpack(text);
    let inflated = link.deflated().ok_or(DAMAGED).and_then(|bytes| {
        miniz_oxide::inflate::decompress_to_vec_with_limit(bytes, MAX_INFLATED).map_err(|_| DAMAGED)
    });
    link.read(inflated.map_err(String::from))
}

/// A link read as far as its deflated payload. Inflating that is left to the caller
/// (natively `miniz_oxide`, in the page the browser's `DecompressionStream`), so the page's
/// module carries no inflater.
#[derive(Clone, Debug, PartialEq)]
pub struct Unpacked {
    version: u32,
    deflated: Option<Vec<u8>>,
    changes: Vec<String>,
}

/// Reads `text` as [`decode`] does, up to the payload to inflate.
pub fn unpack(text: &str) -> Unpacked {
    let mut changes = Vec::new();
    let (version, deflated) = match link_text(text) {
        Ok(link) => read_link(&link, &mut changes),
        Err(why) => {
            changes.push(format!("{why}; showing the default scene."));
            (SCENE_VERSION, None)
        }
    };
    Unpacked {
        version,
        deflated,
        changes,
    }
}

impl Unpacked {
    /// The payload to inflate; none when the link could not be read that far.
    pub fn deflated(&self) -> Option<&[u8]> {
        self.deflated.as_deref()
    }

    /// The scene from the inflated payload, or from why it could not be inflated (in
    /// words); a payload larger than [`MAX_INFLATED`] is [`DAMAGED`].
    pub fn read(self, inflated: Result<Vec<u8>, String>) -> Decoded {
        let mut changes = self.changes;
        if self.deflated.is_none() {
            return finish(None, changes);
        }
        let json = match inflated {
            Ok(json) if json.len() <= MAX_INFLATED => json,
            Ok(_) => {
                changes.push(DAMAGED.into());
                return finish(None, changes);
            }
            Err(why) => {
                changes.push(why);
                return finish(None, changes);
            }
        };
        // One JSON reader for links, files and the benchmark's options: from text.
        let value = std::str::from_utf8(&json)
            .ok()
            .and_then(|text| serde_json::from_str::<Value>(text).ok());
        match value {
            Some(Value::Object(mut map)) => {
                map.insert("version".into(), self.version.into());
                finish(Some(Value::Object(map)), changes)
            }
            _ => {
                changes.push(
                    "The link's scene data is not a scene description; showing the default scene."
                        .into(),
                );
                finish(None, changes)
            }
        }
    }
}

/// The share string `text` holds: `text` itself when it is not a URL, else the `s`
/// parameter of its query (or of its hash, `#s=…` or `#/?s=…`), percent-decoded. A URL
/// without one is refused in words.
pub fn link_text(text: &str) -> Result<String, String> {
    let text = text.trim();
    let url = text.contains("://") || text.starts_with(['?', '#', '/']) || text.starts_with("s=");
    if !url {
        return Ok(text.into());
    }
    let (before_hash, hash) = text.split_once('#').unwrap_or((text, ""));
    let query = before_hash.split_once('?').map_or("", |(_, q)| q);
    let query = if text.starts_with("s=") {
        before_hash
    } else {
        query
    };
    let hash_query = hash.split_once('?').map_or(hash, |(_, q)| q);
    [query, hash_query]
        .into_iter()
        .flat_map(|q| q.split('&'))
        .find_map(|pair| pair.strip_prefix("s="))
        .map(percent_decode)
        .ok_or_else(|| {
            format!(
                "The address \"{}\" holds no scene (it has no s= parameter)",
                shown(text)
            )
        })
}

/// `%XX` escapes as the bytes they stand for; anything else as it is.
fn percent_decode(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = bytes
            .get(i + 1..i + 3)
            .and_then(|h| std::str::from_utf8(h).ok())
            .and_then(|h| u8::from_str_radix(h, 16).ok());
        match (bytes[i], hex) {
            (b'%', Some(b)) => {
                out.push(b);
                i += 3;
            }
            (b, _) => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The scene from what could be read, or the default preset when nothing could.
fn finish(value: Option<Value>, mut changes: Vec<String>) -> Decoded {
    let scene = match value {
        Some(mut v) => {
            changes.extend(super::version::upgrade(&mut v));
            sanitize(v, &mut changes)
        }
        None => fallback(),
    };
    Decoded {
        scene,
        changes: summarise(changes),
    }
}

/// Checks a scene as a link or a file would be: what comes back is within limits, with the
/// changes listed.
pub fn check(scene: &Scene) -> Decoded {
    finish(crate::json::to_value(scene).ok(), Vec::new())
}

/// What a link or file that could not be read at all shows instead.
pub fn fallback() -> Scene {
    super::preset(super::PRESETS[0]).expect("the default preset exists")
}

/// Reads a scene file's JSON (an export, or one written by hand) with the same care as a
/// link, listing what it changed. A file that is too large, not JSON or not a scene is
/// refused, with why, so whoever opened it keeps the scene they had.
pub fn from_json(text: &str) -> Result<Decoded, String> {
    let mut changes = Vec::new();
    if text.len() > MAX_FILE_BYTES {
        return Err(format!(
            "the file is larger than a scene file may be ({} MiB)",
            MAX_FILE_BYTES >> 20
        ));
    }
    let value = match serde_json::from_str::<Value>(text) {
        Ok(v @ Value::Object(_)) => v,
        Ok(_) => return Err("the file is JSON but not a scene description".into()),
        Err(e) => return Err(format!("the file is not valid JSON ({e})")),
    };
    if let Some(v) = value.get("version").and_then(Value::as_u64) {
        if v > u64::from(SCENE_VERSION) {
            changes.push(format!(
                "The file comes from a newer Tidepool (format {v}); what this version understands was used."
            ));
        }
    }
    Ok(finish(Some(value), changes))
}

/// The version and the deflated payload of a share string.
fn read_link(text: &str, changes: &mut Vec<String>) -> (u32, Option<Vec<u8>>) {
    let mut text = text.trim();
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
        return (SCENE_VERSION, None);
    };
    let version = match version.parse::<u32>() {
        Ok(v) if v > SCENE_VERSION => {
            changes.push(format!(
                "The link comes from a newer Tidepool (format {v}; this one reads up to {SCENE_VERSION}); \
                 what this version understands was used."
            ));
            SCENE_VERSION
        }
        Ok(0) | Err(_) => {
            changes.push(format!(
                "The link's version mark \"{}\" is not valid; reading it as format {SCENE_VERSION}.",
                shown(version)
            ));
            SCENE_VERSION
        }
        Ok(v) => v,
    };
    let mut cleaned: String = payload
        .chars()
        .filter(|c| !c.is_whitespace() && *c != '=')
        .collect();
    // A last character alone in its group of four holds no whole byte: the link was cut
    // short there.
    if cleaned.len() % 4 == 1 {
        cleaned.pop();
    }
    match B64_READ.decode(cleaned.replace('+', "-").replace('/', "_")) {
        Ok(bytes) => (version, Some(bytes)),
        Err(_) => {
            changes.push(
                "The link's scene data is damaged (not base64url); showing the default scene."
                    .into(),
            );
            (version, None)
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
    use crate::render::settings::setting;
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
            && crate::render::settings::SETTINGS.iter().all(|s| {
                match (s.valid(), style.get(s.name)) {
                    (Some(range), Some(SettingValue::Number(v))) => range.holds(v as f32),
                    _ => true,
                }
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
