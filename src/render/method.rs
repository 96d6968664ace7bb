//! The render-method seam: every way of drawing the water implements [`RenderMethod`] and
//! has one line in [`METHODS`](super::METHODS). The renderer draws the surroundings once per frame in its
//! scene pass (`scene colour` + `scene depth`), then the chosen method draws the water over
//! them into the output target.

use super::scene_pass::SceneTargets;
use super::uniforms::ViewUniforms;
use super::{Frame, Style, METHODS};
use crate::gpu::{GpuContext, GpuTimer};
use crate::settings::SettingError;

pub trait RenderMethod {
    /// Re-creates what depends on the output size or the style, only when that changed;
    /// called before every frame.
    fn resize(&mut self, ctx: &GpuContext, size: (u32, u32), style: &Style);
    /// Records the method's passes: the water over `frame.scene`, into `frame.target`.
    fn encode(&mut self, frame: &mut MethodFrame<'_>);
    /// Intermediate textures by name, for tests and debugging.
    fn intermediates(&self) -> Vec<(&'static str, &wgpu::Texture)> {
        Vec::new()
    }
    /// Intermediate buffers by name, for tests.
    fn buffers(&self) -> Vec<(&'static str, &wgpu::Buffer)> {
        Vec::new()
    }
    /// Samples per axis of the density volume the method draws from, if it uses one: the
    /// resolution in use after any fallback.
    fn volume_samples(&self) -> Option<[u32; 3]> {
        None
    }
}

/// One registry line: a method's name, the passes it times (after the scene pass), what it
/// needs of a device, and how to make one for an output format.
pub struct Method {
    pub name: &'static str,
    pub passes: &'static [&'static str],
    /// Why a device with these limits cannot run the method, or `None` where it can.
    pub unsupported: fn(&RenderCaps) -> Option<String>,
    pub create: fn(&GpuContext, wgpu::TextureFormat) -> Box<dyn RenderMethod>,
}

/// The device limits the render methods depend on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderCaps {
    /// False where the page draws without WebGPU (WebGL2): particles only.
    pub webgpu: bool,
    pub max_texture_dimension_3d: u32,
    pub max_storage_textures_per_shader_stage: u32,
    pub max_storage_buffer_binding_size: u64,
}

impl RenderCaps {
    /// What WebGPU guarantees every device: its default limits.
    pub const WEBGPU: Self = Self {
        webgpu: true,
        max_texture_dimension_3d: 2048,
        max_storage_textures_per_shader_stage: 4,
        max_storage_buffer_binding_size: 128 << 20,
    };

    /// A page without WebGPU, which draws the particles as sprites through WebGL2.
    pub const HOST: Self = Self {
        webgpu: false,
        max_texture_dimension_3d: 0,
        max_storage_textures_per_shader_stage: 0,
        max_storage_buffer_binding_size: 0,
    };

    pub fn of(limits: &wgpu::Limits) -> Self {
        Self {
            webgpu: true,
            max_texture_dimension_3d: limits.max_texture_dimension_3d,
            max_storage_textures_per_shader_stage: limits.max_storage_textures_per_shader_stage,
            max_storage_buffer_binding_size: limits.max_storage_buffer_binding_size,
        }
    }
}

/// Needs nothing past what Tidepool asks of every device.
pub fn runs_anywhere(_: &RenderCaps) -> Option<String> {
    None
}

/// The timed pass every method starts with.
pub const SCENE_PASS: &str = "scene";
/// The timed pass that splats and resolves the density volume, first in every method
/// drawing from it.
pub const VOLUME_PASS: &str = "volume";

/// A method by its place in [`METHODS`]; serialised by name.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct RenderMode(usize);

impl RenderMode {
    pub fn parse(name: &str) -> Result<Self, SettingError> {
        METHODS
            .iter()
            .position(|m| m.name == name)
            .map(RenderMode)
            .ok_or_else(|| SettingError::UnknownOption {
                what: "render mode".into(),
                got: name.into(),
                options: Self::names(),
            })
    }

    pub fn names() -> Vec<&'static str> {
        METHODS.iter().map(|m| m.name).collect()
    }

    pub fn all() -> impl Iterator<Item = RenderMode> {
        (0..METHODS.len()).map(RenderMode)
    }

    pub fn name(self) -> &'static str {
        METHODS[self.0].name
    }

    /// Why a device with `caps` cannot draw this way, or `None` where it can.
    pub fn unsupported(self, caps: &RenderCaps) -> Option<String> {
        if !caps.webgpu && self != Self::HOST_DRAWN {
            return Some(format!(
                "without WebGPU this page draws the water as {} only",
                Self::HOST_DRAWN.name()
            ));
        }
        (METHODS[self.0].unsupported)(caps)
    }

    /// What a page without WebGPU draws: its WebGL2 sprites are this method's look.
    pub const HOST_DRAWN: Self = Self(1);

    /// The first method in [`METHODS`] a device with `caps` can run.
    pub fn first_supported(caps: &RenderCaps) -> Self {
        Self::all()
            .find(|m| m.unsupported(caps).is_none())
            .unwrap_or_default()
    }

    pub fn index(self) -> usize {
        self.0
    }

    /// Whether this method draws from the density volume, so its resolution matters.
    pub fn uses_volume(self) -> bool {
        METHODS[self.0].passes.contains(&VOLUME_PASS)
    }

    /// The timed passes of a frame in this mode, the scene pass first.
    pub fn passes(self) -> Vec<&'static str> {
        std::iter::once(SCENE_PASS)
            .chain(METHODS[self.0].passes.iter().copied())
            .collect()
    }
}

impl serde::Serialize for RenderMode {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> serde::Deserialize<'de> for RenderMode {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = <std::borrow::Cow<'de, str>>::deserialize(d)?;
        Self::parse(&name).map_err(serde::de::Error::custom)
    }
}

/// What a method draws one frame with.
pub struct MethodFrame<'a> {
    pub ctx: &'a GpuContext,
    pub encoder: &'a mut wgpu::CommandEncoder,
    pub target: &'a wgpu::TextureView,
    pub size: (u32, u32),
    /// The surroundings, drawn this frame: linear colour and depth.
    pub scene: &'a SceneTargets,
    /// Camera and colours for the output target (sRGB-encoding it where its format does
    /// not).
    pub view: ViewUniforms,
    pub frame: &'a Frame<'a>,
    pub style: &'a Style,
    pub stamps: Stamps<'a>,
}

/// Where a method's passes write their timestamps, if this frame is timed.
#[derive(Clone, Copy)]
pub struct Stamps<'a>(pub(super) Option<&'a GpuTimer>);

impl<'a> Stamps<'a> {
    /// Timestamp writes for a render pass that begins and/or ends the method's timed pass
    /// `pass` (an index into its [`Method::passes`]).
    pub fn writes(
        self,
        pass: usize,
        begin: bool,
        end: bool,
    ) -> Option<wgpu::RenderPassTimestampWrites<'a>> {
        self.0?.render_writes(pass + 1, begin, end)
    }

    /// Timestamp writes for a compute pass that begins the method's timed pass `pass`.
    pub fn compute_begins(self, pass: usize) -> Option<wgpu::ComputePassTimestampWrites<'a>> {
        Some(self.0?.compute_begins(pass + 1))
    }

    /// Timestamp writes for a compute pass that is the method's whole timed pass `pass`.
    pub fn compute(self, pass: usize) -> Option<wgpu::ComputePassTimestampWrites<'a>> {
        Some(self.0?.writes(0, pass + 1))
    }
}
