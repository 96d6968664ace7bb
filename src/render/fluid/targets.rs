//! The screen-space passes' render targets, sized from the colour target and re-created
//! (old ones destroyed) only when that size or the thickness scale changes.

pub const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
pub const THICKNESS: wgpu::TextureFormat = wgpu::TextureFormat::R16Float;
pub const NORMALS: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

pub struct Target {
    pub texture: crate::gpu::Texture,
    pub view: wgpu::TextureView,
}

fn target(
    device: &wgpu::Device,
    label: &str,
    size: (u32, u32),
    format: wgpu::TextureFormat,
) -> Target {
    let usage = wgpu::TextureUsages::RENDER_ATTACHMENT
        | wgpu::TextureUsages::TEXTURE_BINDING
        | wgpu::TextureUsages::COPY_SRC;
    let (texture, view) = crate::gpu::texture(device, label, size, format, usage);
    Target { texture, view }
}

pub struct Targets {
    pub size: (u32, u32),
    pub thickness_size: (u32, u32),
    /// Nearest view distance per pixel as splatted, before smoothing.
    pub raw: Target,
    /// Between the two directions of a separable smoothing pass.
    pub temp: Target,
    pub smoothed: Target,
    pub normals: Target,
    pub thickness: Target,
    pub thickness_temp: Target,
    /// Hardware depth for the splats: the nearest surface wins.
    pub splat_depth: Target,
}

/// The thickness target's size for a colour target of `size`.
fn thickness_size(size: (u32, u32), scale: f32) -> (u32, u32) {
    let scaled = |v: u32| ((v as f32 * scale).round() as u32).max(1);
    (scaled(size.0), scaled(size.1))
}

impl Targets {
    pub fn new(device: &wgpu::Device, size: (u32, u32), thickness_scale: f32) -> Self {
        let thickness_size = thickness_size(size, thickness_scale);
        Self {
            size,
            thickness_size,
            raw: target(device, "fluid depth", size, DEPTH),
            temp: target(device, "fluid depth temp", size, DEPTH),
            smoothed: target(device, "fluid depth smoothed", size, DEPTH),
            normals: target(device, "fluid normals", size, NORMALS),
            thickness: target(device, "fluid thickness", thickness_size, THICKNESS),
            thickness_temp: target(device, "fluid thickness temp", thickness_size, THICKNESS),
            splat_depth: target(device, "splat depth", size, super::super::DEPTH_FORMAT),
        }
    }

    /// Whether these targets serve a colour target of `size` at `thickness_scale`.
    pub fn fit(&self, size: (u32, u32), thickness_scale: f32) -> bool {
        self.size == size && self.thickness_size == thickness_size(size, thickness_scale)
    }
}
