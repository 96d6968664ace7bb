//! The declaration of one setting, and the checks and clamps derived from it.
//!
//! Numbers are stored as `f32` (or as whole numbers), so a value is checked and clamped
//! after it is rounded the way it will be stored, against bounds rounded the same way:
//! rounding is monotonic, so a value clamped into the range is always accepted.

use super::range::Range;
use super::value::{SettingError, Value};

/// What a change to a setting needs from the app to take effect.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Effect {
    /// New solver parameters (the solver may still refuse them).
    Params,
    /// The tank changes size; the particles stay.
    Container,
    /// A new particle set: the scene is rebuilt from its description.
    Rebuild,
    /// A preset is loaded afresh, with its own tank and parameters.
    Preset,
    Tool,
    /// The device's own behaviour (tilt gravity, adaptive quality): no scene holds it.
    Device,
    /// Only the look changes.
    Style,
}

#[derive(Clone, Copy, Debug)]
pub struct Number {
    pub default: f64,
    pub valid: Range,
    /// What the panel's slider spans; the API accepts all of `valid`.
    pub slider: Range,
    pub step: f64,
    /// Stored as a whole number.
    pub integer: bool,
}

impl Number {
    /// `x` as it will be stored: rounded to a whole number, or to `f32`.
    pub fn store(&self, x: f64) -> f64 {
        if self.integer {
            x.round()
        } else {
            f64::from(x as f32)
        }
    }

    /// The stored value of `x`, if it is finite and lies within `range` (the valid range, or
    /// a narrower one the running scene imposes).
    pub fn check(
        &self,
        name: &str,
        unit: &'static str,
        x: f64,
        range: Range,
    ) -> Result<f64, SettingError> {
        if !x.is_finite() {
            return Err(SettingError::NotFinite {
                name: name.into(),
                value: x,
            });
        }
        let v = self.store(x);
        if v < self.store(range.min) || v > self.store(range.max) {
            return Err(SettingError::OutOfRange {
                name: name.into(),
                value: x,
                min: range.min,
                max: range.max,
                unit,
            });
        }
        Ok(v)
    }

    /// `x` brought into `range` and stored; non-finite values become the default, clamped.
    pub fn clamp(&self, x: f64, range: Range) -> f64 {
        let x = if x.is_finite() { x } else { self.default };
        self.store(x.clamp(range.min, range.max))
    }
}

#[derive(Clone, Copy, Debug)]
pub enum Kind {
    Number(Number),
    /// One of named options.
    Choice {
        default: &'static str,
        options: fn() -> Vec<&'static str>,
    },
    /// `#rrggbb`.
    Colour {
        default: &'static str,
    },
}

/// One thing a user can set.
#[derive(Clone, Copy, Debug)]
pub struct Setting {
    pub name: &'static str,
    pub label: &'static str,
    /// The panel section it shows in.
    pub group: &'static str,
    pub unit: &'static str,
    /// What it does, in a sentence: the settings table and the panel's tooltip.
    pub help: &'static str,
    /// Shown instead of the default where that depends on the device or the scene.
    pub default_note: &'static str,
    pub kind: Kind,
    pub effect: Effect,
}

const fn setting(
    (name, label, group): (&'static str, &'static str, &'static str),
    unit: &'static str,
    kind: Kind,
    effect: Effect,
) -> Setting {
    Setting {
        name,
        label,
        group,
        unit,
        help: "",
        default_note: "",
        kind,
        effect,
    }
}

/// A number setting with a valid range; the slider spans all of it unless narrowed.
pub const fn number(
    name: &'static str,
    label: &'static str,
    group: &'static str,
    unit: &'static str,
    default: f64,
    (min, max): (f64, f64),
) -> Setting {
    let number = Number {
        default,
        valid: Range::new(min, max),
        slider: Range::new(min, max),
        step: 0.0,
        integer: false,
    };
    setting(
        (name, label, group),
        unit,
        Kind::Number(number),
        Effect::Params,
    )
}

/// A choice among `options()`.
pub const fn choice(
    name: &'static str,
    label: &'static str,
    group: &'static str,
    default: &'static str,
    options: fn() -> Vec<&'static str>,
) -> Setting {
    let kind = Kind::Choice { default, options };
    setting((name, label, group), "", kind, Effect::Style)
}

/// A colour, `#rrggbb`.
pub const fn colour(
    name: &'static str,
    label: &'static str,
    group: &'static str,
    default: &'static str,
) -> Setting {
    setting(
        (name, label, group),
        "",
        Kind::Colour { default },
        Effect::Style,
    )
}

impl Setting {
    /// The range the panel's slider spans.
    pub const fn slider(mut self, min: f64, max: f64) -> Self {
        match &mut self.kind {
            Kind::Number(n) => n.slider = Range::new(min, max),
            _ => panic!("only number settings have a slider"),
        }
        self
    }

    pub const fn step(mut self, step: f64) -> Self {
        match &mut self.kind {
            Kind::Number(n) => n.step = step,
            _ => panic!("only number settings have a step"),
        }
        self
    }

    /// Stored as a whole number.
    pub const fn integer(mut self) -> Self {
        match &mut self.kind {
            Kind::Number(n) => n.integer = true,
            _ => panic!("only number settings are whole"),
        }
        self
    }

    pub const fn effect(mut self, effect: Effect) -> Self {
        self.effect = effect;
        self
    }

    pub const fn help(mut self, help: &'static str) -> Self {
        self.help = help;
        self
    }

    pub const fn default_note(mut self, note: &'static str) -> Self {
        self.default_note = note;
        self
    }

    /// The default, as a value this setting accepts.
    pub fn default_value(&self) -> Value {
        match self.kind {
            Kind::Number(n) => Value::Number(n.default),
            Kind::Choice { default, .. } | Kind::Colour { default } => Value::Text(default.into()),
        }
    }

    /// The number part, for number settings.
    pub fn numeric(&self) -> Option<&Number> {
        match &self.kind {
            Kind::Number(n) => Some(n),
            _ => None,
        }
    }

    /// The valid range of a number setting.
    pub fn valid(&self) -> Option<Range> {
        self.numeric().map(|n| n.valid)
    }

    /// The options of a choice, in order.
    pub fn options(&self) -> Vec<&'static str> {
        match self.kind {
            Kind::Choice { options, .. } => options(),
            _ => Vec::new(),
        }
    }

    /// The stored form of a number for this setting, checked against `range` (by default
    /// the valid range).
    pub fn check_number(&self, value: &Value, range: Option<Range>) -> Result<f64, SettingError> {
        let n = self
            .numeric()
            .ok_or_else(|| SettingError::Unknown(self.name.into()))?;
        n.check(
            self.name,
            self.unit,
            value.number(self.name)?,
            range.unwrap_or(n.valid),
        )
    }

    /// A choice's option named by `value`, or why it is not one.
    pub fn check_choice(&self, value: &Value) -> Result<&'static str, SettingError> {
        let text = value.text(self.name)?;
        let options = self.options();
        options
            .iter()
            .copied()
            .find(|o| *o == text)
            .ok_or_else(|| SettingError::UnknownOption {
                what: self.name.replace('_', " "),
                got: text.into(),
                options,
            })
    }

    /// The default as the settings table shows it.
    pub fn default_text(&self) -> String {
        if !self.default_note.is_empty() {
            return self.default_note.into();
        }
        match self.kind {
            Kind::Number(n) => format_number(n.default),
            Kind::Choice { default, .. } | Kind::Colour { default } => format!("`{default}`"),
        }
    }

    /// The valid values as the settings table shows them.
    pub fn range_text(&self) -> String {
        match self.kind {
            Kind::Number(n) => format!(
                "{}..{}",
                format_number(n.valid.min),
                format_number(n.valid.max)
            ),
            Kind::Choice { options, .. } => options()
                .iter()
                .map(|o| format!("`{o}`"))
                .collect::<Vec<_>>()
                .join(", "),
            Kind::Colour { .. } => "`#rrggbb`".into(),
        }
    }
}

/// A number as people write it: `0.04`, `400`, `1e6`, `8388608`.
pub fn format_number(x: f64) -> String {
    let short = format!("{x:e}");
    if x != 0.0 && (x.abs() >= 1e5 || x.abs() < 1e-3) && short.len() <= 5 {
        short
    } else {
        format!("{}", x as f32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPEED: Setting = number("max_speed", "Max speed", "Solver", "m/s", 6.0, (0.01, 1e3))
        .slider(0.5, 20.0)
        .step(0.1);

    #[test]
    fn the_documented_minimum_is_accepted_and_a_clamped_value_always_is() {
        let n = SPEED.numeric().unwrap();
        assert_eq!(
            SPEED.check_number(&Value::Number(0.01), None),
            Ok(f64::from(0.01f32))
        );
        for x in [
            0.0,
            -5.0,
            0.009_999_999,
            1e30,
            f64::NAN,
            f64::INFINITY,
            1000.0,
        ] {
            let c = n.clamp(x, n.valid);
            assert!(
                SPEED.check_number(&Value::Number(c), None).is_ok(),
                "{x} clamped to {c} was refused"
            );
            assert!(n.valid.holds(c as f32));
        }
        assert!(SPEED.check_number(&Value::Number(0.0099), None).is_err());
        assert!(SPEED.check_number(&Value::Number(1000.01), None).is_err());
    }

    #[test]
    fn refusals_say_why() {
        let e = SPEED
            .check_number(&Value::Number(5000.0), None)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "max_speed: 5000 m/s is outside the valid range 0.01..=1000 m/s"
        );
        let e = SPEED
            .check_number(&Value::Text("fast".into()), None)
            .unwrap_err();
        assert_eq!(e.to_string(), "max_speed must be a number, got \"fast\"");
    }
}
