//! The render passes' uniform block, shared with `shaders/render/view.wgsl`.

use super::camera::OrbitCamera;
use super::colormap::{Colormap, STOPS};
use crate::gpu::layout::gpu_struct;
use crate::sim::Aabb;
use glam::{Mat4, Vec3};

gpu_struct! {
    /// Camera, light and style of one frame.
    pub struct ViewUniforms {
        pub view_proj: [[f32; 4]; 4],
        pub view: [[f32; 4]; 4],
        pub proj: [[f32; 4]; 4],
        /// World to the sun's view of the tank (orthographic, x and y in −1..1): where the
        /// water's shadow map lies.
        pub light_view_proj: [[f32; 4]; 4],
        pub eye: [f32; 4],
        /// xyz: unit direction toward the sun.
        pub light_dir: [f32; 4],
        pub box_min: [f32; 4],
        pub box_max: [f32; 4],
        /// rgb: Beer–Lambert absorption, 1/m, of the water the floor's light passes through;
        /// w: clip units per metre across the sun's view (its projection is orthographic and
        /// square) when the shadow map holds this frame's water, 0 with shadows off.
        pub shadow: [f32; 4],
        pub colormap: [[f32; 4]; STOPS],
        /// Drawn radius of a particle, m.
        pub particle_radius: f32,
        /// Speed at the top of the colormap, m/s.
        pub speed_range: f32,
        /// 1 when the target format is not sRGB and the shader encodes its output itself.
        pub encode_srgb: u32,
        pub _pad0: u32,
    }
}

/// Direction toward the sun: high, from the front left.
pub const LIGHT: Vec3 = Vec3::new(-0.4, 1.0, 0.6);

/// The water's Beer–Lambert absorption per channel, 1/m: the complement of its colour,
/// scaled by `absorption`, so thick water tints toward the colour. The water's material and
/// its shadow share it.
pub fn absorption(water_colour: [f32; 3], absorption: f32) -> [f32; 3] {
    water_colour.map(|c| absorption * (1.0 - c).max(0.05))
}

/// World to the sun's orthographic view of `container`, square so the shadow map's texels
/// are, and z in 0..1 over the box.
pub fn light_view_proj(container: Aabb) -> Mat4 {
    let centre = container.center();
    let dir = LIGHT.normalize();
    let up = if dir.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
    let view = Mat4::look_at_rh(centre + dir, centre, up);
    let (lo, hi) = (container.min, container.max);
    let corners = (0..8).map(|i| {
        let pick = |bit: u32, a: f32, b: f32| if i & bit == 0 { a } else { b };
        view.transform_point3(Vec3::new(
            pick(1, lo.x, hi.x),
            pick(2, lo.y, hi.y),
            pick(4, lo.z, hi.z),
        ))
    });
    let (min, max) = corners.fold((Vec3::MAX, Vec3::MIN), |(a, b), c| (a.min(c), b.max(c)));
    let half = 0.5 * (max - min).truncate().max_element().max(1e-3);
    let mid = 0.5 * (min + max);
    Mat4::orthographic_rh(
        mid.x - half,
        mid.x + half,
        mid.y - half,
        mid.y + half,
        -max.z,
        -min.z.min(max.z - 1e-3),
    ) * view
}

impl ViewUniforms {
    pub fn new(
        camera: &OrbitCamera,
        aspect: f32,
        container: Aabb,
        colormap: Colormap,
        particle_radius: f32,
        speed_range: f32,
        target: wgpu::TextureFormat,
    ) -> Self {
        let view = camera.view();
        let proj = camera.projection(aspect);
        Self {
            view_proj: (proj * view).to_cols_array_2d(),
            view: view.to_cols_array_2d(),
            proj: proj.to_cols_array_2d(),
            light_view_proj: [[0.0; 4]; 4],
            eye: camera.eye().extend(1.0).to_array(),
            light_dir: LIGHT.normalize().extend(0.0).to_array(),
            box_min: container.min.extend(0.0).to_array(),
            box_max: container.max.extend(0.0).to_array(),
            shadow: [0.0; 4],
            colormap: colormap.linear_stops(),
            particle_radius,
            speed_range: speed_range.max(1e-3),
            encode_srgb: u32::from(!target.is_srgb()),
            _pad0: 0,
        }
    }

    /// These uniforms for a frame that draws the water's shadow in `container`, of
    /// `absorption` (1/m).
    pub fn shadowed(self, container: Aabb, absorption: [f32; 3]) -> Self {
        let m = light_view_proj(container);
        let [r, g, b] = absorption;
        Self {
            light_view_proj: m.to_cols_array_2d(),
            shadow: [r, g, b, m.row(0).truncate().length()],
            ..self
        }
    }

    /// Whether this frame draws the water's shadow.
    pub fn has_shadow(&self) -> bool {
        self.shadow[3] > 0.0
    }
}

gpu_struct! {
    /// Settings of the screen-space fluid passes, shared with `fluid/common.wgsl`.
    pub struct FluidUniforms {
        pub inv_view: [[f32; 4]; 4],
        pub water_colour: [f32; 4],
        /// Beer–Lambert absorption per channel, 1/m.
        pub absorption: [f32; 4],
        /// Full-resolution target: width, height, 1/width, 1/height.
        pub size: [f32; 4],
        pub thickness_size: [f32; 4],
        /// World-space smoothing radius, m.
        pub filter_radius: f32,
        /// Depth range the filters keep together, m.
        pub depth_range: f32,
        /// Pixels per metre at unit depth.
        pub focal_px: f32,
        pub max_filter_px: f32,
        pub debug_view: u32,
        /// Refraction offset per metre of thickness, UV units.
        pub refraction: f32,
        pub _pad0: u32,
        pub _pad1: u32,
    }
}

gpu_struct! {
    /// The direction one separable filter pass runs in.
    pub struct FilterStep {
        pub dir: [i32; 2],
        pub _pad0: u32,
        pub _pad1: u32,
    }
}

gpu_struct! {
    /// The density volume's lattice and the settings of the methods that read it, shared
    /// with `volume/common.wgsl`.
    pub struct VolumeUniforms {
        /// Clip space to world, for the rays.
        pub inv_view_proj: [[f32; 4]; 4],
        /// xyz: world position of sample (0, 0, 0), m; w: sample spacing, m.
        pub origin: [f32; 4],
        /// xyz: samples per axis; w: particles splatted.
        pub dims: [u32; 4],
        /// xyz: occupancy blocks per axis; w: samples per block side.
        pub blocks: [u32; 4],
        /// Smoothing radius, m.
        pub h: f32,
        /// The density kernel's coefficient times a particle's volume: the field is 1 in
        /// water at rest.
        pub kernel: f32,
        pub iso: f32,
        /// Ray-march steps per pixel.
        pub max_steps: u32,
        /// Triangles the marching-cubes vertex buffer holds.
        pub max_triangles: u32,
        pub _pad0: u32,
        pub _pad1: u32,
        pub _pad2: u32,
    }
}
