//! How the water looks, as the panel sets it: every render setting declared once in
//! [`SETTINGS`], and [`Style`], which holds their values.

use super::colormap::{srgb_to_linear, Colormap};
use super::method::RenderMode;
use super::METHODS;
use crate::settings::{
    choice, colour, named, number, shortest, Setting, SettingError, Toggle, Value,
};

named! {
    /// Depth smoothing filters.
    pub enum Filter("filter", default Bilateral) {
        /// Separable bilateral: spatial Gaussian and depth-difference weights, the taps
        /// fitted with a line (`shaders/render/fluid/smooth.wgsl`).
        Bilateral => "bilateral",
        /// The narrow-range filter of Truong & Yuksel (2018): samples far behind are clamped
        /// to a narrow depth range around the centre, samples far in front are left out; the
        /// same line fit.
        NarrowRange => "narrow-range",
    }
}

named! {
    /// What the screen-space mode shows: the shaded water, or one intermediate target.
    pub enum DebugView("debug view", default None) {
        None => "none",
        Depth => "depth",
        SmoothedDepth => "smoothed-depth",
        Normals => "normals",
        Thickness => "thickness",
    }
}

named! {
    /// The thickness target's size relative to the colour target's.
    pub enum ThicknessResolution("thickness resolution", default Half) {
        Quarter => "quarter",
        Half => "half",
        Full => "full",
    }
}

impl ThicknessResolution {
    pub fn scale(self) -> f32 {
        match self {
            ThicknessResolution::Quarter => 0.25,
            ThicknessResolution::Half => 0.5,
            ThicknessResolution::Full => 1.0,
        }
    }

    /// The resolution whose scale is nearest `scale`.
    pub fn nearest(scale: f64) -> Self {
        let off = |r: &Self| (f64::from(r.scale()) - scale).abs();
        Self::ALL
            .iter()
            .copied()
            .min_by(|a, b| off(a).total_cmp(&off(b)))
            .unwrap_or_default()
    }
}

const WATER: &str = "Water";
const VOLUME: &str = "Volume";

/// Every render setting, in panel order.
pub const SETTINGS: [Setting; 17] = [
    choice(
        "render_mode",
        "Render mode",
        "View",
        METHODS[0].name,
        RenderMode::names,
    )
    .help("how the water is drawn"),
    Colormap::DEFAULT
        .choice("colormap", "Colormap", "View")
        .help("particle colours by speed"),
    number(
        "speed_range",
        "Colour range",
        "View",
        "m/s",
        2.5,
        (0.05, 100.0),
    )
    .slider(0.2, 10.0)
    .step(0.1)
    .effect(crate::settings::Effect::Style)
    .help("speed at the top of the colormap"),
    Filter::DEFAULT
        .choice("filter", "Smoothing filter", WATER)
        .help("depth smoothing of the screen-space surface"),
    number(
        "filter_radius",
        "Smoothing radius",
        WATER,
        "radii",
        5.0,
        (0.5, 16.0),
    )
    .slider(1.0, 12.0)
    .step(0.5)
    .effect(crate::settings::Effect::Style)
    .help("smoothing radius in world space, in drawn particle radii"),
    number(
        "filter_iterations",
        "Smoothing passes",
        WATER,
        "",
        2.0,
        (0.0, 8.0),
    )
    .step(1.0)
    .integer()
    .effect(crate::settings::Effect::Style)
    .help("separable smoothing iterations; 0 turns smoothing off"),
    Toggle::Off
        .choice("anisotropy", "Anisotropic splats", WATER)
        .help(
            "each particle drawn as an ellipsoid shaped by its neighbours (Yu & Turk), so flat \
         water is flat and sheets stay thin; needs the GPU solver",
        ),
    Toggle::Off.choice("whitewater", "Whitewater", WATER).help(
        "spray, foam and bubbles where the water breaks, traps air or moves fast (Ihmsen et \
         al.), drawn over the surface; needs the GPU solver",
    ),
    number(
        "whitewater_budget",
        "Whitewater budget",
        WATER,
        "particles",
        8192.0,
        (256.0, 65536.0),
    )
    .slider(1024.0, 32768.0)
    .step(256.0)
    .integer()
    .effect(crate::settings::Effect::Style)
    .help("most spray, foam and bubble particles alive at once; past it the oldest go"),
    ThicknessResolution::DEFAULT
        .choice("thickness_resolution", "Thickness resolution", WATER)
        .help("size of the thickness target relative to the canvas"),
    colour("water_colour", "Water colour", WATER, "#2781b3").help("what thick water tints toward"),
    number("absorption", "Absorption", WATER, "1/m", 10.0, (0.0, 200.0))
        .slider(0.0, 30.0)
        .step(0.5)
        .effect(crate::settings::Effect::Style)
        .help("Beer–Lambert absorption of the colour's complement"),
    Toggle::On
        .choice("shadows", "Shadows", WATER)
        .default_note("on (off on a software adapter)")
        .help("the water's shadow and caustics on the floor (WebGPU)"),
    DebugView::DEFAULT
        .choice("debug_view", "Debug view", WATER)
        .help("show depth, normals or thickness of the water instead of shading it"),
    number(
        "volume_resolution",
        "Volume resolution",
        VOLUME,
        "samples",
        128.0,
        (super::volume::grid::MIN_RESOLUTION as f64, 256.0),
    )
    .step(8.0)
    .integer()
    .effect(crate::settings::Effect::Style)
    .help(
        "density samples along the tank's longest side, for ray-march and marching-cubes; \
         fewer where the device cannot hold them",
    ),
    number("iso_level", "Iso level", VOLUME, "", 0.5, (0.05, 0.95))
        .step(0.05)
        .effect(crate::settings::Effect::Style)
        .help("density, relative to water at rest, where the surface lies"),
    number(
        "march_steps",
        "March steps",
        VOLUME,
        "",
        128.0,
        (16.0, 512.0),
    )
    .step(16.0)
    .integer()
    .effect(crate::settings::Effect::Style)
    .help("most steps a ray-marched pixel takes before it gives up"),
];

/// The render setting called `name`.
pub fn setting(name: &str) -> Option<&'static Setting> {
    SETTINGS.iter().find(|s| s.name == name)
}

/// Settings of the screen-space water.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluidStyle {
    pub filter: Filter,
    /// Smoothing radius in world space, in drawn particle radii; the pixel radius follows
    /// depth so the look does not change with distance.
    pub filter_radius: f32,
    /// Separable smoothing iterations; 0 turns smoothing off.
    pub filter_iterations: u32,
    /// Ellipsoids from the neighbours' spread ([`super::fluid::anisotropy`]) in place of
    /// spheres, where the solver lists neighbours.
    pub anisotropic: bool,
    /// Spray, foam and bubbles ([`super::fluid::whitewater`]), where the solver lists
    /// neighbours.
    pub whitewater: bool,
    /// Most diffuse particles alive at once.
    pub whitewater_budget: u32,
    pub thickness: ThicknessResolution,
    /// Water colour, linear RGB.
    pub water_colour: [f32; 3],
    /// How fast light is absorbed, 1/m, for the colour's complement.
    pub absorption: f32,
    pub debug: DebugView,
}

/// Settings of the methods that draw from the density volume.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeStyle {
    /// Samples along the tank's longest side.
    pub resolution: u32,
    /// The surface's density, relative to water at rest.
    pub iso: f32,
    /// Ray-march steps per pixel.
    pub max_steps: u32,
}

/// How the fluid looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Style {
    pub mode: RenderMode,
    pub colormap: Colormap,
    /// Speed at the top of the colormap, m/s.
    pub speed_range: f32,
    pub fluid: FluidStyle,
    pub volume: VolumeStyle,
    /// The water's shadow and caustics on the floor.
    pub shadows: bool,
}

impl Default for Style {
    fn default() -> Self {
        let mut s = Style {
            mode: RenderMode::default(),
            colormap: Colormap::DEFAULT,
            speed_range: 0.0,
            fluid: FluidStyle {
                filter: Filter::DEFAULT,
                filter_radius: 0.0,
                filter_iterations: 0,
                anisotropic: false,
                whitewater: false,
                whitewater_budget: 0,
                thickness: ThicknessResolution::DEFAULT,
                water_colour: [0.0; 3],
                absorption: 0.0,
                debug: DebugView::DEFAULT,
            },
            volume: VolumeStyle {
                resolution: 0,
                iso: 0.0,
                max_steps: 0,
            },
            shadows: false,
        };
        for setting in &SETTINGS {
            s.set(setting.name, &setting.default_value())
                .unwrap_or_else(|e| unreachable!("the default of {} is valid: {e}", setting.name));
        }
        s
    }
}

/// The settings that decide which GPU resources a frame allocates (the method, its targets'
/// scale, the density volume), as opposed to how the water looks.
pub type Resources = (RenderMode, ThicknessResolution, u32);

impl Style {
    pub fn resources(&self) -> Resources {
        (self.mode, self.fluid.thickness, self.volume.resolution)
    }

    /// The value of the render setting called `name`.
    pub fn get(&self, name: &str) -> Option<Value> {
        let f = &self.fluid;
        let text = |t: &str| Some(Value::Text(t.into()));
        let n = |x: f32| Some(Value::Number(shortest(x)));
        match name {
            "render_mode" => text(self.mode.name()),
            "colormap" => text(self.colormap.name()),
            "speed_range" => n(self.speed_range),
            "filter" => text(f.filter.name()),
            "filter_radius" => n(f.filter_radius),
            "filter_iterations" => Some(Value::Number(f64::from(f.filter_iterations))),
            "anisotropy" => text(Toggle::of(f.anisotropic).name()),
            "whitewater" => text(Toggle::of(f.whitewater).name()),
            "whitewater_budget" => Some(Value::Number(f64::from(f.whitewater_budget))),
            "thickness_resolution" => text(f.thickness.name()),
            "water_colour" => text(&format_colour(f.water_colour)),
            "absorption" => n(f.absorption),
            "debug_view" => text(f.debug.name()),
            "shadows" => text(Toggle::of(self.shadows).name()),
            "volume_resolution" => Some(Value::Number(f64::from(self.volume.resolution))),
            "iso_level" => n(self.volume.iso),
            "march_steps" => Some(Value::Number(f64::from(self.volume.max_steps))),
            _ => None,
        }
    }

    /// Sets one render setting after checking it; on refusal nothing changes.
    pub fn set(&mut self, name: &str, value: &Value) -> Result<(), SettingError> {
        let s = setting(name).ok_or_else(|| SettingError::Unknown(name.into()))?;
        let number = || s.check_number(value, None);
        let text = || value.text(name);
        let f = &mut self.fluid;
        match name {
            "render_mode" => self.mode = RenderMode::parse(text()?)?,
            "colormap" => self.colormap = Colormap::parse(text()?)?,
            "speed_range" => self.speed_range = number()? as f32,
            "filter" => f.filter = Filter::parse(text()?)?,
            "filter_radius" => f.filter_radius = number()? as f32,
            "filter_iterations" => f.filter_iterations = number()? as u32,
            "anisotropy" => f.anisotropic = Toggle::parse(text()?)?.on(),
            "whitewater" => f.whitewater = Toggle::parse(text()?)?.on(),
            "whitewater_budget" => f.whitewater_budget = number()? as u32,
            "thickness_resolution" => f.thickness = ThicknessResolution::parse(text()?)?,
            "water_colour" => f.water_colour = parse_colour(name, text()?)?,
            "absorption" => f.absorption = number()? as f32,
            "debug_view" => f.debug = DebugView::parse(text()?)?,
            "shadows" => self.shadows = Toggle::parse(text()?)?.on(),
            "volume_resolution" => self.volume.resolution = number()? as u32,
            "iso_level" => self.volume.iso = number()? as f32,
            "march_steps" => self.volume.max_steps = number()? as u32,
            _ => return Err(SettingError::Unknown(name.into())),
        }
        Ok(())
    }
}

/// Parses `#rrggbb` into linear RGB.
pub fn parse_colour(name: &str, text: &str) -> Result<[f32; 3], SettingError> {
    let hex = text.strip_prefix('#').unwrap_or(text);
    let bad = || SettingError::NotAColour {
        name: name.into(),
        got: text.into(),
    };
    if hex.len() != 6 || !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
        return Err(bad());
    }
    let v = u32::from_str_radix(hex, 16).map_err(|_| bad())?;
    let ch = |shift: u32| srgb_to_linear(((v >> shift) & 0xff) as f32 / 255.0);
    Ok([ch(16), ch(8), ch(0)])
}

/// Linear RGB as `#rrggbb`.
pub fn format_colour(c: [f32; 3]) -> String {
    let enc = |x: f32| (super::colormap::linear_to_srgb(x.clamp(0.0, 1.0)) * 255.0).round() as u8;
    format!("#{:02x}{:02x}{:02x}", enc(c[0]), enc(c[1]), enc(c[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_setting_reads_back_its_default() {
        let s = Style::default();
        for setting in &SETTINGS {
            assert!(s.get(setting.name).is_some(), "{}", setting.name);
        }
        assert_eq!(s.fluid.filter_iterations, 2);
        assert_eq!(s.fluid.thickness.scale(), 0.5);
        assert_eq!(s.get("water_colour"), Some(Value::Text("#2781b3".into())));
    }

    #[test]
    fn colours_round_trip_and_bad_ones_are_refused() {
        for hex in ["#1a6fb5", "#000000", "#ffffff"] {
            assert_eq!(format_colour(parse_colour("c", hex).unwrap()), hex);
        }
        for bad in ["#12345", "blue", "#gggggg", "#1234567", "<b>"] {
            assert!(parse_colour("c", bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn choices_refuse_unknown_names_in_words() {
        let mut s = Style::default();
        let e = s
            .set("filter", &Value::Text("box".into()))
            .unwrap_err()
            .to_string();
        assert!(e.contains("bilateral or narrow-range"), "{e}");
        assert_eq!(
            ThicknessResolution::nearest(0.3),
            ThicknessResolution::Quarter
        );
        assert_eq!(s, Style::default());
    }
}
