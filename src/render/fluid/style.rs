//! How the screen-space water looks and which filter smooths it: the panel's settings.

use serde::{Deserialize, Serialize};

/// Depth smoothing filters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Filter {
    /// Separable bilateral Gaussian: spatial and depth-difference weights.
    #[default]
    Bilateral,
    /// The narrow-range filter of Truong & Yuksel (2018): samples far behind are clamped to
    /// a narrow depth range around the centre, samples far in front are left out.
    NarrowRange,
}

/// What the screen-space mode shows: the shaded water, or one intermediate target.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DebugView {
    #[default]
    None,
    Depth,
    SmoothedDepth,
    Normals,
    Thickness,
}

macro_rules! named {
    ($ty:ident { $($variant:ident => $name:literal),* $(,)? }) => {
        impl $ty {
            pub const ALL: &'static [$ty] = &[$($ty::$variant),*];

            pub fn name(self) -> &'static str {
                match self { $($ty::$variant => $name),* }
            }

            /// The variant called `name`, or a message listing the valid names.
            pub fn parse(name: &str) -> Result<Self, String> {
                Self::ALL.iter().copied().find(|v| v.name() == name).ok_or_else(|| {
                    let names: Vec<_> = Self::ALL.iter().map(|v| v.name()).collect();
                    format!("unknown {} \"{name}\": use one of {}", stringify!($ty).to_lowercase(), names.join(", "))
                })
            }
        }
    };
}

named!(Filter { Bilateral => "bilateral", NarrowRange => "narrow-range" });
named!(DebugView {
    None => "none",
    Depth => "depth",
    SmoothedDepth => "smoothed-depth",
    Normals => "normals",
    Thickness => "thickness",
});

/// Settings of the screen-space water.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluidStyle {
    pub filter: Filter,
    /// Smoothing radius in world space, in drawn particle radii; the pixel radius follows
    /// depth so the look does not change with distance.
    pub filter_radius: f32,
    /// Separable smoothing iterations; 0 turns smoothing off.
    pub filter_iterations: u32,
    /// Thickness target size as a fraction of the colour target's (0.25, 0.5 or 1).
    pub thickness_scale: f32,
    /// Water colour, linear RGB: what thick water tints toward.
    pub water_colour: [f32; 3],
    /// How fast light is absorbed, 1/m (Beer–Lambert), for the colour's complement.
    pub absorption: f32,
    pub debug: DebugView,
}

impl Default for FluidStyle {
    fn default() -> Self {
        Self {
            filter: Filter::Bilateral,
            filter_radius: 5.0,
            filter_iterations: 2,
            thickness_scale: 0.5,
            water_colour: [0.02, 0.22, 0.45],
            absorption: 10.0,
            debug: DebugView::None,
        }
    }
}

/// Most smoothing iterations the panel allows.
pub const MAX_FILTER_ITERATIONS: u32 = 8;
/// Thickness resolutions on offer, by name.
pub const THICKNESS_SCALES: [(&str, f32); 3] = [("quarter", 0.25), ("half", 0.5), ("full", 1.0)];

/// Parses `#rrggbb` into linear RGB.
pub fn parse_colour(text: &str) -> Result<[f32; 3], String> {
    let hex = text.strip_prefix('#').unwrap_or(text);
    let bad = || {
        format!(
            "colour must be #rrggbb, got \"{}\"",
            text.chars().take(16).collect::<String>()
        )
    };
    if hex.len() != 6 || !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
        return Err(bad());
    }
    let v = u32::from_str_radix(hex, 16).map_err(|_| bad())?;
    let ch =
        |shift: u32| super::super::colormap::srgb_to_linear(((v >> shift) & 0xff) as f32 / 255.0);
    Ok([ch(16), ch(8), ch(0)])
}

/// Linear RGB as `#rrggbb`.
pub fn format_colour(c: [f32; 3]) -> String {
    let enc = |x: f32| {
        let x = x.clamp(0.0, 1.0);
        let s = if x <= 0.003_130_8 {
            x * 12.92
        } else {
            1.055 * x.powf(1.0 / 2.4) - 0.055
        };
        (s * 255.0).round() as u8
    };
    format!("#{:02x}{:02x}{:02x}", enc(c[0]), enc(c[1]), enc(c[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for f in Filter::ALL {
            assert_eq!(Filter::parse(f.name()), Ok(*f));
        }
        for d in DebugView::ALL {
            assert_eq!(DebugView::parse(d.name()), Ok(*d));
        }
        assert!(Filter::parse("box")
            .unwrap_err()
            .contains("bilateral, narrow-range"));
    }

    #[test]
    fn colours_round_trip_and_bad_ones_are_refused() {
        for hex in ["#1a6fb5", "#000000", "#ffffff"] {
            assert_eq!(format_colour(parse_colour(hex).unwrap()), hex);
        }
        for bad in ["#12345", "blue", "#gggggg", "#1234567", "<b>"] {
            assert!(parse_colour(bad).is_err(), "{bad}");
        }
    }
}
