//! Values as a host hands them over, and why one was refused.

use super::setting::Range;

/// A value as JS (or a file) hands it over: a number, or a string for choices and colours.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Number(f64),
    Text(String),
}

impl Value {
    /// The number, or why this is not one.
    pub fn number(&self, name: &str) -> Result<f64, SettingError> {
        match self {
            Value::Number(x) if x.is_finite() => Ok(*x),
            Value::Number(x) => Err(SettingError::NotFinite {
                name: name.into(),
                value: *x,
            }),
            Value::Text(t) => Err(SettingError::NotANumber {
                name: name.into(),
                got: shorten(t),
            }),
        }
    }

    /// The text, or why this is not text.
    pub fn text(&self, name: &str) -> Result<&str, SettingError> {
        match self {
            Value::Text(t) => Ok(t),
            Value::Number(x) => Err(SettingError::NotAChoice {
                name: name.into(),
                got: *x,
            }),
        }
    }

    pub fn to_json(&self) -> serde_json::Value {
        match self {
            Value::Number(x) => serde_json::json!(x),
            Value::Text(t) => serde_json::json!(t),
        }
    }
}

/// `n` with its thousands apart, as the panel and the README write counts: 5 166, 40 000.
pub fn grouped(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

/// The `f64` nearest the shortest decimal that reads back as `x`: a damping of 0.3 reads as
/// 0.3 in JS, not 0.30000001192092896.
pub fn shortest(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(f64::from(x))
}

/// What a refusal shows of untrusted text: no control characters, at most 40 characters.
pub fn shorten(text: &str) -> String {
    let clean: String = text.chars().filter(|c| !c.is_control()).take(40).collect();
    if text.chars().count() > 40 {
        format!("{clean}…")
    } else {
        clean
    }
}

/// `a`, `a or b`, `a, b or c`.
pub fn either(options: &[&str]) -> String {
    match options {
        [] => String::new(),
        [one] => (*one).to_string(),
        [rest @ .., last] => format!("{} or {last}", rest.join(", ")),
    }
}

fn with_unit(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// What a file or link is told when its `what` of `x` was brought into `range` as `stored`.
pub fn clamp_notice(what: &str, x: f64, range: Range, stored: f32, unit: &str) -> String {
    let u = with_unit(unit);
    format!(
        "The {what} {x}{u} is outside {}..{}{u}; using {}{u}.",
        range.min,
        range.max,
        shortest(stored)
    )
}

/// Why a setting was refused, in words; nothing changes when one is.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SettingError {
    #[error("unknown parameter \"{}\"", shorten(.0))]
    Unknown(String),
    #[error("{name} must be a finite number, got {value}")]
    NotFinite { name: String, value: f64 },
    #[error("{name} must be a number, got \"{got}\"")]
    NotANumber { name: String, got: String },
    #[error("{name} must be one of its named options, got {got}")]
    NotAChoice { name: String, got: f64 },
    #[error(
        "{name}: {value}{u} is outside the valid range {min}..={max}{u}",
        u = with_unit(unit)
    )]
    OutOfRange {
        name: String,
        value: f64,
        min: f64,
        max: f64,
        unit: &'static str,
    },
    #[error("unknown {what} \"{}\": use {}", shorten(.got), either(.options))]
    UnknownOption {
        what: String,
        got: String,
        options: Vec<&'static str>,
    },
    #[error("{name} must be #rrggbb, got \"{}\"", shorten(.got))]
    NotAColour { name: String, got: String },
    #[error("this device cannot use {what} \"{option}\": {why}")]
    Unsupported {
        what: String,
        option: &'static str,
        why: String,
    },
}
