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

use super::notices::summarise;
use super::spec::Scene;
use super::version::SCENE_VERSION;
use crate::settings::shorten as shown;
use base64::Engine;
use serde_json::Value;

mod sanitize;

use sanitize::sanitize;
pub use sanitize::{lattice_estimate, within_limits};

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
