//! Values as a host hands them over, and why one was refused.

use super::range::Range;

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

/// `n` with its thousands apart, as the panel and the docs write counts: 5 166, 40 000.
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

/// Powers of ten that an `f64` holds exactly.
const EXACT_POWERS: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The `f64` nearest the shortest decimal that reads back as `x`: a damping of 0.3 reads as
/// 0.3 in JS, not 0.30000001192092896. Clinger's fast path rather than parsing the text: an
/// f32's shortest digits (nine at most) and powers of ten up to 10²² are exact in an f64, so
/// one correctly rounded multiply or divide is the nearest f64, and the float parser's 10 KB
/// table stays out of the download. Beyond 10^±22 (never a setting's range) it is `x` itself.
pub fn shortest(x: f32) -> f64 {
    let text = format!("{x:e}");
    let Some((mantissa, exponent)) = text.split_once('e') else {
        return f64::from(x);
    };
    let (negative, mantissa) = match mantissa.strip_prefix('-') {
        Some(m) => (true, m),
        None => (false, mantissa),
    };
    let (whole, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let digits = whole
        .bytes()
        .chain(fraction.bytes())
        .try_fold(0u64, |d, b| {
            b.is_ascii_digit().then(|| d * 10 + u64::from(b - b'0'))
        });
    let (Some(digits), Ok(exponent)) = (digits, exponent.parse::<i32>()) else {
        return f64::from(x);
    };
    let exponent = exponent - fraction.len() as i32;
    let magnitude = match usize::try_from(exponent.unsigned_abs()) {
        Ok(k) if k < EXACT_POWERS.len() && exponent >= 0 => digits as f64 * EXACT_POWERS[k],
        Ok(k) if k < EXACT_POWERS.len() => digits as f64 / EXACT_POWERS[k],
        _ => return f64::from(x),
    };
    if negative {
        -magnitude
    } else {
        magnitude
    }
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

#[cfg(test)]
mod tests {
    use super::shortest;

    #[test]
    fn shortest_is_the_nearest_f64_to_the_shortest_decimal() {
        assert_eq!(shortest(0.3), 0.3);
        assert_eq!(shortest(-9.81), -9.81);
        assert_eq!(shortest(1e-4), 1e-4);
        assert_eq!(shortest(2e6), 2e6);
        assert!(shortest(-0.0).is_sign_negative() && shortest(0.0) == 0.0);
        assert!(shortest(f32::NAN).is_nan());
        assert_eq!(shortest(f32::INFINITY), f64::INFINITY);
        // Every f32 from 10^-12 to 10^12 agrees with parsing its text; beyond, it reads back.
        let mut bits = 0x9e37_79b9u32;
        for _ in 0..200_000 {
            bits = bits.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let x = f32::from_bits(bits);
            if !x.is_finite() {
                continue;
            }
            let s = shortest(x);
            if (1e-12..1e12).contains(&x.abs()) {
                assert_eq!(s, x.to_string().parse::<f64>().unwrap(), "{x:e}");
            }
            assert_eq!(s as f32, x, "{x:e}");
        }
    }
}
