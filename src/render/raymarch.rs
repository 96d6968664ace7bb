//! Ray-marched water: every pixel's ray walks the density volume (`volume`), skipping the
//! occupancy blocks that cannot hold the surface, and the first crossing of the iso level,
//! refined by bisection, is shaded in the water's material.
//!
//! | pass      | reads                                   | writes |
//! |-----------|-----------------------------------------|--------|
//! | volume    | particle positions                      | density volume, block maxima |
//! | ray march | volume, block maxima, scene colour and depth | the output target |

use super::method::{Method, MethodFrame, RenderMethod};
use super::pipeline::{begin, draw, Cached, Draw, DrawPipeline};
use super::volume::VolumeSurface;
use super::{shaders, Style};
use crate::gpu::GpuContext;
use std::sync::Arc;
use wgpu::BindingResource as R;

pub const METHOD: Method = Method {
    name: "ray-march",
    passes: &PASSES,
    unsupported: super::volume::unsupported,
    create: |ctx, format| Box::new(RayMarch::new(ctx, format)),
};

/// Timed passes, in order (after the scene pass).
pub const PASSES: [&str; 2] = [super::method::VOLUME_PASS, "ray march"];

struct Pipelines {
    march: DrawPipeline,
}

pub struct RayMarch {
    pipelines: Arc<Pipelines>,
    surface: VolumeSurface,
    /// Over the scene's targets and the volume, re-made when either is replaced.
    group: Cached<(wgpu::TextureView, wgpu::TextureView), wgpu::BindGroup>,
}

impl RayMarch {
    pub fn new(ctx: &GpuContext, format: wgpu::TextureFormat) -> Self {
        Self {
            pipelines: ctx.shared(format, |d| Pipelines {
                march: Draw::new(shaders::RAY_MARCH_MAIN, format).pipeline(d),
            }),
            surface: VolumeSurface::new(ctx),
            group: Cached::default(),
        }
    }
}

impl RenderMethod for RayMarch {
    fn resize(&mut self, _: &GpuContext, _: (u32, u32), _: &Style) {}

    fn encode(&mut self, f: &mut MethodFrame<'_>) {
        self.surface.prepare(f, 0, 0);
        let (p, s, scene) = (&self.pipelines, &self.surface, f.scene);
        let Some(volume) = s.volume() else {
            return;
        };
        let key = (scene.colour_view.clone(), volume.view.clone());
        let group = self.group.get(&key, || {
            p.march.bind(
                &f.ctx.device,
                vec![
                    ("view", s.view.as_entire_binding()),
                    ("fluid", s.fluid.as_entire_binding()),
                    ("scene_colour", R::TextureView(&scene.colour_view)),
                    ("linear_clamp", R::Sampler(&s.sampler)),
                    ("scene_depth", R::TextureView(&scene.depth_view)),
                    ("vol", volume.uniforms.as_entire_binding()),
                    ("volume", R::TextureView(&volume.view)),
                    ("occupancy", R::TextureView(&volume.occupancy_view)),
                ],
            )
        });
        let timestamps = f.stamps.writes(1, true, true);
        let mut pass = begin(
            f.encoder,
            "ray march",
            f.target,
            wgpu::Color::BLACK,
            None,
            timestamps,
        );
        draw(&mut pass, &p.march, group, 3, 1);
    }

    fn volume_samples(&self) -> Option<[u32; 3]> {
        self.surface.volume().map(|v| v.grid.dims.to_array())
    }

    fn intermediates(&self) -> Vec<(&'static str, &wgpu::Texture)> {
        self.surface.volume().map_or_else(Vec::new, |v| {
            vec![("volume", &*v.texture), ("occupancy", &*v.occupancy)]
        })
    }
}
